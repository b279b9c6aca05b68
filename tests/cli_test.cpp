// The CLI contract: every rejection rule gives exit status 2, one stderr line
// `error: FILE: FIELD: what is wrong (got X)` naming the field, and no output written.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kValid = R"(robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: foot_center}
running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.0}
swing:   {height: 0.08}
start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
sequences:
  - gait: walk
    footsteps:
      - {foot: right, at: [0.25, -0.1, 0.0]}
      - {foot: left, at: [0.50, 0.1, 0.0]}
)";

const std::string kRunTail = R"(  - gait: run
    footsteps:
      - {foot: right, at: [0.9, -0.1, 0.0]}
  - gait: walk
    footsteps:
      - {foot: left, at: [1.3, 0.1, 0.0]}
      - {foot: right, at: [1.3, -0.1, 0.0]}
)";

/// A run of one footstep, a walk of one footstep, a run and the final walk.
const std::string kRunWalkRunTail = R"(  - gait: run
    footsteps:
      - {foot: right, at: [0.9, -0.1, 0.0]}
  - gait: walk
    footsteps:
      - {foot: left, at: [1.3, 0.1, 0.0]}
  - gait: run
    footsteps:
      - {foot: right, at: [1.7, -0.1, 0.0]}
  - gait: walk
    footsteps:
      - {foot: left, at: [2.1, 0.1, 0.0]}
      - {foot: right, at: [2.1, -0.1, 0.0]}
)";

struct Result {
  int status;
  std::string err;
};

fs::path work_dir() {
  static const fs::path dir = fs::temp_directory_path() / ("walkrun-cli-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Result run(const std::string& args) {
  const fs::path err = work_dir() / "stderr.txt";
  const std::string cmd = std::string(WALKRUN_CLI) + " " + args + " >/dev/null 2>" + err.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "test bug: '" << from << "' not in the base scenario");
  return s.replace(at, from.size(), to);
}

/// Writes `yaml`, plans it, and checks status 2, the one-line message naming `field`, and no output.
void expect_rejected(const std::string& name, const std::string& yaml, const std::string& field) {
  BOOST_TEST_CONTEXT(name) {
    const fs::path file = work_dir() / (name + ".yaml");
    std::ofstream(file) << yaml;
    const fs::path out = work_dir() / ("out-" + name);
    const Result r = run("plan " + file.string() + " --out " + out.string());
    BOOST_TEST(r.status == 2);
    const std::string prefix = "error: " + file.string() + ": " + field;
    BOOST_TEST(r.err.rfind(prefix, 0) == 0, "stderr: " << r.err << " expected prefix: " << prefix);
    BOOST_TEST(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    BOOST_TEST(!fs::exists(out));
  }
}

Result plan(const std::string& args) { return run("plan " + args); }

}  // namespace

BOOST_AUTO_TEST_CASE(valid_scenario_plans) {
  const fs::path file = work_dir() / "valid.yaml";
  std::ofstream(file) << replace(kValid, "running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, "
                                         "min_apex_drop: 0.01, focus_depth: 0.0}\n", "");
  const fs::path out = work_dir() / "out-valid";
  const Result r = plan(file.string() + " --out " + out.string() + " --dt 0.01");
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(fs::exists(out / "trajectory.csv"));
  BOOST_TEST(fs::exists(out / "plan.json"));
  // No temporary files are left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++files;
  BOOST_TEST(files == 2);
}

BOOST_AUTO_TEST_CASE(walk_run_walk_plans_with_its_global_system) {
  for (const std::string& tail : {kRunTail, kRunWalkRunTail}) {
    const fs::path file = work_dir() / "run.yaml";
    std::ofstream(file) << kValid + tail;
    const fs::path out = work_dir() / "out-run";
    const Result r = plan(file.string() + " --out " + out.string() + " --dt 0.01");
    BOOST_TEST(r.status == 0, r.err);
    std::ifstream json(out / "plan.json");
    std::stringstream ss;
    ss << json.rdbuf();
    for (const char* key : {"\"global_system\"", "\"waypoints\"", "\"targets\"", "\"nonzeros\"", "\"solver\": \"klu\"",
                            "\"rcond\"", "\"phase\": \"flight\"", "\"gait\": \"run\""})
      BOOST_TEST(ss.str().find(key) != std::string::npos, key);
    fs::remove_all(out);
  }
}

BOOST_AUTO_TEST_CASE(every_rejection_rule_exits_2_and_names_the_field) {
  struct Case {
    const char* name;
    std::string yaml;
    const char* field;
  };
  const std::string v = kValid;
  const Case cases[] = {
      {"unknown_key", v + "colour: red\n", "colour"},
      {"unknown_nested_key", replace(v, "swing:   {height: 0.08}", "swing:   {height: 0.08, width: 1}"), "swing.width"},
      {"missing_key", replace(v, "vrp_height: 0.85, ", ""), "walking.vrp_height"},
      {"missing_section", replace(v, "start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}\n", ""), "start"},
      {"wrong_type_number", replace(v, "mass: 79.2", "mass: heavy"), "robot.mass"},
      {"wrong_type_mapping", replace(v, "swing:   {height: 0.08}", "swing:   [0.08]"), "swing"},
      {"wrong_type_vector", replace(v, "left: [0.0, 0.1, 0.0]", "left: [0.0, 0.1]"), "start.left"},
      {"wrong_type_list", replace(v, "footsteps:\n      - {foot: right, at: [0.25, -0.1, 0.0]}\n      - {foot: left, at: [0.50, 0.1, 0.0]}",
                                  "footsteps: 3"), "sequences[0].footsteps"},
      {"non_finite_nan", replace(v, "mass: 79.2", "mass: .nan"), "robot.mass"},
      {"non_finite_inf", replace(v, "gravity: 9.81", "gravity: .inf"), "robot.gravity"},
      {"non_finite_footstep", replace(v, "at: [0.25, -0.1, 0.0]", "at: [0.25, .inf, 0.0]"), "sequences[0].footsteps[0].at[1]"},
      {"negative_mass", replace(v, "mass: 79.2", "mass: -79.2"), "robot.mass"},
      {"zero_gravity", replace(v, "gravity: 9.81", "gravity: 0"), "robot.gravity"},
      {"zero_foot_length", replace(v, "length: 0.22", "length: 0"), "robot.foot.length"},
      {"zero_foot_width", replace(v, "width: 0.10", "width: 0"), "robot.foot.width"},
      {"zero_vrp_height", replace(v, "vrp_height: 0.85", "vrp_height: 0"), "walking.vrp_height"},
      {"zero_double_support", replace(v, "double_support: 0.12", "double_support: 0"), "walking.double_support"},
      {"negative_single_support", replace(v, "single_support: 0.60", "single_support: -0.6"), "walking.single_support"},
      {"bad_ecmp", replace(v, "ecmp: foot_center", "ecmp: toe"), "walking.ecmp"},
      {"heel_to_toe_off_the_sole", replace(v, "ecmp: foot_center", "ecmp: heel_to_toe, heel_to_toe: 0.2"), "walking.heel_to_toe"},
      {"negative_heel_to_toe", replace(v, "ecmp: foot_center", "ecmp: heel_to_toe, heel_to_toe: -0.01"), "walking.heel_to_toe"},
      {"zero_transfer", replace(v, "ecmp: foot_center", "ecmp: foot_center, transfer: 0"), "walking.transfer"},
      {"zero_swing_height", replace(v, "height: 0.08", "height: 0"), "swing.height"},
      {"overlapping_start_feet", replace(v, "left: [0.0, 0.1, 0.0]", "left: [0.0, -0.05, 0.0]"), "start.left"},
      {"bad_foot", replace(v, "foot: right", "foot: middle"), "sequences[0].footsteps[0].foot"},
      {"feet_do_not_alternate", replace(v, "foot: left", "foot: right"), "sequences[0].footsteps[1].foot"},
      {"bad_gait", replace(v, "gait: walk", "gait: jog"), "sequences[0].gait"},
      {"empty_sequences", v.substr(0, v.find("  - gait")) .replace(v.find("sequences:"), 10, "sequences: []"), "sequences"},
      {"empty_footsteps", replace(v, "footsteps:\n      - {foot: right, at: [0.25, -0.1, 0.0]}\n      - {foot: left, at: [0.50, 0.1, 0.0]}",
                                  "footsteps: []"), "sequences[0].footsteps"},
      {"first_not_walk", replace(v, "gait: walk", "gait: run"), "sequences[0].gait"},
      {"last_not_walk", v + "  - gait: run\n    footsteps:\n      - {foot: right, at: [0.9, -0.1, 0.0]}\n", "sequences[1].gait"},
      {"gaits_do_not_alternate", v + "  - gait: walk\n    footsteps:\n      - {foot: right, at: [0.75, -0.1, 0.0]}\n", "sequences[1].gait"},
      {"run_without_running", replace(v, "running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.0}\n", "") + kRunTail, "running"},
      {"zero_stance", replace(v, "stance: 0.12", "stance: 0") + kRunTail, "running.stance"},
      {"apex_below_touchdown", replace(v, "apex_height: 0.90", "apex_height: 0.80") + kRunTail, "running.apex_height"},
      {"negative_focus_depth", replace(v, "focus_depth: 0.0", "focus_depth: -0.3") + kRunTail, "running.focus_depth"},
      {"missing_running_key", replace(v, ", focus_depth: 0.0", "") + kRunTail, "running.focus_depth"},
      {"final_walk_of_one_footstep_after_a_run",
       v + kRunTail.substr(0, kRunTail.rfind("      - {foot: right")), "sequences[2].footsteps"},
      {"single_support_not_longer_than_the_stance",
       replace(v, "single_support: 0.60", "single_support: 0.12") + kRunTail, "walking.single_support"},
      {"one_footstep_walk_between_runs_too_short",
       replace(v, "single_support: 0.60", "single_support: 0.24") + kRunWalkRunTail, "walking.single_support"},
      {"unreachable_apex", replace(replace(v, "apex_height: 0.90", "apex_height: 0.40"), "touchdown_height: 0.86",
                                   "touchdown_height: 0.30") + kRunTail, "sequences[1] (run): stance 1: expected an apex"},
      {"not_a_mapping", "- 1\n- 2\n", "(document)"},
      {"yaml_syntax", "robot: {mass: [1, 2}\n", "line "},
  };
  for (const Case& c : cases) expect_rejected(c.name, c.yaml, c.field);
}

BOOST_AUTO_TEST_CASE(missing_file_and_bad_options) {
  const fs::path out = work_dir() / "out-missing";
  Result r = plan("/nonexistent/scenario.yaml --out " + out.string());
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.err.rfind("error: /nonexistent/scenario.yaml: cannot open file", 0) == 0, r.err);
  BOOST_TEST(!fs::exists(out));

  const std::string walk = std::string(WALKRUN_SCENARIO_DIR) + "/walk.yaml";
  r = plan(walk + " --out " + out.string() + " --dt -1");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.err.rfind("error: --dt: expected", 0) == 0, r.err);
  BOOST_TEST(!fs::exists(out));

  r = plan(walk);  // --out missing
  BOOST_TEST(r.status == 2);
  r = run("frobnicate");
  BOOST_TEST(r.status == 2);
}

BOOST_AUTO_TEST_CASE(verify_writes_verify_json_and_rejects_bad_input) {
  const std::string walk = std::string(WALKRUN_SCENARIO_DIR) + "/walk.yaml";
  const fs::path out = work_dir() / "out-verify";
  Result r = run("verify " + walk + " --out " + out.string() + " --symbolic-samples 5");
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(fs::exists(out / "verify.json"));
  fs::remove_all(out);
  for (const std::string& args : {std::string("verify --out ") + out.string(),  // neither SCENARIO nor --sweep
                                  "verify " + walk + " --sweep 3 --out " + out.string(),  // both
                                  "verify --sweep 0 --out " + out.string(),
                                  "verify " + walk + " --symbolic-samples 0 --out " + out.string(),
                                  "verify /nonexistent.yaml --out " + out.string()}) {
    BOOST_TEST_CONTEXT(args) {
      r = run(args);
      BOOST_TEST(r.status == 2);
      BOOST_TEST(r.err.rfind("error: ", 0) == 0, r.err);
      BOOST_TEST(!fs::exists(out));
    }
  }
  r = run("verify --sweep 3 --seed 5 --out " + out.string());
  BOOST_TEST(r.status == 0, r.err);
  BOOST_TEST(fs::exists(out / "sweep.json"));
  fs::remove_all(out);
}

BOOST_AUTO_TEST_CASE(version_and_help) {
  Result r = run("--version");
  BOOST_TEST(r.status == 0);
  r = run("--help");
  BOOST_TEST(r.status == 0);
}

BOOST_AUTO_TEST_CASE(simulate_rejects_a_robot_without_two_feet_and_writes_nothing) {
  // The shipped model with its right foot renamed: the robot has no link right_foot.
  std::ifstream in(std::string(WALKRUN_SIM_MODEL_DIR) + "/toro.urdf");
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string text = urdf.str();
  for (std::size_t at = text.find("\"right_foot\""); at != std::string::npos; at = text.find("\"right_foot\"", at))
    text.replace(at, 12, "\"right_shoe\"");
  const fs::path robot = work_dir() / "one-foot.urdf";
  std::ofstream(robot) << text;
  const fs::path scenario = work_dir() / "walk2.yaml";
  std::ofstream(scenario) << kValid;
  const fs::path out = work_dir() / "out-sim";
  const Result r = run("simulate " + scenario.string() + " --robot " + robot.string() + " --out " + out.string());
  BOOST_TEST(r.status == 2, r.err);
  BOOST_TEST(r.err.find(robot.string()) != std::string::npos, r.err);
  BOOST_TEST(r.err.find("right_foot") != std::string::npos, r.err);
  BOOST_TEST(!fs::exists(out));
  // A scenario that does not parse is bad input too.
  const fs::path bad = work_dir() / "bad-sim.yaml";
  std::ofstream(bad) << replace(kValid, "mass: 79.2", "mass: -1");
  BOOST_TEST(run("simulate " + bad.string() + " --out " + out.string()).status == 2);
  BOOST_TEST(!fs::exists(out));
}

BOOST_AUTO_TEST_CASE(cleanup) { fs::remove_all(work_dir()); }
