// Step adjustment in walking (walkrun/core/step_adjust.h, docs/replanning.md): the predicted touchdown error is the
// DCM ODE integrated with the planned VRP; the plan's own state moves nothing; after a push the adjusted footstep
// keeps the replanned VRP on the stance sole where the replan alone pushes it off; the limits hold; bad options throw.
#include <boost/test/unit_test.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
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

/// The phase of the plan that `t` falls in (t₀ ≤ t < t₁); the test fails without one.
const PlanPhase* phase_at(const Plan& plan, double t) {
  for (const PlanPhase& p : plan.phases())
    if (p.t0 <= t && t < p.t1) return &p;
  BOOST_FAIL("no phase at t = " << t << " s");
  return nullptr;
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

/// The DCM error at T by the other route: RK4 on ξ̇ = (ξ − v_ref(t))/b (3.7) from the measured DCM at m.time to T with
/// the plan's own VRP, minus the plan's ξ_ref(T).
Eigen::Vector2d touchdown_error_by_ode(const Plan& plan, const MeasuredState& m, double T) {
  const double b = plan.constants().b, t = m.time;
  Eigen::Vector3d xi = m.com + b * m.com_velocity;
  const int steps = static_cast<int>(std::ceil((T - t) / 1e-4));
  const double h = (T - t) / steps;
  auto f = [&](double s, const Eigen::Vector3d& x) { return ((x - plan.evaluate(s).vrp) / b).eval(); };
  for (int k = 0; k < steps; ++k) {
    const double s = t + k * h;
    const Eigen::Vector3d k1 = f(s, xi), k2 = f(s + h / 2, xi + h / 2 * k1), k3 = f(s + h / 2, xi + h / 2 * k2),
                          k4 = f(s + h, xi + h * k3);
    xi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return xi.head<2>() - plan.evaluate(T - 1e-12).dcm.head<2>();  // ξ_ref is continuous at T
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
    const double T = a->touchdown;
    const Eigen::Vector2d ode = touchdown_error_by_ode(plan, m, T);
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
  const PlanPhase& phase = *phase_at(plan, t);
  const Eigen::Vector3d sole = phase.support.front();
  const MeasuredState m = pushed(plan, t, Eigen::Vector2d(0.06, 0.0));
  Replanner kept(thesis());
  const double off_kept = vrp_excursion(kept.replan(m), t, phase.t1, sole);
  StepAdjustmentOptions o;
  o.limit_leg_reach = false;  // the stance sole's limits only: the leg reach cuts this 0.22 m move (the next tests)
  const std::optional<StepAdjustment> a = adjust_next_footstep(thesis(), plan, m, o);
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

namespace {

/// Whether the plan's eCMP leaves the sole of the single support `phase` somewhere in [t, phase.t1), sampled at 400
/// points (the other route to StepAdjuster::ecmp_leaves_sole, which reads only the two ends): the sole's rectangle
/// in its own frame, shrunk by the support margin.
bool ecmp_off_sole_sampled(const Plan& plan, const PlanPhase& phase, double t) {
  const PlanConstants& c = plan.constants();
  const Eigen::Vector2d axis(std::cos(phase.support_yaw.front()), std::sin(phase.support_yaw.front()));
  const Eigen::Vector2d across(-axis.y(), axis.x());
  for (int k = 0; k < 400; ++k) {
    const double s = t + (phase.t1 - 1e-6 - t) * k / 399.0;
    const Eigen::Vector2d d = plan.evaluate(s).ecmp.head<2>() - phase.support.front().head<2>();
    if (std::abs(d.dot(axis)) > 0.5 * c.foot_length - c.support_margin + 1e-9 ||
        std::abs(d.dot(across)) > 0.5 * c.foot_width - c.support_margin + 1e-9)
      return true;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(with_replanning_a_footstep_moves_once_the_replanned_ecmp_leaves_the_sole_and_takes_the_whole_error) {
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  const PlanPhase* const in_phase = phase_at(plan, t);
  StepAdjustmentOptions o;
  o.max_shift = 0.5;  // no limit acts on the moves below (≈ 0.26 m)
  o.max_reach = 1.0;
  o.limit_leg_reach = false;
  StepAdjuster adjuster(thesis(), o);
  // A small error (1.5 cm of DCM, 0.3 s before touchdown): the replan's eCMP stays on the sole, so nothing moves —
  // where the error alone (against the plan without replans) would move the footstep.
  const MeasuredState small = pushed(plan, t, {0.015, 0.0});
  Replanner replanner(thesis());
  const Plan followed_small = replanner.replan(small);
  BOOST_TEST(!ecmp_off_sole_sampled(followed_small, *in_phase, t));
  BOOST_TEST(!StepAdjuster::ecmp_leaves_sole(followed_small, t));
  BOOST_TEST(adjuster.adjust(plan, small).has_value());
  BOOST_TEST(!adjuster.adjust(followed_small, plan, small).has_value());
  // The closed loop's case: earlier replans took 6.5 cm of a 7 cm error into the free VRP (its eCMP 0.13 m ahead of
  // the sole centre at the phase end, past the shrunk half-length 0.10 m; 5 cm would put it at 0.097 m, still on);
  // against that reference the error is 0.5 cm and the two-argument law moves the footstep by 0.5 cm's worth.
  // Against the plan without replans the move answers the whole 7 cm: its share s of the full move e/g (the
  // two-argument law's on the unreplanned plan, unclamped) brings the eCMP back to the sole's edge.
  const Plan followed = replanner.replan(pushed(plan, t, {0.065, 0.0}));
  const MeasuredState big = pushed(plan, t, {0.07, 0.0});
  BOOST_TEST(ecmp_off_sole_sampled(followed, *in_phase, t));
  BOOST_TEST(StepAdjuster::ecmp_leaves_sole(followed, t));
  const std::optional<StepAdjustment> whole = adjuster.adjust(followed, plan, big), full = adjuster.adjust(plan, big),
                                      part = adjuster.adjust(followed, big);
  BOOST_TEST_REQUIRE(whole.has_value());
  BOOST_TEST_REQUIRE(full.has_value());
  BOOST_TEST_REQUIRE(part.has_value());
  BOOST_TEST(!whole->clamped);
  BOOST_TEST(!full->clamped);
  BOOST_TEST(full->fraction == 1.0);
  BOOST_TEST(whole->fraction > 0.0);
  BOOST_TEST(whole->fraction < 1.0);
  BOOST_TEST((whole->shift - whole->fraction * full->shift).norm() < 1e-12);  // 1e-12 m: rounding of one product
  BOOST_TEST_MESSAGE("shift: full move " << full->shift.x() << " m, share " << whole->fraction << " → "
                                         << whole->shift.x() << " m; against the replanned reference " << part->shift.x()
                                         << " m");
  // The increment law's move leaves the replanned eCMP off the sole (the replan state as the closed loop's: it
  // continues from the followed reference's targets).
  Replanner after_part(part->scenario);
  (void)after_part.replan(pushed(plan, t, {0.065, 0.0}));
  const double part_end = (after_part.replan(big).evaluate(in_phase->t1 - 1e-6).ecmp - in_phase->support.front()).x();
  BOOST_TEST_MESSAGE("end eCMP after the increment law's move: " << part_end << " m ahead of the sole centre");
  BOOST_TEST(part_end > 0.5 * plan.constants().foot_length);
  // The share's claim, by another route: replanned from the measured state on the moved footstep, the eCMP at the
  // phase end lies on the shrunk sole's front edge (x = 0.10 m from the centre). The followed reference here is a
  // fresh replan from that same state (the closed loop's may be a few ms old), so the affine model is exact up to the
  // replan's residual: the existing bound of 1e-5 m for the VRP's return (the test above), times ≤ 10 for the share.
  const Plan fresh = Replanner(thesis()).replan(big);
  const std::optional<StepAdjustment> edge = adjuster.adjust(fresh, plan, big);
  BOOST_TEST_REQUIRE(edge.has_value());
  const PlanConstants& c = plan.constants();
  const Eigen::Vector2d end = Replanner(edge->scenario).replan(big).evaluate(in_phase->t1 - 1e-6).ecmp.head<2>() -
                              in_phase->support.front().head<2>();
  BOOST_TEST_MESSAGE("share " << edge->fraction << ": end eCMP " << end.transpose() << " m from the sole centre");
  BOOST_TEST(std::abs(end.x() - (0.5 * c.foot_length - c.support_margin)) < 1e-4);
  BOOST_TEST(std::abs(end.y()) < 0.5 * c.foot_width - c.support_margin);
  // Outside a walking single support the test is false whatever the reference (no sole to leave, no step to move).
  for (const PlanPhase& p : plan.phases())
    if (!(p.gait == Gait::walk && p.kind == PhaseKind::single_support))
      BOOST_TEST(!StepAdjuster::ecmp_leaves_sole(followed, 0.5 * (p.t0 + p.t1)));
  BOOST_CHECK_THROW((void)StepAdjuster::ecmp_leaves_sole(plan, std::nan("")), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(the_predicted_com_is_the_pendulum_integrated_with_the_planned_vrp) {
  // predicted_com's closed form x̃(τ) = x̃(t) e^{−σ} + ξ̃(t) sinh σ against the other route: RK4 on the state (x, ξ)
  // with ẋ = (ξ − x)/b (3.1) and ξ̇ = (ξ − v_ref(τ))/b (3.7), the plan's own VRP, from the measured CoM state. 1e-9 m:
  // RK4 at h = 1e-4 s over ≤ 0.6 s leaves ~1e-13 m, the plan's CoM solves (3.1) with its DCM to ~1e-13 (as above).
  // The failing case: the CoM error left to decay alone (no sinh σ term) misses by centimetres.
  const Plan plan = make_plan(thesis());
  const double b = plan.constants().b;
  const double t = mid_single_support(plan, 1);
  MeasuredState m = pushed(plan, t, {0.05, -0.02});
  m.com += Eigen::Vector3d(0.01, 0.005, 0.002);
  for (const double tau : {0.05, 0.2, 0.5}) {
    Eigen::Vector3d x = m.com, xi = m.com + b * m.com_velocity;
    const int steps = static_cast<int>(std::ceil(tau / 1e-4));
    const double h = tau / steps;
    const auto f = [&](double s, const Eigen::Vector3d& xs, const Eigen::Vector3d& xis) {
      return std::pair<Eigen::Vector3d, Eigen::Vector3d>{(xis - xs) / b, (xis - plan.evaluate(s).vrp) / b};
    };
    for (int k = 0; k < steps; ++k) {
      const double s = t + k * h;
      const auto [a1, b1] = f(s, x, xi);
      const auto [a2, b2] = f(s + h / 2, x + h / 2 * a1, xi + h / 2 * b1);
      const auto [a3, b3] = f(s + h / 2, x + h / 2 * a2, xi + h / 2 * b2);
      const auto [a4, b4] = f(s + h, x + h * a3, xi + h * b3);
      x += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      xi += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
    }
    const Eigen::Vector3d closed = predicted_com(plan, m, t + tau);
    BOOST_TEST((closed - x).norm() < 1e-9, "tau " << tau << ": " << (closed - x).norm() << " m");
    const PlanSample now = plan.evaluate(t);
    const Eigen::Vector3d decay_only = plan.evaluate(t + tau).com + (m.com - now.com) * std::exp(-tau / b);
    BOOST_TEST((decay_only - x).norm() > 0.005);
  }
  BOOST_CHECK_THROW((void)predicted_com(plan, m, t - 0.01), std::invalid_argument);
  BOOST_CHECK_THROW((void)predicted_com(plan, m, std::nan("")), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_footstep_beyond_the_swing_legs_reach_is_landed_within_it) {
  // StepAdjustmentOptions::leg_reach_margin: a forward DCM error of 0.12 m at mid single support wants the footstep
  // farther than the swing leg reaches from its hip beside the CoM predicted at the touchdown (max_shift and
  // max_reach raised to 0.5 and 1 m, so that the reach is the limit that acts). The hip: hip_half_width to the swing
  // foot's side of the stance heading, at the CoM's height; thesis.yaml walks along +x, so that side is ±y. Within
  // reach (the default), the foothold is at most R = leg_length − margin from it (1e-9 m: the projection's
  // rounding); with the reach off (the failing case) it lies beyond R. The step timing's touchdowns are held to the
  // same reach.
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  const MeasuredState m = pushed(plan, t, {0.12, 0.0});
  StepAdjustmentOptions o;
  o.max_shift = 0.5;
  o.max_reach = 1.0;
  const double reach = thesis().robot.leg_length - o.leg_reach_margin;
  // The hip of the foot landing on footstep (j, i) when the CoM is at `com` (heading +x).
  const auto hip = [&](std::size_t j, std::size_t i, Eigen::Vector3d com) {
    com.y() += (thesis().sequences[j].footsteps[i].foot == Foot::left ? 1.0 : -1.0) * o.hip_half_width;
    return com;
  };
  const auto distance = [&](const StepAdjustment& a, const Plan& p, double at) {
    const Eigen::Vector3d& foothold = a.scenario.sequences[a.sequence].footsteps[a.footstep].position;
    return (foothold - hip(a.sequence, a.footstep, predicted_com(p, m, at))).norm();
  };
  const std::optional<StepAdjustment> held = adjust_next_footstep(thesis(), plan, m, o);
  BOOST_TEST_REQUIRE(held.has_value());
  BOOST_TEST(held->clamped);
  BOOST_TEST(distance(*held, plan, held->touchdown) <= reach + 1e-9);
  BOOST_TEST(held->shift.norm() < o.max_shift);  // the reach, not max_shift, held it
  StepAdjustmentOptions off = o;
  off.limit_leg_reach = false;
  const std::optional<StepAdjustment> free = adjust_next_footstep(thesis(), plan, m, off);
  BOOST_TEST_REQUIRE(free.has_value());
  BOOST_TEST(distance(*free, plan, free->touchdown) > reach + 0.01);  // measured 0.961 m: well beyond, not by rounding
  BOOST_TEST_MESSAGE("hip to foothold at touchdown: " << distance(*held, plan, held->touchdown) << " m within reach, "
                                                      << distance(*free, plan, free->touchdown) << " m without");
  // Step timing, on the footstep a 0.15 m error puts at max_shift (the default limits, the reach off so that the
  // footstep is the same): of the touchdowns it may choose, the reach-free search takes one that leaves the foothold
  // out of reach of the CoM then predicted (the failing case); with the reach, its choice keeps it within, or there
  // is none.
  const MeasuredState hard = pushed(plan, t, {0.15, 0.0});
  StepAdjustmentOptions sole_only;
  sole_only.limit_leg_reach = false;
  const std::optional<StepAdjustment> moved = adjust_next_footstep(thesis(), plan, hard, sole_only);
  BOOST_TEST_REQUIRE(moved.has_value());
  Scenario adjusted = thesis();
  adjusted.sequences[moved->sequence].footsteps[moved->footstep].position =
      moved->scenario.sequences[moved->sequence].footsteps[moved->footstep].position;
  const Eigen::Vector3d& foothold = adjusted.sequences[moved->sequence].footsteps[moved->footstep].position;
  const auto retimed_distance = [&](const StepTiming& r) {
    Scenario s = adjusted;
    s.sequences[r.sequence].footsteps[r.footstep].single_support = r.single_support;
    return (foothold - hip(r.sequence, r.footstep, predicted_com(make_plan(s), hard, r.touchdown))).norm();
  };
  StepAdjuster anywhere(thesis(), sole_only);
  const std::optional<StepTiming> any = anywhere.adapt_timing(adjusted, hard);
  BOOST_TEST_REQUIRE(any.has_value());
  BOOST_TEST(retimed_distance(*any) > reach);
  StepAdjuster within(thesis(), StepAdjustmentOptions{});
  const std::optional<StepTiming> reachable = within.adapt_timing(adjusted, hard);
  BOOST_TEST_MESSAGE("retimed, hip to foothold: " << retimed_distance(*any) << " m without the reach, "
                                                 << (reachable ? retimed_distance(*reachable) : 0.0) << " m with it");
  BOOST_TEST_REQUIRE(reachable.has_value());
  BOOST_TEST(retimed_distance(*reachable) <= reach);
}

BOOST_AUTO_TEST_CASE(the_limits_hold) {
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  StepAdjustmentOptions o;
  o.limit_leg_reach = false;  // the stance sole's limits, each alone (the leg reach: its own test)
  // A huge forward error: the shift is cut to max_shift.
  const std::optional<StepAdjustment> far = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.5, 0.0}), o);
  BOOST_TEST_REQUIRE(far.has_value());
  BOOST_TEST(far->clamped);
  BOOST_TEST(std::abs(far->shift.norm() - o.max_shift) < 1e-12);  // 1e-12 m: the scaling's rounding
  // A huge backward error: cut to max_shift_backward, the step shortened (thesis.yaml walks along +x; the move is
  // straight back, so the blend gives max_shift_backward itself; 1e-12 m: the scaling's rounding).
  const std::optional<StepAdjustment> back = adjust_next_footstep(thesis(), plan, pushed(plan, t, {-0.5, 0.0}), o);
  BOOST_TEST_REQUIRE(back.has_value());
  BOOST_TEST(back->clamped);
  BOOST_TEST(back->shift.x() < 0.0);
  BOOST_TEST(std::abs(back->shift.norm() - o.max_shift_backward) < 1e-12);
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
  // Half-way round, back and away from the stance foot (135° to the travel, +x here): the cap blends,
  // max_shift + (max_shift_backward − max_shift) cos 45° = 0.356 m (the default outward cap is max_shift: no raise
  // outward); the foothold stays within min_width and max_reach.
  const std::optional<StepAdjustment> oblique =
      adjust_next_footstep(thesis(), plan, pushed(plan, t, {-0.5, side * 0.5}), o);
  BOOST_TEST_REQUIRE(oblique.has_value());
  BOOST_TEST(oblique->clamped);
  BOOST_TEST(std::abs(oblique->shift.norm() - (o.max_shift + (o.max_shift_backward - o.max_shift) * std::sqrt(0.5))) <
             1e-9);  // 1e-9 m: cos θ from e/g's components, equal to rounding
  BOOST_TEST(std::abs(oblique->shift.x() + side * oblique->shift.y()) < 1e-9);  // along (−1, side)
  // With an outward cap of its own (max_shift_outward 0.6 m, max_reach out of the way): straight away from the
  // stance foot the move is cut to 0.6 m; back and out at 45° both raises apply to cos 45° and the larger one holds,
  // max_shift + max(0.15, 0.35) cos 45° = 0.497 m (not the 0.603 m of their sum); with the default max_reach
  // (0.65 m) the straight one stops 0.65 m from the stance sole centre instead.
  StepAdjustmentOptions wide = o;
  wide.max_shift_outward = 0.6;
  wide.max_reach = 10.0;
  const std::optional<StepAdjustment> out = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.0, side * 0.5}), wide);
  BOOST_TEST_REQUIRE(out.has_value());
  BOOST_TEST(out->clamped);
  BOOST_TEST(std::abs(out->shift.norm() - wide.max_shift_outward) < 1e-9);  // 1e-9 m: sin φ from e/g's components
  BOOST_TEST(std::abs(out->shift.x()) < 1e-9);                               // straight sideways
  const std::optional<StepAdjustment> back_out =
      adjust_next_footstep(thesis(), plan, pushed(plan, t, {-0.5, side * 0.5}), wide);
  BOOST_TEST_REQUIRE(back_out.has_value());
  BOOST_TEST(std::abs(back_out->shift.norm() - (wide.max_shift + (wide.max_shift_outward - wide.max_shift) * std::sqrt(0.5))) <
             1e-9);  // 1e-9 m: cos θ and sin φ from e/g's components, equal to rounding
  wide.max_reach = o.max_reach;
  const std::optional<StepAdjustment> reach = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.0, side * 0.5}), wide);
  BOOST_TEST_REQUIRE(reach.has_value());
  BOOST_TEST(std::abs((step.position.head<2>() + reach->shift - stance.position.head<2>()).norm() - o.max_reach) < 1e-12);
  BOOST_TEST(reach->shift.norm() < wide.max_shift_outward);
  // No adjustment within min_time_after_liftoff of the lift-off or min_time_left of the touchdown; just outside both
  // windows the same error is adjusted for.
  const PlanPhase* const phase = phase_at(plan, t);
  for (const auto& [at, adjusted] :
       {std::pair{phase->t0 + 0.9 * o.min_time_after_liftoff, false}, std::pair{phase->t0 + 1.1 * o.min_time_after_liftoff, true},
        std::pair{phase->t1 - 0.9 * o.min_time_left, false}, std::pair{phase->t1 - 1.1 * o.min_time_left, true}})
    BOOST_TEST(adjust_next_footstep(thesis(), plan, pushed(plan, at, {0.05, 0.0}), o).has_value() == adjusted,
               "at " << at - phase->t0 << " s into the single support");
  // A move shorter than min_move is left out: a 1 cm DCM error at mid single support moves the footstep by
  // e/g ≈ 3.7 cm (g ≈ 0.27), kept with min_move 2 cm, left out with 5 cm.
  StepAdjustmentOptions coarse = o;
  coarse.min_move = 0.02;
  const std::optional<StepAdjustment> kept = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.01, 0.0}), coarse);
  BOOST_TEST_REQUIRE(kept.has_value());
  BOOST_TEST(kept->shift.norm() > 0.02);
  BOOST_TEST(kept->shift.norm() < 0.05);
  coarse.min_move = 0.05;
  BOOST_TEST(!adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.01, 0.0}), coarse).has_value());
  // The adjusted scenarios are valid and plan.
  BOOST_CHECK_NO_THROW((void)make_plan(far->scenario));
  BOOST_CHECK_NO_THROW((void)make_plan(cross->scenario));
  // A footstep's own limit (footstep_max_shift, a tight stone) cuts only that footstep: 2 cm for the one `far`
  // moved, the default elsewhere; the next single support's footstep still moves by max_shift.
  std::size_t footsteps = 0, index = 0;
  for (std::size_t j = 0; j < thesis().sequences.size(); ++j)
    for (std::size_t i = 0; i < thesis().sequences[j].footsteps.size(); ++i, ++footsteps)
      if (j == far->sequence && i == far->footstep) index = footsteps;
  StepAdjustmentOptions own = o;
  own.footstep_max_shift.assign(footsteps, o.max_shift);
  own.footstep_max_shift[index] = 0.02;
  const std::optional<StepAdjustment> tight = adjust_next_footstep(thesis(), plan, pushed(plan, t, {0.5, 0.0}), own);
  BOOST_TEST_REQUIRE(tight.has_value());
  BOOST_TEST(tight->clamped);
  BOOST_TEST(std::abs(tight->shift.norm() - 0.02) < 1e-12);  // 1e-12 m: the scaling's rounding
  const double t2 = mid_single_support(plan, 2);
  const std::optional<StepAdjustment> next = adjust_next_footstep(thesis(), plan, pushed(plan, t2, {0.5, 0.0}), own);
  BOOST_TEST_REQUIRE(next.has_value());
  BOOST_TEST((next->sequence != tight->sequence || next->footstep != tight->footstep));
  BOOST_TEST(std::abs(next->shift.norm() - o.max_shift) < 1e-12);
  // One length per footstep, each non-negative and finite.
  StepAdjustmentOptions bad = own;
  bad.footstep_max_shift.pop_back();
  BOOST_CHECK_THROW(StepAdjuster(thesis(), bad), std::invalid_argument);
  bad = own;
  bad.footstep_max_shift[1] = -0.01;
  BOOST_CHECK_EXCEPTION(StepAdjuster(thesis(), bad), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("footstep_max_shift[1]") != std::string::npos &&
           std::string(e.what()).find("-0.01") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(a_landed_shift_is_carried_into_the_later_footsteps) {
  // StepAdjuster::carry. thesis.yaml with its second footstep (sequence 0, footstep 1) landed 0.2 m back and 3 cm
  // out: the adjuster's nominal scenario then has that footstep there and every later one moved by the same shift,
  // the earlier ones as they were. The other route: a StepAdjuster built afresh on that scenario, translated here by
  // hand, gives the next single support's adjustment bit for bit (its nominal plan and gain plans are that
  // scenario's; a carry that kept the old gain plans would not).
  const Plan plan = make_plan(thesis());
  const Eigen::Vector2d shift(-0.2, 0.03);
  Scenario landed = thesis();
  landed.sequences[0].footsteps[1].position.head<2>() += shift;
  const std::vector<Touchdown> touchdowns = plan_touchdowns(plan);
  StepAdjuster adjuster(thesis());
  // A gain plan made before the carry, for the footstep the comparison adjusts below.
  const double t = mid_single_support(plan, 2);
  BOOST_TEST_REQUIRE(adjuster.adjust(plan, pushed(plan, t, {0.05, 0.0})).has_value());
  BOOST_TEST(!adjuster.carried_shift(thesis(), touchdowns[1].t).has_value());  // the footstep did not move
  const std::optional<CarriedShift> c = adjuster.carried_shift(landed, touchdowns[1].t);
  BOOST_TEST_REQUIRE(c.has_value());
  adjuster.carry(*c);
  BOOST_TEST(c->sequence == 0u);
  BOOST_TEST(c->footstep == 1u);
  BOOST_TEST(c->touchdown == touchdowns[1].t);
  BOOST_TEST((c->shift.array() == shift.array()).all());
  Scenario by_hand = thesis();
  std::size_t k = 0;
  for (Sequence& q : by_hand.sequences)
    for (Footstep& f : q.footsteps)
      if (k++ >= 1) f.position.head<2>() += shift;
  k = 0;
  for (std::size_t j = 0; j < by_hand.sequences.size(); ++j)
    for (std::size_t i = 0; i < by_hand.sequences[j].footsteps.size(); ++i, ++k)
      BOOST_TEST((adjuster.nominal().sequences[j].footsteps[i].position.array() ==
                  by_hand.sequences[j].footsteps[i].position.array()).all(), "footstep " << k);
  const Plan carried_plan = make_plan(by_hand);
  const MeasuredState m = pushed(carried_plan, t, {0.05, 0.0});
  StepAdjuster fresh(by_hand);
  const std::optional<StepAdjustment> a = adjuster.adjust(carried_plan, m), b = fresh.adjust(carried_plan, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST_REQUIRE(b.has_value());
  BOOST_TEST(a->gain == b->gain);
  BOOST_TEST((a->shift.array() == b->shift.array()).all());
  // The walk-to-run swing's landing, the run's first footstep, is placed by the walking law and carried like a
  // walking one: its shift at its touchdown (sequence 1, footstep 0); to 1e-15 m, the rounding of adding the shift
  // to x = 1.15 m and subtracting it again (one ulp of 1.15 is 2.2e-16).
  const std::size_t walk_to_run = thesis().sequences[0].footsteps.size();
  Scenario run_landed = thesis();
  run_landed.sequences[1].footsteps[0].position.head<2>() += shift;
  const std::optional<CarriedShift> w = StepAdjuster(thesis()).carried_shift(run_landed, touchdowns[walk_to_run].t);
  BOOST_TEST_REQUIRE(w.has_value());
  BOOST_TEST(w->sequence == 1u);
  BOOST_TEST(w->footstep == 0u);
  BOOST_TEST((w->shift - shift).norm() < 1e-15);
  // Nothing to carry: a later running landing (its other foot in the air), the option off, a touchdown that is
  // none; another shape throws.
  Scenario run_moved = landed;
  run_moved.sequences[1].footsteps[1].position.x() -= 0.1;
  const std::size_t run_index = walk_to_run + 1;
  BOOST_TEST(!adjuster.carried_shift(run_moved, touchdowns[run_index].t).has_value());
  StepAdjustmentOptions off;
  off.carry_shift = false;
  StepAdjuster kept(thesis(), off);
  BOOST_TEST(!kept.carried_shift(landed, touchdowns[1].t).has_value());
  BOOST_TEST(!StepAdjuster(thesis()).carried_shift(landed, touchdowns[1].t + 0.05).has_value());
  Scenario fewer = landed;
  fewer.sequences.back().footsteps.pop_back();
  BOOST_CHECK_THROW((void)StepAdjuster(thesis()).carried_shift(fewer, touchdowns[1].t), std::invalid_argument);
  CarriedShift nowhere = *c;
  nowhere.footstep = 99;
  BOOST_CHECK_THROW(StepAdjuster(thesis()).carry(nowhere), std::invalid_argument);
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
  // Every walking single support adjusts, the last of each walk before a run too: it lands on the run's first
  // footstep, placed like a walking one (StepAdjuster::adjust).
  BOOST_TEST(single_supports == 9u);
  BOOST_TEST(adjusted == 3 * static_cast<int>(single_supports));
  BOOST_TEST(adjuster.gain_plans() == single_supports);  // one per footstep adjusted
}

namespace {

/// The n-th stance phase of a plan (index).
std::size_t nth_stance(const Plan& plan, int n) {
  for (std::size_t q = 0; q < plan.phases().size(); ++q)
    if (plan.phases()[q].kind == PhaseKind::stance && n-- == 0) return q;
  BOOST_FAIL("no such stance");
  return 0;
}

/// The mean over a stance of where the leg force's line x + s F meets the focus plane z = z_f (the BID's
/// intersection point, (4.21)), minus `focus` (m, x/y), weighted by the vertical force: read from the CoM trajectory
/// alone (F = m(ẍ + g)), not from the planner's targets. 201 samples over the stance of smooth polynomials.
Eigen::Vector2d mean_intersection_offset(const Plan& plan, std::size_t q, const Eigen::Vector3d& focus) {
  const PlanPhase& p = plan.phases()[q];
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double weight = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const PlanSample s = plan.evaluate_in_phase(q, p.duration() * k / 200.0);
    const Eigen::Vector3d f = s.com_acceleration + Eigen::Vector3d(0.0, 0.0, plan.constants().gravity);
    // f_z × (the intersection − the focus): weighted by the vertical force, which vanishes at touchdown and takeoff.
    sum += f.z() * (s.com.head<2>() - focus.head<2>()) - (s.com.z() - focus.z()) * f.head<2>();
    weight += f.z();
  }
  return sum / weight;
}

}  // namespace

BOOST_AUTO_TEST_CASE(in_running_the_next_footstep_follows_the_replanned_focus) {
  // A replan in the first middle stance (thesis.yaml's run 1, stance 1 on (1.15, 0.1)) moves the focus of the next
  // stance (on the footstep (1.55, −0.1)); follow_focus puts that footstep under it. The check reads the leg force
  // off the CoM trajectory (F = m(ẍ + g)), not the targets: in the nominal plan its line meets the focus plane on
  // average at d0 from the foot; replanned from a pushed state with the foot kept it is far from d0 (the leg force
  // would pivot about a point off the foot), with the foot moved it is back at d0.
  const Plan plan = make_plan(thesis());
  const std::size_t q = nth_stance(plan, 1);
  const PlanPhase& stance = plan.phases()[q];
  const std::size_t next = nth_stance(plan, 2);
  const Footstep& step = thesis().sequences[1].footsteps[1];
  BOOST_TEST_REQUIRE(plan.phases()[next].focus.has_value());
  // The BID geometry follow_focus relies on: a middle stance focuses below its own sole centre.
  BOOST_TEST((plan.phases()[next].focus->head<2>() - step.position.head<2>()).norm() < 1e-12);
  const double t = stance.t0 + 0.5 * stance.duration();
  // A DCM error of 3 cm forward and 3 cm toward the right, the next foot's side (through the CoM velocity).
  const MeasuredState m = pushed(plan, t, {0.03, -0.03});
  Replanner replanner(thesis());
  const Plan kept = replanner.replan(m);
  StepAdjuster adjuster(thesis());
  const std::optional<StepAdjustment> a = adjuster.follow_focus(replanner, kept, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST(a->sequence == 1u);
  BOOST_TEST(a->footstep == 1u);
  BOOST_TEST(!a->clamped);
  BOOST_TEST(a->touchdown == plan.phases()[next].t0, boost::test_tools::tolerance(1e-12));
  const Eigen::Index focus = replanner.free_targets(q)[0];
  // 1e-12 m: the shift is the focus minus the footstep, added back to the footstep.
  BOOST_TEST((step.position.head<2>() + a->shift - replanner.solution().targets.row(focus).transpose()).norm() < 1e-12);
  BOOST_TEST(a->predicted_error.norm() > 0.01);
  Replanner moved(a->scenario);
  const Plan followed = moved.replan(m);
  const Eigen::Vector3d new_focus = *moved.nominal().phases()[next].focus;
  const Eigen::Vector2d d0 = mean_intersection_offset(plan, next, *plan.phases()[next].focus);
  const Eigen::Vector2d d_kept = mean_intersection_offset(kept, next, *plan.phases()[next].focus);
  const Eigen::Vector2d d_moved = mean_intersection_offset(followed, next, new_focus);
  BOOST_TEST_MESSAGE("mean intersection offsets: nominal " << d0.transpose() << ", kept " << d_kept.transpose()
                                                           << ", moved " << d_moved.transpose());
  BOOST_TEST((d_kept - d0).norm() > 0.01);
  // 1 mm: the focus is what (4.21) pulls the intersection toward, not where it is; the mean intersection is the
  // focus plus a residual set by the stance's boundary values (0.2 mm nominally, d0), which the push changes by
  // ≈ 0.2 mm more (measured) — against 11 cm with the foot kept.
  BOOST_TEST((d_moved - d0).norm() < 1e-3);
  // Replanned on the moved footstep, the focus has nowhere left to go: follow_focus moves nothing more.
  BOOST_TEST(!StepAdjuster(thesis()).follow_focus(moved, followed, m).has_value());
  // Toward the stance foot's side the focus moves beyond min_width (the right foot would cross under the left): the
  // shift is cut there, and the leg force's line misses the foot by what was cut (within 1 mm: the intersection is
  // the focus to rounding, moved by the cut).
  const MeasuredState inward = pushed(plan, t, {0.0, 0.04});
  Replanner r_in(thesis());
  const Plan kept_in = r_in.replan(inward);
  const std::optional<StepAdjustment> cut = adjuster.follow_focus(r_in, kept_in, inward);
  BOOST_TEST_REQUIRE(cut.has_value());
  BOOST_TEST(cut->clamped);
  const Eigen::Vector3d cut_foot = step.position + Eigen::Vector3d(cut->shift.x(), cut->shift.y(), 0.0);
  BOOST_TEST(std::abs((plan.phases()[q].support.front() - cut_foot).y() - StepAdjustmentOptions{}.min_width) < 1e-12);
  Replanner r_cut(cut->scenario);
  const Eigen::Vector2d d_cut = mean_intersection_offset(r_cut.replan(inward), next, *r_cut.nominal().phases()[next].focus);
  const double missed = (r_in.solution().targets.row(r_in.free_targets(q)[0]).transpose() - cut_foot.head<2>()).norm();
  BOOST_TEST_MESSAGE("cut: focus " << missed << " m off the foot; mean intersection offset " << d_cut.transpose());
  BOOST_TEST(std::abs((d_cut - d0).norm() - missed) < 1e-3);
  // The plan's own state moves nothing; walking phases and the stance before the run-to-walk stance are left alone.
  Replanner own(thesis());
  const PlanSample s = plan.evaluate(t);
  const MeasuredState planned{t, s.com, s.com_velocity};
  BOOST_TEST(!adjuster.follow_focus(own, own.replan(planned), planned).has_value());
  for (const double tw : {mid_single_support(plan, 0), 0.5 * (plan.phases()[nth_stance(plan, 3)].t0 +
                                                                plan.phases()[nth_stance(plan, 3)].t1)}) {
    const MeasuredState w = pushed(plan, tw, {0.0, 0.04});
    Replanner r(thesis());
    BOOST_TEST(!adjuster.follow_focus(r, r.replan(w), w).has_value(), "at t = " << tw);
  }
}

BOOST_AUTO_TEST_CASE(step_timing_lands_earlier_where_the_foothold_is_held_and_finds_the_least_touchdown_error) {
  // adapt_timing's claim: of the touchdowns T' within its bounds, the one whose predicted error e_T(T') — against the
  // plan retimed to T' — is least. The other route: e_T by RK4 on the DCM ODE (3.7) with each retimed plan's own VRP
  // (touchdown_error_by_ode), on a grid of 41 touchdowns, against the search's 8-point grid and golden section.
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  StepAdjustmentOptions o;
  o.limit_leg_reach = false;  // every touchdown of the bounds a candidate (the leg reach's filter: its own test)
  StepAdjuster adjuster(thesis(), o);
  // The plan's own state: e_T(T) = 0, nothing to gain.
  BOOST_TEST(!adjuster.adapt_timing(thesis(), pushed(plan, t, {0.0, 0.0})).has_value());
  // A forward DCM error of 0.15 m: the footstep moves forward by max_shift (clamped), and the touchdown comes earlier.
  const MeasuredState m = pushed(plan, t, {0.15, 0.0});
  const std::optional<StepAdjustment> a = adjuster.adjust(plan, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST_REQUIRE(a->clamped);
  Scenario adjusted = thesis();
  adjusted.sequences[a->sequence].footsteps[a->footstep].position = a->scenario.sequences[a->sequence].footsteps[a->footstep].position;
  const std::optional<StepTiming> r = adjuster.adapt_timing(adjusted, m);
  BOOST_TEST_REQUIRE(r.has_value());
  BOOST_TEST(r->sequence == a->sequence);
  BOOST_TEST(r->footstep == a->footstep);
  BOOST_TEST(r->previous_touchdown == a->touchdown);
  const PlanPhase* const phase = phase_at(plan, t);
  BOOST_TEST(r->liftoff == phase->t0);
  BOOST_TEST(r->touchdown < r->previous_touchdown - o.min_retime);
  BOOST_TEST(r->touchdown >= std::max(r->liftoff + o.min_single_support, t + o.min_retimed_time_left) - 1e-9);
  BOOST_TEST(r->plans <= 15);
  BOOST_TEST_MESSAGE("touchdown " << r->previous_touchdown << " -> " << r->touchdown << " s, |e_T| "
                                  << r->predicted_error_before << " -> " << r->predicted_error << " m, " << r->plans
                                  << " plans");
  // Its errors by the ODE: before (the adjusted scenario as timed) and after (retimed). 1e-9 m as in the first case.
  const Plan before = make_plan(adjusted);
  BOOST_TEST(std::abs(touchdown_error_by_ode(before, m, r->previous_touchdown).norm() - r->predicted_error_before) < 1e-9);
  Scenario retimed = adjusted;
  retimed.sequences[r->sequence].footsteps[r->footstep].single_support = r->single_support;
  const Plan after = make_plan(retimed);
  BOOST_TEST(std::abs(touchdown_error_by_ode(after, m, r->touchdown).norm() - r->predicted_error) < 1e-9);
  BOOST_TEST(r->predicted_error <= r->predicted_error_before - o.deadband);
  // The retimed plan: every phase before the swing's as planned, the swing ends at T', every later phase keeps its
  // duration (1e-9 s: the same durations summed from another start).
  BOOST_TEST_REQUIRE(after.phases().size() == before.phases().size());
  for (std::size_t i = 0; i < after.phases().size(); ++i) {
    const PlanPhase &p = after.phases()[i], &q = before.phases()[i];
    if (q.t1 <= r->liftoff + 1e-12) {
      BOOST_TEST(p.t0 == q.t0);
      BOOST_TEST(p.t1 == q.t1);
    } else if (q.t0 == r->liftoff) {
      BOOST_TEST(std::abs(p.t1 - r->touchdown) < 1e-9);
    } else {
      BOOST_TEST(std::abs((p.t1 - p.t0) - (q.t1 - q.t0)) < 1e-9);
    }
  }
  // The least on a fine grid of the same bounds (41 touchdowns, ≈ 4 ms apart), by the ODE: the search's is within
  // 1 mm of it. 1 mm: a tenth of the 1 cm deadband that decides a retime; the search's last golden bracket (≈ 8 ms)
  // is wider than the fine grid's step, so the grid may beat it by the curvature of e_T over a few ms. (Measured:
  // the search's 0.05217 m, the grid's 0.05219 m.)
  const double lo = std::max(r->liftoff + o.min_single_support, t + o.min_retimed_time_left);
  const double hi = r->previous_touchdown - o.min_retime;
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 40; ++k) {
    const double at = lo + (hi - lo) * k / 40.0;
    Scenario s = adjusted;
    s.sequences[r->sequence].footsteps[r->footstep].single_support =
        thesis().walking.single_support - (r->previous_touchdown - at);
    least = std::min(least, touchdown_error_by_ode(make_plan(s), m, at).norm());
  }
  BOOST_TEST_MESSAGE("least on the fine grid " << least << " m");
  BOOST_TEST(r->predicted_error <= least + 1e-3);
  // retime() takes the timing over: the adjuster's footstep law then runs against the retimed plan (which the
  // untimed adjuster refuses: its swing lands elsewhere), and adapt_timing refuses the old timing.
  StepAdjuster untimed(thesis(), o);
  BOOST_CHECK_THROW((void)untimed.adjust(after, m), std::invalid_argument);
  adjuster.retime(*r);
  BOOST_CHECK_NO_THROW((void)adjuster.adjust(after, m));
  BOOST_CHECK_EXCEPTION((void)adjuster.adapt_timing(adjusted, m), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("touchdowns at its times") != std::string::npos;
  });
  BOOST_CHECK_NO_THROW((void)adjuster.adapt_timing(retimed, m));
  // A running footstep cannot be retimed.
  StepTiming run = *r;
  for (std::size_t j = 0; j < thesis().sequences.size(); ++j)
    if (thesis().sequences[j].gait == Gait::run) run.sequence = j;
  run.footstep = 0;
  BOOST_CHECK_THROW(adjuster.retime(run), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(step_timing_leaves_an_error_alone_that_an_earlier_touchdown_would_not_reduce) {
  // A small error the footstep absorbs unclamped: its adjusted scenario's DCM at t is the measured one, e_T(T) ≈ 0,
  // and no touchdown can gain the deadband.
  const Plan plan = make_plan(thesis());
  const double t = mid_single_support(plan, 1);
  StepAdjuster adjuster(thesis());
  const MeasuredState m = pushed(plan, t, {0.02, 0.01});
  const std::optional<StepAdjustment> a = adjuster.adjust(plan, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST_REQUIRE(!a->clamped);
  BOOST_TEST(!adjuster.adapt_timing(a->scenario, m).has_value());
  // Too late in the swing: no touchdown T' ≥ t + min_retimed_time_left is min_retime before T.
  const PlanPhase* const phase = phase_at(plan, t);
  const MeasuredState late = pushed(plan, phase->t1 - 0.15, {0.15, 0.0});
  BOOST_TEST(!adjuster.adapt_timing(thesis(), late).has_value());
  // Outside a walking single support: nothing.
  BOOST_TEST(!adjuster.adapt_timing(thesis(), pushed(plan, phase->t1 + 0.01, {0.15, 0.0})).has_value());
  // Behind the plan: a backward error of 0.15 m, the footstep held at max_shift behind: not retimed (the gate).
  const MeasuredState back = pushed(plan, t, {-0.15, 0.0});
  const std::optional<StepAdjustment> held = adjuster.adjust(plan, back);
  BOOST_TEST_REQUIRE(held.has_value());
  BOOST_TEST(held->clamped);
  BOOST_TEST(!adjuster.adapt_timing(held->scenario, back).has_value());
  // Sideways the gate is open: 0.15 m toward the swing side and 0.03 m back, the footstep held at max_reach, is
  // retimed.
  const Footstep& step = thesis().sequences[held->sequence].footsteps[held->footstep];
  const double side = step.foot == Foot::left ? 1.0 : -1.0;
  const MeasuredState aside = pushed(plan, t, {-0.03, side * 0.15});
  const std::optional<StepAdjustment> wide = adjuster.adjust(plan, aside);
  BOOST_TEST_REQUIRE(wide.has_value());
  const std::optional<StepTiming> r = adjuster.adapt_timing(wide->scenario, aside);
  BOOST_TEST(wide->clamped);
  BOOST_TEST(r.has_value());
}

BOOST_AUTO_TEST_CASE(a_stance_whose_footstep_is_held_is_retimed_so_that_the_leg_force_meets_the_foot_again) {
  // adapt_stance_timing's claim: with the footstep held by a limit, the retimed stance's replanned focus lies nearer
  // the foothold the limits allow. The other route reads the leg force off the CoM trajectory (F = m(ẍ + g),
  // mean_intersection_offset), not the targets: where its line meets the focus plane, on average, against the foot.
  // thesis.yaml, mid stance 1 of run 1, a DCM error of 0.15 m backward: the next footstep (run 1's third, sequence
  // 1 footstep 2) is held at max_shift behind its place (max_shift_backward = max_shift: the default 0.4 m backward
  // would let it reach the focus, and there would be nothing to retime).
  const Plan plan = make_plan(thesis());
  const std::size_t q = nth_stance(plan, 1), next = nth_stance(plan, 2);
  const PlanPhase& stance = plan.phases()[q];
  const double t = stance.t0 + 0.5 * stance.duration();
  const MeasuredState m = pushed(plan, t, {-0.15, 0.0});
  Replanner kept(thesis());
  const Plan kept_plan = kept.replan(m);
  StepAdjustmentOptions held_back;
  held_back.max_shift_backward = held_back.max_shift;
  StepAdjuster adjuster(thesis(), held_back);
  const std::optional<StepAdjustment> a = adjuster.follow_focus(kept, kept_plan, m);
  BOOST_TEST_REQUIRE(a.has_value());
  BOOST_TEST_REQUIRE(a->clamped);
  const std::optional<StanceTiming> r = adjuster.adapt_stance_timing(a->scenario, m);
  BOOST_TEST_REQUIRE(r.has_value());
  BOOST_TEST(r->sequence == a->sequence);
  BOOST_TEST(r->footstep == a->footstep);
  BOOST_TEST(r->touchdown == plan.phases()[next].t0);
  BOOST_TEST(r->previous_stance == thesis().running->stance);
  BOOST_TEST(r->stance >= StepAdjustmentOptions{}.min_stance);
  BOOST_TEST(r->stance <= StepAdjustmentOptions{}.max_stance);
  BOOST_TEST(r->focus_offset <= r->focus_offset_before - StepAdjustmentOptions{}.deadband);
  BOOST_TEST(r->replanners <= 7);
  BOOST_TEST_MESSAGE("T_s " << r->previous_stance << " -> " << r->stance << " s; focus off the foot "
                            << r->focus_offset_before << " -> " << r->focus_offset << " m");
  // The retimed plan: every phase before the stance as planned (the forward recursion of 5.1), the stance lasts the
  // new T_s, every later phase keeps its duration (1e-9 s: the same durations summed from another start).
  Scenario retimed = a->scenario;
  retimed.sequences[r->sequence].footsteps[r->footstep].stance = r->stance;
  const Plan before = make_plan(a->scenario), after = make_plan(retimed);
  BOOST_TEST_REQUIRE(after.phases().size() == before.phases().size());
  for (std::size_t i = 0; i < after.phases().size(); ++i) {
    const PlanPhase &p = after.phases()[i], &o = before.phases()[i];
    if (i < next) {
      BOOST_TEST(p.t0 == o.t0);
      BOOST_TEST(p.t1 == o.t1);
    } else if (i == next) {
      BOOST_TEST(p.t0 == o.t0);
      BOOST_TEST(std::abs(p.duration() - r->stance) < 1e-12);
    } else {
      BOOST_TEST(std::abs(p.duration() - o.duration()) < 1e-9);
    }
  }
  // The vertical plan before the stance too, bit for bit (at 200 times up to its touchdown).
  for (int k = 0; k < 200; ++k) {
    const double at = plan.phases()[next].t0 * k / 200.0;
    BOOST_TEST(after.evaluate(at).com.z() == before.evaluate(at).com.z(), "at t = " << at);
  }
  // The leg force against the foot. T_s kept, the foot at its limit: the force line misses the foot by the focus
  // offset before. Retimed, the foot moved under the new focus within the same limits (follow_focus on the retimed
  // scenario): it misses by the offset after. Each within 2 mm: the mean intersection is the focus plus the stance's
  // boundary-value residual (0.2 mm nominally, d0; ≈ 0.2 mm more after a push, measured in the case above) and the
  // cut-off part, as in the cut case above (1 mm there), here for a stance 0.08 s longer than the planned one.
  const Eigen::Vector2d d0 = mean_intersection_offset(plan, next, *plan.phases()[next].focus);
  Replanner at_limit(a->scenario);
  const Plan limit_plan = at_limit.replan(m);
  const Eigen::Vector3d held_foot = a->scenario.sequences[a->sequence].footsteps[a->footstep].position;
  const Eigen::Vector2d d_kept = mean_intersection_offset(limit_plan, next, held_foot);
  Replanner timed(retimed);
  const Plan timed_plan = timed.replan(m);
  StepAdjuster retimed_adjuster(thesis(), held_back);
  retimed_adjuster.retime(*r);
  const std::optional<StepAdjustment> b = retimed_adjuster.follow_focus(timed, timed_plan, m);
  const Eigen::Vector3d timed_foot = b ? b->scenario.sequences[b->sequence].footsteps[b->footstep].position : held_foot;
  Scenario moved = retimed;
  moved.sequences[r->sequence].footsteps[r->footstep].position = timed_foot;
  Replanner timed_moved(moved);
  const Eigen::Vector2d d_timed = mean_intersection_offset(timed_moved.replan(m), next, timed_foot);
  BOOST_TEST_MESSAGE("mean intersection from the foot: nominal " << d0.norm() << ", T_s kept " << d_kept.norm()
                                                                << ", retimed " << d_timed.norm() << " m");
  BOOST_TEST(std::abs((d_kept - d0).norm() - r->focus_offset_before) < 2e-3);
  BOOST_TEST(std::abs((d_timed - d0).norm() - r->focus_offset) < 2e-3);
  BOOST_TEST(d_timed.norm() < 0.5 * d_kept.norm());
  // Nothing to retime: the plan's own state, a walking phase; bad retimes throw.
  const PlanSample own = plan.evaluate(t);
  BOOST_TEST(!adjuster.adapt_stance_timing(thesis(), MeasuredState{t, own.com, own.com_velocity}).has_value());
  BOOST_TEST(!adjuster.adapt_stance_timing(thesis(), pushed(plan, mid_single_support(plan, 1), {-0.15, 0.0})).has_value());
  StanceTiming walk = *r;
  walk.sequence = 0;
  BOOST_CHECK_THROW(adjuster.retime(walk), std::invalid_argument);
  StepAdjustmentOptions bad;
  bad.max_stance = bad.min_stance;
  BOOST_CHECK_EXCEPTION(StepAdjuster(thesis(), bad), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("max_stance: expected more than min_stance") != std::string::npos;
  });
}
