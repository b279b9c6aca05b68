#include "walkrun/core/quadrature.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"

namespace walkrun {

GaussLegendre gauss_legendre(int n, double a, double b) {
  if (n < 1 || n > 200) throw std::invalid_argument("gauss_legendre: expected 1 <= n <= 200, got " + std::to_string(n));
  if (!(a < b)) throw std::invalid_argument("gauss_legendre: expected a < b");
  GaussLegendre q;
  q.nodes.resize(static_cast<std::size_t>(n));
  q.weights.resize(static_cast<std::size_t>(n));
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the Chebyshev-like initial guess; converges quadratically to the i-th root.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;  // Bonnet: (k+1)P_{k+1} = (2k+1) x P_k − k P_{k−1}
      for (int k = 1; k < n; ++k) {
        const double p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);  // P_n'(x)
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    WALKRUN_CHECK(std::abs(x) < 1.0, "Gauss-Legendre node outside (-1, 1)");
    q.nodes[static_cast<std::size_t>(i)] = mid - half * x;
    q.weights[static_cast<std::size_t>(i)] = half * 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return q;
}

}  // namespace walkrun
