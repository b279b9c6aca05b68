// walkrun verify SCENARIO --out DIR | walkrun verify --sweep N [--seed S] --out DIR
// Exit status: 0 when every check holds, 1 when any fails, 2 on bad input (nothing written).
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.h"
#include "mpi_support.h"
#include "walkrun/io/plan_writer.h"
#include "walkrun/verify/verify.h"

namespace walkrun::cli {

namespace {

struct VerifyArgs {
  std::string scenario;
  std::string out;
  std::string sweep;  // not given: not a sweep
  const CLI::Option* sweep_option = nullptr;  // `--sweep ''` is bad input, not SCENARIO mode
  std::string domain = "full";
  std::string seed = "1";
  std::string ode_every = "10";
  std::string symbolic_samples = "100";
  bool report = false;
};

constexpr long long kIntMax = std::numeric_limits<int>::max();

#ifdef WALKRUN_WITH_MPI
nlohmann::json to_transport(const SweepReport& r) {
  nlohmann::json f = nlohmann::json::array();
  for (const SweepFailure& x : r.failures) f.push_back({x.seed, x.index, x.reason, x.yaml, static_cast<int>(x.outcome)});
  return {r.planned, r.passed, r.ode_checked, r.solvers_checked, r.seconds, r.worst_jump, r.worst_condition,
          r.worst_ode, r.worst_solver, r.worst_quadrature, f, r.outcomes, r.worst_condest};
}

SweepReport from_transport(const nlohmann::json& j, const SweepOptions& o) {
  SweepReport r;
  r.options = o;
  r.planned = j[0];
  r.passed = j[1];
  r.ode_checked = j[2];
  r.solvers_checked = j[3];
  r.seconds = j[4];
  r.worst_jump = j[5];
  r.worst_condition = j[6];
  r.worst_ode = j[7];
  r.worst_solver = j[8];
  r.worst_quadrature = j[9];
  for (const auto& x : j[10])
    r.failures.push_back({x[0].get<unsigned>(), x[1].get<int>(), x[2].get<std::string>(), x[3].get<std::string>(),
                          static_cast<SweepOutcome>(x[4].get<int>())});
  r.outcomes = j[11].get<std::array<int, 5>>();
  r.worst_condest = j[12];
  return r;
}

/// Runs this rank's shard (scenarios k ≡ rank mod size) and gathers every shard's report on rank 0.
/// Returns the merged report on rank 0 and nothing elsewhere.
std::optional<SweepReport> mpi_sweep(SweepOptions o) {
  const MpiSession mpi;
  o.shard = mpi.rank();
  o.shards = mpi.size();
  if (!o.journal.empty()) o.journal.replace_filename(fmt::format("sweep-in-progress-{}.yaml", mpi.rank()));
  const std::vector<std::string> all = mpi.gather(to_transport(run_sweep(o)).dump());
  if (mpi.rank() != 0) return std::nullopt;
  std::vector<SweepReport> parts;
  for (const std::string& part : all) parts.push_back(from_transport(nlohmann::json::parse(part), o));
  return merge_sweeps(parts);
}
#endif

int run_sweep_command(const VerifyArgs& a) {
  const int sweep = static_cast<int>(integer_option("--sweep", a.sweep, 1, kIntMax, "a positive number of scenarios"));
  const auto seed = static_cast<unsigned>(
      integer_option("--seed", a.seed, 0, std::numeric_limits<unsigned>::max(), "an integer in [0, 4294967295]"));
  const int ode_every =
      static_cast<int>(integer_option("--ode-every", a.ode_every, 0, kIntMax, "0 (never) or a positive stride"));
  SweepOptions o;
  o.count = sweep;
  o.seed = seed;
  o.ode_every = ode_every;
  if (a.domain == "full") o.domain = SweepDomain::full;
  else if (a.domain == "walk-run") o.domain = SweepDomain::walk_run;
  else throw BadInput{fmt::format("--domain: expected full or walk-run, got '{}'", a.domain)};
  if (a.report) throw BadInput{"--report: expected SCENARIO mode (a sweep writes no report), got --sweep"};
  // The journal lives in the staging directory: if a scenario aborts the process, DIR.tmp<pid>-XXXXXX/ beside DIR
  // remains with it (docs/formats.md, sweep.json).
  OutputDir out(a.out, {"sweep.json", "failures", "sweep-in-progress.yaml"});
  o.journal = out.open() / "sweep-in-progress.yaml";
#ifdef WALKRUN_WITH_MPI
  std::optional<SweepReport> gathered;
  if (launched_by_mpi()) {
    gathered = mpi_sweep(o);
    if (!gathered) return 0;  // ranks other than 0: rank 0 reports and writes (this rank's staging is discarded)
  }
  const SweepReport r = gathered ? *gathered : run_sweep(o);
#else
  const SweepReport r = run_sweep(o);
#endif
  out.write_json("sweep.json", sweep_json(r));
  for (const SweepFailure& f : r.failures)
    out.write(std::filesystem::path("failures") / fmt::format("seed-{}.yaml", f.seed),
              [&f](std::ostream& s) { s << "# walkrun verify --sweep failure: " << f.reason << '\n' << f.yaml; });
  out.commit();
  const std::filesystem::path dir = a.out;
  const int internal = r.count(SweepOutcome::internal);
  std::cout << fmt::format("walkrun verify --sweep {} --seed {} --domain {}: {} ({} internal failures; {:.1f} "
                           "scenarios/s, CVODE on {}, {} process{})\n",
                           sweep, seed, a.domain, internal == 0 ? "PASS" : "FAIL", internal,
                           r.seconds > 0 ? sweep / r.seconds : 0.0, r.ode_checked, r.options.shards,
                           r.options.shards == 1 ? "" : "es");
  std::cout << fmt::format("  certified {}, invalid {}, not plannable {}, infeasible {}, internal {}\n",
                           r.count(SweepOutcome::certified), r.count(SweepOutcome::invalid),
                           r.count(SweepOutcome::not_plannable), r.count(SweepOutcome::infeasible), internal);
  std::cout << fmt::format("  worst: jump {:.2e}, condition {:.2e}, CVODE {:.2e} m, solver difference {:.2e}, "
                           "quadrature {:.2e}, condest {:.3g}\n",
                           r.worst_jump, r.worst_condition, r.worst_ode, r.worst_solver, r.worst_quadrature,
                           r.worst_condest);
  // Internal failures in full; of the others (expected in the full domain) the first few per class.
  std::array<int, 5> shown{};
  for (const SweepFailure& f : r.failures) {
    int& n = shown[static_cast<std::size_t>(f.outcome)];
    if (f.outcome != SweepOutcome::internal && n >= 3) continue;
    ++n;
    std::cout << fmt::format("  {} seed {}: {} -> {}\n", to_string(f.outcome), f.seed, f.reason,
                             (dir / "failures" / fmt::format("seed-{}.yaml", f.seed)).string());
  }
  return internal == 0 ? 0 : 1;
}

int run_verify(const VerifyArgs& a) {
  const bool sweep = a.sweep_option->count() > 0;
  if (sweep && !a.scenario.empty()) throw BadInput{"verify: expected either SCENARIO or --sweep N, got both"};
  if (!sweep && a.scenario.empty()) throw BadInput{"verify: expected SCENARIO or --sweep N, got neither"};
  const int symbolic_samples = static_cast<int>(
      integer_option("--symbolic-samples", a.symbolic_samples, 1, kIntMax, "a positive number of parameter sets"));
  if (sweep) return run_sweep_command(a);
  std::vector<std::string> names = {"verify.json"};
  if (a.report) names.insert(names.end(), kReportNames.begin(), kReportNames.end());
  OutputDir out(a.out, names);
  const Scenario scenario = load(a.scenario);
  VerifyOptions o;
  o.symbolic_samples = symbolic_samples;
  const VerifyReport r = verify_scenario(scenario, o);  // an unplannable scenario throws before any output
  const std::string name = std::filesystem::path(a.scenario).filename().string();
  nlohmann::json j = verify_json(r, name);
  j["scenario_path"] = std::filesystem::absolute(a.scenario).string();  // for walkrun report
  try {
    out.write_json("verify.json", j);
  } catch (const NonFiniteOutputError& e) {
    // A figure that is not finite fails its check: the verification does not hold (exit 1), and verify.json,
    // which would carry a null for it, is not written.
    std::cout << verify_summary(r, name);
    std::cerr << "error: " << e.what() << " (verify.json not written)\n";
    return 1;
  }
  ReportResult report;
  if (a.report) report = report_into(out, a.scenario);
  out.commit();
  const std::filesystem::path dir = a.out;
  std::cout << verify_summary(r, name) << "  -> " << (dir / "verify.json").string() << '\n';
  if (a.report) print_report(report, dir);
  return r.passed() ? 0 : 1;
}

}  // namespace

Command add_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Certify a plan and cross-check it (CVODE, SuiteSparse, GiNaC); write DIR/verify.json");
  sub->add_option("SCENARIO", args->scenario, "Scenario YAML file (docs/formats.md)");
  sub->add_option("--out", args->out, "Output directory")->required();
  args->sweep_option = sub->add_option("--sweep", args->sweep, "Verify N seeded random scenarios instead (writes DIR/sweep.json)");
  sub->add_option("--seed", args->seed, "Seed of the sweep: scenario k uses std::mt19937(seed + k)")->capture_default_str();
  sub->add_option("--domain", args->domain,
                  "Sweep: draw from the full domain of docs/formats.md (full) or the planner tests' ranges (walk-run)")
      ->capture_default_str();
  sub->add_option("--ode-every", args->ode_every, "Sweep: run CVODE on every k-th scenario (0: never)")->capture_default_str();
  sub->add_option("--symbolic-samples", args->symbolic_samples, "Parameter sets per GiNaC check")->capture_default_str();
  sub->add_flag("--report", args->report, "Also write DIR/report.html and DIR/report.pdf (scenario mode)");
  return {sub, [args] { return run_verify(*args); }};
}

}  // namespace walkrun::cli
