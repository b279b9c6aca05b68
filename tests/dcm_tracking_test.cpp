#include <boost/test/unit_test.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "walkrun/core/dcm_tracking.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(closed_loop_error_decays_at_the_gain) {
  const Plan plan = make_plan(load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml"));
  const PlanConstants& c = plan.constants();
  std::mt19937 rng(557);
  std::uniform_real_distribution<double> u(-0.05, 0.05), t(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const PlanSample ref = plan.evaluate(t(rng) * plan.duration());
    const Eigen::Vector3d e(u(rng), u(rng), u(rng)), x = ref.com + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double k = 1.0 + 10.0 * t(rng);
    const DcmTrackingCommand cmd = dcm_tracking(ref, x, ref.dcm + e, k, c);
    // Independent route: the DCM dynamics (3.7) under the commanded VRP must give ė = −k e (5.57).
    // Both sides are O(1 m/s) combinations of a few O(1 m) terms divided by b ≈ 0.3 s: rounding ≈ 1e-15.
    const Eigen::Vector3d dcm_rate = (ref.dcm + e - cmd.vrp) / c.b;
    BOOST_TEST((dcm_rate - ref.dcm_velocity + k * e).cwiseAbs().maxCoeff() <= 1e-12);
    // Leg force = m ẍ_des − F_g, with ẍ_des from (3.6); forces ≈ 1e3 N, so rounding ≈ 1e-13 N.
    const Eigen::Vector3d acc = (x - cmd.vrp) / (c.b * c.b);
    BOOST_TEST((cmd.leg_force - c.mass * (acc + Eigen::Vector3d(0, 0, c.gravity))).cwiseAbs().maxCoeff() <= 1e-9);
  }
  // On the reference the command is the plan's own leg force (same formula route up to rounding, relative).
  const PlanSample ref = plan.evaluate(0.4 * plan.duration());
  const DcmTrackingCommand cmd = dcm_tracking(ref, ref.com, ref.dcm, 3.0, c);
  BOOST_TEST((cmd.leg_force - ref.leg_force).norm() <= 1e-9 * ref.leg_force.norm());
  BOOST_CHECK_THROW((void)dcm_tracking(ref, ref.com, ref.dcm, 0.0, c), std::invalid_argument);
}
