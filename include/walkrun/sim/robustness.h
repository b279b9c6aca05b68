#pragma once
/// @file
/// Robustness scans (issue 18, item 5; docs/simulation.md, "Robustness scans"): for a phase class of the plan and a
/// horizontal direction, the largest push on the torso's mass centre of a given duration that the simulated robot
/// survives, found by bisection on the force — open loop (simulate(model, plan, options)) and with replanning
/// (simulate(model, replanner, options)).
///
/// **Push instants.** One representative instant per phase class, the middle of one phase of the plan
/// (push_instant()): the second walking single support (the first step starts from rest), the walking double
/// support after it, the second running stance (the first is the walk-to-run stance) and the flight after it.
///
/// **Directions.** Angle θ in the robot's heading frame at the push time (the controller's torso heading,
/// torso_heading()): 0 forward, 90° to the left, counter-clockwise seen from above; D directions at θ = 360°·k/D.
/// Outward and inward are relative to the instant's reference foot (PushInstant::reference_foot): outward is the
/// reference foot's side. In a single support that is the opposite of IHMC's push-recovery tests, which name a push
/// from the swinging foot (their "inward push in swing" is toward the stance foot's side: walkrun's outward;
/// docs/simulation.md, "Directions").
///
/// **Survival.** A run survives when SimulationResult::fell is false at its end, the plan end + hold: near the
/// threshold falls come late (measured on thesis.yaml up to 4.5 s after the push), so by default every run goes to
/// the end. A `window` stops the bisection's runs that long after the push ends (SimulationOptions::stop_time) to
/// save time: a fall before the stop is a fall of the whole run too (the run to the end is the same simulation up
/// to the stop), but a survived window is provisional. So the largest force that survived its window is simulated
/// to the end (RobustnessOptions::confirm_to_end); if it falls there (a late fall) the bisection is repeated below
/// it with runs to the end (bisect_with_window()). The bisection assumes that survival is monotone in the force
/// (every force below a survived one is survived): each probe is one simulation, and a non-monotone survival is not
/// detected by it.
///
/// No MPI here: the CLI (`walkrun robustness`, src/cli/robustness_command.cpp) shards robustness_jobs() over ranks.

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "walkrun/core/plan.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/scenario.h"
#include "walkrun/sim/contact.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/simulation.h"

namespace walkrun {

/// The phase classes a push is applied in.
enum class PushPhase { walk_single_support, walk_double_support, run_stance, run_flight };

/// Every phase class, in the order of the scan and of robustness.json.
inline constexpr std::array<PushPhase, 4> kPushPhases = {PushPhase::walk_single_support, PushPhase::walk_double_support,
                                                         PushPhase::run_stance, PushPhase::run_flight};

/// "walk_single_support", "walk_double_support", "run_stance" or "run_flight".
[[nodiscard]] const char* to_string(PushPhase p);

/// A comma-separated list of distinct phase class names (to_string()), e.g. "walk_single_support,run_flight".
/// @throws std::invalid_argument "expected a comma-separated list of distinct phase classes (…), got '…'"
[[nodiscard]] std::vector<PushPhase> parse_push_phases(const std::string& list);

/// Open loop (simulate(model, plan, options)), with replanning alone (simulate(model, replanner, options) without
/// SimulationOptions::step_adjustment), or with replanning and step adjustment (the closed loop `walkrun simulate`
/// runs by default).
enum class ControlMode { open_loop, replan, step_adjust };

/// "open", "replan" or "adjust".
[[nodiscard]] const char* to_string(ControlMode m);

/// A comma-separated list of distinct modes, of "open", "replan" and "adjust".
/// @throws std::invalid_argument "expected a comma-separated list of distinct modes open, replan, adjust, got '…'"
[[nodiscard]] std::vector<ControlMode> parse_control_modes(const std::string& list);

/// The representative push instant of a phase class in a plan.
struct PushInstant {
  PushPhase phase = PushPhase::walk_single_support;
  std::size_t phase_index = 0;  ///< index into Plan::phases() of the phase pushed in
  double t0 = 0.0, t1 = 0.0;    ///< that phase's start and end (s, plan time)
  double time = 0.0;            ///< push start (s, plan time): the middle of that phase, on a control tick
  /// The robot's heading at `time` (rad about +z; torso_heading() of the plan's state): direction θ = 0.
  double heading = 0.0;
  /// The foot "outward" and "inward" refer to: the support foot of a single support or stance; in a double support
  /// the foot of the single support that follows (the one the weight moves onto); in a flight the foot of the next
  /// stance (the one that lands).
  Foot reference_foot = Foot::left;
};

/// The push instant of `phase` in `plan` (see the file comment): the middle of
/// - walk_single_support: the second walking single support in plan order (the first when there is only one);
/// - walk_double_support: the first walking double support after that single support that is followed by a
///   walking single support (not the transfer to standing at the end);
/// - run_stance: the second running stance in plan order (the first when there is only one);
/// - run_flight: the first flight after that stance.
/// nullopt when the plan has no such phase (e.g. no running in a walk).
/// @param tick the control period (s): the middle is rounded to a multiple of it, so that the push starts on a
///        control tick and lasts a whole number of them (Push is held from tick to tick)
/// @throws std::invalid_argument if tick is not positive and finite
[[nodiscard]] std::optional<PushInstant> push_instant(const Plan& plan, PushPhase phase, double tick = 1e-3);

/// The direction's label relative to the reference foot for angles that are multiples of 45° (θ in rad, heading
/// frame): "forward", "forward-outward", "outward", "backward-outward", "backward", "backward-inward", "inward",
/// "forward-inward"; "" for other angles.
[[nodiscard]] std::string direction_label(double angle, Foot reference_foot);

/// A horizontal push of `force` newtons at angle θ (rad, heading frame of `instant`) from instant.time for
/// `duration` seconds: Push::force = force · (cos(ψ + θ), sin(ψ + θ), 0), ψ = instant.heading.
[[nodiscard]] Push heading_frame_push(const PushInstant& instant, double angle, double force, double duration);

/// One simulation of a scan: the force it pushed with and whether the robot survived.
struct PushProbe {
  double force = 0.0;         ///< |F| (N)
  bool survived = false;      ///< SimulationResult::fell was false at the end of the run
  double fell_at = 0.0;       ///< plan time of the fall (s), when not survived (and not failed)
  std::string fall_reason;    ///< SimulationResult::fall_reason, when not survived; the exception's message if failed
  /// simulate() threw (Simbody's integrator could not advance, once in the thesis scan, in a pushed run): the run
  /// did not get to its end and counts as a fall, at an unknown time
  bool failed = false;
  double stop_time = 0.0;     ///< the run's SimulationOptions::stop_time (plan time, s)
  double wall_seconds = 0.0;  ///< the simulation's wall time (s)
  /// The joint stops' largest |torque| over the run (N m; SimulationSummary::max_stop_torque) and its joint (empty
  /// when no stop carried any, or the run failed): how hard a survived recovery leaned on the robot's mechanical
  /// stops, which survival does not bound.
  double max_stop_torque = 0.0;
  std::string stop_torque_joint;
};

/// What a bisection found. `largest_survived` and `smallest_fallen` are forces that were simulated (or 0 when
/// nothing was survived); under the monotonicity assumption the threshold lies between them.
struct BisectionResult {
  double largest_survived = 0.0;           ///< F* (N): the largest force a probe survived; 0 when none did
  std::optional<double> smallest_fallen;   ///< the smallest force a probe fell at (N); none when max survived
  bool survived_max = false;               ///< the maximum force was survived: F* = max is a lower bound only
  bool unpushed_fell = false;              ///< no probe was survived, nor the unpushed run (F = 0): no F* at all
  std::vector<PushProbe> probes;           ///< every simulation, in the order run
  [[nodiscard]] int evaluations() const { return static_cast<int>(probes.size()); }
};

/// Bisection for the largest survivable force in [0, max_force], assuming survival monotone in the force. Probes
/// the middle of [lo, hi] (lo = 0 survived, hi = max_force fallen, both assumed) until hi − lo ≤ tolerance: that
/// takes ⌈log₂(max_force / tolerance)⌉ probes. Then, only if no probe fell, max_force itself (survived: F* = max,
/// survived_max) — unless `max_known_to_fall`; only if no probe was survived, F = 0 (fallen: unpushed_fell). So when
/// both are set, smallest_fallen − largest_survived ≤ tolerance.
/// @param probe simulates one force (N) and says whether it was survived (PushProbe::force is set to the force)
/// @param max_known_to_fall max_force was seen to fall already (it is then smallest_fallen unless a probe falls lower)
/// @throws std::invalid_argument if max_force or tolerance is not positive and finite
[[nodiscard]] BisectionResult bisect_largest_survived(const std::function<PushProbe(double force)>& probe,
                                                      double max_force, double tolerance,
                                                      bool max_known_to_fall = false);

/// What bisect_with_window() found.
struct WindowedBisection {
  /// F* (largest_survived), the smallest fallen force and the flags; its probes are every simulation in the order
  /// run (the windowed bisection, the confirmation, after a late fall the bisection to the end).
  BisectionResult result;
  /// The windowed F* fell after the window (in its confirmation to the end): result is the bisection on [0, that
  /// F*] with runs to the end.
  bool late_fall = false;
  /// F* was simulated to the end (the confirmation, or a stop time that already is the end, or F* = none because
  /// the unpushed run fell in the window); false: F* survived to the stop time only.
  bool confirmed = false;
};

/// The bisection of bisect_largest_survived() with runs that stop at `stop_time`, then its F* (the maximum when
/// survived) simulated to `end_time` if `confirm_to_end`; if that falls, bisect_largest_survived() again on
/// [0, that F*] (known to fall) with runs to `end_time`. A fall before the stop is final (the run to the end is the
/// same run up to the stop); survival is to `end_time` when confirmed.
/// @param probe simulates one force (N) to one stop time (plan time, s); PushProbe::force and stop_time are set
/// @throws std::invalid_argument as bisect_largest_survived(), or if stop_time > end_time
[[nodiscard]] WindowedBisection bisect_with_window(const std::function<PushProbe(double force, double stop_time)>& probe,
                                                   double max_force, double tolerance, double stop_time,
                                                   double end_time, bool confirm_to_end);

/// Options of a robustness scan.
struct RobustnessOptions {
  std::vector<PushPhase> phases{kPushPhases.begin(), kPushPhases.end()};  ///< distinct, in scan order
  int directions = 8;                                                     ///< D ≥ 1: θ = 360°·k/D
  /// Distinct. The default compares the thesis' open loop with walkrun simulate's default closed loop.
  std::vector<ControlMode> modes = {ControlMode::open_loop, ControlMode::step_adjust};
  double duration = 0.1;  ///< push duration (s), ≥ one control tick
  /// Bisection bounds and tolerance (N); unset: 1.0 m g and 0.02 m g with the plan's mass and gravity.
  std::optional<double> max_force, tolerance;
  /// The bisection's runs stop this long after the push ends (s), at the plan end + hold at the latest; ∞ (the
  /// default): every run goes to the end.
  double window = std::numeric_limits<double>::infinity();
  /// Simulate the largest force that survived its window to the plan end + hold, and bisect again below it with
  /// runs to the end if it falls there (RobustnessCell::late_fall). Off: F* is the largest force survived to the
  /// window's end.
  bool confirm_to_end = true;
  /// Survival also asks every joint stop to carry at most this many times its joint's URDF effort (SimulationSummary::
  /// peak_stop_torque against RobotJoint::effort; a joint with effort 0 has no bound): a recovery leaning harder on
  /// the robot's mechanical stops counts as a fall (PushProbe::fall_reason names the joint). ∞ (the default): falls
  /// only (SimulationResult::fell), as before.
  double max_stop_torque_ratio = std::numeric_limits<double>::infinity();
  /// The simulation's options; pushes and stop_time are the scan's (set per run), frames are not recorded.
  SimulationOptions simulation;
};

/// One job of a scan: a phase class, a direction and a mode.
struct RobustnessJob {
  std::size_t index = 0;  ///< in robustness_jobs() order
  PushPhase phase = PushPhase::walk_single_support;
  int direction = 0;      ///< k in θ = 360°·k/D
  ControlMode mode = ControlMode::open_loop;
  [[nodiscard]] double angle(int directions) const;  ///< θ (rad)
};

/// The jobs of a scan, phase-major, then mode, then direction (so that sharding k mod P spreads each phase's and
/// each mode's jobs over the ranks).
/// @throws std::invalid_argument as check_robustness_options()
[[nodiscard]] std::vector<RobustnessJob> robustness_jobs(const RobustnessOptions& options);

/// Checks the options: at least one distinct phase and mode, D in [1, 360], a duration ≥ 1 control period and
/// finite, a window ≥ 0 (∞ allowed), a stop torque ratio > 0 (∞ allowed).
/// @throws std::invalid_argument naming the option: "robustness: directions: expected …, got …"
void check_robustness_options(const RobustnessOptions& options);

/// The bisection's bounds (N): RobustnessOptions::max_force and tolerance, or 1.0 m g and 0.02 m g with the plan's
/// mass m and gravity g when unset.
/// @throws std::invalid_argument if a bound is not positive and finite or the tolerance exceeds the maximum
[[nodiscard]] std::pair<double, double> robustness_bounds(const PlanConstants& constants,
                                                          const RobustnessOptions& options);

/// The result of one job.
struct RobustnessCell {
  RobustnessJob job;
  PushInstant instant;
  double angle = 0.0;          ///< θ (rad, heading frame)
  double world_angle = 0.0;    ///< ψ + θ (rad, world frame): Push::force's direction
  std::string label;           ///< direction_label()
  double max_force = 0.0, tolerance = 0.0;  ///< the bisection's (N)
  double duration = 0.0;       ///< the push's (s)
  double stop_time = 0.0;      ///< the windowed runs' SimulationOptions::stop_time (plan time, s)
  double end_time = 0.0;       ///< the plan end + hold (plan time, s): survival is to there (confirm_to_end)
  /// The bisection (bisect_with_window(); RobustnessOptions::confirm_to_end): F* and every simulation of the job.
  WindowedBisection bisection;
  [[nodiscard]] int simulations() const { return bisection.result.evaluations(); }
};

/// Runs one job: the bisection of its phase class, direction and mode (with the confirmation to the end). A run
/// that simulate() cannot complete (it throws anything but std::invalid_argument) counts as a fall (PushProbe::failed).
/// @param replanner used (reset before each run) in ControlMode::replan and step_adjust (with the default
///        StepAdjustmentOptions unless options.simulation.step_adjustment sets others); may be null for open-loop jobs. It must be
///        the plan's scenario's (its nominal() is simulated, the push instant is `plan`'s).
/// @throws std::invalid_argument for bad options, a replan job without a replanner, or a phase class the plan does
///         not have; as simulate()
[[nodiscard]] RobustnessCell run_robustness_job(const RobotModel& model, const Plan& plan, Replanner* replanner,
                                                const RobustnessJob& job, const RobustnessOptions& options);

/// A cell of robustness.json (docs/formats.md): job, phase, mode, direction (deg, heading and world frame, label),
/// push time, stop and end times, F* in N and m g, impulse (N s), smallest fallen force, flags, simulations and
/// probes. `weight` = m g (N).
[[nodiscard]] nlohmann::json robustness_cell_json(const RobustnessCell& cell, double weight);

/// What robustness.json says besides its cells.
struct RobustnessHeader {
  std::string scenario, robot;   ///< paths as given
  std::string scenario_path;     ///< the scenario's absolute path (walkrun report re-plans it)
  std::uint64_t scenario_hash = 0;
  double mass = 0.0, gravity = 0.0;  ///< the plan's (kg, m/s²)
  double plan_duration = 0.0, hold = 0.0;  ///< (s)
  RobustnessOptions options;
  double max_force = 0.0, tolerance = 0.0;  ///< the bisection's bounds (N; robustness_bounds())
  std::vector<PushInstant> instants;  ///< one per options.phases, in that order
  int processes = 1;                  ///< MPI ranks the jobs were sharded over
  double wall_seconds = 0.0;          ///< the whole scan's wall time (s)
};

/// The robustness.json document (docs/formats.md) from its header and its cells (robustness_cell_json(), in job
/// order), with the provenance of the scenario.
[[nodiscard]] nlohmann::json robustness_json(const RobustnessHeader& header, const std::vector<nlohmann::json>& cells);

}  // namespace walkrun
