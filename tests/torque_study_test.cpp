// The running torque study (issue 17, item 3; src/cli/torque_study_command.cpp, `walkrun torque-study`): a two-variant
// study of thesis.yaml through the CLI — on two MPI ranks where the build has MPI — whose rows are re-simulated here
// from scenarios written out by hand (the variant's footsteps typed in, not derived by the command's rule), the
// report drawn from it, and a broken torque-study.json refused naming its field.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "walkrun/core/replan.h"
#include "walkrun/core/step_adjust.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"

using namespace walkrun;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

int shell(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// thesis.yaml with its footsteps typed in anew: every running step and each run-to-walk landing `run_step` m long
/// instead of 0.4 m, the walking steps 0.25 m, the last footstep beside the one before it.
Scenario thesis_with_running_steps(double run_step) {
  Scenario s = load_scenario(std::string(WALKRUN_SCENARIO_DIR) + "/thesis.yaml");
  const double x[15] = {0.25,
                        0.50,
                        0.75,
                        0.75 + run_step,
                        0.75 + 2 * run_step,
                        0.75 + 3 * run_step,
                        0.75 + 4 * run_step,
                        1.00 + 4 * run_step,
                        1.25 + 4 * run_step,
                        1.25 + 5 * run_step,
                        1.25 + 6 * run_step,
                        1.25 + 7 * run_step,
                        1.25 + 8 * run_step,
                        1.50 + 8 * run_step,
                        1.50 + 8 * run_step};
  int k = 0;
  for (Sequence& seq : s.sequences)
    for (Footstep& f : seq.footsteps) f.position.x() = x[k++];
  BOOST_TEST_REQUIRE(k == 15);
  return s;
}

/// The row figures of one simulation, as the study computes them, from the library directly.
struct Figures {
  bool fell;
  double run_peak_ratio, run_knee_deg;
  double max_stop_ratio;  ///< the largest joint-stop torque over any tick / its joint's URDF effort
};

Figures simulate_figures(const Scenario& s, bool limits) {
  static const RobotModel robot = load_robot_model(toro_urdf_path());
  SimulationOptions o;
  o.step_adjustment = StepAdjustmentOptions{};  // walkrun simulate's default closed loop
  if (limits) o.controller.torque_limit_scale = 1.0;
  Replanner replanner(s);
  const SimulationResult r = simulate(robot, replanner, o);
  const SimulationSummary sum = summarize(r);
  double ratio = 0.0;
  for (std::size_t j = 0; j < sum.peak_torque_run.size(); ++j)
    if (r.torque_limits[j] > 0.0) ratio = std::max(ratio, sum.peak_torque_run[j] / r.torque_limits[j]);
  // The stops' ratio from the ticks themselves (the study takes SimulationSummary::peak_stop_torque).
  double stop = 0.0;
  for (const SimulationTick& t : r.ticks)
    for (Eigen::Index j = 0; j < t.stop_torques.size(); ++j)
      if (r.torque_limits[static_cast<std::size_t>(j)] > 0.0)
        stop = std::max(stop, std::abs(t.stop_torques(j)) / r.torque_limits[static_cast<std::size_t>(j)]);
  return {r.fell, ratio, sum.max_run_knee_flexion * (180.0 / M_PI), stop};  // as the study converts it
}

/// A study row's two simulations against `s` simulated here through the library: equal to the last bit (the
/// simulation is deterministic).
void check_figures(const nlohmann::json& row, const Scenario& s) {
  for (const bool limits : {false, true}) {
    BOOST_TEST_CONTEXT((limits ? "with" : "without") << " the limits") {
      const Figures f = simulate_figures(s, limits);
      const nlohmann::json& sim = row.at(limits ? "with_limits" : "without_limits");
      BOOST_TEST(sim.at("fell").get<bool>() == f.fell);
      BOOST_TEST(sim.at("run_peak_ratio").get<double>() == f.run_peak_ratio);
      BOOST_TEST(sim.at("run_knee_deg").get<double>() == f.run_knee_deg);
      BOOST_TEST(sim.at("max_stop_ratio").get<double>() == f.max_stop_ratio);
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_scenario_without_a_run_is_refused_with_exit_2_and_no_output) {
  const fs::path dir = fs::temp_directory_path() / ("walkrun-torque-study-walk-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string walk = std::string(WALKRUN_SCENARIO_DIR) + "/walk.yaml";
  BOOST_TEST(shell(std::string(WALKRUN_CLI) + " torque-study " + walk + " --out " + (dir / "out").string() + " 2> " +
                   (dir / "err.txt").string()) == 2);
  BOOST_TEST(read(dir / "err.txt") == "error: " + walk + ": torque-study: expected a scenario with a running sequence, got none\n");
  BOOST_TEST(!fs::exists(dir / "out"));
  // A grid point that is no valid scenario — apex 0.5 m below the 0.9 m touchdown — is refused before the first
  // variant is simulated (a valid first point would otherwise have been run), naming the point and the field.
  const std::string thesis = std::string(WALKRUN_SCENARIO_DIR) + "/thesis.yaml";
  BOOST_TEST(shell(std::string(WALKRUN_CLI) + " torque-study " + thesis + " --stance 0.12 --heights 0.86/0.90,0.9/0.5 " +
                   "--run-step-scale 1 --out " + (dir / "out").string() + " 2> " + (dir / "err.txt").string()) == 2);
  const std::string err = read(dir / "err.txt");
  BOOST_TEST(err.rfind("error: --stance/--heights/--run-step-scale: expected grid points that are valid variants of " + thesis +
                       ", got T_s 0.12 s, TD/APEX 0.9/0.5 m, step × 1: running.apex_height: expected at least",
                       0) == 0,
             err);
  BOOST_TEST(err.find("walkrun torque-study: variant") == std::string::npos, err);  // nothing simulated
  BOOST_TEST(!fs::exists(dir / "out"));
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(a_two_variant_study_matches_hand_written_scenarios_and_is_reported) {
  const fs::path dir = fs::temp_directory_path() / ("walkrun-torque-study-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string launcher;
  int ranks = 1;
#ifdef WALKRUN_MPIEXEC
  launcher = std::string(WALKRUN_MPIEXEC) + " -n 2 --oversubscribe --allow-run-as-root ";
  ranks = 2;
#endif
  const std::string thesis = std::string(WALKRUN_SCENARIO_DIR) + "/thesis.yaml";
  const std::string cmd = launcher + WALKRUN_CLI + " torque-study " + thesis +
                          " --stance 0.12 --heights 0.86/0.90 --run-step-scale 1,0.5 --out " + (dir / "out").string() +
                          " > " + (dir / "log.txt").string() + " 2>&1";
  BOOST_REQUIRE_MESSAGE(shell(cmd) == 0, cmd << "\n" << read(dir / "log.txt"));
  const nlohmann::json j = nlohmann::json::parse(read(dir / "out" / "torque-study.json"));
  BOOST_TEST(j.at("processes").get<int>() == ranks);
  BOOST_TEST(j.at("provenance").at("scenario").get<std::string>().rfind("fnv1a64:", 0) == 0);
  const nlohmann::json& rows = j.at("variants");
  BOOST_REQUIRE(rows.size() == 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const nlohmann::json& row = rows[k];
    const double step = k == 0 ? 0.4 : 0.2;
    BOOST_TEST_CONTEXT("running steps " << step << " m") {
      BOOST_TEST(row.at("index").get<std::size_t>() == k);
      BOOST_TEST(row.at("planned").get<bool>());
      // 1e-12 m: sums of a few footstep coordinates ≤ 4 m, rounded at 4e-16 each.
      BOOST_TEST(row.at("run_step_m").get<double>() == step, boost::test_tools::tolerance(1e-12));
      BOOST_TEST(row.at("verify_passed").get<bool>());
      // The variant's footsteps against the same scenario typed in by hand: 1e-12 m, a few roundings of sums ≤ 5 m.
      // Scale 1 is thesis.yaml itself, bit for bit.
      Scenario typed = thesis_with_running_steps(step);
      const Scenario thesis_yaml = load_scenario(thesis);
      std::vector<Eigen::Vector3d> original;
      for (const Sequence& seq : thesis_yaml.sequences)
        for (const Footstep& f : seq.footsteps) original.push_back(f.position);
      const nlohmann::json& footsteps = row.at("footsteps");
      BOOST_REQUIRE(footsteps.size() == 15u);
      std::size_t i = 0;
      for (Sequence& seq : typed.sequences)
        for (Footstep& f : seq.footsteps) {
          const Eigen::Vector3d p(footsteps[i][0].get<double>(), footsteps[i][1].get<double>(), footsteps[i][2].get<double>());
          if (k == 0) BOOST_TEST((p == original[i]), "footstep " << i);
          BOOST_TEST((p - f.position).norm() <= 1e-12, "footstep " << i);
          f.position = p;  // the study's own coordinates: the simulations below then see the identical scenario
          ++i;
        }
      // Simulated here through the library: the study's figures to the last bit (the simulation is deterministic).
      check_figures(row, typed);
      // The thesis' own running is what the thesis had to switch the limits off for: above a limit (2.92 × the
      // left knee's, measured).
      BOOST_TEST(row.at("without_limits").at("run_peak_ratio").get<double>() > 1.0);
      // Feasible by its rule, recomputed here from the row's own fields: false (the thesis' run falls with the limits).
      const nlohmann::json& lim = row.at("with_limits");
      BOOST_TEST(row.at("feasible").get<bool>() ==
                 (row.at("verify_passed").get<bool>() && !lim.at("fell").get<bool>() && lim.at("peak_ratio").get<double>() <= 1.0 &&
                  lim.at("max_stop_ratio").get<double>() <= 1.0));
      BOOST_TEST(!row.at("feasible").get<bool>());
      // Enforced, the QP's bound |τ| ≤ τ_max holds to its solver's tolerance (1e-9 relative of ≤ 300 N m).
      BOOST_TEST(row.at("with_limits").at("run_peak_ratio").get<double>() <= 1.0 + 1e-9);
    }
  }

  // The report draws it: the figure, the table with one row per variant, the verdict.
  BOOST_REQUIRE_MESSAGE(shell(std::string(WALKRUN_CLI) + " report " + (dir / "out").string() + " > " + (dir / "log.txt").string() +
                              " 2>&1") == 0,
                        read(dir / "log.txt"));
  const std::string html = read(dir / "out" / "report.html");
  BOOST_TEST(html.find("id=\"torque-study\"") != std::string::npos);
  BOOST_TEST(html.find("0 of 2 variants run within the torque limits") != std::string::npos);

  // A broken field is refused, naming it.
  nlohmann::json broken = j;
  broken["variants"][1]["with_limits"]["fell_at_s"] = "soon";
  fs::remove(dir / "out" / "report.html"), fs::remove(dir / "out" / "report.pdf");
  std::ofstream(dir / "out" / "torque-study.json") << broken.dump(1);
  BOOST_TEST(shell(std::string(WALKRUN_CLI) + " report " + (dir / "out").string() + " > /dev/null 2> " +
                   (dir / "err.txt").string()) == 2);
  const std::string err = read(dir / "err.txt");
  BOOST_TEST(err.find("torque-study.json: variants[1].with_limits.fell_at_s: expected a finite number, got \"soon\"") !=
                 std::string::npos,
             err);
  BOOST_TEST(!fs::exists(dir / "out" / "report.html"));
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(with_the_gait_change_stances_kept_short_the_study_finds_thesis_limits_feasible) {
  // --gait-change-stance: the walk-to-run and run-to-walk stances keep their own T_s (running.stance) and the grid's
  // T_s goes to every running footstep. At thesis-limits.yaml's own point (T_s 0.20 s, gait changes 0.12 s, TD/apex
  // 0.935/0.94 m, its steps) the variant is thesis-limits.yaml itself, footstep for footstep, and the study calls it
  // feasible: the verdict can say yes. The same point with every stance at 0.20 s (the study's rule before, and its
  // default) is not plannable: the walk-to-run stance's quartic rises by g·T²/12 = 3.3 cm before a rising takeoff,
  // past the 0.94 m apex (docs/simulation.md) — which is why the default grid found nothing. And a run that stands
  // only on a joint's stop is no feasible one.
  const fs::path dir = fs::temp_directory_path() / ("walkrun-torque-study-gc-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string limits = std::string(WALKRUN_SCENARIO_DIR) + "/thesis-limits.yaml";
  const auto study = [&](const std::string& extra, const std::string& name,
                         const std::string& point = "--stance 0.2 --heights 0.935/0.94") {
    const std::string cmd = std::string(WALKRUN_CLI) + " torque-study " + limits + " " + point + " " +
                            "--run-step-scale 1 " + extra + " --out " + (dir / name).string() + " > " +
                            (dir / "log.txt").string() + " 2>&1";
    BOOST_REQUIRE_MESSAGE(shell(cmd) == 0, cmd << "\n" << read(dir / "log.txt"));
    return nlohmann::json::parse(read(dir / name / "torque-study.json"));
  };
  const nlohmann::json kept = study("--gait-change-stance 0.12", "kept");
  BOOST_TEST(kept.at("grid").at("gait_change_stance_s").get<double>() == 0.12);
  const nlohmann::json& row = kept.at("variants").at(0);
  BOOST_TEST(row.at("gait_change_stance_s").get<double>() == 0.12);
  const Scenario shipped = load_scenario(limits);
  std::size_t i = 0;
  for (const Sequence& seq : shipped.sequences)
    for (const Footstep& f : seq.footsteps) {
      const nlohmann::json& p = row.at("footsteps").at(i++);
      BOOST_TEST((Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()) == f.position), "footstep " << i);
    }
  BOOST_TEST(row.at("verify_passed").get<bool>());
  // The shipped scenario simulated through the library gives the row's figures bit for bit: the variant is it.
  check_figures(row, shipped);
  BOOST_TEST(row.at("without_limits").at("run_peak_ratio").get<double>() > 1.0);  // the limits bind (1.55 ×, measured)
  BOOST_TEST(row.at("with_limits").at("max_stop_ratio").get<double>() <= 0.25);  // the elbows' 3.6 N m of 40, measured
  BOOST_TEST(row.at("feasible").get<bool>());
  BOOST_REQUIRE_MESSAGE(shell(std::string(WALKRUN_CLI) + " report " + (dir / "kept").string() + " > " +
                              (dir / "log.txt").string() + " 2>&1") == 0,
                        read(dir / "log.txt"));
  const std::string html = read(dir / "kept" / "report.html");
  BOOST_TEST(html.find("1 of 1 variants run within the torque limits") != std::string::npos);
  BOOST_TEST(html.find("0.200 (0.120)") != std::string::npos);  // the table's T_s with the gait changes'

  const nlohmann::json uniform = study("", "uniform");
  BOOST_TEST(uniform.at("grid").at("gait_change_stance_s").is_null());
  const nlohmann::json& u = uniform.at("variants").at(0);
  BOOST_TEST(u.at("gait_change_stance_s").get<double>() == 0.2);
  BOOST_TEST(!u.at("planned").get<bool>());
  BOOST_TEST(u.at("planning_error").get<std::string>().find("expected a rising takeoff") != std::string::npos,
             u.at("planning_error").get<std::string>());
  BOOST_TEST(!u.at("feasible").get<bool>());

  // Standing to standing with the limits is not enough: at T_s 0.15 s and TD 0.93 m the run does not fall, but a
  // knee's stop holds it with more than its 180 N m (the right knee's, 7.4 × = 1.34 kN m, measured) — infeasible by
  // the stop rule alone. (At 0.14 s, this point before the torso's roll was held, it now falls.)
  const nlohmann::json leaning = study("--gait-change-stance 0.12", "leaning", "--stance 0.15 --heights 0.93/0.94");
  const nlohmann::json& l = leaning.at("variants").at(0);
  BOOST_TEST(l.at("verify_passed").get<bool>());
  BOOST_TEST(!l.at("with_limits").at("fell").get<bool>());
  BOOST_TEST(l.at("with_limits").at("peak_ratio").get<double>() <= 1.0 + 1e-9);  // the QP's bound, as above
  BOOST_TEST(l.at("with_limits").at("max_stop_ratio").get<double>() > 1.0);
  BOOST_TEST(!l.at("feasible").get<bool>());
  fs::remove_all(dir);
}
