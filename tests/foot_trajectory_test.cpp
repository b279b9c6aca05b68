#include <boost/test/unit_test.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "walkrun/core/foot_trajectory.h"

using namespace walkrun;

namespace {
/// Row t^{(k)}(τ) of the time-mapping vectors of (6.1)/(6.2): d^k/dτ^k [1 τ τ² … τ^{n−1}].
Eigen::RowVectorXd time_row(int n, double tau, int k) {
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
  for (int j = k; j < n; ++j) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= j - i;
    r(j) = falling * std::pow(tau, j - k);
  }
  return r;
}
}  // namespace

BOOST_AUTO_TEST_CASE(table_6_1_boundary_conditions_hold) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    SwingSpec s;
    s.from = {u(rng), u(rng), 0.1 * u(rng)};
    s.to = {u(rng), u(rng), 0.1 * u(rng)};
    s.apex_z = std::max(s.from.z(), s.to.z()) + 0.05 + 0.05 * std::abs(u(rng));
    s.duration = 0.2 + 0.5 * std::abs(u(rng));
    const FootState a = swing_state(s, 0.0), m = swing_state(s, s.duration / 2), e = swing_state(s, s.duration);
    // Values of size ≤ 1 m, coefficients ∝ Δ/T^k; evaluating at T cancels terms of size ≤ 64·|Δz| ≈ 10 m,
    // so rounding stays below 1e-13 m; the velocity/acceleration scale by 1/T, 1/T² ≤ 25.
    BOOST_TEST((a.position - s.from).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((e.position - s.to).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST(a.velocity.cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST(e.velocity.cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST(a.acceleration.cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST(e.acceleration.cwiseAbs().maxCoeff() <= 1e-11);
    BOOST_TEST(std::abs(m.position.z() - s.apex_z) <= 1e-12);
    BOOST_TEST(!a.in_contact);
  }
}

BOOST_AUTO_TEST_CASE(the_swing_yaw_is_table_6_1s_quintic_from_lift_off_to_touchdown) {
  // The yaw's polynomial, checked as the solution of its own boundary value problem rather than against the
  // horizontal formula it reuses: ψ(0) = ψ_0, ψ(T) = ψ_T, ψ̇ = ψ̈ = 0 at both ends; ψ̇ against central differences
  // of ψ (h = 1e-6 T: truncation O(h² ψ‴) ≈ 1e-10 rad/s, rounding O(ε ψ/h) ≈ 1e-9 rad/s); and the quintic's point
  // symmetry ψ(T/2) = (ψ_0 + ψ_T)/2.
  std::mt19937 rng(1606);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    FootTrack track({0.0, 0.1, 0.0}, 2.0 * u(rng));
    const double psi0 = track.final_yaw(), psiT = psi0 + 1.5 * u(rng), T = 0.2 + 0.5 * std::abs(u(rng)), t0 = 0.3;
    track.add_swing(t0, {0.3, 0.1, 0.0}, 0.08, T, psiT);
    const FootState a = track.state(t0), e = track.state(t0 + T), m = track.state(t0 + T / 2);
    BOOST_TEST(std::abs(a.yaw - psi0) <= 1e-12);
    BOOST_TEST(std::abs(e.yaw - psiT) <= 1e-12);
    // |Δψ| ≤ 1.5 rad over T ≥ 0.2 s: coefficients ≤ 15·1.5/T⁴; rounding at t = T below 1e-11 in ψ̇, 1e-9 in ψ̈.
    for (const FootState* f : {&a, &e}) {
      BOOST_TEST(std::abs(f->yaw_rate) <= 1e-11);
      BOOST_TEST(std::abs(f->yaw_acceleration) <= 1e-9);
    }
    BOOST_TEST(std::abs(m.yaw - 0.5 * (psi0 + psiT)) <= 1e-12);
    for (double f : {0.2, 0.45, 0.8}) {
      const double t = t0 + f * T, h = 1e-6 * T;
      const double fd = (track.state(t + h).yaw - track.state(t - h).yaw) / (2 * h);
      BOOST_TEST(std::abs(track.state(t).yaw_rate - fd) <= 1e-6 * (1.0 + std::abs(fd)));
    }
    // Standing: the landing yaw after the swing, the start yaw before it; zero rates.
    BOOST_TEST(track.state(t0 + T + 1.0).yaw == psiT);
    BOOST_TEST(track.state(0.0).yaw == psi0);
    BOOST_TEST(track.state(t0 + T + 1.0).yaw_rate == 0.0);
  }
  BOOST_CHECK_THROW(FootTrack({0, 0, 0}, std::nan("")), std::invalid_argument);
  FootTrack t({0, 0, 0});
  BOOST_CHECK_THROW(t.add_swing(0.0, {0.1, 0, 0}, 0.05, 0.5, INFINITY), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(closed_forms_equal_the_linear_system_6_1) {
  // Solve T_c p = f_c of (6.1) numerically and compare with the printed closed forms of Table 6.1.
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double T = 0.3 + 0.5 * std::abs(u(rng)), x0 = u(rng), xT = u(rng), z0 = 0.1 * u(rng), zT = 0.1 * u(rng);
    const double za = std::max(z0, zT) + 0.08;
    Eigen::Matrix<double, 6, 6> Tx;
    Tx << time_row(6, 0, 0), time_row(6, 0, 1), time_row(6, 0, 2), time_row(6, T, 0), time_row(6, T, 1), time_row(6, T, 2);
    Eigen::Matrix<double, 6, 1> fx;
    fx << x0, 0, 0, xT, 0, 0;
    Eigen::Matrix<double, 7, 7> Tz;
    Tz << time_row(7, 0, 0), time_row(7, 0, 1), time_row(7, 0, 2), time_row(7, T / 2, 0), time_row(7, T, 0),
        time_row(7, T, 1), time_row(7, T, 2);
    Eigen::Matrix<double, 7, 1> fz;
    fz << z0, 0, 0, za, zT, 0, 0;
    const Eigen::Matrix<double, 6, 1> px = Tx.fullPivLu().solve(fx);
    const Eigen::Matrix<double, 7, 1> pz = Tz.fullPivLu().solve(fz);
    // The systems have condition numbers ≈ 1e4–1e6 for these T (monomial basis), so the numeric solution
    // carries a relative error ≈ κε ≤ 1e-10; compare the trajectories (not raw coefficients) on a grid.
    const auto cx = swing_horizontal_coefficients(x0, xT, T);
    const auto cz = swing_vertical_coefficients(z0, zT, za, T);
    for (int k = 0; k <= 10; ++k) {
      const double tau = T * k / 10.0;
      BOOST_TEST(std::abs((time_row(6, tau, 0) * (px - cx))(0)) <= 1e-9);
      BOOST_TEST(std::abs((time_row(7, tau, 0) * (pz - cz))(0)) <= 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(foot_track_stands_between_swings) {
  FootTrack track(Eigen::Vector3d(0, 0.1, 0));
  track.add_swing(1.0, Eigen::Vector3d(0.3, 0.1, 0.05), 0.13, 0.6);
  BOOST_TEST(track.state(0.5).in_contact);
  BOOST_TEST(track.state(0.5).position.x() == 0.0);
  BOOST_TEST(!track.state(1.3).in_contact);
  BOOST_TEST(std::abs(track.state(1.3).position.z() - 0.13) <= 1e-12);  // apex at mid-swing
  BOOST_TEST(track.state(2.0).in_contact);
  BOOST_TEST((track.state(2.0).position - Eigen::Vector3d(0.3, 0.1, 0.05)).norm() == 0.0);
  BOOST_CHECK_THROW((void)swing_state(SwingSpec{}, 0.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_foot_blend_hands_over_continuously_and_ends_on_the_new_track) {
  // Two swings from the same lift-off, the second's target moved 4 cm sideways and 3 cm back (a footstep move at
  // t_m = 0.25 s of a 0.6 s swing). Blended over T = 0.1 s: at t_m the reference is the old swing's (position and
  // velocity), from t_m + T on the new swing's, and in between its velocity and acceleration are the derivatives of
  // its position — checked by central differences, not by the Hermite formulas.
  const SwingSpec old_swing{{0.0, -0.1, 0.0}, {0.25, -0.1, 0.0}, 0.08, 0.6, 0.0, 0.0};
  SwingSpec new_swing = old_swing;
  new_swing.to += Eigen::Vector3d(-0.03, 0.04, 0.0);
  const double tm = 0.25, T = 0.1;
  FootBlend blend;
  BOOST_TEST(!blend.active(tm));
  blend.start(tm, swing_state(old_swing, tm), swing_state(new_swing, tm), T);
  const auto at = [&](double t) { return blend.apply(t, swing_state(new_swing, t)); };
  const FootState old_at = swing_state(old_swing, tm), start = at(tm);
  // 1e-15 m, 1e-14 m/s: the offset is the difference itself, added back (one rounding each).
  BOOST_TEST((start.position - old_at.position).norm() < 1e-15);
  BOOST_TEST((start.velocity - old_at.velocity).norm() < 1e-14);
  // Without the blend the reference jumps by the move times the swing's progress: ≈ 2 cm here.
  BOOST_TEST((swing_state(new_swing, tm).position - old_at.position).norm() > 0.015);
  for (double t : {tm + T, tm + T + 0.01, 0.59}) {
    const FootState b = at(t), n = swing_state(new_swing, t);
    BOOST_TEST((b.position - n.position).norm() == 0.0);
    BOOST_TEST((b.velocity - n.velocity).norm() == 0.0);
  }
  // Central differences with h = 1e-5 s: truncation h²/6 |x'''| ≲ 1e-10 · 1e4 m/s³ = 1e-6 m/s, rounding
  // ε|x|/h ≈ 2e-11 m/s; for the acceleration h²/12 |x''''| ≲ 1e-6 m/s² and rounding ε|ẋ|/h ≈ 1e-10 m/s².
  const double h = 1e-5;
  double worst_v = 0.0, worst_a = 0.0;
  for (int k = 1; k < 100; ++k) {
    const double t = tm + T * k / 100.0;
    worst_v = std::max(worst_v, ((at(t + h).position - at(t - h).position) / (2 * h) - at(t).velocity).norm());
    worst_a = std::max(worst_a, ((at(t + h).velocity - at(t - h).velocity) / (2 * h) - at(t).acceleration).norm());
  }
  BOOST_TEST(worst_v < 1e-5);
  BOOST_TEST(worst_a < 1e-4);
  // The blend never leaves the segment between the two tracks by more than their velocity difference allows: the
  // largest distance from the new track is at t_m (|Δp|, the Hermite h₀₀ ≤ 1 decays) plus at most T|Δv|·4/27.
  const double dp = (old_at.position - swing_state(new_swing, tm).position).norm();
  const double dv = (old_at.velocity - swing_state(new_swing, tm).velocity).norm();
  for (int k = 0; k <= 100; ++k) {
    const double t = tm + T * k / 100.0;
    BOOST_TEST((at(t).position - swing_state(new_swing, t).position).norm() <= dp + T * dv * 4.0 / 27.0 + 1e-15);
  }
  BOOST_CHECK_THROW(blend.start(tm, old_at, old_at, 0.0), std::invalid_argument);
  BOOST_CHECK_THROW(blend.start(std::nan(""), old_at, old_at, T), std::invalid_argument);
}
