#include <boost/test/unit_test.hpp>
#include <thread>
#include <vector>

#include "test_support.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {
Plan walk_plan() { return make_plan(load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml")); }
}  // namespace

BOOST_AUTO_TEST_CASE(clamps_to_standing_outside_the_plan) {
  const Plan plan = walk_plan();
  const PlanSample before = plan.evaluate(-1.0), start = plan.evaluate(0.0);
  const PlanSample after = plan.evaluate(plan.duration() + 5.0), end = plan.evaluate(plan.duration());
  BOOST_TEST((before.gait == Gait::stand && before.phase == PhaseKind::stand));
  BOOST_TEST((after.gait == Gait::stand && after.phase == PhaseKind::stand));
  BOOST_TEST((start.gait == Gait::walk));
  BOOST_TEST((before.com - start.com).norm() == 0.0);
  BOOST_TEST((after.com - end.com).norm() == 0.0);
  BOOST_TEST(before.t == -1.0);
}

BOOST_AUTO_TEST_CASE(a_boundary_time_belongs_to_the_later_phase) {
  const Plan plan = walk_plan();
  const double t = plan.phases()[2].t0;
  const PlanSample s = plan.evaluate(t);
  BOOST_TEST((s.phase == plan.phases()[2].kind));
  BOOST_TEST((s.com - plan.evaluate_in_phase(2, 0.0).com).norm() == 0.0);
  BOOST_CHECK_THROW((void)plan.evaluate_in_phase(plan.phases().size(), 0.0), std::out_of_range);
}

BOOST_AUTO_TEST_CASE(evaluation_is_thread_safe) {
  const Plan plan = walk_plan();
  const int n = 4000;
  std::vector<double> serial(n);
  for (int k = 0; k < n; ++k) serial[k] = plan.evaluate(plan.duration() * k / n).com.x();
  std::vector<std::vector<double>> parallel(4, std::vector<double>(n));
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      for (int k = 0; k < n; ++k) parallel[w][k] = plan.evaluate(plan.duration() * k / n).com.x();
    });
  for (auto& th : threads) th.join();
  for (int w = 0; w < 4; ++w) BOOST_TEST(parallel[w] == serial, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(rejects_inconsistent_phases) {
  const Plan plan = walk_plan();
  std::vector<PlanPhase> phases = plan.phases();
  phases[1].t0 += 0.01;
  BOOST_CHECK_THROW(Plan(plan.constants(), phases, plan.segments(), plan.left_foot(), plan.right_foot()),
                    std::invalid_argument);
  std::vector<Segment> fewer = plan.segments();
  fewer.pop_back();
  BOOST_CHECK_THROW(Plan(plan.constants(), plan.phases(), fewer, plan.left_foot(), plan.right_foot()),
                    std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(feet_follow_the_footsteps) {
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml");
  const Plan plan = make_plan(s);
  const PlanSample end = plan.evaluate(plan.duration());
  const auto& steps = s.sequences.back().footsteps;
  const Footstep& last = steps.back();
  const Footstep& before = steps[steps.size() - 2];
  const Eigen::Vector3d& l = last.foot == Foot::left ? end.left_foot.position : end.right_foot.position;
  const Eigen::Vector3d& r = last.foot == Foot::left ? end.right_foot.position : end.left_foot.position;
  BOOST_TEST((l - last.position).norm() == 0.0);
  BOOST_TEST((r - before.position).norm() == 0.0);
  // During every single support exactly one foot swings and it is not the support foot.
  for (std::size_t i = 0; i < plan.phases().size(); ++i) {
    if (plan.phases()[i].kind != PhaseKind::single_support) continue;
    const PlanSample m = plan.evaluate_in_phase(i, plan.phases()[i].duration() / 2);
    BOOST_TEST(m.left_foot.in_contact != m.right_foot.in_contact);
    const Eigen::Vector3d& stance = m.left_foot.in_contact ? m.left_foot.position : m.right_foot.position;
    BOOST_TEST((stance - plan.phases()[i].support[0]).norm() == 0.0);
  }
}
