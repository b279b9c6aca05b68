#pragma once
/// @file
/// GiNaC re-derivations of the planner's closed forms (issue 5). Placeholder interface: being written.
#include <string>
#include <vector>

namespace walkrun {

/// One symbolic cross-check: a closed form re-derived from its boundary conditions with GiNaC, evaluated at
/// seeded random parameter sets and compared with the library's numeric code.
struct SymbolicCheck {
  std::string name;        ///< e.g. "dcm_weights"
  std::string equations;   ///< thesis equations covered, e.g. "(3.16)"
  int samples = 0;         ///< parameter sets evaluated
  double max_relative_error = 0.0;
  double bound = 1e-12;    ///< the bound it is held to
  [[nodiscard]] bool passed() const { return samples > 0 && max_relative_error <= bound; }
};

/// Runs every symbolic check.
/// @param samples parameter sets per check (≥ 100 for the suite)
/// @param seed seed of the std::mt19937 drawing the parameters
[[nodiscard]] std::vector<SymbolicCheck> symbolic_checks(int samples = 100, unsigned seed = 1);

}  // namespace walkrun
