#include "walkrun/core/quadrature.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"
#include "quadrature_rule.h"

namespace walkrun {

namespace {

/// The n-point rule on [−1, 1]: nodes x_i (descending) and weights w_i.
GaussLegendre compute_rule(int n) {
  GaussLegendre q;
  q.nodes.resize(static_cast<std::size_t>(n));
  q.weights.resize(static_cast<std::size_t>(n));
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
    q.nodes[static_cast<std::size_t>(i)] = x;
    q.weights[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return q;
}

constexpr int kCached = 32;

/// Rules 1 … 32 computed once (thread-safe static initialisation): the planner asks for 8 and 32 per stance.
const GaussLegendre& cached_rule(int n) {
  static const std::vector<GaussLegendre> table = [] {
    std::vector<GaussLegendre> t;
    for (int k = 1; k <= kCached; ++k) t.push_back(compute_rule(k));
    return t;
  }();
  return table[static_cast<std::size_t>(n - 1)];
}

}  // namespace

const GaussLegendre& quadrature::reference_rule(int n, GaussLegendre& scratch) {
  if (n <= kCached) return cached_rule(n);
  scratch = compute_rule(n);
  return scratch;
}

GaussLegendre gauss_legendre(int n, double a, double b) {
  if (n < 1 || n > 200) throw std::invalid_argument("gauss_legendre: expected 1 <= n <= 200, got " + std::to_string(n));
  if (!(a < b)) throw std::invalid_argument("gauss_legendre: expected a < b");
  GaussLegendre scratch;
  const quadrature::MappedRule rule(quadrature::reference_rule(n, scratch), a, b);
  GaussLegendre q;
  q.nodes.resize(static_cast<std::size_t>(n));
  q.weights.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    q.nodes[static_cast<std::size_t>(i)] = rule.node(i);
    q.weights[static_cast<std::size_t>(i)] = rule.weight(i);
  }
  return q;
}

}  // namespace walkrun
