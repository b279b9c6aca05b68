// Running planner (thesis ch. 4): flights, vertical and horizontal stance splines, focusing, multi-step solve.
#include <boost/test/unit_test.hpp>
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "walkrun/core/quadrature.h"
#include "walkrun/core/running.h"

using namespace walkrun;

namespace {

constexpr double g = 9.81;

/// A 6-stance run: 0.4 m steps, feet ±0.1 m, landing from an apex 0.04 m above touchdown.
RunningSequenceInput default_input(int stances = 6) {
  RunningSequenceInput in;
  in.params = RunningParams{};  // T_s 0.12, apex 0.90, touchdown 0.86, min drop 0.01, focus 0
  in.gravity = g;
  for (int i = 0; i < stances; ++i) in.feet.emplace_back(0.05 + 0.4 * i, i % 2 == 0 ? 0.1 : -0.1, 0.0);
  in.first_touchdown = {0.0, 0.05, 0.86};
  in.first_touchdown_vz = -std::sqrt(2 * g * 0.04);
  in.final_takeoff_velocity = {1.3, 0.0};
  return in;
}

template <int N>
double poly(const Eigen::Matrix<double, N, 1>& c, double t, int k) {
  double s = 0;
  for (int j = k; j < N; ++j) {
    double f = 1;
    for (int i = 0; i < k; ++i) f *= j - i;
    s += c(j) * f * std::pow(t, j - k);
  }
  return s;
}

double variation_of(const Vector6d& P, const Vector5d& pz, double T, double zf, int order) {
  const GaussLegendre q = gauss_legendre(order, 0.0, T);
  double mean = 0, sq = 0;
  for (std::size_t k = 0; k < q.nodes.size(); ++k) mean += q.weights[k] / T * focus_intersection(P, pz, zf, g, q.nodes[k]);
  for (std::size_t k = 0; k < q.nodes.size(); ++k) {
    const double d = focus_intersection(P, pz, zf, g, q.nodes[k]) - mean;
    sq += q.weights[k] / T * d * d;
  }
  return sq;
}

}  // namespace

BOOST_AUTO_TEST_CASE(gauss_legendre_integrates_polynomials_exactly) {
  const GaussLegendre q = gauss_legendre(6, 0.0, 2.0);
  for (int p = 0; p <= 11; ++p) {
    double s = 0;
    for (std::size_t k = 0; k < 6; ++k) s += q.weights[k] * std::pow(q.nodes[k], p);
    BOOST_TEST(std::abs(s - std::pow(2.0, p + 1) / (p + 1)) <= 1e-13 * std::pow(2.0, p + 1));
  }
  for (double x : q.nodes) BOOST_TEST((x > 0.0 && x < 2.0));
}

BOOST_AUTO_TEST_CASE(flight_reaches_touchdown_and_apex) {
  const Eigen::Vector3d x0(0.1, 0.2, 0.88), v0(1.2, -0.1, 0.7);
  const double ta = time_to_apex(v0.z(), g);
  BOOST_TEST(std::abs(ballistic_state(x0, v0, g, ta).velocity.z()) <= 1e-15);
  BOOST_TEST(std::abs(ballistic_state(x0, v0, g, ta).position.z() - apex_height(x0.z(), v0.z(), g)) <= 1e-15);
  const double td = time_to_touchdown(x0.z(), v0.z(), 0.86, g);
  BOOST_TEST(std::abs(ballistic_state(x0, v0, g, td).position.z() - 0.86) <= 1e-14);
  BOOST_TEST(ballistic_state(x0, v0, g, td).velocity.z() < 0.0);
  // (4.7): the touchdown height is capped so that the CoM drops at least min_drop below the apex.
  const double apex = apex_height(x0.z(), v0.z(), g);
  BOOST_TEST(touchdown_height_above_floor(x0.z(), v0.z(), 0.0, 10.0, 0.01, g) == apex - 0.01,
             boost::test_tools::tolerance(1e-14));
  BOOST_TEST(touchdown_height_above_floor(x0.z(), v0.z(), 0.0, 0.5, 0.01, g) == 0.5);
  BOOST_CHECK_THROW((void)time_to_touchdown(0.5, 0.0, 0.86, g), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(vertical_stance_meets_4_9_and_the_apex) {
  std::mt19937 rng(49);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double T = 0.08 + 0.2 * u(rng), z = 0.8 + 0.1 * u(rng), vz = -1.2 * u(rng), za = z + 0.02 + 0.1 * u(rng);
    const VerticalStance v = vertical_stance(z, vz, -g, T, za, g, 1);
    // (4.9), values O(1): rounding ≪ 1e-10.
    BOOST_TEST(std::abs(poly<5>(v.coefficients, 0, 0) - z) <= 1e-10);
    BOOST_TEST(std::abs(poly<5>(v.coefficients, 0, 1) - vz) <= 1e-10);
    BOOST_TEST(std::abs(poly<5>(v.coefficients, 0, 2) + g) <= 1e-10);
    BOOST_TEST(std::abs(poly<5>(v.coefficients, T, 2) + g) <= 1e-10);
    // (4.11) with (4.15): apex of the next flight.
    const double zt = poly<5>(v.coefficients, T, 0), vt = poly<5>(v.coefficients, T, 1);
    BOOST_TEST(std::abs(apex_height(zt, vt, g) - za) <= 1e-10);
    BOOST_TEST(vt > 0.0);
    // Minimum-norm particular solution = [z ż −g/2 0 0]; nullspace [0 0 0 −2T 1] (4.12)/(4.13).
    Vector5d p0;
    p0 << z, vz, -g / 2, 0, 0;
    BOOST_TEST((v.particular - p0).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST(std::abs(v.nullspace(3) + 2 * T) <= 1e-13);
    // Vertical leg force m(z̈ + g) > 0 strictly inside the stance.
    for (int k = 1; k < 20; ++k) BOOST_TEST(poly<5>(v.coefficients, T * k / 20.0, 2) + g > 0.0);
  }
}

BOOST_AUTO_TEST_CASE(the_other_root_is_the_ballistic_continuation) {
  // On level ground with the incoming apex as target, the +Γ root of the apex quadratic is p̃ = 0 (no force).
  const double T = 0.12, za = 0.9, z = 0.86, vz = -std::sqrt(2 * g * (za - z));
  const double gamma = std::sqrt(g * (g * T * T - 4 * vz * T + 8 * (za - z)));
  BOOST_TEST(std::abs((2 * vz - g * T + gamma) / (4 * T * T * T)) <= 1e-10);
  const VerticalStance v = vertical_stance(z, vz, -g, T, za, g, 3);
  BOOST_TEST(v.multiplier < -1.0);  // the chosen root pushes
}

BOOST_AUTO_TEST_CASE(unreachable_apex_names_stance_target_and_lowest_reachable) {
  try {
    (void)vertical_stance(0.86, -2.0, -g, 0.12, 0.70, g, 4);
    BOOST_FAIL("accepted an unreachable apex");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("stance 4") != std::string::npos, m);
    BOOST_TEST(m.find("0.7 m") != std::string::npos, m);
    const double lowest = 0.86 + (4 * -2.0 * 0.12 - g * 0.12 * 0.12) / 8;
    BOOST_TEST(m.find(format_number(lowest)) != std::string::npos, m);
  }
  BOOST_CHECK_THROW((void)vertical_stance(0.86, -0.5, -g, 0.0, 0.9, g, 1), std::invalid_argument);
  BOOST_CHECK_THROW((void)vertical_stance(0.86, std::nan(""), -g, 0.12, 0.9, g, 1), std::invalid_argument);
}

/// The default run over stepping stones of different heights (floors per stance, (4.10)).
RunningSequenceInput stones_input() {
  RunningSequenceInput in = default_input(7);
  const double heights[] = {0.0, 0.05, 0.12, 0.06, -0.04, 0.0, 0.02};
  for (int i = 0; i < 7; ++i) in.feet[i].z() = heights[i];
  in.params.focus_depth = 0.3;
  return in;
}

BOOST_AUTO_TEST_CASE(sequence_meets_every_boundary_condition) {
 for (const RunningSequenceInput& in : {default_input(), stones_input()}) {
  const RunningSequence seq = plan_running_sequence(in);
  const int n = static_cast<int>(seq.stances.size());
  for (int i = 0; i < n; ++i) {
    const RunningStance& s = seq.stances[i];
    const double T = s.stance_duration;
    for (int a = 0; a < 2; ++a) {
      const Vector6d P = s.coefficients.col(a);
      // (4.17): touchdown position, takeoff velocity, zero horizontal force at both ends, next touchdown.
      // P has entries up to ≈ |χ|/T⁵ ≈ 1e5 from a balanced right inverse (relative error ≈ 1e-15), so each
      // condition is met to ≈ 1e-15·Σ|p_k T^k|·(1/T²) ≲ 1e-12 in SI units; 1e-10 is the bound.
      BOOST_TEST(std::abs(poly<6>(P, 0, 0) - seq.waypoints(2 * i, a)) <= 1e-10);
      BOOST_TEST(std::abs(poly<6>(P, T, 1) - seq.waypoints(2 * i + 1, a)) <= 1e-10);
      BOOST_TEST(std::abs(poly<6>(P, 0, 2)) <= 1e-10);
      BOOST_TEST(std::abs(poly<6>(P, T, 2)) <= 1e-10);
      if (i + 1 < n)
        BOOST_TEST(std::abs(poly<6>(P, T, 0) + s.flight_duration * poly<6>(P, T, 1) - seq.waypoints(2 * i + 2, a)) <= 1e-10);
      // Mean focus intersection equals the foot (independent high-order quadrature of χ_int itself).
      const GaussLegendre q = gauss_legendre(40, 0.0, T);
      double mean = 0;
      for (std::size_t k = 0; k < q.nodes.size(); ++k)
        mean += q.weights[k] / T * focus_intersection(P, s.vertical.coefficients, s.floor_z - in.params.focus_depth, g, q.nodes[k]);
      // 40 nodes integrate the degree-5 polynomial χ_int exactly; the rest is rounding (≈ 1e-15 m).
      BOOST_TEST(std::abs(mean - in.feet[i](a)) <= 1e-10);
    }
    // Each flight reaches its apex target (4.10)/(4.11).
    const double zt = poly<5>(s.vertical.coefficients, T, 0), vt = poly<5>(s.vertical.coefficients, T, 1);
    BOOST_TEST(std::abs(apex_height(zt, vt, g) - s.apex_target) <= 1e-10);
  }
  BOOST_TEST(seq.waypoints.row(0).isApprox(in.first_touchdown.head<2>().transpose(), 1e-15));
  BOOST_TEST((seq.waypoints.row(2 * n - 1) - in.final_takeoff_velocity.transpose()).norm() <= 1e-12);
  // Apex targets follow the next stance's floor (4.10).
  for (int i = 0; i + 1 < n; ++i)
    BOOST_TEST(seq.stances[i].apex_target == in.feet[i + 1].z() + in.params.apex_height);
 }
}

BOOST_AUTO_TEST_CASE(focusing_matrix_is_psd_converged_and_optimal) {
  const RunningSequenceInput in = default_input();
  const RunningSequence seq = plan_running_sequence(in);
  for (const RunningStance& s : seq.stances) {
    const HorizontalStanceMap& m = s.horizontal;
    BOOST_TEST((m.variation - m.variation.transpose()).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(m.variation);
    // PSD up to rounding of a sum of 8 products of O(‖M‖) terms.
    BOOST_TEST(eig.eigenvalues().minCoeff() >= -1e-14 * eig.eigenvalues().maxCoeff());
    // Doubling the Gauss–Legendre order changes M by < 1e-13 relative (the integrand is a degree-10 polynomial).
    const HorizontalStanceMap m16 =
        horizontal_stance_map(s.vertical.coefficients, s.stance_duration, s.flight_duration, s.floor_z, g,
                              StanceMapOptions{.quadrature_order = 16});
    BOOST_TEST((m16.variation - m.variation).norm() <= 1e-13 * m.variation.norm());
    BOOST_TEST((m16.mean - m.mean).norm() <= 1e-13 * m.mean.norm());
    // The focus optimum is a minimum: moving along the nullspace either way raises the variation.
    for (int a = 0; a < 2; ++a) {
      const Vector6d P = s.coefficients.col(a);
      const double v0 = variation_of(P, s.vertical.coefficients, s.stance_duration, s.floor_z, 8);
      const double eps = 1e-3 * P.norm() / m.nullspace.norm();
      BOOST_TEST(variation_of(P + eps * m.nullspace, s.vertical.coefficients, s.stance_duration, s.floor_z, 8) > v0);
      BOOST_TEST(variation_of(P - eps * m.nullspace, s.vertical.coefficients, s.stance_duration, s.floor_z, 8) > v0);
    }
  }
}

BOOST_AUTO_TEST_CASE(sparse_solve_matches_the_dense_form_4_31) {
  for (int n : {2, 3, 6, 10}) {
    const RunningSequenceInput in = default_input(n);
    const RunningSequence seq = plan_running_sequence(in);
    Eigen::MatrixXd feet(n, 2);
    for (int i = 0; i < n; ++i) feet.row(i) = in.feet[i].head<2>().transpose();
    const RunningDenseForm d = running_dense_form(seq, in);
    // (I − SA) is well conditioned here (banded, unit diagonal, off-diagonals < 2); both solves are
    // backward stable, so they agree to ≈ κ·ε·‖ω‖ ≪ 1e-12.
    BOOST_TEST((d.waypoints(feet) - seq.waypoints).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((Eigen::MatrixXd(seq.system) - (Eigen::MatrixXd::Identity(2 * n, 2 * n) - d.S * d.A)).cwiseAbs().maxCoeff() <= 1e-15);
  }
}

BOOST_AUTO_TEST_CASE(plan_is_c2_with_physical_forces) {
  const RunningSequenceInput in = default_input();
  const RunningSequence seq = plan_running_sequence(in);
  PlanConstants c{79.2, g, 0.85, std::sqrt(0.85 / g)};
  const Plan plan = running_plan(seq, in, c);
  BOOST_TEST(plan.phases().size() == 2 * seq.stances.size());
  for (std::size_t i = 0; i + 1 < plan.phases().size(); ++i) {
    const PlanSample l = plan.evaluate_in_phase(i, plan.phases()[i].duration());
    const PlanSample r = plan.evaluate_in_phase(i + 1, 0.0);
    // CoM C² across touchdown and takeoff: the flight starts from the stance's end state exactly; the
    // stance starts where (4.28)/(4.6) put it, up to the rounding of the solves (≈ 1e-14).
    BOOST_TEST((l.com - r.com).cwiseAbs().maxCoeff() <= 1e-9);
    BOOST_TEST((l.com_velocity - r.com_velocity).cwiseAbs().maxCoeff() <= 1e-9);
    BOOST_TEST((l.com_acceleration - r.com_acceleration).cwiseAbs().maxCoeff() <= 1e-9);
    BOOST_TEST((l.dcm - r.dcm).cwiseAbs().maxCoeff() <= 1e-9);
  }
  for (std::size_t i = 0; i < plan.phases().size(); ++i) {
    const double T = plan.phases()[i].duration();
    for (int k = 0; k <= 20; ++k) {
      const PlanSample s = plan.evaluate_in_phase(i, T * k / 20.0);
      if (plan.phases()[i].kind == PhaseKind::flight) {
        BOOST_TEST(s.leg_force.norm() <= 1e-9);                  // no force in flight
        BOOST_TEST((s.ecmp - s.com).norm() <= 1e-12);           // eCMP = CoM in flight (ch. 6)
      } else {
        BOOST_TEST(s.leg_force.z() >= -1e-9);                   // vertical force ≥ 0 in stance
        if (k == 0 || k == 20) BOOST_TEST(s.leg_force.norm() <= 1e-8);  // zero at both ends (4.9)/(4.17)
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(shift_and_mirror_invariance) {
  const RunningSequenceInput in = default_input();
  const RunningSequence base = plan_running_sequence(in);
  RunningSequenceInput shifted = in, mirrored = in;
  const Eigen::Vector3d d(1.7, -0.4, 0.3);
  for (auto& f : shifted.feet) f += d;
  shifted.first_touchdown += d;
  for (auto& f : mirrored.feet) f.y() = -f.y();
  mirrored.first_touchdown.y() = -mirrored.first_touchdown.y();
  mirrored.final_takeoff_velocity.y() = -mirrored.final_takeoff_velocity.y();
  const RunningSequence s = plan_running_sequence(shifted), m = plan_running_sequence(mirrored);
  PlanConstants c{79.2, g, 0.85, std::sqrt(0.85 / g)};
  const Plan pb = running_plan(base, in, c), ps = running_plan(s, shifted, c), pm = running_plan(m, mirrored, c);
  for (int k = 0; k <= 200; ++k) {
    const double t = pb.duration() * k / 200.0;
    const PlanSample b = pb.evaluate(t), sh = ps.evaluate(t), mi = pm.evaluate(t);
    // Shift: the same arithmetic on offset values; errors are rounding of O(|d|) ≈ 1e-15 per operation.
    BOOST_TEST((sh.com - b.com - d).cwiseAbs().maxCoeff() <= 1e-12);
    BOOST_TEST((mi.com - Eigen::Vector3d(b.com.x(), -b.com.y(), b.com.z())).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(bad_input_names_the_parameter_and_stance) {
  auto message = [](RunningSequenceInput in) {
    try {
      (void)plan_running_sequence(in);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RunningSequenceInput in = default_input();
  in.params.stance = 0;
  BOOST_TEST(message(in).find("running.stance") != std::string::npos);
  in = default_input();
  in.params.apex_height = 0.8;
  BOOST_TEST(message(in).find("running.apex_height") != std::string::npos);
  in = default_input(1);
  BOOST_TEST(message(in).find("at least 2 stances") != std::string::npos);
  in = default_input();
  in.feet[3].x() = std::nan("");
  BOOST_TEST(message(in).find("stance 4") != std::string::npos);
  in = default_input();
  in.feet[2].z() = -0.5;  // a drop of 0.5 m: the apex target of stance 2 is unreachable
  BOOST_TEST(message(in).find("stance 2") != std::string::npos, message(in));
  in = default_input();
  in.first_touchdown_vz = std::numeric_limits<double>::infinity();
  BOOST_TEST(!message(in).empty());
}

BOOST_AUTO_TEST_CASE(transition_stance_maps_converge_and_keep_their_free_accelerations) {
  // Walk-to-run: touchdown from walking (z̈_TD ≈ 0, no pole at t = 0); run-to-walk: takeoff into walking.
  const double T = 0.12, b = 0.294;
  const VerticalStance w2r = vertical_stance(0.85, 0.0, 0.1, T, 0.90, g, 1);
  const VerticalStance r2w = vertical_stance_to_walk(0.86, -0.88, T, 0.85, 0.851, b, g, 5);
  for (const auto& [v, opt] : {std::pair{w2r, StanceMapOptions{.free_touchdown_acceleration = true}},
                               std::pair{r2w, StanceMapOptions{.free_takeoff_acceleration = true}}}) {
    StanceMapOptions o16 = opt, o32 = opt;  // the planner's 32 nodes against 64
    o16.quadrature_order = 32;
    o32.quadrature_order = 64;
    const double Tf = opt.free_takeoff_acceleration ? 0.0 : 0.15;
    const HorizontalStanceMap m16 = horizontal_stance_map(v.coefficients, T, Tf, 0.0, g, o16);
    const HorizontalStanceMap m32 = horizontal_stance_map(v.coefficients, T, Tf, 0.0, g, o32);
    // The integrand is a smooth rational function here (z̈ + g ≠ 0 at the walking end), but z̈ + g, a quadratic,
    // has its second root just outside the stance (≈ 0.02 s before the walk-to-run touchdown), so Gauss–Legendre
    // converges geometrically but slowly: measured 6e-4 relative at 8 nodes, 1e-7 at 16; 32 nodes (the planner's
    // choice) agree with 64 to 1e-10.
    BOOST_TEST((m16.variation - m32.variation).norm() <= 1e-10 * m32.variation.norm());
    BOOST_TEST((m16.mean - m32.mean).norm() <= 1e-10 * m32.mean.norm());
    // The free acceleration is met by its own column and not by the others (B a = e_k, (5.24)).
    const int row = opt.free_touchdown_acceleration ? 0 : 1;  // χ̈ at t = 0 or t = T
    const double t_end = row == 0 ? 0.0 : T;
    const Vector6d& a_free = opt.free_touchdown_acceleration ? m16.a_atd : m16.a_ato;
    BOOST_TEST(std::abs(poly<6>(a_free, t_end, 2) - 1.0) <= 1e-9);
    BOOST_TEST(std::abs(poly<6>(m16.a_p, t_end, 2)) <= 1e-9);
    BOOST_TEST(std::abs(poly<6>(m16.a_v, t_end, 2)) <= 1e-9);
    BOOST_TEST(std::abs(poly<6>(m16.e_foot, t_end, 2)) <= 1e-9);
    // The other end stays ballistic: zero acceleration for every column.
    const double t_other = row == 0 ? T : 0.0;
    for (const Vector6d* c : {&m16.a_p, &m16.a_v, &m16.e_foot, &a_free}) BOOST_TEST(std::abs(poly<6>(*c, t_other, 2)) <= 1e-9);
  }
}
