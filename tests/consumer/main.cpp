// Plans the scenario given as argument through the installed library; exit 0 iff it ends at rest.
#include <walkrun/core/planner.h>
#include <walkrun/io/scenario_yaml.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  const walkrun::Plan plan = walkrun::make_plan(walkrun::load_scenario(argv[1]));
  const walkrun::PlanSample end = plan.evaluate(plan.duration());
  std::printf("duration %.3f s, final CoM speed %.3g m/s\n", plan.duration(), end.com_velocity.norm());
  return end.com_velocity.norm() < 1e-9 ? 0 : 1;
}
