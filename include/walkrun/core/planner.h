#pragma once
/// @file
/// The planner's entry point: Scenario → Timeline → vertical plan (5.1) → global horizontal system (5.2)
/// → Plan. Each stage is a value the next one reads; plan_stages() returns them all (for verification),
/// make_plan() only the Plan.

#include <string>

#include "walkrun/core/global_system.h"
#include "walkrun/core/plan.h"
#include "walkrun/core/scenario.h"
#include "walkrun/core/sparse_solve.h"
#include "walkrun/core/timeline.h"
#include "walkrun/core/vertical_plan.h"

namespace walkrun {

/// Options of the planner.
struct PlannerOptions {
  SparseSolver solver = SparseSolver::klu;  ///< solver of the global system (docs/performance.md: why KLU)
};

/// Every intermediate value of one planning run.
struct PlanStages {
  PlanConstants constants;
  Timeline timeline;       ///< phases with the flight durations of the vertical plan filled in
  VerticalPlan vertical;
  GlobalSystem system;
  GlobalSolution solution;
};

/// Runs the stages up to the solved global system.
/// @throws ScenarioError if the scenario is invalid
/// @throws std::invalid_argument if it is valid but not plannable (an unreachable apex, a pulling leg force, …),
///         naming the sequence and stance
[[nodiscard]] PlanStages plan_stages(const Scenario& scenario, const PlannerOptions& options = {});

/// Post-processing (5.54)–(5.56): the evaluable Plan of solved stages.
[[nodiscard]] Plan build_plan(const PlanStages& stages);

/// Plans a scenario: build_plan(plan_stages(scenario, options)).
[[nodiscard]] Plan make_plan(const Scenario& scenario, const PlannerOptions& options = {});

}  // namespace walkrun
