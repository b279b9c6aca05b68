#pragma once
// The subcommands of build/bin/walkrun. Each adds itself to the CLI11 app and returns the function that runs it
// once parsed. Exit status: 0 success, 1 a check that does not hold or a fall, 2 bad input (nothing written),
// 3 internal error.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

#include "walkrun/core/planner.h"
#include "walkrun/core/scenario.h"

namespace walkrun::cli {

constexpr int kBadInput = 2;
constexpr int kInternalError = 3;

/// A bad-input error already formatted as `FILE: FIELD: what is wrong (got X)`; main prints it and exits 2.
struct BadInput {
  std::string message;
};

/// A registered subcommand: its CLI11 app and what to run when it was given.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Creates an output directory (and its parents).
/// @throws std::runtime_error naming the directory if it cannot be created
void make_output_dir(const std::filesystem::path& dir);

/// Loads and validates a scenario file; any problem becomes BadInput naming the file.
[[nodiscard]] Scenario load(const std::string& file);
/// Plans a loaded scenario; an unplannable one (PlanningError) becomes BadInput.
[[nodiscard]] PlanStages plan_or_bad_input(const Scenario& scenario, const std::string& file);

Command add_plan_command(CLI::App& app);
Command add_verify_command(CLI::App& app);
Command add_scale_command(CLI::App& app);
Command add_report_command(CLI::App& app);
Command add_simulate_command(CLI::App& app);
/// Writes DIR/report.html + DIR/report.pdf (scenario: re-planned; "" = the one recorded in DIR).
int run_report(const std::string& dir, const std::string& scenario);

}  // namespace walkrun::cli
