#include <boost/test/unit_test.hpp>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <vector>

#include "walkrun/core/dcm_walking.h"

using namespace walkrun;

namespace {
constexpr double kEps = 2.220446049250313e-16;

struct RandomSequence {
  std::vector<WalkingPhase> phases;
  WaypointMatrix vrp;
};

RandomSequence random_sequence(std::mt19937& rng, int n_waypoints, double b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomSequence s;
  for (int i = 0; i + 1 < n_waypoints; ++i) s.phases.push_back(WalkingPhase::linear(0.05 + 0.95 * u(rng), b));
  s.vrp = WaypointMatrix(n_waypoints, 3);
  for (int i = 0; i < n_waypoints; ++i) s.vrp.row(i) << 0.25 * i + 0.1 * u(rng), 0.2 * u(rng) - 0.1, 0.8 + 0.1 * u(rng);
  return s;
}
}  // namespace

BOOST_AUTO_TEST_CASE(sigma_and_rho_of_linear_interpolation) {
  // (3.14)/(3.20) for f = t/T: σ = (t + b)/T, ρ = t/T (exact up to rounding).
  const double T = 0.6, b = 0.3;
  const WalkingPhase p = WalkingPhase::linear(T, b);
  for (double t : {0.0, 0.1, 0.37, 0.6}) {
    BOOST_TEST(std::abs(p.sigma(t) - (t + b) / T) <= 4 * kEps);
    BOOST_TEST(std::abs(p.rho(t) - t / T) <= 4 * kEps);
    BOOST_TEST(std::abs(p.interpolation(t) - t / T) <= 4 * kEps);
  }
  BOOST_CHECK_THROW((void)WalkingPhase::linear(0.0, b), std::invalid_argument);
  BOOST_CHECK_THROW((void)WalkingPhase::linear(T, -1.0), std::invalid_argument);
  BOOST_CHECK_THROW((void)WalkingPhase::linear(std::nan(""), b), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(closed_forms_satisfy_the_dcm_and_com_odes) {
  // (3.16) must solve ξ̇ = (ξ − v)/b (3.11) and (3.21) must solve ẋ = −(x − ξ)/b (3.17).
  // Derivatives by central differences with step h:
  //   |D_h y − ẏ| ≤ h²/6 · max|y'''| + 2ε·max|y|/h   (truncation + rounding of the two samples).
  // Along the phase y''' follows from the ODEs: ξ''' = (ξ̇ − v̇)/b² (v̈ = 0), x''' = (ξ̈ − ẍ)/b, and
  // max over [t−h, t+h] is below 2·|y'''(t)| + 1 m/s³ for h ≪ b (the exponentials change by e^{h/b}).
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 1e-5;
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const double b = 0.2 + 0.2 * u(rng), T = 0.05 + 0.95 * u(rng);
    const WalkingPhase p = WalkingPhase::linear(T, b);
    const double v0 = u(rng) - 0.5, vT = u(rng) - 0.5, xiT = u(rng) - 0.5, x0 = u(rng) - 0.5;
    auto xi = [&](double t) {
      const DcmWeights w = p.dcm_weights(t);
      return w.alpha * v0 + w.beta * vT + w.gamma * xiT;
    };
    auto x = [&](double t) {
      const ComWeights w = p.com_weights(t);
      return w.alpha * v0 + w.beta * vT + w.gamma * xiT + w.delta * x0;
    };
    auto v = [&](double t) { return (1 - p.interpolation(t)) * v0 + p.interpolation(t) * vT; };
    const double t = h + (T - 2 * h) * u(rng);
    const double vdot = (vT - v0) / T;
    const double xidot = (xi(t) - v(t)) / b;
    const double xdot = -(x(t) - xi(t)) / b;
    const double xi3 = (xidot - vdot) / (b * b);
    const double xi2 = (xidot - vdot) / b;
    const double x2 = (xidot - xdot) / b;
    const double x3 = (xi2 - x2) / b;
    const double scale = 1.0 + std::abs(xi(t)) + std::abs(x(t));
    const double tol_xi = h * h / 6 * (2 * std::abs(xi3) + 1.0) + 2 * kEps * scale / h * 4;
    const double tol_x = h * h / 6 * (2 * std::abs(x3) + 1.0) + 2 * kEps * scale / h * 4;
    BOOST_TEST(std::abs((xi(t + h) - xi(t - h)) / (2 * h) - xidot) <= tol_xi);
    BOOST_TEST(std::abs((x(t + h) - x(t - h)) / (2 * h) - xdot) <= tol_x);
    // Boundary values: ξ(T) = ξ_T (3.16), x(0) = x_0 (3.21), v(0) = v_0, v(T) = v_T (3.9).
    BOOST_TEST(std::abs(xi(T) - xiT) <= 8 * kEps);
    BOOST_TEST(std::abs(x(0.0) - x0) <= 8 * kEps);
    BOOST_TEST(std::abs(v(T) - vT) <= 8 * kEps);
    ++checked;
  }
  BOOST_TEST(checked >= 100);
}

BOOST_AUTO_TEST_CASE(recursions_match_the_dense_preview_matrices) {
  // Recursion (3.27)/(3.33) against the dense forms (3.29)/(3.35), (5.32)/(5.36). I − A_ξ and I − B_x are
  // unit triangular with off-diagonal entries < 1 in magnitude, so the dense solves are backward stable
  // with error ≈ N·ε·‖v‖; 1e-12 m bounds it for N ≤ 40 and waypoints of order 10 m.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 30;
    RandomSequence s = random_sequence(rng, n, 0.25 + 0.002 * trial);
    const Eigen::RowVector3d xi_tc(0.3 * trial, 0.05, 0.9), x_ic(-0.1, 0.02, 0.85);
    const WaypointMatrix xi = dcm_waypoints(s.phases, s.vrp, xi_tc);
    const WaypointMatrix x = com_waypoints(s.phases, s.vrp, xi, x_ic);
    const WalkingPreview m = walking_preview(s.phases);
    BOOST_TEST((m.dcm(s.vrp, xi_tc) - xi).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((m.com(s.vrp, xi, x_ic) - x).cwiseAbs().maxCoeff() <= 1e-12);
    // (3.29) with the terminal condition inside A_v = A_αβ + a_TC e_Nᵀ, explicit inverse as printed.
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd A_v = m.A_ab;
    A_v(n - 1, n - 1) = 1.0;
    const WaypointMatrix xi_329 = (I - m.A_xi).inverse() * A_v * s.vrp;
    const WaypointMatrix xi_rec = dcm_waypoints(s.phases, s.vrp, s.vrp.row(n - 1));
    BOOST_TEST((xi_329 - xi_rec).cwiseAbs().maxCoeff() <= 1e-12);
    // (3.35) with x_1 = v_1 inside B_v = B_αβ + b_IC e_1ᵀ.
    Eigen::MatrixXd B_v = m.B_ab;
    B_v(0, 0) = 1.0;
    const WaypointMatrix x_335 = (I - m.B_x).inverse() * (m.B_xi * xi_rec + B_v * s.vrp);
    BOOST_TEST((x_335 - com_waypoints(s.phases, s.vrp, xi_rec, s.vrp.row(0))).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(waypoints_make_dcm_and_com_continuous) {
  // Phase φ evaluated at T_φ and phase φ+1 at 0 give the same DCM and CoM (3.26)/(3.32).
  std::mt19937 rng(11);
  RandomSequence s = random_sequence(rng, 12, 0.29);
  const WaypointMatrix xi = dcm_waypoints(s.phases, s.vrp, s.vrp.row(11));
  const WaypointMatrix x = com_waypoints(s.phases, s.vrp, xi, s.vrp.row(0));
  for (int p = 0; p + 1 < 11; ++p) {
    const DcmWeights a = s.phases[p].dcm_weights(s.phases[p].duration()), b0 = s.phases[p + 1].dcm_weights(0.0);
    const ComWeights c = s.phases[p].com_weights(s.phases[p].duration()), d0 = s.phases[p + 1].com_weights(0.0);
    const Eigen::RowVector3d xi_left = a.alpha * s.vrp.row(p) + a.beta * s.vrp.row(p + 1) + a.gamma * xi.row(p + 1);
    const Eigen::RowVector3d xi_right = b0.alpha * s.vrp.row(p + 1) + b0.beta * s.vrp.row(p + 2) + b0.gamma * xi.row(p + 2);
    const Eigen::RowVector3d x_left =
        c.alpha * s.vrp.row(p) + c.beta * s.vrp.row(p + 1) + c.gamma * xi.row(p + 1) + c.delta * x.row(p);
    const Eigen::RowVector3d x_right = d0.alpha * s.vrp.row(p + 1) + d0.beta * s.vrp.row(p + 2) +
                                       d0.gamma * xi.row(p + 2) + d0.delta * x.row(p + 1);
    // Both sides are sums of 3–4 terms of size ≤ 3 m: rounding ≤ 16ε·3 m < 1e-14 m.
    BOOST_TEST((xi_left - xi_right).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((x_left - x_right).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(rest_waypoints_bring_the_sequence_to_rest_at_both_ends) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6 + trial % 12;
    RandomSequence s = random_sequence(rng, n, 0.3);
    const WaypointMatrix vrp = solve_rest_waypoints(s.phases, s.vrp, 1, n - 2);
    // Only the two free rows change.
    for (int i = 0; i < n; ++i)
      if (i != 1 && i != n - 2) BOOST_TEST((vrp.row(i) - s.vrp.row(i)).norm() == 0.0);
    const WaypointMatrix xi = dcm_waypoints(s.phases, vrp, vrp.row(n - 1));
    const WaypointMatrix x = com_waypoints(s.phases, vrp, xi, vrp.row(0));
    // (5.51)/(5.52); the 2×2 system is well conditioned (diagonal weights ≈ O(1), off-diagonal
    // ≈ e^{−ΣT/b}), so the residual is rounding of O(N) operations on metre-sized values.
    BOOST_TEST((xi.row(0) - vrp.row(0)).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((x.row(n - 1) - vrp.row(n - 1)).cwiseAbs().maxCoeff() <= 1e-12);
  }
  RandomSequence s = random_sequence(rng, 6, 0.3);
  BOOST_CHECK_THROW((void)solve_rest_waypoints(s.phases, s.vrp, 0, 4), std::invalid_argument);
  BOOST_CHECK_THROW((void)solve_rest_waypoints(s.phases, s.vrp, 2, 2), std::invalid_argument);
  BOOST_CHECK_THROW((void)dcm_waypoints(s.phases, WaypointMatrix::Zero(4, 3), Eigen::RowVector3d::Zero()),
                    std::invalid_argument);
}
