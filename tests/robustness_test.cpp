// Robustness scans (issue 18, item 5; include/walkrun/sim/robustness.h): the bisection on synthetic survival
// predicates with a known threshold, the push instants and directions, and a small real scan through the CLI —
// under mpirun on two ranks where the build has MPI — whose F* is re-simulated here, independently of the scan's
// bookkeeping: F* survives and F* + tolerance falls.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "walkrun/core/planner.h"
#include "walkrun/core/replan.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/robustness.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"

using namespace walkrun;
namespace fs = std::filesystem;

namespace {

/// A probe's outcome for the synthetic predicates.
PushProbe outcome(bool survived) {
  PushProbe p;
  p.survived = survived;
  return p;
}

Scenario scenario(const std::string& name) { return load_scenario(std::string(WALKRUN_SCENARIO_DIR) + "/" + name); }

/// The number of halvings of [0, max] until its width is at most tol, counted as the bisection's loop runs: the
/// width max/2^n is exact in binary floating point.
int halvings(double max, double tol) {
  int n = 0;
  for (double w = max; w > tol; w *= 0.5) ++n;
  return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE(bisection_finds_a_known_threshold_within_the_tolerance_in_the_expected_number_of_probes) {
  // survive(F) = F ≤ F_c: the threshold is known exactly. Seeded thresholds over (0, max), and the edges: a
  // threshold on a probe's force, every force survived (F_c ≥ max), every force fallen, the unpushed one too.
  const double max = 777.0, tol = 15.5;  // Toro's m g and 0.02 m g (N), as robustness_bounds' defaults
  const int n = halvings(max, tol);
  BOOST_REQUIRE(n == 6);  // ⌈log₂(777 / 15.5)⌉ = ⌈5.65⌉
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> uniform(0.0, max);
  std::vector<double> thresholds = {0.5 * max, 0.25 * max, 1e-3, max - 1e-3};
  for (int i = 0; i < 40; ++i) thresholds.push_back(uniform(rng));
  for (const double fc : thresholds) {
    BOOST_TEST_CONTEXT("F_c = " << fc) {
      int calls = 0;
      const BisectionResult r = bisect_largest_survived(
          [&](double f) {
            ++calls;
            return outcome(f <= fc);
          },
          max, tol);
      BOOST_TEST(calls == r.evaluations());
      // n probes; one more, of F = 0 or of max, when every probe fell (F_c below the lowest probe, max/2ⁿ) or every
      // one survived (F_c at or above the highest, max − max/2ⁿ).
      const double step = max / std::pow(2.0, n);
      BOOST_TEST(r.evaluations() == n + (fc < step || fc >= max - step ? 1 : 0));
      BOOST_TEST(!r.survived_max);
      BOOST_TEST(!r.unpushed_fell);
      BOOST_REQUIRE(r.smallest_fallen.has_value());
      BOOST_TEST(r.largest_survived <= fc);
      BOOST_TEST(*r.smallest_fallen > fc);
      BOOST_TEST(*r.smallest_fallen - r.largest_survived <= tol);
      for (const PushProbe& p : r.probes) BOOST_TEST(p.survived == (p.force <= fc));  // recorded as probed
    }
  }
  // Everything survived: max is probed last and is F*, flagged as a lower bound.
  const BisectionResult all = bisect_largest_survived([](double) { return outcome(true); }, max, tol);
  BOOST_TEST(all.evaluations() == n + 1);
  BOOST_TEST(all.survived_max);
  BOOST_TEST(all.largest_survived == max);
  BOOST_TEST(!all.smallest_fallen.has_value());
  // Everything fell, the unpushed run (F = 0, probed last) too.
  const BisectionResult none = bisect_largest_survived([](double) { return outcome(false); }, max, tol);
  BOOST_TEST(none.evaluations() == n + 1);
  BOOST_TEST(none.unpushed_fell);
  BOOST_TEST(none.probes.back().force == 0.0);
  // Only the unpushed run survives: F* = 0, not unpushed_fell.
  const BisectionResult zero = bisect_largest_survived([](double f) { return outcome(f == 0.0); }, max, tol);
  BOOST_TEST(zero.evaluations() == n + 1);
  BOOST_TEST(!zero.unpushed_fell);
  BOOST_TEST(zero.largest_survived == 0.0);
  BOOST_TEST(*zero.smallest_fallen <= tol);
  // max_known_to_fall: max itself is never probed, even when every probe survives.
  const BisectionResult known = bisect_largest_survived([](double) { return outcome(true); }, max, tol, true);
  BOOST_TEST(known.evaluations() == n);
  BOOST_TEST(!known.survived_max);
  BOOST_TEST(*known.smallest_fallen == max);
  BOOST_TEST(max - known.largest_survived <= tol);
  // Bad bounds.
  const auto probe = [](double) { return PushProbe{}; };
  BOOST_CHECK_THROW((void)bisect_largest_survived(probe, 0.0, tol), std::invalid_argument);
  BOOST_CHECK_THROW((void)bisect_largest_survived(probe, max, std::nan("")), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_windowed_bisection_confirms_its_fstar_and_bisects_again_below_a_late_fall) {
  // A synthetic robot whose falls come later the nearer the force is to the threshold F_c, as measured (falls up to
  // 4.5 s after the push on thesis.yaml): a push ending at t_e = 2 s with F > F_c falls at t_e + k/(F − F_c). A run
  // stopped at `stop` survives when F ≤ F_c or it stopped before the fall; to the end, F ≤ F_end = F_c + k/(end − t_e).
  // The result must be F_end's, whatever the window.
  const double max = 777.0, tol = 15.5, push_end = 2.0, end = 10.3, k = 200.0;  // k: 1 s after the push at F_c + 200 N
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(0.05 * max, 0.95 * max);
  int late = 0;
  for (int i = 0; i < 30; ++i) {
    const double fc = uniform(rng), f_end = fc + k / (end - push_end);
    for (const double window : {0.5, 2.0, 100.0}) {
      BOOST_TEST_CONTEXT("F_c = " << fc << ", window " << window) {
        const double stop = std::min(push_end + window, end);
        int calls = 0;
        const WindowedBisection w = bisect_with_window(
            [&](double f, double s) {
              ++calls;
              return outcome(f <= fc || push_end + k / (f - fc) > s);
            },
            max, tol, stop, end, true);
        const BisectionResult& r = w.result;
        BOOST_TEST(calls == r.evaluations());
        BOOST_TEST(w.confirmed);
        BOOST_REQUIRE(r.smallest_fallen.has_value());
        BOOST_TEST(r.largest_survived <= f_end);  // survived to the end
        BOOST_TEST(*r.smallest_fallen > f_end);
        BOOST_TEST(*r.smallest_fallen - r.largest_survived <= tol);
        for (const PushProbe& p : r.probes) BOOST_TEST((p.stop_time == stop || p.stop_time == end));
        // A late fall exactly when the windowed F* was above F_end (it survived its window only): then its
        // confirmation is the first run to the end, and every later run goes to the end too.
        const auto first_to_end = std::find_if(r.probes.begin(), r.probes.end(),
                                               [&](const PushProbe& p) { return p.stop_time == end; });
        if (stop < end) {
          BOOST_REQUIRE(first_to_end != r.probes.end());
          BOOST_TEST(w.late_fall == (first_to_end->force > f_end));
          BOOST_TEST(std::all_of(first_to_end, r.probes.end(), [&](const PushProbe& p) { return p.stop_time == end; }));
        } else {
          BOOST_TEST(!w.late_fall);
          BOOST_TEST(r.evaluations() == halvings(max, tol));  // no confirmation: the runs already went to the end
        }
        late += w.late_fall ? 1 : 0;
      }
    }
  }
  BOOST_TEST(late > 0);  // the short windows did meet late falls (else this test would not test them)
  // Without confirmation F* is the window's.
  const WindowedBisection unconfirmed =
      bisect_with_window([&](double f, double s) { return outcome(f <= 300.0 || push_end + k / (f - 300.0) > s); }, max,
                         tol, push_end + 0.5, end, false);
  BOOST_TEST(!unconfirmed.confirmed);
  BOOST_TEST(unconfirmed.result.largest_survived > 300.0 + tol);  // 400 N falls 2 s after the push: beyond 0.5 s
  BOOST_CHECK_THROW((void)bisect_with_window([](double, double) { return outcome(true); }, max, tol, end + 1, end, true),
                    std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(push_instants_follow_the_documented_rule_and_directions_the_heading_frame) {
  const Plan plan = make_plan(scenario("thesis.yaml"));
  const std::vector<PlanPhase>& ph = plan.phases();
  const auto count_before = [&](std::size_t end, auto pred) {
    return std::count_if(ph.begin(), ph.begin() + static_cast<long>(end), pred);
  };
  const auto walk_ss = [](const PlanPhase& p) { return p.gait == Gait::walk && p.kind == PhaseKind::single_support; };
  const auto stance = [](const PlanPhase& p) { return p.kind == PhaseKind::stance; };
  const auto ss = push_instant(plan, PushPhase::walk_single_support);
  const auto ds = push_instant(plan, PushPhase::walk_double_support);
  const auto st = push_instant(plan, PushPhase::run_stance);
  const auto fl = push_instant(plan, PushPhase::run_flight);
  BOOST_REQUIRE(ss && ds && st && fl);
  // The second walking single support, the second stance; the double support and the flight right after them.
  BOOST_TEST(walk_ss(ph[ss->phase_index]));
  BOOST_TEST(count_before(ss->phase_index, walk_ss) == 1);
  BOOST_TEST((ph[ds->phase_index].kind == PhaseKind::double_support));
  BOOST_TEST(ds->phase_index == ss->phase_index + 1);  // thesis.yaml's walk: single and double supports alternate
  BOOST_TEST(walk_ss(ph[ds->phase_index + 1]));
  BOOST_TEST(stance(ph[st->phase_index]));
  BOOST_TEST(count_before(st->phase_index, stance) == 1);
  BOOST_TEST(fl->phase_index == st->phase_index + 1);
  BOOST_TEST((ph[fl->phase_index].kind == PhaseKind::flight));
  for (const auto& i : {ss, ds, st, fl}) {
    const PlanPhase& p = ph[i->phase_index];
    // The middle, rounded to the 1 ms tick: at most half a tick from it (1e-12 s: the rounding of t0 + t1 and of the
    // product k · 1 ms).
    BOOST_TEST(std::abs(i->time - 0.5 * (p.t0 + p.t1)) <= 0.5e-3 + 1e-12);
    // On a tick: k · 1e-3 in floating point is within 1e-9 ms of an integer number of ms for t < 10⁴ s.
    BOOST_TEST(std::abs(i->time * 1e3 - std::round(i->time * 1e3)) < 1e-9);
    BOOST_TEST(i->heading == 0.0);  // thesis.yaml walks and runs along +x with unturned feet
  }
  // Reference feet: the stance foot; for the double support the next single support's, for the flight the next
  // stance's.
  BOOST_TEST((ss->reference_foot == ph[ss->phase_index].support_feet.front()));
  BOOST_TEST((ds->reference_foot == ph[ds->phase_index + 1].support_feet.front()));
  BOOST_TEST((fl->reference_foot == ph[fl->phase_index + 1].support_feet.front()));
  // walk.yaml has no running.
  BOOST_TEST(!push_instant(make_plan(scenario("walk.yaml")), PushPhase::run_stance).has_value());

  // Labels: outward is the reference foot's side.
  BOOST_TEST(direction_label(0.0, Foot::left) == "forward");
  BOOST_TEST(direction_label(M_PI / 2, Foot::left) == "outward");
  BOOST_TEST(direction_label(M_PI / 2, Foot::right) == "inward");
  BOOST_TEST(direction_label(3 * M_PI / 2, Foot::right) == "outward");
  BOOST_TEST(direction_label(M_PI, Foot::right) == "backward");
  BOOST_TEST(direction_label(M_PI / 4, Foot::left) == "forward-outward");
  BOOST_TEST(direction_label(7 * M_PI / 4, Foot::left) == "forward-inward");
  BOOST_TEST(direction_label(M_PI / 6, Foot::left) == "");
  // The push in the heading frame: heading 90°, θ = 90° (left of the heading) pushes towards −x.
  PushInstant turned = *ss;
  turned.heading = M_PI / 2;
  const Push p = heading_frame_push(turned, M_PI / 2, 100.0, 0.1);
  // 1e-12 N: cos(π) and sin(π) are −1 and 1.2e-16 in floating point, times 100 N.
  BOOST_TEST((p.force - Eigen::Vector3d(-100.0, 0.0, 0.0)).norm() < 1e-12);
  BOOST_TEST(p.start == turned.time);
  BOOST_TEST(p.duration == 0.1);
  // Option and list checks.
  BOOST_TEST((parse_push_phases("run_flight,walk_single_support") ==
              std::vector<PushPhase>{PushPhase::run_flight, PushPhase::walk_single_support}));
  BOOST_CHECK_THROW((void)parse_push_phases("run_flight,run_flight"), std::invalid_argument);
  BOOST_CHECK_THROW((void)parse_control_modes("open,closed"), std::invalid_argument);
  BOOST_TEST((parse_control_modes("adjust,open,replan") ==
              std::vector<ControlMode>{ControlMode::step_adjust, ControlMode::open_loop, ControlMode::replan}));
  BOOST_TEST(std::string(to_string(ControlMode::step_adjust)) == "adjust");
  RobustnessOptions o;
  o.directions = 0;
  BOOST_CHECK_THROW((void)robustness_jobs(o), std::invalid_argument);
  o.directions = 3;
  BOOST_TEST(robustness_jobs(o).size() == 4u * 2u * 3u);
}

BOOST_AUTO_TEST_CASE(a_recovery_leaning_on_a_joint_stop_beyond_the_ratio_counts_as_a_fall) {
  // RobustnessOptions::max_stop_torque_ratio. tests/data/robustness-walk.yaml's unpushed walk leans on the left ankle
  // pitch stop with 9.3 N m (measured; effort 120 N m): at a ratio of 0.01 (1.2 N m) even F = 0 counts as a fall,
  // named, at the first tick past the bound (its stop torque read from the run's own ticks here); at 1 it does not.
  // A stricter survival can only lower F* of the same bisection: every force it survives the looser one survives.
  const Scenario walk = load_scenario(std::string(WALKRUN_TEST_DATA_DIR) + "/robustness-walk.yaml");
  const Plan plan = make_plan(walk);
  const RobotModel model = load_robot_model(toro_urdf_path());
  RobustnessOptions o;
  o.phases = {PushPhase::walk_single_support};
  o.modes = {ControlMode::open_loop};
  o.directions = 1;
  const double weight = plan.constants().mass * plan.constants().gravity;
  o.max_force = 0.6 * weight;
  o.tolerance = 0.3 * weight;  // 2 probes and the confirmation
  const RobustnessJob job = robustness_jobs(o).front();
  o.max_stop_torque_ratio = 0.01;
  const RobustnessCell strict = run_robustness_job(model, plan, nullptr, job, o);
  BOOST_TEST(strict.bisection.result.unpushed_fell);
  const PushProbe& unpushed = strict.bisection.result.probes.back();
  BOOST_TEST(unpushed.force == 0.0);
  BOOST_TEST(!unpushed.survived);
  BOOST_TEST(unpushed.fall_reason.find("the joint stop of left_ankle_pitch carried") != std::string::npos, unpushed.fall_reason);
  BOOST_TEST(unpushed.max_stop_torque > 0.01 * 120.0);
  // The other route to the time: the unpushed run's own ticks, the first with that stop past 1.2 N m.
  SimulationOptions u;
  u.frame_period = 0.0;
  const SimulationResult r = simulate(model, plan, u);
  const std::size_t ankle = static_cast<std::size_t>(
      std::find(r.joint_names.begin(), r.joint_names.end(), "left_ankle_pitch") - r.joint_names.begin());
  double first = -1.0;
  for (const SimulationTick& k : r.ticks)
    if (std::abs(k.stop_torques(static_cast<Eigen::Index>(ankle))) > 1.2) {
      first = k.t;
      break;
    }
  BOOST_TEST(unpushed.fell_at == first);
  o.max_stop_torque_ratio = 1.0;
  const RobustnessCell within = run_robustness_job(model, plan, nullptr, job, o);
  BOOST_TEST(!within.bisection.result.unpushed_fell);
  o.max_stop_torque_ratio = std::numeric_limits<double>::infinity();
  const RobustnessCell loose = run_robustness_job(model, plan, nullptr, job, o);
  BOOST_TEST(within.bisection.result.largest_survived <= loose.bisection.result.largest_survived);
  o.max_stop_torque_ratio = 0.0;
  BOOST_CHECK_THROW((void)robustness_jobs(o), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_small_scan_on_two_ranks_reports_an_fstar_that_survives_when_fstar_plus_tolerance_falls) {
  // 2 directions (forward, backward) × 1 phase (the second single support of tests/data/robustness-walk.yaml, a
  // four-step walk) × 2 modes, sharded over two MPI ranks where the build has MPI. Tolerance 0.2 m g: 3 probes per
  // cell, every run to the plan end (the default). About 20 s on two ranks, and 8 re-simulations here.
  const fs::path dir = fs::temp_directory_path() / ("walkrun-robustness-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string walk = std::string(WALKRUN_TEST_DATA_DIR) + "/robustness-walk.yaml";
  const Scenario walk_scenario = load_scenario(walk);
  const Plan plan = make_plan(walk_scenario);
  // Bisection on [0, 1.6 m g]: with step timing the adjusted loop survives the default 1 m g forward on this walk
  // (measured), and a cell that survives its maximum has no F* + tolerance to re-simulate. 3 probes per cell still.
  const double weight = plan.constants().mass * plan.constants().gravity, tolerance = 0.2 * weight,
               max_force = 1.6 * weight;
  std::string launcher;
#ifdef WALKRUN_MPIEXEC
  launcher = std::string(WALKRUN_MPIEXEC) + " -n 2 --oversubscribe --allow-run-as-root ";
  const int ranks = 2;
#else
  const int ranks = 1;
  BOOST_TEST_MESSAGE("no MPI in this build: the scan runs in one process");
#endif
  const std::string cmd = launcher + WALKRUN_CLI + " robustness " + walk + " --directions 2 --phases walk_single_support" +
                          " --tolerance " + std::to_string(tolerance) + " --max-force " + std::to_string(max_force) +
                          " --out " + (dir / "out").string() +
                          " > " + (dir / "stdout.txt").string() + " 2>&1";
  fs::create_directories(dir);
  const int raw = std::system(cmd.c_str());
  std::stringstream log;
  log << std::ifstream(dir / "stdout.txt").rdbuf();
  BOOST_REQUIRE_MESSAGE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0, cmd << "\n" << log.str());
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "out" / "robustness.json"));

  // Structure.
  BOOST_TEST(j.at("processes").get<int>() == ranks);
  BOOST_TEST(j.at("push").at("directions").get<int>() == 2);
  // 1e-6 relative: the command line carries the tolerance as std::to_string's %f, six decimals of ≈ 155 N.
  BOOST_TEST(j.at("push").at("tolerance_n").get<double>() == tolerance, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(j.at("push").at("max_force_n").get<double>() == max_force, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(j.at("phases").size() == 1u);
  BOOST_TEST(j.at("phases")[0].at("phase").get<std::string>() == "walk_single_support");
  BOOST_TEST(j.at("provenance").at("scenario").get<std::string>().rfind("fnv1a64:", 0) == 0);
  const nlohmann::json& cells = j.at("cells");
  BOOST_REQUIRE(cells.size() == 4u);
  std::set<std::pair<std::string, int>> seen;
  long long simulations = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const nlohmann::json& c = cells[k];
    BOOST_TEST(c.at("job").get<std::size_t>() == k);
    seen.insert({c.at("mode").get<std::string>(), c.at("direction").get<int>()});
    BOOST_TEST(c.at("label").get<std::string>() == (c.at("direction").get<int>() == 0 ? "forward" : "backward"));
    BOOST_TEST(c.at("probes").size() == c.at("simulations").get<std::size_t>());
    simulations += c.at("simulations").get<long long>();
    BOOST_TEST(c.at("confirmed").get<bool>());
  }
  BOOST_TEST(simulations == j.at("simulations").get<long long>());
  BOOST_TEST((seen == std::set<std::pair<std::string, int>>{{"open", 0}, {"open", 1}, {"adjust", 0}, {"adjust", 1}}));  // the default modes

  const double tol = j.at("push").at("tolerance_n").get<double>();
  // Re-simulated here, to the plan end + hold as survival is defined, with a push built from the JSON's push time,
  // world angle, duration and force: F* survives, F* + tolerance falls.
  const RobotModel model = load_robot_model(toro_urdf_path());
  Replanner replanner(walk_scenario);
  for (const nlohmann::json& c : cells) {
    BOOST_TEST_CONTEXT(c.at("mode").get<std::string>() << " " << c.at("label").get<std::string>()) {
      BOOST_REQUIRE(!c.at("unpushed_fell").get<bool>());
      BOOST_REQUIRE_MESSAGE(!c.at("survived_max").get<bool>(), "F* = the maximum: F* + tolerance was not probed");
      const double f = c.at("largest_survived_n").get<double>();
      BOOST_TEST(f > 0.0);
      BOOST_TEST(c.at("smallest_fallen_n").get<double>() - f <= tol);
      // 1e-12 relative: one division or product, rounded once by the writer and once here.
      BOOST_TEST(c.at("largest_survived_mg").get<double>() == f / weight, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(c.at("impulse_ns").get<double>() == f * 0.1, boost::test_tools::tolerance(1e-12));
      const double a = c.at("world_angle_deg").get<double>() * M_PI / 180.0;
      const auto survives = [&](double force) {
        SimulationOptions o;
        o.frame_period = 0.0;
        o.pushes = {Push{c.at("push_t").get<double>(), c.at("duration_s").get<double>(),
                         force * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)}};
        const std::string mode = c.at("mode").get<std::string>();
        if (mode == "adjust") o.step_adjustment = StepAdjustmentOptions{};
        const SimulationResult r = mode == "open" ? simulate(model, plan, o) : simulate(model, replanner, o);
        BOOST_TEST_MESSAGE("  " << force << " N: " << (r.fell ? "fell at " + std::to_string(r.fell_at) : "survived"));
        return std::make_pair(!r.fell, summarize(r).max_stop_torque);
      };
      const auto [survived, stop_torque] = survives(f);
      BOOST_TEST(survived);
      BOOST_TEST(!survives(f + tol).first);
      // The F* run's largest stop torque, as the scan recorded it and as this run's own summary has it: the same
      // deterministic simulation (1e-12 relative: the JSON's shortest round-trip form of a double).
      BOOST_TEST(c.at("largest_survived_stop_torque_nm").get<double>() == stop_torque, boost::test_tools::tolerance(1e-12));
      for (const nlohmann::json& p : c.at("probes")) BOOST_TEST(p.at("max_stop_torque_nm").get<double>() >= 0.0);
    }
  }
  fs::remove_all(dir);
}
