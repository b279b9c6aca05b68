#pragma once
/// @file
/// The vertical plan of a walk–run–walk scenario (thesis 5.1, Fig. 5.2): the vertical DCM of every walk
/// first (5.7)/(5.8), then a forward recursion over the sequences — walking CoM (5.9)–(5.11), the walk-to-run
/// stance (5.1), (5.4), (5.5), (5.13), the middle stances and flights of ch. 4, the run-to-walk stance (5.14)
/// with (5.3), (5.6), and the next walk's CoM from (5.2). Rest at both ends in z too (5.2.5): when the last walk
/// follows a run, its computed waypoint and the last stance are one coupled 6×6 linear system.

#include <Eigen/Core>
#include <vector>

#include "walkrun/core/dcm_walking.h"
#include "walkrun/core/running.h"
#include "walkrun/core/segment.h"
#include "walkrun/core/timeline.h"

namespace walkrun {

/// The vertical waypoints of one walk (world z, m), N each, and its transition phases.
struct WalkVertical {
  std::vector<WalkingPhase> phases;  ///< the N − 1 phases (linear VRP interpolation), built once for every stage
  Eigen::VectorXd vrp;  ///< v_z,wp: eCMP z + Δz_vrp (3.8), computed rows solved (5.51)/(5.52)
  Eigen::VectorXd dcm;  ///< ξ_z,wp (5.8)
  Eigen::VectorXd com;  ///< z_wp (5.9)
};

/// The vertical splines and flights of one run.
struct RunVertical {
  std::vector<VerticalStance> stances;  ///< p_z,i of stances 1 … N (Table 5.2)
  std::vector<double> apex_targets;     ///< z_apex,i,des of stances 1 … N−1 (4.10) (m)
  std::vector<double> flights;          ///< T_f,i of the flights after stances 1 … N−1 (s), (4.5)
};

/// The vertical plan: one entry per walk and per run, in timeline order.
struct VerticalPlan {
  std::vector<WalkVertical> walks;
  std::vector<RunVertical> runs;
};

/// The transition phases of a walk (linear VRP interpolation) from its timeline phases.
[[nodiscard]] std::vector<WalkingPhase> walking_phases(const Timeline& timeline, const WalkingWaypoints& walk,
                                                       double b);

/// Plans the vertical direction. The running parameters are the timeline's, per stance.
/// @throws PlanningError (naming the run's sequence and stance or flight) if an apex target is unreachable, a
///         stance would need a pulling leg force, a flight never reaches its touchdown height, or a computed
///         stand–walk waypoint is not determined
[[nodiscard]] VerticalPlan plan_vertical(const Timeline& timeline, const PlanConstants& constants);

}  // namespace walkrun
