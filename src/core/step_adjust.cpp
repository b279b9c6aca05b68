// Step adjustment in walking (step_adjust.h; issue 18, item 2).
#include "walkrun/core/step_adjust.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>
#include <utility>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "walkrun/core/check.h"
#include "walkrun/core/errors.h"
#include "walkrun/core/format.h"
#include "walkrun/core/planner.h"

namespace walkrun {

namespace {

void check_option(const char* name, double value, bool zero_allowed) {
  if (!std::isfinite(value) || value < 0.0 || (!zero_allowed && value == 0.0))
    throw std::invalid_argument(std::string("StepAdjustmentOptions::") + name + ": expected a " +
                                (zero_allowed ? "non-negative" : "positive") + " finite length or time, got " +
                                format_number(value));
}

/// A swing shorter than this has no direction of travel (m): it steps in place (travel()).
constexpr double kInPlace = 1e-3;

void check_options(const StepAdjustmentOptions& o) {
  check_option("deadband", o.deadband, true);
  check_option("max_shift", o.max_shift, false);
  check_option("max_shift_backward", o.max_shift_backward, false);
  check_option("max_shift_outward", o.max_shift_outward, false);
  check_option("max_reach", o.max_reach, false);
  check_option("min_width", o.min_width, false);
  check_option("leg_reach_margin", o.leg_reach_margin, true);
  check_option("hip_half_width", o.hip_half_width, true);
  check_option("min_time_left", o.min_time_left, true);
  check_option("min_time_after_liftoff", o.min_time_after_liftoff, true);
  check_option("running_min_time_left", o.running_min_time_left, true);
  check_option("min_move", o.min_move, true);
  check_option("min_single_support", o.min_single_support, false);
  check_option("min_retimed_time_left", o.min_retimed_time_left, false);
  check_option("min_retime", o.min_retime, false);
  check_option("min_stance", o.min_stance, false);
  check_option("max_stance", o.max_stance, false);
  if (!(o.min_stance < o.max_stance))
    throw std::invalid_argument("StepAdjustmentOptions::max_stance: expected more than min_stance = " +
                                format_number(o.min_stance) + " s, got " + format_number(o.max_stance) + " s");
}

}  // namespace

std::vector<StepAdjuster::Landing> StepAdjuster::landings_of(const Scenario& scenario, const Plan& plan) {
  // Every footstep of the scenario, in order, is the landing of one swing (walks and runs alike): the k-th
  // touchdown (plan_touchdowns) lands on the k-th footstep.
  std::vector<Landing> landings;
  for (const Touchdown& d : plan_touchdowns(plan)) {
    const bool left = d.foot == Foot::left;
    const FootTrack::Swing& sw = (left ? plan.left_foot() : plan.right_foot()).swings()[d.swing];
    landings.push_back({sw.t0, d.t, left, d.swing, 0, 0});
  }
  std::size_t k = 0;
  for (std::size_t j = 0; j < scenario.sequences.size(); ++j)
    for (std::size_t i = 0; i < scenario.sequences[j].footsteps.size(); ++i, ++k) {
      WALKRUN_CHECK(k < landings.size(), "one swing per footstep");
      landings[k].sequence = j;
      landings[k].footstep = i;
    }
  WALKRUN_CHECK(k == landings.size(), "one footstep per swing");
  return landings;
}

StepAdjuster::StepAdjuster(const Scenario& nominal, const StepAdjustmentOptions& o)
    : nominal_(nominal), options_(o), nominal_plan_((check_options(o), make_plan(nominal))),
      landings_(landings_of(nominal, nominal_plan_)) {
  const std::size_t k = landings_.size();
  if (!o.footstep_max_shift.empty() && o.footstep_max_shift.size() != k)
    throw std::invalid_argument("StepAdjustmentOptions::footstep_max_shift: expected one length per footstep, " +
                                std::to_string(k) + ", got " + std::to_string(o.footstep_max_shift.size()));
  for (std::size_t i = 0; i < o.footstep_max_shift.size(); ++i)
    if (!(std::isfinite(o.footstep_max_shift[i]) && o.footstep_max_shift[i] >= 0.0))
      throw std::invalid_argument("StepAdjustmentOptions::footstep_max_shift[" + std::to_string(i) +
                                  "]: expected a non-negative finite length, got " +
                                  format_number(o.footstep_max_shift[i]));
  unit_plans_.resize(landings_.size());
}

std::size_t StepAdjuster::gain_plans() const {
  return static_cast<std::size_t>(
      std::count_if(unit_plans_.begin(), unit_plans_.end(), [](const std::optional<Plan>& p) { return p.has_value(); }));
}

void StepAdjuster::check(const Plan& plan, const MeasuredState& state, const char* who) const {
  if (!(std::isfinite(state.time) && state.time >= 0.0 && state.time < plan.duration()) ||
      !state.com.allFinite() || !state.com_velocity.allFinite())
    throw std::invalid_argument(std::string(who) + ": expected a finite state at a time in [0, " +
                                format_number(plan.duration()) + ") s, got t = " + format_number(state.time) + " s");
  const std::size_t swings = plan.left_foot().swings().size() + plan.right_foot().swings().size();
  if (swings != landings_.size())
    throw std::invalid_argument(std::string(who) + ": expected the plan of the scenario, " +
                                std::to_string(landings_.size()) + " footsteps, got a plan of " +
                                std::to_string(swings) + " swings");
}

Eigen::Vector3d predicted_com(const Plan& plan, const MeasuredState& state, double at) {
  if (!(std::isfinite(at) && std::isfinite(state.time) && state.com.allFinite() && state.com_velocity.allFinite() &&
        at >= state.time))
    throw std::invalid_argument("predicted_com: expected a finite state and a time at or after its " +
                                format_number(state.time) + " s, got " + format_number(at) + " s");
  const double b = plan.constants().b;
  const PlanSample now = plan.evaluate(state.time);
  // x̃(t) and ξ̃(t) = x̃ + b dx̃/dt (3.1) against the plan; dx̃/ds = ξ̃₀ eˢ − x̃ in s = (τ − t)/b solves to
  // x̃ = ½ ξ̃₀ eˢ + (x̃₀ − ½ ξ̃₀) e⁻ˢ = x̃₀ e⁻ˢ + ξ̃₀ sinh s.
  const Eigen::Vector3d com_error = state.com - now.com;
  const Eigen::Vector3d dcm_error = state.com + b * state.com_velocity - now.dcm;
  const double sigma = (at - state.time) / b;
  return plan.evaluate(at).com + com_error * std::exp(-sigma) + dcm_error * std::sinh(sigma);
}

namespace {

/// The horizontal radius (m) the swing leg reaches around its hip, at the height of the CoM `com` (m), on a foothold
/// at height `z` (m) with the hip-to-sole distance `reach`: √(reach² − Δz²), Δz = com_z − z (0 when the CoM stands
/// higher than `reach`).
double reach_radius(double z, const Eigen::Vector3d& com, double reach) {
  const double dz = com.z() - z;
  return dz < reach ? std::sqrt(reach * reach - dz * dz) : 0.0;
}

/// The swing leg's hip (horizontal, m) beside the CoM `com`: `half_width` toward the swinging foot's side of the
/// stance sole's heading `yaw` (rad), (−sin ψ, cos ψ) for the left foot, the opposite for the right.
Eigen::Vector2d swing_hip(const Eigen::Vector3d& com, bool left, double yaw, double half_width) {
  return com.head<2>() + (left ? 1.0 : -1.0) * half_width * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
}

/// The largest λ ∈ [0, 1] for which `from` + λ `step` (horizontal, m) is within `radius` of `center`: the root of
/// |q + λ s|² = r² with q = from − center, s = step (1 when the end is within). When `from` is out of reach too, the
/// point of the segment nearest `center`, λ = clamp(−q·s/|s|², 0, 1): no worse than either end (snapping back to
/// `from` made a footstep jump by its whole shift between ticks, measured on thesis.yaml pushed inward in a flight).
double within_radius(const Eigen::Vector2d& from, const Eigen::Vector2d& step, const Eigen::Vector2d& center,
                     double radius) {
  const Eigen::Vector2d q = from - center;
  if ((q + step).norm() <= radius || step.squaredNorm() == 0.0) return 1.0;  // within, or nothing to shorten
  if (q.norm() >= radius) return std::clamp(-q.dot(step) / step.squaredNorm(), 0.0, 1.0);
  // a λ² + 2 β λ + c = 0 with a = |s|² > 0 (the end is off the disc, `from` on it), c = |q|² − r² < 0: one positive
  // root, below 1.
  const double a = step.squaredNorm(), beta = q.dot(step), c = q.squaredNorm() - radius * radius;
  return (-beta + std::sqrt(beta * beta - a * c)) / a;
}

}  // namespace

std::pair<Eigen::Vector2d, bool> StepAdjuster::limited_shift(const Landing& landing, const Eigen::Vector2d& wanted_xy,
                                                             const Eigen::Vector2d& stance, double stance_yaw) const {
  const StepAdjustmentOptions& o = options_;
  const Eigen::Vector2d nominal_xy = nominal_.sequences[landing.sequence].footsteps[landing.footstep].position.head<2>();
  const Eigen::Vector2d wanted = wanted_xy - nominal_xy;
  Eigen::Vector2d shift = wanted;
  // The landing's index is its footstep's in the scenario's order (the k-th touchdown lands on the k-th footstep).
  const auto index = static_cast<std::size_t>(&landing - landings_.data());
  WALKRUN_CHECK(index < landings_.size(), "a landing of this StepAdjuster");
  // The cap blends max_shift into max_shift_backward as the move turns against the direction of travel u (none
  // when the swing steps in place), max(0, −cos θ) = max(0, −û·ŵ), and into max_shift_outward as it turns away from
  // the stance sole toward the swinging foot's side n (the sole's ±y axis), max(0, sin φ) = max(0, n·ŵ); the larger
  // of the two raises applies (a move back and out is capped by the larger blend, not their sum).
  const Eigen::Vector2d u = travel(landing);
  const double back =
      u.norm() > kInPlace && wanted.norm() > 0.0 ? std::max(0.0, -u.normalized().dot(wanted.normalized())) : 0.0;
  const double side = landing.left ? 1.0 : -1.0;  // +y of the stance sole is the left
  const Eigen::Vector2d outward = side * Eigen::Vector2d(-std::sin(stance_yaw), std::cos(stance_yaw));
  const double out = wanted.norm() > 0.0 ? std::max(0.0, outward.dot(wanted.normalized())) : 0.0;
  const double directional =
      o.max_shift + std::max((o.max_shift_backward - o.max_shift) * back, (o.max_shift_outward - o.max_shift) * out);
  const double cap = o.footstep_max_shift.empty() ? directional : std::min(directional, o.footstep_max_shift[index]);
  if (shift.norm() > cap) shift *= cap / shift.norm();
  // In the stance sole's frame (yaw ψ_s): sideways at least min_width toward the swinging foot's side, at most
  // max_reach away.
  const Eigen::Rotation2Dd to_world(stance_yaw);
  Eigen::Vector2d d = to_world.inverse() * (nominal_xy + shift - stance);
  if (side * d.y() < o.min_width) d.y() = side * o.min_width;
  if (d.norm() > o.max_reach) d *= o.max_reach / d.norm();
  shift = stance + to_world * d - nominal_xy;
  return {shift, (shift - wanted).norm() > 1e-12};  // 1e-12 m: rounding of the frame change, far below any limit
}

std::optional<StepAdjustment> StepAdjuster::adjust(const Plan& plan, const MeasuredState& state) {
  return adjust_impl(plan, state, nullptr);
}

std::optional<StepAdjustment> StepAdjuster::adjust_impl(const Plan& plan, const MeasuredState& state,
                                                        const Plan* followed) {
  const StepAdjustmentOptions& o = options_;
  check(plan, state, "StepAdjuster::adjust");
  const double t = state.time;
  const PlanSample ref = plan.evaluate(t);
  if (ref.gait != Gait::walk || ref.phase != PhaseKind::single_support) return std::nullopt;

  // The swing in progress: the first landing after t, if it has lifted off.
  const auto current = std::upper_bound(landings_.begin(), landings_.end(), t,
                                        [](double time, const Landing& l) { return time < l.touchdown; });
  if (current == landings_.end() || current->liftoff > t)
    return std::nullopt;  // single support without a swing: not a plan of walkrun's
  const FootTrack::Swing& swing = (current->left ? plan.left_foot() : plan.right_foot()).swings()[current->swing];
  if (swing.t0 != current->liftoff || swing.t0 + swing.spec.duration != current->touchdown)
    throw std::invalid_argument("StepAdjuster::adjust: expected the plan of the scenario, swing " +
                                std::to_string(current - landings_.begin()) + " landing at " +
                                format_number(current->touchdown) + " s, got one landing at " +
                                format_number(swing.t0 + swing.spec.duration) + " s");
  StepAdjustment a;
  a.touchdown = current->touchdown;
  a.sequence = current->sequence;
  a.footstep = current->footstep;
  if (a.touchdown - t < o.min_time_left || t - current->liftoff < o.min_time_after_liftoff) return std::nullopt;
  // Any landing of a walking single support's swing, the first footstep of a run included: that walk-to-run swing
  // is placed like any walking one (no flight before it, so follow_focus never moves it). Measured on thesis.yaml
  // (docs/replanning.md, "Carrying the shift"): a robot pushed back lands its walk's last footstep held by the limit
  // and its DCM then runs off backward in the single support before the run, with nothing left to move.

  // e_T = e(t) exp((T − t)/b): the DCM error's growth (ė = e/b) while the VRP follows its plan (3.7).
  const double b = plan.constants().b;
  const Eigen::Vector2d dcm = (state.com + b * state.com_velocity).head<2>();  // (3.1)
  const Eigen::Vector2d error = dcm - ref.dcm.head<2>();
  a.predicted_error = error * std::exp((a.touchdown - t) / b);
  if (a.predicted_error.norm() <= o.deadband) return std::nullopt;

  // The move Δ that makes the plan's DCM at t the measured one: ξ_ref(t) is affine in the footholds (the global
  // system is linear in its targets, the targets affine in the footsteps, x and y alike and apart), so
  // ξ_ref(t; p + Δ) = ξ_ref(t; p) + g Δ with one gain g = ∂ξ_ref,x(t)/∂p_x, read from one plan with the footstep
  // moved 1 m along x (made once per footstep: g(t) does not depend on p). Δ = e(t)/g. The closed form (3.24) gives
  // g ≈ exp(−(T − t)/b) (Δ ≈ e_T) when the later footholds move along; here they stay, and g is smaller by their
  // pull (thesis.yaml: 0.75 × in mid swing).
  std::optional<Plan>& unit_plan = unit_plans_[static_cast<std::size_t>(current - landings_.begin())];
  if (!unit_plan) {
    Scenario unit = nominal_;
    unit.sequences[a.sequence].footsteps[a.footstep].position.x() += 1.0;
    unit_plan = make_plan(unit);
  }
  const double gain = unit_plan->evaluate(t).dcm.x() - nominal_plan_.evaluate(t).dcm.x();
  if (!(std::abs(gain) > 1e-9))  // 1e-9: no foothold pull on the DCM left (it lands long after t); nothing to move
    return std::nullopt;
  a.gain = gain;

  // With replanning, the share s of the move that brings the followed reference's end eCMP onto the sole's edge.
  if (followed != nullptr) a.fraction = edge_fraction(*followed, plan, t);
  // The wanted foothold: the plan's current one (earlier adjustments included) moved by s Δ; then the limits.
  const Eigen::Vector2d nominal_xy = nominal_.sequences[a.sequence].footsteps[a.footstep].position.head<2>();
  const FootState& stance = current->left ? ref.right_foot : ref.left_foot;
  std::tie(a.shift, a.clamped) = limited_shift(*current, swing.spec.to.head<2>() + a.fraction * error / gain,
                                               stance.position.head<2>(), stance.yaw);
  // Then the swing leg's reach from its hip beside the CoM predicted at the touchdown: the move shortened toward the
  // nominal footstep, along the same line (the stance sole's limits hold on it: each keeps a convex set, which holds both
  // its ends).
  if (o.limit_leg_reach) {
    const Eigen::Vector3d com = predicted_com(plan, state, a.touchdown);
    const double lambda =
        within_radius(nominal_xy, a.shift, swing_hip(com, current->left, stance.yaw, o.hip_half_width),
                      reach_radius(swing.spec.to.z(), com, nominal_.robot.leg_length - o.leg_reach_margin));
    if (lambda < 1.0) a.shift *= lambda, a.clamped = true;
  }
  if ((nominal_xy + a.shift - swing.spec.to.head<2>()).norm() < o.min_move) return std::nullopt;
  a.scenario = nominal_;
  a.scenario.sequences[a.sequence].footsteps[a.footstep].position.head<2>() = nominal_xy + a.shift;
  return a;
}

namespace {

/// The walking single support of `plan` at `time`, if it is one with one sole.
const PlanPhase* single_support_at(const Plan& plan, double time) {
  const std::vector<PlanPhase>& ph = plan.phases();
  const auto it = std::upper_bound(ph.begin(), ph.end(), time, [](double t, const PlanPhase& p) { return t < p.t0; });
  if (it == ph.begin() || time >= ph.back().t1) return nullptr;
  const PlanPhase& p = *(it - 1);
  if (p.gait != Gait::walk || p.kind != PhaseKind::single_support || p.support.size() != 1) return nullptr;
  return &p;
}

/// The half-sizes (m) of the sole shrunk by the margin the planner keeps its waypoints within
/// (RobotParams::support_margin); 1e-9 m: a waypoint the planner put on the shrunk edge itself stays on it.
Eigen::Array2d shrunk_half_sole(const PlanConstants& c) {
  return {0.5 * c.foot_length - c.support_margin + 1e-9, 0.5 * c.foot_width - c.support_margin + 1e-9};
}

/// A plan's eCMP at `t` in the frame of the phase's sole (m): along and across it, from its centre.
Eigen::Vector2d ecmp_on_sole(const Plan& plan, const PlanPhase& p, double t) {
  return Eigen::Rotation2Dd(-p.support_yaw.front()) * (plan.evaluate(t).ecmp.head<2>() - p.support.front().head<2>());
}

/// The end of a walking phase approached from inside (1e-6 s before t₁, where the next phase's VRP starts), not
/// before `time`. (3.6): v(t) = v_k + (v_{k+1} − v_k) τ/T within the phase, so its two ends bound it.
double phase_end(const PlanPhase& p, double time) { return std::max(time, p.t1 - 1e-6); }

}  // namespace

bool StepAdjuster::ecmp_leaves_sole(const Plan& plan, double time) {
  if (!std::isfinite(time))
    throw std::invalid_argument("StepAdjuster::ecmp_leaves_sole: expected a finite time, got " + format_number(time));
  const PlanPhase* p = single_support_at(plan, time);
  if (p == nullptr) return false;
  const Eigen::Array2d h = shrunk_half_sole(plan.constants());
  const auto off = [&](double t) { return (ecmp_on_sole(plan, *p, t).array().abs() > h).any(); };
  return off(time) || off(phase_end(*p, time));
}

double StepAdjuster::edge_fraction(const Plan& followed, const Plan& unreplanned, double time) {
  // The replanned end VRP is affine in the footstep's move Δ (the replan system is linear, its targets affine in the
  // footholds): v(Δ) = v₀ + H Δ, with v₀ the followed reference's (the footsteps kept) and v(Δ_full) the
  // unreplanned plan's own v_p (the full move e/g leaves the VRPs where the plan had them). x and y enter with the
  // same coefficients, so v(s Δ_full) = v₀ + s (v_p − v₀): the smallest s ∈ [0, 1] that puts it on the shrunk sole,
  // per axis i of the sole's frame the entry of u₀ + s (u_p − u₀) into [−h_i, h_i].
  const PlanPhase* p = single_support_at(followed, time);
  if (p == nullptr) return 1.0;
  const Eigen::Array2d h = shrunk_half_sole(followed.constants());
  const double end = phase_end(*p, time);
  const Eigen::Vector2d u0 = ecmp_on_sole(followed, *p, end), up = ecmp_on_sole(unreplanned, *p, end);
  if ((up.array().abs() > h).any()) return 1.0;  // the plan's own VRP off the shrunk sole: the full move
  double s = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double d = up(i) - u0(i);
    if (u0(i) > h(i)) s = std::max(s, (h(i) - u0(i)) / d);  // d < 0: u_p is inside, u₀ beyond +h
    if (u0(i) < -h(i)) s = std::max(s, (-h(i) - u0(i)) / d);
  }
  return std::clamp(s, 0.0, 1.0);
}

std::optional<StepAdjustment> StepAdjuster::adjust(const Plan& followed, const Plan& unreplanned,
                                                   const MeasuredState& state) {
  check(followed, state, "StepAdjuster::adjust");
  if (!ecmp_leaves_sole(followed, state.time)) return std::nullopt;
  return adjust_impl(unreplanned, state, &followed);
}

std::optional<StepAdjustment> StepAdjuster::follow_focus(const Replanner& replanner, const Plan& plan,
                                                        const MeasuredState& state) {
  const StepAdjustmentOptions& o = options_;
  check(plan, state, "StepAdjuster::follow_focus");
  const std::vector<PlanPhase>& ph = plan.phases();
  if (ph.size() != nominal_plan_.phases().size() || replanner.nominal().phases().size() != ph.size())
    throw std::invalid_argument("StepAdjuster::follow_focus: expected the plan and Replanner of the scenario, " +
                                std::to_string(nominal_plan_.phases().size()) + " phases, got " +
                                std::to_string(ph.size()) + " and " +
                                std::to_string(replanner.nominal().phases().size()));
  const double t = state.time;
  const std::optional<NextStance> ns = next_middle_stance(plan, t);
  if (!ns) return std::nullopt;
  const std::size_t q = ns->phase, next = ns->next, run = ns->run, stance = ns->stance;
  const GlobalSystem& sys = replanner.stages().system;
  WALKRUN_CHECK(run < sys.focus_targets.size() && stance < sys.focus_targets[run].size(), "a stance of a run");
  const Eigen::Index focus = sys.focus_targets[run][stance];
  if (replanner.free_targets(q)[0] != focus) return std::nullopt;  // not what this replan moved (replan.h)

  // The footstep the next stance stands on: the landing at its touchdown.
  const Landing* const landing = landing_at(ph[next].t0);
  WALKRUN_CHECK(landing != nullptr, "a landing at every stance");
  StepAdjustment a;
  a.sequence = landing->sequence;
  a.footstep = landing->footstep;
  a.touchdown = landing->touchdown;
  a.gain = 1.0;
  if (a.touchdown - t < o.running_min_time_left) return std::nullopt;
  const FootTrack::Swing& swing = (landing->left ? plan.left_foot() : plan.right_foot()).swings()[landing->swing];
  const Eigen::Vector2d wanted = replanner.solution().targets.row(focus).transpose();
  a.predicted_error = wanted - swing.spec.to.head<2>();
  if (a.predicted_error.norm() <= o.deadband) return std::nullopt;
  // The limits around the current stance's sole, in a flight the last stance's.
  const PlanPhase& on = ph[q].kind == PhaseKind::stance ? ph[q] : ph[q - 1];
  std::tie(a.shift, a.clamped) = limited_shift(*landing, wanted, on.support.front().head<2>(), on.support_yaw.front());
  const Eigen::Vector2d nominal_xy = nominal_.sequences[a.sequence].footsteps[a.footstep].position.head<2>();
  if ((nominal_xy + a.shift - swing.spec.to.head<2>()).norm() < o.min_move) return std::nullopt;
  a.scenario = nominal_;
  a.scenario.sequences[a.sequence].footsteps[a.footstep].position.head<2>() =
      nominal_.sequences[a.sequence].footsteps[a.footstep].position.head<2>() + a.shift;
  return a;
}

Eigen::Vector2d StepAdjuster::travel(const Landing& landing) const {
  const FootTrack::Swing& swing =
      (landing.left ? nominal_plan_.left_foot() : nominal_plan_.right_foot()).swings()[landing.swing];
  return (swing.spec.to - swing.spec.from).head<2>();
}

const StepAdjuster::Landing* StepAdjuster::landing_at(double touchdown) const {
  const auto l = std::find_if(landings_.begin(), landings_.end(), [&](const Landing& x) {
    return std::abs(x.touchdown - touchdown) < 1e-9;  // 1e-9 s: the same sum of durations, rounded apart
  });
  return l == landings_.end() ? nullptr : &*l;
}

std::optional<StepAdjuster::NextStance> StepAdjuster::next_middle_stance(const Plan& plan, double t) const {
  const std::vector<PlanPhase>& ph = plan.phases();
  const auto it = std::upper_bound(ph.begin(), ph.end(), t, [](double time, const PlanPhase& p) { return time < p.t0; });
  if (it == ph.begin()) return std::nullopt;
  const auto q = static_cast<std::size_t>(it - ph.begin()) - 1;
  if (ph[q].gait != Gait::run || (ph[q].kind != PhaseKind::stance && ph[q].kind != PhaseKind::flight))
    return std::nullopt;
  // The next stance, and whether it is a middle one (another stance of the run follows it); its place among the
  // run's stances and the run's among the runs, which index GlobalSystem::focus_targets.
  const std::size_t run_sequence = ph[q].sequence;
  std::size_t next = q + 1;
  while (next < ph.size() && ph[next].kind != PhaseKind::stance) ++next;
  if (next >= ph.size() || ph[next].sequence != run_sequence) return std::nullopt;
  bool middle = false;
  for (std::size_t p = next + 1; p < ph.size() && ph[p].sequence == run_sequence; ++p)
    middle = middle || ph[p].kind == PhaseKind::stance;
  if (!middle) return std::nullopt;  // the run-to-walk stance: its focus is the next walk's VRP waypoint
  std::size_t stance = 0;
  for (std::size_t p = 0; p < next; ++p) stance += ph[p].kind == PhaseKind::stance && ph[p].sequence == run_sequence;
  std::size_t run = 0;  // the runs before: scenario sequences of running gait with a smaller index
  for (std::size_t j = 0; j < run_sequence; ++j) run += nominal_.sequences[j].gait == Gait::run;
  return NextStance{q, next, run, stance};
}

Plan StepAdjuster::timed_like_this(const Scenario& adjusted, const char* who) const {
  if (adjusted.sequences.size() != nominal_.sequences.size())
    throw std::invalid_argument(std::string(who) + ": expected the scenario with " +
                                std::to_string(nominal_.sequences.size()) + " sequences, got " +
                                std::to_string(adjusted.sequences.size()));
  Plan base = make_plan(adjusted);
  const std::vector<Landing> as_followed = landings_of(adjusted, base);
  // 1e-9 s: the same sums of the same durations; a footstep's move changes no time.
  if (as_followed.size() != landings_.size() ||
      !std::equal(landings_.begin(), landings_.end(), as_followed.begin(),
                  [](const Landing& a, const Landing& b) { return std::abs(a.touchdown - b.touchdown) < 1e-9; }))
    throw std::invalid_argument(std::string(who) + ": expected a scenario with this StepAdjuster's " +
                                std::to_string(landings_.size()) + " touchdowns at its times, got " +
                                std::to_string(as_followed.size()) + " touchdowns or other times");
  return base;
}

std::optional<StanceTiming> StepAdjuster::adapt_stance_timing(const Scenario& adjusted,
                                                              const MeasuredState& state) const {
  const StepAdjustmentOptions& o = options_;
  check(nominal_plan_, state, "StepAdjuster::adapt_stance_timing");
  const double t = state.time;
  const std::optional<NextStance> ns = next_middle_stance(nominal_plan_, t);
  if (!ns) return std::nullopt;
  const double touchdown = nominal_plan_.phases()[ns->next].t0;
  if (touchdown - t < o.running_min_time_left) return std::nullopt;
  const Landing* const landing = landing_at(touchdown);
  WALKRUN_CHECK(landing != nullptr, "a landing at every stance");
  (void)timed_like_this(adjusted, "StepAdjuster::adapt_stance_timing");
  WALKRUN_CHECK(adjusted.running.has_value(), "a scenario with a run has running parameters");
  StanceTiming r;
  r.sequence = landing->sequence;
  r.footstep = landing->footstep;
  r.touchdown = touchdown;
  const Footstep& step = adjusted.sequences[r.sequence].footsteps[r.footstep];
  r.previous_stance = step.stance.value_or(adjusted.running->stance);
  // A longer stance lets the leg force act longer before the takeoff (4.29), so the measured state needs its focus
  // less far off. The replanned focus f of the stance (replan.h: the freedom of a replan in the stance or flight
  // before it) against the foothold follow_focus can give it, horizontally: a middle stance focuses focus_depth
  // below its sole centre (timeline.h), so the foot follows f within the limits around the current (in a flight the
  // last) stance's sole, and what remains, |f − limited(f)|, is how far the leg force must pivot off the foot. The
  // focus is the replan's free target (checked: free_targets): it does not depend on where the foothold is, only on
  // the timing. A candidate whose focus is not free, or that does not plan, is none (∞).
  const PlanPhase& on = nominal_plan_.phases()[ns->phase].kind == PhaseKind::stance ? nominal_plan_.phases()[ns->phase]
                                                                                       : nominal_plan_.phases()[ns->phase - 1];
  const Eigen::Vector2d nominal_xy = nominal_.sequences[r.sequence].footsteps[r.footstep].position.head<2>();
  const auto offset = [&](double stance) {
    Scenario s = adjusted;
    s.sequences[r.sequence].footsteps[r.footstep].stance = stance;
    ++r.replanners;
    try {
      Replanner replanner(s);
      (void)replanner.replan(state);
      const Eigen::Index focus = replanner.stages().system.focus_targets[ns->run][ns->stance];
      if (replanner.free_targets(ns->phase)[0] != focus) return std::numeric_limits<double>::infinity();
      const Eigen::Vector2d f = replanner.solution().targets.row(focus).transpose();
      const Eigen::Vector2d shift = limited_shift(*landing, f, on.support.front().head<2>(), on.support_yaw.front()).first;
      return (f - (nominal_xy + shift)).norm();
    } catch (const ScenarioError&) {  // a stance time the scenario's rules refuse: not a candidate
    } catch (const PlanningError&) {
    }
    return std::numeric_limits<double>::infinity();
  };
  r.focus_offset_before = offset(r.previous_stance);
  if (!(r.focus_offset_before > o.deadband)) return std::nullopt;
  constexpr int kGrid = 6;
  r.focus_offset = r.focus_offset_before;
  r.stance = r.previous_stance;
  for (int i = 0; i < kGrid; ++i) {
    const double stance = o.min_stance + (o.max_stance - o.min_stance) * i / (kGrid - 1);
    if (std::abs(stance - r.previous_stance) < 1e-9) continue;  // T_s itself: already the baseline
    if (const double e = offset(stance); e < r.focus_offset) r.focus_offset = e, r.stance = stance;
  }
  // Not finite: no candidate planned with its focus free (the baseline's ∞ minus the deadband would accept it).
  if (!std::isfinite(r.focus_offset) || !(r.focus_offset <= r.focus_offset_before - o.deadband)) return std::nullopt;
  return r;
}

void StepAdjuster::retime(const StanceTiming& timing) {
  Scenario s = retimable(timing.sequence, timing.footstep, Gait::run, timing.stance);
  s.sequences[timing.sequence].footsteps[timing.footstep].stance = timing.stance;
  adopt_timing(std::move(s));
}

std::optional<StepTiming> StepAdjuster::adapt_timing(const Scenario& adjusted, const MeasuredState& state) const {
  const StepAdjustmentOptions& o = options_;
  check(nominal_plan_, state, "StepAdjuster::adapt_timing");
  const double t = state.time;
  const auto current = std::upper_bound(landings_.begin(), landings_.end(), t,
                                        [](double time, const Landing& l) { return time < l.touchdown; });
  if (current == landings_.end() || current->liftoff > t) return std::nullopt;
  if (nominal_.sequences[current->sequence].gait != Gait::walk) return std::nullopt;
  // The footstep law's lift-off window, for the same reason: the stance change's transient is no push.
  if (t - current->liftoff < o.min_time_after_liftoff) return std::nullopt;
  const Plan base = timed_like_this(adjusted, "StepAdjuster::adapt_timing");
  const PlanSample ref = base.evaluate(t);
  if (ref.gait != Gait::walk || ref.phase != PhaseKind::single_support) return std::nullopt;

  const double touchdown = current->touchdown;
  const double stance_yaw = (current->left ? ref.right_foot : ref.left_foot).yaw;  // the swing hip's side (swing_hip)
  const double lo = std::max(current->liftoff + o.min_single_support, t + o.min_retimed_time_left);
  const double hi = touchdown - o.min_retime;
  if (!(lo <= hi)) return std::nullopt;
  const double b = base.constants().b;
  const Eigen::Vector2d dcm = (state.com + b * state.com_velocity).head<2>();  // (3.1)
  // e_T(T') = (ξ(t) − ξ_ref(t; T')) exp((T' − t)/b): the error's growth ė = e/b (3.7) until the touchdown T'.
  const auto predicted = [&](const Plan& p, double at) {
    return ((dcm - p.evaluate(t).dcm.head<2>()) * std::exp((at - t) / b)).norm();
  };
  // Not for a robot behind its plan: an earlier touchdown moves every later event earlier, which leaves a robot
  // pushed back even less time to catch up — the one-swing e_T does not see that. Measured on thesis.yaml, mid single
  // support (docs/replanning.md): retimed backward pushes fell at 0.47 m g where the footstep law alone survives
  // 0.53, the second retime coming in the next swing, where the DCM had swung sideways but the CoM still lagged
  // 0.1 m. So neither the DCM's nor the CoM's error against the plan with the footsteps unmoved (the nominal one,
  // retimed so far: a moved footstep's plan has its CoM elsewhere at t) may point against the step's direction of
  // travel u (the nominal swing's, lift-off foothold to landing; not the CoM velocity, which the sway turns sideways
  // in a single support) by more than sideways.
  const Eigen::Vector2d u = travel(*current);
  const auto behind = [&](const Eigen::Vector2d& e) {
    const Eigen::Vector2d along = u.normalized();
    const double ahead = e.dot(along), sideways = std::abs(e.x() * along.y() - e.y() * along.x());
    return ahead < 0.0 && -ahead > sideways;
  };
  const PlanSample planned = nominal_plan_.evaluate(t);  // the footsteps where the scenario has them
  if (u.norm() > kInPlace &&
      (behind(dcm - planned.dcm.head<2>()) || behind((state.com - planned.com).head<2>())))
    return std::nullopt;
  StepTiming r;
  r.sequence = current->sequence;
  r.footstep = current->footstep;
  r.liftoff = current->liftoff;
  r.previous_touchdown = touchdown;
  r.predicted_error_before = predicted(base, touchdown);
  r.plans = 1;
  // The footstep's single_support sets its swing's duration: T' = T − (T_SS − T_SS'). Its plan's own touchdown is
  // read back (a walk's first swing after a run is shorter than its T_SS: scenario.h), so T' is the plan's.
  const Footstep& step = adjusted.sequences[r.sequence].footsteps[r.footstep];
  const double single_support = step.single_support.value_or(adjusted.walking.single_support);
  const auto retimed = [&](double at) -> std::pair<double, double> {  // (|e_T(T')|, T')
    Scenario s = adjusted;
    s.sequences[r.sequence].footsteps[r.footstep].single_support = single_support - (touchdown - at);
    ++r.plans;
    try {
      const Plan p = make_plan(s);
      const double landed = landings_of(s, p)[static_cast<std::size_t>(current - landings_.begin())].touchdown;
      // Not a touchdown the swing leg cannot reach its footstep at (StepAdjustmentOptions::leg_reach_margin): an
      // earlier one leaves the CoM farther behind a footstep moved forward.
      const Eigen::Vector3d com = predicted_com(p, state, landed);
      if (o.limit_leg_reach &&
          (step.position.head<2>() - swing_hip(com, current->left, stance_yaw, o.hip_half_width)).norm() >
              reach_radius(step.position.z(), com, nominal_.robot.leg_length - o.leg_reach_margin))
        return {std::numeric_limits<double>::infinity(), at};
      return {predicted(p, landed), landed};
    } catch (const ScenarioError&) {  // a timing the scenario's rules refuse (a walk after a run): not a candidate
    } catch (const PlanningError&) {
    }
    return {std::numeric_limits<double>::infinity(), at};
  };
  // A grid of 8 touchdowns on [lo, hi], then a golden-section search of 5 evaluations on the grid's least and its
  // neighbours (1 + 8 + 5 = 14 plans, within adapt_timing's documented 15): e_T is smooth in T' (the plan's DCM is
  // analytic in every duration), and a minimum between grid points is bracketed by the grid's neighbours.
  constexpr int kGrid = 8, kGolden = 5;
  const double h = (hi - lo) / (kGrid - 1);
  std::pair<double, double> best{std::numeric_limits<double>::infinity(), hi};
  double best_at = hi;
  for (int i = 0; i < kGrid; ++i) {
    const double at = lo + h * i;
    const auto e = retimed(at);
    if (e.first < best.first) best = e, best_at = at;
  }
  // Golden section on [a, c]: two interior points, then one new one per step (the kept one is reused).
  double a = std::max(lo, best_at - h), c = std::min(hi, best_at + h);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = c - phi * (c - a), x2 = a + phi * (c - a);
  std::pair<double, double> e1 = retimed(x1), e2 = retimed(x2);
  for (int i = 0;; ++i) {
    if (e1.first < best.first) best = e1;
    if (e2.first < best.first) best = e2;
    if (i == kGolden - 2) break;
    if (e1.first < e2.first) {
      c = x2, x2 = x1, e2 = e1;
      x1 = c - phi * (c - a), e1 = retimed(x1);
    } else {
      a = x1, x1 = x2, e1 = e2;
      x2 = a + phi * (c - a), e2 = retimed(x2);
    }
  }
  if (!(best.first <= r.predicted_error_before - o.deadband)) return std::nullopt;
  r.touchdown = best.second;
  r.predicted_error = best.first;
  r.single_support = single_support - (touchdown - r.touchdown);
  return r;
}

void carry_into_later_footsteps(Scenario& scenario, const CarriedShift& c) {
  for (std::size_t j = c.sequence; j < scenario.sequences.size(); ++j)
    for (std::size_t i = j == c.sequence ? c.footstep + 1 : 0; i < scenario.sequences[j].footsteps.size(); ++i)
      scenario.sequences[j].footsteps[i].position.head<2>() += c.shift;
}

std::optional<CarriedShift> StepAdjuster::carried_shift(const Scenario& adjusted, double touchdown) const {
  if (!options_.carry_shift) return std::nullopt;
  bool same_shape = adjusted.sequences.size() == nominal_.sequences.size();
  for (std::size_t j = 0; same_shape && j < nominal_.sequences.size(); ++j)
    same_shape = adjusted.sequences[j].footsteps.size() == nominal_.sequences[j].footsteps.size();
  if (!same_shape)
    throw std::invalid_argument("StepAdjuster::carried_shift: expected the scenario's " +
                                std::to_string(landings_.size()) + " footsteps in " +
                                std::to_string(nominal_.sequences.size()) + " sequences, got another shape");
  const Landing* const landing = landing_at(touchdown);
  // A walking footstep, or a run's first one after a walk (the walk-to-run swing, placed by the walking law). At a
  // walking touchdown the double support follows and no later swing is under way; at the walk-to-run one the other
  // foot is in the air (it took off at the end of the walk-to-run stance) and its target moves with the carry: the
  // simulation hands that swing over to its new track, as for a moved footstep.
  if (landing == nullptr) return std::nullopt;
  const std::size_t j = landing->sequence;
  const bool walk_to_run = landing->footstep == 0 && j > 0 && nominal_.sequences[j - 1].gait == Gait::walk;
  if (nominal_.sequences[j].gait != Gait::walk && !walk_to_run) return std::nullopt;
  CarriedShift c{landing->sequence, landing->footstep, landing->touchdown, Eigen::Vector2d::Zero()};
  c.shift = adjusted.sequences[c.sequence].footsteps[c.footstep].position.head<2>() -
            nominal_.sequences[c.sequence].footsteps[c.footstep].position.head<2>();
  if (c.shift.norm() == 0.0) return std::nullopt;  // exactly: an unmoved footstep is a copy of the nominal one
  return c;
}

void StepAdjuster::carry(const CarriedShift& c) {
  if (!(c.sequence < nominal_.sequences.size() && c.footstep < nominal_.sequences[c.sequence].footsteps.size() &&
        c.shift.allFinite()))
    throw std::invalid_argument("StepAdjuster::carry: expected a footstep of the scenario and a finite shift, got "
                                "sequence " + std::to_string(c.sequence) + ", footstep " + std::to_string(c.footstep));
  Scenario carried = nominal_;
  carried.sequences[c.sequence].footsteps[c.footstep].position.head<2>() += c.shift;
  carry_into_later_footsteps(carried, c);
  Plan p = make_plan(carried);  // may throw: nothing changed yet; positions only, so the landings stay
  nominal_ = std::move(carried);
  nominal_plan_ = std::move(p);
  unit_plans_.assign(landings_.size(), std::nullopt);  // the gains are differences against nominal_plan_
}

void StepAdjuster::retime(const StepTiming& timing) {
  Scenario s = retimable(timing.sequence, timing.footstep, Gait::walk, timing.single_support);
  s.sequences[timing.sequence].footsteps[timing.footstep].single_support = timing.single_support;
  adopt_timing(std::move(s));
}

Scenario StepAdjuster::retimable(std::size_t sequence, std::size_t footstep, Gait gait, double duration) const {
  if (!(sequence < nominal_.sequences.size() && footstep < nominal_.sequences[sequence].footsteps.size() &&
        nominal_.sequences[sequence].gait == gait && std::isfinite(duration) && duration > 0.0))
    throw std::invalid_argument(std::string("StepAdjuster::retime: expected a ") +
                                (gait == Gait::walk ? "walking" : "running") +
                                " footstep of the scenario and a positive duration, got sequence " +
                                std::to_string(sequence) + ", footstep " + std::to_string(footstep) + ", " +
                                format_number(duration) + " s");
  return nominal_;
}

void StepAdjuster::adopt_timing(Scenario retimed) {
  Plan p = make_plan(retimed);  // may throw: nothing changed yet
  std::vector<Landing> l = landings_of(retimed, p);
  nominal_ = std::move(retimed);
  nominal_plan_ = std::move(p);
  landings_ = std::move(l);
  unit_plans_.assign(landings_.size(), std::nullopt);  // the gains depend on the timing
}

std::optional<StepAdjustment> adjust_next_footstep(const Scenario& nominal, const Plan& plan, const MeasuredState& state,
                                                   const StepAdjustmentOptions& o) {
  return StepAdjuster(nominal, o).adjust(plan, state);
}

}  // namespace walkrun
