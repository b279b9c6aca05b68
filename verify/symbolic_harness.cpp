// The harness of the GiNaC re-derivations (issue 5): exact rationals of doubles, evaluation, linear solves and
// polynomial helpers, the error measures (symbolic.cpp's file comment) and the leg-force bound shared by the
// stance checks. Declarations and the recorder/sampler classes are in symbolic_internal.h.
#include "symbolic_internal.h"
#include "walkrun/core/format.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace walkrun::symbolic_internal {

numeric exact(double x) {
  if (!std::isfinite(x)) throw std::logic_error("symbolic: expected a finite sample, got " + std::to_string(x));
  if (x == 0.0) return 0;
  int e = 0;
  const double m = std::frexp(x, &e);  // x = m 2^e, 0.5 ≤ |m| < 1: m 2^53 is an integer
  return numeric(static_cast<long long>(std::ldexp(m, 53))) * numeric(2).power(e - 53);
}

double value(const ex& e, const exmap& at) {
  const ex v = e.subs(at).evalf();
  if (!gi::is_a<numeric>(v) || !gi::ex_to<numeric>(v).is_real()) {
    std::ostringstream os;
    os << "symbolic: expected a real number after substitution, got " << v;
    throw std::logic_error(os.str());
  }
  return gi::ex_to<numeric>(v).to_double();
}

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

void vanish_identically(lst& equations, const ex& r, const std::vector<symbol>& vars, std::size_t i) {
  const ex e = r.expand();
  if (i == vars.size()) {
    if (!e.is_zero()) equations.append(e == 0);
    return;
  }
  for (int k = e.ldegree(vars[i]); k <= e.degree(vars[i]); ++k)
    vanish_identically(equations, e.coeff(vars[i], k), vars, i + 1);
}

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

// ---------------------------------------------------------------- error measures (see symbolic.cpp's file comment)

double weight_error(double a, double ref) { return std::abs(a - ref) / std::max(1.0, std::abs(ref)); }

double scalar_error(double a, double ref, double scale) {
  return std::abs(a - ref) / std::max(std::abs(ref), scale);
}

double min_force_per_mass(const std::vector<double>& p, double T, double g) {
  auto acc = [&](double t) { return 2.0 * p[2] + 6.0 * p[3] * t + 12.0 * p[4] * t * t + g; };
  double lowest = std::min(acc(0.0), acc(T));
  if (p[4] != 0.0) {
    const double vertex = -p[3] / (4.0 * p[4]);
    if (vertex > 0.0 && vertex < T) lowest = std::min(lowest, acc(vertex));
  }
  return lowest;
}

}  // namespace walkrun::symbolic_internal
