// GiNaC re-derivation of the swing polynomials (thesis ch. 6.1, Table 6.1): horizontal order 5, vertical order 6
// with the apex at mid-swing. The error measures are defined at the top of symbolic.cpp.
#include "symbolic_internal.h"

namespace walkrun::symbolic_internal {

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

}  // namespace walkrun::symbolic_internal
