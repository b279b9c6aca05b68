#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>

#include "walkrun/core/polynomial.h"

using walkrun::Polynomial;

BOOST_AUTO_TEST_CASE(evaluates_and_differentiates_against_monomials) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> c(6);
    for (double& ci : c) ci = u(rng);
    const Polynomial p(c);
    const double t = u(rng);
    // Independent evaluation by explicit powers. Both sum ≤ 6 terms; each rounding error is
    // ≤ 6ε·Σ|terms| ≈ 1.3e-15·scale, so 1e-14·scale bounds their difference with margin.
    for (int k = 0; k <= 3; ++k) {
      double ref = 0.0, scale = 0.0;
      for (int j = k; j < 6; ++j) {
        double falling = 1.0;
        for (int i = 0; i < k; ++i) falling *= j - i;
        ref += c[j] * falling * std::pow(t, j - k);
        scale += std::abs(c[j] * falling * std::pow(t, j - k));
      }
      BOOST_TEST(std::abs(p.derivative(t, k) - ref) <= 1e-14 * (scale + 1.0));
      BOOST_TEST(std::abs(p.differentiated(k)(t) - ref) <= 1e-14 * (scale + 1.0));
    }
  }
}

BOOST_AUTO_TEST_CASE(sum_scale_and_degree) {
  const Polynomial a({1.0, 2.0}), b({0.0, 0.0, 3.0});
  const Polynomial s = a + 2.0 * b;
  BOOST_TEST(s.degree() == 2);
  BOOST_TEST(s(2.0) == 1.0 + 4.0 + 24.0);
  BOOST_TEST(Polynomial{}.degree() == 0);
  BOOST_TEST(Polynomial{}(3.0) == 0.0);
  BOOST_TEST(a.differentiated(5).degree() == 0);
  BOOST_CHECK_THROW((void)a.derivative(1.0, -1), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(coefficients_live_inline_up_to_the_maximum_degree) {
  std::vector<double> c(Polynomial::kMaxDegree + 1, 1.0);
  BOOST_TEST(Polynomial(c).degree() == Polynomial::kMaxDegree);
  c.push_back(1.0);
  BOOST_CHECK_THROW((void)Polynomial(c), std::invalid_argument);
  // Differentiating past the degree gives zero, adding keeps the longer one's tail.
  const Polynomial p{1.0, 2.0, 3.0};
  BOOST_TEST(p.differentiated(3).coefficients().empty());
  const Polynomial q = p + Polynomial{0.0, 0.0, 0.0, 4.0};
  BOOST_TEST(q.degree() == 3);
  BOOST_TEST(q(2.0) == 1.0 + 4.0 + 12.0 + 32.0);
}
