#include "walkrun/core/running.h"

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"
#include "walkrun/core/polynomial.h"
#include "walkrun/core/quadrature.h"

namespace walkrun {

namespace {

std::string num(double v) { return format_number(v); }
std::string stance_name(int i) { return "stance " + std::to_string(i); }

/// Time-mapping rows of (4.8)/(4.16): d^k/dt^k [1 t … t^{n−1}].
template <int N>
Eigen::Matrix<double, 1, N> time_row(double t, int k) {
  Eigen::Matrix<double, 1, N> r = Eigen::Matrix<double, 1, N>::Zero();
  for (int j = k; j < N; ++j) {
    double falling = 1.0;
    for (int i = 0; i < k; ++i) falling *= j - i;
    r(j) = falling * std::pow(t, j - k);
  }
  return r;
}

/// κ(t) = (z − z_f)/(z̈ + g): the leg-force line through the CoM with direction (χ̈, z̈ + g) meets the focus
/// plane z = z_f at χ − κχ̈ ((4.21), the intersection of reference [10]). Unbounded at touchdown and takeoff.
double focus_ratio(const Vector5d& vertical, double focus_z, double g, double t) {
  const Eigen::Vector3d z = polynomial_state<5>(vertical, t);
  return (z(0) - focus_z) / (z(2) + g);
}

/// f_i = t_χᵀ(T_s) + T_f t_χ̇ᵀ(T_s): maps P_χ,i to the next touchdown (4.18)/(4.28).
Eigen::Matrix<double, 1, 6> next_touchdown_row(double stance_duration, double flight_duration) {
  return time_row<6>(stance_duration, 0) + flight_duration * time_row<6>(stance_duration, 1);
}

void require_finite(const std::string& what, double v) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + ": expected a finite number, got " + num(v));
}

}  // namespace

double time_to_apex(double vz, double gravity) { return vz / gravity; }  // (4.4)

double time_to_touchdown(double z, double vz, double touchdown_z, double gravity) {
  const double ta = time_to_apex(vz, gravity);
  const double radicand = ta * ta + 2.0 / gravity * (z - touchdown_z);  // (4.5)
  if (!(radicand >= 0.0))
    throw std::invalid_argument("flight: expected the ballistic CoM to reach the touchdown height " + num(touchdown_z) +
                                " m, got an apex of " + num(apex_height(z, vz, gravity)) + " m");
  return ta + std::sqrt(radicand);
}

double apex_height(double z, double vz, double gravity) { return z + vz * vz / (2.0 * gravity); }  // (4.11)

double touchdown_height_above_floor(double z, double vz, double floor_z, double desired, double min_drop,
                                    double gravity) {
  return std::min(desired, z - floor_z + vz * vz / (2.0 * gravity) - min_drop);  // (4.7)
}

BallisticState ballistic_state(const Eigen::Vector3d& x, const Eigen::Vector3d& v, double gravity, double t) {
  const Eigen::Vector3d g(0.0, 0.0, -gravity);
  return {x + v * t + g * (0.5 * t * t), v + g * t};  // (4.2)/(4.3)
}

VerticalStance vertical_stance(double z_td, double vz_td, double T, double z_apex, double g, int stance) {
  const std::string who = stance_name(stance);
  if (!(std::isfinite(T) && T > 0.0))
    throw std::invalid_argument(who + ": expected a positive finite stance duration T_s, got " + num(T));
  require_finite(who + " touchdown height", z_td);
  require_finite(who + " touchdown vertical velocity", vz_td);
  require_finite(who + " apex target", z_apex);
  // (4.9): b_z = [z_TD ż_TD −g −g]ᵀ = B_z p_z with rows t_zᵀ(0), t_żᵀ(0), t_z̈ᵀ(0), t_z̈ᵀ(T).
  Eigen::Matrix<double, 4, 5> B;
  B << time_row<5>(0.0, 0), time_row<5>(0.0, 1), time_row<5>(0.0, 2), time_row<5>(T, 2);
  const Eigen::Vector4d b(z_td, vz_td, -g, -g);
  VerticalStance out;
  // (4.12): minimum-norm particular solution p_z,0 = B_zᵀ (B_z B_zᵀ)⁻¹ b_z (= [z_TD ż_TD −g/2 0 0]ᵀ).
  out.particular = B.transpose() * (B * B.transpose()).ldlt().solve(b);
  // (4.13): r_z = [−B_square⁻¹ b_final; 1] (= [0 0 0 −2T 1]ᵀ: z̈_r = 12t(t − T) vanishes at both ends).
  out.nullspace.head<4>() = -B.leftCols<4>().partialPivLu().solve(B.col(4));
  out.nullspace(4) = 1.0;
  // (4.15): the apex condition z_TO + ż_TO²/(2g) = z_apex,des (4.11) is quadratic in p̃; the root
  //   p̃ = (2ż_TD − gT − Γ)/(4T³),  Γ = √(g(gT² − 4ż_TD T + 8(z_apex − z_TD)))
  // is exact for the minimum-norm p_z,0. The other root (+Γ) is, on level ground, the force-free ballistic
  // continuation; −Γ is the one with a pushing vertical leg force z̈ + g = −12 p̃ t(T − t) > 0.
  const double radicand = g * (g * T * T - 4.0 * vz_td * T + 8.0 * (z_apex - z_td));
  if (!(radicand >= 0.0)) {
    const double lowest = z_td + (4.0 * vz_td * T - g * T * T) / 8.0;  // radicand = 0
    throw std::invalid_argument(who + ": expected an apex target of at least " + num(lowest) +
                                " m (the lowest apex reachable from touchdown at " + num(z_td) + " m with " +
                                num(vz_td) + " m/s in " + num(T) + " s), got " + num(z_apex) + " m");
  }
  const double gamma = std::sqrt(radicand);
  out.multiplier = (2.0 * vz_td - g * T - gamma) / (4.0 * T * T * T);
  if (!(out.multiplier < 0.0))
    throw std::invalid_argument(who + ": expected an apex target that needs a pushing vertical leg force, got " +
                                num(z_apex) + " m (touchdown at " + num(z_td) + " m, " + num(vz_td) + " m/s)");
  out.coefficients = out.particular + out.nullspace * out.multiplier;  // (4.12)
  return out;
}

double focus_intersection(const Vector6d& horizontal, const Vector5d& vertical, double focus_z, double g, double t) {
  const Eigen::Vector3d x = polynomial_state<6>(horizontal, t);
  return x(0) - focus_ratio(vertical, focus_z, g, t) * x(2);
}

HorizontalStanceMap horizontal_stance_map(const Vector5d& vertical, double T, double T_f, double focus_z, double g,
                                          int quadrature_order) {
  WALKRUN_CHECK(T > 0.0 && T_f >= 0.0, "stance and flight durations");
  // (4.17): rows t_χᵀ(0), t_χ̇ᵀ(T), t_χ̈ᵀ(0), t_χ̈ᵀ(T), t_χᵀ(T) + T_f t_χ̇ᵀ(T) (the last is (4.18)).
  Eigen::Matrix<double, 5, 6> B;
  B << time_row<6>(0.0, 0), time_row<6>(T, 1), time_row<6>(0.0, 2), time_row<6>(T, 2),
      next_touchdown_row(T, T_f);
  // In the monomial basis with T ≈ 0.1 s the columns of B differ by T⁵ ≈ 1e-5 and BBᵀ by its square,
  // so (4.19)'s Bᵀ(BBᵀ)⁻¹ loses ~10 digits. Any right inverse gives the same focused P (Ω r = 0 removes the
  // particular solution's nullspace part, (4.23)), so use the minimum-norm one of the balanced system
  // B̃ = R B D⁻¹, D = diag(T^k), R = diag(1, T, T², T², 1) (entries O(1)), mapped back: B⁺ := D⁻¹ B̃⁺ R.
  Eigen::Matrix<double, 6, 1> d;
  for (int k = 0; k < 6; ++k) d(k) = std::pow(T, k);
  const Eigen::Matrix<double, 5, 1> rs(1.0, T, T * T, T * T, 1.0);
  const Eigen::Matrix<double, 5, 6> Bs = rs.asDiagonal() * B * d.cwiseInverse().asDiagonal();
  const Eigen::Matrix<double, 6, 5> Bs_pinv = Bs.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::Matrix<double, 6, 5> B_pinv = d.cwiseInverse().asDiagonal() * Bs_pinv * rs.asDiagonal();
  HorizontalStanceMap m;
  // (4.20): r_χ = [−B_square⁻¹ b_final; 1], from the balanced system and rescaled to a last entry of 1.
  Eigen::Matrix<double, 6, 1> rq;
  rq.head<5>() = -Bs.leftCols<5>().partialPivLu().solve(Bs.col(5));
  rq(5) = 1.0;
  m.nullspace = d.cwiseInverse().asDiagonal() * rq;
  m.nullspace /= m.nullspace(5);
  m.basis << B_pinv.col(0), B_pinv.col(1), B_pinv.col(4), m.nullspace;
  // (4.21): M = 1/T ∫ (l − l̄)(l − l̄)ᵀ dt with χ_int(t) = l(t)ᵀP, l = t_χ − κ t_χ̈.
  // On the full coefficient space M diverges: z̈ + g = −12p̃ t(T − t) vanishes at both ends, so κ ~ 1/t.
  // Every admissible P lies in span W, W = [μ ν π r] (B W = [e1 e2 e5 0]: zero end accelerations), where
  // χ̈ = t(T − t)(α + βt) cancels the pole: lᵀW is a polynomial of degree ≤ 5 and the integrand of degree
  // ≤ 10, integrated exactly by ≥ 6 Gauss–Legendre nodes (which avoid the 0/0 ends). The default 8 nodes
  // are checked against 16 in tests/running_test.cpp (relative change < 1e-13).
  const GaussLegendre q = gauss_legendre(quadrature_order, 0.0, T);
  Eigen::Matrix<double, 4, Eigen::Dynamic> L(4, quadrature_order);
  for (int k = 0; k < quadrature_order; ++k) {
    const double t = q.nodes[static_cast<std::size_t>(k)];
    const double kappa = focus_ratio(vertical, focus_z, g, t);
    L.col(k) = (m.basis.transpose() * (time_row<6>(t, 0) - kappa * time_row<6>(t, 2)).transpose());
  }
  m.mean.setZero();
  for (int k = 0; k < quadrature_order; ++k) m.mean += q.weights[static_cast<std::size_t>(k)] / T * L.col(k);
  m.variation.setZero();
  for (int k = 0; k < quadrature_order; ++k) {
    const Eigen::Vector4d d = L.col(k) - m.mean;
    m.variation += q.weights[static_cast<std::size_t>(k)] / T * d * d.transpose();
  }
  m.variation = 0.5 * (m.variation + m.variation.transpose()).eval();
  const double rMr = m.variation(3, 3);
  WALKRUN_CHECK(rMr > 0.0, "the nullspace direction must change the focus intersection");
  // (4.22)/(4.23): Ω = I − r rᵀM/(rᵀMr); in W coordinates Ω e_j = e_j − e_4 M_{4j}/M_{44}.
  auto omega = [&](int j) {
    Eigen::Vector4d e = Eigen::Vector4d::Unit(j);
    e(3) -= m.variation(3, j) / rMr;
    return e;
  };
  const Eigen::Vector4d w_mu = omega(0), w_nu = omega(1), w_pi = omega(2);
  // (4.24): choose χ_TD,i+1 so that the mean intersection l̄ᵀP equals the foot: e⊕ = Ωπ/(l̄ᵀΩπ).
  const double mean_pi = m.mean.dot(w_pi);
  WALKRUN_CHECK(std::abs(mean_pi) > 1e-12, "the next touchdown must move the mean intersection");
  const Eigen::Vector4d e_foot = w_pi / mean_pi;
  m.e_foot = m.basis * e_foot;
  m.a_p = m.basis * (w_mu - e_foot * m.mean.dot(w_mu));
  m.a_v = m.basis * (w_nu - e_foot * m.mean.dot(w_nu));
  return m;
}

RunningSequence plan_running_sequence(const RunningSequenceInput& in) {
  const RunningParams& r = in.params;
  const int n = static_cast<int>(in.feet.size());
  if (n < 2) throw std::invalid_argument("running sequence: expected at least 2 stances, got " + std::to_string(n));
  if (!(std::isfinite(in.gravity) && in.gravity > 0.0))
    throw std::invalid_argument("running sequence: expected a positive finite gravity, got " + num(in.gravity));
  if (!(std::isfinite(r.stance) && r.stance > 0.0))
    throw std::invalid_argument("running.stance: expected a positive finite stance duration T_s, got " + num(r.stance));
  if (!(std::isfinite(r.apex_height) && std::isfinite(r.touchdown_height) && r.apex_height > r.touchdown_height))
    throw std::invalid_argument("running.apex_height: expected an apex above the touchdown height " +
                                num(r.touchdown_height) + " m, got " + num(r.apex_height) + " m");
  if (!(std::isfinite(r.min_apex_drop) && r.min_apex_drop >= 0.0 && std::isfinite(r.focus_depth)))
    throw std::invalid_argument("running.min_apex_drop: expected a non-negative finite drop, got " + num(r.min_apex_drop));
  for (int i = 0; i < n; ++i)
    if (!in.feet[static_cast<std::size_t>(i)].allFinite())
      throw std::invalid_argument(stance_name(i + 1) + " foot: expected finite coordinates");
  if (!in.first_touchdown.allFinite() || !std::isfinite(in.first_touchdown_vz) || !in.final_takeoff_velocity.allFinite())
    throw std::invalid_argument("running sequence: expected a finite first touchdown state and final takeoff velocity");

  const double g = in.gravity;
  RunningSequence seq;
  seq.stances.resize(static_cast<std::size_t>(n));
  // Vertical plan, forward (4.9)–(4.15) with flights (4.5)–(4.7).
  double z_td = in.first_touchdown.z(), vz_td = in.first_touchdown_vz, t0 = 0.0;
  for (int i = 0; i < n; ++i) {
    RunningStance& s = seq.stances[static_cast<std::size_t>(i)];
    s.t0 = t0;
    s.stance_duration = r.stance;
    s.floor_z = in.feet[static_cast<std::size_t>(i)].z();
    const double next_floor = in.feet[static_cast<std::size_t>(std::min(i + 1, n - 1))].z();
    s.apex_target = next_floor + r.apex_height;  // (4.10)
    s.vertical = vertical_stance(z_td, vz_td, r.stance, s.apex_target, g, i + 1);
    const Eigen::Vector3d takeoff = polynomial_state<5>(s.vertical.coefficients, r.stance);  // (4.14)
    const double z_to = takeoff(0), vz_to = takeoff(1);
    const double dz_td = touchdown_height_above_floor(z_to, vz_to, next_floor, r.touchdown_height, r.min_apex_drop, g);
    const double z_next = next_floor + dz_td;  // z_TD = z_floor + Δz_TD
    s.flight_duration = time_to_touchdown(z_to, vz_to, z_next, g);  // (4.5)
    vz_td = vz_to - g * s.flight_duration;                          // (4.6)
    z_td = z_next;
    t0 += r.stance + s.flight_duration;
  }
  // Horizontal maps (4.24), then the sparse system (4.31): ω = [χ_TD,1; χ̇_TO,1; …; χ_TD,N; χ̇_TO,N].
  for (RunningStance& s : seq.stances)
    s.horizontal = horizontal_stance_map(s.vertical.coefficients, s.stance_duration, s.flight_duration,
                                         s.floor_z - r.focus_depth, g);
  const int m = 2 * n;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(m * 3));
  seq.rhs.setZero(m, 2);
  auto foot_xy = [&](int i) { return Eigen::RowVector2d(in.feet[static_cast<std::size_t>(i)].head<2>().transpose()); };
  triplets.emplace_back(0, 0, 1.0);
  seq.rhs.row(0) = in.first_touchdown.head<2>().transpose();  // (4.26)
  for (int i = 0; i + 1 < n; ++i) {
    const RunningStance& s = seq.stances[static_cast<std::size_t>(i)];
    const RunningStance& next = seq.stances[static_cast<std::size_t>(i + 1)];
    // (4.28): χ_TD,i+1 = f_i P_i,  f_i = t_χᵀ(T_s) + T_f t_χ̇ᵀ(T_s).
    const Eigen::Matrix<double, 1, 6> f = next_touchdown_row(s.stance_duration, s.flight_duration);
    const int td_next = 2 * (i + 1);
    triplets.emplace_back(td_next, td_next, 1.0);
    triplets.emplace_back(td_next, 2 * i, -f.dot(s.horizontal.a_p));
    triplets.emplace_back(td_next, 2 * i + 1, -f.dot(s.horizontal.a_v));
    seq.rhs.row(td_next) = f.dot(s.horizontal.e_foot) * foot_xy(i);
    // (4.29): χ̇_TO,i = b_{i+1} P_{i+1},  b = t_χ̇ᵀ(0) (horizontal velocity is constant in flight).
    const Eigen::Matrix<double, 1, 6> bb = time_row<6>(0.0, 1);
    const int to = 2 * i + 1;
    triplets.emplace_back(to, to, 1.0);
    triplets.emplace_back(to, td_next, -bb.dot(next.horizontal.a_p));
    triplets.emplace_back(to, td_next + 1, -bb.dot(next.horizontal.a_v));
    seq.rhs.row(to) = bb.dot(next.horizontal.e_foot) * foot_xy(i + 1);
  }
  triplets.emplace_back(m - 1, m - 1, 1.0);
  seq.rhs.row(m - 1) = in.final_takeoff_velocity.transpose();  // (4.27)
  seq.system.resize(m, m);
  seq.system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(seq.system);
  WALKRUN_CHECK(lu.info() == Eigen::Success, "running system factorisation");
  seq.waypoints = lu.solve(seq.rhs);
  WALKRUN_CHECK(seq.waypoints.allFinite(), "running waypoints must be finite");
  // (4.32)/(4.24): P_χ,i from the waypoints and the foot.
  for (int i = 0; i < n; ++i) {
    RunningStance& s = seq.stances[static_cast<std::size_t>(i)];
    s.coefficients = s.horizontal.a_p * seq.waypoints.row(2 * i) + s.horizontal.a_v * seq.waypoints.row(2 * i + 1) +
                     s.horizontal.e_foot * foot_xy(i);
  }
  return seq;
}

Eigen::Matrix<double, Eigen::Dynamic, 2> RunningDenseForm::waypoints(const Eigen::MatrixXd& feet_xy) const {
  const Eigen::Index m = S.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  return (I - S * A).inverse() * (S * E * feet_xy + boundary);  // (4.31)
}

RunningDenseForm running_dense_form(const RunningSequence& seq, const RunningSequenceInput& in) {
  const int n = static_cast<int>(seq.stances.size());
  RunningDenseForm d;
  d.S = Eigen::MatrixXd::Zero(2 * n, 6 * n);
  d.A = Eigen::MatrixXd::Zero(6 * n, 2 * n);
  d.E = Eigen::MatrixXd::Zero(6 * n, n);
  d.boundary = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    const RunningStance& s = seq.stances[static_cast<std::size_t>(i)];
    d.A.block<6, 1>(6 * i, 2 * i) = s.horizontal.a_p;  // (4.25)
    d.A.block<6, 1>(6 * i, 2 * i + 1) = s.horizontal.a_v;
    d.E.block<6, 1>(6 * i, i) = s.horizontal.e_foot;
    if (i + 1 < n) {
      d.S.block<1, 6>(2 * (i + 1), 6 * i) = next_touchdown_row(s.stance_duration, s.flight_duration);  // f_i (4.28)
      d.S.block<1, 6>(2 * i + 1, 6 * (i + 1)) = time_row<6>(0.0, 1);                                   // b_{i+1} (4.29)
    }
  }
  d.boundary.row(0) = in.first_touchdown.head<2>().transpose();  // χ_I
  d.boundary.row(2 * n - 1) = in.final_takeoff_velocity.transpose();  // χ_T
  return d;
}

}  // namespace walkrun

namespace walkrun {

Plan running_plan(const RunningSequence& seq, const RunningSequenceInput& in, const PlanConstants& c) {
  std::vector<TimelinePhase> phases;
  std::vector<Segment> segments;
  const int n = static_cast<int>(seq.stances.size());
  const Foot second = in.first_foot == Foot::left ? Foot::right : Foot::left;
  FootTrack left(in.feet[in.first_foot == Foot::left ? 0 : 1]);
  FootTrack right(in.feet[in.first_foot == Foot::left ? 1 : 0]);
  for (int i = 0; i < n; ++i) {
    const RunningStance& s = seq.stances[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& foot = in.feet[static_cast<std::size_t>(i)];
    StanceSegment st{s.coefficients.col(0), s.coefficients.col(1), s.vertical.coefficients};
    phases.push_back(TimelinePhase{s.t0, s.t0 + s.stance_duration, Gait::run, PhaseKind::stance, {foot}, 0});
    const SegmentState to = evaluate_segment(st, c, s.stance_duration);
    segments.emplace_back(st);
    phases.push_back(TimelinePhase{s.t0 + s.stance_duration, s.t0 + s.stance_duration + s.flight_duration, Gait::run,
                                   PhaseKind::flight, {}, 0});
    segments.emplace_back(FlightSegment{to.com, to.com_velocity});
    // The foot of stance i + 2 (same foot) swings from this takeoff to that touchdown.
    if (i + 2 < n) {
      const Foot f = i % 2 == 0 ? in.first_foot : second;
      const Eigen::Vector3d& target = in.feet[static_cast<std::size_t>(i + 2)];
      const double t_lift = s.t0 + s.stance_duration, t_land = seq.stances[static_cast<std::size_t>(i + 2)].t0;
      FootTrack& track = f == Foot::left ? left : right;
      track.add_swing(t_lift, target, std::max(foot.z(), target.z()) + in.swing_height, t_land - t_lift);
    }
  }
  // Phase boundaries must be contiguous to the bit: snap each start to the previous end.
  for (std::size_t i = 1; i < phases.size(); ++i) phases[i].t0 = phases[i - 1].t1;
  return Plan(c, std::move(phases), std::move(segments), std::move(left), std::move(right));
}

}  // namespace walkrun
