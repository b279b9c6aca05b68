// Certificates: shipped scenarios pass every figure; a perturbed solution fails at the right boundary;
// support polygons and signed distances against hand-computed cases.
#include <boost/test/unit_test.hpp>

#include "test_support.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/verify/certificates.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(shipped_scenarios_are_certified) {
  for (const auto& file : test::shipped_scenarios()) {
    BOOST_TEST_CONTEXT(file.filename().string()) {
      const Scenario s = load_scenario(file);
      const PlanStages st = plan_stages(s);
      const Plan plan = build_plan(st);
      const Certificates c = certify(plan);
      BOOST_TEST(c.passed());
      BOOST_TEST(c.jumps.size() == 7 * (plan.phases().size() - 1));
      // 8 conditions per run, an apex per flight, a focus per stance, 4 rest figures at each end.
      std::size_t expected = 8;
      for (const RunningStances& rs : st.timeline.runs) expected += 8 + 2 * rs.size() - 1;
      BOOST_TEST(c.conditions.size() == expected);
      BOOST_TEST(c.feasibility.max_friction_ratio >= 0.0);
      BOOST_TEST(c.feasibility.max_friction_ratio < 1.0);  // a humanoid on a dry floor has μ ≈ 0.6–1
      BOOST_TEST(c.feasibility.computed_waypoints.size() == 2u);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_perturbed_waypoint_breaks_continuity_where_it_sits) {
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  PlanStages st = plan_stages(s);
  // Move the CoM waypoint x_4 of the first walk by 1 µm: phase 3 ends where it did, phase 4 starts 1 µm off and
  // ends δ_x,T·1 µm off (3.21), and phase 5 starts from the unperturbed x_5: CoM jumps at boundaries 3 and 4 only.
  const GlobalLayout::Walk& w = st.system.layout.walks.front();
  st.solution.waypoints(w.com(4), 0) += 1e-6;
  const Certificates c = certify(build_plan(st));
  BOOST_TEST(!c.passed());
  std::vector<std::string> failing;
  for (const CertifiedValue& f : c.jumps)
    if (f.name == "com" && !f.passed()) {
      failing.push_back(f.where.substr(0, f.where.find(" (")));
      // The perturbation itself; both sides are O(1) m values, so rounding is ≪ 1e-12 m.
      if (failing.size() == 1) BOOST_TEST(std::abs(f.value - 1e-6) <= 1e-12);
    }
  BOOST_TEST((failing == std::vector<std::string>{"boundary 3", "boundary 4"}));
}

BOOST_AUTO_TEST_CASE(certificates_read_the_robot_from_the_plan) {
  // A plan carries the sole it was planned for: the same trajectory with a sole half as long puts the heel-to-toe
  // eCMP (±4 cm on a 22 cm sole) nearer the edge of the smaller support polygon — the certificate sees it.
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis-heel-to-toe.yaml");
  const Plan plan = make_plan(s);
  PlanConstants small = plan.constants();
  small.foot_length *= 0.5;
  const Plan shrunk(small, plan.phases(), plan.segments(), plan.left_foot(), plan.right_foot());
  const double full = certify(plan).feasibility.min_ecmp_margin, half = certify(shrunk).feasibility.min_ecmp_margin;
  // Halving the length moves every sole edge 0.25·0.22 = 0.055 m in along x: the margin drops by at most that.
  BOOST_TEST(half < full);
  // 1e-12 m: the two margins are O(0.1 m) distances computed in double, each good to ≈ 1e-16 m.
  BOOST_TEST(full - half <= 0.25 * plan.constants().foot_length + 1e-12);
}

BOOST_AUTO_TEST_CASE(support_polygons_and_signed_distances) {
  // Two 0.2 × 0.1 soles at y = ±0.1: the hull is the rectangle [−0.1, 0.1] × [−0.15, 0.15].
  const std::vector<Eigen::Vector3d> feet = {{0, 0.1, 0}, {0, -0.1, 0}};
  const std::vector<Eigen::Vector2d> hull = support_polygon(feet, 0.2, 0.1);
  BOOST_TEST(hull.size() == 4u);
  BOOST_TEST(signed_distance_to_polygon({0, 0}, hull) == 0.1, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(signed_distance_to_polygon({0.05, 0.14}, hull) == 0.01, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(signed_distance_to_polygon({0.3, 0}, hull) == -0.2, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(signed_distance_to_polygon({0.4, 0.55}, hull) == -0.5, boost::test_tools::tolerance(1e-12));  // 3-4-5 corner
  // A diagonal stance: the hull of two offset soles has 6 vertices.
  BOOST_TEST(support_polygon({{0, 0.1, 0}, {0.3, -0.1, 0}}, 0.2, 0.1).size() == 6u);
}
