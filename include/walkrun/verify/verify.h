#pragma once
/// @file
/// The verification suite of one scenario (issue 5): plan it, then certify the plan and cross-check it by
/// CVODE integration, every sparse and dense solve route of the global system, adaptive quadrature of the
/// focusing integrals and GiNaC re-derivations of the closed forms; and property sweeps over seeded random
/// scenarios. `walkrun verify` writes verify.json from verify_json().

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "walkrun/core/planner.h"
#include "walkrun/verify/certificates.h"
#include "walkrun/verify/ode_check.h"
#include "walkrun/verify/quadrature_check.h"
#include "walkrun/verify/solver_check.h"
#include "walkrun/verify/symbolic.h"

namespace walkrun {

/// What verify_scenario() runs.
struct VerifyOptions {
  bool ode = true;                ///< CVODE cross-check
  bool solvers = true;            ///< every solve route of the global system (includes dense O(n³) routes)
  bool quadrature = true;         ///< adaptive quadrature of (4.21)
  bool symbolic = true;           ///< GiNaC re-derivations (scenario-independent)
  int symbolic_samples = 100;     ///< parameter sets per symbolic check
  unsigned symbolic_seed = 1;
  OdeCheckOptions ode_options;
  double ode_phase_bound = 1e-8;  ///< CoM and DCM deviation per phase (m), issue 5
  double ode_whole_bound = 1e-7;  ///< CoM deviation of the whole-plan integration without restarts (m), issue 5
};

/// Everything verify_scenario() found.
struct VerifyReport {
  Certificates certificates;
  std::optional<OdeCheckReport> ode;
  std::optional<SolverCheckReport> solvers;
  std::vector<QuadratureCheck> quadrature;
  std::vector<SymbolicCheck> symbolic;
  VerifyOptions options;
  GlobalSolution solution;       ///< the production solve's figures (size, non-zeros, rcond, condest)
  std::uint64_t scenario_hash = 0;  ///< the plan's scenario_content_hash (verify.json's provenance)
  [[nodiscard]] bool passed() const;
  /// Names of the failed checks (empty when passed).
  [[nodiscard]] std::vector<std::string> failures() const;
};

/// Plans and verifies one scenario.
/// @throws ScenarioError, PlanningError as plan_stages()
[[nodiscard]] VerifyReport verify_scenario(const Scenario& scenario, const VerifyOptions& options = {});

/// verify.json: every figure with its bound and pass/fail (docs/formats.md).
[[nodiscard]] nlohmann::json verify_json(const VerifyReport& report, const std::string& scenario_name);
/// A one-screen summary: pass/fail and the worst figure of each kind.
[[nodiscard]] std::string verify_summary(const VerifyReport& report, const std::string& scenario_name);

/// Options of a property sweep.
struct SweepOptions {
  int count = 200;          ///< scenarios
  unsigned seed = 1;        ///< scenario k is random_walk_run(std::mt19937(seed + k))
  int ode_every = 10;       ///< run the CVODE check on every ode_every-th scenario (0: never); the others are
                            ///< planned, certified and their stance maps' quadrature checked
  int solvers_every = 10;   ///< likewise for the solver cross-check (its dense routes are O(n³))
  int shard = 0;            ///< this process handles the scenarios k with k mod shards = shard (MPI ranks)
  int shards = 1;
  /// If not empty: before each scenario its seed and YAML are written here, and the file is removed when the sweep
  /// ends — so that a scenario that aborts the process (a broken invariant) is left behind to replay.
  std::filesystem::path journal;
};

/// One failed sweep scenario: how to replay it and why it failed. `reason` starts with "invalid scenario:"
/// (ScenarioError), "not plannable:" (PlanningError), "internal error:" (any other exception) or names the
/// failed checks.
struct SweepFailure {
  unsigned seed = 0;        ///< seed + k: std::mt19937(this) regenerates the scenario
  int index = 0;            ///< k
  std::string reason;
  std::string yaml;         ///< the scenario (scenario_yaml())
};

/// Result of a sweep.
struct SweepReport {
  SweepOptions options;
  int planned = 0, passed = 0, ode_checked = 0, solvers_checked = 0;
  double seconds = 0.0;
  double worst_jump = 0.0, worst_condition = 0.0, worst_ode = 0.0, worst_solver = 0.0, worst_quadrature = 0.0;
  std::vector<SweepFailure> failures;
};

/// Runs a sweep (or this process's shard of it).
/// @throws std::invalid_argument if count < 1 or the shard is not in [0, shards)
[[nodiscard]] SweepReport run_sweep(const SweepOptions& options);
/// Combines the reports of the shards of one sweep (sums and maxima; failures in scenario order).
[[nodiscard]] SweepReport merge_sweeps(const std::vector<SweepReport>& shards);
[[nodiscard]] nlohmann::json sweep_json(const SweepReport& report);

}  // namespace walkrun
