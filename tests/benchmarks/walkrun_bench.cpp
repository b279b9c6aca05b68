// walkrun-bench: Google Benchmark suite (Release; not run by CI). docs/performance.md lists the medians.
//   build/bin/walkrun-bench --benchmark_filter=<name>
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "walkrun/core/planner.h"
#include "walkrun/core/running.h"
#include "walkrun/io/scenario_yaml.h"

namespace {

const walkrun::Scenario& walk_scenario() {
  static const walkrun::Scenario s = walkrun::load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml");
  return s;
}

walkrun::RunningSequenceInput ten_stance_run() {
  walkrun::RunningSequenceInput in;
  in.gravity = 9.81;
  for (int i = 0; i < 10; ++i) in.feet.emplace_back(0.05 + 0.4 * i, i % 2 == 0 ? 0.1 : -0.1, 0.0);
  in.first_touchdown = {0.0, 0.05, 0.86};
  in.first_touchdown_vz = -std::sqrt(2 * 9.81 * 0.04);
  in.final_takeoff_velocity = {1.3, 0.0};
  return in;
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

/// A 10-stance run: vertical recursion, focusing maps, sparse solve (4.31). Median of 1000 single runs.
void plan_ten_stance_run(benchmark::State& state) {
  const walkrun::RunningSequenceInput in = ten_stance_run();
  for (auto _ : state) benchmark::DoNotOptimize(walkrun::plan_running_sequence(in));
}
BENCHMARK(plan_ten_stance_run)->Iterations(1)->Repetitions(1000)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
