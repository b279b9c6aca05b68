// walkrun-bench: Google Benchmark suite (Release; not run by CI). docs/performance.md lists the medians.
//   build/bin/walkrun-bench --benchmark_filter=<name>
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "walkrun/core/planner.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/step_adjust.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/verify/verify.h"
#include "walkrun/sim/qp_solver.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"

namespace {

const walkrun::Scenario& walk_scenario() {
  static const walkrun::Scenario s = walkrun::load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml");
  return s;
}

const walkrun::Scenario& thesis_scenario() {
  static const walkrun::Scenario s =
      walkrun::load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  return s;
}

/// Parsed scenario → evaluable plan (walk.yaml: 6 footsteps, 15 phases).
void plan_walk(benchmark::State& state) {
  const walkrun::Scenario& s = walk_scenario();
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::make_plan(s));
}
BENCHMARK(plan_walk)->Repetitions(20)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// One plan sample (all quantities of a trajectory.csv row) at a time spread over the plan.
void sample_walk_plan(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(walk_scenario());
  double t = 0.0;
  const double dt = plan.duration() / 997.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.evaluate(t));
    t = t + dt > plan.duration() ? 0.0 : t + dt;
  }
}
BENCHMARK(sample_walk_plan)->Repetitions(20)->ReportAggregatesOnly(true);

/// n times spread evenly over the plan, both ends included.
std::vector<double> spread_times(const walkrun::Plan& plan, std::size_t n) {
  std::vector<double> times(n);
  for (std::size_t k = 0; k < n; ++k) times[k] = plan.duration() * static_cast<double>(k) / static_cast<double>(n - 1);
  return times;
}

/// Plan::sample of 10⁵ times spread over the thesis plan into a reused PlanSamples, reported per sample (compare with
/// sample_thesis_evaluate: one Plan::evaluate per time over the same times into a reused vector; and
/// sample_thesis_fresh: into new memory each time).
void sample_thesis_batch(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  const std::vector<double> times = spread_times(plan, 100000);
  walkrun::PlanSamples out;
  for (auto _ : state) {
    plan.sample(times, out);
    benchmark::DoNotOptimize(out.com.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(times.size()));
}
BENCHMARK(sample_thesis_batch)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// As sample_thesis_batch, returning a new PlanSamples each time (its 34 MB are touched for the first time).
void sample_thesis_fresh(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  const std::vector<double> times = spread_times(plan, 100000);
  for (auto _ : state) benchmark::DoNotOptimize(plan.sample(times));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(times.size()));
}
BENCHMARK(sample_thesis_fresh)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// The same 10⁵ times through one Plan::evaluate each, into a PlanSample each (the pre-sample() path).
void sample_thesis_evaluate(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  const std::vector<double> times = spread_times(plan, 100000);
  std::vector<walkrun::PlanSample> out(times.size());
  for (auto _ : state) {
    for (std::size_t k = 0; k < times.size(); ++k) out[k] = plan.evaluate(times[k]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(times.size()));
}
BENCHMARK(sample_thesis_evaluate)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// Parsed scenario → evaluable plan for thesis.yaml (walk, run, walk, run, walk; 37 phases, 74 unknowns).
void plan_thesis(benchmark::State& state) {
  const walkrun::Scenario& s = thesis_scenario();
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::make_plan(s));
}
BENCHMARK(plan_thesis)->Repetitions(20)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// Issue 16's route target: tests/data/route-sprint-3.5.yaml (issue 16's sprint, which issue 17 found beyond the robot's
/// swing reach: it plans, it does not verify) from its text to an evaluable plan — 0: the route (parse, expand_route,
/// validate, plan), 1: the hand-written scenario of the same footsteps (its expanded.yaml: parse, validate, plan).
/// The target is 0 ≤ 2 × 1.
void route_sprint(benchmark::State& state) {
  static const std::string route = [] {
    std::ifstream in(std::filesystem::path(WALKRUN_TEST_DATA_DIR) / "route-sprint-3.5.yaml");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  static const std::string expanded = walkrun::scenario_yaml(walkrun::parse_scenario(route));
  const std::string& text = state.range(0) == 0 ? route : expanded;
  state.SetLabel(state.range(0) == 0 ? "route" : "expanded (hand-written)");
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::make_plan(walkrun::parse_scenario(text)));
}
BENCHMARK(route_sprint)->DenseRange(0, 1)->Repetitions(20)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// The stages of plan_thesis separately: timeline, vertical plan, timed phases, assembly (with the stance maps), solve,
/// post-processing.
void thesis_stages(benchmark::State& state) {
  const walkrun::Scenario& s = thesis_scenario();
  const walkrun::PlanStages st = walkrun::plan_stages(s);
  const int which = static_cast<int>(state.range(0));
  for (auto _ : state) {
    switch (which) {
      case 0: benchmark::DoNotOptimize(walkrun::build_timeline(s)); break;
      case 1: benchmark::DoNotOptimize(walkrun::plan_vertical(st.timeline, st.constants)); break;
      case 2: benchmark::DoNotOptimize(walkrun::schedule_phases(st.timeline, st.vertical)); break;
      case 3: benchmark::DoNotOptimize(walkrun::assemble_global_system(st.timeline, st.vertical, st.constants)); break;
      case 4: benchmark::DoNotOptimize(walkrun::solve_global_system(st.system)); break;
      default: benchmark::DoNotOptimize(walkrun::build_plan(st)); break;
    }
  }
  static const char* names[] = {"timeline", "vertical", "schedule", "assemble", "solve", "build_plan"};
  state.SetLabel(names[which]);
}
BENCHMARK(thesis_stages)->DenseRange(0, 5)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// The thesis global system solved by KLU (0) and UMFPACK (1): analysis, factorisation, solve.
void solve_thesis_system(benchmark::State& state) {
  const walkrun::PlanStages st = walkrun::plan_stages(thesis_scenario());
  const auto solver = state.range(0) == 0 ? walkrun::SparseSolver::klu : walkrun::SparseSolver::umfpack;
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::solve_global_system(st.system, solver));
  state.SetLabel(walkrun::to_string(solver));
}
BENCHMARK(solve_thesis_system)->DenseRange(0, 1)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// Issue 18's replanning target: Replanner::replan of the thesis scenario from a measured state — the plan's state
/// with the CoM moved 1 cm and its velocity 2 cm/s — to an evaluable plan of the remaining scenario (refactorisation,
/// solve, segments, Plan). 0: one mid-walk state (the middle of the first walk's single support on its first footstep, phase 4);
/// 1: 97 states spread over the whole plan in turn (walking, stances and flights), short of its last 0.2 s. Target:
/// the median ≤ a fifth of simulate_thesis's tick_median_us, measured in the same run
/// (--benchmark_filter='replan_thesis|simulate_thesis').
void replan_thesis(benchmark::State& state) {
  walkrun::Replanner replanner(thesis_scenario());
  const walkrun::Plan& nominal = replanner.nominal();
  std::vector<walkrun::MeasuredState> states;
  auto measured = [&nominal](double t) {
    const walkrun::PlanSample s = nominal.evaluate(t);
    return walkrun::MeasuredState{t, s.com + Eigen::Vector3d(0.01, -0.005, 0.0),
                                  s.com_velocity + Eigen::Vector3d(-0.02, 0.01, 0.0)};
  };
  if (state.range(0) == 0) {
    const walkrun::PlanPhase& ss = nominal.phases()[4];  // standing→computed, computed→s_0, s_0, DS, f_1 (single support)
    states.push_back(measured(0.5 * (ss.t0 + ss.t1)));
  } else {
    for (int k = 0; k < 97; ++k) states.push_back(measured((nominal.duration() - 0.2) * k / 96.0));
  }
  state.SetLabel(state.range(0) == 0 ? std::string("mid-walk, ") + walkrun::to_string(nominal.phases()[4].kind) +
                                           " at t = " + std::to_string(states.front().time) + " s"
                                     : std::string("spread over the plan"));
  std::size_t i = 0;
  // No reset between replans: a controller replans from the targets its last replan left (replan.h, "State").
  for (auto _ : state) benchmark::DoNotOptimize(replanner.replan(states[i++ % states.size()]));
}
BENCHMARK(replan_thesis)->DenseRange(0, 1)->Repetitions(20)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// One footstep move of the closed loop's step adjustment on the thesis scenario, as sim/simulation.cpp does it: the
/// StepAdjuster's law (gain plans cached after the first call), Replanner::move_footsteps to the adjusted scenario,
/// and the replan from the measured state. The state: mid single support of the first walk's second footstep with a
/// 3 cm DCM error forward (the footstep moves ≈ 0.1 m). 0: the whole move; 1: the Replanner rebuilt on the adjusted
/// scenario instead of move_footsteps (what every move cost before move_footsteps).
void step_adjust_thesis(benchmark::State& state) {
  walkrun::Replanner replanner(thesis_scenario());
  const walkrun::Plan nominal = replanner.nominal();  // a copy: move_footsteps changes the Replanner's
  const walkrun::PlanPhase& ss = nominal.phases()[4];
  const double t = 0.5 * (ss.t0 + ss.t1);
  const walkrun::PlanSample s = nominal.evaluate(t);
  const walkrun::MeasuredState m{t, s.com, s.com_velocity + Eigen::Vector3d(0.03 / nominal.constants().b, 0.0, 0.0)};
  walkrun::StepAdjuster adjuster(thesis_scenario());
  if (!adjuster.adjust(nominal, m)) {
    state.SkipWithError("no adjustment at the benchmark's state");
    return;
  }
  state.SetLabel(state.range(0) == 0 ? "adjust + move_footsteps + replan" : "adjust + new Replanner + replan");
  for (auto _ : state) {
    const std::optional<walkrun::StepAdjustment> a = adjuster.adjust(nominal, m);  // the same move every time
    if (!a) {
      state.SkipWithError("no adjustment");
      break;
    }
    if (state.range(0) == 0) {
      replanner.move_footsteps(a->scenario);
      benchmark::DoNotOptimize(replanner.replan(m));
    } else {
      walkrun::Replanner fresh(a->scenario);
      benchmark::DoNotOptimize(fresh.replan(m));
    }
  }
}
BENCHMARK(step_adjust_thesis)->DenseRange(0, 1)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// One step-timing check of the closed loop on the thesis scenario (StepAdjuster::adapt_timing: the grid and golden
/// search over the swing's touchdown, 14 plans), at the state of tests/step_adjust_test.cpp's retime: mid single
/// support of the first walk's second footstep, a 0.15 m DCM error forward, the footstep moved to its max_shift.
/// The closed loop runs it at most every 10 ms (kRetimePeriod), while the eCMP leaves the sole.
void step_timing_thesis(benchmark::State& state) {
  const walkrun::Plan nominal = walkrun::make_plan(thesis_scenario());
  const walkrun::PlanPhase& ss = nominal.phases()[4];
  const double t = 0.5 * (ss.t0 + ss.t1);
  const walkrun::PlanSample s = nominal.evaluate(t);
  const walkrun::MeasuredState m{t, s.com, s.com_velocity + Eigen::Vector3d(0.15 / nominal.constants().b, 0.0, 0.0)};
  walkrun::StepAdjuster adjuster(thesis_scenario());
  const std::optional<walkrun::StepAdjustment> a = adjuster.adjust(nominal, m);
  if (!a || !adjuster.adapt_timing(a->scenario, m)) {
    state.SkipWithError("no retime at the benchmark's state");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(adjuster.adapt_timing(a->scenario, m));
}
BENCHMARK(step_timing_thesis)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// One stance-timing check of the closed loop on the thesis scenario (StepAdjuster::adapt_stance_timing: 7
/// Replanners of retimed scenarios, each replanned), at tests/step_adjust_test.cpp's state: mid stance 1 of run 1, a
/// 0.15 m DCM error backward, the next footstep held at max_shift by follow_focus.
void stance_timing_thesis(benchmark::State& state) {
  const walkrun::Scenario& sc = thesis_scenario();
  walkrun::Replanner replanner(sc);
  const walkrun::Plan& nominal = replanner.nominal();
  int n = 1;
  std::size_t q = 0;
  while (q < nominal.phases().size() && (nominal.phases()[q].kind != walkrun::PhaseKind::stance || n-- > 0)) ++q;
  const walkrun::PlanPhase& stance = nominal.phases()[q];
  const double t = 0.5 * (stance.t0 + stance.t1);
  const walkrun::PlanSample s = nominal.evaluate(t);
  const walkrun::MeasuredState m{t, s.com, s.com_velocity + Eigen::Vector3d(-0.15 / nominal.constants().b, 0.0, 0.0)};
  walkrun::StepAdjuster adjuster(sc);
  const walkrun::Plan kept = replanner.replan(m);
  const std::optional<walkrun::StepAdjustment> a = adjuster.follow_focus(replanner, kept, m);
  if (!a || !a->clamped || !adjuster.adapt_stance_timing(a->scenario, m)) {
    state.SkipWithError("no stance retime at the benchmark's state");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(adjuster.adapt_stance_timing(a->scenario, m));
}
BENCHMARK(stance_timing_thesis)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// One sample of the thesis plan (walking, running and transition phases alike).
void sample_thesis_plan(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  double t = 0.0;
  const double dt = plan.duration() / 997.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.evaluate(t));
    t = t + dt > plan.duration() ? 0.0 : t + dt;
  }
}
BENCHMARK(sample_thesis_plan)->Repetitions(20)->ReportAggregatesOnly(true);

/// `walkrun verify thesis.yaml` without the file output: plan, certificates, CVODE, every solver route,
/// adaptive quadrature and the GiNaC checks (100 samples each). Target ≤ 5 s.
void verify_thesis(benchmark::State& state) {
  const walkrun::Scenario& s = thesis_scenario();
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::verify_scenario(s));
}
BENCHMARK(verify_thesis)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// certify() of the thesis plan alone: continuity, conditions, feasibility from sampled states (201 per phase).
void certify_thesis(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::certify(plan));
}
BENCHMARK(certify_thesis)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// A 100-scenario sweep as `walkrun verify --sweep` runs it (CVODE and solver routes on every 10th); the
/// counter is scenarios per second. Target ≥ 50/s.
void sweep_100(benchmark::State& state) {
  walkrun::SweepOptions o;
  o.count = 100;
  o.seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::run_sweep(o));
  state.counters["scenarios/s"] = benchmark::Counter(100.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(sweep_100)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// `walkrun simulate thesis.yaml --no-replan` without output or renderings (10.3 s simulated: settle, plan, hold;
/// torque limits off as in the thesis). Counters: real-time factor (issue 17's target ≥ 4), QP and whole-tick
/// (dynamics + controller) medians measured inside the run (targets ≤ 20 µs and ≤ 200 µs). 0: the default anchor
/// friction; 1: the Stribeck friction (ContactParameters::Friction), the default before, for a comparison in one run.
void simulate_thesis(benchmark::State& state) {
  const walkrun::Plan plan = walkrun::make_plan(thesis_scenario());
  const walkrun::RobotModel robot = walkrun::load_robot_model(walkrun::toro_urdf_path());
  walkrun::SimulationOptions o;
  o.frame_period = 0.0;
  if (state.range(0) == 1) o.contact.friction = walkrun::ContactParameters::Friction::stribeck;
  state.SetLabel(state.range(0) == 1 ? "Stribeck friction" : "anchor friction");
  double rtf = 0, qp = 0, tick = 0;
  for (auto _ : state) {
    const walkrun::SimulationResult r = walkrun::simulate(robot, plan, o);
    const walkrun::SimulationSummary sum = walkrun::summarize(r);
    rtf = r.realtime_factor();
    qp = sum.qp_median_us;
    tick = sum.tick_median_us;
  }
  state.counters["realtime_factor"] = rtf;
  state.counters["qp_median_us"] = qp;
  state.counters["tick_median_us"] = tick;
}
BENCHMARK(simulate_thesis)->DenseRange(0, 1)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond);

/// The production QP solver on QPs recorded from a walk simulation (57 variables), cold and warm-started from the
/// previous tick's QP (state.range(0) = 1: warm). Target median ≤ 20 µs.
void qp_recorded(benchmark::State& state) {
  static const std::vector<walkrun::RecordedQp> qps = [] {
    walkrun::SimulationOptions o;
    o.record_qp_every = 1;
    o.record_qp_limit = 400;
    o.stop_time = 1.0;
    o.frame_period = 0.0;
    return walkrun::simulate(walkrun::load_robot_model(walkrun::toro_urdf_path()), walkrun::make_plan(walk_scenario()),
                             o).qps;
  }();
  walkrun::BoxQpSolver solver(static_cast<int>(qps.front().gradient.size()));
  std::size_t i = 0;
  for (auto _ : state) {
    if (state.range(0) == 0) solver.reset();
    const walkrun::RecordedQp& q = qps[i++ % qps.size()];
    benchmark::DoNotOptimize(solver.solve(q.hessian, q.gradient, q.lower, q.upper));
  }
}
BENCHMARK(qp_recorded)->DenseRange(0, 1)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

/// The CPU model from /proc/cpuinfo ("unknown" elsewhere): machines of one kind differ by 2× and more, so every
/// figure must name the CPU it ran on (Google Benchmark prints only the core count and clock).
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("cpu_model", cpu_model());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
