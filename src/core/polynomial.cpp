#include "walkrun/core/polynomial.h"

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>

#include "walkrun/core/mutation.h"

namespace walkrun {

Polynomial::Polynomial(std::span<const double> coefficients) : size_(coefficients.size()) {
  if (coefficients.size() > coefficients_.size())
    throw std::invalid_argument("Polynomial: expected at most " + std::to_string(coefficients_.size()) +
                                " coefficients, got " + std::to_string(coefficients.size()));
  std::copy(coefficients.begin(), coefficients.end(), coefficients_.begin());
}

int Polynomial::degree() const { return size_ == 0 ? 0 : static_cast<int>(size_) - 1; }

double Polynomial::operator()(double t) const { return derivative(t, 0); }

double Polynomial::derivative(double t, int k) const {
  if (k < 0) throw std::invalid_argument("Polynomial::derivative: expected k >= 0, got " + std::to_string(k));
  const int n = static_cast<int>(size_);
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
  const int n = static_cast<int>(size_);
  Polynomial d;
  if (k >= n) return d;
  d.size_ = static_cast<std::size_t>(n - k);
  // mutant derivative_off_by_one: the falling factorial j(j−1)… shifted by one, (j + 1)j….
  const int shift = mutation::active(mutation::Mutant::derivative_off_by_one) ? 1 : 0;
  for (int j = k; j < n; ++j) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= static_cast<double>(j - i + shift);
    d.coefficients_[static_cast<std::size_t>(j - k)] = falling * coefficients_[static_cast<std::size_t>(j)];
  }
  return d;
}

Polynomial& Polynomial::operator+=(const Polynomial& other) {
  // Coefficients beyond size_ are zero (value-initialised, and nothing writes past size_ otherwise).
  size_ = std::max(size_, other.size_);
  for (std::size_t i = 0; i < other.size_; ++i) coefficients_[i] += other.coefficients_[i];
  return *this;
}

Polynomial& Polynomial::operator*=(double s) {
  for (std::size_t i = 0; i < size_; ++i) coefficients_[i] *= s;
  return *this;
}

Polynomial operator+(Polynomial a, const Polynomial& b) { return a += b; }
Polynomial operator*(double s, Polynomial p) { return p *= s; }

}  // namespace walkrun
