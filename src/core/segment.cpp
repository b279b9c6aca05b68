#include "walkrun/core/segment.h"

#include "walkrun/core/mutation.h"
#include "walkrun/core/polynomial.h"

namespace walkrun {

namespace {

SegmentState from_com(const Eigen::Vector3d& x, const Eigen::Vector3d& xd, const Eigen::Vector3d& xdd, double b) {
  SegmentState s;
  s.com = x;
  s.com_velocity = xd;
  s.com_acceleration = xdd;
  s.dcm = x + b * xd;           // (3.1)
  s.dcm_velocity = xd + b * xdd;  // time derivative of (3.1)
  s.vrp = x - b * b * xdd;      // (3.6): m ẍ = m/b² (x − v)
  return s;
}

struct Evaluator {
  const PlanConstants& c;
  double t;

  SegmentState operator()(const WalkingSegment& s) const {
    // (5.54)/(3.16): ξ(t) = α_ξ v_0 + β_ξ v_T + γ_ξ ξ_T;  (5.55)/(3.21): x(t) = α_x v_0 + β_x v_T + γ_x ξ_T + δ_x x_0.
    const DcmWeights d = s.phase.dcm_weights(t);
    const ComWeights w = s.phase.com_weights(t);
    const double f = s.phase.interpolation(t);
    SegmentState out;
    out.dcm = (d.alpha * s.vrp_start + d.beta * s.vrp_end + d.gamma * s.dcm_end).transpose();
    out.com = (w.alpha * s.vrp_start + w.beta * s.vrp_end + w.gamma * s.dcm_end + w.delta * s.com_start).transpose();
    // mutant vrp_interpolation_reversed: (3.9) from v_T to v_0.
    if (mutation::active(mutation::Mutant::vrp_interpolation_reversed))
      out.vrp = ((1.0 - f) * s.vrp_end + f * s.vrp_start).transpose();
    else
      out.vrp = ((1.0 - f) * s.vrp_start + f * s.vrp_end).transpose();  // (3.9)
    out.com_velocity = (out.dcm - out.com) / c.b;                     // (3.2)
    out.dcm_velocity = (out.dcm - out.vrp) / c.b;                     // (3.7)
    out.com_acceleration = (out.com - out.vrp) / (c.b * c.b);         // (3.6) with ẍ = F_com/m
    return out;
  }

  SegmentState operator()(const StanceSegment& s) const {
    const Eigen::Vector3d px = polynomial_state<6>(s.x, t), py = polynomial_state<6>(s.y, t), pz = polynomial_state<5>(s.z, t);  // (4.16), (4.8)
    return from_com({px(0), py(0), pz(0)}, {px(1), py(1), pz(1)}, {px(2), py(2), pz(2)}, c.b);
  }

  SegmentState operator()(const FlightSegment& s) const {
    const Eigen::Vector3d g(0.0, 0.0, -c.gravity);
    // mutant flight_gravity_sign: the position of (4.2) with +g (velocity and acceleration as planned).
    const Eigen::Vector3d gx = mutation::active(mutation::Mutant::flight_gravity_sign) ? Eigen::Vector3d(-g) : g;
    return from_com(s.position + s.velocity * t + gx * (0.5 * t * t), s.velocity + g * t, g, c.b);  // (4.2)/(4.3)
  }
};

}  // namespace

SegmentState evaluate_segment(const Segment& segment, const PlanConstants& constants, double t) {
  return std::visit(Evaluator{constants, t}, segment);
}

}  // namespace walkrun
