// Robustness scans (robustness.h): push instants, the bisection on the push force and the jobs of a scan.
#include "walkrun/sim/robustness.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "walkrun/core/check.h"
#include "walkrun/io/provenance_json.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/whole_body_controller.h"

namespace walkrun {

namespace {

/// The entries of a comma-separated list ("" is one empty entry).
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  for (std::size_t b = 0;;) {
    const std::size_t e = list.find(',', b);
    out.push_back(list.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) return out;
    b = e + 1;
  }
}

/// A list of distinct names of `all` (to_string of each), else invalid_argument "expected WHAT, got 'LIST'".
template <class T, std::size_t N>
std::vector<T> parse_names(const std::string& list, const std::array<T, N>& all, const std::string& what) {
  std::vector<T> out;
  for (const std::string& name : split_list(list)) {
    const auto it = std::find_if(all.begin(), all.end(), [&](T x) { return name == to_string(x); });
    if (it == all.end() || std::find(out.begin(), out.end(), *it) != out.end())
      throw std::invalid_argument("expected " + what + ", got '" + list + "'");
    out.push_back(*it);
  }
  return out;
}

constexpr std::array<ControlMode, 3> kControlModes = {ControlMode::open_loop, ControlMode::replan,
                                                      ControlMode::step_adjust};

bool is_walk(const PlanPhase& p, PhaseKind k) { return p.gait == Gait::walk && p.kind == k; }

/// The index of the n-th phase (0-based) from `from` on that satisfies `pred`; nullopt if there are fewer.
template <class Pred>
std::optional<std::size_t> nth_phase(const std::vector<PlanPhase>& phases, std::size_t from, int n, Pred pred) {
  for (std::size_t i = from; i < phases.size(); ++i)
    if (pred(phases[i]) && n-- == 0) return i;
  return std::nullopt;
}

/// The second phase satisfying `pred` in plan order, else the first, else nullopt.
template <class Pred>
std::optional<std::size_t> second_or_first(const std::vector<PlanPhase>& phases, Pred pred) {
  if (auto i = nth_phase(phases, 0, 1, pred)) return i;
  return nth_phase(phases, 0, 0, pred);
}

constexpr double kDegree = M_PI / 180.0;

}  // namespace

const char* to_string(PushPhase p) {
  switch (p) {
    case PushPhase::walk_single_support: return "walk_single_support";
    case PushPhase::walk_double_support: return "walk_double_support";
    case PushPhase::run_stance: return "run_stance";
    case PushPhase::run_flight: return "run_flight";
  }
  return "?";
}

const char* to_string(ControlMode m) {
  switch (m) {
    case ControlMode::open_loop: return "open";
    case ControlMode::replan: return "replan";
    case ControlMode::step_adjust: return "adjust";
  }
  return "?";
}

std::vector<PushPhase> parse_push_phases(const std::string& list) {
  return parse_names(list, kPushPhases,
                     "a comma-separated list of distinct phase classes walk_single_support, walk_double_support, "
                     "run_stance, run_flight");
}

std::vector<ControlMode> parse_control_modes(const std::string& list) {
  return parse_names(list, kControlModes, "a comma-separated list of distinct modes open, replan, adjust");
}

std::optional<PushInstant> push_instant(const Plan& plan, PushPhase phase, double tick) {
  if (!(std::isfinite(tick) && tick > 0.0))
    throw std::invalid_argument(fmt::format("push_instant: expected a positive finite tick, got {} s", tick));
  const std::vector<PlanPhase>& ph = plan.phases();
  const auto single = [](const PlanPhase& p) { return is_walk(p, PhaseKind::single_support); };
  const auto stance = [](const PlanPhase& p) { return p.kind == PhaseKind::stance; };
  std::optional<std::size_t> index;
  std::optional<Foot> foot;  // the reference foot, when not the phase's own single support foot
  switch (phase) {
    case PushPhase::walk_single_support:
      index = second_or_first(ph, single);
      break;
    case PushPhase::walk_double_support:
      if (const auto ss = second_or_first(ph, single))
        for (std::size_t i = *ss + 1; i + 1 < ph.size() && !index; ++i)
          if (is_walk(ph[i], PhaseKind::double_support) && single(ph[i + 1]))
            index = i, foot = ph[i + 1].support_feet.front();
      break;
    case PushPhase::run_stance:
      index = second_or_first(ph, stance);
      break;
    case PushPhase::run_flight:
      if (const auto st = second_or_first(ph, stance)) {
        index = nth_phase(ph, *st + 1, 0, [](const PlanPhase& p) { return p.kind == PhaseKind::flight; });
        if (index) {
          const auto next = nth_phase(ph, *index + 1, 0, stance);
          if (!next) index.reset();  // a flight always ends in a stance (timeline.h); kept from an inconsistent plan
          else foot = ph[*next].support_feet.front();
        }
      }
      break;
  }
  if (!index) return std::nullopt;
  const PlanPhase& p = ph[*index];
  PushInstant out;
  out.phase = phase;
  out.phase_index = *index;
  out.t0 = p.t0;
  out.t1 = p.t1;
  out.time = std::round(0.5 * (p.t0 + p.t1) / tick) * tick;
  out.heading = torso_heading(plan.evaluate(out.time)).yaw;
  out.reference_foot = foot ? *foot : p.support_feet.front();
  return out;
}

std::string direction_label(double angle, Foot reference_foot) {
  // The nearest multiple of 45°, if θ is one to within 1e-9 rad (D directions give θ = 2π k/D in rounding).
  const double eighths = angle / (M_PI / 4.0);
  const double k = std::round(eighths);
  if (!(std::abs(eighths - k) * (M_PI / 4.0) < 1e-9)) return "";
  static const char* const left_outward[8] = {"forward",  "forward-outward", "outward", "backward-outward",
                                              "backward", "backward-inward", "inward",  "forward-inward"};
  int i = static_cast<int>(std::fmod(std::fmod(k, 8.0) + 8.0, 8.0));
  if (reference_foot == Foot::right) i = (8 - i) % 8;  // the right foot's outward is to the right (θ = 270°)
  return left_outward[i];
}

Push heading_frame_push(const PushInstant& instant, double angle, double force, double duration) {
  const double a = instant.heading + angle;
  return Push{instant.time, duration, force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)};
}

BisectionResult bisect_largest_survived(const std::function<PushProbe(double)>& probe, double max_force,
                                        double tolerance, bool max_known_to_fall) {
  if (!(std::isfinite(max_force) && max_force > 0.0) || !(std::isfinite(tolerance) && tolerance > 0.0))
    throw std::invalid_argument(fmt::format("bisect_largest_survived: expected a positive finite maximum force and "
                                            "tolerance, got {} N and {} N", max_force, tolerance));
  BisectionResult r;
  double lo = 0.0, hi = max_force;         // survived and fallen, assumed until a probe says so
  bool lo_seen = false, hi_seen = max_known_to_fall;  // … whether a probe did
  const auto run = [&](double force) {
    PushProbe p = probe(force);
    p.force = force;
    r.probes.push_back(p);
    return p.survived;
  };
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    if (run(mid)) lo = mid, lo_seen = true;
    else hi = mid, hi_seen = true;
  }
  if (!hi_seen) {
    if (run(max_force)) lo = max_force, lo_seen = true, r.survived_max = true;
    else hi_seen = true;
  }
  if (!lo_seen) {
    if (run(0.0)) lo_seen = true;
    else r.unpushed_fell = true;
  }
  r.largest_survived = lo_seen ? lo : 0.0;
  if (hi_seen) r.smallest_fallen = hi;
  return r;
}

double RobustnessJob::angle(int directions) const { return 2.0 * M_PI * direction / directions; }

void check_robustness_options(const RobustnessOptions& o) {
  const auto fail = [](const std::string& field, const std::string& expected, const std::string& got) {
    throw std::invalid_argument("robustness: " + field + ": expected " + expected + ", got " + got);
  };
  if (o.phases.empty()) fail("phases", "at least one phase class", "none");
  for (std::size_t i = 0; i < o.phases.size(); ++i)
    if (std::find(o.phases.begin(), o.phases.begin() + static_cast<long>(i), o.phases[i]) != o.phases.begin() + static_cast<long>(i))
      fail("phases", "distinct phase classes", std::string(to_string(o.phases[i])) + " twice");
  if (o.modes.empty()) fail("modes", "at least one mode", "none");
  if (o.modes.size() == 2 && o.modes[0] == o.modes[1]) fail("modes", "distinct modes", std::string(to_string(o.modes[0])) + " twice");
  if (o.directions < 1 || o.directions > 360) fail("directions", "an integer in [1, 360]", std::to_string(o.directions));
  if (!(std::isfinite(o.duration) && o.duration >= o.simulation.control_period))
    fail("duration", fmt::format("a push duration ≥ one control period ({} s)", o.simulation.control_period),
         fmt::format("{} s", o.duration));
  if (!(o.window >= 0.0)) fail("window", "a time ≥ 0 s (∞: to the plan end)", fmt::format("{} s", o.window));
  if (!(o.max_stop_torque_ratio > 0.0))
    fail("max_stop_torque_ratio", "a ratio > 0 (∞: falls only)", fmt::format("{}", o.max_stop_torque_ratio));
}

std::pair<double, double> robustness_bounds(const PlanConstants& c, const RobustnessOptions& o) {
  const double weight = c.mass * c.gravity;
  // 1.0 m g: above every target of issue 18 (0.7 m g forward in walking); 0.02 m g (16 N for Toro): 6 probes.
  const double max_force = o.max_force.value_or(1.0 * weight), tolerance = o.tolerance.value_or(0.02 * weight);
  if (!(std::isfinite(max_force) && max_force > 0.0))
    throw std::invalid_argument(fmt::format("robustness: max_force: expected a positive finite force, got {} N", max_force));
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance <= max_force))
    throw std::invalid_argument(fmt::format("robustness: tolerance: expected a positive force ≤ the maximum {} N, got {} N",
                                            max_force, tolerance));
  return {max_force, tolerance};
}

std::vector<RobustnessJob> robustness_jobs(const RobustnessOptions& o) {
  check_robustness_options(o);
  std::vector<RobustnessJob> jobs;
  for (PushPhase p : o.phases)
    for (ControlMode m : o.modes)
      for (int k = 0; k < o.directions; ++k) jobs.push_back({jobs.size(), p, k, m});
  return jobs;
}

RobustnessCell run_robustness_job(const RobotModel& model, const Plan& plan, Replanner* replanner,
                                  const RobustnessJob& job, const RobustnessOptions& options) {
  check_robustness_options(options);
  const std::optional<PushInstant> instant = push_instant(plan, job.phase, options.simulation.control_period);
  if (!instant)
    throw std::invalid_argument(std::string("run_robustness_job: expected a plan with a ") + to_string(job.phase) +
                                " push instant, got a plan without one");
  if (job.mode != ControlMode::open_loop && replanner == nullptr)
    throw std::invalid_argument(std::string("run_robustness_job: expected a Replanner for a ") + to_string(job.mode) +
                                " job, got none");
  RobustnessCell cell;
  cell.job = job;
  cell.instant = *instant;
  cell.angle = job.angle(options.directions);
  cell.world_angle = instant->heading + cell.angle;
  cell.label = direction_label(cell.angle, instant->reference_foot);
  cell.duration = options.duration;
  std::tie(cell.max_force, cell.tolerance) = robustness_bounds(plan.constants(), options);
  const double end = plan.duration() + options.simulation.hold;
  cell.end_time = end;
  cell.stop_time = std::min(instant->time + options.duration + options.window, end);
  const auto simulate_push = [&](double force, double stop) {
    SimulationOptions o = options.simulation;
    o.pushes.clear();
    if (force > 0.0) o.pushes.push_back(heading_frame_push(*instant, cell.angle, force, options.duration));
    o.stop_time = stop;
    o.frame_period = 0.0;  // no rendering
    o.progress = {};
    if (job.mode == ControlMode::replan)
      o.step_adjustment.reset();
    else if (job.mode == ControlMode::step_adjust && !o.step_adjustment)
      o.step_adjustment = StepAdjustmentOptions{};
    PushProbe p;
    const auto wall0 = std::chrono::steady_clock::now();
    try {
      const SimulationResult r =
          job.mode == ControlMode::open_loop ? simulate(model, plan, o) : simulate(model, *replanner, o);
      p.survived = !r.fell;
      p.fell_at = r.fell ? r.fell_at : 0.0;
      p.fall_reason = r.fall_reason;
      const SimulationSummary summary = summarize(r);
      p.max_stop_torque = summary.max_stop_torque;
      if (summary.stop_torque_joint >= 0) p.stop_torque_joint = r.joint_names[static_cast<std::size_t>(summary.stop_torque_joint)];
      // The stricter survival: no stop above max_stop_torque_ratio × its joint's effort (the summary's largest
      // ratio). The joint of the largest ratio is named; the fall's time is the first tick any stop passed its bound.
      const double R = options.max_stop_torque_ratio;
      if (p.survived && std::isfinite(R) && summary.max_stop_ratio > R) {
        const auto j = static_cast<std::size_t>(summary.stop_ratio_joint);
        const auto over = std::find_if(r.ticks.begin(), r.ticks.end(), [&](const SimulationTick& k) {
          for (Eigen::Index i = 0; i < k.stop_torques.size() && static_cast<std::size_t>(i) < r.torque_limits.size(); ++i)
            if (r.torque_limits[static_cast<std::size_t>(i)] > 0.0 &&
                std::abs(k.stop_torques(i)) > R * r.torque_limits[static_cast<std::size_t>(i)])
              return true;
          return false;
        });
        WALKRUN_CHECK(over != r.ticks.end(), "a tick with the summary's peak stop torque");
        p.survived = false;
        p.fell_at = over->t;
        p.fall_reason = fmt::format("the joint stop of {} carried {:.0f} N m, above {} × its {} N m effort",
                                    r.joint_names[j], summary.peak_stop_torque[j], R, r.torque_limits[j]);
      }
    } catch (const std::invalid_argument&) {
      throw;  // bad options or inputs: not a property of the push
    } catch (const std::exception& e) {
      p.failed = true;  // the integrator gave up on the pushed state: the run did not survive to its end
      p.fall_reason = std::string("the simulation failed: ") + e.what();
      for (char& c : p.fall_reason)
        if (c == '\n') c = ' ';
    }
    p.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return p;
  };
  cell.bisection = bisect_with_window(simulate_push, cell.max_force, cell.tolerance, cell.stop_time, end,
                                      options.confirm_to_end);
  return cell;
}

WindowedBisection bisect_with_window(const std::function<PushProbe(double, double)>& probe, double max_force,
                                     double tolerance, double stop_time, double end_time, bool confirm_to_end) {
  if (!(stop_time <= end_time))
    throw std::invalid_argument(fmt::format("bisect_with_window: expected a stop time ≤ the end time {} s, got {} s",
                                            end_time, stop_time));
  const auto run_to = [&](double stop) {
    return [&probe, stop](double f) {
      PushProbe p = probe(f, stop);
      p.force = f;
      p.stop_time = stop;
      return p;
    };
  };
  WindowedBisection w;
  BisectionResult& r = w.result;
  r = bisect_largest_survived(run_to(stop_time), max_force, tolerance);
  w.confirmed = stop_time >= end_time || r.unpushed_fell;  // a fall in the window is a fall of the whole run
  if (w.confirmed || !confirm_to_end) return w;
  const PushProbe confirm = run_to(end_time)(r.largest_survived);
  r.probes.push_back(confirm);
  w.confirmed = true;
  if (confirm.survived) return w;
  // A late fall: below it, with runs to the end (their falls and survivals are final).
  w.late_fall = true;
  const double fell = r.largest_survived;
  r.survived_max = false;
  r.smallest_fallen = fell;
  if (fell == 0.0) {  // the unpushed run itself fell after the window
    r.unpushed_fell = true;
    return w;
  }
  const BisectionResult full = bisect_largest_survived(run_to(end_time), fell, tolerance, /*max_known_to_fall=*/true);
  r.largest_survived = full.largest_survived;
  r.smallest_fallen = full.smallest_fallen;
  r.unpushed_fell = full.unpushed_fell;
  r.probes.insert(r.probes.end(), full.probes.begin(), full.probes.end());
  return w;
}

namespace {

nlohmann::json probe_json(const PushProbe& p) {
  return {{"force_n", p.force},
          {"survived", p.survived},
          {"fell_at", p.survived || p.failed ? nlohmann::json(nullptr) : nlohmann::json(p.fell_at)},
          {"failed", p.failed},
          {"fall_reason", p.fall_reason},
          {"stop_t", p.stop_time},
          {"wall_s", p.wall_seconds},
          {"max_stop_torque_nm", p.max_stop_torque},
          {"stop_torque_joint", p.stop_torque_joint.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.stop_torque_joint)}};
}

/// The probe of F*: the survived run of the largest force to the end (the confirmation when there was one), or null.
const PushProbe* largest_survived_probe(const WindowedBisection& w) {
  const BisectionResult& b = w.result;
  if (b.unpushed_fell) return nullptr;  // no F*
  const PushProbe* best = nullptr;
  for (const PushProbe& p : b.probes)
    if (p.survived && p.force == b.largest_survived && (best == nullptr || p.stop_time >= best->stop_time)) best = &p;
  return best;
}

}  // namespace

nlohmann::json robustness_cell_json(const RobustnessCell& c, double weight) {
  const BisectionResult& b = c.bisection.result;
  // No F* when even the unpushed run fell: null, as the smallest fallen force when the maximum was survived.
  const nlohmann::json null = nullptr;
  const double f = b.largest_survived;
  const PushProbe* const fstar = largest_survived_probe(c.bisection);
  nlohmann::json probes = nlohmann::json::array();
  double wall = 0.0;
  for (const PushProbe& p : b.probes) probes.push_back(probe_json(p)), wall += p.wall_seconds;
  return {{"job", c.job.index},
          {"phase", to_string(c.job.phase)},
          {"mode", to_string(c.job.mode)},
          {"direction", c.job.direction},
          {"angle_deg", c.angle / kDegree},
          {"world_angle_deg", c.world_angle / kDegree},
          {"label", c.label},
          {"reference_foot", to_string(c.instant.reference_foot)},
          {"push_t", c.instant.time},
          {"duration_s", c.duration},
          {"stop_t", c.stop_time},
          {"end_t", c.end_time},
          {"max_force_n", c.max_force},
          {"tolerance_n", c.tolerance},
          {"largest_survived_n", b.unpushed_fell ? null : nlohmann::json(f)},
          {"largest_survived_mg", b.unpushed_fell ? null : nlohmann::json(f / weight)},
          {"impulse_ns", b.unpushed_fell ? null : nlohmann::json(f * c.duration)},
          {"smallest_fallen_n", b.smallest_fallen ? nlohmann::json(*b.smallest_fallen) : null},
          {"smallest_fallen_mg", b.smallest_fallen ? nlohmann::json(*b.smallest_fallen / weight) : null},
          {"survived_max", b.survived_max},
          {"unpushed_fell", b.unpushed_fell},
          {"confirmed", c.bisection.confirmed},
          {"late_fall", c.bisection.late_fall},
          {"simulations", c.simulations()},
          {"largest_survived_stop_torque_nm",
           fstar != nullptr ? nlohmann::json(fstar->max_stop_torque) : null},
          {"probes", std::move(probes)},
          {"wall_s", wall}};
}

nlohmann::json robustness_json(const RobustnessHeader& h, const std::vector<nlohmann::json>& cells) {
  const double weight = h.mass * h.gravity;
  nlohmann::json phases = nlohmann::json::array();
  for (const PushInstant& i : h.instants)
    phases.push_back({{"phase", to_string(i.phase)},
                      {"phase_index", i.phase_index},
                      {"t0", i.t0},
                      {"t1", i.t1},
                      {"push_t", i.time},
                      {"heading_deg", i.heading / kDegree},
                      {"reference_foot", to_string(i.reference_foot)}});
  nlohmann::json modes = nlohmann::json::array();
  for (ControlMode m : h.options.modes) modes.push_back(to_string(m));
  long long simulations = 0;
  for (const nlohmann::json& c : cells) simulations += c.at("simulations").get<long long>();
  return {{"scenario", h.scenario},
          {"scenario_path", h.scenario_path},
          {"robot", h.robot},
          {"robot_mass_kg", h.mass},
          {"gravity", h.gravity},
          {"weight_n", weight},
          {"plan_duration_s", h.plan_duration},
          {"hold_s", h.hold},
          {"push",
           {{"point", "torso mass centre"},
            {"horizontal", true},
            {"duration_s", h.options.duration},
            {"directions", h.options.directions},
            {"frame", "heading at the push time: 0 deg forward, 90 deg left"},
            {"window_s", std::isfinite(h.options.window) ? nlohmann::json(h.options.window) : nlohmann::json(nullptr)},
            {"max_force_n", h.max_force},
            {"max_force_mg", h.max_force / weight},
            {"tolerance_n", h.tolerance},
            {"tolerance_mg", h.tolerance / weight}}},
          {"confirm_to_end", h.options.confirm_to_end},
          {"max_stop_torque_ratio", std::isfinite(h.options.max_stop_torque_ratio)
                                        ? nlohmann::json(h.options.max_stop_torque_ratio)
                                        : nlohmann::json(nullptr)},
          {"phases", std::move(phases)},
          {"modes", std::move(modes)},
          {"cells", cells},
          {"simulations", simulations},
          {"processes", h.processes},
          {"wall_s", h.wall_seconds},
          {"provenance", provenance_json(current_provenance(h.scenario_hash))}};
}

}  // namespace walkrun
