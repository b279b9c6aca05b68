#include "walkrun/core/planner.h"

#include <cmath>
#include <vector>

#include "walkrun/core/check.h"

namespace walkrun {

PlanStages plan_stages(const Scenario& scenario, const PlannerOptions& options) {
  validate(scenario);
  PlanStages st;
  PlanConstants& c = st.constants;
  c.mass = scenario.robot.mass;
  c.gravity = scenario.robot.gravity;
  c.vrp_height = scenario.walking.vrp_height;
  c.b = std::sqrt(c.vrp_height / c.gravity);  // (3.5): Δz_vrp = b² g
  st.timeline = build_timeline(scenario);
  st.vertical = plan_vertical(st.timeline, c, scenario.running ? &*scenario.running : nullptr);
  std::vector<std::vector<double>> flights;
  flights.reserve(st.vertical.runs.size());
  for (const RunVertical& rv : st.vertical.runs) flights.push_back(rv.flights);
  set_flight_durations(st.timeline, flights);  // one O(phases) pass
  st.system = assemble_global_system(st.timeline, st.vertical, c);
  st.solution = solve_global_system(st.system, options.solver);
  return st;
}

Plan build_plan(const PlanStages& st) {
  const Timeline& tl = st.timeline;
  const GlobalLayout& L = st.system.layout;
  const GlobalSolution& sol = st.solution;
  const PlanConstants& c = st.constants;
  std::vector<Segment> segments;
  segments.reserve(tl.phases.size());
  auto point = [](const Eigen::RowVector2d& xy, double z) { return Eigen::RowVector3d(xy.x(), xy.y(), z); };
  for (std::size_t j = 0; j < tl.walks.size(); ++j) {
    const GlobalLayout::Walk& w = L.walks[j];
    const WalkVertical& v = st.vertical.walks[j];
    const std::vector<WalkingPhase>& phases = v.phases;
    // (5.54)/(5.55): each transition phase from its VRP, end DCM and start CoM waypoints.
    for (Eigen::Index k = 0; k + 1 < w.size; ++k)
      segments.emplace_back(WalkingSegment{phases[static_cast<std::size_t>(k)],
                                           point(sol.targets.row(w.vrp(k)), v.vrp(k)),
                                           point(sol.targets.row(w.vrp(k + 1)), v.vrp(k + 1)),
                                           point(sol.waypoints.row(w.dcm(k + 1)), v.dcm(k + 1)),
                                           point(sol.waypoints.row(w.com(k)), v.com(k))});
    if (j < tl.runs.size()) {
      const RunVertical& rv = st.vertical.runs[j];
      const double Ts = tl.phases[tl.runs[j].first_phase].duration();
      for (std::size_t i = 0; i < tl.runs[j].size(); ++i) {
        const Eigen::Matrix<double, 6, 2> P = stance_coefficients(st.system, sol, j, i);  // (5.56)
        const StanceSegment stance{P.col(0), P.col(1), rv.stances[i].coefficients};
        segments.emplace_back(stance);
        if (i + 1 < tl.runs[j].size()) {
          const SegmentState to = evaluate_segment(stance, c, Ts);
          segments.emplace_back(FlightSegment{to.com, to.com_velocity});  // (4.2)/(4.3)
        }
      }
    }
  }
  WALKRUN_CHECK(segments.size() == tl.phases.size(), "one segment per phase");
  return Plan(c, tl.phases, std::move(segments), build_foot_track(tl.phases, Foot::left, tl.start_left, tl.swing_height),
              build_foot_track(tl.phases, Foot::right, tl.start_right, tl.swing_height));
}

Plan make_plan(const Scenario& scenario, const PlannerOptions& options) {
  return build_plan(plan_stages(scenario, options));
}

}  // namespace walkrun
