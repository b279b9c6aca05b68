// The GiNaC cross-checks (issue 5): every closed form of the core agrees with its symbolic re-derivation at
// ≥ 100 seeded parameter sets to 1e-12, and the comparison is not vacuous — plausible wrong implementations
// (typos, the other root, mixed-up forms, the printed sign of (4.22), a non-minimum-norm particular solution,
// perturbations of 1e-10) make the matching check fail.
#include <boost/test/unit_test.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <stdexcept>

#include "walkrun/verify/symbolic.h"

using namespace walkrun;

namespace {

/// Runs one check with a replaced implementation (100 samples, seed 1 — the suite's parameters).
SymbolicCheck mutated(const std::string& name, const SymbolicTargets& targets) {
  SymbolicCheck c = symbolic_check(name, 100, 1, targets);
  BOOST_TEST_MESSAGE("mutated " << c.name << ": max relative error " << c.max_relative_error << " (" << c.worst << ")");
  return c;
}

/// The focused map with the sign of (4.22) as extracted from the thesis, p̃* = +rᵀMP₀/(rᵀMr), rebuilt from the
/// library's own M, l̄ and W (the same steps as horizontal_stance_map with Ω e_j = e_j + e_r M_rj/M_rr).
HorizontalStanceMap printed_sign(HorizontalStanceMap m) {
  auto omega = [&](int j) {
    Vector6d e = Vector6d::Unit(j);
    e(3) += m.variation(3, j) / m.variation(3, 3);
    return e;
  };
  const Vector6d w_pi = omega(2);
  const Vector6d e_foot = w_pi / m.mean.dot(w_pi);
  auto column = [&](int j) -> Vector6d {
    const Vector6d w = omega(j);
    return m.basis * (w - e_foot * m.mean.dot(w));
  };
  m.e_foot = m.basis * e_foot;
  m.a_p = column(0);
  m.a_v = column(1);
  return m;
}

/// The suite with its default parameters: every check, 100 samples, seed 1 (computed once).
const std::vector<SymbolicCheck>& suite() {
  static const std::vector<SymbolicCheck> checks = symbolic_checks(100, 1);
  return checks;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_check_passes_at_100_samples) {
  const std::vector<SymbolicCheck>& checks = suite();
  const std::vector<std::string> names = symbolic_check_names();
  BOOST_TEST(checks.size() == names.size());
  BOOST_TEST(names.size() == 11u);
  std::set<std::string> unique(names.begin(), names.end());
  BOOST_TEST(unique.size() == names.size());
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const SymbolicCheck& c = checks[i];
    BOOST_TEST_MESSAGE(c.name << " " << c.equations << ": " << c.samples << " samples, max relative error "
                              << c.max_relative_error);
    BOOST_TEST_CONTEXT(c.name << " " << c.equations << ": " << c.samples << " samples, max relative error "
                              << c.max_relative_error << " (" << c.worst << ")") {
      BOOST_TEST(c.name == names[i]);
      BOOST_TEST(!c.equations.empty());
      BOOST_TEST(c.samples == 100);
      // Draws outside the library's domain (pulling stances, inexact ballistic ends) are redrawn; they must
      // stay the exception, or the samples would cover only a corner of the parameter ranges.
      BOOST_TEST(c.skipped <= c.samples / 2);
      BOOST_TEST(c.bound == 1e-12);  // the requirement of issue 5, not a tuned tolerance
      BOOST_TEST(c.passed());
    }
  }
}

BOOST_AUTO_TEST_CASE(another_seed_and_more_samples_pass) {
  for (const SymbolicCheck& c : symbolic_checks(200, 20240)) {
    BOOST_TEST_CONTEXT(c.name << ": " << c.max_relative_error << " (" << c.worst << ")") {
      BOOST_TEST(c.samples == 200);
      BOOST_TEST(c.passed());
    }
  }
}

BOOST_AUTO_TEST_CASE(checks_are_seeded) {
  const SymbolicCheck a = symbolic_check("vertical_stance_walk_to_run", 100, 5);
  const SymbolicCheck b = symbolic_check("vertical_stance_walk_to_run", 100, 5);
  const SymbolicCheck c = symbolic_check("vertical_stance_walk_to_run", 100, 6);
  BOOST_TEST(a.max_relative_error == b.max_relative_error);
  BOOST_TEST(a.worst == b.worst);
  BOOST_TEST(a.worst != c.worst);  // other parameters (the worst case names them)
  // One check alone draws what it draws inside the suite.
  const SymbolicCheck alone = symbolic_check("vertical_stance_walk_to_run", 100, 1);
  for (const SymbolicCheck& s : suite())
    if (s.name == alone.name) {
      BOOST_TEST(s.worst == alone.worst);
      BOOST_TEST(s.max_relative_error == alone.max_relative_error);
    }
}

BOOST_AUTO_TEST_CASE(bad_arguments_are_rejected) {
  BOOST_CHECK_THROW((void)symbolic_checks(0), std::invalid_argument);
  BOOST_CHECK_THROW((void)symbolic_check("dcm_weights", -3), std::invalid_argument);
  BOOST_CHECK_THROW((void)symbolic_check("no_such_check"), std::invalid_argument);
  BOOST_CHECK_EXCEPTION((void)symbolic_check("dcm_weights", 0), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("expected at least 1 sample, got 0") != std::string::npos;
  });
  BOOST_CHECK_EXCEPTION((void)symbolic_check("dcm_weight"), std::invalid_argument, [](const std::invalid_argument& e) {
    return std::string(e.what()).find("got \"dcm_weight\"") != std::string::npos;
  });
}

// ---------------------------------------------------------------- mutations

BOOST_AUTO_TEST_CASE(a_typo_in_table_6_1_fails) {
  SymbolicTargets t;
  t.swing_vertical = [](double z0, double zT, double za, double T) {
    Eigen::Matrix<double, 7, 1> p = swing_vertical_coefficients(z0, zT, za, T);
    p(4) -= 3.0 * z0 / std::pow(T, 4);  // 37 z₀ → 36 z₀ in the t⁴ term
    return p;
  };
  const SymbolicCheck c = mutated("swing_vertical", t);
  // The t⁴ term changes by 3z₀(t/T)⁴ with |z₀| up to 0.3 m on polynomials of size ~0.3 m: O(1) relative.
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-2);
  BOOST_TEST(mutated("swing_horizontal", t).passed());  // the other check is not affected
}

BOOST_AUTO_TEST_CASE(the_other_root_of_4_15_fails) {
  SymbolicTargets t;
  t.vertical_stance = [](double z, double vz, double az, double T, double za, double g) {
    VerticalStance v = vertical_stance(z, vz, az, T, za, g, 1);
    // (4.15) with +Γ: the larger root of the apex quadratic (on level ground the ballistic continuation).
    const double gamma = std::sqrt(g * (g * T * T - 4 * vz * T + 8 * (za - z)));
    v.multiplier = (2 * vz - g * T + gamma) / (4 * T * T * T);
    v.coefficients = v.particular + v.nullspace * v.multiplier;
    return v;
  };
  const SymbolicCheck c = mutated("vertical_stance_flight", t);
  // The roots differ by Γ/(2T³) with Γ ≥ √(g·0.04) ≈ 0.6 m/s: relatively O(1).
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-2);
}

BOOST_AUTO_TEST_CASE(a_square_particular_solution_with_the_min_norm_root_fails) {
  SymbolicTargets t;
  t.vertical_stance = [](double z, double vz, double az, double T, double za, double g) {
    VerticalStance v = vertical_stance(z, vz, az, T, za, g, 1);
    // The particular solution with p₅ = 0 (B_z,square⁻¹ b_z) instead of B_zᵀ(B_zB_zᵀ)⁻¹b_z, keeping (5.13),
    // which is the root for the minimum-norm one only: it differs from it by r_z (z̈_TD + g)/(3(1 + 4T²)).
    v.particular << z, vz, az / 2, -(az + g) / (6 * T), 0.0;
    v.coefficients = v.particular + v.nullspace * v.multiplier;
    return v;
  };
  const SymbolicCheck c = mutated("vertical_stance_walk_to_run", t);
  // (z̈_TD + g)/3 ≥ g/6 ≈ 1.6 m/s⁴ times r_z's T⁴ against p_z of size ~1 m: ≥ 1e-6 even at T = 0.05 s, O(1e-3)
  // at the larger T.
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-6);
  // With z̈_TD = −g both particular solutions coincide: the flight check cannot see this mutation — honestly so.
  BOOST_TEST(mutated("vertical_stance_flight", t).passed());
}

BOOST_AUTO_TEST_CASE(mixing_3_15_into_3_16_fails) {
  SymbolicTargets t;
  t.dcm_weights = [](double T, double b, double time) {
    const WalkingPhase p = WalkingPhase::linear(T, b);
    // σ_0 (the initial form (3.15)) where the terminal form (3.16) has σ_T.
    const double e = std::exp((time - T) / b), s0 = p.sigma(0.0);
    return DcmWeights{1.0 - p.sigma(time) - e * (1.0 - s0), p.sigma(time) - e * s0, e};
  };
  const SymbolicCheck c = mutated("dcm_weights", t);
  // α and β change by e^{(t−T)/b}(σ_T − σ_0) = e^{(t−T)/b}: 1 at t = T.
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 0.5);
}

BOOST_AUTO_TEST_CASE(the_resolution_lies_between_rounding_and_1e_10) {
  // δ_x = e^{−t/b} is 1 at t = 0 (a sampled time), so scaling it by 1 + ε changes the weight by ε there.
  SymbolicTargets coarse, fine;
  coarse.com_weights = [](double T, double b, double time) {
    ComWeights w = WalkingPhase::linear(T, b).com_weights(time);
    w.delta *= 1.0 + 1e-10;
    return w;
  };
  fine.com_weights = [](double T, double b, double time) {
    ComWeights w = WalkingPhase::linear(T, b).com_weights(time);
    w.delta *= 1.0 + 1e-15;
    return w;
  };
  const SymbolicCheck c = mutated("com_weights", coarse);
  BOOST_TEST(!c.passed());
  // ε = 1e-10 plus the unperturbed error (≤ 1e-15, see every_check_passes_at_100_samples).
  BOOST_TEST(std::abs(c.max_relative_error - 1e-10) <= 1e-14);
  BOOST_TEST(mutated("com_weights", fine).passed());  // a perturbation at rounding level is not flagged
}

BOOST_AUTO_TEST_CASE(the_printed_sign_of_4_22_fails_only_the_focus_check) {
  SymbolicTargets t;
  t.horizontal_stance_map = [](const Vector5d& p, double T, double Tf, double zf, double g, const StanceMapOptions& o) {
    return printed_sign(horizontal_stance_map(p, T, Tf, zf, g, o));
  };
  // Every map column still meets the boundary rows of (4.17) — the null space is invisible to them …
  BOOST_TEST(mutated("horizontal_stance_rows", t).passed());
  // … but the focusing is no longer the variance minimum with the mean at the foot.
  const SymbolicCheck c = mutated("horizontal_stance_focus", t);
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-3);
}

BOOST_AUTO_TEST_CASE(too_few_gauss_nodes_at_a_walking_end_fail) {
  SymbolicTargets t;
  t.horizontal_stance_map = [](const Vector5d& p, double T, double Tf, double zf, double g, StanceMapOptions o) {
    o.quadrature_order = 8;  // the default of the middle stances, where the integrand is a polynomial
    return horizontal_stance_map(p, T, Tf, zf, g, o);
  };
  // At a walking end the integrand of M is rational with a pole ≥ 0.15 T outside the stance: 8 nodes leave
  // ~C ρ^{−16} ≈ 1e-4 (see draw_transition in verify/symbolic.cpp; docs/math.md measured 6e-4 on the planner's
  // stance), the middle stances stay exact.
  const SymbolicCheck c = mutated("horizontal_stance_focus_transition", t);
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-6);
  BOOST_TEST(mutated("horizontal_stance_focus", t).passed());
}

BOOST_AUTO_TEST_CASE(a_sign_error_in_the_dcm_row_of_table_5_2_fails) {
  SymbolicTargets t;
  const auto wrong_rows = [](double T, double b) {
    Eigen::Matrix<double, 5, 5> B = run_to_walk_rows(T, b);
    B.row(4) -= 2.0 * b * time_row<5>(T, 1);  // ξ = z − bż instead of (3.1)
    return B;
  };
  t.run_to_walk_rows = wrong_rows;
  t.vertical_stance_to_walk = [wrong_rows](double z, double vz, double T, double v, double xi, double b, double g) {
    Vector5d rhs;
    rhs << z, vz, -g, v, xi;
    VerticalStance s;
    s.coefficients = wrong_rows(T, b).partialPivLu().solve(rhs);
    s.particular = s.coefficients;
    s.nullspace.setZero();
    s.multiplier = 0.0;
    return s;
  };
  const SymbolicCheck c = mutated("vertical_stance_run_to_walk", t);
  // The row changes by 2b t_ż(T), entries up to 2·0.35·4T³ against row entries of size ≤ 1 + bT-terms: O(1).
  BOOST_TEST(!c.passed());
  BOOST_TEST(c.max_relative_error > 1e-2);
}
