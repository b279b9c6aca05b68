// Step adjustment in walking (step_adjust.h; issue 18, item 2).
#include "walkrun/core/step_adjust.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "walkrun/core/format.h"
#include "walkrun/core/planner.h"

namespace walkrun {

namespace {

void check_option(const char* name, double value, bool zero_allowed) {
  if (!std::isfinite(value) || value < 0.0 || (!zero_allowed && value == 0.0))
    throw std::invalid_argument(std::string("adjust_next_footstep: ") + name + ": expected a " +
                                (zero_allowed ? "non-negative" : "positive") + " finite length or time, got " +
                                format_number(value));
}

}  // namespace

std::optional<StepAdjustment> adjust_next_footstep(const Scenario& nominal, const Plan& plan, const MeasuredState& state,
                                                   const StepAdjustmentOptions& o) {
  check_option("deadband", o.deadband, true);
  check_option("max_shift", o.max_shift, false);
  check_option("max_reach", o.max_reach, false);
  check_option("min_width", o.min_width, false);
  check_option("min_time_left", o.min_time_left, true);
  if (!(std::isfinite(state.time) && state.time >= 0.0 && state.time < plan.duration()) ||
      !state.com.allFinite() || !state.com_velocity.allFinite())
    throw std::invalid_argument("adjust_next_footstep: expected a finite state at a time in [0, " +
                                format_number(plan.duration()) + ") s, got t = " + format_number(state.time) + " s");
  const double t = state.time;
  const PlanSample ref = plan.evaluate(t);
  if (ref.gait != Gait::walk || ref.phase != PhaseKind::single_support) return std::nullopt;

  // The swing in progress and its place among all swings by touchdown time: every footstep of the scenario, in
  // order, is the landing of one swing (walks and runs alike), so the k-th touchdown lands on the k-th footstep.
  struct Landing {
    double touchdown;
    bool left;
    const FootTrack::Swing* swing;
  };
  std::vector<Landing> landings;
  for (const bool left : {true, false})
    for (const FootTrack::Swing& sw : (left ? plan.left_foot() : plan.right_foot()).swings())
      landings.push_back({sw.t0 + sw.spec.duration, left, &sw});
  std::sort(landings.begin(), landings.end(), [](const Landing& a, const Landing& b) { return a.touchdown < b.touchdown; });
  std::size_t footsteps = 0;
  for (const Sequence& s : nominal.sequences) footsteps += s.footsteps.size();
  if (footsteps != landings.size())
    throw std::invalid_argument("adjust_next_footstep: expected the plan of the scenario, " + std::to_string(footsteps) +
                                " footsteps, got a plan of " + std::to_string(landings.size()) + " swings");
  const auto current = std::find_if(landings.begin(), landings.end(), [&](const Landing& l) {
    return l.swing->t0 <= t && t < l.touchdown;
  });
  if (current == landings.end()) return std::nullopt;  // single support without a swing: not a plan of walkrun's
  StepAdjustment a;
  a.touchdown = current->touchdown;
  if (a.touchdown - t < o.min_time_left) return std::nullopt;
  std::size_t k = static_cast<std::size_t>(current - landings.begin());
  for (a.sequence = 0; k >= nominal.sequences[a.sequence].footsteps.size(); ++a.sequence)
    k -= nominal.sequences[a.sequence].footsteps.size();
  a.footstep = k;
  if (nominal.sequences[a.sequence].gait != Gait::walk) return std::nullopt;

  // e_T = e(t) exp((T − t)/b): the DCM error's growth (ė = e/b) while the VRP follows its plan (3.7).
  const double b = plan.constants().b;
  const Eigen::Vector2d dcm = (state.com + b * state.com_velocity).head<2>();  // (3.1)
  const Eigen::Vector2d error = dcm - ref.dcm.head<2>();
  a.predicted_error = error * std::exp((a.touchdown - t) / b);
  if (a.predicted_error.norm() <= o.deadband) return std::nullopt;

  // The move Δ that makes the plan's DCM at t the measured one: ξ_ref(t) is affine in the footholds (the global
  // system is linear in its targets, the targets affine in the footsteps, x and y alike and apart), so
  // ξ_ref(t; p + Δ) = ξ_ref(t; p) + g Δ with one gain g = ∂ξ_ref,x(t)/∂p_x, read from one plan with the footstep
  // moved 1 m along x. Δ = e(t)/g. The closed form (3.24) gives g ≈ exp(−(T − t)/b) (Δ ≈ e_T) when the later
  // footholds move along; here they stay, and g is smaller by their pull (thesis.yaml: 0.75 × in mid swing).
  Scenario unit = nominal;
  unit.sequences[a.sequence].footsteps[a.footstep].position.x() += 1.0;
  const double gain = make_plan(unit).evaluate(t).dcm.x() - make_plan(nominal).evaluate(t).dcm.x();
  if (!(std::abs(gain) > 1e-9))  // 1e-9: no foothold pull on the DCM left (it lands long after t); nothing to move
    return std::nullopt;
  a.gain = gain;

  // The wanted foothold: the plan's current one (earlier adjustments included) moved by Δ; then the limits.
  const Eigen::Vector2d nominal_xy = nominal.sequences[a.sequence].footsteps[a.footstep].position.head<2>();
  const Eigen::Vector2d wanted = current->swing->spec.to.head<2>() - nominal_xy + error / gain;
  Eigen::Vector2d shift = wanted;
  if (shift.norm() > o.max_shift) shift *= o.max_shift / shift.norm();
  // In the stance sole's frame (yaw ψ_s): sideways at least min_width toward the swinging foot's side, at most
  // max_reach away.
  const FootState& stance = current->left ? ref.right_foot : ref.left_foot;
  const Eigen::Rotation2Dd to_world(stance.yaw);
  Eigen::Vector2d d = to_world.inverse() * (nominal_xy + shift - stance.position.head<2>());
  const double side = current->left ? 1.0 : -1.0;  // +y of the stance sole is the left
  if (side * d.y() < o.min_width) d.y() = side * o.min_width;
  if (d.norm() > o.max_reach) d *= o.max_reach / d.norm();
  a.shift = stance.position.head<2>() + to_world * d - nominal_xy;
  a.clamped = (a.shift - wanted).norm() > 1e-12;  // 1e-12 m: rounding of the frame change, far below any limit
  a.scenario = nominal;
  a.scenario.sequences[a.sequence].footsteps[a.footstep].position.head<2>() = nominal_xy + a.shift;
  return a;
}

}  // namespace walkrun
