// walkrun simulate SCENARIO --out DIR: the whole-body simulation of thesis ch. 8 (include/walkrun/sim/).
// Writes DIR/sim.csv, DIR/sim.json (and snapshots); exit 0 when the robot did not fall, 1 when it fell, 2 on bad
// input (nothing written).
#include <fmt/core.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "walkrun/io/plan_writer.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"
#include "walkrun/sim/snapshots.h"

namespace walkrun::cli {

namespace {

struct Args {
  std::string scenario, out, robot;
  bool report = false;
  bool torque_limits = false;
  bool joint_stops = true;  // !--no-joint-stops
  bool replan = true;  // !--no-replan: the closed loop of issue 18 (the thesis' open loop with --no-replan)
  bool step_adjust = true;  // !--no-step-adjust: in the closed loop, the step adjustment of issue 18
  bool step_timing = true;  // !--no-step-timing: with step adjustment, the swing's touchdown may come earlier
  bool render = true;
  std::string stop;  // not given: the plan end + hold
  std::vector<std::string> links;  // ROLE=NAME, --link
  std::vector<std::string> pushes;  // T,FX,FY,FZ,DURATION, --push
  std::string mass_error = "0", delay = "0";  // --mass-error F, --delay S
  std::vector<std::string> floor_errors;  // K,DZ, --floor-error
  // Whether --stop and --robot were given: `--stop ''` and `--robot ''` are bad input, not the defaults.
  const CLI::Option* stop_option = nullptr;
  const CLI::Option* robot_option = nullptr;
};

/// Applies `--link ROLE=NAME` to the names the simulation finds the robot's parts by (knees, near_ground, hands and
/// shoulders take a comma-separated list).
void apply_link(RobotLinkNames& n, const std::string& spec) {
  const auto eq = spec.find('=');
  const std::string role = spec.substr(0, eq), name = eq == std::string::npos ? "" : spec.substr(eq + 1);
  const auto list = [&] {
    std::vector<std::string> out;
    for (std::size_t b = 0; b <= name.size();) {
      const std::size_t e = std::min(name.find(',', b), name.size());
      if (e > b) out.push_back(name.substr(b, e - b));
      b = e + 1;
    }
    return out;
  };
  if (eq == std::string::npos || name.empty())
    throw BadInput{"--link: expected ROLE=NAME, got '" + spec + "'"};
  if (role == "left_foot") n.left_foot = name;
  else if (role == "right_foot") n.right_foot = name;
  else if (role == "torso") n.torso = name;
  else if (role == "knees") n.knees = list();
  else if (role == "near_ground") n.near_ground = list();
  else if (role == "hands") n.hands = list();
  else if (role == "shoulders") n.shoulders = list();
  else
    throw BadInput{"--link: expected a role left_foot, right_foot, torso, knees, near_ground, hands or shoulders, got '" +
                   role + "'"};
}

/// What urdfdom reports while parsing: its parser logs through console_bridge to stderr (two lines per error,
/// "Error:   Error reading end tag.\n at line 100 in …"), which would break the one-line error message. For the
/// lifetime of the object stderr goes to a temporary file; text() is the first thing logged, on one line.
class CapturedStderr {
 public:
  CapturedStderr() : file_(std::tmpfile()) {
    std::fflush(stderr);
    saved_ = file_ != nullptr ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
  }
  CapturedStderr(const CapturedStderr&) = delete;
  CapturedStderr& operator=(const CapturedStderr&) = delete;
  ~CapturedStderr() {
    restore();
    if (file_ != nullptr) std::fclose(file_);
  }
  /// Restores stderr and writes what was logged to it (a model that loads: urdfdom's warnings, if any, are kept).
  void pass_on() {
    restore();
    if (file_ == nullptr) return;
    std::rewind(file_);
    for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) std::fputc(c, stderr);
  }
  /// Restores stderr and returns the first logged message ("" if none), whitespace collapsed.
  std::string text() {
    restore();
    if (file_ == nullptr) return "";
    std::rewind(file_);
    std::string out, word;
    for (int c = std::fgetc(file_); c != EOF && out.size() < 200; c = std::fgetc(file_)) {
      if (c == '\n' && !out.empty()) break;  // the first line: the message, not where in urdfdom it was logged
      if (std::isspace(c) != 0) {
        if (!word.empty()) out += (out.empty() ? "" : " ") + word, word.clear();
      } else if (c >= 0x20 && c < 0x7F) {
        word += static_cast<char>(c);
      }
    }
    if (!word.empty()) out += (out.empty() ? "" : " ") + word;
    if (out.rfind("Error: ", 0) == 0) out.erase(0, 7);
    return out;
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }
  std::FILE* file_;
  int saved_ = -1;
};

/// The most control ticks a simulation may take (≈ 2.8 h of simulated time at 1 kHz; sim.csv ≈ 10 GB).
constexpr double kMaxSimulationTicks = 1e7;

/// A one-line progress bar on stderr, only when stderr is a terminal.
std::function<void(double)> progress_bar() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](double f) {
    const int width = 40, filled = static_cast<int>(f * width + 0.5);
    std::fprintf(stderr, "\rsimulate [%s%s] %3d%%", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), static_cast<int>(100 * f + 0.5));
    if (f >= 1.0) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

/// `--push T,FX,FY,FZ,DURATION`: a push at plan time T ≥ 0 s of the world-frame force (FX, FY, FZ) N on the torso's
/// mass centre for DURATION > 0 s.
Push parse_push(const std::string& spec) {
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const std::size_t e = spec.find(',', b);
    parts.push_back(spec.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (parts.size() != 5) throw BadInput{"--push: expected T,FX,FY,FZ,DURATION (five numbers), got '" + spec + "'"};
  constexpr double big = std::numeric_limits<double>::max();
  Push p;
  p.start = number_option("--push", parts[0], 0.0, big, "a start time T >= 0 s in T,FX,FY,FZ,DURATION");
  for (int k = 0; k < 3; ++k)
    p.force(k) = number_option("--push", parts[static_cast<std::size_t>(k + 1)], -big, big, "finite forces (N) in T,FX,FY,FZ,DURATION");
  p.duration = number_option("--push", parts[4], 1e-9, big, "a duration > 0 s in T,FX,FY,FZ,DURATION");
  return p;
}

/// `--floor-error K,DZ`: footstep K (1 … the plan's touchdowns, checked against the plan in run()) on a floor DZ m
/// off the planned one, |DZ| ≤ kMaxFloorError.
FloorError parse_floor_error(const std::string& spec) {
  const std::size_t comma = spec.find(',');
  if (comma == std::string::npos || spec.find(',', comma + 1) != std::string::npos)
    throw BadInput{"--floor-error: expected K,DZ (a footstep and a height in m), got '" + spec + "'"};
  FloorError e;
  e.footstep = static_cast<int>(integer_option("--floor-error", spec.substr(0, comma), 1, std::numeric_limits<int>::max(),
                                               "a footstep K >= 1 in K,DZ"));
  e.dz = number_option("--floor-error", spec.substr(comma + 1), -kMaxFloorError, kMaxFloorError,
                       fmt::format("a height error DZ in [-{0}, {0}] m in K,DZ", kMaxFloorError));
  return e;
}

int run(const Args& a) {
  // Every input check comes before the first write, so bad input leaves no output behind.
  SimulationOptions o;
  if (!a.step_adjust && !a.replan)
    throw BadInput{"--no-step-adjust: expected the closed loop (no --no-replan), got --no-step-adjust with --no-replan"};
  if (!a.step_timing && !(a.replan && a.step_adjust))
    throw BadInput{"--no-step-timing: expected the closed loop with step adjustment, got --no-step-timing with " +
                   std::string(a.replan ? "--no-step-adjust" : "--no-replan")};
  if (a.replan && a.step_adjust) {
    o.step_adjustment = StepAdjustmentOptions{};
    o.step_adjustment->adapt_timing = a.step_timing;
  }
  for (const std::string& spec : a.pushes) o.pushes.push_back(parse_push(spec));
  o.mass_error = number_option("--mass-error", a.mass_error, std::nextafter(-1.0, 0.0), std::numeric_limits<double>::max(),
                               "a number > -1");
  o.delay = number_option("--delay", a.delay, 0.0, kMaxDelay,
                          fmt::format("a multiple of the {} s control period in [0, {}] s", o.control_period, kMaxDelay));
  if (!delay_in_ticks(o.delay, o.control_period))
    throw BadInput{fmt::format("--delay: expected a multiple of the {} s control period in [0, {}] s, got '{}'",
                               o.control_period, kMaxDelay, a.delay)};
  for (const std::string& spec : a.floor_errors) {
    o.floor_errors.push_back(parse_floor_error(spec));
    for (std::size_t k = 0; k + 1 < o.floor_errors.size(); ++k)
      if (o.floor_errors[k].footstep == o.floor_errors.back().footstep)
        throw BadInput{"--floor-error: expected each footstep at most once, got '" + spec + "' after '" +
                       a.floor_errors[k] + "'"};
  }
  if (a.stop_option->count() > 0)
    o.stop_time = number_option("--stop", a.stop, 0.0, std::numeric_limits<double>::max(), "a plan time >= 0 s");
  std::vector<std::string> names = {"sim.csv", "sim.json", "snapshots", "frames", "side.mp4"};
  if (a.report) names.insert(names.end(), kReportNames.begin(), kReportNames.end());
  OutputDir out(a.out, names);
  const Scenario scenario = load(a.scenario);
  const Plan plan = build_plan(plan_or_bad_input(scenario, a.scenario));
  const std::string robot_file = a.robot.empty() ? toro_urdf_path().string() : a.robot;
  const RobotModel robot =
      load_robot_for_plan(a.scenario, plan.constants(), a.robot, a.robot_option->count() > 0, a.links, o.links);
  // Each floor error against the plan, in the order given: the first one the plan's ground cannot take is named.
  const std::size_t touchdowns = plan_touchdowns(plan).size();
  for (std::size_t k = 0; k < o.floor_errors.size(); ++k) {
    if (static_cast<std::size_t>(o.floor_errors[k].footstep) > touchdowns)
      throw BadInput{fmt::format("--floor-error: expected a footstep K in [1, {}] ({}'s touchdowns in time order), got "
                                 "'{}'", touchdowns, a.scenario, a.floor_errors[k])};
    try {
      (void)simulation_ground(plan, {o.floor_errors.begin(), o.floor_errors.begin() + static_cast<std::ptrdiff_t>(k + 1)});
    } catch (const std::invalid_argument& e) {
      throw BadInput{fmt::format("--floor-error: expected a footstep on a floor of its own, got '{}' ({})",
                                 a.floor_errors[k], e.what())};
    }
  }
  const double simulated = o.settle + (o.stop_time ? *o.stop_time : plan.duration() + o.hold);
  if (const double ticks = std::ceil(simulated / o.control_period); !(ticks <= kMaxSimulationTicks))
    throw BadInput{fmt::format("{}: simulation: expected at most {:.0f} control ticks, got {:.0f} ({} s settling + {} s "
                               "of plan{} at {} Hz)",
                               o.stop_time ? std::string("--stop") : a.scenario, kMaxSimulationTicks, ticks, o.settle,
                               simulated - o.settle, o.stop_time ? " (--stop)" : " and hold", 1.0 / o.control_period)};
  o.progress = progress_bar();
  // Off by default as in the thesis (WholeBodyControllerOptions::torque_limit_scale); sim.json reports the peaks
  // against the URDF limits either way.
  if (a.torque_limits) o.controller.torque_limit_scale = 1.0;
  o.joint_stops.enabled = a.joint_stops;
  SimulationResult r;
  const auto run_simulation = [&] {
    try {
      if (a.replan) {
        Replanner replanner(scenario);
        r = simulate(robot, replanner, o);
      } else {
        r = simulate(robot, plan, o);
      }
    } catch (const std::invalid_argument& e) {
      throw BadInput{a.scenario + ": " + e.what()};
    }
  };
  // sim.csv right after the run: with rendering, while the animation's worker and ffmpeg finish beside it.
  const auto write_csv = [&] { out.write("sim.csv", [&](std::ostream& os) { write_simulation_csv(os, r); }); };
  SnapshotFiles shots;
  if (!a.render) {
    run_simulation();
    write_csv();
  } else {
    // The animation renders on AnimationWriter's worker while the simulation runs (on_frame), the strips after it.
    // Rendering is an extra: if it fails, say so, keep the numbers and drop the partial renderings; an output that
    // cannot be written (FileError, or an injected fault) fails the command with nothing written.
    std::string render_error;
    out.produce("snapshots", [&](const std::filesystem::path& staging) {
      std::unique_ptr<AnimationWriter> animation;
      try {
        animation = std::make_unique<AnimationWriter>(robot, staging);
        o.on_frame = [&](const SimulationResult& run, const PoseFrame& f) { animation->add(run, f); };
      } catch (const FileError&) {
        throw;
      } catch (const std::exception& e) {
        render_error = e.what();
      }
      run_simulation();
      write_csv();
      if (!animation) return;
      try {
        const std::vector<std::string> strips = write_strips(r, robot, plan, staging);
        shots = animation->finish();
        shots.strips = strips;
      } catch (const FileError&) {
        throw;
      } catch (const std::exception& e) {
        render_error = e.what();
      }
    });
    if (!render_error.empty()) {
      std::cerr << "walkrun simulate: no snapshots (" << out.shown(render_error) << ")\n";
      shots = {};
      for (const char* n : {"snapshots", "frames", "side.mp4"}) out.remove(n);
    }
  }
  const SimulationSummary s = summarize(r);
  const nlohmann::json j = simulation_json(r, s, a.scenario, robot_file, shots.strips, shots.animation);
  out.write_json("sim.json", j);
  ReportResult report;
  if (a.report) report = report_into(out, a.scenario);
  out.commit();
  const std::filesystem::path dir(a.out);
  const auto degrees = [](double rad) { return std::isnan(rad) ? std::string("–") : fmt::format("{:.0f}°", rad * 180.0 / M_PI); };
  std::pair<std::string, double> worst_ratio{"none", 0.0};  // the joint with the largest peak/limit ratio
  // How far a joint went past its URDF position range (with the joint stops: their compliance), and what the stops
  // carried.
  const std::string stops =
      !r.joint_stops.enabled ? std::string("no joint stops")
      : s.stop_torque_joint < 0
          ? std::string("no joint stop touched")
          : fmt::format("joint stops {} N m at most ({})",
                        s.max_stop_torque >= 10.0 ? fmt::format("{:.0f}", s.max_stop_torque)
                                                  : fmt::format("{:.2g}", s.max_stop_torque),
                        r.joint_names[static_cast<std::size_t>(s.stop_torque_joint)]);
  const std::string beyond_range =
      s.beyond_joint_range_joint < 0
          ? std::string("every joint within its URDF range")
          : fmt::format("{} {} rad past its URDF range", r.joint_names[static_cast<std::size_t>(s.beyond_joint_range_joint)],
                        s.max_beyond_joint_range >= 0.01 ? fmt::format("{:.2f}", s.max_beyond_joint_range)
                                                          : fmt::format("{:.1e}", s.max_beyond_joint_range));
  for (std::size_t i = 0; i < s.peak_torque_ratio.size(); ++i)
    if (s.peak_torque_ratio[i] > worst_ratio.second) worst_ratio = {r.joint_names[i], s.peak_torque_ratio[i]};
  std::cout << fmt::format(
      "walkrun simulate: {} after {:.2f} s of {:.2f} s; RMS DCM {:.1f}/{:.1f}/{:.1f} mm, CoM {:.1f}/{:.1f}/{:.1f} mm, "
      "VRP {:.1f}/{:.1f}/{:.1f} mm, heading {:.2f}°, torso tilt {:.1f}° max, top speed {:.2f} m/s (plan {:.2f}); stance knee {} walking, "
      "{} running; peak torque {:.2f} × limit ({}); {}; {}; hands {:.2f} m below the shoulders at the highest; "
      "real-time factor {:.2f}; QP median {:.1f} µs, tick median {:.1f} µs, {} QP failures -> {}\n",
      r.fell ? "FELL (" + r.fall_reason + ")" : std::string("did not fall"), r.ticks.empty() ? 0.0 : r.ticks.back().t,
      plan.duration(), s.rms_dcm_mm.x(), s.rms_dcm_mm.y(), s.rms_dcm_mm.z(), s.rms_com_mm.x(), s.rms_com_mm.y(),
      s.rms_com_mm.z(), s.rms_vrp_mm.x(), s.rms_vrp_mm.y(), s.rms_vrp_mm.z(), s.rms_heading_deg, s.max_torso_tilt_deg, s.sim_top_speed, s.ref_top_speed,
      degrees(s.max_walk_knee_flexion), degrees(s.max_run_knee_flexion), worst_ratio.second,
      worst_ratio.first, beyond_range, stops, -s.max_hand_above_shoulder, r.realtime_factor(),
      s.qp_median_us,
      s.tick_median_us, r.qp_failures, (dir / "sim.json").string());
  if (a.report) print_report(report, dir);
  return r.fell ? 1 : 0;
}

}  // namespace

RobotModel load_robot(const std::string& file, bool given, const std::vector<std::string>& link_specs,
                      RobotLinkNames& links) {
  if (given && file.empty()) throw BadInput{"--robot: expected a URDF file, got ''"};
  const std::string robot_file = file.empty() ? toro_urdf_path().string() : file;
  {
    // Named once, here (load_robot_model's own message names the file as well).
    std::error_code ec;
    if (std::filesystem::is_directory(robot_file, ec)) throw BadInput{robot_file + ": expected a URDF file, got a directory"};
    if (const std::ifstream probe(robot_file); !probe)
      throw BadInput{robot_file + ": cannot open the URDF file (" + std::strerror(errno) + ")"};
  }
  for (const std::string& l : link_specs) apply_link(links, l);
  RobotModel robot;
  try {
    CapturedStderr urdfdom;
    try {
      robot = load_robot_model(robot_file, links);
      urdfdom.pass_on();
    } catch (const std::invalid_argument& e) {
      const std::string said = urdfdom.text();
      throw std::invalid_argument(said.empty() ? std::string(e.what()) : std::string(e.what()) + " (urdfdom: " + said + ")");
    }
    check_link_names(robot, links);
  } catch (const std::invalid_argument& e) {
    throw BadInput{robot_file + ": " + e.what()};
  }
  return robot;
}

RobotModel load_robot_for_plan(const std::string& scenario, const PlanConstants& constants, const std::string& file,
                               bool given, const std::vector<std::string>& link_specs, RobotLinkNames& links) {
  RobotModel robot = load_robot(file, given, link_specs, links);
  try {
    check_robot_matches_plan(robot, links, constants);
  } catch (const std::invalid_argument& e) {
    throw BadInput{scenario + " against " + (file.empty() ? toro_urdf_path().string() : file) + ": " + e.what()};
  }
  return robot;
}

Command add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate a Toro-like humanoid following the plan (Simbody, whole-body QP controller, thesis ch. 7-8)");
  sub->add_option("SCENARIO", args->scenario, "Scenario YAML file")->required();
  sub->add_option("--out", args->out, "Output directory (sim.csv, sim.json, snapshots/)")->required();
  args->robot_option = sub->add_option("--robot", args->robot, "URDF of the robot (default: the shipped toro.urdf)");
  sub->add_option("--link", args->links,
                  "ROLE=NAME: the URDF's name for left_foot, right_foot, torso, knees, near_ground, hands or shoulders (lists "
                  "comma-separated; default: the shipped toro.urdf's); repeatable");
  args->stop_option = sub->add_option("--stop", args->stop, "Stop at this plan time (s) instead of the plan end + 0.5 s");
  sub->add_option("--push", args->pushes,
                  "T,FX,FY,FZ,DURATION: push the torso's mass centre with the world-frame force (FX, FY, FZ) N from plan "
                  "time T s for DURATION s; repeatable");
  sub->add_option("--mass-error", args->mass_error,
                  "F: the simulated robot's link masses and inertias x (1 + F), F > -1; the plan and the controller keep "
                  "the nominal model");
  sub->add_option("--floor-error", args->floor_errors,
                  fmt::format("K,DZ: the floor under footstep K (the plan's K-th touchdown in time order, from 1) is DZ m "
                              "higher than planned, |DZ| <= {}; every foothold then stands on a stone; repeatable",
                              kMaxFloorError));
  sub->add_option("--delay", args->delay,
                  fmt::format("S: the controller reads the state measured S s late (a multiple of the {} s control "
                              "period, <= {} s)", SimulationOptions{}.control_period, kMaxDelay));
  sub->add_flag("--report", args->report, "Also write DIR/report.html and DIR/report.pdf");
  sub->add_flag("!--no-render", args->render, "Skip the OSMesa snapshots and the animation");
  sub->add_flag("!--no-replan", args->replan,
                "Open loop, as in the thesis: follow the plan as planned. By default the reference is replanned from the "
                "measured CoM state at every touchdown and when the DCM error exceeds 1 cm (closed loop, issue 18)");
  sub->add_flag("!--no-step-adjust", args->step_adjust,
                "Closed loop without step adjustment. By default the landing footstep moves by the DCM error predicted "
                "at its touchdown in walking single supports (issue 18; docs/replanning.md)");
  sub->add_flag("!--no-step-timing", args->step_timing,
                "Step adjustment without step timing. By default a swing whose footstep is held by a kinematic limit "
                "lands earlier, when that leaves less DCM error at its touchdown (docs/replanning.md)");
  sub->add_flag("!--no-joint-stops", args->joint_stops,
                "No mechanical joint stops: the joints may turn past their URDF position ranges. By default a compliant "
                "stop at each range's bounds resists them (docs/simulation.md, \"Joint ranges and stops\")");
  sub->add_flag("--torque-limits", args->torque_limits,
                "Enforce the URDF torque limits in the QP (the thesis disabled them, ch. 8; so does the default)");
  return {sub, [args] { return run(*args); }};
}

}  // namespace walkrun::cli
