#include "walkrun/core/planner.h"

#include <cmath>
#include <vector>

#include "walkrun/core/check.h"
#include "walkrun/core/timeline.h"

namespace walkrun {

Plan make_plan(const Scenario& scenario) {
  validate(scenario);
  Timeline tl = build_timeline(scenario);

  PlanConstants c;
  c.mass = scenario.robot.mass;
  c.gravity = scenario.robot.gravity;
  c.vrp_height = scenario.walking.vrp_height;
  c.b = std::sqrt(c.vrp_height / c.gravity);  // (3.5): Δz_vrp = b² g

  std::vector<Segment> segments;
  segments.reserve(tl.phases.size());
  for (const WalkingWaypoints& walk : tl.walks) {
    const Eigen::Index n = walk.ecmp.rows();
    std::vector<WalkingPhase> phases;
    phases.reserve(static_cast<std::size_t>(n - 1));
    for (Eigen::Index p = 0; p + 1 < n; ++p)
      phases.push_back(WalkingPhase::linear(tl.phases[walk.first_phase + static_cast<std::size_t>(p)].duration(), c.b));

    WaypointMatrix vrp = walk.ecmp;
    vrp.col(2).array() += c.vrp_height;  // (3.8)
    WALKRUN_CHECK(walk.computed_rows.size() == 2, "a standing-to-standing walk has two computed waypoints");
    vrp = solve_rest_waypoints(phases, vrp, walk.computed_rows[0], walk.computed_rows[1]);  // (5.48)–(5.53)
    const WaypointMatrix dcm = dcm_waypoints(phases, vrp, vrp.row(n - 1));  // (3.25)/(3.27)
    const WaypointMatrix com = com_waypoints(phases, vrp, dcm, vrp.row(0));  // (3.30)/(3.33)
    for (Eigen::Index p = 0; p + 1 < n; ++p)
      segments.emplace_back(WalkingSegment{phases[static_cast<std::size_t>(p)], vrp.row(p), vrp.row(p + 1),
                                           dcm.row(p + 1), com.row(p)});
  }
  WALKRUN_CHECK(segments.size() == tl.phases.size(), "one segment per phase");
  return Plan(c, std::move(tl.phases), std::move(segments), std::move(tl.left_foot), std::move(tl.right_foot));
}

}  // namespace walkrun
