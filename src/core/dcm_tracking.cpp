#include "walkrun/core/dcm_tracking.h"
#include "walkrun/core/format.h"

#include <cmath>
#include <stdexcept>

namespace walkrun {

DcmTrackingCommand dcm_tracking(const PlanSample& ref, const Eigen::Vector3d& com, const Eigen::Vector3d& dcm,
                                double gain, const PlanConstants& c) {
  if (!(std::isfinite(gain) && gain > 0.0))
    throw std::invalid_argument("dcm_tracking: expected a positive finite gain k_xi, got " + format_number(gain));
  // (5.57) ξ̇ − ξ̇_ref = −k(ξ − ξ_ref) with ξ̇ = (ξ − v)/b (3.7) and ξ̇_ref = (ξ_ref − v_ref)/b gives
  // (5.59) v_des = v_ref + (1 + b k)(ξ − ξ_ref).
  DcmTrackingCommand out;
  out.vrp = ref.vrp + (1.0 + c.b * gain) * (dcm - ref.dcm);
  out.com_force = c.mass / (c.b * c.b) * (com - out.vrp);                               // (5.60), (3.6)
  out.leg_force = out.com_force - c.mass * Eigen::Vector3d(0.0, 0.0, -c.gravity);      // (5.61): F_g = m[0 0 −g]ᵀ
  return out;
}

}  // namespace walkrun
