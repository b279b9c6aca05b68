// GiNaC re-derivations of the planner's closed forms (issue 5).
//
// Every derivation below starts from the thesis' boundary conditions or ODE and never from the library's
// formula: the walking weights from the ODEs (3.11)/(3.17) with an ansatz (polynomial particular part +
// homogeneous exponentials) whose coefficients GiNaC solves for; the stance splines from the rows of (4.9),
// (4.17), Table 5.2 written as conditions on a polynomial with unknown coefficients; the focusing map from the
// variance of the leg-force intersection (4.21) minimised over the null space with the mean pinned to the foot;
// the swing polynomials from the conditions of Table 6.1. Each expression is derived once per run (the focus map
// once per sample, in exact rational arithmetic) and evaluated at the sampled parameters: the doubles are turned
// into exact rationals, so the reference is the exact value of the derived expression at exactly the library's
// inputs, rounded once (exponentials and square roots at kDigits decimal digits).
//
// Error measures (all ≤ 1e-12 is the requirement):
//  - dimensionless weights α, β, γ, δ, σ, ρ (O(1)): |a − r| / max(1, |r|);
//  - the scalar multiplier p̃ (4.15)/(5.13), the smaller root (−a₁ − √D)/(2a₂) of the apex quadratic:
//    |a − r| / max(|r|, (|a₁| + √D)/(2a₂)). This is |a − r|/|r| except when the two terms nearly cancel
//    (p̃ ≈ 0: the target is the apex p_z,0 reaches by itself), where any evaluation of the root formula — the
//    library's (4.15)/(5.13) included — loses relative, not absolute, accuracy (the coefficient vector p_z
//    judges p̃ on the polynomial's scale as well);
//  - a position (the lowest reachable apex): |a − r| / max(1 m, |r|);
//  - a coefficient vector p of a polynomial on [0, T] (stance splines, null spaces, map columns, swings):
//    max_k |a_k − r_k| T^k / max_j |r_j| T^j, i.e. the error of each monomial's contribution on [0, T] relative to
//    the largest contribution. It is invariant under a change of time unit and a common scaling of p, and it
//    judges coefficients that vanish exactly (p₁ = p₂ = 0 of a swing, the zeros of r_z) on the scale of the
//    polynomial instead of an arbitrary "1 m/s^k";
//  - a boundary row B_i applied to a map column c (4.17): |B_i c − target| / Σ_k |B_ik| s_k with s_k =
//    max_j |c_j| T^j / T^k, the same scale;
//  - a matrix row (run_to_walk_rows): as a coefficient vector with T^k replaced by T^−k (rows act on p).
#include "walkrun/verify/symbolic.h"

#include <ginac/ginac.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace walkrun {

namespace {

namespace gi = GiNaC;
using gi::ex;
using gi::exmap;
using gi::lst;
using gi::matrix;
using gi::numeric;
using gi::symbol;

/// Decimal digits of the reference evaluation (exponentials, square roots); 40 leaves > 20 digits after any
/// cancellation in the derived expressions at the sampled parameters.
constexpr long kDigits = 40;

/// Sets GiNaC::Digits for the lifetime of the object (GiNaC's precision is global state).
class DigitsGuard {
 public:
  explicit DigitsGuard(long digits) : saved_(GiNaC::Digits) { GiNaC::Digits = digits; }
  ~DigitsGuard() { GiNaC::Digits = saved_; }
  DigitsGuard(const DigitsGuard&) = delete;
  DigitsGuard& operator=(const DigitsGuard&) = delete;

 private:
  long saved_;
};

/// The exact rational value of a finite double.
numeric exact(double x) {
  if (!std::isfinite(x)) throw std::logic_error("symbolic: expected a finite sample, got " + std::to_string(x));
  if (x == 0.0) return 0;
  int e = 0;
  const double m = std::frexp(x, &e);  // x = m 2^e, 0.5 ≤ |m| < 1: m 2^53 is an integer
  return numeric(static_cast<long long>(std::ldexp(m, 53))) * numeric(2).power(e - 53);
}

/// e evaluated at the substitution `at` (exact rationals and exp/sqrt of them), rounded once to a double.
double value(const ex& e, const exmap& at) {
  const ex v = e.subs(at).evalf();
  if (!gi::is_a<numeric>(v) || !gi::ex_to<numeric>(v).is_real()) {
    std::ostringstream os;
    os << "symbolic: expected a real number after substitution, got " << v;
    throw std::logic_error(os.str());
  }
  return gi::ex_to<numeric>(v).to_double();
}

/// The solution of a linear system that must determine every unknown.
exmap solve(const lst& equations, const lst& unknowns) {
  const ex sol = gi::lsolve(equations, unknowns);
  exmap m;
  for (const ex& r : gi::ex_to<lst>(sol)) m[r.lhs()] = r.rhs();
  bool determined = m.size() == unknowns.nops();
  for (const auto& [lhs, rhs] : m)
    for (const ex& u : unknowns) determined = determined && !rhs.has(u);
  if (!determined) {
    std::ostringstream os;
    os << "symbolic: expected the conditions " << equations << " to determine " << unknowns << ", got " << sol;
    throw std::logic_error(os.str());
  }
  return m;
}

/// Appends "coefficient = 0" for every monomial of the polynomial r in `vars` (r ≡ 0 identically).
void vanish_identically(lst& equations, const ex& r, const std::vector<symbol>& vars, std::size_t i = 0) {
  const ex e = r.expand();
  if (i == vars.size()) {
    if (!e.is_zero()) equations.append(e == 0);
    return;
  }
  for (int k = e.ldegree(vars[i]); k <= e.degree(vars[i]); ++k)
    vanish_identically(equations, e.coeff(vars[i], k), vars, i + 1);
}

/// Σ_k c_k t^k.
ex polynomial(const std::vector<symbol>& c, const symbol& t) {
  ex s = 0;
  for (std::size_t k = 0; k < c.size(); ++k) s += c[k] * gi::pow(t, static_cast<int>(k));
  return s;
}

std::vector<symbol> symbols(const std::string& prefix, int n) {
  std::vector<symbol> s;
  for (int k = 0; k < n; ++k) s.emplace_back(prefix + std::to_string(k));
  return s;
}

/// The Jacobian of conditions that are linear and homogeneous in the unknowns (asserted).
matrix jacobian(const std::vector<ex>& conditions, const std::vector<symbol>& unknowns) {
  matrix J(static_cast<unsigned>(conditions.size()), static_cast<unsigned>(unknowns.size()));
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    ex rest = conditions[i];
    for (std::size_t k = 0; k < unknowns.size(); ++k) {
      J(static_cast<unsigned>(i), static_cast<unsigned>(k)) = conditions[i].diff(unknowns[k]).normal();
      rest -= J(static_cast<unsigned>(i), static_cast<unsigned>(k)) * unknowns[k];
    }
    if (!rest.normal().is_zero()) throw std::logic_error("symbolic: expected linear homogeneous conditions");
  }
  return J;
}

std::string num(double v) { return format_number(v); }

// ---------------------------------------------------------------- error measures (see the file comment)

double weight_error(double a, double ref) { return std::abs(a - ref) / std::max(1.0, std::abs(ref)); }

/// |a − r| / max(|r|, scale): relative, except where r is the difference of two terms of size `scale` that
/// nearly cancel and only the error relative to those terms is meaningful.
double scalar_error(double a, double ref, double scale) {
  return std::abs(a - ref) / std::max(std::abs(ref), scale);
}

/// max_k |a_k − r_k| T^k / max_j |r_j| T^j; an all-zero reference must be matched exactly.
template <class A>
double coefficient_error(const A& a, const std::vector<double>& ref, double T) {
  double scale = 0.0, err = 0.0, tk = 1.0;
  for (std::size_t k = 0; k < ref.size(); ++k, tk *= T) {
    scale = std::max(scale, std::abs(ref[k]) * tk);
    err = std::max(err, std::abs(a(static_cast<Eigen::Index>(k)) - ref[k]) * tk);
  }
  if (scale == 0.0) return err == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return err / scale;
}

/// A row acting on coefficients: entries scale with T^−k.
template <class A>
double row_error(const A& a, const std::vector<double>& ref, double T) {
  return coefficient_error(a, ref, 1.0 / T);
}

/// Accumulates the largest error of a check and what it was.
class Recorder {
 public:
  Recorder(std::string name, std::string equations) {
    check_.name = std::move(name);
    check_.equations = std::move(equations);
  }
  void record(double error, const std::string& what) {
    if (std::isnan(error)) error = std::numeric_limits<double>::infinity();
    if (check_.worst.empty() || error > check_.max_relative_error) {
      check_.max_relative_error = std::max(check_.max_relative_error, error);
      check_.worst = what;
    }
  }
  void sample() { ++check_.samples; }
  void skip() { ++check_.skipped; }
  [[nodiscard]] const SymbolicCheck& result() const { return check_; }

 private:
  SymbolicCheck check_;
};

/// Uniform draws from the check's own stream: seed_seq{seed, check index}.
class Sampler {
 public:
  Sampler(unsigned seed, unsigned index) {
    std::seed_seq s{seed, index};
    rng_.seed(s);
  }
  double in(double lo, double hi) { return lo + (hi - lo) * u_(rng_); }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
};

/// Minimum of the quadratic z̈(t) + g on [0, T] for coefficients p (lowest first): the vertical leg force per mass.
double min_force_per_mass(const std::vector<double>& p, double T, double g) {
  auto acc = [&](double t) { return 2.0 * p[2] + 6.0 * p[3] * t + 12.0 * p[4] * t * t + g; };
  double lowest = std::min(acc(0.0), acc(T));
  if (p[4] != 0.0) {
    const double vertex = -p[3] / (4.0 * p[4]);
    if (vertex > 0.0 && vertex < T) lowest = std::min(lowest, acc(vertex));
  }
  return lowest;
}

// ---------------------------------------------------------------- ch. 3: walking (3.9)–(3.21)

/// The DCM and CoM of one linear-interpolation phase, derived from the ODEs. E = e^{t/b}, F = e^{−t/b} and
/// ET = e^{T/b} are symbols with dE/dt = E/b, dF/dt = −F/b, so the derivation is polynomial algebra.
struct WalkingDerivation {
  symbol T{"T"}, b{"b"}, t{"t"}, v0{"v0"}, vT{"vT"}, xiT{"xiT"}, x0{"x0"}, E{"E"}, F{"F"}, ET{"ET"};
  ex dcm, com;  ///< ξ(t), x(t): linear in v0, vT, ξ_T (and x0)

  [[nodiscard]] ex d_dt(const ex& f) const { return f.diff(t) + E / b * f.diff(E) - F / b * f.diff(F); }

  WalkingDerivation() {
    const ex vrp = (1 - t / T) * v0 + t / T * vT;  // (3.9) with f = t/T (3.10)
    // DCM: ξ̇ = (ξ − v)/b (3.11). Forced by a degree-1 polynomial, the general solution is a degree-1 polynomial
    // plus the homogeneous c₂e^{t/b}; the ODE fixes the polynomial, the terminal ξ(T) = ξ_T fixes c₂.
    const std::vector<symbol> c = symbols("c", 3);
    const ex xi = c[0] + c[1] * t + c[2] * E;
    lst eq;
    vanish_identically(eq, (d_dt(xi) - (xi - vrp) / b) * b * T, {t, E, F});
    eq.append(xi.subs(lst{t == T, E == ET}) == xiT);
    dcm = xi.subs(solve(eq, lst{c[0], c[1], c[2]})).normal();
    if (!(d_dt(dcm) - (dcm - vrp) / b).normal().is_zero())
      throw std::logic_error("symbolic: the derived DCM does not solve (3.11)");
    // CoM: ẋ = −(x − ξ)/b (3.17) driven by that ξ: polynomial + E part particular, F = e^{−t/b} homogeneous,
    // fixed by x(0) = x₀.
    const std::vector<symbol> d = symbols("d", 4);
    const ex x = d[0] + d[1] * t + d[2] * E + d[3] * F;
    lst eqx;
    vanish_identically(eqx, d_dt(x) + (x - dcm) / b, {t, E, F});
    eqx.append(x.subs(lst{t == 0, E == 1, F == 1}) == x0);
    com = x.subs(solve(eqx, lst{d[0], d[1], d[2], d[3]})).normal();
    if (!(d_dt(com) + (com - dcm) / b).normal().is_zero())
      throw std::logic_error("symbolic: the derived CoM does not solve (3.17)");
  }

  [[nodiscard]] exmap at(double T_, double b_, double t_) const {
    const numeric Tn = exact(T_), bn = exact(b_), tn = exact(t_);
    return {{T, Tn}, {b, bn}, {t, tn}, {E, gi::exp(tn / bn)}, {F, gi::exp(-tn / bn)}, {ET, gi::exp(Tn / bn)}};
  }
};

/// The sample times of a phase: its ends (used by the recursions (3.24), (3.31)) and one inside.
std::array<double, 3> phase_times(Sampler& s, double T) { return {0.0, T, s.in(0.0, T)}; }

SymbolicCheck check_dcm_weights(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("dcm_weights", "(3.9)-(3.16)");
  const WalkingDerivation w;
  // (3.16): the weights are the coefficients of v0, vT, ξ_T in the derived ξ(t).
  const std::array<ex, 3> ref = {w.dcm.diff(w.v0), w.dcm.diff(w.vT), w.dcm.diff(w.xiT)};
  for (int i = 0; i < samples; ++i) {
    const double T = s.in(0.05, 1.0), b = s.in(0.25, 0.35);
    for (const double t : phase_times(s, T)) {
      const exmap at = w.at(T, b, t);
      const DcmWeights lib = tg.dcm_weights(T, b, t);
      const std::string where = " at T=" + num(T) + ", b=" + num(b) + ", t=" + num(t);
      r.record(weight_error(lib.alpha, value(ref[0], at)), "alpha_xi" + where);
      r.record(weight_error(lib.beta, value(ref[1], at)), "beta_xi" + where);
      r.record(weight_error(lib.gamma, value(ref[2], at)), "gamma_xi" + where);
    }
    r.sample();
  }
  return r.result();
}

SymbolicCheck check_sigma_rho(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vrp_sigma_rho", "(3.13), (3.14), (3.20)");
  const WalkingDerivation w;
  // σ: v_Σ = (1 − σ)v0 + σ vT (3.13) is the polynomial (E-free) part of ξ; ρ likewise of x ((3.19), the
  // telescoping ρ + bρ' = σ).
  const ex sigma = w.dcm.subs(lst{w.E == 0}).diff(w.vT).normal();
  const ex rho = w.com.subs(lst{w.E == 0, w.F == 0}).diff(w.vT).normal();
  for (int i = 0; i < samples; ++i) {
    const double T = s.in(0.05, 1.0), b = s.in(0.25, 0.35);
    for (const double t : phase_times(s, T)) {
      const exmap at = w.at(T, b, t);
      const std::string where = " at T=" + num(T) + ", b=" + num(b) + ", t=" + num(t);
      r.record(weight_error(tg.sigma(T, b, t), value(sigma, at)), "sigma" + where);
      r.record(weight_error(tg.rho(T, b, t), value(rho, at)), "rho" + where);
    }
    r.sample();
  }
  return r.result();
}

SymbolicCheck check_com_weights(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("com_weights", "(3.17)-(3.21)");
  const WalkingDerivation w;
  const std::array<ex, 4> ref = {w.com.diff(w.v0), w.com.diff(w.vT), w.com.diff(w.xiT), w.com.diff(w.x0)};
  for (int i = 0; i < samples; ++i) {
    const double T = s.in(0.05, 1.0), b = s.in(0.25, 0.35);
    for (const double t : phase_times(s, T)) {
      const exmap at = w.at(T, b, t);
      const ComWeights lib = tg.com_weights(T, b, t);
      const std::string where = " at T=" + num(T) + ", b=" + num(b) + ", t=" + num(t);
      r.record(weight_error(lib.alpha, value(ref[0], at)), "alpha_x" + where);
      r.record(weight_error(lib.beta, value(ref[1], at)), "beta_x" + where);
      r.record(weight_error(lib.gamma, value(ref[2], at)), "gamma_x" + where);
      r.record(weight_error(lib.delta, value(ref[3], at)), "delta_x" + where);
    }
    r.sample();
  }
  return r.result();
}

// ---------------------------------------------------------------- ch. 4.2 / 5.1: vertical stance

/// The vertical quartic with four linear conditions and the apex target (4.9)–(4.15), Table 5.2 stance 1.
struct VerticalDerivation {
  symbol T{"T"}, g{"g"}, z{"z"}, vz{"vz"}, az{"az"}, za{"za"}, q{"q"};
  std::vector<ex> particular, nullspace;  ///< p_z,0 and r_z (r_z,5 = 1)
  ex root_low;    ///< the smaller root of the apex quadratic a₂p̃² + a₁p̃ + a₀ = 0: (−a₁ − √(a₁² − 4a₂a₀))/(2a₂)
  ex root_scale;  ///< (|a₁| + √(a₁² − 4a₂a₀))/(2a₂): the size of the two terms of that root
  ex lowest_apex;                         ///< the target where the two roots meet (zero discriminant)

  VerticalDerivation() {
    const symbol t("t");
    const std::vector<symbol> p = symbols("p", 5);
    const ex zt = polynomial(p, t);
    // (4.9)/Table 5.2: z(0) = z_TD, ż(0) = ż_TD, z̈(0) = z̈_TD (−g after a flight), z̈(T) = −g.
    const std::vector<ex> cond = {zt.subs(t == 0), zt.diff(t).subs(t == 0), zt.diff(t, 2).subs(t == 0),
                                  zt.diff(t, 2).subs(t == T)};
    const matrix B = jacobian(cond, p);
    const matrix rhs(4, 1, lst{z, vz, az, -g});
    // (4.12): the minimum-norm solution Bᵀλ with B Bᵀ λ = b.
    const matrix p0 = B.transpose().mul(B.mul(B.transpose()).inverse()).mul(rhs);
    for (unsigned k = 0; k < 5; ++k) particular.push_back(p0(k, 0).normal());
    // (4.13): B r = 0 with the last entry 1.
    const std::vector<symbol> r = symbols("r", 4);
    lst eq;
    for (unsigned i = 0; i < 4; ++i) {
      ex row = B(i, 4);
      for (unsigned k = 0; k < 4; ++k) row += B(i, k) * r[k];
      eq.append(row == 0);
    }
    const exmap rn = solve(eq, lst{r[0], r[1], r[2], r[3]});
    for (unsigned k = 0; k < 4; ++k) nullspace.push_back(r[k].subs(rn));
    nullspace.push_back(1);
    // (4.14)/(4.11): takeoff state of p_z,0 + r_z p̃ and the apex condition, a quadratic in p̃.
    ex zq = 0;
    for (int k = 0; k < 5; ++k) zq += (particular[k] + nullspace[k] * q) * gi::pow(t, k);
    const ex z_to = zq.subs(t == T), vz_to = zq.diff(t).subs(t == T);
    const ex quadratic = ((z_to + vz_to * vz_to / (2 * g) - za) * 2 * g).expand();
    if (quadratic.degree(q) != 2) throw std::logic_error("symbolic: expected the apex condition quadratic in p~");
    const ex a2 = quadratic.coeff(q, 2).normal(), a1 = quadratic.coeff(q, 1).normal(), a0 = quadratic.coeff(q, 0);
    const ex disc = (a1 * a1 - 4 * a2 * a0).normal();
    root_low = (-a1 - gi::sqrt(disc)) / (2 * a2);  // a₂ = ż_r²(T) = 4T⁶ > 0: the smaller root
    root_scale = (gi::abs(a1) + gi::sqrt(disc)) / (2 * a2);
    lowest_apex = za.subs(solve(lst{disc == 0}, lst{za})).normal();
  }
};

/// Compares one vertical_stance() result with the derivation. A sample whose derived stance pulls (z̈ + g < 0
/// somewhere), which the library rejects by design, is skipped (not counted; the caller draws again).
void compare_vertical(Recorder& r, const VerticalDerivation& d, const SymbolicTargets& tg, double z, double vz,
                      double az, double T, double za, double g) {
  const exmap at = {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)}, {d.az, exact(az)},
                    {d.za, exact(za)}};
  std::vector<double> p0(5), rz(5), coeff(5);
  // walkrun documents the −Γ root of (4.15)/(5.13); it is the smaller root of the apex quadratic.
  const double root = value(d.root_low, at);
  for (int k = 0; k < 5; ++k) {
    p0[k] = value(d.particular[k], at);
    rz[k] = value(d.nullspace[k], at);
    coeff[k] = value((d.particular[k] + d.nullspace[k] * d.root_low), at);
  }
  // Pushing throughout (the 1e-12 m/s² margin covers the rounding of the exact zeros at the ballistic ends).
  if (min_force_per_mass(coeff, T, g) < -1e-12) {
    r.skip();
    return;
  }
  const std::string where = " at z=" + num(z) + ", vz=" + num(vz) + ", az=" + num(az) + ", T=" + num(T) +
                            ", z_apex=" + num(za) + ", g=" + num(g);
  VerticalStance lib;
  try {
    lib = tg.vertical_stance(z, vz, az, T, za, g);
  } catch (const std::invalid_argument& e) {
    r.record(std::numeric_limits<double>::infinity(), std::string("rejected a pushing stance") + where + ": " + e.what());
    r.sample();
    return;
  }
  // Just below the lowest reachable apex (zero discriminant) the library must refuse, naming that apex.
  const double lowest = value(d.lowest_apex, at);
  try {
    (void)tg.vertical_stance(z, vz, az, T, lowest - 1e-6, g);
    r.record(std::numeric_limits<double>::infinity(), "accepted a target 1e-6 m below the lowest apex" + where);
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what(), key = "at least ";
    const std::size_t pos = message.find(key);
    if (pos == std::string::npos)
      r.record(std::numeric_limits<double>::infinity(), "no lowest apex in \"" + message + "\"" + where);
    else
      r.record(weight_error(std::strtod(message.c_str() + pos + key.size(), nullptr), lowest),
               "lowest apex (message)" + where);
  }
  r.record(coefficient_error(lib.particular, p0, T), "particular p_z,0" + where);
  r.record(coefficient_error(lib.nullspace, rz, T), "nullspace r_z" + where);
  r.record(scalar_error(lib.multiplier, root, value(d.root_scale, at)), "multiplier p~" + where);
  r.record(coefficient_error(lib.coefficients, coeff, T), "coefficients p_z" + where);
  r.sample();
}

SymbolicCheck check_vertical_flight(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_flight", "(4.9), (4.11)-(4.15)");
  const VerticalDerivation d;
  const ex lowest = d.lowest_apex;
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double T = s.in(0.05, 0.4), g = s.in(9.7, 9.9), z = s.in(0.7, 1.1), vz = s.in(-1.0, 0.3);
    const double az = -g;  // touchdown after a flight: (4.9)
    const double za = value(lowest, {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)},
                                     {d.az, exact(az)}}) + s.in(0.005, 0.25);
    compare_vertical(r, d, tg, z, vz, az, T, za, g);
  }
  return r.result();
}

SymbolicCheck check_vertical_walk_to_run(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_walk_to_run", "(5.12), (5.13), Table 5.2 stance 1");
  const VerticalDerivation d;
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double T = s.in(0.05, 0.4), g = s.in(9.7, 9.9), z = s.in(0.7, 1.1), vz = s.in(-0.5, 0.5);
    const double az = s.in(-0.5 * g, 0.5 * g);  // (5.5): the walking CoM's vertical acceleration
    const double za = value(d.lowest_apex, {{d.T, exact(T)}, {d.g, exact(g)}, {d.z, exact(z)}, {d.vz, exact(vz)},
                                            {d.az, exact(az)}}) + s.in(0.005, 0.25);
    compare_vertical(r, d, tg, z, vz, az, T, za, g);
  }
  return r.result();
}

SymbolicCheck check_vertical_run_to_walk(int samples, Sampler& s, const SymbolicTargets& tg) {
  Recorder r("vertical_stance_run_to_walk", "(5.3), (5.6), (5.14), Table 5.2 stance N");
  const symbol T("T"), b("b"), g("g"), z("z"), vz("vz"), v("v"), xi("xi"), t("t");
  const std::vector<symbol> p = symbols("p", 5);
  const ex zt = polynomial(p, t);
  // Touchdown after a flight: z(0) = z_TD, ż(0) = ż_TD, z̈(0) = −g. Takeoff into walking: the VRP of the walk,
  // z̈ = (z − v)/b² ((3.6) with F = mz̈), i.e. v = z − b²z̈ (5.6); its DCM ξ = z + bż (3.1), (5.3).
  const ex zT = zt.subs(t == T), vzT = zt.diff(t).subs(t == T), azT = zt.diff(t, 2).subs(t == T);
  const std::vector<ex> cond = {zt.subs(t == 0), zt.diff(t).subs(t == 0), zt.diff(t, 2).subs(t == 0),
                                zT - b * b * azT, zT + b * vzT};
  const std::vector<ex> target = {z, vz, -g, v, xi};
  const matrix B = jacobian(cond, p);
  lst eq;
  for (std::size_t i = 0; i < cond.size(); ++i) eq.append(cond[i] == target[i]);
  const exmap sol = solve(eq, lst{p[0], p[1], p[2], p[3], p[4]});
  std::vector<ex> coeff;
  for (const symbol& pk : p) coeff.push_back(pk.subs(sol).normal());
  for (int attempt = 0; r.result().samples < samples && attempt < 20 * samples; ++attempt) {
    const double Ts = s.in(0.05, 0.4), bs = s.in(0.25, 0.35), gs = s.in(9.7, 9.9), zs = s.in(0.7, 1.1),
                 vzs = s.in(-1.0, 0.2);
    // Draw a pushing stance first — z̈ + g = t(k₀ + k₁t) with k₀ ≥ 0 and k₀ + k₁T ≥ 0 — and take the walking
    // VRP and DCM it reaches at takeoff as the inputs (every input of (5.14) is then a plausible one).
    // k₀ ≤ 4g/T, kT ≤ 2g/T: −g ≤ z̈(T) ≤ g into the walk, and the stance may brake or relaunch.
    const double k0 = s.in(0.0, 4.0 * gs / Ts), kT = s.in(0.0, 2.0 * gs / Ts);
    const double p3 = k0 / 6.0, p4 = (kT - k0) / (12.0 * Ts);
    const double zTs = zs + vzs * Ts - 0.5 * gs * Ts * Ts + p3 * Ts * Ts * Ts + p4 * Ts * Ts * Ts * Ts;
    const double vzTs = vzs - gs * Ts + 3.0 * p3 * Ts * Ts + 4.0 * p4 * Ts * Ts * Ts;
    const double azTs = -gs + 6.0 * p3 * Ts + 12.0 * p4 * Ts * Ts;
    const double vs = zTs - bs * bs * azTs, xis = zTs + bs * vzTs;
    const exmap at = {{T, exact(Ts)}, {b, exact(bs)}, {g, exact(gs)}, {z, exact(zs)},
                      {vz, exact(vzs)}, {v, exact(vs)}, {xi, exact(xis)}};
    std::vector<double> ref(5);
    for (int k = 0; k < 5; ++k) ref[k] = value(coeff[k], at);
    if (min_force_per_mass(ref, Ts, gs) < -1e-12) {  // rounding of vs, xis at a zero-force end
      r.skip();
      continue;
    }
    const std::string where = " at z=" + num(zs) + ", vz=" + num(vzs) + ", T=" + num(Ts) + ", v=" + num(vs) +
                              ", xi=" + num(xis) + ", b=" + num(bs) + ", g=" + num(gs);
    const Eigen::Matrix<double, 5, 5> rows = tg.run_to_walk_rows(Ts, bs);
    for (unsigned i = 0; i < 5; ++i) {
      std::vector<double> row(5);
      for (unsigned k = 0; k < 5; ++k) row[k] = value(B(i, k), at);
      r.record(row_error(rows.row(i).transpose(), row, Ts), "row " + std::to_string(i + 1) + " of B_z,N" + where);
    }
    try {
      const VerticalStance lib = tg.vertical_stance_to_walk(zs, vzs, Ts, vs, xis, bs, gs);
      r.record(coefficient_error(lib.coefficients, ref, Ts), "coefficients p_z,N" + where);
    } catch (const std::invalid_argument& e) {
      r.record(std::numeric_limits<double>::infinity(), std::string("rejected a pushing stance") + where + ": " + e.what());
    }
    r.sample();
  }
  return r.result();
}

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

// ---------------------------------------------------------------- ch. 6.1: swing polynomials (Table 6.1)

SymbolicCheck check_swing(int samples, Sampler& s, const SymbolicTargets& tg, bool vertical) {
  Recorder r(vertical ? "swing_vertical" : "swing_horizontal",
             vertical ? "(6.1), Table 6.1 order 6" : "(6.1), Table 6.1 order 5");
  const symbol T("T"), x0("x0"), xT("xT"), xa("xa"), t("t");
  const int n = vertical ? 7 : 6;
  const std::vector<symbol> c = symbols("c", n);
  const ex x = polynomial(c, t);
  // Position given at both ends, zero velocity and acceleration at both ends; vertically also the apex at T/2.
  lst eq = {x.subs(t == 0) == x0,           x.diff(t).subs(t == 0) == 0, x.diff(t, 2).subs(t == 0) == 0,
            x.subs(t == T) == xT,           x.diff(t).subs(t == T) == 0, x.diff(t, 2).subs(t == T) == 0};
  if (vertical) eq.append(x.subs(t == T / 2) == xa);
  lst unknowns;
  for (const symbol& ck : c) unknowns.append(ck);
  const exmap sol = solve(eq, unknowns);
  std::vector<ex> coeff;
  for (const symbol& ck : c) coeff.push_back(ck.subs(sol).normal());
  for (int i = 0; i < samples; ++i) {
    const double Ts = s.in(0.05, 1.0);
    double from = s.in(-1.0, 1.0), to = s.in(-1.0, 1.0), apex = 0.0;
    if (vertical) {
      from = s.in(-0.1, 0.3);
      to = s.in(-0.1, 0.3);
      apex = std::max(from, to) + s.in(0.02, 0.15);
    }
    const exmap at = {{T, exact(Ts)}, {x0, exact(from)}, {xT, exact(to)}, {xa, exact(apex)}};
    std::vector<double> ref;
    for (const ex& e : coeff) ref.push_back(value(e, at));
    const std::string where = " at from=" + num(from) + ", to=" + num(to) +
                              (vertical ? ", apex=" + num(apex) : std::string()) + ", T=" + num(Ts);
    if (vertical)
      r.record(coefficient_error(tg.swing_vertical(from, to, apex, Ts), ref, Ts), "coefficients" + where);
    else
      r.record(coefficient_error(tg.swing_horizontal(from, to, Ts), ref, Ts), "coefficients" + where);
    r.sample();
  }
  return r.result();
}

// ---------------------------------------------------------------- registry

struct Entry {
  const char* name;
  SymbolicCheck (*run)(int, Sampler&, const SymbolicTargets&);
};

const std::array<Entry, 11>& registry() {
  static const std::array<Entry, 11> entries = {{
      {"dcm_weights", check_dcm_weights},
      {"vrp_sigma_rho", check_sigma_rho},
      {"com_weights", check_com_weights},
      {"vertical_stance_flight", check_vertical_flight},
      {"vertical_stance_walk_to_run", check_vertical_walk_to_run},
      {"vertical_stance_run_to_walk", check_vertical_run_to_walk},
      {"horizontal_stance_rows", check_horizontal_rows},
      {"horizontal_stance_focus", check_horizontal_focus},
      {"horizontal_stance_focus_transition", check_horizontal_focus_transition},
      {"swing_horizontal", [](int n, Sampler& s, const SymbolicTargets& tg) { return check_swing(n, s, tg, false); }},
      {"swing_vertical", [](int n, Sampler& s, const SymbolicTargets& tg) { return check_swing(n, s, tg, true); }},
  }};
  return entries;
}

void require_samples(int samples) {
  if (samples < 1)
    throw std::invalid_argument("symbolic checks: expected at least 1 sample, got " + std::to_string(samples));
}

}  // namespace

std::vector<std::string> symbolic_check_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.emplace_back(e.name);
  return names;
}

SymbolicCheck symbolic_check(std::string_view name, int samples, unsigned seed, const SymbolicTargets& targets) {
  require_samples(samples);
  const auto& entries = registry();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (name != entries[i].name) continue;
    const DigitsGuard digits(kDigits);
    Sampler sampler(seed, static_cast<unsigned>(i));
    return entries[i].run(samples, sampler, targets);
  }
  std::string known;
  for (const Entry& e : entries) known += std::string(known.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("symbolic_check: expected one of " + known + ", got \"" + std::string(name) + "\"");
}

std::vector<SymbolicCheck> symbolic_checks(const SymbolicTargets& targets, int samples, unsigned seed) {
  require_samples(samples);
  std::vector<SymbolicCheck> out;
  for (const Entry& e : registry()) out.push_back(symbolic_check(e.name, samples, seed, targets));
  return out;
}

std::vector<SymbolicCheck> symbolic_checks(int samples, unsigned seed) { return symbolic_checks({}, samples, seed); }

}  // namespace walkrun
