#include "walkrun/core/plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "walkrun/core/check.h"
#include "walkrun/core/format.h"
#include "walkrun/core/mutation.h"

namespace walkrun {

namespace {

struct FiniteSegment {
  bool operator()(const WalkingSegment& s) const {
    return s.vrp_start.allFinite() && s.vrp_end.allFinite() && s.dcm_end.allFinite() && s.com_start.allFinite() &&
           std::isfinite(s.phase.duration());
  }
  bool operator()(const StanceSegment& s) const { return s.x.allFinite() && s.y.allFinite() && s.z.allFinite(); }
  bool operator()(const FlightSegment& s) const { return s.position.allFinite() && s.velocity.allFinite(); }
};

void require_positive(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    throw std::invalid_argument(std::string("Plan: expected a positive finite ") + name + ", got " + format_number(v));
}

}  // namespace

Plan::Plan(PlanConstants constants, std::vector<PlanPhase> phases, std::vector<Segment> segments,
           FootTrack left_foot, FootTrack right_foot)
    : constants_(constants),
      phases_(std::move(phases)),
      segments_(std::move(segments)),
      left_foot_(std::move(left_foot)),
      right_foot_(std::move(right_foot)) {
  require_positive("mass", constants_.mass);
  require_positive("gravity", constants_.gravity);
  require_positive("vrp_height", constants_.vrp_height);
  require_positive("b", constants_.b);
  require_positive("foot_length", constants_.foot_length);
  require_positive("foot_width", constants_.foot_width);
  if (phases_.empty() || phases_.size() != segments_.size())
    throw std::invalid_argument("Plan: expected one segment per phase and at least one phase, got " +
                                std::to_string(phases_.size()) + " phases and " + std::to_string(segments_.size()) +
                                " segments");
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    const bool contiguous = i == 0 ? phases_[i].t0 == 0.0 : phases_[i].t0 == phases_[i - 1].t1;
    if (!contiguous || !(phases_[i].t1 > phases_[i].t0) || !std::isfinite(phases_[i].t1))
      throw std::invalid_argument("Plan: expected contiguous phases of positive finite duration from t = 0, got phase " +
                                  std::to_string(i) + " [" + format_number(phases_[i].t0) + ", " +
                                  format_number(phases_[i].t1) + "]");
    PlanPhase& p = phases_[i];
    if (p.support_yaw.empty())  // a phase put together without yaws has its soles at yaw 0
      for (std::size_t k = 0; k < p.support.size(); ++k) p.support_yaw.push_back(0.0);
    if (p.support_yaw.size() != p.support.size() || p.support_feet.size() != p.support.size() ||
        !std::all_of(p.support_yaw.begin(), p.support_yaw.end(), [](double y) { return std::isfinite(y); }))
      throw std::invalid_argument("Plan: expected one foot and one finite yaw per support sole, got phase " +
                                  std::to_string(i) + " with " + std::to_string(p.support.size()) + " soles, " +
                                  std::to_string(p.support_feet.size()) + " feet and " +
                                  std::to_string(p.support_yaw.size()) + " yaws");
    if (!std::visit(FiniteSegment{}, segments_[i]))
      throw std::invalid_argument("Plan: expected finite coefficients, got a non-finite one in the segment of phase " +
                                  std::to_string(i));
  }
}

PlanSample Plan::evaluate_in_phase(std::size_t index, double t_local) const {
  if (index >= phases_.size())
    throw std::out_of_range("Plan::evaluate_in_phase: expected a phase index < " + std::to_string(phases_.size()) +
                            ", got " + std::to_string(index));
  if (!std::isfinite(t_local))
    throw std::invalid_argument("Plan::evaluate_in_phase: expected a finite local time, got " + format_number(t_local));
  const PlanPhase& phase = phases_[index];
  PlanSample out;
  out.t = phase.t0 + t_local;
  out.gait = phase.gait;
  out.phase = phase.kind;
  const SegmentState d = evaluate_segment(segments_[index], constants_, t_local);
  out.com = d.com;
  out.com_velocity = d.com_velocity;
  out.com_acceleration = d.com_acceleration;
  out.dcm = d.dcm;
  out.dcm_velocity = d.dcm_velocity;
  out.vrp = d.vrp;
  out.ecmp = out.vrp - Eigen::Vector3d(0.0, 0.0, constants_.vrp_height);                   // (3.5)
  // mutant leg_force_without_gravity: the force line through the VRP, not the eCMP (3.4): m ẍ without m g.
  out.leg_force = constants_.mass / (constants_.b * constants_.b) *
                  (out.com - (mutation::active(mutation::Mutant::leg_force_without_gravity) ? out.vrp : out.ecmp));  // (3.4)
  out.left_foot = left_foot_.state(out.t);
  out.right_foot = right_foot_.state(out.t);
  // Finite coefficients (checked by the constructor) evaluated at a finite time inside [0, T] stay finite unless
  // they overflow, which the planner's magnitudes exclude: a non-finite state here is a broken invariant.
  WALKRUN_CHECK(out.com.allFinite() && out.dcm.allFinite() && out.vrp.allFinite(), "non-finite plan sample");
  return out;
}

Plan::Locus Plan::locate(double t, std::size_t hint) const {
  if (!(t >= 0.0)) return {0, 0.0, true};
  if (t > duration()) return {phases_.size() - 1, phases_.back().duration(), true};
  // The phase whose [t0, t1) contains t; the final time belongs to the last phase. Phases are contiguous
  // (t0 of i + 1 is t1 of i, bit for bit), so "t0_i ≤ t < t0_{i+1}" decides membership.
  auto contains = [&](std::size_t i) {
    return phases_[i].t0 <= t && (i + 1 == phases_.size() || t < phases_[i + 1].t0);
  };
  std::size_t index = phases_.size();
  if (hint < phases_.size() && contains(hint)) index = hint;
  else if (hint + 1 < phases_.size() && contains(hint + 1)) index = hint + 1;
  else {
    auto it = std::upper_bound(phases_.begin(), phases_.end(), t, [](double tt, const PlanPhase& p) { return tt < p.t0; });
    index = static_cast<std::size_t>(std::distance(phases_.begin(), it)) - 1;
  }
  return {index, std::min(t - phases_[index].t0, phases_[index].duration()), false};
}

PlanSample Plan::evaluate(double t) const {
  if (std::isnan(t)) throw std::invalid_argument("Plan::evaluate: expected a time, got NaN");
  const Locus l = locate(t, 0);
  PlanSample s = evaluate_in_phase(l.index, l.t_local);
  if (l.standing) {  // before the start or after the end: the start/end state, standing
    s.t = t;
    s.gait = Gait::stand;
    s.phase = PhaseKind::stand;
  }
  return s;
}

PlanSamples Plan::sample(std::span<const double> times) const {
  PlanSamples out;
  sample(times, out);
  return out;
}

void Plan::sample(std::span<const double> times, PlanSamples& out) const {
  const auto n = static_cast<Eigen::Index>(times.size());
  for (std::size_t k = 0; k < times.size(); ++k)
    if (std::isnan(times[k]))
      throw std::invalid_argument("Plan::sample: expected times, got NaN at index " + std::to_string(k));
  out.times.resize(n);
  for (PlanSamples::Rows3* m : {&out.com, &out.com_velocity, &out.com_acceleration, &out.dcm, &out.dcm_velocity,
                                &out.vrp, &out.ecmp, &out.leg_force, &out.left_foot, &out.left_foot_velocity,
                                &out.left_foot_acceleration, &out.right_foot, &out.right_foot_velocity,
                                &out.right_foot_acceleration})
    m->resize(n, 3);
  for (Eigen::VectorXd* v : {&out.left_foot_yaw, &out.left_foot_yaw_rate, &out.left_foot_yaw_acceleration,
                             &out.right_foot_yaw, &out.right_foot_yaw_rate, &out.right_foot_yaw_acceleration})
    v->resize(n);
  out.left_contact.resize(n);
  out.right_contact.resize(n);
  out.gait.resize(times.size());
  out.phase.resize(times.size());
  out.phase_index.resize(n);
  std::size_t hint = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = times[static_cast<std::size_t>(k)];
    const Locus l = locate(t, hint);
    hint = l.index;
    const PlanSample s = evaluate_in_phase(l.index, l.t_local);  // the same arithmetic as evaluate()
    out.times(k) = t;
    out.com.row(k) = s.com.transpose();
    out.com_velocity.row(k) = s.com_velocity.transpose();
    out.com_acceleration.row(k) = s.com_acceleration.transpose();
    out.dcm.row(k) = s.dcm.transpose();
    out.dcm_velocity.row(k) = s.dcm_velocity.transpose();
    out.vrp.row(k) = s.vrp.transpose();
    out.ecmp.row(k) = s.ecmp.transpose();
    out.leg_force.row(k) = s.leg_force.transpose();
    out.left_foot.row(k) = s.left_foot.position.transpose();
    out.left_foot_velocity.row(k) = s.left_foot.velocity.transpose();
    out.left_foot_acceleration.row(k) = s.left_foot.acceleration.transpose();
    out.right_foot.row(k) = s.right_foot.position.transpose();
    out.right_foot_velocity.row(k) = s.right_foot.velocity.transpose();
    out.right_foot_acceleration.row(k) = s.right_foot.acceleration.transpose();
    out.left_foot_yaw(k) = s.left_foot.yaw;
    out.left_foot_yaw_rate(k) = s.left_foot.yaw_rate;
    out.left_foot_yaw_acceleration(k) = s.left_foot.yaw_acceleration;
    out.right_foot_yaw(k) = s.right_foot.yaw;
    out.right_foot_yaw_rate(k) = s.right_foot.yaw_rate;
    out.right_foot_yaw_acceleration(k) = s.right_foot.yaw_acceleration;
    out.left_contact(k) = s.left_foot.in_contact;
    out.right_contact(k) = s.right_foot.in_contact;
    out.gait[static_cast<std::size_t>(k)] = l.standing ? Gait::stand : s.gait;
    out.phase[static_cast<std::size_t>(k)] = l.standing ? PhaseKind::stand : s.phase;
    out.phase_index(k) = static_cast<int>(l.index);
  }
}

PlanSample PlanSamples::row(Eigen::Index k) const {
  if (k < 0 || k >= size())
    throw std::out_of_range("PlanSamples::row: expected an index < " + std::to_string(size()) + ", got " +
                            std::to_string(k));
  PlanSample s;
  s.t = times(k);
  s.gait = gait[static_cast<std::size_t>(k)];
  s.phase = phase[static_cast<std::size_t>(k)];
  s.com = com.row(k).transpose();
  s.com_velocity = com_velocity.row(k).transpose();
  s.com_acceleration = com_acceleration.row(k).transpose();
  s.dcm = dcm.row(k).transpose();
  s.dcm_velocity = dcm_velocity.row(k).transpose();
  s.vrp = vrp.row(k).transpose();
  s.ecmp = ecmp.row(k).transpose();
  s.leg_force = leg_force.row(k).transpose();
  s.left_foot = {left_foot.row(k).transpose(), left_foot_velocity.row(k).transpose(),
                 left_foot_acceleration.row(k).transpose(), left_foot_yaw(k), left_foot_yaw_rate(k),
                 left_foot_yaw_acceleration(k), bool(left_contact(k))};
  s.right_foot = {right_foot.row(k).transpose(), right_foot_velocity.row(k).transpose(),
                  right_foot_acceleration.row(k).transpose(), right_foot_yaw(k), right_foot_yaw_rate(k),
                  right_foot_yaw_acceleration(k), bool(right_contact(k))};
  return s;
}

std::vector<Touchdown> plan_touchdowns(const Plan& plan) {
  std::vector<Touchdown> out;
  for (const Foot foot : {Foot::left, Foot::right}) {
    const std::vector<FootTrack::Swing>& swings = (foot == Foot::left ? plan.left_foot() : plan.right_foot()).swings();
    for (std::size_t i = 0; i < swings.size(); ++i)
      out.push_back({foot, i, swings[i].t0 + swings[i].spec.duration, swings[i].spec.to, swings[i].spec.to_yaw});
  }
  // The feet alternate (scenario validation): two touchdowns never share a time. stable_sort: left first if they did.
  std::stable_sort(out.begin(), out.end(), [](const Touchdown& a, const Touchdown& b) { return a.t < b.t; });
  return out;
}

}  // namespace walkrun
