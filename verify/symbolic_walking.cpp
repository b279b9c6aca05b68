// GiNaC re-derivations of the walking closed forms (thesis ch. 3): the DCM weights (3.16), σ and ρ (3.14), (3.20)
// and the CoM weights (3.21), from the ODEs (3.11)/(3.17). The error measures are defined at the top of
// symbolic.cpp.
#include "symbolic_internal.h"

#include <array>
#include <stdexcept>

namespace walkrun::symbolic_internal {

namespace {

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

}  // namespace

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

}  // namespace walkrun::symbolic_internal
