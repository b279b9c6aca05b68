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
//
// This file holds the registry of the checks and the public entry points; the harness (GiNaC helpers, error
// measures, recorder, sampler) is symbolic_harness.cpp / symbolic_internal.h, the derivations are
// symbolic_walking.cpp (ch. 3), symbolic_vertical.cpp (ch. 4.2 / 5.1), symbolic_horizontal.cpp (ch. 4.3 / 5.2)
// and symbolic_swing.cpp (ch. 6.1).
#include "walkrun/verify/symbolic.h"

#include <array>
#include <stdexcept>

#include "symbolic_internal.h"

namespace walkrun {

using namespace symbolic_internal;  // the harness and the checks (symbolic_internal.h)

namespace {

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
