// walkrun — command-line interface. Exit status: 0 success, 2 bad input (nothing written), 1 other failure.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <string>

#include "walkrun/core/planner.h"
#include "walkrun/io/plan_writer.h"
#include "walkrun/io/scenario_yaml.h"

namespace {

constexpr int kBadInput = 2;

/// A bad-input error already formatted as `FILE: FIELD: what is wrong (got X)`.
struct BadInput {
  std::string message;
};

walkrun::Scenario load(const std::string& file) {
  try {
    return walkrun::load_scenario(file);
  } catch (const walkrun::FileError& e) {
    throw BadInput{file + ": " + e.what()};
  } catch (const walkrun::ScenarioError& e) {
    throw BadInput{file + ": " + e.what()};
  }
}

int run_plan(const std::string& scenario_file, const std::filesystem::path& out_dir, double dt) {
  // Every input check comes before the first write, so bad input leaves no output behind.
  if (!(std::isfinite(dt) && dt >= 1e-6 && dt <= 10.0))
    throw BadInput{fmt::format("--dt: expected a time step in [1e-06, 10] s (got {})", dt)};
  const walkrun::Scenario scenario = load(scenario_file);
  // A valid scenario may still be unplannable (an unreachable apex, a pulling leg force): the planner's
  // std::invalid_argument names the sequence and stance, and it is bad input too.
  const walkrun::PlanStages stages = [&] {
    try {
      return walkrun::plan_stages(scenario);
    } catch (const std::invalid_argument& e) {
      throw BadInput{scenario_file + ": " + e.what()};
    }
  }();
  const walkrun::Plan plan = walkrun::build_plan(stages);
  nlohmann::json json = walkrun::plan_json(plan);
  json["global_system"] = walkrun::global_system_json(stages.system, stages.solution);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir.string() + ": cannot create directory (" + ec.message() + ")");
  walkrun::write_files_atomically({
      {out_dir / "trajectory.csv", [&](std::ostream& o) { walkrun::write_trajectory_csv(plan, dt, o); }},
      {out_dir / "plan.json", [&](std::ostream& o) { o << json.dump(2) << '\n'; }},
  });
  std::cout << "walkrun plan: " << plan.phases().size() << " phases, " << plan.duration() << " s -> "
            << (out_dir / "trajectory.csv").string() << ", " << (out_dir / "plan.json").string() << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walkrun: plans, verifies and simulates humanoid walking, running and the transitions between them"};
  app.set_version_flag("--version", std::string("walkrun ") + WALKRUN_VERSION + " (" + WALKRUN_GIT_REVISION + ")");
  app.require_subcommand(1);

  std::string scenario_file;
  std::string out_dir;
  double dt = 0.001;
  CLI::App* plan = app.add_subcommand("plan", "Plan a scenario; write DIR/trajectory.csv and DIR/plan.json");
  plan->add_option("SCENARIO", scenario_file, "Scenario YAML file (docs/formats.md)")->required();
  plan->add_option("--out", out_dir, "Output directory")->required();
  plan->add_option("--dt", dt, "Sample period of trajectory.csv (s)")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    if (*plan) return run_plan(scenario_file, out_dir, dt);
  } catch (const BadInput& e) {
    std::cerr << "error: " << e.message << '\n';
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 1;
}
