// GiNaC re-derivations of the horizontal stance (thesis ch. 4.3 / 5.2): the rows of (4.17), the null space and
// right inverse (4.20), and the focused map of middle (4.21)–(4.24) and transition stances (5.21)–(5.25),
// Table 5.4. The error measures are defined at the top of symbolic.cpp.
#include "symbolic_internal.h"

#include <array>
#include <limits>
#include <stdexcept>

namespace walkrun::symbolic_internal {

namespace {

// ---------------------------------------------------------------- ch. 4.3 / 5.2: horizontal stance

/// The five rows of (4.17) on a quintic with unknown coefficients, its null space and square right inverse.
struct HorizontalRows {
  symbol T{"T"}, Tf{"Tf"};
  matrix B{5, 6};
  std::vector<ex> nullspace;                 ///< r_χ with r_χ,6 = 1 (4.20)
  std::vector<std::vector<ex>> right_inverse;  ///< column j: B P = e_j with P₆ = 0

  HorizontalRows() {
    const symbol t("t");
    const std::vector<symbol> P = symbols("P", 6);
    const ex chi = polynomial(P, t);
    // χ(0) = χ_TD, χ̇(T) = χ̇_TO, χ̈(0) = 0, χ̈(T) = 0, χ(T) + T_f χ̇(T) = χ_TD,i+1 (4.17), (4.18).
    const ex chi_T = chi.subs(t == T), dchi_T = chi.diff(t).subs(t == T);
    B = jacobian({chi.subs(t == 0), dchi_T, chi.diff(t, 2).subs(t == 0), chi.diff(t, 2).subs(t == T),
                  chi_T + Tf * dchi_T},
                 P);
    const std::vector<symbol> u = symbols("u", 5);
    auto solve_with_last = [&](const ex& last, int unit) {
      lst eq;
      for (unsigned i = 0; i < 5; ++i) {
        ex row = B(i, 5) * last;
        for (unsigned k = 0; k < 5; ++k) row += B(i, k) * u[k];
        eq.append(row == (static_cast<int>(i) == unit ? 1 : 0));
      }
      const exmap sol = solve(eq, lst{u[0], u[1], u[2], u[3], u[4]});
      std::vector<ex> v;
      for (const symbol& uk : u) v.push_back(uk.subs(sol).normal());
      v.push_back(last);
      return v;
    };
    nullspace = solve_with_last(1, -1);
    for (int j = 0; j < 5; ++j) right_inverse.push_back(solve_with_last(0, j));
  }
};

/// d rounded to `bits` significant bits (so that short products of such numbers are exact in double).
double dyadic(double d, int bits) {
  int e = 0;
  (void)std::frexp(d, &e);
  return std::ldexp(std::round(std::ldexp(d, bits - e)), e - bits);
}

/// The kinds of stance of Table 5.4.
enum class StanceKind { middle, walk_to_run, run_to_walk };

/// One stance of a horizontal sample: durations, focus plane, gravity and a pushing vertical quartic.
struct StanceSample {
  double T, Tf, zf, g;
  Vector5d vertical;
};

/// A pushing vertical quartic for a horizontal sample: after a flight z̈(0) = −g, before one z̈(T) = −g, at a
/// walking end free. With `exact_ends` (middle stances), T and p₄ are rounded so that p₃ = −2Tp₄ is exact in
/// double (the exact reference then sees z̈ + g = 12p₄t(t − T) vanish exactly at both ends, as
/// derive_focus() requires).
StanceSample draw_stance(Sampler& s, StanceKind kind, bool exact_ends) {
  StanceSample st{};
  st.T = s.in(0.05, 0.4);
  if (exact_ends) st.T = dyadic(st.T, 16);
  st.Tf = kind == StanceKind::run_to_walk ? 0.0 : s.in(0.02, 0.4);
  st.g = s.in(9.7, 9.9);
  st.zf = -s.in(0.0, 0.3);  // floor 0, focus depth 0–0.3 m
  const double z = s.in(0.75, 1.05), vz = s.in(-1.0, 0.3), T = st.T, g = st.g;
  const double peak = s.in(5.0, 30.0);  // z̈ + g at mid-stance (m/s²)
  double p2 = -g / 2, p3 = 0.0, p4 = 0.0;
  switch (kind) {
    case StanceKind::middle: {
      p4 = -peak / (3.0 * T * T);  // z̈ + g = 12p₄t(t − T)
      if (exact_ends) p4 = dyadic(p4, 24);
      p3 = -2.0 * T * p4;  // exact: ≤ 16 + 24 significant bits
      break;
    }
    case StanceKind::walk_to_run: {
      // z̈ + g = (T − t)(k₀ + k₁t), k₀ = (z̈_TD + g)/T ≥ 0, k₀ + k₁T ≥ 0.
      const double k0 = s.in(0.0, 2.0) * peak / T, k1 = (s.in(0.0, 2.0) * peak / T - k0) / T;
      p2 = (k0 * T - g) / 2.0;
      p3 = (k1 * T - k0) / 6.0;
      p4 = -k1 / 12.0;
      break;
    }
    case StanceKind::run_to_walk: {
      // z̈ + g = t(k₀ + k₁t).
      const double k0 = s.in(0.0, 2.0) * peak / T, k1 = (s.in(0.0, 2.0) * peak / T - k0) / T;
      p3 = k0 / 6.0;
      p4 = k1 / 12.0;
      break;
    }
  }
  st.vertical << z, vz, p2, p3, p4;
  return st;
}

}  // namespace

SymbolicCheck check_horizontal_rows(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("horizontal_stance_rows", "(4.17)-(4.20), (4.24), Table 5.4");
  const HorizontalRows h;
  for (int i = 0; i < samples; ++i) {
    const StanceKind kind = static_cast<StanceKind>(i % 3);
    const StanceSample st = draw_stance(s, kind, false);
    StanceMapOptions options;
    options.free_touchdown_acceleration = kind == StanceKind::walk_to_run;
    options.free_takeoff_acceleration = kind == StanceKind::run_to_walk;
    if (kind != StanceKind::middle) options.quadrature_order = 32;  // as the planner (docs/math.md)
    const HorizontalStanceMap m = tg.horizontal_stance_map(st.vertical, st.T, st.Tf, st.zf, st.g, options);
    const exmap at = {{h.T, exact(st.T)}, {h.Tf, exact(st.Tf)}};
    const std::string where = std::string(kind == StanceKind::middle        ? " (middle stance)"
                                          : kind == StanceKind::walk_to_run ? " (walk-to-run stance)"
                                                                            : " (run-to-walk stance)") +
                              " at T=" + num(st.T) + ", Tf=" + num(st.Tf);
    auto eval = [&](const std::vector<ex>& v) {
      std::vector<double> out;
      for (const ex& e : v) out.push_back(value(e, at));
      return out;
    };
    // (4.20) and W = [μ ν π r α_TD α_TO] (columns 1, 2, 5 of the square right inverse, r, columns 3, 4 where
    // that acceleration is free, else zero).
    const std::vector<double> rn = eval(h.nullspace);
    r.record(coefficient_error(m.nullspace, rn, st.T), "nullspace r_chi" + where);
    const std::array<int, 6> source = {0, 1, 4, -1, options.free_touchdown_acceleration ? 2 : -2,
                                       options.free_takeoff_acceleration ? 3 : -2};
    for (int c = 0; c < 6; ++c) {
      const std::vector<double> ref =
          source[c] == -1 ? rn : source[c] == -2 ? std::vector<double>(6, 0.0) : eval(h.right_inverse[source[c]]);
      r.record(coefficient_error(m.basis.col(c), ref, st.T), "basis column " + std::to_string(c + 1) + where);
    }
    // Boundary rows 1–4 of (4.17) applied to each map column: a_p ↦ e₁, a_v ↦ e₂, e⊕ ↦ 0, a_atd ↦ e₃,
    // a_ato ↦ e₄ (the fifth row, the next touchdown, is what the focusing chooses).
    std::vector<std::vector<double>> Bn(5, std::vector<double>(6));
    for (unsigned i2 = 0; i2 < 5; ++i2)
      for (unsigned k = 0; k < 6; ++k) Bn[i2][k] = value(h.B(i2, k), at);
    struct Column {
      const char* name;
      const Vector6d* c;
      int unit;
    };
    std::vector<Column> columns = {{"a_p", &m.a_p, 0}, {"a_v", &m.a_v, 1}, {"e_foot", &m.e_foot, -1}};
    if (options.free_touchdown_acceleration) columns.push_back({"a_atd", &m.a_atd, 2});
    if (options.free_takeoff_acceleration) columns.push_back({"a_ato", &m.a_ato, 3});
    for (const Column& col : columns) {
      double cscale = 0.0, tk = 1.0;
      for (int k = 0; k < 6; ++k, tk *= st.T) cscale = std::max(cscale, std::abs((*col.c)(k)) * tk);
      for (int i2 = 0; i2 < 4; ++i2) {
        double res = -(i2 == col.unit ? 1.0 : 0.0), scale = 0.0;
        tk = 1.0;
        for (int k = 0; k < 6; ++k, tk *= st.T) {
          res += Bn[i2][k] * (*col.c)(k);
          scale += std::abs(Bn[i2][k]) * cscale / tk;
        }
        r.record(scale > 0.0 ? std::abs(res) / scale : (res == 0.0 ? 0.0 : std::numeric_limits<double>::infinity()),
                 "row " + std::to_string(i2 + 1) + " of B_chi on " + col.name + where);
      }
    }
    if (!options.free_touchdown_acceleration)
      r.record(m.a_atd.isZero(0.0) ? 0.0 : std::numeric_limits<double>::infinity(), "a_atd not zero" + where);
    if (!options.free_takeoff_acceleration)
      r.record(m.a_ato.isZero(0.0) ? 0.0 : std::numeric_limits<double>::infinity(), "a_ato not zero" + where);
    r.sample();
  }
  return r.result();
}

namespace {

/// The focused map of one stance (4.21)–(4.24)/(5.24), derived from: the conditions (4.17)/Table 5.4 with the
/// next touchdown χ_TD,i+1 unknown (and the free end acceleration of a transition stance a variable), the
/// intersection χ_int = χ − κχ̈ of the leg-force line with the focus plane (κ = (z − z_f)/(z̈ + g)), its variance
/// over the stance stationary along the remaining free coefficient (the null-space direction), and its mean
/// equal to the foot.
///
/// At a ballistic end z̈ + g and χ̈ of every admissible P vanish, so that factor cancels from κχ̈ exactly (the
/// sample is built so that it vanishes exactly in rationals). A middle stance is then a polynomial problem,
/// solved in exact rational arithmetic. A transition stance keeps one linear factor α + βt of z̈ + g (its other
/// root lies outside the stance): χ_int = A(t) + R/(α + βt) with a polynomial A, and the integrals need only
/// L₁ = ∫dt/(α + βt) = ln((α + βT)/α)/β and L₂ = ∫dt/(α + βt)² = T/(α(α + βT)); L₁, evaluated to kDigits
/// digits, is the only inexact number.
struct FocusReference {
  std::vector<double> a_p, a_v, e_foot, a_acc;  ///< a_acc: a_atd or a_ato of a transition stance
};

FocusReference derive_focus(const StanceSample& st, StanceKind kind) {
  const symbol t("t"), td("chi_td"), vto("chi_dot_to"), next("chi_td_next"), p6("p6"), foot("chi_foot"),
      acc("chi_ddot_free"), L("L1");
  const numeric T = exact(st.T), Tf = exact(st.Tf), zf = exact(st.zf), g = exact(st.g);
  const std::vector<symbol> P = symbols("P", 5);
  const ex chi = polynomial(P, t) + p6 * gi::pow(t, 5);
  const ex chi_T = chi.subs(t == T), dchi_T = chi.diff(t).subs(t == T);
  const ex acc_td = kind == StanceKind::walk_to_run ? ex(acc) : ex(0);  // (5.21): free χ̈_TD,1
  const ex acc_to = kind == StanceKind::run_to_walk ? ex(acc) : ex(0);  // (5.22): free χ̈_TO,N
  const lst eq = {chi.subs(t == 0) == td, dchi_T == vto, chi.diff(t, 2).subs(t == 0) == acc_td,
                  chi.diff(t, 2).subs(t == T) == acc_to, chi_T + Tf * dchi_T == next};
  const ex chi_adm = chi.subs(solve(eq, lst{P[0], P[1], P[2], P[3], P[4]})).expand();
  ex z = 0;
  for (int k = 0; k < 5; ++k) z += exact(st.vertical(k)) * gi::pow(t, k);
  ex numerator = ((z - zf) * chi_adm.diff(t, 2)).expand(), den = (z.diff(t, 2) + g).expand();
  auto cancel = [&](const ex& root) {
    const ex factor = t - root;
    if (!gi::rem(den, factor, t).is_zero() || !gi::rem(numerator, factor, t).is_zero())
      throw std::logic_error("symbolic: the leg-force pole at a ballistic end does not cancel");
    numerator = gi::quo(numerator, factor, t);
    den = gi::quo(den, factor, t);
  };
  if (kind != StanceKind::walk_to_run) cancel(0);  // touchdown after a flight
  if (kind != StanceKind::run_to_walk) cancel(T);  // takeoff into a flight
  ex A, R = 0, L1 = 0, L2 = 0, L1_value = 0;
  if (den.degree(t) == 0) {
    A = (chi_adm - numerator / den).expand();
  } else {
    if (den.degree(t) != 1) throw std::logic_error("symbolic: expected one remaining linear factor of z'' + g");
    const ex alpha = den.coeff(t, 0), beta = den.coeff(t, 1);
    A = (chi_adm - gi::quo(numerator, den, t)).expand();
    R = -gi::rem(numerator, den, t);
    L1 = L;
    L1_value = (gi::log((alpha + beta * T) / alpha) / beta).evalf();  // kDigits digits
    L2 = T / (alpha * (alpha + beta * T));
  }
  auto integral = [&](const ex& p) {  // ∫₀ᵀ p dt of a polynomial in t
    const ex e = p.expand();
    ex sum = 0;
    for (int k = e.ldegree(t); k <= e.degree(t); ++k) sum += e.coeff(t, k) * T.power(k + 1) / (k + 1);
    return sum.expand();
  };
  auto integral_over_den = [&](const ex& p) {  // ∫₀ᵀ p/(α + βt) dt
    if (R.is_zero()) return ex(0);
    const ex e = p.expand();
    return (integral(gi::quo(e, den, t)) + gi::rem(e, den, t) * L1).expand();
  };
  const ex mean = ((integral(A) + R * L1) / T).expand();
  // d/dp₆ of (1/T)∫(χ_int − mean)²: ∫(χ_int − mean)(∂χ_int/∂p₆ − ∂mean/∂p₆) = 0, with χ_int − mean = D + R/(α + βt).
  const ex D = A - mean, dD = D.diff(p6), dR = R.diff(p6);
  const ex stationary = integral(D * dD) + integral_over_den(D * dR + dD * R) + R * dR * L2;
  // L₁ enters as a number only now (the polynomial divisions above need rational coefficients).
  const exmap sol = solve(lst{stationary.subs(L == L1_value) == 0, mean.subs(L == L1_value) == foot}, lst{p6, next});
  const ex P_focused = chi_adm.subs(sol).expand();
  const exmap at;
  FocusReference out;
  for (int k = 0; k < 6; ++k) {
    const ex c = P_focused.coeff(t, k);
    out.a_p.push_back(value(c.diff(td), at));
    out.a_v.push_back(value(c.diff(vto), at));
    out.e_foot.push_back(value(c.diff(foot), at));
    out.a_acc.push_back(value(c.diff(acc), at));
  }
  return out;
}

/// A transition stance for the focus check: one ballistic end (z̈ + g = 0 there, exactly in rationals) and a
/// walking end with a pushing force; the other root t* of z̈ + g lies outside the stance, d ≥ 0.15 T from it
/// (the planner's walk-to-run test stance has 0.17 T). Returns false if the rounding left the ballistic end
/// inexact (the caller draws again).
///
/// Why d ≥ 0.15 T: t* is a pole of the integrand of M, so the library's n-node Gauss–Legendre rule has the error
/// ~C ρ^{−2n} with ρ = x₀ + √(x₀² − 1), x₀ = 1 + 2d/T (Bernstein ellipse through the pole). At d = 0.15 T,
/// ρ = 2.13, and the measured errors of 8 and 16 nodes (3e-4, 4e-9 at 300 samples) give C ≈ 140, so the
/// planner's 32 nodes are off by ~1e-19 — the comparison sees rounding only (measured: 24 to 128 nodes all give
/// 4e-13 to 1e-12, growing slowly with the node count). The 32-node error reaches 1e-13 at d ≈ 0.08 T; closer
/// poles are outside what this check can hold to 1e-12 without the exact L₁ form of derive_focus().
bool draw_transition(Sampler& s, StanceKind kind, StanceSample& st) {
  st.T = dyadic(s.in(0.05, 0.4), 10);
  st.g = dyadic(s.in(9.7, 9.9), 12);
  st.Tf = kind == StanceKind::run_to_walk ? 0.0 : s.in(0.02, 0.4);
  st.zf = -s.in(0.0, 0.3);
  const double T = st.T, g = st.g, z = s.in(0.75, 1.05), vz = s.in(-1.0, 0.3);
  const double d = s.in(0.15, 2.0) * T;
  const bool before = s.in(0.0, 1.0) < 0.5;
  const double root = before ? -d : T + d;  // t*
  const double end = kind == StanceKind::walk_to_run ? T : 0.0;  // the ballistic end
  // z̈ + g = c (t − end)(t − t*), scaled to `peak` at mid-stance; its sign makes it positive inside.
  const double peak = s.in(5.0, 30.0), mid = (T / 2 - end) * (T / 2 - root);
  const double c = peak / mid;
  const double p4 = dyadic(c / 12.0, 12), p3 = dyadic(-c * (end + root) / 6.0, 12);
  const double p2 = kind == StanceKind::walk_to_run ? -(g + 6.0 * p3 * T + 12.0 * p4 * T * T) / 2.0 : -g / 2.0;
  st.vertical << z, vz, p2, p3, p4;
  const numeric Tn = exact(T), at_end = kind == StanceKind::walk_to_run ? Tn : numeric(0);
  const numeric force = 2 * exact(p2) + exact(g) + 6 * exact(p3) * at_end + 12 * exact(p4) * at_end * at_end;
  if (!force.is_zero()) return false;
  std::vector<double> p = {z, vz, p2, p3, p4};
  return min_force_per_mass(p, T, g) >= 0.0;
}

/// Compares one horizontal_stance_map() with derive_focus().
void compare_focus(Recorder& r, const SymbolicTargets& tg, const StanceSample& st, StanceKind kind) {
  const FocusReference ref = derive_focus(st, kind);
  StanceMapOptions options;
  options.free_touchdown_acceleration = kind == StanceKind::walk_to_run;
  options.free_takeoff_acceleration = kind == StanceKind::run_to_walk;
  if (kind != StanceKind::middle) options.quadrature_order = 32;  // as the planner
  const HorizontalStanceMap m = tg.horizontal_stance_map(st.vertical, st.T, st.Tf, st.zf, st.g, options);
  const std::string where = std::string(kind == StanceKind::middle        ? " (middle stance)"
                                        : kind == StanceKind::walk_to_run ? " (walk-to-run stance)"
                                                                          : " (run-to-walk stance)") +
                            " at T=" + num(st.T) + ", Tf=" + num(st.Tf) + ", z_f=" + num(st.zf) + ", g=" + num(st.g) +
                            ", p_z=[" + num(st.vertical(0)) + ", " + num(st.vertical(1)) + ", " +
                            num(st.vertical(2)) + ", " + num(st.vertical(3)) + ", " + num(st.vertical(4)) + "]";
  r.record(coefficient_error(m.a_p, ref.a_p, st.T), "a_p" + where);
  r.record(coefficient_error(m.a_v, ref.a_v, st.T), "a_v" + where);
  r.record(coefficient_error(m.e_foot, ref.e_foot, st.T), "e_foot" + where);
  if (kind == StanceKind::walk_to_run) r.record(coefficient_error(m.a_atd, ref.a_acc, st.T), "a_atd" + where);
  if (kind == StanceKind::run_to_walk) r.record(coefficient_error(m.a_ato, ref.a_acc, st.T), "a_ato" + where);
  r.sample();
}

}  // namespace

SymbolicCheck check_horizontal_focus(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("horizontal_stance_focus", "(4.17), (4.21)-(4.24)");
  for (int i = 0; i < samples; ++i) compare_focus(r, tg, draw_stance(s, StanceKind::middle, true), StanceKind::middle);
  return r.result();
}

SymbolicCheck check_horizontal_focus_transition(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("horizontal_stance_focus_transition", "(5.21), (5.22), (5.24), (5.25), Table 5.4");
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const StanceKind kind = r.result().samples % 2 == 0 ? StanceKind::walk_to_run : StanceKind::run_to_walk;
    StanceSample st{};
    if (!draw_transition(s, kind, st)) {
      r.skip();
      continue;
    }
    compare_focus(r, tg, st, kind);
  }
  return r.result();
}

}  // namespace walkrun::symbolic_internal
