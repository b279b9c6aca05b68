// walkrun verify SCENARIO --out DIR | walkrun verify --sweep N [--seed S] --out DIR
// Exit status: 0 when every check holds, 1 when any fails, 2 on bad input (nothing written).
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.h"
#include "walkrun/io/plan_writer.h"
#include "walkrun/verify/verify.h"

#ifdef WALKRUN_WITH_MPI
#include <mpi.h>

#include <cstdlib>
#endif

namespace walkrun::cli {

namespace {

struct VerifyArgs {
  std::string scenario;
  std::string out;
  int sweep = 0;
  std::string domain = "full";
  unsigned seed = 1;
  int ode_every = 10;
  int symbolic_samples = 100;
  bool report = false;
};

#ifdef WALKRUN_WITH_MPI
/// True when started by mpirun/mpiexec (Open MPI or a PMI launcher): only then is MPI initialised, so a plain
/// `walkrun verify --sweep` never pays for (or depends on) an MPI runtime.
bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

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
  int rank = 0, size = 1;
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  o.shard = rank;
  o.shards = size;
  if (!o.journal.empty()) o.journal.replace_filename(fmt::format("sweep-in-progress-{}.yaml", rank));
  const std::string mine = to_transport(run_sweep(o)).dump();
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (rank == 0) {
    int total = 0;
    for (int i = 0; i < size; ++i) offsets[static_cast<std::size_t>(i)] = total, total += lens[static_cast<std::size_t>(i)];
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::optional<SweepReport> merged;
  if (rank == 0) {
    std::vector<SweepReport> parts;
    for (int i = 0; i < size; ++i)
      parts.push_back(from_transport(
          nlohmann::json::parse(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(i)]),
                                           static_cast<std::size_t>(lens[static_cast<std::size_t>(i)]))),
          o));
    merged = merge_sweeps(parts);
  }
  MPI_Finalize();
  return merged;
}
#endif

int run_sweep_command(const VerifyArgs& a) {
  if (a.sweep < 1) throw BadInput{fmt::format("--sweep: expected a positive number of scenarios (got {})", a.sweep)};
  if (a.ode_every < 0) throw BadInput{fmt::format("--ode-every: expected 0 (never) or a positive stride (got {})", a.ode_every)};
  SweepOptions o;
  o.count = a.sweep;
  o.seed = a.seed;
  o.ode_every = a.ode_every;
  if (a.domain == "full") o.domain = SweepDomain::full;
  else if (a.domain == "walk-run") o.domain = SweepDomain::walk_run;
  else throw BadInput{fmt::format("--domain: expected full or walk-run (got '{}')", a.domain)};
  const std::filesystem::path out = a.out;
  make_output_dir(out);
  o.journal = out / "sweep-in-progress.yaml";  // left behind only if a scenario aborts the process
#ifdef WALKRUN_WITH_MPI
  std::optional<SweepReport> gathered;
  if (launched_by_mpi()) {
    gathered = mpi_sweep(o);
    if (!gathered) return 0;  // ranks other than 0: rank 0 reports and writes
  }
  const SweepReport r = gathered ? *gathered : run_sweep(o);
#else
  const SweepReport r = run_sweep(o);
#endif
  std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>> files;
  const nlohmann::json j = sweep_json(r);
  files.push_back({out / "sweep.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }});
  if (!r.failures.empty()) make_output_dir(out / "failures");
  for (const SweepFailure& f : r.failures)
    files.push_back({out / "failures" / fmt::format("seed-{}.yaml", f.seed),
                     [&f](std::ostream& s) { s << "# walkrun verify --sweep failure: " << f.reason << '\n' << f.yaml; }});
  write_files_atomically(files);
  const int internal = r.count(SweepOutcome::internal);
  std::cout << fmt::format("walkrun verify --sweep {} --seed {} --domain {}: {} ({} internal failures; {:.1f} "
                           "scenarios/s, CVODE on {}, {} process{})\n",
                           a.sweep, a.seed, a.domain, internal == 0 ? "PASS" : "FAIL", internal,
                           r.seconds > 0 ? a.sweep / r.seconds : 0.0, r.ode_checked, r.options.shards,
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
                             (out / "failures" / fmt::format("seed-{}.yaml", f.seed)).string());
  }
  return internal == 0 ? 0 : 1;
}

int run_verify(const VerifyArgs& a) {
  if (a.sweep != 0 || !a.scenario.empty()) {
    if (a.sweep != 0 && !a.scenario.empty())
      throw BadInput{"verify: expected either SCENARIO or --sweep N (got both)"};
  } else {
    throw BadInput{"verify: expected SCENARIO or --sweep N (got neither)"};
  }
  if (a.symbolic_samples < 1)
    throw BadInput{fmt::format("--symbolic-samples: expected a positive number (got {})", a.symbolic_samples)};
  if (a.sweep != 0) return run_sweep_command(a);
  const Scenario scenario = load(a.scenario);
  VerifyOptions o;
  o.symbolic_samples = a.symbolic_samples;
  const VerifyReport r = verify_scenario(scenario, o);  // an unplannable scenario throws before any output
  const std::string name = std::filesystem::path(a.scenario).filename().string();
  const std::filesystem::path out = a.out;
  make_output_dir(out);
  nlohmann::json j = verify_json(r, name);
  j["scenario_path"] = std::filesystem::absolute(a.scenario).string();  // for walkrun report
  write_files_atomically({{out / "verify.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }}});
  std::cout << verify_summary(r, name) << "  -> " << (out / "verify.json").string() << '\n';
  if (a.report) (void)run_report(a.out, a.scenario);
  return r.passed() ? 0 : 1;
}

}  // namespace

Command add_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Certify a plan and cross-check it (CVODE, SuiteSparse, GiNaC); write DIR/verify.json");
  sub->add_option("SCENARIO", args->scenario, "Scenario YAML file (docs/formats.md)");
  sub->add_option("--out", args->out, "Output directory")->required();
  sub->add_option("--sweep", args->sweep, "Verify N seeded random scenarios instead (writes DIR/sweep.json)");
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
