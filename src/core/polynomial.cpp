#include "walkrun/core/polynomial.h"

#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace walkrun {

Polynomial::Polynomial(std::vector<double> coefficients) : coefficients_(std::move(coefficients)) {}

int Polynomial::degree() const {
  return coefficients_.empty() ? 0 : static_cast<int>(coefficients_.size()) - 1;
}

double Polynomial::operator()(double t) const { return derivative(t, 0); }

double Polynomial::derivative(double t, int k) const {
  if (k < 0) throw std::invalid_argument("Polynomial::derivative: expected k >= 0, got " + std::to_string(k));
  const int n = static_cast<int>(coefficients_.size());
  double result = 0.0;
  // Horner on the k-th derivative: d^k/dt^k Σ c_j t^j = Σ_{j≥k} c_j j!/(j−k)! t^{j−k}.
  for (int j = n - 1; j >= k; --j) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= static_cast<double>(j - i);
    result = result * t + falling * coefficients_[static_cast<std::size_t>(j)];
  }
  return result;
}

Polynomial Polynomial::differentiated(int k) const {
  if (k < 0) throw std::invalid_argument("Polynomial::differentiated: expected k >= 0, got " + std::to_string(k));
  const int n = static_cast<int>(coefficients_.size());
  if (k >= n) return Polynomial{};
  std::vector<double> c(static_cast<std::size_t>(n - k));
  for (int j = k; j < n; ++j) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= static_cast<double>(j - i);
    c[static_cast<std::size_t>(j - k)] = falling * coefficients_[static_cast<std::size_t>(j)];
  }
  return Polynomial(std::move(c));
}

Polynomial& Polynomial::operator+=(const Polynomial& other) {
  if (other.coefficients_.size() > coefficients_.size()) coefficients_.resize(other.coefficients_.size(), 0.0);
  for (std::size_t i = 0; i < other.coefficients_.size(); ++i) coefficients_[i] += other.coefficients_[i];
  return *this;
}

Polynomial& Polynomial::operator*=(double s) {
  for (double& c : coefficients_) c *= s;
  return *this;
}

Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
Polynomial operator*(double s, Polynomial p) { return p *= s; }

}  // namespace walkrun
