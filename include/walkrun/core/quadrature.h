#pragma once
/// @file
/// Gauss–Legendre quadrature (nodes strictly inside the interval).

#include <vector>

namespace walkrun {

/// Nodes and weights of the n-point Gauss–Legendre rule on [a, b]; exact for polynomials of
/// degree ≤ 2n − 1, with every node strictly inside (a, b).
struct GaussLegendre {
  std::vector<double> nodes;
  std::vector<double> weights;
};

/// @param n number of nodes, 1 ≤ n ≤ 200
/// @param a, b interval ends, a < b
/// @throws std::invalid_argument for n out of range or a ≥ b
[[nodiscard]] GaussLegendre gauss_legendre(int n, double a, double b);

}  // namespace walkrun
