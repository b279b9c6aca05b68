#pragma once
/// @file
/// The planner's entry point: Scenario → Timeline → waypoints → Plan.

#include "walkrun/core/plan.h"
#include "walkrun/core/scenario.h"

namespace walkrun {

/// Plans a validated scenario.
///
/// Walking (ch. 3 with 5.2.5 in all three axes): VRP waypoints (3.8) from the timeline's eCMP
/// waypoints, the two stand–walk waypoints by solve_rest_waypoints(), DCM waypoints backward
/// (3.25)/(3.27) from ξ_N = v_N, CoM waypoints forward (3.30)/(3.33) from x_1 = v_1. O(N).
/// @throws ScenarioError if the scenario is invalid or uses a gait not supported yet
[[nodiscard]] Plan make_plan(const Scenario& scenario);

}  // namespace walkrun
