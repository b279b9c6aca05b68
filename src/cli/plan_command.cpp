// walkrun plan SCENARIO --out DIR [--dt 0.001]: trajectory.csv and plan.json (docs/formats.md).
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <iostream>
#include <memory>

#include "commands.h"
#include "walkrun/io/plan_writer.h"

namespace walkrun::cli {

namespace {

struct PlanArgs {
  std::string scenario;
  std::string out;
  double dt = 0.001;
  bool report = false;
};

int run_plan(const PlanArgs& a) {
  // Every input check comes before the first write, so bad input leaves no output behind.
  if (!(std::isfinite(a.dt) && a.dt >= 1e-6 && a.dt <= 10.0))
    throw BadInput{fmt::format("--dt: expected a time step in [1e-06, 10] s (got {})", a.dt)};
  const Scenario scenario = load(a.scenario);
  const PlanStages stages = plan_or_bad_input(scenario, a.scenario);
  const Plan plan = build_plan(stages);
  nlohmann::json json = plan_json(plan);
  json["global_system"] = global_system_json(stages.system, stages.solution);
  json["scenario"] = std::filesystem::absolute(a.scenario).string();  // for walkrun report
  const std::filesystem::path out_dir = a.out;
  make_output_dir(out_dir);
  write_files_atomically({
      {out_dir / "trajectory.csv", [&](std::ostream& o) { write_trajectory_csv(plan, a.dt, o); }},
      {out_dir / "plan.json", [&](std::ostream& o) { o << json.dump(2) << '\n'; }},
  });
  std::cout << "walkrun plan: " << plan.phases().size() << " phases, " << plan.duration() << " s -> "
            << (out_dir / "trajectory.csv").string() << ", " << (out_dir / "plan.json").string() << '\n';
  if (a.report) return run_report(a.out, a.scenario);
  return 0;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a scenario; write DIR/trajectory.csv and DIR/plan.json");
  sub->add_option("SCENARIO", args->scenario, "Scenario YAML file (docs/formats.md)")->required();
  sub->add_option("--out", args->out, "Output directory")->required();
  sub->add_option("--dt", args->dt, "Sample period of trajectory.csv (s)")->capture_default_str();
  sub->add_flag("--report", args->report, "Also write DIR/report.html and DIR/report.pdf");
  return {sub, [args] { return run_plan(*args); }};
}

}  // namespace walkrun::cli
