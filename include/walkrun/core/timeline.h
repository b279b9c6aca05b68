#pragma once
/// @file
/// The timeline of a scenario: its phases with their supports, the eCMP waypoints of each
/// walking sequence (ch. 6) and both feet's reference tracks (6.1). It is the first stage after
/// the validated Scenario; the planners read it and add the dynamics.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "walkrun/core/dcm_walking.h"
#include "walkrun/core/foot_trajectory.h"
#include "walkrun/core/scenario.h"

namespace walkrun {

/// One phase of the plan, [t0, t1] in plan time (s).
struct TimelinePhase {
  double t0 = 0.0;
  double t1 = 0.0;
  Gait gait = Gait::walk;
  PhaseKind kind = PhaseKind::double_support;
  std::vector<Eigen::Vector3d> support;  ///< sole centres in contact (m): 2 in double support, 1 in single support
  std::size_t sequence = 0;              ///< index of the scenario sequence the phase belongs to
  [[nodiscard]] double duration() const { return t1 - t0; }
};

/// The eCMP waypoints of one walking sequence and where its phases sit in the timeline.
/// Phase `first_phase + φ − 1` interpolates waypoints φ and φ + 1.
struct WalkingWaypoints {
  std::size_t first_phase = 0;
  WaypointMatrix ecmp;                      ///< N×3 eCMP waypoints r_ecmp,wp (m), ch. 6
  std::vector<Eigen::Index> computed_rows;  ///< rows computed by 5.2.5 (placeholders until the planner solves them)
};

/// Phases, waypoints and foot tracks of a scenario.
struct Timeline {
  std::vector<TimelinePhase> phases;
  std::vector<WalkingWaypoints> walks;
  FootTrack left_foot{Eigen::Vector3d::Zero()};
  FootTrack right_foot{Eigen::Vector3d::Zero()};
  [[nodiscard]] double duration() const { return phases.empty() ? 0.0 : phases.back().t1; }
};

/// Builds the timeline of a validated scenario.
///
/// Walking from standing to standing with footsteps f_1 … f_n (the swing foot's landing points):
/// the support feet are s_0 (the start foot that does not step first), s_1 = f_1, …, s_{n−1}.
/// eCMP waypoints: the standing point between the start feet, a computed waypoint (5.2.5), two
/// per support foot s_k (both at the sole centre, or heel_to_toe behind/ahead of it along the
/// step), a computed waypoint and the standing point between the final feet: N = 2n + 4.
/// Phases: transfer, transfer, then per s_k a single support T_SS (the other foot swings to f_{k+1})
/// followed by a double support T_DS (except after the last), then transfer, transfer.
/// @throws ScenarioError for a run sequence (not supported yet)
[[nodiscard]] Timeline build_timeline(const Scenario& scenario);

}  // namespace walkrun
