// docs/errors.md as a test: one test case per row of its tables (ERROR_ROW(section, name) is row `section.name`),
// each running the real CLI on an input it constructs and checking the exit status, that stderr is one line
// starting with the documented prefix (file and field), and that no output was written; and one test case that
// the set of row ids in docs/errors.md is the set of ids covered here, both ways.
//
// The first check of a row is its documented example: the row's message in docs/errors.md must start with the
// same prefix and its exit status be the same. WALKRUN_ERRORS_EXAMPLES=FILE appends each row's real message to
// FILE (`id<TAB>status<TAB>message`), which is how the messages in docs/errors.md were copied from real runs.
// Every command runs in its row's own directory with relative names, so the messages name files as a user would.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "cli_scenarios.h"
#include "file_tree.h"
#include "walkrun/io/scenario_yaml.h"

namespace fs = std::filesystem;
using walkrun::test::kRunTail;
using walkrun::test::kRunWalkRunTail;
using walkrun::test::kValid;

namespace {

// ---- the scenarios the rows start from ----------------------------------------------------------------------

const std::string kRunning =
    "running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.0}\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "test bug: '" << from << "' not in the text");
  return s.replace(at, from.size(), to);
}

/// A walk of `n` footsteps 0.25 m apart (one per line, the shipped layout, ≈ 46 bytes each).
std::string long_walk(std::size_t n) {
  std::string y = replace(kValid, kRunning, "");
  y = y.substr(0, y.find("      - {foot: right"));
  y.reserve(y.size() + 48 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool right = k % 2 == 0;
    y += std::string("      - {foot: ") + (right ? "right" : "left") + ", at: [" + std::to_string(0.25 * double(k + 1)) +
         (right ? ", -0.1, 0.0]}\n" : ", 0.1, 0.0]}\n");
  }
  return y;
}

std::string shipped_urdf() { return walkrun::test::read_file(fs::path(WALKRUN_SIM_MODEL_DIR) / "toro.urdf"); }

// ---- docs/errors.md -------------------------------------------------------------------------------------------

struct DocRow {
  std::string message;  ///< the example message, unescaped (`\|` → `|`)
  std::string status;   ///< the exit status column
};

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cells.back() += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.emplace_back();
    } else {
      cells.back() += line[i];
    }
  }
  return cells;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// A code span's text: `x` or `` x `` (for a message holding a backtick).
std::string code_span(const std::string& cell) {
  std::string s = trim(cell);
  if (s.size() >= 4 && s.rfind("``", 0) == 0 && s.compare(s.size() - 2, 2, "``") == 0) return trim(s.substr(2, s.size() - 4));
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') return s.substr(1, s.size() - 2);
  return "";
}

struct Doc {
  std::map<std::string, DocRow> rows;
  std::vector<std::string> problems;  ///< malformed or repeated rows
};

/// The rows of docs/errors.md's tables: lines `| \`id\` | rule | \`message\` | status |`.
const Doc& doc() {
  static const Doc d = [] {
    Doc out;
    std::ifstream in(fs::path(WALKRUN_DOCS_DIR) / "errors.md");
    BOOST_REQUIRE_MESSAGE(in, "cannot read " << WALKRUN_DOCS_DIR << "/errors.md");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.rfind("| `", 0) != 0) continue;
      const std::vector<std::string> cells = split_cells(line);
      const std::string where = "docs/errors.md:" + std::to_string(n);
      if (cells.size() != 6 || !trim(cells[5]).empty()) {
        out.problems.push_back(where + ": expected 4 cells (id, rule, message, status)");
        continue;
      }
      const std::string id = code_span(cells[1]), message = code_span(cells[3]);
      if (id.empty() || message.empty()) {
        out.problems.push_back(where + ": expected the id and the message as code spans");
        continue;
      }
      if (!out.rows.emplace(id, DocRow{message, trim(cells[4])}).second)
        out.problems.push_back(where + ": row id " + id + " again");
    }
    return out;
  }();
  return d;
}

// ---- running the CLI ------------------------------------------------------------------------------------------

fs::path work_root() {
  static const fs::path dir = fs::temp_directory_path() / ("walkrun-errors-test-" + std::to_string(::getpid()));
  return dir;
}

std::string sh(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Result {
  int status = -1;
  std::string err;
};

/// The row ids the test cases below cover.
std::set<std::string>& covered() {
  static std::set<std::string> ids;
  return ids;
}
bool cover(const char* id) { return covered().insert(id).second; }

/// The command prefix under which file modes apply to walkrun: none (" ") for a user other than root. Root reads and
/// writes whatever the mode (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH), so as root it is setpriv without those two
/// capabilities, once a probe shows that it cannot read a file of mode 000 then; "" if it can (the permission rows
/// are then skipped with a message).
std::string permission_wrapper() {
  static const std::string w = [] {
    if (::geteuid() != 0) return std::string(" ");
    fs::create_directories(work_root());
    const fs::path probe = work_root() / "permission-probe";
    std::ofstream(probe) << "x";
    fs::permissions(probe, fs::perms::none);
    const std::string drop = "setpriv --bounding-set=-dac_override,-dac_read_search";
    const auto status = [](const std::string& cmd) {
      const int raw = std::system((cmd + " >/dev/null 2>&1").c_str());
      return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    };
    // setpriv itself must work (it needs CAP_SETPCAP), and then the mode must stop cat.
    const bool works = status(drop + " true") == 0 && status(drop + " cat " + sh(probe.string())) != 0;
    fs::remove(probe);
    return works ? drop : std::string();
  }();
  return w;
}

/// One row of docs/errors.md: its own directory (the working directory of its commands) and its checks.
class Row {
 public:
  explicit Row(std::string id) : id_(std::move(id)), dir_(work_root() / id_) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  Row(const Row&) = delete;
  Row& operator=(const Row&) = delete;

  [[nodiscard]] const fs::path& dir() const { return dir_; }
  [[nodiscard]] bool checked() const { return checks_ > 0 || skipped_; }
  /// A row that cannot be checked here (said in the test log, not a failure).
  void skip(const std::string& why) {
    BOOST_TEST_MESSAGE(id_ << " skipped: " << why);
    skipped_ = true;
  }

  /// Writes `bytes` to `name` in the row's directory; returns `name`.
  std::string write(const std::string& name, const std::string& bytes) const {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return name;
  }

  /// Runs `[wrapper] walkrun ARGS` in the row's directory, or in its subdirectory `sub` (stdout discarded, 5 min
  /// at most: no row needs more than seconds unless walkrun fails to refuse its input).
  [[nodiscard]] Result run(const std::string& args, const std::string& wrapper = "", const std::string& sub = "") const {
    const fs::path err = work_root() / (id_ + ".stderr");
    const std::string cmd = "cd " + sh((dir_ / sub).string()) + " && timeout 300 " + wrapper + " " + WALKRUN_CLI + " " + args +
                            " >/dev/null 2>" + sh(err.string());
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, walkrun::test::read_file(err)};
  }

  /// Checks a rejection: the exit status, one line on stderr starting with `prefix`, and that `absent` (relative to
  /// the row's directory; the output folder) does not exist. The first check of a row is its documented example.
  void expect(const Result& r, int status, const std::string& prefix, const std::vector<std::string>& absent = {"out"}) {
    BOOST_TEST_CONTEXT(id_ << ": " << r.err) {
      BOOST_TEST(r.status == status);
      BOOST_TEST((!r.err.empty() && r.err.back() == '\n' && std::count(r.err.begin(), r.err.end(), '\n') == 1),
                 "expected one line on stderr");
      BOOST_TEST(r.err.rfind(prefix, 0) == 0, "expected the prefix " << prefix);
      for (const std::string& a : absent) BOOST_TEST(!fs::exists(fs::symlink_status(dir_ / a)), a << " was written");
      if (checks_++ == 0) {
        if (const char* f = std::getenv("WALKRUN_ERRORS_EXAMPLES"); f != nullptr && *f != '\0')
          std::ofstream(f, std::ios::app) << id_ << '\t' << r.status << '\t' << r.err.substr(0, r.err.find('\n')) << '\n';
        const auto it = doc().rows.find(id_);
        BOOST_TEST_REQUIRE((it != doc().rows.end()), "no row " << id_ << " in docs/errors.md");
        BOOST_TEST(it->second.status == std::to_string(status), "the exit status in docs/errors.md");
        BOOST_TEST(it->second.message.rfind(prefix, 0) == 0,
                   "docs/errors.md's message " << it->second.message << " does not start with " << prefix);
      }
    }
  }

  /// run() then expect().
  void rejects(const std::string& args, int status, const std::string& prefix,
               const std::vector<std::string>& absent = {"out"}) {
    expect(run(args), status, prefix, absent);
  }

  /// Writes `yaml` to NAME.yaml, plans it with --out out, and expects exit 2 and `error: NAME.yaml: FIELD`.
  void rejects_scenario(const std::string& name, const std::string& yaml, const std::string& field) {
    const std::string file = write(name + ".yaml", yaml);
    rejects("plan " + file + " --out out", 2, "error: " + file + ": " + field);
  }

  /// Also contains `part` (for a message whose prefix cannot say it all).
  void expect_contains(const Result& r, const std::string& part) const {
    BOOST_TEST(r.err.find(part) != std::string::npos, id_ << ": expected '" << part << "' in " << r.err);
  }

 private:
  std::string id_;
  fs::path dir_;
  int checks_ = 0;
  bool skipped_ = false;
};

}  // namespace

/// ERROR_ROW(section, name) { … } is the test case of row `section.name` of docs/errors.md; its body gets `row`.
#define ERROR_ROW(section, name)                                                                \
  static void section##_##name##_row(Row& row);                                                 \
  [[maybe_unused]] static const bool section##_##name##_covered = cover(#section "." #name);  \
  BOOST_AUTO_TEST_CASE(section##_##name) {                                                      \
    Row row(#section "." #name);                                                                \
    section##_##name##_row(row);                                                                \
    BOOST_TEST(row.checked(), "row " #section "." #name " checked nothing");                    \
  }                                                                                             \
  static void section##_##name##_row(Row& row)

// ---- the scenario file ----------------------------------------------------------------------------------------

ERROR_ROW(file, missing) {
  row.rejects("plan missing.yaml --out out", 2, "error: missing.yaml: cannot open file (No such file or directory)");
  row.rejects("plan no/such/dir/walk.yaml --out out", 2, "error: no/such/dir/walk.yaml: cannot open file");
}

ERROR_ROW(file, empty_name) { row.rejects("plan '' --out out", 2, "error: SCENARIO: expected a scenario file, got ''"); }

ERROR_ROW(file, directory) {
  fs::create_directories(row.dir() / "scenarios.yaml");
  row.rejects("plan scenarios.yaml --out out", 2, "error: scenarios.yaml: expected a scenario file, got a directory");
}

ERROR_ROW(file, unreadable) {
  // Mode 000. Root reads any mode (CAP_DAC_OVERRIDE): then walkrun runs without that capability (setpriv).
  const std::string wrapper = permission_wrapper();
  if (wrapper.empty()) return row.skip("running as root, and setpriv cannot drop CAP_DAC_OVERRIDE here");
  const std::string file = row.write("secret.yaml", kValid);
  fs::permissions(row.dir() / file, fs::perms::none);
  row.expect(row.run("plan " + file + " --out out", wrapper), 2, "error: secret.yaml: cannot open file (Permission denied)");
}

ERROR_ROW(file, read_error) {
  // A file that opens but whose read(2) fails: /proc/self/mem at offset 0 (unmapped) gives EIO, to root too.
  row.rejects("plan /proc/self/mem --out out", 2, "error: /proc/self/mem: cannot read file (Input/output error)");
}

ERROR_ROW(file, too_large) {
  // 10⁶ footsteps in the shipped layout (46 MB), generated here: refused by its size before it is parsed.
  const std::string file = row.write("million.yaml", long_walk(1'000'000));
  BOOST_TEST(fs::file_size(row.dir() / file) > walkrun::kMaxScenarioFileBytes);
  row.rejects("plan " + file + " --out out", 2, "error: million.yaml: expected a scenario file of at most 16 MiB, got ");
  // One byte over the limit (a comment after a valid scenario).
  const std::string over = row.write("over.yaml", kValid + "#" + std::string(walkrun::kMaxScenarioFileBytes - kValid.size(), 'x'));
  BOOST_TEST(fs::file_size(row.dir() / over) == walkrun::kMaxScenarioFileBytes + 1);
  row.rejects("plan " + over + " --out out", 2, "error: over.yaml: expected a scenario file of at most 16 MiB, got 16.0 MiB (16777217 bytes)");
  fs::remove(row.dir() / file);
  fs::remove(row.dir() / over);
}

ERROR_ROW(file, endless) {
  // A file that is not a regular one and does not end: refused once it has given more than the limit.
  row.rejects("plan /dev/zero --out out", 2, "error: /dev/zero: expected a scenario file of at most 16 MiB, got more than that");
}

// ---- the scenario text ----------------------------------------------------------------------------------------

ERROR_ROW(yaml, empty) {
  row.rejects_scenario("empty", "", "(document): expected a mapping (got an empty document)");
  row.rejects_scenario("comment", "# nothing but a comment\n\n", "(document): expected a mapping (got an empty document)");
}

ERROR_ROW(yaml, not_utf8) {
  // Random bytes (NUL included), seeded: a binary file.
  std::mt19937 rng(15);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
  BOOST_TEST(bytes.find('\0') != std::string::npos);
  const std::string file = row.write("binary.yaml", bytes);
  const Result r = row.run("plan " + file + " --out out");
  row.expect(r, 2, "error: binary.yaml: line ");
  row.expect_contains(r, ": expected UTF-8 text without control characters");
  // Latin-1 text: 'ö' is the byte 0xf6.
  row.rejects_scenario("latin1", replace(kValid, "sequences:", "# gr\xf6\xdf" "e\nsequences:"), "line 6, column 5: expected UTF-8 text");
}

ERROR_ROW(yaml, control_character) {
  // A NUL after a valid scenario: yaml-cpp would end the document there and ignore the rest.
  row.rejects_scenario("nul", kValid + std::string(1, '\0') + "colour: red\n",
                       "line 11, column 1: expected UTF-8 text without control characters other than tab, LF and CR");
  row.rejects_scenario("escape", replace(kValid, "mass: 79.2", "mass: 79.2\x1b[0m"), "line 1, column 21: expected UTF-8 text");
}

ERROR_ROW(yaml, syntax) {
  row.rejects_scenario("tabs", "robot:\n\tmass: 79.2\n", "line 2, column ");
  row.rejects_scenario("garbage", "{{{ garbage ]]] :::\n", "line 1, column ");
  row.rejects_scenario("unclosed", replace(kValid, "[0.25, -0.1, 0.0]", "[0.25, -0.1, 0.0"), "line ");
}

ERROR_ROW(yaml, not_a_mapping) {
  row.rejects_scenario("list", "- 1\n- 2\n", "(document): expected a mapping (got a list)");
  row.rejects_scenario("scalar", "hello\n", "(document): expected a mapping (got 'hello')");
}

ERROR_ROW(yaml, several_documents) {
  row.rejects_scenario("two", kValid + "---\ncolour: red\n", "(document): expected one YAML document (got a second document after ---)");
  row.rejects_scenario("trailing", kValid + "---\n", "(document): expected one YAML document");
}

ERROR_ROW(yaml, too_many_nodes) {
  // 5 MB of `0,`: one node more than the limit, counted before yaml-cpp builds any (docs/errors.md, "Huge files").
  std::string text = "colour: [";
  for (std::size_t k = 0; k < walkrun::kMaxScenarioNodes; ++k) text += "0,";
  const std::string file = row.write("zeros.yaml", text + "0]\n");
  row.rejects("plan " + file + " --out out", 2,
              "error: zeros.yaml: line 1, column 5000004: expected at most 2500000 YAML nodes (keys, values, lists and mappings) (got node 2500001 here)");
}

ERROR_ROW(yaml, too_deep) {
  row.rejects_scenario("deep", "robot: " + std::string(100'000, '['), "line 1, column ");
}

// ---- keys and types -------------------------------------------------------------------------------------------

ERROR_ROW(keys, unknown) {
  row.rejects_scenario("colour", kValid + "colour: red\n", "colour: expected a known key (robot, walking, running, swing, start, sequences, route)");
  row.rejects_scenario("nested", replace(kValid, "{height: 0.08}", "{height: 0.08, width: 1}"), "swing.width: expected a known key");
  // A key with a line break (a quoted scalar may hold any character) is shown escaped, on one line.
  row.rejects_scenario("newline", kValid + "\"col\\nour\": red\n", "col\\x0aour: expected a known key");
}

ERROR_ROW(keys, duplicate) {
  row.rejects_scenario("twice", replace(kValid, "mass: 79.2,", "mass: 79.2, mass: 60,"),
                       "robot.mass: expected each key once in a mapping (first on line 1)");
}

ERROR_ROW(keys, missing) {
  row.rejects_scenario("no_vrp_height", replace(kValid, "vrp_height: 0.85, ", ""), "walking.vrp_height: expected this required key");
  row.rejects_scenario("no_start", replace(kValid, "start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}\n", ""),
                       "start: expected this required key");
  row.rejects_scenario("no_focus_depth", replace(kValid, ", focus_depth: 0.0", ""), "running.focus_depth: expected this required key");
}

ERROR_ROW(keys, not_a_mapping) {
  row.rejects_scenario("swing_list", replace(kValid, "{height: 0.08}", "[0.08]"), "swing: expected a mapping (got a list)");
  row.rejects_scenario("footstep_scalar", replace(kValid, "{foot: right, at: [0.25, -0.1, 0.0]}", "right"),
                       "sequences[0].footsteps[0]: expected a mapping (got 'right')");
}

ERROR_ROW(keys, not_a_number) {
  row.rejects_scenario("heavy", replace(kValid, "mass: 79.2", "mass: heavy"), "robot.mass: expected a number (got 'heavy')");
  row.rejects_scenario("units", replace(kValid, "single_support: 0.60", "single_support: 600ms"), "walking.single_support: expected a number");
  row.rejects_scenario("list", replace(kValid, "gravity: 9.81", "gravity: [9.81]"), "robot.gravity: expected a number (got a list)");
}

ERROR_ROW(keys, not_finite) {
  row.rejects_scenario("nan", replace(kValid, "mass: 79.2", "mass: .nan"), "robot.mass: expected a finite number (got '.nan')");
  row.rejects_scenario("inf", replace(kValid, "gravity: 9.81", "gravity: .inf"), "robot.gravity: expected a finite number");
  row.rejects_scenario("overflow", replace(kValid, "at: [0.25, -0.1, 0.0]", "at: [1e999, -0.1, 0.0]"),
                       "sequences[0].footsteps[0].at[0]: expected a finite number");
}

ERROR_ROW(keys, not_a_vector) {
  row.rejects_scenario("two", replace(kValid, "left: [0.0, 0.1, 0.0]", "left: [0.0, 0.1]"),
                       "start.left: expected a list of three numbers [x, y, z] in m (got a list of 2)");
  row.rejects_scenario("scalar", replace(kValid, "at: [0.25, -0.1, 0.0]", "at: 0.25"), "sequences[0].footsteps[0].at: expected a list of three numbers");
}

ERROR_ROW(keys, not_a_list) {
  const std::string steps = "footsteps:\n      - {foot: right, at: [0.25, -0.1, 0.0]}\n      - {foot: left, at: [0.50, 0.1, 0.0]}";
  row.rejects_scenario("footsteps", replace(kValid, steps, "footsteps: 3"), "sequences[0].footsteps: expected a list of footsteps (got '3')");
  row.rejects_scenario("sequences", kValid.substr(0, kValid.find("sequences:")) + "sequences: {gait: walk}\n",
                       "sequences: expected a list of sequences (got a mapping)");
}

ERROR_ROW(keys, not_a_choice) {
  row.rejects_scenario("ecmp", replace(kValid, "ecmp: foot_center", "ecmp: toe"), "walking.ecmp: expected foot_center or heel_to_toe (got 'toe')");
  row.rejects_scenario("gait", replace(kValid, "gait: walk", "gait: jog"), "sequences[0].gait: expected walk or run (got 'jog')");
  row.rejects_scenario("foot", replace(kValid, "foot: right", "foot: middle"), "sequences[0].footsteps[0].foot: expected left or right");
}

ERROR_ROW(keys, too_many_footsteps) {
  // One over the limit, in the compact layout that fits it in 16 MiB.
  const std::size_t n = walkrun::kMaxScenarioFootsteps + 1;
  const std::string file = row.write("walk.yaml", long_walk(n));
  BOOST_TEST(fs::file_size(row.dir() / file) < walkrun::kMaxScenarioFileBytes);
  row.rejects("plan " + file + " --out out", 2,
              "error: walk.yaml: sequences: expected at most 100000 footsteps in all sequences together (got 100001)");
  // 52 KiB: one list of 1000 footsteps, named 101 times by an alias (yaml-cpp does not copy it, the reader would).
  std::string y = long_walk(1000);
  y = replace(y, "    footsteps:\n", "    footsteps: &steps\n");
  for (int k = 0; k < 100; ++k) y += "  - {gait: walk, footsteps: *steps}\n";
  row.rejects_scenario("aliases", y, "sequences: expected at most 100000 footsteps in all sequences together (got 101000)");
  fs::remove(row.dir() / file);
}

// ---- values (validate()) --------------------------------------------------------------------------------------

ERROR_ROW(value, positive) {
  // Every field that must be > 0, at 0 and below; the defaults spelt out where the base scenario leaves them.
  const std::string v = replace(kValid, "width: 0.10}}", "width: 0.10}, friction: 0.8, leg_length: 0.96}");
  const std::string w = replace(v, "ecmp: foot_center", "ecmp: foot_center, transfer: 0.40");
  const std::pair<std::string, std::string> fields[] = {
      {"robot.mass", "mass: 79.2"}, {"robot.gravity", "gravity: 9.81"}, {"robot.foot.length", "length: 0.22"},
      {"robot.foot.width", "width: 0.10"}, {"robot.friction", "friction: 0.8"}, {"robot.leg_length", "leg_length: 0.96"},
      {"walking.vrp_height", "vrp_height: 0.85"}, {"walking.double_support", "double_support: 0.12"},
      {"walking.single_support", "single_support: 0.60"}, {"walking.transfer", "transfer: 0.40"},
      {"swing.height", "{height: 0.08}"}, {"running.stance", "stance: 0.12"}, {"running.apex_height", "apex_height: 0.90"},
      {"running.touchdown_height", "touchdown_height: 0.86"}};
  for (const auto& [field, text] : fields)
    for (const char* bad : {"0", "-1"}) {
      const std::string key = text.substr(0, text.find(':') + 1);
      const std::string to = text.front() == '{' ? "{height: " + std::string(bad) + "}" : key + " " + bad;
      row.rejects_scenario("zero", replace(w, text, to), field + ": expected a positive finite number (got " + bad + ")");
    }
  // The per-step overrides: a walk's footstep (its first, of the first walk) and a run's.
  for (const char* key : {"single_support", "double_support"})
    row.rejects_scenario("step", replace(kValid, "at: [0.25, -0.1, 0.0]}", "at: [0.25, -0.1, 0.0], " + std::string(key) + ": 0}"),
                         "sequences[0].footsteps[0]." + std::string(key) + ": expected a positive finite number (got 0)");
  for (const char* key : {"stance", "apex_height", "touchdown_height"})
    row.rejects_scenario("run_step", kValid + replace(kRunTail, "at: [0.9, -0.1, 0.0]}", "at: [0.9, -0.1, 0.0], " + std::string(key) + ": 0}"),
                         "sequences[1].footsteps[0]." + std::string(key) + ": expected a positive finite number (got 0)");
}

ERROR_ROW(value, duration) {
  // Every duration above kMaxDuration (60 s): just above, and where sums of such durations overflow.
  const std::string w = replace(kValid, "ecmp: foot_center", "ecmp: foot_center, transfer: 0.40");
  const std::pair<std::string, std::string> fields[] = {
      {"walking.single_support", "single_support: 0.60"}, {"walking.double_support", "double_support: 0.12"},
      {"walking.transfer", "transfer: 0.40"}, {"running.stance", "stance: 0.12"}};
  for (const auto& [field, text] : fields)
    for (const char* bad : {"61", "1e308"}) {
      const std::string key = text.substr(0, text.find(':') + 1);
      row.rejects_scenario("long", replace(w, text, key + " " + bad),
                           field + ": expected a duration of at most 60 s (phase times are sums of durations, and "
                                   "must stay finite) (got " + (bad[0] == '6' ? "61" : "1e+308") + ")");
    }
  for (const char* key : {"single_support", "double_support"})
    row.rejects_scenario("step", replace(kValid, "at: [0.25, -0.1, 0.0]}", "at: [0.25, -0.1, 0.0], " + std::string(key) + ": 61}"),
                         "sequences[0].footsteps[0]." + std::string(key) + ": expected a duration of at most 60 s");
  row.rejects_scenario("run_step", kValid + replace(kRunTail, "at: [0.9, -0.1, 0.0]}", "at: [0.9, -0.1, 0.0], stance: 61}"),
                       "sequences[1].footsteps[0].stance: expected a duration of at most 60 s");
}

ERROR_ROW(value, nonnegative) {
  const std::string v = replace(kValid, "width: 0.10}}", "width: 0.10}, support_margin: 0.01}");
  const std::pair<std::string, std::string> fields[] = {
      {"robot.support_margin", "support_margin: 0.01"}, {"walking.heel_to_toe", "ecmp: foot_center"},
      {"running.min_apex_drop", "min_apex_drop: 0.01"}, {"running.focus_depth", "focus_depth: 0.0"}};
  for (const auto& [field, text] : fields) {
    const std::string to = field == "walking.heel_to_toe" ? "ecmp: heel_to_toe, heel_to_toe: -0.01"
                                                          : text.substr(0, text.find(':') + 1) + " -0.01";
    row.rejects_scenario("negative", replace(v, text, to), field + ": expected a non-negative finite number (got -0.01)");
  }
}

ERROR_ROW(value, support_margin_too_wide) {
  row.rejects_scenario("margin", replace(kValid, "width: 0.10}}", "width: 0.10}, support_margin: 0.05}"),
                       "robot.support_margin: expected less than half the smaller sole side (0.05 m)");
}

ERROR_ROW(value, heel_to_toe_off_the_sole) {
  row.rejects_scenario("heel", replace(kValid, "ecmp: foot_center", "ecmp: heel_to_toe, heel_to_toe: 0.2"),
                       "walking.heel_to_toe: expected at most half the foot length (0.11 m)");
}

ERROR_ROW(value, coordinates_too_far) {
  row.rejects_scenario("far", replace(kValid, "at: [0.50, 0.1, 0.0]", "at: [2e5, 0.1, 0.0]"),
                       "sequences[0].footsteps[1].at: expected coordinates within ±100000 m of the origin");
  row.rejects_scenario("start", replace(kValid, "left: [0.0, 0.1, 0.0]", "left: [0.0, 0.1, -1e6]"),
                       "start.left: expected coordinates within ±100000 m");
}

ERROR_ROW(value, yaw_too_large) {
  row.rejects_scenario("start", replace(kValid, "right: [0.0, -0.1, 0.0]}", "right: [0.0, -0.1, 0.0], yaw: 1000}"),
                       "start.yaw: expected a finite yaw within ±628.3185307179587 rad (100 turns) (got 1000)");
  row.rejects_scenario("step", replace(kValid, "at: [0.25, -0.1, 0.0]}", "at: [0.25, -0.1, 0.0], yaw: -1000}"),
                       "sequences[0].footsteps[0].yaw: expected a finite yaw within ");
}

ERROR_ROW(value, override_of_the_other_gait) {
  row.rejects_scenario("walk_stance", replace(kValid, "at: [0.25, -0.1, 0.0]}", "at: [0.25, -0.1, 0.0], stance: 0.1}"),
                       "sequences[0].footsteps[0].stance: expected no stance here (a walk's footstep takes only single_support and double_support) (got 0.1)");
  row.rejects_scenario("run_single_support", kValid + replace(kRunTail, "at: [0.9, -0.1, 0.0]}", "at: [0.9, -0.1, 0.0], single_support: 0.5}"),
                       "sequences[1].footsteps[0].single_support: expected no single_support here (a run's footstep takes only stance");
}

ERROR_ROW(value, override_that_times_no_phase) {
  row.rejects_scenario("final", replace(kValid, "at: [0.50, 0.1, 0.0]}", "at: [0.50, 0.1, 0.0], double_support: 0.2}"),
                       "sequences[0].footsteps[1].double_support: expected no double_support here (the final footstep is followed by the two transfer phases to standing) (got 0.2)");
  row.rejects_scenario("after_run", kValid + replace(kRunTail, "at: [1.3, 0.1, 0.0]}", "at: [1.3, 0.1, 0.0], single_support: 0.5}"),
                       "sequences[2].footsteps[0].single_support: expected no single_support here (the run-to-walk stance lands on the first footstep after a run");
}

ERROR_ROW(value, override_apex_below_touchdown) {
  row.rejects_scenario("apex", kValid + replace(kRunTail, "at: [0.9, -0.1, 0.0]}", "at: [0.9, -0.1, 0.0], apex_height: 0.8}"),
                       "sequences[1].footsteps[0].apex_height: expected the apex of the flight landing here at least its touchdown height + min_apex_drop = 0.87 m (4.7) (got apex 0.8 m)");
}

ERROR_ROW(value, override_single_support_after_a_run) {
  row.rejects_scenario("short", kValid + replace(kRunTail, "at: [1.3, -0.1, 0.0]}", "at: [1.3, -0.1, 0.0], single_support: 0.1}"),
                       "sequences[2].footsteps[1].single_support: expected more than running.stance = 0.12 s, since the run-to-walk stance takes T_s of this single support (8.2) (got 0.1)");
}

ERROR_ROW(value, start_soles_overlap) {
  row.rejects_scenario("overlap", replace(kValid, "left: [0.0, 0.1, 0.0]", "left: [0.0, -0.05, 0.0]"),
                       "start.left: expected a left sole that does not overlap the right one at [0, -0.1, 0]");
}

ERROR_ROW(value, footstep_overlaps_the_other_foot) {
  row.rejects_scenario("overlap", replace(kValid, "at: [0.25, -0.1, 0.0]", "at: [0.05, 0.05, 0.0]"),
                       "sequences[0].footsteps[0].at: expected a right sole that does not overlap the left one standing at [0, 0.1, 0]");
}

ERROR_ROW(value, feet_do_not_alternate) {
  row.rejects_scenario("same", replace(kValid, "foot: left", "foot: right"),
                       "sequences[0].footsteps[1].foot: expected feet to alternate (the previous footstep is right too)");
}

ERROR_ROW(value, no_sequences) {
  row.rejects_scenario("empty", kValid.substr(0, kValid.find("sequences:")) + "sequences: []\n",
                       "sequences: expected at least one sequence (got an empty list)");
}

ERROR_ROW(value, no_footsteps) {
  const std::string steps = "footsteps:\n      - {foot: right, at: [0.25, -0.1, 0.0]}\n      - {foot: left, at: [0.50, 0.1, 0.0]}";
  row.rejects_scenario("empty", replace(kValid, steps, "footsteps: []"),
                       "sequences[0].footsteps: expected at least one footstep (got an empty list)");
}

ERROR_ROW(value, first_or_last_not_walk) {
  row.rejects_scenario("first", replace(kValid, "gait: walk", "gait: run"), "sequences[0].gait: expected the first sequence to be walk (got run)");
  row.rejects_scenario("last", kValid + "  - gait: run\n    footsteps:\n      - {foot: right, at: [0.9, -0.1, 0.0]}\n",
                       "sequences[1].gait: expected the last sequence to be walk (got run)");
}

ERROR_ROW(value, gaits_do_not_alternate) {
  row.rejects_scenario("walk_walk", kValid + "  - gait: walk\n    footsteps:\n      - {foot: right, at: [0.75, -0.1, 0.0]}\n",
                       "sequences[1].gait: expected walk and run to alternate (sequence 0 is walk too)");
}

ERROR_ROW(value, run_without_running) {
  row.rejects_scenario("no_running", replace(kValid, kRunning, "") + kRunTail,
                       "running: expected running parameters, as a run sequence is present (got none)");
}

ERROR_ROW(value, apex_below_touchdown) {
  row.rejects_scenario("apex", replace(kValid, "apex_height: 0.90", "apex_height: 0.80") + kRunTail,
                       "running.apex_height: expected at least touchdown_height + min_apex_drop = 0.87");
}

ERROR_ROW(value, final_walk_too_short) {
  row.rejects_scenario("one_step", kValid + kRunTail.substr(0, kRunTail.rfind("      - {foot: right")),
                       "sequences[2].footsteps: expected at least 2 footsteps in the final walk after a run");
}

ERROR_ROW(value, single_support_too_short) {
  row.rejects_scenario("next_to_run", replace(kValid, "single_support: 0.60", "single_support: 0.12") + kRunTail,
                       "walking.single_support: expected more than running.stance = 0.12 s");
  row.rejects_scenario("between_runs", replace(kValid, "single_support: 0.60", "single_support: 0.24") + kRunWalkRunTail,
                       "walking.single_support: expected more than 2·running.stance = 0.24 s");
}

// ---- routes (docs/routes.md) ----------------------------------------------------------------------------------

namespace {
/// kValid's robot, walking and running sections with `route` (a YAML flow mapping) in place of start and sequences.
std::string route_scenario(const std::string& route) {
  return kValid.substr(0, kValid.find("swing:")) + "route: " + route + "\n";
}
const std::string kPath = "path: [[0, 0], [3, 0]]", kSpeed = "speed: [[0, 0.0], [1.5, 1.0], [3, 0.0]]";
}  // namespace

ERROR_ROW(route, sections) {
  const std::string route = "{" + kPath + ", " + kSpeed + "}";
  row.rejects_scenario("both", route_scenario(route) + kValid.substr(kValid.find("sequences:")),
                       "route: expected either sequences or a route, not both (got both)");
  row.rejects_scenario("with_start", route_scenario(route) + "start: {left: [0, 0.1, 0], right: [0, -0.1, 0]}\n",
                       "start: expected no start with a route (the feet start at the route's first point) (got a start)");
  row.rejects_scenario("neither", kValid.substr(0, kValid.find("start:")),
                       "sequences: expected this required key (or a route) (got nothing)");
}

ERROR_ROW(route, path) {
  const auto with = [](const std::string& path) { return route_scenario("{path: " + path + ", " + kSpeed + "}"); };
  row.rejects_scenario("one_point", with("[[0, 0]]"), "route.path: expected at least 2 points [x, y] (got 1 point(s))");
  row.rejects_scenario("three", with("[[0, 0], [3, 0, 0]]"), "route.path[1]: expected a list of two numbers");
  row.rejects_scenario("far", with("[[0, 0], [200000, 0]]"), "route.path[1]: expected two finite coordinates within ±100000 m");
  row.rejects_scenario("same", with("[[0, 0], [0, 0]]"), "route.path[1]: expected a point at least 1e-06 m from route.path[0]");
  row.rejects_scenario("reversal", with("[[0, 0], [3, 0], [1, 0]]"), "route.path[1]: expected a corner that turns by less than π rad");
  row.rejects_scenario("tight", with("[[0, 0], [0.5, 0], [0.5, 3]]"),
                       "route.path[1]: expected the segment from route.path[0] to route.path[1] to hold the arcs");
}

ERROR_ROW(route, speed) {
  const auto with = [](const std::string& speed) { return route_scenario("{" + kPath + ", speed: " + speed + "}"); };
  row.rejects_scenario("one", with("[[0, 0.0]]"), "route.speed: expected at least 2 points [distance, speed] (got 1 point(s))");
  row.rejects_scenario("late", with("[[0.5, 0.0], [3, 0.0]]"), "route.speed[0][0]: expected a distance ≤ 0 m");
  row.rejects_scenario("back", with("[[0, 0.0], [2, 1.0], [1, 1.0], [3, 0.0]]"),
                       "route.speed[2][0]: expected a distance greater than route.speed[1][0] = 2 m");
  row.rejects_scenario("short", with("[[0, 0.0], [2, 0.0]]"),
                       "route.speed[1][0]: expected a distance of at least the rounded path's length 3 m");
  row.rejects_scenario("negative", with("[[0, 0.0], [1.5, -1.0], [3, 0.0]]"),
                       "route.speed[1][1]: expected a non-negative finite speed (m/s) (got -1)");
  row.rejects_scenario("fast", with("[[0, 0.0], [1.5, 5.0], [3, 0.0]]"),
                       "route.speed[1][1]: expected a speed of at most RouteGaitLaw::max_speed = 4 m/s");
  row.rejects_scenario("word", with("[[0, 0.0], [1.5, fast], [3, 0.0]]"), "route.speed[1][1]: expected a number (got 'fast')");
}

ERROR_ROW(route, floor) {
  const auto with = [](const std::string& floor) { return route_scenario("{" + kPath + ", " + kSpeed + ", floor: " + floor + "}"); };
  row.rejects_scenario("nan", with(".nan"), "route.floor: expected a finite number (got '.nan')");
  row.rejects_scenario("deep", with("-200000"), "route.floor: expected a finite height within ±100000 m (got -200000)");
  row.rejects_scenario("no_stone", with("[[0, 0.1, 0.0]]"), "route.floor: expected a stone under ");
  row.rejects_scenario("stone", with("[[0, 0.1]]"), "route.floor[0]: expected a list of three numbers");
}

ERROR_ROW(route, geometry) {
  const std::string route = kPath + ", " + kSpeed;
  row.rejects_scenario("narrow", route_scenario("{" + route + ", step_width: 0.05}"),
                       "route.step_width: expected more than robot.foot.width = 0.1 m, so that the soles side by side do not overlap (got 0.05)");
  row.rejects_scenario("radius", route_scenario("{" + route + ", min_turn_radius: 0.05}"),
                       "route.min_turn_radius: expected more than half the step width, 0.1 m");
  row.rejects_scenario("foot", route_scenario("{" + route + ", first_foot: middle}"), "route.first_foot: expected left or right (got 'middle')");
  row.rejects_scenario("tall", replace(route_scenario("{" + route + "}"), "vrp_height: 0.85", "vrp_height: 0.96"),
                       "walking.vrp_height: expected a walking CoM height below √(robot.leg_length² − (step width/2)²)");
}

ERROR_ROW(route, too_many_footsteps) {
  // 60 km at 1 m/s: ≈ 107 000 footsteps of 0.563 m, above the listed footsteps' limit.
  row.rejects_scenario("long_route", route_scenario("{path: [[0, 0], [60000, 0]], speed: [[0, 0.0], [10, 1.0], [59990, 1.0], [60000, 0.0]]}"),
                       "route.path: expected a route of at most 100000 footsteps (got more (the rounded path is 60000 m long))");
}

// ---- planning limits ------------------------------------------------------------------------------------------

ERROR_ROW(planning, unreachable_apex) {
  row.rejects_scenario("low_apex", replace(replace(kValid, "apex_height: 0.90", "apex_height: 0.40"), "touchdown_height: 0.86",
                                           "touchdown_height: 0.30") + kRunTail,
                       "sequences[1] (run): stance 1: expected an apex target of at least ");
}

ERROR_ROW(planning, falling_takeoff) {
  // The apex 1 cm above touchdown + drop and the first running footstep 1 cm low (issue 14's example).
  row.rejects_scenario("falling", replace(kValid, "apex_height: 0.90", "apex_height: 0.87") +
                                      replace(kRunTail, "at: [0.9, -0.1, 0.0]", "at: [0.9, -0.1, -0.01]"),
                       "sequences[1] (run): stance 1: expected a rising takeoff (ż_TO > 0), got ż_TO = -");
}

ERROR_ROW(planning, beyond_leg_reach) {
  row.rejects_scenario("ten_metres", replace(replace(kValid, "at: [0.25, -0.1, 0.0]", "at: [10.0, -0.1, 0.0]"),
                                             "at: [0.50, 0.1, 0.0]", "at: [20.0, 0.1, 0.0]"),
                       "sequences[0] (walk): double support 3: expected sole centres at most 2·robot.leg_length = 1.92 m apart");
}

ERROR_ROW(planning, too_many_samples) {
  // 200 footsteps of 60 s single supports (the longest a duration may be): ≈ 12 000 s, 1.2·10⁷ samples at 1 ms.
  const std::string file = row.write("long.yaml", replace(long_walk(200), "single_support: 0.60", "single_support: 60"));
  row.rejects("plan " + file + " --out out", 2,
              "error: long.yaml: trajectory.csv: expected at most 10000000 samples, got ");
}

ERROR_ROW(planning, too_many_ticks) {
  const std::string file = row.write("walk.yaml", kValid);
  row.rejects("simulate " + file + " --no-render --stop 1e5 --out out", 2,
              "error: --stop: simulation: expected at most 10000000 control ticks, got 100000500");
  const std::string long_file = row.write("long.yaml", replace(long_walk(200), "single_support: 0.60", "single_support: 60"));
  row.rejects("simulate " + long_file + " --no-render --out out", 2,
              "error: long.yaml: simulation: expected at most 10000000 control ticks, got ");
}

// ---- the robot (walkrun simulate --robot, --link) -------------------------------------------------------------

namespace {
/// `simulate walk.yaml --robot robot.urdf` with the shipped model changed by `edit`: exit 2 and `error: robot.urdf: …`.
void rejects_robot(Row& row, const std::string& urdf, const std::string& message, const std::string& extra = "") {
  const std::string scenario = row.write("walk.yaml", kValid);
  const std::string robot = row.write("robot.urdf", urdf);
  row.rejects("simulate " + scenario + " --robot " + robot + " --no-render --stop 0.05 " + extra + " --out out", 2, message);
}
}  // namespace

ERROR_ROW(robot, missing_file) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("simulate " + scenario + " --robot nope.urdf --no-render --out out", 2,
              "error: nope.urdf: cannot open the URDF file (No such file or directory)");
  fs::create_directories(row.dir() / "models");
  row.rejects("simulate " + scenario + " --robot models --no-render --out out", 2,
              "error: models: expected a URDF file, got a directory");
  row.rejects("simulate " + scenario + " --robot '' --no-render --out out", 2, "error: --robot: expected a URDF file, got ''");
}

ERROR_ROW(robot, not_utf8) {
  rejects_robot(row, replace(shipped_urdf(), "<robot name=", "<!-- \xff --><robot name="),
                "error: robot.urdf: robot model: expected UTF-8 text, got an invalid or truncated sequence at byte ");
}

ERROR_ROW(robot, not_urdf) {
  // urdfdom's own report (logged to stderr on two lines) becomes part of the one-line message.
  rejects_robot(row, "hello", "error: robot.urdf: robot model: expected valid URDF, got text urdfdom cannot parse (urdfdom: ");
  rejects_robot(row, replace(shipped_urdf(), "</robot>", ""),
                "error: robot.urdf: robot model: expected valid URDF, got text urdfdom cannot parse (urdfdom: Error reading end tag.)");
}

ERROR_ROW(robot, link_mass) {
  rejects_robot(row, replace(shipped_urdf(), "<mass value=\"5.544\"/>", "<mass value=\"0\"/>"),
                "error: robot.urdf: robot model: link pelvis: expected a positive mass, got ");
}

ERROR_ROW(robot, inertial_rotation) {
  rejects_robot(row, replace(shipped_urdf(), "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"5.544\"/>",
                             "<origin xyz=\"0 0 0\" rpy=\"0 0 0.5\"/>\n      <mass value=\"5.544\"/>"),
                "error: robot.urdf: robot model: link pelvis: expected an inertial origin without rotation");
}

ERROR_ROW(robot, joint_rotation) {
  rejects_robot(row, replace(shipped_urdf(), "<origin xyz=\"0 0.1 -0.1\" rpy=\"0 0 0\"/>", "<origin xyz=\"0 0.1 -0.1\" rpy=\"0.1 0 0\"/>"),
                "error: robot.urdf: robot model: joint left_hip_yaw: expected an origin without rotation");
}

ERROR_ROW(robot, joint_limits) {
  rejects_robot(row, replace(shipped_urdf(), "<limit lower=\"-0.8\" upper=\"0.8\" effort=\"100\"", "<limit lower=\"0.8\" upper=\"-0.8\" effort=\"100\""),
                "error: robot.urdf: robot model: joint waist_yaw: expected limits with lower < upper and a positive effort");
  rejects_robot(row, replace(shipped_urdf(), "<limit lower=\"-0.8\" upper=\"0.8\" effort=\"100\"", "<limit lower=\"-0.8\" upper=\"0.8\" effort=\"0\""),
                "error: robot.urdf: robot model: joint waist_yaw: expected limits with lower < upper and a positive effort");
}

ERROR_ROW(robot, joint_axis) {
  rejects_robot(row, replace(shipped_urdf(), "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>"),
                "error: robot.urdf: robot model: joint waist_yaw: expected a unit axis");
}

ERROR_ROW(robot, joint_type) {
  rejects_robot(row, replace(shipped_urdf(), "<joint name=\"neck\" type=\"fixed\">", "<joint name=\"neck\" type=\"floating\">"),
                "error: robot.urdf: robot model: joint neck: expected type revolute or fixed");
}

ERROR_ROW(robot, missing_foot) {
  std::string urdf = shipped_urdf();
  for (std::size_t at = urdf.find("\"right_foot\""); at != std::string::npos; at = urdf.find("\"right_foot\"", at))
    urdf.replace(at, 12, "\"right_shoe\"");
  rejects_robot(row, urdf, "error: robot.urdf: robot model: expected a link named right_foot (right_foot), got none among pelvis, ");
}

ERROR_ROW(robot, unknown_link_name) {
  rejects_robot(row, shipped_urdf(), "error: robot.urdf: robot model: expected a link named chest (torso), got none among pelvis, ",
                "--link torso=chest");
  rejects_robot(row, shipped_urdf(), "error: robot.urdf: robot model: expected a link named toe (near_ground)", "--link near_ground=toe");
  rejects_robot(row, shipped_urdf(), "error: robot.urdf: robot model: expected a revolute joint named knee (knees), got none among ",
                "--link knees=knee");
}

ERROR_ROW(robot, mass_mismatch) {
  const std::string scenario = row.write("light.yaml", replace(kValid, "mass: 79.2", "mass: 60"));
  const std::string robot = row.write("toro.urdf", shipped_urdf());
  row.rejects("simulate " + scenario + " --robot " + robot + " --no-render --stop 0.05 --out out", 2,
              "error: light.yaml against toro.urdf: simulate: robot.mass: expected the URDF's total mass 79.2 kg within 1 %, got 60 kg");
  // The default robot: named by its path.
  const Result r = row.run("simulate " + scenario + " --no-render --stop 0.05 --out out");
  row.expect(r, 2, "error: light.yaml against /");
  row.expect_contains(r, "/toro.urdf: simulate: robot.mass: expected the URDF's total mass 79.2 kg within 1 %, got 60 kg");
}

ERROR_ROW(robot, sole_mismatch) {
  const std::string scenario = row.write("big_feet.yaml", replace(kValid, "length: 0.22", "length: 0.25"));
  const std::string robot = row.write("toro.urdf", shipped_urdf());
  row.rejects("simulate " + scenario + " --robot " + robot + " --no-render --stop 0.05 --out out", 2,
              "error: big_feet.yaml against toro.urdf: simulate: robot.foot.length: expected the URDF's left_foot box 0.22 m within 1 %, got 0.25 m");
}

ERROR_ROW(robot, foot_without_box) {
  rejects_robot(row, replace(shipped_urdf(), "    <visual><origin xyz=\"0.02 0 -0.075\" rpy=\"0 0 0\"/><geometry><box size=\"0.22 0.10 0.05\"/></geometry></visual>\n", ""),
                "error: walk.yaml: simulate: expected a box collision or visual geometry on left_foot (its bottom face is the sole), got none");
}

ERROR_ROW(robot, soles_differ) {
  std::string urdf = shipped_urdf();
  const std::string box = "<visual><origin xyz=\"0.02 0 -0.075\"";
  urdf.replace(urdf.find(box, urdf.find(box) + 1), box.size(), "<visual><origin xyz=\"0.03 0 -0.075\"");
  rejects_robot(row, urdf, "error: walk.yaml: simulate: expected the same sole centre in both foot frames, got left ");
}

ERROR_ROW(robot, unreachable_start) {
  // Soles 1.6 m apart: within 2·leg_length (the planner's reach), beyond the simulated legs'.
  const std::string scenario = row.write("wide.yaml", replace(kValid, "left: [0.0, 0.1, 0.0]", "left: [0.0, 1.5, 0.0]"));
  row.rejects("simulate " + scenario + " --no-render --stop 0.05 --out out", 2,
              "error: wide.yaml: simulate: expected a start state the legs can reach, got the left sole ");
}

ERROR_ROW(robot, start_outside_joint_limits) {
  // Soles 0.8 m apart: reachable only with the left ankle rolled past its limit.
  const std::string scenario = row.write("wide.yaml", replace(kValid, "left: [0.0, 0.1, 0.0]", "left: [0.0, 0.7, 0.0]"));
  row.rejects("simulate " + scenario + " --no-render --stop 0.05 --out out", 2,
              "error: wide.yaml: simulate: expected the start pose within the joint limits, got left_ankle_roll = ");
}

// ---- walkrun report DIR ---------------------------------------------------------------------------------------

namespace {
/// Plans walk.yaml into `dir` (relative to the row's directory) at --dt 0.05.
void plan_into(const Row& row, const std::string& dir) {
  const std::string scenario = row.write("walk.yaml", kValid);
  const Result r = row.run("plan " + scenario + " --dt 0.05 --out " + dir);
  BOOST_TEST_REQUIRE(r.status == 0, r.err);
}

/// `report out` refused with exit 2 and `prefix`, out's files unchanged and no report written.
void report_rejects(Row& row, const std::string& args, const std::string& prefix) {
  const auto before = walkrun::test::file_tree(row.dir() / "out");
  row.rejects(args, 2, prefix, {"out/report.html", "out/report.pdf"});
  BOOST_TEST((walkrun::test::file_tree(row.dir() / "out") == before), "out changed");
}
}  // namespace

ERROR_ROW(report, not_a_directory) {
  row.rejects("report missing", 2, "error: missing: expected a directory written by walkrun plan/verify/scale/simulate, got no such directory");
  const std::string file = row.write("plan.json", "{}");
  row.rejects("report " + file, 2, "error: plan.json: expected a directory written by walkrun plan/verify/scale/simulate, got a file", {});
  row.rejects("report ''", 2, "error: DIR: expected a directory written by walkrun plan/verify/scale/simulate, got ''");
}

ERROR_ROW(report, nothing_to_report) {
  fs::create_directories(row.dir() / "out");
  report_rejects(row, "report out",
                 "error: out: expected plan.json/trajectory.csv, verify.json, scaling.csv, sim.csv/sim.json, robustness.json or "
                 "torque-study.json");
}

ERROR_ROW(report, not_json) {
  plan_into(row, "out");
  row.write("out/plan.json", "{\"b\": 0.29,");
  report_rejects(row, "report out", "error: out/plan.json: not valid JSON (");
}

ERROR_ROW(report, plan_json_fields) {
  plan_into(row, "out");
  std::string j = walkrun::test::read_file(row.dir() / "out/plan.json");
  j = replace(j, "\"phases\"", "\"phase_list\"");
  row.write("out/plan.json", j);
  report_rejects(row, "report out", "error: out/plan.json: expected the plan.json of docs/formats.md (");
}

ERROR_ROW(report, no_provenance) {
  plan_into(row, "out");
  std::string csv = walkrun::test::read_file(row.dir() / "out/trajectory.csv");
  csv = csv.substr(0, csv.rfind("# walkrun provenance"));
  row.write("out/trajectory.csv", csv);
  report_rejects(row, "report out", "error: out/trajectory.csv: expected a provenance record (scenario hash, walkrun version and revision), got none");
}

ERROR_ROW(report, mixed_provenance) {
  plan_into(row, "out");
  std::string csv = walkrun::test::read_file(row.dir() / "out/trajectory.csv");
  const auto at = csv.rfind("scenario fnv1a64:") + 17;
  csv.replace(at, 16, "0123456789abcdef");
  row.write("out/trajectory.csv", csv);
  report_rejects(row, "report out", "error: out: expected files of one scenario and one walkrun build, got:");
}

ERROR_ROW(report, scenario_missing) {
  plan_into(row, "out");
  fs::remove(row.dir() / "walk.yaml");
  const Result r = row.run("report out");
  row.expect(r, 2, "error: /", {"out/report.html", "out/report.pdf"});
  row.expect_contains(r, "/walk.yaml: cannot open file (the scenario of the report)");
  report_rejects(row, "report out --scenario nope.yaml", "error: nope.yaml: cannot open file (the scenario of the report)");
  report_rejects(row, "report out --scenario ''", "error: --scenario: expected a scenario file, got ''");
}

ERROR_ROW(report, scenario_changed) {
  plan_into(row, "out");
  row.write("walk.yaml", replace(kValid, "mass: 79.2", "mass: 80"));
  const Result r = row.run("report out --scenario walk.yaml");
  row.expect(r, 2, "error: walk.yaml: expected the scenario out's files were made from (fnv1a64:", {"out/report.html", "out/report.pdf"});
}

ERROR_ROW(report, scenario_invalid) {
  plan_into(row, "out");
  const std::string bad = row.write("bad.yaml", replace(kValid, "mass: 79.2", "mass: -1"));
  report_rejects(row, "report out --scenario " + bad, "error: bad.yaml: robot.mass: expected a positive finite number (got -1)");
}

ERROR_ROW(report, trajectory_header) {
  plan_into(row, "out");
  std::string csv = walkrun::test::read_file(row.dir() / "out/trajectory.csv");
  csv = replace(csv, "t,gait,phase,", "time,gait,phase,");
  row.write("out/trajectory.csv", csv);
  report_rejects(row, "report out", "error: out/trajectory.csv: expected the trajectory.csv header of docs/formats.md");
}

ERROR_ROW(report, simulation_half) {
  plan_into(row, "out");
  row.write("out/sim.csv", "");
  report_rejects(row, "report out", "error: out/sim.json: cannot open file (expected sim.csv and sim.json together");
}

ERROR_ROW(report, simulation_fields) {
  const std::string scenario = row.write("walk.yaml", kValid);
  const Result sim = row.run("simulate " + scenario + " --no-render --stop 0.05 --out out");
  BOOST_TEST_REQUIRE(sim.status == 0, sim.err);
  // The top-level rms_mm (sim.json's "hold" has one too).
  nlohmann::json j = nlohmann::json::parse(walkrun::test::read_file(row.dir() / "out/sim.json"));
  j["rms_mm"]["vrp"] = {1.0, 2.0};
  row.write("out/sim.json", j.dump(1));
  report_rejects(row, "report out", "error: out/sim.json: rms_mm.vrp: expected an array of 3 finite numbers [x, y, z] (mm), got ");
}

ERROR_ROW(report, robustness_fields) {
  const std::string scenario = row.write("walk.yaml", kValid);
  // The cheapest real scan: one direction, open loop, a tolerance of 0.9 m g (one probe and the maximum or F = 0).
  const Result scan = row.run("robustness " + scenario + " --directions 1 --modes open --tolerance 700 --out out");
  BOOST_TEST_REQUIRE(scan.status == 0, scan.err);
  nlohmann::json j = nlohmann::json::parse(walkrun::test::read_file(row.dir() / "out/robustness.json"));
  j["cells"][0]["mode"] = "closed";
  row.write("out/robustness.json", j.dump(1));
  report_rejects(row, "report out", "error: out/robustness.json: cells[0].mode: expected a mode listed in modes, got \"closed\"");
  j["cells"][0]["mode"] = "open";
  j["push"].erase("duration_s");
  row.write("out/robustness.json", j.dump(1));
  report_rejects(row, "report out", "error: out/robustness.json: push.duration_s: expected a finite number ≥ 0, got nothing");
}

// ---- the output folder (--out DIR, report DIR) ----------------------------------------------------------------

ERROR_ROW(output, existing_file) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.write("out", "mine");
  row.rejects("plan " + scenario + " --out out", 2, "error: out: expected a directory for the outputs, got an existing file that is not one", {});
  BOOST_TEST(walkrun::test::read_file(row.dir() / "out") == "mine");
}

ERROR_ROW(output, foreign_entries) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.write("out/notes.txt", "mine");
  row.rejects("plan " + scenario + " --out out", 2,
              "error: out: expected a new directory, an empty one or one holding only walkrun's outputs (it is replaced as a whole), got 'notes.txt' in it",
              {"out/plan.json", "out/trajectory.csv"});
}

ERROR_ROW(output, dangling_symlink) {
  const std::string scenario = row.write("walk.yaml", kValid);
  fs::create_symlink("nowhere", row.dir() / "out");
  row.rejects("plan " + scenario + " --out out", 2, "error: out: expected a directory or a new path, got a dangling symbolic link",
              {"nowhere"});
}

ERROR_ROW(output, root) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario + " --out /", 2, "error: /: expected an output directory that is not the root, got '/'");
}

ERROR_ROW(output, empty_name) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario + " --out ''", 2, "error: --out: expected an output directory, got ''");
}

ERROR_ROW(output, working_directory) {
  // From inside an empty directory `work`, which DIR = . would replace as a whole.
  const std::string scenario = row.write("walk.yaml", kValid);
  fs::create_directories(row.dir() / "work");
  const auto before = walkrun::test::file_tree(row.dir());
  row.expect(row.run("plan ../" + scenario + " --out .", "", "work"), 2,
             "error: .: expected an output directory other than the working directory and its parents (it is replaced as a whole), got /",
             {"work/plan.json"});
  row.expect(row.run("plan ../" + scenario + " --out ..", "", "work"), 2, "error: ..: expected ", {"plan.json"});
  row.expect(row.run("report .", "", "work"), 2, "error: .: expected an output directory other than the working directory",
             {"work/report.html"});
  BOOST_TEST((walkrun::test::file_tree(row.dir()) == before));
}

ERROR_ROW(output, parent_is_a_file) {
  // Works for root too: no permission lets a directory be created below a regular file. Found before planning, by
  // the nearest existing ancestor of DIR's parent (output_dir.cpp's check_target), and named by DIR as given.
  const std::string scenario = row.write("walk.yaml", kValid);
  row.write("file", "mine");
  const auto before = walkrun::test::file_tree(row.dir());
  const Result r = row.run("plan " + scenario + " --out file/out");
  row.expect(r, 2, "error: file/out: cannot create directory (/", {});
  row.expect_contains(r, "/file is not a directory)");
  const Result deeper = row.run("plan " + scenario + " --out file/deeper/out");
  row.expect(deeper, 2, "error: file/deeper/out: cannot create directory (/", {});
  row.expect_contains(deeper, "/file is not a directory)");
  BOOST_TEST((walkrun::test::file_tree(row.dir()) == before));
}

ERROR_ROW(output, parent_read_only) {
  const std::string wrapper = permission_wrapper();
  if (wrapper.empty()) return row.skip("running as root, and setpriv cannot drop CAP_DAC_OVERRIDE here");
  const std::string scenario = row.write("walk.yaml", kValid);
  fs::create_directories(row.dir() / "ro");
  fs::permissions(row.dir() / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                        fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const Result r = row.run("plan " + scenario + " --out ro/out", wrapper);
  row.expect(r, 2, "error: ro/out: cannot create directory (/", {"ro/out"});
  row.expect_contains(r, "/ro: Permission denied)");
  BOOST_TEST(fs::is_empty(row.dir() / "ro"));
  fs::permissions(row.dir() / "ro", fs::perms::owner_all);
}

// ---- command-line options -------------------------------------------------------------------------------------

ERROR_ROW(cli, no_command) { row.rejects("", 2, "error: A subcommand is required (walkrun --help lists the options)"); }

ERROR_ROW(cli, unknown_command) {
  row.rejects("frobnicate walk.yaml", 2,
              "error: COMMAND: expected plan, verify, scale, report, simulate, robot, robustness or torque-study, got 'frobnicate'");
}

ERROR_ROW(cli, unknown_option) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario + " --out out --colour", 2,
              "error: The following argument was not expected: --colour (walkrun plan --help lists the options)");
  row.rejects("plan " + scenario + " extra.yaml --out out", 2, "error: The following argument was not expected: extra.yaml");
}

ERROR_ROW(cli, missing_argument) {
  row.rejects("plan --out out", 2, "error: SCENARIO is required (walkrun plan --help lists the options)");
  row.rejects("report", 2, "error: DIR is required");
}

ERROR_ROW(cli, missing_option) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario, 2, "error: --out is required (walkrun plan --help lists the options)");
  row.rejects("verify --sweep 3", 2, "error: --out is required");
}

ERROR_ROW(cli, missing_value) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario + " --out out --dt", 2, "error: --dt: 1 required TEXT missing (walkrun plan --help lists the options)");
}

ERROR_ROW(cli, repeated_option) {
  const std::string scenario = row.write("walk.yaml", kValid);
  row.rejects("plan " + scenario + " --out out --out other", 2, "error: --out: At Most 1 required but received 2", {"out", "other"});
}

ERROR_ROW(cli, number) {
  // Every number option: anything but a finite number in full, in range.
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("plan " + s + " --dt 0 --out out", 2, "error: --dt: expected a time step in [1e-06, 10] s, got '0'");
  const std::pair<std::string, std::string> options[] = {
      {"plan " + s + " --dt", "--dt"},
      {"simulate " + s + " --no-render --stop", "--stop"},
      {"scale --sequences 1 --dense-time-limit", "--dense-time-limit"},
      {"scale --sequences 1 --dense-memory-limit", "--dense-memory-limit"},
      {"robustness " + s + " --duration", "--duration"},
      {"robustness " + s + " --max-force", "--max-force"},
      {"robustness " + s + " --tolerance", "--tolerance"},
      {"robustness " + s + " --window", "--window"}};
  for (const auto& [args, option] : options)
    for (const char* bad : {"nan", "inf", "-1", "1ms", "''"}) {
      const std::string shown = std::string(bad) == "''" ? "" : bad;
      const Result r = row.run(args + " " + bad + " --out out");
      row.expect(r, 2, "error: " + option + ": expected ");
      row.expect_contains(r, ", got '" + shown + "'");
    }
  // A tolerance above the maximum force (given, or the plan's m g = 776.952 N).
  row.rejects("robustness " + s + " --max-force 100 --tolerance 200 --out out", 2,
              "error: --tolerance: expected a positive force in N, at most the maximum force 100 N, got '200'");
  row.rejects("robustness " + s + " --tolerance 800 --out out", 2,
              "error: --tolerance: expected a positive force in N, at most the maximum force 776.952 N, got '800'");
}

ERROR_ROW(cli, integer) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("verify --sweep 2.5 --out out", 2, "error: --sweep: expected a positive number of scenarios, got '2.5'");
  const std::pair<std::string, std::string> options[] = {
      {"verify --sweep", "--sweep"},
      {"verify --sweep 3 --seed", "--seed"},
      {"verify --sweep 3 --ode-every", "--ode-every"},
      {"verify " + s + " --symbolic-samples", "--symbolic-samples"},
      {"scale --sequences 1 --max-repeats", "--max-repeats"},
      {"robustness " + s + " --directions", "--directions"}};
  for (const auto& [args, option] : options)
    for (const char* bad : {"-1", "2.5", "nan", "99999999999999999999", "''"}) {
      const std::string shown = std::string(bad) == "''" ? "" : bad;
      const Result r = row.run(args + " " + bad + " --out out");
      row.expect(r, 2, "error: " + option + ": expected ");
      row.expect_contains(r, ", got '" + shown + "'");
    }
  row.rejects("verify --sweep 3 --seed 4294967296 --out out", 2, "error: --seed: expected an integer in [0, 4294967295], got '4294967296'");
  row.rejects("robustness " + s + " --directions 0 --out out", 2, "error: --directions: expected an integer in [1, 360], got '0'");
}

ERROR_ROW(cli, verify_mode) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("verify --out out", 2, "error: verify: expected SCENARIO or --sweep N, got neither");
  row.rejects("verify " + s + " --sweep 3 --out out", 2, "error: verify: expected either SCENARIO or --sweep N, got both");
}

ERROR_ROW(cli, sweep_options) {
  row.rejects("verify --sweep 3 --domain easy --out out", 2, "error: --domain: expected full or walk-run, got 'easy'");
  row.rejects("verify --sweep 3 --report --out out", 2, "error: --report: expected SCENARIO mode (a sweep writes no report), got --sweep");
}

ERROR_ROW(cli, scale_lists) {
  row.rejects("scale --sequences 1,x --out out", 2, "error: --sequences: ");
  row.rejects("scale --sequences 0 --out out", 2, "error: --sequences: ");
  row.rejects("scale --sequences '' --out out", 2, "error: --sequences: ");
  row.rejects("scale --sequences 1 --methods klu,cholesky --out out", 2, "error: --methods: ");
  row.rejects("scale --sequences 1 --methods '' --out out", 2, "error: --methods: expected a comma-separated list of distinct methods");
}

ERROR_ROW(cli, link) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --link torso --out out", 2, "error: --link: expected ROLE=NAME, got 'torso'");
  row.rejects("simulate " + s + " --no-render --link torso= --out out", 2, "error: --link: expected ROLE=NAME, got 'torso='");
  row.rejects("simulate " + s + " --no-render --link elbow=x --out out", 2,
              "error: --link: expected a role left_foot, right_foot, torso, knees, near_ground, hands or shoulders, got 'elbow'");
}

ERROR_ROW(cli, push) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --push 1,100,0 --out out", 2,
              "error: --push: expected T,FX,FY,FZ,DURATION (five numbers), got '1,100,0'");
  row.rejects("simulate " + s + " --no-render --push 1,100,0,0,0 --out out", 2,
              "error: --push: expected a duration > 0 s in T,FX,FY,FZ,DURATION, got '0'");
  row.rejects("simulate " + s + " --no-render --push -1,100,0,0,0.1 --out out", 2,
              "error: --push: expected a start time T >= 0 s in T,FX,FY,FZ,DURATION, got '-1'");
}

ERROR_ROW(cli, step_adjust) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --no-replan --no-step-adjust --out out", 2,
              "error: --no-step-adjust: expected the closed loop (no --no-replan), got --no-step-adjust with --no-replan");
}

ERROR_ROW(cli, step_timing) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --no-replan --no-step-timing --out out", 2,
              "error: --no-step-timing: expected the closed loop with step adjustment, got --no-step-timing with "
              "--no-replan");
  row.rejects("simulate " + s + " --no-render --no-step-adjust --no-step-timing --out out", 2,
              "error: --no-step-timing: expected the closed loop with step adjustment, got --no-step-timing with "
              "--no-step-adjust");
}

ERROR_ROW(cli, mass_error) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --mass-error -1 --out out", 2,
              "error: --mass-error: expected a number > -1, got '-1'");
  row.rejects("simulate " + s + " --no-render --mass-error nan --out out", 2,
              "error: --mass-error: expected a number > -1, got 'nan'");
}

ERROR_ROW(cli, floor_error) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --floor-error 3,0.01 --out out", 2,
              "error: --floor-error: expected a footstep K in [1, 2] (walk.yaml's touchdowns in time order), got '3,0.01'");
  row.rejects("simulate " + s + " --no-render --floor-error 2,0.06 --out out", 2,
              "error: --floor-error: expected a height error DZ in [-0.05, 0.05] m in K,DZ, got '0.06'");
  row.rejects("simulate " + s + " --no-render --floor-error 2,0.01 --floor-error 2,0.02 --out out", 2,
              "error: --floor-error: expected each footstep at most once, got '2,0.02' after '2,0.01'");
}

ERROR_ROW(cli, delay) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("simulate " + s + " --no-render --delay 0.0015 --out out", 2,
              "error: --delay: expected a multiple of the 0.001 s control period in [0, 1] s, got '0.0015'");
  row.rejects("simulate " + s + " --no-render --delay -0.001 --out out", 2,
              "error: --delay: expected a multiple of the 0.001 s control period in [0, 1] s, got '-0.001'");
}

ERROR_ROW(cli, robustness_lists) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("robustness " + s + " --phases stance --out out", 2,
              "error: --phases: expected a comma-separated list of distinct phase classes walk_single_support, "
              "walk_double_support, run_stance, run_flight, got 'stance'");
  row.rejects("robustness " + s + " --phases run_flight,run_flight --out out", 2, "error: --phases: expected ");
  row.rejects("robustness " + s + " --phases '' --out out", 2, "error: --phases: expected ");
  row.rejects("robustness " + s + " --modes closed --out out", 2,
              "error: --modes: expected a comma-separated list of distinct modes open, replan, adjust, got 'closed'");
  row.rejects("robustness " + s + " --modes open,open --out out", 2, "error: --modes: expected ");
}

ERROR_ROW(cli, robustness_phase) {
  const std::string s = row.write("walk.yaml", kValid);
  row.rejects("robustness " + s + " --phases walk_single_support,run_stance --out out", 2,
              "error: --phases: expected phase classes that " + s + "'s plan has (walk_single_support), got "
              "'walk_single_support,run_stance' (run_stance has none)");
}

// ---- the registry ---------------------------------------------------------------------------------------------

BOOST_AUTO_TEST_CASE(the_rows_of_docs_errors_md_are_the_rows_tested_here) {
  for (const std::string& p : doc().problems) BOOST_ERROR(p);
  std::set<std::string> documented;
  for (const auto& [id, r] : doc().rows) documented.insert(id);
  for (const std::string& id : documented)
    BOOST_TEST(covered().count(id) == 1, "docs/errors.md has row " << id << ", which no ERROR_ROW tests");
  for (const std::string& id : covered())
    BOOST_TEST(documented.count(id) == 1, "ERROR_ROW " << id << " has no row in docs/errors.md");
  // Well over what the sections need (so a doc that lost its tables cannot pass by matching an empty set).
  BOOST_TEST(documented.size() >= 60);
}

BOOST_AUTO_TEST_CASE(cleanup) {
  std::error_code ec;
  fs::permissions(work_root(), fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(work_root(), ec);
}
