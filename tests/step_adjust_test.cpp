// Step adjustment in walking (walkrun/core/step_adjust.h, docs/replanning.md): the predicted touchdown error is the
// DCM ODE integrated with the planned VRP; the plan's own state moves nothing; after a push the adjusted footstep
// keeps the replanned VRP on the stance sole where the replan alone pushes it off; the limits hold; bad options throw.
#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "walkrun/core/planner.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/step_adjust.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {

const Scenario& thesis() {
  static const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  return s;
}

/// The middle of the n-th walking single support of a plan (plan time, s).
double mid_single_support(const Plan& plan, int n) {
  for (const PlanPhase& p : plan.phases())
    if (p.gait == Gait::walk && p.kind == PhaseKind::single_support && n-- == 0) return 0.5 * (p.t0 + p.t1);
  BOOST_FAIL("no such single support");
  return 0.0;
}

/// The plan's state at t with its DCM moved by `dcm_error` (through the velocity: ξ = x + b ẋ).
MeasuredState pushed(const Plan& plan, double t, const Eigen::Vector2d& dcm_error) {
  const PlanSample s = plan.evaluate(t);
  MeasuredState m{t, s.com, s.com_velocity};
  m.com_velocity.head<2>() += dcm_error / plan.constants().b;
  return m;
}

/// The largest horizontal distance of the plan's VRP from `sole` over [t0, t1] (m).
double vrp_excursion(const Plan& plan, double t0, double t1, const Eigen::Vector3d& sole) {
  double worst = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t = t0 + (t1 - t0) * k / 200.0;
    worst = std::max(worst, (plan.evaluate(t).vrp - sole).head<2>().norm());
  }
  return worst;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_predicted_touchdown_error_is_the_dcm_ode_integrated_with_the_planned_vrp) {
  // e_T = e(t) exp((T − t)/b) claims the DCM at touchdown when the VRP keeps to its plan. The other route: RK4 on
  // ξ̇ = (ξ − v_ref(t))/b (3.7) from the measured DCM to T with the plan's own VRP, minus the plan's ξ_ref(T).
  // 1e-9 m: RK4 at h = 1e-4 s has a local error ~ (h/b)⁵ e-scaled over ≤ 6000 steps, below 1e-12 m here; the plan's
  // ξ_ref itself solves (3.7) to ~1e-13 (tests/dcm_walking_test.cpp).
  const Plan plan = make_plan(thesis());
  const double b = plan.constants().b;
  StepAdjustmentOptions o;
  o.deadband = 0.0;
  o.max_shift = o.max_reach = 10.0;  // no limit acts
  o.min_width = 1e-6;
  for (int n = 0; n < 3; ++n) {
    const double t = mid_single_support(plan, n);
    const Eigen::Vector2d e0(0.02, -0.01);
    const MeasuredState m = pushed(plan, t, e0);
    const std::optional<StepAdjustment> a = adjust_next_footstep(thesis(), plan, m, o);
    BOOST_TEST_REQUIRE(a.has_value());
    BOOST_TEST(!a->clamped);
    Eigen::Vector3d xi = m.com + b * m.com_velocity;
    const double T = a->touchdown;
    const int steps = static_cast<int>(std::ceil((T - t) / 1e-4));
    const double h = (T - t) / steps;
    auto f = [&](double s, const Eigen::Vector3d& x) { return ((x - plan.evaluate(s).vrp) / b).eval(); };
    for (int k = 0; k < steps; ++k) {
      const double s = t + k * h;
      const Eigen::Vector3d k1 = f(s, xi), k2 = f(s + h / 2, xi + h / 2 * k1), k3 = f(s + h / 2, xi + h / 2 * k2),
                            k4 = f(s + h, xi + h * k3);
      xi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Eigen::Vector2d ode = xi.head<2>() - plan.evaluate(T - 1e-12).dcm.head<2>();  // ξ_ref is continuous at T
    BOOST_TEST((a->predicted_error - ode).norm() < 1e-9);
    BOOST_TEST(a->predicted_error.norm() > 2.0 * e0.norm());  // it grew: T − t = T_SS/2 = 0.3 s ≈ 1 b
    // Unclamped, the adjusted scenario's own plan has the measured DCM at t: the planner is affine in the footholds,
    // so the gain read from a 1 m move is exact up to rounding (1e-9 m: the global solve's residual ~1e-15 relative
    // on coordinates of ~10 m, times the 1/g ≈ 3 amplification).
    const Eigen::Vector2d measured = (m.com + b * m.com_velocity).head<2>();
    BOOST_TEST((make_plan(a->scenario).evaluate(t).dcm.head<2>() - measured).norm() < 1e-9);
    // The later footholds stay, so the gain is below the capture-point rule's exp(−(T − t)/b) (that of moving them all).
    BOOST_TEST(a->gain > 0.0);
    BOOST_TEST(a->gain < std::exp(-(T - t) / b));
    BOOST_TEST_MESSAGE("gain " << a->gain << " against exp(-(T - t)/b) = " << std::exp(-(T - t) / b));
  }
}

BOOST_AUTO_TEST_CASE(the_plans_own_state_moves_no_footstep_and_other_phases_are_left_alone) {
  const Plan plan = make_plan(thesis());
  int single_supports = 0;
  for (double t = 0.0; t < plan.duration(); t += 0.01) {
    const PlanSample s = plan.evaluate(t);
    const std::optional<StepAdjustment> a = adjust_next_footstep(thesis(), plan, {t, s.com, s.com_velocity});
    BOOST_TEST(!a.has_value());  // the plan's own DCM: e = 0 ≤ deadband
    single_supports += s.gait == Gait::walk && s.phase == PhaseKind::single_support;
  }
  BOOST_TEST(single_supports > 100);
  // Outside a walking single support even a large error moves nothing (running and double supports: not adjusted).
  for (const PlanPhase& p : plan.phases()) {
    if (p.gait == Gait::walk && p.kind == PhaseKind::single_support) continue;
    const double t = 0.5 * (p.t0 + p.t1);
    BOOST_TEST(!adjust_next_footstep(thesis(), plan, pushed(plan, t, Eigen::Vector2d(0.1, 0.1))).has_value());
  }
}

BOOST_AUTO_TEST_CASE(after_a_push_the_adjusted_footstep_keeps_the_replanned_vrp_on_the_stance_sole) {
  // The reason for moving a footstep: a replan from a pushed state with the footsteps kept matches the measured DCM
  // by moving the free VRP target of the current single support (docs/replanning.md), off the stance sole (half
  // length 0.11 m) for a push of 6 cm DCM error; replanned on the adjusted footstep (0.22 m, within the limits), the
  // VRP stays at the sole centre, where the plan had it.
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  const auto in_phase = std::find_if(plan.phases().begin(), plan.phases().end(),
                                     [&](const PlanPhase& p) { return p.t0 <= t && t < p.t1; });
  BOOST_TEST_REQUIRE((in_phase != plan.phases().end()));
  const PlanPhase& phase = *in_phase;
  const Eigen::Vector3d sole = phase.support.front();
  const MeasuredState m = pushed(plan, t, Eigen::Vector2d(0.06, 0.0));
  Replanner kept(thesis());
  const double off_kept = vrp_excursion(kept.replan(m), t, phase.t1, sole);
  const std::optional<StepAdjustment> a = adjust_next_footstep(thesis(), plan, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST(!a->clamped);
  Replanner adjusted(a->scenario);
  const Plan replanned = adjusted.replan(m);
  const double off_adjusted = vrp_excursion(replanned, t, phase.t1, sole);
  const double off_nominal = vrp_excursion(plan, t, phase.t1, sole);
  BOOST_TEST_MESSAGE("VRP off the stance sole centre: nominal " << off_nominal << " m, footsteps kept " << off_kept
                                                                << " m, adjusted " << off_adjusted << " m");
  BOOST_TEST(off_kept > 0.11);  // off the sole
  // The adjusted plan's DCM at t is the measured one (to 1e-9 m, the first test), so the replan moves its free target
  // only by that residual times the replan system's amplification (condition ≤ 3.3e3, replan.h): ≤ 1e-5 m. The VRP
  // stays at the sole centre, where the nominal plan has it (off_nominal = 0: thesis.yaml's eCMPs are the centres).
  BOOST_TEST(off_adjusted < 1e-5 + off_nominal);
  // And the moved footstep is where the new plan lands: its foothold is the nominal one plus the shift.
  const Eigen::Vector3d nominal = thesis().sequences[a->sequence].footsteps[a->footstep].position;
  const PlanSample after = replanned.evaluate(a->touchdown + 1e-6);
  const bool left = thesis().sequences[a->sequence].footsteps[a->footstep].foot == Foot::left;
  BOOST_TEST(((left ? after.left_foot : after.right_foot).position.head<2>() - nominal.head<2>() - a->shift).norm() <
             1e-9);
}

BOOST_AUTO_TEST_CASE(the_limits_hold) {
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  StepAdjustmentOptions o;
  // A huge forward error: the shift is cut to max_shift.
  const std::optional<StepAdjustment> far = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.5, 0.0}), o);
  BOOST_TEST_REQUIRE(far.has_value());
  BOOST_TEST(far->clamped);
  BOOST_TEST(far->shift.norm() <= o.max_shift + 1e-12);
  // An error toward the stance side: the foothold stops min_width from the stance sole's centre line.
  const PlanSample s = plan.evaluate(t);
  const Footstep& step = thesis().sequences[far->sequence].footsteps[far->footstep];
  const FootState& stance = step.foot == Foot::left ? s.right_foot : s.left_foot;
  const double side = step.foot == Foot::left ? 1.0 : -1.0;
  const std::optional<StepAdjustment> cross =
      adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.0, -side * 0.2}), o);
  BOOST_TEST_REQUIRE(cross.has_value());
  BOOST_TEST(cross->clamped);
  const Eigen::Vector2d foothold = step.position.head<2>() + cross->shift;
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-stance.yaw) * (foothold - stance.position.head<2>());
  BOOST_TEST(std::abs(side * d.y() - o.min_width) < 1e-12);
  // No adjustment within min_time_after_liftoff of the lift-off or min_time_left of the touchdown; just outside both
  // windows the same error is adjusted for.
  const auto phase = std::find_if(plan.phases().begin(), plan.phases().end(),
                                  [&](const PlanPhase& p) { return p.t0 <= t && t < p.t1; });
  BOOST_TEST_REQUIRE((phase != plan.phases().end()));
  for (const auto& [at, adjusted] :
       {std::pair{phase->t0 + 0.9 * o.min_time_after_liftoff, false}, std::pair{phase->t0 + 1.1 * o.min_time_after_liftoff, true},
        std::pair{phase->t1 - 0.9 * o.min_time_left, false}, std::pair{phase->t1 - 1.1 * o.min_time_left, true}})
    BOOST_TEST(adjust_next_footstep(thesis(), plan, pushed(plan, at, {0.05, 0.0}), o).has_value() == adjusted,
               "at " << at - phase->t0 << " s into the single support");
  // The adjusted scenarios are valid and plan.
  BOOST_CHECK_NO_THROW((void)make_plan(far->scenario));
  BOOST_CHECK_NO_THROW((void)make_plan(cross->scenario));
}

BOOST_AUTO_TEST_CASE(bad_options_and_states_throw_naming_them) {
  const Plan plan = make_plan(thesis());
  const MeasuredState m = pushed(plan, mid_single_support(plan, 0), {0.02, 0.0});
  StepAdjustmentOptions o;
  o.max_shift = -1.0;
  try {
    (void)adjust_next_footstep(thesis(), plan, m, o);
    BOOST_FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("max_shift: expected a positive finite length or time, got -1") !=
               std::string::npos);
  }
  MeasuredState late = m;
  late.time = plan.duration();
  BOOST_CHECK_THROW((void)adjust_next_footstep(thesis(), plan, late), std::invalid_argument);
  Scenario fewer = thesis();
  fewer.sequences.back().footsteps.pop_back();
  BOOST_CHECK_THROW((void)adjust_next_footstep(fewer, plan, m), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_reused_step_adjuster_equals_the_one_shot_and_plans_each_gain_once) {
  // The StepAdjuster caches one gain plan per footstep (g(t) does not depend on the foothold); the one-shot
  // adjust_next_footstep plans both again at every call. Same arithmetic on the same plans: equal bit for bit, over
  // every walking single support of thesis.yaml, with a 3 cm DCM error that each of them adjusts for.
  const Plan plan = make_plan(thesis());
  StepAdjuster adjuster(thesis());
  BOOST_TEST(adjuster.gain_plans() == 0u);
  int adjusted = 0;
  std::size_t single_supports = 0;
  for (const PlanPhase& p : plan.phases()) {
    if (p.gait != Gait::walk || p.kind != PhaseKind::single_support) continue;
    ++single_supports;
    for (double f : {0.2, 0.4, 0.6}) {
      const MeasuredState m = pushed(plan, p.t0 + f * p.duration(), {0.03, -0.01});
      const std::optional<StepAdjustment> a = adjuster.adjust(plan, m);
      const std::optional<StepAdjustment> b = adjust_next_footstep(thesis(), plan, m);
      BOOST_TEST_REQUIRE(a.has_value() == b.has_value());
      if (!a) continue;
      ++adjusted;
      BOOST_TEST(a->sequence == b->sequence);
      BOOST_TEST(a->footstep == b->footstep);
      BOOST_TEST(a->gain == b->gain);
      BOOST_TEST((a->shift.array() == b->shift.array()).all());
    }
  }
  // The last single support of each walk before a run lands on the run's first footstep, a running touchdown, and
  // is not adjusted: one per run.
  const auto runs = static_cast<std::size_t>(std::count_if(thesis().sequences.begin(), thesis().sequences.end(),
                                                           [](const Sequence& s) { return s.gait == Gait::run; }));
  BOOST_TEST(runs == 2u);
  BOOST_TEST(adjusted == 3 * static_cast<int>(single_supports - runs));
  BOOST_TEST(adjuster.gain_plans() == single_supports - runs);  // one per walking footstep adjusted
}
