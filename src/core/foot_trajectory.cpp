#include "walkrun/core/foot_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"
#include "walkrun/core/format.h"
#include "walkrun/core/polynomial.h"

namespace walkrun {

namespace {

/// T³ … T⁶ of a swing duration (std::pow, as Table 6.1's coefficients were always computed), once per swing.
struct Powers {
  double t3, t4, t5, t6;
  explicit Powers(double T) : t3(std::pow(T, 3)), t4(std::pow(T, 4)), t5(std::pow(T, 5)), t6(std::pow(T, 6)) {}
};

Eigen::Matrix<double, 6, 1> horizontal(double from, double to, const Powers& T) {
  // Table 6.1, order 5:  χ(t) = χ_0 − 10 t³ Δ/T³ + 15 t⁴ Δ/T⁴ − 6 t⁵ Δ/T⁵,  Δ = χ_0 − χ_T.
  const double d = from - to;
  Eigen::Matrix<double, 6, 1> p;
  p << from, 0.0, 0.0, -10.0 * d / T.t3, 15.0 * d / T.t4, -6.0 * d / T.t5;
  return p;
}

Eigen::Matrix<double, 7, 1> vertical(double z0, double zT, double za, const Powers& T) {
  // Table 6.1, order 6 (zero velocity and acceleration at both ends, z(T/2) = z_apex):
  //   z(t) = z_0 − 2t³(21z_0 + 11z_T − 32z_a)/T³ + 3t⁴(37z_0 + 27z_T − 64z_a)/T⁴
  //              − 6t⁵(17z_0 + 15z_T − 32z_a)/T⁵ + 32t⁶(z_0 + z_T − 2z_a)/T⁶
  Eigen::Matrix<double, 7, 1> p;
  p << z0, 0.0, 0.0, -2.0 * (21.0 * z0 + 11.0 * zT - 32.0 * za) / T.t3, 3.0 * (37.0 * z0 + 27.0 * zT - 64.0 * za) / T.t4,
      -6.0 * (17.0 * z0 + 15.0 * zT - 32.0 * za) / T.t5, 32.0 * (z0 + zT - 2.0 * za) / T.t6;
  return p;
}

}  // namespace

Eigen::Matrix<double, 6, 1> swing_horizontal_coefficients(double from, double to, double T) {
  return horizontal(from, to, Powers(T));
}

Eigen::Matrix<double, 7, 1> swing_vertical_coefficients(double z0, double zT, double za, double T) {
  return vertical(z0, zT, za, Powers(T));
}

SwingPolynomials swing_polynomials(const SwingSpec& s) {
  if (!(s.duration > 0.0))
    throw std::invalid_argument("swing: expected a positive duration, got " + std::to_string(s.duration));
  const Powers T(s.duration);
  // The yaw as a horizontal coordinate (issue 16): Table 6.1's quintic, zero rate and acceleration at both ends.
  return {horizontal(s.from.x(), s.to.x(), T), horizontal(s.from.y(), s.to.y(), T),
          vertical(s.from.z(), s.to.z(), s.apex_z, T), horizontal(s.from_yaw, s.to_yaw, T)};
}

FootState swing_state(const SwingPolynomials& p, double t) {
  const Eigen::Vector3d qx = polynomial_state<6>(p.x, t), qy = polynomial_state<6>(p.y, t), qz = polynomial_state<7>(p.z, t);
  FootState state;
  state.in_contact = false;
  state.position = {qx(0), qy(0), qz(0)};
  state.velocity = {qx(1), qy(1), qz(1)};
  state.acceleration = {qx(2), qy(2), qz(2)};
  const Eigen::Vector3d q_yaw = polynomial_state<6>(p.yaw, t);
  state.yaw = q_yaw(0), state.yaw_rate = q_yaw(1), state.yaw_acceleration = q_yaw(2);
  return state;
}

FootState swing_state(const SwingSpec& s, double t) { return swing_state(swing_polynomials(s), t); }

FootTrack::FootTrack(const Eigen::Vector3d& position, double yaw)
    : start_(position), position_(position), start_yaw_(yaw), yaw_(yaw) {
  if (!(position.allFinite() && std::isfinite(yaw)))
    throw std::invalid_argument("FootTrack: expected a finite start position and yaw, got yaw " + format_number(yaw));
}

void FootTrack::add_swing(double t0, const Eigen::Vector3d& to, double apex_z, double duration, double to_yaw) {
  if (!(std::isfinite(duration) && duration > 0.0 && std::isfinite(t0) && to.allFinite() && std::isfinite(apex_z) &&
        std::isfinite(to_yaw)))
    throw std::invalid_argument("FootTrack::add_swing: expected a finite start, target, apex and a positive duration, got "
                                "t0 = " + format_number(t0) + " s, duration = " + format_number(duration) + " s");
  // 1e-12 s: the previous swing's end t0 + T_sw is a sum of rounded phase durations.
  if (!swings_.empty() && t0 < swings_.back().t0 + swings_.back().spec.duration - 1e-12)
    throw std::invalid_argument("FootTrack::add_swing: expected a swing starting after the previous one ends at " +
                                format_number(swings_.back().t0 + swings_.back().spec.duration) + " s, got t0 = " +
                                format_number(t0) + " s");
  const SwingSpec spec{position_, to, apex_z, duration, yaw_, to_yaw};
  swings_.push_back({t0, spec, swing_polynomials(spec)});
  position_ = to;
  yaw_ = to_yaw;
}

namespace {
FootState standing(const Eigen::Vector3d& at, double yaw) {
  FootState s;
  s.position = at;
  s.yaw = yaw;
  return s;
}
}  // namespace

FootState FootTrack::state(double t) const {
  // Last swing starting at or before t.
  auto it = std::upper_bound(swings_.begin(), swings_.end(), t, [](double tt, const Swing& s) { return tt < s.t0; });
  if (it == swings_.begin()) return standing(start_, start_yaw_);
  const Swing& s = *std::prev(it);
  if (t <= s.t0 + s.spec.duration) return swing_state(s.polynomials, t - s.t0);
  return standing(s.spec.to, s.spec.to_yaw);  // (6.4)
}

void FootBlend::start(double t_move, const FootState& from, const FootState& to, double duration) {
  if (!std::isfinite(t_move) || !std::isfinite(duration) || duration <= 0.0)
    throw std::invalid_argument("FootBlend::start: expected a finite move time and a positive finite duration, got t = " +
                                format_number(t_move) + " s, T = " + format_number(duration) + " s");
  started_ = true;
  t0_ = t_move;
  duration_ = duration;
  dp_ = from.position - to.position;
  dv_ = from.velocity - to.velocity;
}

FootState FootBlend::apply(double t, FootState track) const {
  if (!active(t)) return track;
  const double T = duration_, s = (t - t0_) / T;
  // Cubic Hermite basis on [0, 1] for a value Δp and a slope T Δv at s = 0, both zero at s = 1, and its derivatives
  // in t (d/dt = (1/T) d/ds).
  const double h00 = (2.0 * s - 3.0) * s * s + 1.0, h10 = ((s - 2.0) * s + 1.0) * s;
  const double d00 = (6.0 * s - 6.0) * s, d10 = (3.0 * s - 4.0) * s + 1.0;
  const double a00 = 12.0 * s - 6.0, a10 = 6.0 * s - 4.0;
  track.position += h00 * dp_ + h10 * T * dv_;
  track.velocity += (d00 * dp_ + d10 * T * dv_) / T;
  track.acceleration += (a00 * dp_ + a10 * T * dv_) / (T * T);
  return track;
}

}  // namespace walkrun
