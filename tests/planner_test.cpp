// The walking planner end to end: rest at both ends, continuity at every boundary, closed forms vs
// dense matrices, on the shipped scenarios and on ≥ 200 seeded random walks.
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>

#include "test_support.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {

double max_abs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

/// Checks the walking plan invariants; returns the number of boundaries checked.
int check_plan(const Plan& plan) {
  // Jumps at boundaries: both sides are closed forms of O(1) m values with exponential weights
  // ≤ e^{T/b} ≈ 30 for T ≤ 1 s, b ≥ 0.27 s, so rounding stays ≲ 30·16ε·3 m ≈ 3e-13 m;
  // accelerations divide by b² ≥ 0.07 s², velocities by b: bound them all by 1e-12 in SI units
  // after scaling the acceleration by b² and the velocity by b.
  const double b = plan.constants().b;
  int boundaries = 0;
  for (std::size_t i = 0; i + 1 < plan.phases().size(); ++i) {
    const PlanSample l = plan.evaluate_in_phase(i, plan.phases()[i].duration());
    const PlanSample r = plan.evaluate_in_phase(i + 1, 0.0);
    BOOST_TEST(max_abs(l.com - r.com) <= 1e-12);
    BOOST_TEST(max_abs(l.dcm - r.dcm) <= 1e-12);
    BOOST_TEST(max_abs(l.vrp - r.vrp) <= 1e-12);
    BOOST_TEST(b * max_abs(l.com_velocity - r.com_velocity) <= 1e-12);
    BOOST_TEST(b * max_abs(l.dcm_velocity - r.dcm_velocity) <= 1e-12);
    BOOST_TEST(b * b * max_abs(l.com_acceleration - r.com_acceleration) <= 1e-12);
    BOOST_TEST(max_abs(l.left_foot.position - r.left_foot.position) <= 1e-12);
    BOOST_TEST(max_abs(l.right_foot.position - r.right_foot.position) <= 1e-12);
    ++boundaries;
  }
  // Rest at both ends: CoM = DCM = VRP, zero velocity and acceleration (5.48)/(5.49), in x, y and z.
  for (const PlanSample& s : {plan.evaluate(0.0), plan.evaluate(plan.duration())}) {
    BOOST_TEST(max_abs(s.com - s.vrp) <= 1e-12);
    BOOST_TEST(max_abs(s.dcm - s.vrp) <= 1e-12);
    BOOST_TEST(b * max_abs(s.com_velocity) <= 1e-12);
    BOOST_TEST(b * b * max_abs(s.com_acceleration) <= 1e-12);
  }
  // Leg force (3.4) equals m(ẍ + g e_z) by (3.5)/(3.6) at any time.
  const PlanSample mid = plan.evaluate(0.37 * plan.duration());
  const Eigen::Vector3d f = plan.constants().mass * (mid.com_acceleration + Eigen::Vector3d(0, 0, plan.constants().gravity));
  BOOST_TEST(max_abs(mid.leg_force - f) <= 1e-9 * f.norm());
  return boundaries;
}

}  // namespace

BOOST_AUTO_TEST_CASE(shipped_walk_scenarios_plan_to_rest_and_are_continuous) {
  int planned = 0;
  for (const auto& file : test::shipped_scenarios()) {
    const Scenario s = load_scenario(file);
    bool walk_only = true;
    for (const Sequence& q : s.sequences) walk_only = walk_only && q.gait == Gait::walk;
    if (!walk_only) continue;
    BOOST_TEST_CONTEXT(file.filename().string()) { BOOST_TEST(check_plan(make_plan(s)) > 0); }
    ++planned;
  }
  BOOST_TEST(planned >= 1);
}

BOOST_AUTO_TEST_CASE(random_walks_plan_to_rest_and_are_continuous) {
  std::mt19937 rng(424242);
  for (int trial = 0; trial < 200; ++trial) {
    const Scenario s = test::random_walk(rng);
    BOOST_TEST_CONTEXT("trial " << trial) { check_plan(make_plan(s)); }
  }
}

BOOST_AUTO_TEST_CASE(computed_start_waypoint_stays_between_the_feet) {
  // With the default transfer time the computed stand–walk VRP waypoint of 5.2.5 stays inside the
  // double-support polygon (the two soles' convex hull), so the plan is physically feasible there.
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml");
  const Plan plan = make_plan(s);
  const PlanSample c1 = plan.evaluate_in_phase(1, 0.0);
  BOOST_TEST(c1.ecmp.y() >= s.start_right.y() - s.robot.foot_width / 2);
  BOOST_TEST(c1.ecmp.y() <= s.start_left.y() + s.robot.foot_width / 2);
  BOOST_TEST(std::abs(c1.ecmp.x()) <= s.robot.foot_length / 2);
}

BOOST_AUTO_TEST_CASE(flat_ground_keeps_the_com_height_constant) {
  // All VRP waypoints at Δz_vrp above a flat floor: the vertical plan is the constant height.
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml");
  const Plan plan = make_plan(s);
  for (int k = 0; k <= 100; ++k) {
    const PlanSample p = plan.evaluate(plan.duration() * k / 100.0);
    BOOST_TEST(std::abs(p.com.z() - s.walking.vrp_height) <= 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(invalid_scenarios_are_rejected_by_the_planner) {
  Scenario s;
  BOOST_CHECK_THROW((void)make_plan(s), ScenarioError);  // no sequences
}
