// The verification suite end to end: verify.json has every figure; sweeps are reproducible and replayable.
#include <boost/test/unit_test.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "walkrun/io/scenario_yaml.h"
#include "walkrun/verify/random_scenario.h"
#include "walkrun/verify/verify.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(verify_json_lists_every_figure) {
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  VerifyOptions o;
  o.symbolic_samples = 100;
  const VerifyReport r = verify_scenario(s, o);
  const nlohmann::json j = verify_json(r, "thesis.yaml");
  for (const char* key : {"passed", "failures", "continuity", "conditions", "feasibility", "ode", "solvers",
                          "quadrature", "symbolic", "global_system"})
    BOOST_TEST(j.contains(key), key);
  BOOST_TEST(j.at("continuity").size() == r.certificates.jumps.size());
  for (const auto& f : j.at("continuity")) BOOST_TEST(f.contains("bound"));
  BOOST_TEST(j.at("passed").get<bool>() == r.passed());
  BOOST_TEST(r.passed(), verify_summary(r, "thesis.yaml"));
  BOOST_TEST(verify_summary(r, "thesis.yaml").find(r.passed() ? "PASS" : "FAIL") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(sweeps_are_reproducible_and_their_scenarios_replay) {
  SweepOptions o;
  o.count = 20;
  o.seed = 99;
  const SweepReport a = run_sweep(o), b = run_sweep(o);
  BOOST_TEST(a.passed == o.count);
  BOOST_TEST(a.ode_checked == 2);  // every 10th
  BOOST_TEST(a.worst_jump == b.worst_jump);
  BOOST_TEST(sweep_json(a).at("all_passed").get<bool>());
  // The written form of a sweep scenario parses back to the same scenario (17 significant digits).
  std::mt19937 rng(o.seed + 3);
  const Scenario s = random_walk_run(rng);
  const Scenario back = parse_scenario(scenario_yaml(s));
  BOOST_TEST(scenario_yaml(back) == scenario_yaml(s));
  BOOST_TEST(back.sequences.size() == s.sequences.size());
  BOOST_TEST((back.sequences.back().footsteps.back().position - s.sequences.back().footsteps.back().position).norm() == 0.0);
  BOOST_TEST(back.running->focus_depth == s.running->focus_depth);
}

BOOST_AUTO_TEST_CASE(a_sweep_journals_the_scenario_in_progress_and_clears_it_at_the_end) {
  // The journal is what is left to replay when a scenario aborts the process; a sweep that ends removes it.
  const std::filesystem::path journal =
      std::filesystem::temp_directory_path() / ("walkrun-journal-" + std::to_string(::getpid()) + ".yaml");
  SweepOptions o;
  o.count = 3;
  o.seed = 7;
  o.ode_every = 0;
  o.solvers_every = 0;
  o.journal = journal;
  std::ofstream(journal) << "stale";  // a journal left by an earlier, aborted sweep is replaced, then removed
  const SweepReport r = run_sweep(o);
  BOOST_TEST(r.planned == 3);
  BOOST_TEST(!std::filesystem::exists(journal));
  BOOST_TEST(r.failures.empty());
  // The provenance of a sweep names no one scenario.
  BOOST_TEST(sweep_json(r).at("provenance").at("scenario").get<std::string>() == "none");
}
