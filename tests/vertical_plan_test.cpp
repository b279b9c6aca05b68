// The vertical plan (5.1): the walk-to-run root (5.13) against the apex quadratic solved directly, its
// minimum-norm particular solution against the closed form derived symbolically, the run-to-walk stance
// (5.14) against its conditions (5.3)/(5.6), and the coupled final stance against rest in z.
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <random>

#include "walkrun/core/planner.h"
#include "walkrun/core/polynomial.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {
constexpr double g = 9.81;
}

BOOST_AUTO_TEST_CASE(walk_to_run_root_5_13_solves_the_apex_quadratic) {
  std::mt19937 rng(513);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double T = 0.08 + 0.15 * u(rng), z = 0.8 + 0.1 * u(rng), vz = -0.3 + 0.6 * u(rng);
    const double az = -2.0 + 4.0 * u(rng), za = z + 0.03 + 0.08 * u(rng);
    BOOST_TEST_CONTEXT("trial " << trial) {
      // Minimum-norm particular solution B_zᵀ(B_zB_zᵀ)⁻¹b_z in closed form (derived with sympy, docs/math.md).
      Vector5d p0;
      p0 << z, vz, az / 2, -(az + g) / (6 * T * (1 + 4 * T * T)), -(az + g) / (3 * (1 + 4 * T * T));
      // The apex quadratic a p̃² + b p̃ + c = 0 from z_TO = z₀ + z_r p̃, ż_TO = ż₀ + ż_r p̃ (z_r = −T⁴, ż_r = −2T³):
      // its roots by the stable quadratic formula; (5.13) must be the smaller (pushing) one.
      const Eigen::Vector3d s0 = polynomial_state<5>(p0, T);
      const double zr = -std::pow(T, 4), vr = -2 * std::pow(T, 3);
      const double qa = vr * vr / (2 * g), qb = zr + s0(1) * vr / g, qc = s0(0) + s0(1) * s0(1) / (2 * g) - za;
      const double disc = std::sqrt(qb * qb - 4 * qa * qc);
      const double q = -0.5 * (qb + std::copysign(disc, qb));
      const double r1 = q / qa, r2 = qc / q;
      // The takeoff velocity of that root, ż₀ + ż_r p̃: a stance that would take off falling is rejected by design
      // (a flight follows it). Within 1e-9 m/s of 0 the sign is rounding (O(1) terms), so such draws are skipped.
      const double vz_to = s0(1) + vr * std::min(r1, r2);
      if (std::abs(vz_to) < 1e-9) continue;
      if (vz_to < 0) {
        BOOST_CHECK_THROW((void)vertical_stance(z, vz, az, T, za, g, 1), PlanningError);
        ++rejected;
        continue;
      }
      const VerticalStance v = vertical_stance(z, vz, az, T, za, g, 1);
      ++accepted;
      BOOST_TEST((v.particular - p0).cwiseAbs().maxCoeff() <= 1e-11 * (1 + p0.cwiseAbs().maxCoeff()));
      // Relative agreement: p̃ ~ 1e2–1e3 and both are O(10) flops of O(1) terms divided by T⁵ ≈ 1e-5, so the
      // rounding is ≲ 1e-10 relative.
      BOOST_TEST(std::abs(v.multiplier - std::min(r1, r2)) <= 1e-9 * std::abs(v.multiplier));
      // Boundary conditions of Table 5.2 (stance 1) and the apex, values O(1).
      const Eigen::Vector3d s = polynomial_state<5>(v.coefficients, 0.0), e = polynomial_state<5>(v.coefficients, T);
      BOOST_TEST(std::abs(s(0) - z) <= 1e-12);
      BOOST_TEST(std::abs(s(1) - vz) <= 1e-12);
      BOOST_TEST(std::abs(s(2) - az) <= 1e-12);
      BOOST_TEST(std::abs(e(2) + g) <= 1e-9);
      BOOST_TEST(std::abs(apex_height(e(0), e(1), g) - za) <= 1e-10);
      // With z̈_TD = −g, (5.13) is (4.15): p̃ = (2ż − gT − gΓ)/(4T³), taking off at ż − gT + ż_r p̃ (p₀ = [z ż −g/2 0 0]).
      const double gamma = std::sqrt(g * (g * T * T - 4 * vz * T + 8 * (za - z)));
      const double p415 = (2 * vz - g * T - gamma) / (4 * T * T * T), vz_to415 = vz - g * T + vr * p415;
      if (std::abs(vz_to415) < 1e-9) continue;
      if (vz_to415 < 0) {
        BOOST_CHECK_THROW((void)vertical_stance(z, vz, -g, T, za, g, 1), PlanningError);
        continue;
      }
      const VerticalStance v415 = vertical_stance(z, vz, -g, T, za, g, 1);
      BOOST_TEST(std::abs(v415.multiplier - p415) <= 1e-10 * std::abs(v415.multiplier));
    }
  }
  // Both kinds occur among the 300 draws (the ranges straddle level takeoffs), so neither branch is vacuous.
  BOOST_TEST_MESSAGE("accepted " << accepted << ", rejected as falling " << rejected);
  BOOST_TEST(accepted >= 100);
  BOOST_TEST(rejected >= 1);
}

BOOST_AUTO_TEST_CASE(run_to_walk_stance_5_14_meets_5_3_and_5_6) {
  std::mt19937 rng(514);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int accepted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double T = 0.1 + 0.1 * u(rng), b = 0.28 + 0.03 * u(rng), z = 0.85 + 0.02 * u(rng);
    const double vz = -0.9 + 0.3 * u(rng), v_walk = 0.84 + 0.02 * u(rng), xi_walk = v_walk + 0.01 * (u(rng) - 0.5);
    VerticalStance v;
    try {
      v = vertical_stance_to_walk(z, vz, T, v_walk, xi_walk, b, g, 5);
    } catch (const PlanningError&) {
      continue;  // a pulling force: rejected, see below
    }
    ++accepted;
    const Eigen::Vector3d s = polynomial_state<5>(v.coefficients, 0.0), e = polynomial_state<5>(v.coefficients, T);
    BOOST_TEST(std::abs(s(0) - z) <= 1e-12);
    BOOST_TEST(std::abs(s(1) - vz) <= 1e-12);
    BOOST_TEST(std::abs(s(2) + g) <= 1e-9);
    BOOST_TEST(std::abs(e(0) - b * b * e(2) - v_walk) <= 1e-10);  // (5.6)
    BOOST_TEST(std::abs(e(0) + b * e(1) - xi_walk) <= 1e-10);     // (5.3)
    BOOST_TEST(min_vertical_force_per_mass(v.coefficients, T, g) >= -1e-9);
  }
  BOOST_TEST(accepted >= 150);
  // Reaching a walking height 36 cm below a slow landing within T_s would need the foot to pull the body down.
  BOOST_CHECK_THROW((void)vertical_stance_to_walk(0.86, -0.1, 0.12, 0.50, 0.50, 0.29, g, 5), PlanningError);
}

BOOST_AUTO_TEST_CASE(coupled_final_stance_brings_the_last_walk_to_rest_in_z) {
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "stepping-stones.yaml");
  const PlanStages st = plan_stages(s);
  const WalkVertical& last = st.vertical.walks.back();
  const Eigen::Index n = last.vrp.size();
  // (5.52) in z: the last CoM waypoint is the last VRP waypoint; (5.43)/(5.7): so is the last DCM.
  BOOST_TEST(std::abs(last.com(n - 1) - last.vrp(n - 1)) <= 1e-12);
  BOOST_TEST(std::abs(last.dcm(n - 1) - last.vrp(n - 1)) <= 1e-12);
  // The run-to-walk stance ends on the walk's first DCM (5.3) and VRP (5.6) waypoints and its CoM (5.2).
  const VerticalStance& r2w = st.vertical.runs.back().stances.back();
  const double T = s.running->stance, b = st.constants.b;
  const Eigen::Vector3d e = polynomial_state<5>(r2w.coefficients, T);
  BOOST_TEST(std::abs(e(0) + b * e(1) - last.dcm(0)) <= 1e-10);
  BOOST_TEST(std::abs(e(0) - b * b * e(2) - last.vrp(0)) <= 1e-10);
  BOOST_TEST(std::abs(e(0) - last.com(0)) <= 1e-12);
  // The first walk's computed waypoint gives ξ_z,1 = v_z,1 (5.51).
  const WalkVertical& first = st.vertical.walks.front();
  BOOST_TEST(std::abs(first.dcm(0) - first.vrp(0)) <= 1e-12);
}
