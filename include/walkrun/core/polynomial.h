#pragma once
/// @file
/// Dense univariate polynomials in a local phase time, the building block of every
/// spline in walkrun (VRP interpolation (3.9), foot trajectories (Table 6.1)).

#include <Eigen/Core>
#include <array>
#include <initializer_list>
#include <span>

namespace walkrun {

/// A polynomial p(t) = Σ_k c_k t^k with real coefficients, lowest order first, of degree ≤ kMaxDegree. The
/// coefficients live inline (no allocation): every walking phase holds three of them (f, σ, ρ, (3.14)/(3.20)).
class Polynomial {
 public:
  static constexpr int kMaxDegree = 7;  ///< ample for the interpolations of ch. 3 (linear; at most quintic)
  /// The zero polynomial.
  Polynomial() = default;
  /// @param coefficients c_0, c_1, …, c_n (lowest order first); may be empty (zero).
  /// @throws std::invalid_argument for more than kMaxDegree + 1 coefficients
  explicit Polynomial(std::span<const double> coefficients);
  /// @copydoc Polynomial(std::span<const double>)
  Polynomial(std::initializer_list<double> coefficients)
      : Polynomial(std::span<const double>(coefficients.begin(), coefficients.size())) {}

  /// Degree bound n (number of coefficients minus one; 0 for the zero polynomial).
  [[nodiscard]] int degree() const;
  /// Coefficients c_0 … c_n.
  [[nodiscard]] std::span<const double> coefficients() const { return {coefficients_.data(), size_}; }
  /// p(t) by Horner's rule.
  [[nodiscard]] double operator()(double t) const;
  /// The k-th derivative p^{(k)}(t) (k ≥ 0).
  [[nodiscard]] double derivative(double t, int k) const;
  /// The k-th derivative as a polynomial.
  [[nodiscard]] Polynomial differentiated(int k = 1) const;

  Polynomial& operator+=(const Polynomial& other);
  /// Scales every coefficient by s.
  Polynomial& operator*=(double s);

 private:
  std::array<double, kMaxDegree + 1> coefficients_{};
  std::size_t size_ = 0;
};

/// Value, first and second derivative of Σ_k c_k t^k for fixed-size coefficients (lowest order
/// first) by Horner's rule — the time-mapping rows t, ṫ, ẗ of (4.8), (4.16), (6.3) applied at once.
template <int N>
[[nodiscard]] Eigen::Vector3d polynomial_state(const Eigen::Matrix<double, N, 1>& c, double t) {
  double v = 0.0, d1 = 0.0, d2 = 0.0;
  for (int k = N - 1; k >= 0; --k) {
    d2 = d2 * t + 2.0 * d1;
    d1 = d1 * t + v;
    v = v * t + c(k);
  }
  return {v, d1, d2};
}

/// The time-mapping row d^k/dt^k [1 t … t^{N−1}] of (4.8) (N = 5, t_z) and (4.16) (N = 6, t_χ):
/// p^{(k)}(t) = time_row<N>(t, k) · c.
template <int N>
[[nodiscard]] Eigen::Matrix<double, 1, N> time_row(double t, int k) {
  Eigen::Matrix<double, 1, N> r = Eigen::Matrix<double, 1, N>::Zero();
  double power = 1.0;  // t^{j−k} as ((1·t)·t)…·t, one multiplication per column
  for (int j = k; j < N; ++j, power *= t) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= j - i;
    r(j) = falling * power;
  }
  return r;
}

[[nodiscard]] Polynomial operator+(Polynomial a, const Polynomial& b);
[[nodiscard]] Polynomial operator*(double s, Polynomial p);

}  // namespace walkrun
