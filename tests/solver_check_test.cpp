// Every solve route of the global system agrees with KLU, on the shipped scenarios and seeded random ones.
#include <boost/test/unit_test.hpp>

#include "test_support.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/core/planner.h"
#include "walkrun/verify/solver_check.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(all_routes_agree_on_shipped_and_random_scenarios) {
  std::vector<Scenario> scenarios;
  for (const auto& file : test::shipped_scenarios()) scenarios.push_back(load_scenario(file));
  std::mt19937 rng(2718);
  for (int k = 0; k < 30; ++k) scenarios.push_back(random_walk_run(rng));
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    BOOST_TEST_CONTEXT("scenario " << i) {
      const SolverCheckReport r = solver_check(plan_stages(scenarios[i]).system);
      BOOST_TEST(r.results.size() == 6u);
      for (const SolverResult& x : r.results) {
        BOOST_TEST_CONTEXT(x.method) {
          BOOST_TEST(x.passed());
          // The bounds derive from condest (see solver_check.cpp); the LU routes are far inside them.
          if (x.method != "cholmod_normal_equations") BOOST_TEST(x.difference <= 1e-12);
        }
      }
      BOOST_TEST(r.condest >= 1.0);
    }
  }
}
