#pragma once
/// @file
/// The immutable result of planning: evaluable at any time, safe to share between threads.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "walkrun/core/dcm_walking.h"
#include "walkrun/core/foot_trajectory.h"
#include "walkrun/core/scenario.h"
#include "walkrun/core/segment.h"
#include "walkrun/core/timeline.h"

namespace walkrun {

/// The state of a plan at one time (world frame; SI units).
struct PlanSample {
  double t = 0.0;                                         ///< plan time (s)
  Gait gait = Gait::stand;
  PhaseKind phase = PhaseKind::stand;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< CoM position x (m)
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero(); ///< ẋ (m/s)
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();  ///< ẍ (m/s²)
  Eigen::Vector3d dcm = Eigen::Vector3d::Zero();          ///< ξ = x + b ẋ (m), (3.1)
  Eigen::Vector3d dcm_velocity = Eigen::Vector3d::Zero(); ///< ξ̇ (m/s)
  Eigen::Vector3d vrp = Eigen::Vector3d::Zero();          ///< v (m), (3.5)/(3.6)
  Eigen::Vector3d ecmp = Eigen::Vector3d::Zero();         ///< r_ecmp = v − [0 0 Δz_vrp]ᵀ (m), (3.5)
  Eigen::Vector3d leg_force = Eigen::Vector3d::Zero();    ///< F_leg = m/b² (x − r_ecmp) (N), (3.4)
  FootState left_foot;
  FootState right_foot;
};

/// A planned trajectory. Immutable; every method is const and thread-safe.
class Plan {
 public:
  /// @param constants physical constants
  /// @param phases the timeline's phases, contiguous from t = 0
  /// @param segments one per phase
  /// @param left_foot, right_foot foot tracks
  /// @throws std::invalid_argument if phases and segments differ in number or the phases are not contiguous
  Plan(PlanConstants constants, std::vector<TimelinePhase> phases, std::vector<Segment> segments, FootTrack left_foot,
       FootTrack right_foot);

  /// The state at plan time t (s); before 0 and after duration() the robot stands in the
  /// start/end state (gait and phase `stand`). At a phase boundary the later phase is used.
  [[nodiscard]] PlanSample evaluate(double t) const;
  /// The state in phase `index` at local time t_local ∈ [0, T] — evaluate both sides of a
  /// boundary exactly (left limit: phase i at its duration; right limit: phase i+1 at 0).
  /// @throws std::out_of_range if index is out of range
  [[nodiscard]] PlanSample evaluate_in_phase(std::size_t index, double t_local) const;

  [[nodiscard]] double duration() const { return phases_.back().t1; }
  [[nodiscard]] const PlanConstants& constants() const { return constants_; }
  [[nodiscard]] const std::vector<TimelinePhase>& phases() const { return phases_; }
  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }
  [[nodiscard]] const FootTrack& left_foot() const { return left_foot_; }
  [[nodiscard]] const FootTrack& right_foot() const { return right_foot_; }

 private:
  PlanConstants constants_;
  std::vector<TimelinePhase> phases_;
  std::vector<Segment> segments_;
  FootTrack left_foot_, right_foot_;
};

}  // namespace walkrun
