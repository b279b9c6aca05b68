#pragma once
/// @file
/// The timeline of a scenario: its phases with their supports, the eCMP waypoints of each walking
/// sequence, the stance feet and focus points of each running sequence (ch. 6, 8), and the foot
/// tracks (6.1). It is the first stage after the validated Scenario; the planners read it and add the
/// dynamics. Flight durations follow from the vertical plan (4.5): the timeline holds them as zero until
/// set_flight_durations() fills them in.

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
  std::vector<Eigen::Vector3d> support;  ///< sole centres in contact (m): 2 in double support, 1 in single support/stance
  std::vector<Foot> support_feet;        ///< which foot each `support` entry is
  std::size_t sequence = 0;              ///< index of the scenario sequence the phase belongs to
  [[nodiscard]] double duration() const { return t1 - t0; }
};

/// The eCMP waypoints of one walking sequence and where its phases sit in the timeline.
/// Phase `first_phase + φ − 1` interpolates waypoints φ and φ + 1.
struct WalkingWaypoints {
  std::size_t sequence = 0;
  std::size_t first_phase = 0;
  WaypointMatrix ecmp;                      ///< N×3 eCMP waypoints r_ecmp,wp (m), ch. 6
  std::vector<Eigen::Index> computed_rows;  ///< rows computed by 5.2.5 (placeholders until the planner solves them)
  bool starts_standing = true;              ///< the first walk: rows 0, 1 are the standing and a computed waypoint
  bool ends_standing = true;                ///< the last walk: rows N−2, N−1 are a computed and the standing waypoint
  [[nodiscard]] Eigen::Index size() const { return ecmp.rows(); }
};

/// The stances of one running sequence between two walks (ch. 5): stance 1 is the walk-to-run stance on the
/// previous walk's last support foot, stances 2 … N−1 land on the run's footsteps, stance N (run-to-walk) on
/// the next walk's first footstep. Stance i is phase `first_phase + 2(i − 1)`, its flight the phase after
/// (none after stance N: the walk follows at once, T_f,N = 0).
struct RunningStances {
  std::size_t sequence = 0;
  std::size_t first_phase = 0;
  std::vector<Eigen::Vector3d> feet;   ///< sole centre of each stance foot (m); z is the stance's floor
  std::vector<Foot> sides;             ///< which foot each stance is on
  /// Leg-force focus point of each stance (m): the previous walk's last and the next walk's first eCMP
  /// waypoint for the transition stances, `focus_depth` below the sole centre otherwise.
  std::vector<Eigen::Vector3d> focus;
  [[nodiscard]] std::size_t size() const { return feet.size(); }
};

/// Phases, waypoints and stances of a scenario, in sequence order: walks[0], runs[0], walks[1], … .
struct Timeline {
  std::vector<TimelinePhase> phases;
  std::vector<WalkingWaypoints> walks;
  std::vector<RunningStances> runs;
  Eigen::Vector3d start_left = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_right = Eigen::Vector3d::Zero();
  double swing_height = 0.08;  ///< swing apex above the higher foothold (m)
  [[nodiscard]] double duration() const { return phases.empty() ? 0.0 : phases.back().t1; }
};

/// Builds the timeline of a validated scenario.
///
/// A walk with footsteps f_1 … f_n has the support feet: s_0 (the start foot that does not step first) if it
/// starts standing; f_1 … f_{n−1}; and f_n if a run follows. Each support has a single support phase (the
/// other foot swings to its next foothold) with a double support between consecutive supports. T_SS is
/// shortened by T_s on the last support before a run (8.1) and on the first after a run (8.2). eCMP waypoints:
/// two per support foot (at the sole centre, or heel_to_toe behind/ahead of it along the swing foot's step);
/// a walk that starts standing begins with the standing point between the feet and a computed waypoint
/// (5.2.5), separated by two `transfer` phases; one that ends standing ends likewise.
/// A run with footsteps r_1 … r_m has N = m + 2 stances: the previous walk's last support, r_1 … r_m, and the
/// next walk's f_1, with a flight after each but the last.
/// @throws ScenarioError for a walk between runs whose single support cannot be shortened twice
///         (T_SS ≤ 2T_s with one footstep) or once (T_SS ≤ T_s), and a final walk after a run with one footstep
[[nodiscard]] Timeline build_timeline(const Scenario& scenario);

/// Sets the flight durations T_f,i (s) of run `run` (N − 1 of them) and shifts every later phase. O(phases).
/// @throws std::invalid_argument if the run index or the count is wrong or a duration is negative or not finite
void set_flight_durations(Timeline& timeline, std::size_t run, const std::vector<double>& durations);
/// Sets the flight durations of every run at once (`per_run[r]` for run r): one O(phases) pass however many runs
/// there are (the per-run form called for each run would be quadratic in the plan's length).
/// @throws std::invalid_argument as the per-run form, or if per_run.size() differs from the number of runs
void set_flight_durations(Timeline& timeline, const std::vector<std::vector<double>>& per_run);

/// The reference track of one foot (6.5) over the given phases: the foot stands where it is in contact and
/// swings (Table 6.1) from the end of one contact phase to the start of the next, with its apex
/// `swing_height` above the higher foothold.
[[nodiscard]] FootTrack build_foot_track(const std::vector<TimelinePhase>& phases, Foot foot,
                                         const Eigen::Vector3d& start, double swing_height);

}  // namespace walkrun
