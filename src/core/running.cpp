#include "walkrun/core/running.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <complex>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/errors.h"
#include "walkrun/core/polynomial.h"
#include "walkrun/core/quadrature.h"
#include "quadrature_rule.h"
#include "walkrun/core/format.h"
#include "walkrun/core/mutation.h"

namespace walkrun {

namespace {

std::string num(double v) { return format_number(v); }
std::string stance_name(int i) { return "stance " + std::to_string(i); }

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

/// Rejects a non-finite input of stance `stance`; the message ("stance 2 touchdown height: …") is built only then.
void require_finite(int stance, const char* what, double v) {
  if (!std::isfinite(v))
    throw std::invalid_argument(stance_name(stance) + " " + what + ": expected a finite number, got " + num(v));
}

}  // namespace

double time_to_apex(double vz, double gravity) { return vz / gravity; }  // (4.4)

double time_to_touchdown(double z, double vz, double touchdown_z, double gravity) {
  const double ta = time_to_apex(vz, gravity);
  const double radicand = ta * ta + 2.0 / gravity * (z - touchdown_z);  // (4.5)
  if (!(radicand >= 0.0))
    throw PlanningError(std::nullopt, "flight",
                        "expected the ballistic CoM to reach the touchdown height " + num(touchdown_z) +
                            " m, got an apex of " + num(apex_height(z, vz, gravity)) + " m",
                        "the flight's apex " + num(apex_height(z, vz, gravity)) + " m");
  // mutant flight_wrong_root: the other root of (4.5), t_apex − √(…) (before the apex, or negative).
  return mutation::active(mutation::Mutant::flight_wrong_root) ? ta - std::sqrt(radicand) : ta + std::sqrt(radicand);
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

FlightToTouchdown flight_to_touchdown(const Vector5d& p, double T, double next_floor, const RunningParams& r,
                                      double g) {
  const Eigen::Vector3d takeoff = polynomial_state<5>(p, T);  // (4.14)
  const double z_to = takeoff(0), vz_to = takeoff(1);
  FlightToTouchdown f;
  f.touchdown_height =
      next_floor + touchdown_height_above_floor(z_to, vz_to, next_floor, r.touchdown_height, r.min_apex_drop, g);
  f.duration = time_to_touchdown(z_to, vz_to, f.touchdown_height, g);  // (4.5)
  f.touchdown_vz = vz_to - g * f.duration;                            // (4.6)
  return f;
}

// The nodes for a transition stance's focusing integrals (4.21) from the pole of their rational integrand.
// κ = (z − z_f)/(z̈ + g) has poles at the roots of z̈ + g = 2p₂ + 6p₃t + 12p₄t² + g; the root at the ballistic end
// (0 or T) is removable (the stance basis cancels it, horizontal_stance_map), the other is a true pole w. Mapped
// to u = (2w − T)/T it bounds the Bernstein ellipse of analyticity, ρ = max|u ± √(u² − 1)| > 1, and the n-point
// rule's error decays as ρ^(−2n) (Trefethen, Approximation Theory and Approximation Practice, Thm 19.3):
// n = 23/ln ρ makes ρ^(−2n) = e^(−46) ≈ 1e-20, below double rounding with room for the theorem's constant.
int transition_quadrature_order(const Vector5d& p, double T, double g) {
  const double a = 12.0 * p(4), b = 6.0 * p(3), c = 2.0 * p(2) + g;
  std::array<std::complex<double>, 2> roots;
  int count = 0;
  if (std::abs(a) > 1e-300) {
    const std::complex<double> d = std::sqrt(std::complex<double>(b * b - 4.0 * a * c));
    roots = {(-b + d) / (2.0 * a), (-b - d) / (2.0 * a)};
    count = 2;
  } else if (std::abs(b) > 1e-300) {
    roots[0] = -c / b;
    count = 1;
  }
  double rho = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const std::complex<double> w = roots[static_cast<std::size_t>(k)];
    if (std::abs(w) <= 1e-9 * T || std::abs(w - T) <= 1e-9 * T) continue;  // the removable root at a ballistic end
    const std::complex<double> u = (2.0 * w - T) / T, s = std::sqrt(u * u - 1.0);
    rho = std::min(rho, std::max(std::abs(u + s), std::abs(u - s)));
  }
  if (!(rho > 1.0 + 1e-12)) return 200;
  return std::clamp(static_cast<int>(std::ceil(23.0 / std::log(rho))), 32, 200);
}


double min_vertical_force_per_mass(const Vector5d& p, double T, double g) {
  // z̈(t) = 2p₂ + 6p₃t + 12p₄t² is quadratic: its minimum on [0, T] is at an end or at the vertex.
  auto acc = [&](double t) { return polynomial_state<5>(p, t)(2); };
  double lowest = std::min(acc(0.0), acc(T));
  if (p(4) > 0.0) {
    const double vertex = -6.0 * p(3) / (24.0 * p(4));
    if (vertex > 0.0 && vertex < T) lowest = std::min(lowest, acc(vertex));
  }
  return lowest + g;
}

namespace {

/// Rejects a stance whose vertical leg force m(z̈ + g) would pull (the foot cannot pull on the floor).
/// The tolerance 1e-9 m/s² absorbs the rounding of z̈ + g at an end where it vanishes by construction.
void require_pushing(const Vector5d& p, double T, double g, int stance) {
  const double lowest = min_vertical_force_per_mass(p, T, g);
  if (lowest < -1e-9)
    throw PlanningError(std::nullopt, stance_name(stance),
                        "expected a pushing vertical leg force (z̈ + g ≥ 0) throughout the stance, got " + num(lowest) +
                            " m/s² at its minimum",
                        "z̈ + g ≥ 0 (the foot cannot pull on the floor)");
}

/// Rejects a stance that takes off falling. Every vertical_stance() is followed by a flight, which needs ż_TO > 0:
/// with ż_TO ≤ 0 the apex (4.4) t_apex = ż_TO/g ≤ 0 lies before the takeoff, the apex (5.13) meets is a point of
/// the stance polynomial continued past T_s, and the CoM only falls from the moment the foot leaves the floor.
void require_rising_takeoff(const Vector5d& p, double T, int stance) {
  const double vz_to = polynomial_state<5>(p, T)(1);
  if (!(vz_to > 0.0))
    throw PlanningError(std::nullopt, stance_name(stance),
                        "expected a rising takeoff (ż_TO > 0), got ż_TO = " + num(vz_to) + " m/s",
                        "ż_TO > 0, so that the flight's apex (4.4) lies after the takeoff; raise the apex target "
                        "(running.apex_height) or the next stone");
}

}  // namespace

VerticalStance vertical_stance(double z_td, double vz_td, double az_td, double T, double z_apex, double g, int stance) {
  if (!(std::isfinite(T) && T > 0.0))
    throw std::invalid_argument(stance_name(stance) + ": expected a positive finite stance duration T_s, got " + num(T));
  require_finite(stance, "touchdown height", z_td);
  require_finite(stance, "touchdown vertical velocity", vz_td);
  require_finite(stance, "touchdown vertical acceleration", az_td);
  require_finite(stance, "apex target", z_apex);
  // (4.9)/Table 5.2: b_z = [z_TD ż_TD z̈_TD −g]ᵀ = B_z p_z with rows t_zᵀ(0), t_żᵀ(0), t_z̈ᵀ(0), t_z̈ᵀ(T).
  Eigen::Matrix<double, 4, 5> B;
  B << time_row<5>(0.0, 0), time_row<5>(0.0, 1), time_row<5>(0.0, 2), time_row<5>(T, 2);
  const Eigen::Vector4d b(z_td, vz_td, az_td, -g);
  VerticalStance out;
  // (4.12): minimum-norm particular solution p_z,0 = B_zᵀ (B_z B_zᵀ)⁻¹ b_z
  //   = [z_TD, ż_TD, z̈_TD/2, −(z̈_TD + g)/(6T(1 + 4T²)), −(z̈_TD + g)/(3(1 + 4T²))]ᵀ (sympy, docs/math.md).
  out.particular = B.transpose() * (B * B.transpose()).ldlt().solve(b);
  // (4.13): r_z = [−B_square⁻¹ b_final; 1] (= [0 0 0 −2T 1]ᵀ: z̈_r = 12t(t − T) vanishes at both ends).
  out.nullspace.head<4>() = -B.leftCols<4>().partialPivLu().solve(B.col(4));
  out.nullspace(4) = 1.0;
  // (5.13): the apex condition z_TO + ż_TO²/(2g) = z_apex,des (4.11) is quadratic in p̃; with the minimum-norm
  // p_z,0 its valid root is
  //   p̃ = [6(1+4T²)ż_TD + (3T+16T³)z̈_TD + 4T³g − 3g(1+4T²)Γ] / (12(4T⁵+T³)),
  //   Γ = √((24 z_apex − 24 z_TD − 12T ż_TD − 2T² z̈_TD + T² g)/(3g)).
  // (The (1+4T²) factors come from the minimum-norm particular solution, hence the non-homogeneous units.)
  // For z̈_TD = −g it is (4.15): p̃ = (2ż_TD − gT − gΓ)/(4T³) with gΓ = √(g(gT² − 4ż_TD T + 8(z_apex − z_TD))).
  // The other root (+Γ) is, on level ground, the force-free ballistic continuation.
  const double radicand = (24.0 * z_apex - 24.0 * z_td - 12.0 * T * vz_td - 2.0 * T * T * az_td + T * T * g) / (3.0 * g);
  if (!(radicand >= 0.0)) {
    const double lowest = z_td + (12.0 * T * vz_td + 2.0 * T * T * az_td - T * T * g) / 24.0;  // radicand = 0
    throw PlanningError(std::nullopt, stance_name(stance),
                        "expected an apex target of at least " + num(lowest) + " m, got " + num(z_apex) + " m",
                        "the lowest apex reachable from touchdown at " + num(z_td) + " m with " + num(vz_td) +
                            " m/s in " + num(T) + " s, " + num(lowest) + " m");
  }
  const double gamma = std::sqrt(radicand);
  const double c = 1.0 + 4.0 * T * T, T3 = T * T * T;
  // mutant apex_other_root: the other root of (5.13)/(4.15), +Γ (a sign slip in the quadratic formula).
  const double root = mutation::active(mutation::Mutant::apex_other_root) ? -gamma : gamma;
  out.multiplier = (6.0 * c * vz_td + (3.0 * T + 16.0 * T3) * az_td + 4.0 * T3 * g - 3.0 * g * c * root) /
                   (12.0 * (4.0 * T3 * T * T + T3));
  out.coefficients = out.particular + out.nullspace * out.multiplier;  // (4.12)
  require_pushing(out.coefficients, T, g, stance);
  require_rising_takeoff(out.coefficients, T, stance);
  return out;
}

Eigen::Matrix<double, 5, 5> run_to_walk_rows(double T, double b) {
  Eigen::Matrix<double, 5, 5> B;
  B << time_row<5>(0.0, 0), time_row<5>(0.0, 1), time_row<5>(0.0, 2),
      time_row<5>(T, 0) - b * b * time_row<5>(T, 2),  // (5.6): VRP v_z = z − b²z̈
      time_row<5>(T, 0) + b * time_row<5>(T, 1);      // (5.3): DCM ξ_z = z + bż
  return B;
}

VerticalStance vertical_stance_to_walk(double z_td, double vz_td, double T, double vrp_z, double dcm_z, double b,
                                       double g, int stance) {
  if (!(std::isfinite(T) && T > 0.0))
    throw std::invalid_argument(stance_name(stance) + ": expected a positive finite stance duration T_s, got " + num(T));
  require_finite(stance, "touchdown height", z_td);
  require_finite(stance, "touchdown vertical velocity", vz_td);
  Vector5d rhs;
  rhs << z_td, vz_td, -g, vrp_z, dcm_z;  // b_z,N of Table 5.2
  VerticalStance out;
  out.coefficients = run_to_walk_rows(T, b).partialPivLu().solve(rhs);  // (5.14)
  out.particular = out.coefficients;
  out.nullspace.setZero();
  out.multiplier = 0.0;
  require_pushing(out.coefficients, T, g, stance);
  return out;
}

double focus_intersection(const Vector6d& horizontal, const Vector5d& vertical, double focus_z, double g, double t) {
  const Eigen::Vector3d x = polynomial_state<6>(horizontal, t);
  return x(0) - focus_ratio(vertical, focus_z, g, t) * x(2);
}

HorizontalStanceMap horizontal_stance_map(const Vector5d& vertical, double T, double T_f, double focus_z, double g,
                                          const StanceMapOptions& options) {
  if (!(std::isfinite(T) && T > 0.0 && std::isfinite(T_f) && T_f >= 0.0 && vertical.allFinite() &&
        std::isfinite(focus_z) && std::isfinite(g) && g > 0.0))
    throw std::invalid_argument("horizontal_stance_map: expected finite coefficients and focus height, T_s > 0, T_f ≥ 0 "
                                "and g > 0, got T_s = " + num(T) + " s, T_f = " + num(T_f) + " s, g = " + num(g));
  const int order = options.quadrature_order;
  if (order < 6 || order > 200)
    throw std::invalid_argument("horizontal_stance_map: expected 6 to 200 quadrature nodes, got " +
                                std::to_string(order));
  // (4.17): rows t_χᵀ(0), t_χ̇ᵀ(T), t_χ̈ᵀ(0), t_χ̈ᵀ(T), t_χᵀ(T) + T_f t_χ̇ᵀ(T) (the last is (4.18); with T_f = 0 it
  // is l_N of (5.16)).
  Eigen::Matrix<double, 5, 6> B;
  B << time_row<6>(0.0, 0), time_row<6>(T, 1), time_row<6>(0.0, 2), time_row<6>(T, 2),
      next_touchdown_row(T, T_f);
  // In the monomial basis with T ≈ 0.1 s the columns of B differ by T⁵ ≈ 1e-5, so work with the balanced
  // system B̃ = R B D⁻¹, D = diag(T^k), R = diag(1, T, T², T², 1) (entries O(1)). Any right inverse of B gives
  // the same focused P: the columns of two right inverses differ by multiples of r, and Ω r = 0 removes them
  // (4.23). The cheapest is the square one, B⁺ = D⁻¹ [B̃_sq⁻¹; 0] R (the particular solutions with p₅ = 0),
  // from the LU of B̃_sq that also gives the nullspace (4.20): r = D⁻¹ [−B̃_sq⁻¹ b̃₆; 1].
  Eigen::Matrix<double, 6, 1> d;
  d(0) = 1.0;
  for (int k = 1; k < 6; ++k) d(k) = d(k - 1) * T;
  const Eigen::Matrix<double, 5, 1> rs(1.0, T, T * T, T * T, 1.0);
  const Eigen::Matrix<double, 5, 6> Bs = rs.asDiagonal() * B * d.cwiseInverse().asDiagonal();
  const Eigen::PartialPivLU<Eigen::Matrix<double, 5, 5>> lu(Bs.leftCols<5>());
  Eigen::Matrix<double, 6, 5> Bs_inv = Eigen::Matrix<double, 6, 5>::Zero();
  Bs_inv.topRows<5>() = lu.inverse();
  const Eigen::Matrix<double, 6, 5> B_pinv = d.cwiseInverse().asDiagonal() * Bs_inv * rs.asDiagonal();
  HorizontalStanceMap m;
  Eigen::Matrix<double, 6, 1> rq;
  rq.head<5>() = -lu.solve(Bs.col(5));
  rq(5) = 1.0;
  m.nullspace = d.cwiseInverse().asDiagonal() * rq;
  m.nullspace /= m.nullspace(5);
  // W = [μ ν π r α_TD α_TO]; an acceleration column is zero unless that end acceleration is a variable (5.24).
  m.basis.setZero();
  m.basis.col(0) = B_pinv.col(0);
  m.basis.col(1) = B_pinv.col(1);
  m.basis.col(2) = B_pinv.col(4);
  m.basis.col(3) = m.nullspace;
  if (options.free_touchdown_acceleration) m.basis.col(4) = B_pinv.col(2);
  if (options.free_takeoff_acceleration) m.basis.col(5) = B_pinv.col(3);
  // (4.21): M = 1/T ∫ (l − l̄)(l − l̄)ᵀ dt with χ_int(t) = l(t)ᵀP, l = t_χ − κ t_χ̈.
  // On the full coefficient space M diverges: after a flight z̈ + g vanishes at touchdown, before one at takeoff,
  // so κ ~ 1/t there. Every admissible P lies in span W, whose members have χ̈ = 0 at each such end (B W has zero
  // rows 3/4 there), which cancels the pole: the integrand is bounded. With both ends ballistic it is a polynomial
  // of degree ≤ 10 (exact with ≥ 6 Gauss–Legendre nodes, which avoid the 0/0 ends); at a walking end z̈ + g ≠ 0
  // and it is a smooth rational function with a pole near the stance (transition_quadrature_order() nodes).
  GaussLegendre scratch;  // used only beyond the cached rules (more than 32 nodes)
  // mutant gauss_too_few_nodes: a 3-node rule (exact to degree 5 only), as if the order were mistyped.
  const int nodes = mutation::active(mutation::Mutant::gauss_too_few_nodes) ? 3 : order;
  const quadrature::MappedRule q(quadrature::reference_rule(nodes, scratch), 0.0, T);  // = gauss_legendre(nodes, 0, T)
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 200> L(6, nodes);  // on the stack: gauss_legendre allows n ≤ 200
  for (int k = 0; k < nodes; ++k) {
    const double t = q.node(k);
    const double kappa = focus_ratio(vertical, focus_z, g, t);
    L.col(k) = m.basis.transpose() * (time_row<6>(t, 0) - kappa * time_row<6>(t, 2)).transpose();
  }
  m.mean.setZero();
  for (int k = 0; k < nodes; ++k) m.mean += q.weight(k) / T * L.col(k);
  m.variation.setZero();
  for (int k = 0; k < nodes; ++k) {
    const Vector6d dl = L.col(k) - m.mean;
    m.variation.noalias() += q.weight(k) / T * dl * dl.transpose();  // no aliasing: the outer product has no 6×6 temporary
  }
  m.variation = 0.5 * (m.variation + m.variation.transpose()).eval();
  const double rMr = m.variation(3, 3);
  // rᵀMr > 0 unless the leg force never varies its direction (a degenerate stance, e.g. from overflowing inputs).
  if (!(rMr > 0.0))
    throw PlanningError(std::nullopt, "stance", "expected the nullspace direction to move the focus intersection, got rᵀMr = " + num(rMr),
                        "a non-degenerate stance (4.22)");
  // (4.22)/(4.23): Ω = I − r rᵀM/(rᵀMr); in W coordinates Ω e_j = e_j − e_r M_rj/M_rr.
  auto omega = [&](int j) {
    Vector6d e = Vector6d::Unit(j);
    e(3) -= m.variation(3, j) / rMr;
    return e;
  };
  // (4.24)/(5.24): choose χ_TD,i+1 (the π coordinate) so that the mean intersection l̄ᵀP equals the foot:
  // e⊕ = Ωπ/(l̄ᵀΩπ); every other variable c maps by Q e_c = (I − e⊕ l̄ᵀ) Ω e_c (5.24)/(5.25).
  const Vector6d w_pi = omega(2);
  const double mean_pi = m.mean.dot(w_pi);
  if (!(std::abs(mean_pi) > 1e-12))
    throw PlanningError(std::nullopt, "stance",
                        "expected the next touchdown to move the mean focus intersection, got a factor " + num(mean_pi),
                        "|l̄ᵀΩπ| > 1e-12 (4.24)");
  const Vector6d e_foot = w_pi / mean_pi;
  auto column = [&](int j) -> Vector6d {
    const Vector6d w = omega(j);
    return m.basis * (w - e_foot * m.mean.dot(w));
  };
  m.e_foot = m.basis * e_foot;
  m.a_p = column(0);
  m.a_v = column(1);
  m.a_atd = options.free_touchdown_acceleration ? column(4) : Vector6d::Zero();
  m.a_ato = options.free_takeoff_acceleration ? column(5) : Vector6d::Zero();
  return m;
}

}  // namespace walkrun
