#pragma once
// Private to verify/symbolic*.cpp: the harness of the GiNaC re-derivations (issue 5) — GiNaC helpers, exact
// evaluation, the error measures of symbolic.cpp's file comment, result recording and the seeded sampler — and
// the checks of each derivation family that symbolic.cpp's registry runs.
#include "walkrun/verify/symbolic.h"

#include <ginac/ginac.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace walkrun::symbolic_internal {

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
numeric exact(double x);

/// e evaluated at the substitution `at` (exact rationals and exp/sqrt of them), rounded once to a double.
double value(const ex& e, const exmap& at);

/// The solution of a linear system that must determine every unknown.
exmap solve(const lst& equations, const lst& unknowns);

/// Appends "coefficient = 0" for every monomial of the polynomial r in `vars` (r ≡ 0 identically).
void vanish_identically(lst& equations, const ex& r, const std::vector<symbol>& vars, std::size_t i = 0);

/// Σ_k c_k t^k.
ex polynomial(const std::vector<symbol>& c, const symbol& t);

std::vector<symbol> symbols(const std::string& prefix, int n);

/// The Jacobian of conditions that are linear and homogeneous in the unknowns (asserted).
matrix jacobian(const std::vector<ex>& conditions, const std::vector<symbol>& unknowns);

std::string num(double v);

// ---------------------------------------------------------------- error measures (see symbolic.cpp's file comment)

double weight_error(double a, double ref);

/// |a − r| / max(|r|, scale): relative, except where r is the difference of two terms of size `scale` that
/// nearly cancel and only the error relative to those terms is meaningful.
double scalar_error(double a, double ref, double scale);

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
double min_force_per_mass(const std::vector<double>& p, double T, double g);

// ---------------------------------------------------------------- the checks, by derivation family

// ch. 3: walking (3.9)–(3.21), symbolic_walking.cpp
SymbolicCheck check_dcm_weights(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_sigma_rho(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_com_weights(int samples, Sampler& s, const SymbolicTargets& tg);

// ch. 4.2 / 5.1: vertical stance, symbolic_vertical.cpp
SymbolicCheck check_vertical_flight(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_vertical_walk_to_run(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_vertical_run_to_walk(int samples, Sampler& s, const SymbolicTargets& tg);

// ch. 4.3 / 5.2: horizontal stance, symbolic_horizontal.cpp
SymbolicCheck check_horizontal_rows(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_horizontal_focus(int samples, Sampler& s, const SymbolicTargets& tg);
SymbolicCheck check_horizontal_focus_transition(int samples, Sampler& s, const SymbolicTargets& tg);

// ch. 6.1: swing polynomials (Table 6.1), symbolic_swing.cpp
SymbolicCheck check_swing(int samples, Sampler& s, const SymbolicTargets& tg, bool vertical);

}  // namespace walkrun::symbolic_internal
