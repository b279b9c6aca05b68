#pragma once
/// @file
/// Private to walkrun_core: the waypoint recursions (3.27)/(3.33) behind dcm_waypoints() and com_waypoints(), for
/// any matrix with one waypoint per row — WaypointMatrix (x, y, z) or Eigen::VectorXd (one axis, as the vertical
/// plan needs). Each coordinate gets the same arithmetic whatever the number of columns.

#include <Eigen/Core>
#include <span>

#include "walkrun/core/dcm_walking.h"

namespace walkrun::recursion {

/// DCM waypoints by backward recursion (3.27); `dcm` has vrp's size and its last row (the terminal DCM) is set.
template <class Rows>
void dcm_backward(std::span<const WalkingPhase> phases, const Rows& vrp, Rows& dcm) {
  for (Eigen::Index p = vrp.rows() - 2; p >= 0; --p) {
    // (3.27): ξ_wp,φ = α_ξ,0,φ v_wp,φ + β_ξ,0,φ v_wp,φ+1 + γ_ξ,0,φ ξ_wp,φ+1  (weights (3.24) = (3.16) at t = 0)
    const DcmWeights w = phases[static_cast<std::size_t>(p)].dcm_weights(0.0);
    dcm.row(p) = w.alpha * vrp.row(p) + w.beta * vrp.row(p + 1) + w.gamma * dcm.row(p + 1);
  }
}

/// CoM waypoints by forward recursion (3.33); `com` has vrp's size and its first row (the initial CoM) is set.
template <class Rows>
void com_forward(std::span<const WalkingPhase> phases, const Rows& vrp, const Rows& dcm, Rows& com) {
  for (Eigen::Index p = 0; p + 1 < vrp.rows(); ++p) {
    const WalkingPhase& phase = phases[static_cast<std::size_t>(p)];
    // (3.33): x_wp,φ+1 = α_x,T,φ v_wp,φ + β_x,T,φ v_wp,φ+1 + γ_x,T,φ ξ_wp,φ+1 + δ_x,T,φ x_wp,φ  ((3.31))
    const ComWeights w = phase.com_weights(phase.duration());
    com.row(p + 1) = w.alpha * vrp.row(p) + w.beta * vrp.row(p + 1) + w.gamma * dcm.row(p + 1) + w.delta * com.row(p);
  }
}

}  // namespace walkrun::recursion
