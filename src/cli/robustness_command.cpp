// walkrun robustness SCENARIO --out DIR: robustness scans (issue 18, item 5; include/walkrun/sim/robustness.h) —
// per phase class, direction and mode the largest survived push, by bisection; DIR/robustness.json. Under mpirun the
// jobs are sharded over the ranks (job k on rank k mod P) and rank 0 gathers and writes. Exit status 0 when the scan
// ran (falls are its data), 2 on bad input (nothing written).
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "commands.h"
#include "mpi_support.h"
#include "walkrun/sim/robustness.h"
#include "walkrun/sim/simulation.h"

namespace walkrun::cli {

namespace {

struct Args {
  std::string scenario, out, robot;
  std::vector<std::string> links;
  std::string directions = "8";
  std::string phases;  // not given: every phase class the plan has
  std::string modes = "open,adjust";
  std::string duration = "0.1";
  std::string max_force, tolerance;  // not given: 1.0 m g and 0.02 m g
  std::string window = "end";
  std::string stop_ratio;  // not given: falls only
  bool confirm = true;
  const CLI::Option* phases_option = nullptr;  // `--phases ''` is bad input, not the default
  const CLI::Option* max_force_option = nullptr;
  const CLI::Option* tolerance_option = nullptr;
  const CLI::Option* robot_option = nullptr;
  const CLI::Option* stop_ratio_option = nullptr;
};

/// The largest survived force of a cell of robustness.json in m g, as the summary table shows it.
std::string shown_force(const nlohmann::json& cell) {
  if (cell.at("unpushed_fell").get<bool>()) return "falls unpushed";
  const double mg = cell.at("largest_survived_mg").get<double>();
  return fmt::format("{}{:.2f}{}", cell.at("survived_max").get<bool>() ? "≥ " : "", mg,
                     cell.at("late_fall").get<bool>() ? " (late)" : "");
}

/// Per phase class a table direction × mode of the largest survived force (m g).
void print_summary(const nlohmann::json& doc, std::ostream& os) {
  for (const nlohmann::json& phase : doc.at("phases")) {
    const std::string name = phase.at("phase");
    os << fmt::format("  {} (push at {:.3f} s, reference foot {}):\n", name, phase.at("push_t").get<double>(),
                      phase.at("reference_foot").get<std::string>());
    std::string head = fmt::format("    {:>7}  {:<17}", "angle", "direction");
    for (const nlohmann::json& m : doc.at("modes")) head += fmt::format("  {:>22}", m.get<std::string>() + " (m g)");
    os << head << '\n';
    for (int k = 0; k < doc.at("push").at("directions").get<int>(); ++k) {
      std::string row;
      for (const nlohmann::json& m : doc.at("modes"))
        for (const nlohmann::json& c : doc.at("cells"))
          if (c.at("phase") == name && c.at("mode") == m && c.at("direction") == k) {
            if (row.empty()) row = fmt::format("    {:>6.1f}°  {:<17}", c.at("angle_deg").get<double>(), c.at("label").get<std::string>());
            row += fmt::format("  {:>22}", shown_force(c));
          }
      os << row << '\n';
    }
  }
}

/// Runs the jobs k ≡ shard (mod shards) and returns their cells (robustness_cell_json) as one JSON array.
nlohmann::json run_shard(const std::vector<RobustnessJob>& jobs, int shard, int shards, const RobotModel& robot,
                      const Plan& plan, Replanner* replanner, const RobustnessOptions& o) {
  nlohmann::json cells = nlohmann::json::array();
  const double weight = plan.constants().mass * plan.constants().gravity;
  for (const RobustnessJob& job : jobs) {
    if (static_cast<int>(job.index % static_cast<std::size_t>(shards)) != shard) continue;
    const RobustnessCell cell = run_robustness_job(robot, plan, replanner, job, o);
    cells.push_back(robustness_cell_json(cell, weight));
    const nlohmann::json& c = cells.back();
    std::cerr << fmt::format("walkrun robustness: job {}/{} ({}, {}, {:.1f}°{}): {} m g in {} simulations, {:.1f} s\n",
                             job.index + 1, jobs.size(), to_string(job.phase), to_string(job.mode),
                             c.at("angle_deg").get<double>(), cell.label.empty() ? "" : " " + cell.label,
                             shown_force(c), cell.simulations(), c.at("wall_s").get<double>());
  }
  return cells;
}

int run(const Args& a) {
  // Every input check comes before the first simulation and the first write: bad input leaves nothing behind.
  RobustnessOptions o;
  o.directions = static_cast<int>(integer_option("--directions", a.directions, 1, 360, "an integer in [1, 360]"));
  try {
    o.modes = parse_control_modes(a.modes);
  } catch (const std::invalid_argument& e) {
    throw BadInput{std::string("--modes: ") + e.what()};
  }
  std::optional<std::vector<PushPhase>> phases;
  if (a.phases_option->count() > 0) {
    try {
      phases = parse_push_phases(a.phases);
    } catch (const std::invalid_argument& e) {
      throw BadInput{std::string("--phases: ") + e.what()};
    }
  }
  o.duration = number_option("--duration", a.duration, 1e-3, 10.0, "a push duration in [0.001, 10] s");
  if (a.window != "end") o.window = number_option("--window", a.window, 0.0, 1e4, "end or a time in [0, 10000] s");
  o.confirm_to_end = a.confirm;
  if (a.stop_ratio_option->count() > 0)
    o.max_stop_torque_ratio = number_option("--max-stop-torque", a.stop_ratio, 1e-6, 1e6, "a ratio in [1e-6, 1e6]");
  constexpr double big = std::numeric_limits<double>::max(), tiny = std::numeric_limits<double>::min();
  if (a.max_force_option->count() > 0) o.max_force = number_option("--max-force", a.max_force, tiny, big, "a positive force in N");
  OutputDir out(a.out, {"robustness.json"});
  const Scenario scenario = load(a.scenario);
  const Plan plan = build_plan(plan_or_bad_input(scenario, a.scenario));
  const std::string robot_file = a.robot.empty() ? toro_urdf_path().string() : a.robot;
  const RobotModel robot = load_robot_for_plan(a.scenario, plan.constants(), a.robot, a.robot_option->count() > 0,
                                               a.links, o.simulation.links);
  // The phase classes: the given ones, each of which the plan must have; else every one it has.
  std::vector<PushInstant> instants;
  std::string has;
  for (PushPhase p : kPushPhases)
    if (const std::optional<PushInstant> i = push_instant(plan, p, o.simulation.control_period)) {
      has += (has.empty() ? "" : ", ") + std::string(to_string(p));
      instants.push_back(*i);
    }
  if (instants.empty()) throw BadInput{a.scenario + ": robustness: expected a plan with a walking single support, "
                                                    "walking double support, running stance or flight, got none"};
  if (phases) {  // in the order given
    std::vector<PushInstant> given;
    for (PushPhase p : *phases) {
      const auto it = std::find_if(instants.begin(), instants.end(), [p](const PushInstant& i) { return i.phase == p; });
      if (it == instants.end())
        throw BadInput{fmt::format("--phases: expected phase classes that {}'s plan has ({}), got '{}' ({} has none)",
                                   a.scenario, has, a.phases, to_string(p))};
      given.push_back(*it);
    }
    instants = given;
  }
  o.phases.clear();
  for (const PushInstant& i : instants) o.phases.push_back(i.phase);
  if (a.tolerance_option->count() > 0) {  // at most the maximum force, which may be the plan's m g
    const double max_force = robustness_bounds(plan.constants(), o).first;
    o.tolerance = number_option("--tolerance", a.tolerance, tiny, max_force,
                                fmt::format("a positive force in N, at most the maximum force {:.6g} N", max_force));
  }
  const std::pair<double, double> bounds = robustness_bounds(plan.constants(), o);
  std::optional<Replanner> replanner;
  if (std::any_of(o.modes.begin(), o.modes.end(), [](ControlMode m) { return m != ControlMode::open_loop; })) {
    try {
      replanner.emplace(scenario);
    } catch (const PlanningError& e) {
      throw BadInput{a.scenario + ": replanning: " + e.what()};
    } catch (const std::invalid_argument& e) {
      throw BadInput{a.scenario + ": replanning: " + e.what()};
    }
  }
  const std::vector<RobustnessJob> jobs = robustness_jobs(o);
  const auto wall0 = std::chrono::steady_clock::now();
  Replanner* rp = replanner ? &*replanner : nullptr;

  int processes = 1;
  const std::optional<std::vector<nlohmann::json>> gathered = run_sharded(
      [&](int shard, int shards) { return run_shard(jobs, shard, shards, robot, plan, rp, o); }, "job", processes);
  if (!gathered) return 0;  // rank 0 writes and reports
  const std::vector<nlohmann::json>& cells = *gathered;

  RobustnessHeader h;
  h.scenario = a.scenario;
  h.scenario_path = std::filesystem::absolute(a.scenario).string();  // for walkrun report
  h.robot = robot_file;
  h.scenario_hash = plan.constants().scenario_hash;
  h.mass = plan.constants().mass;
  h.gravity = plan.constants().gravity;
  h.plan_duration = plan.duration();
  h.hold = o.simulation.hold;
  h.options = o;
  std::tie(h.max_force, h.tolerance) = bounds;
  h.instants = instants;
  h.processes = processes;
  h.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const nlohmann::json doc = robustness_json(h, cells);
  out.write_json("robustness.json", doc);
  out.commit();
  std::cout << fmt::format("walkrun robustness: {} jobs, {} simulations in {:.1f} s on {} process{} -> {}\n",
                           jobs.size(), doc.at("simulations").get<long long>(), h.wall_seconds, processes,
                           processes == 1 ? "" : "es", (std::filesystem::path(a.out) / "robustness.json").string());
  std::cout << fmt::format("  largest push of {} s on the torso's mass centre survived to {} (m g = {:.1f} N; "
                           "bisection on [0, {:.2f}] m g to {:.3f} m g; (late): fell after the window, bisected again)\n",
                           o.duration,
                           std::isfinite(o.window) ? fmt::format("{} s after the push{}", o.window,
                                                                 o.confirm_to_end ? ", confirmed to the plan end" : "")
                                                   : std::string("the plan end + hold"),
                           h.mass * h.gravity, h.max_force / (h.mass * h.gravity), h.tolerance / (h.mass * h.gravity));
  print_summary(doc, std::cout);
  return 0;
}

}  // namespace

Command add_robustness_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "robustness", "Largest survived push per phase class, direction and mode, by bisection; write DIR/robustness.json");
  sub->add_option("SCENARIO", args->scenario, "Scenario YAML file")->required();
  sub->add_option("--out", args->out, "Output directory (robustness.json)")->required();
  sub->add_option("--directions", args->directions, "Horizontal directions D: 360°·k/D in the heading frame, 0 forward")
      ->capture_default_str();
  args->phases_option = sub->add_option(
      "--phases", args->phases,
      "Phase classes: walk_single_support, walk_double_support, run_stance, run_flight (default: those the plan has)");
  sub->add_option("--modes", args->modes, "of open (open loop), replan (closed loop, footsteps as planned) and adjust (closed loop with step "
                  "adjustment, walkrun simulate's default)")->capture_default_str();
  sub->add_option("--duration", args->duration, "Push duration (s)")->capture_default_str();
  args->max_force_option = sub->add_option("--max-force", args->max_force, "Bisection upper bound (N; default 1.0 m g)");
  args->tolerance_option = sub->add_option("--tolerance", args->tolerance, "Bisection tolerance (N; default 0.02 m g)");
  sub->add_option("--window", args->window,
                  "end, or the bisection's runs stop this long after the push (s): survivals are confirmed to the end")
      ->capture_default_str();
  args->stop_ratio_option = sub->add_option(
      "--max-stop-torque", args->stop_ratio,
      "R: survival also asks every joint stop to carry at most R x its joint's URDF effort (default: falls only)");
  sub->add_flag("!--no-confirm", args->confirm,
                "Skip simulating each largest survived push to the plan end (the check for falls after the window)");
  args->robot_option = sub->add_option("--robot", args->robot, "URDF of the robot (default: the shipped toro.urdf)");
  sub->add_option("--link", args->links, "ROLE=NAME, as walkrun simulate --link; repeatable");
  return {sub, [args] { return run(*args); }};
}

}  // namespace walkrun::cli
