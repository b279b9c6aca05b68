// walkrun — command-line interface. Exit status: 0 success, 2 bad input (nothing written), 1 other failure.
#include <iostream>
#include <vector>

#include "commands.h"
#include "walkrun/io/scenario_yaml.h"

namespace walkrun::cli {

void make_output_dir(const std::filesystem::path& d) {
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw std::runtime_error(d.string() + ": cannot create directory (" + ec.message() + ")");
}

Scenario load(const std::string& file) {
  try {
    return load_scenario(file);
  } catch (const FileError& e) {
    throw BadInput{file + ": " + e.what()};
  } catch (const ScenarioError& e) {
    throw BadInput{file + ": " + e.what()};
  }
}

PlanStages plan_or_bad_input(const Scenario& scenario, const std::string& file) {
  // A valid scenario may still be unplannable (an unreachable apex, a pulling leg force): the planner's
  // std::invalid_argument names the sequence and stance, and it is bad input too.
  try {
    return plan_stages(scenario);
  } catch (const std::invalid_argument& e) {
    throw BadInput{file + ": " + e.what()};
  }
}

}  // namespace walkrun::cli

int main(int argc, char** argv) {
  using namespace walkrun::cli;
  CLI::App app{"walkrun: plans, verifies and simulates humanoid walking, running and the transitions between them"};
  app.set_version_flag("--version", std::string("walkrun ") + WALKRUN_VERSION + " (" + WALKRUN_GIT_REVISION + ")");
  app.require_subcommand(1);
  const std::vector<Command> commands = {add_plan_command(app), add_verify_command(app), add_scale_command(app),
                                         add_report_command(app), add_simulate_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const BadInput& e) {
    std::cerr << "error: " << e.message << '\n';
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 1;
}
