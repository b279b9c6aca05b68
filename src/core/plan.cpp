#include "walkrun/core/plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"

namespace walkrun {

Plan::Plan(PlanConstants constants, std::vector<TimelinePhase> phases, std::vector<Segment> segments,
           FootTrack left_foot, FootTrack right_foot)
    : constants_(constants),
      phases_(std::move(phases)),
      segments_(std::move(segments)),
      left_foot_(std::move(left_foot)),
      right_foot_(std::move(right_foot)) {
  if (phases_.empty() || phases_.size() != segments_.size())
    throw std::invalid_argument("Plan: expected one segment per phase and at least one phase, got " +
                                std::to_string(phases_.size()) + " phases and " + std::to_string(segments_.size()) +
                                " segments");
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    const bool contiguous = i == 0 ? phases_[i].t0 == 0.0 : phases_[i].t0 == phases_[i - 1].t1;
    if (!contiguous || !(phases_[i].t1 > phases_[i].t0))
      throw std::invalid_argument("Plan: expected contiguous phases of positive duration from t = 0, got phase " +
                                  std::to_string(i) + " [" + std::to_string(phases_[i].t0) + ", " +
                                  std::to_string(phases_[i].t1) + "]");
  }
}

PlanSample Plan::evaluate_in_phase(std::size_t index, double t_local) const {
  if (index >= phases_.size())
    throw std::out_of_range("Plan::evaluate_in_phase: expected a phase index < " + std::to_string(phases_.size()) +
                            ", got " + std::to_string(index));
  const TimelinePhase& phase = phases_[index];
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
  out.leg_force = constants_.mass / (constants_.b * constants_.b) * (out.com - out.ecmp);  // (3.4)
  out.left_foot = left_foot_.state(out.t);
  out.right_foot = right_foot_.state(out.t);
  WALKRUN_CHECK(out.com.allFinite() && out.dcm.allFinite() && out.vrp.allFinite(), "non-finite plan sample");
  return out;
}

PlanSample Plan::evaluate(double t) const {
  if (!(t >= 0.0)) {  // also NaN → start; a NaN time is a caller bug but must not produce NaN states
    WALKRUN_CHECK(!std::isnan(t), "Plan::evaluate called with NaN time");
    PlanSample s = evaluate_in_phase(0, 0.0);
    s.t = t;
    s.gait = Gait::stand;
    s.phase = PhaseKind::stand;
    return s;
  }
  if (t > duration()) {
    PlanSample s = evaluate_in_phase(phases_.size() - 1, phases_.back().duration());
    s.t = t;
    s.gait = Gait::stand;
    s.phase = PhaseKind::stand;
    return s;
  }
  // The phase whose [t0, t1) contains t; the final time belongs to the last phase.
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t, [](double tt, const TimelinePhase& p) { return tt < p.t0; });
  const std::size_t index = static_cast<std::size_t>(std::distance(phases_.begin(), it)) - 1;
  return evaluate_in_phase(index, std::min(t - phases_[index].t0, phases_[index].duration()));
}

}  // namespace walkrun
