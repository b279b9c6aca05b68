#pragma once
/// @file
/// Private to walkrun_core: the Gauss–Legendre reference rules behind gauss_legendre(), for callers that integrate
/// over many intervals (one per running stance) and would otherwise copy a rule for each.

#include "walkrun/core/quadrature.h"

namespace walkrun::quadrature {

/// The n-point rule on [−1, 1] (nodes descending), 1 ≤ n ≤ 200 (unchecked). Rules up to 32 nodes are computed once
/// and shared (thread-safe static initialisation); a larger one is computed into `scratch`, which is returned.
[[nodiscard]] const GaussLegendre& reference_rule(int n, GaussLegendre& scratch);

/// A reference rule mapped to [a, b]: node(i) and weight(i) are the i-th entries of gauss_legendre(n, a, b), bit
/// for bit (the same arithmetic, without copying the rule).
class MappedRule {
 public:
  MappedRule(const GaussLegendre& reference, double a, double b)
      : reference_(reference), mid_(0.5 * (a + b)), half_(0.5 * (b - a)) {}
  [[nodiscard]] int size() const { return static_cast<int>(reference_.nodes.size()); }
  [[nodiscard]] double node(int i) const { return mid_ - half_ * reference_.nodes[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double weight(int i) const { return reference_.weights[static_cast<std::size_t>(i)] * half_; }

 private:
  const GaussLegendre& reference_;
  double mid_, half_;
};

}  // namespace walkrun::quadrature
