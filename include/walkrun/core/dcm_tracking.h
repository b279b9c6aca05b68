#pragma once
/// @file
/// DCM tracking control (thesis 5.3, (5.57)–(5.61)): reference plan sample + measured CoM and DCM →
/// desired VRP, CoM force and leg force, commanded to the whole-body controller (ch. 7).

#include <Eigen/Core>

#include "walkrun/core/plan.h"

namespace walkrun {

/// Output of the DCM tracking law (world frame, SI).
struct DcmTrackingCommand {
  Eigen::Vector3d vrp;        ///< v_des (5.59) (m)
  Eigen::Vector3d com_force;  ///< F_com,des (5.60) (N)
  Eigen::Vector3d leg_force;  ///< F_leg,des = F_com,des − F_g (5.61) (N)
};

/// The DCM tracking law: closed-loop error dynamics ė_ξ = −k_ξ e_ξ (5.57).
/// @param reference the plan sample at the current time (ξ_ref, v_ref)
/// @param com measured CoM x (m)
/// @param dcm measured DCM ξ = x + bẋ (m)
/// @param gain k_ξ > 0 (1/s)
/// @param constants m, g, b of the plan
/// @throws std::invalid_argument if gain is not positive and finite
[[nodiscard]] DcmTrackingCommand dcm_tracking(const PlanSample& reference, const Eigen::Vector3d& com,
                                              const Eigen::Vector3d& dcm, double gain, const PlanConstants& constants);

}  // namespace walkrun
