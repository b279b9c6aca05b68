// The scenario generator and the method list of the sparse-solve scaling study (issue 7): scaling_scenario()
// (walk, run, walk, … with the thesis' parameters), the methods' names, and the parsing of the CLI's size and
// method lists.
#include "walkrun/verify/scaling.h"

#include <set>
#include <stdexcept>

namespace walkrun {

// --- scenarios -------------------------------------------------------------------------------------------------

Scenario scaling_scenario(int sequences) {
  if (sequences < 1)
    throw std::invalid_argument("scaling_scenario: expected at least one sequence, got " + std::to_string(sequences));
  // scenarios/thesis.yaml's parameters, set explicitly (not the struct defaults) so that the study stays the thesis'.
  Scenario s;
  s.robot = RobotParams{79.2, 9.81, 0.22, 0.10};
  s.walking.vrp_height = 0.85;
  s.walking.double_support = 0.12;
  s.walking.single_support = 0.60;
  s.walking.ecmp = EcmpPlacement::foot_center;
  s.walking.transfer = 0.40;
  s.swing.height = 0.08;
  s.start_left = {0.0, 0.1, 0.0};
  s.start_right = {0.0, -0.1, 0.0};
  const int runs = sequences / 2;
  if (runs > 0) s.running = RunningParams{0.12, 0.90, 0.86, 0.01, 0.0};
  Foot foot = Foot::right;
  double x = 0.0;
  auto step = [&](Sequence& seq, double dx) {
    x += dx;
    seq.footsteps.push_back(Footstep{foot, Eigen::Vector3d(x, foot == Foot::left ? 0.1 : -0.1, 0.0)});
    foot = foot == Foot::left ? Foot::right : Foot::left;
  };
  for (int q = 0; q < 2 * runs + 1; ++q) {
    Sequence seq;
    if (q % 2 == 1) {
      seq.gait = Gait::run;
      for (int k = 0; k < 3; ++k) step(seq, 0.40);
    } else {
      seq.gait = Gait::walk;
      step(seq, q == 0 ? 0.25 : 0.40);  // the run-to-walk stance lands 0.4 m after the last running footstep
      step(seq, 0.25);
      step(seq, q == 2 * runs ? 0.0 : 0.25);  // the final walk closes beside its second footstep
    }
    s.sequences.push_back(std::move(seq));
  }
  return s;
}

// --- methods ---------------------------------------------------------------------------------------------------

const char* to_string(ScalingMethod m) {
  switch (m) {
    case ScalingMethod::dense_explicit: return "dense_explicit";
    case ScalingMethod::dense_lu: return "dense_lu";
    case ScalingMethod::sparse_lu: return "sparse_lu";
    case ScalingMethod::klu: return "klu";
    case ScalingMethod::umfpack: return "umfpack";
    case ScalingMethod::banded: return "banded";
  }
  return "?";
}

std::vector<ScalingMethod> all_scaling_methods() {
  return {ScalingMethod::dense_explicit, ScalingMethod::dense_lu, ScalingMethod::sparse_lu,
          ScalingMethod::klu,            ScalingMethod::umfpack,  ScalingMethod::banded};
}

std::optional<ScalingMethod> parse_scaling_method(const std::string& name) {
  for (ScalingMethod m : all_scaling_methods())
    if (name == to_string(m)) return m;
  return std::nullopt;
}

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = s.find(',', from);
    parts.push_back(s.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) return parts;
    from = comma + 1;
  }
}

}  // namespace

std::vector<int> parse_sequence_list(const std::string& text) {
  const std::invalid_argument bad("expected a comma-separated list of distinct integers in [1, " +
                                  std::to_string(kMaxScalingSequences) + "] (got '" + text + "')");
  std::vector<int> out;
  std::set<int> seen;
  for (const std::string& token : split_commas(text)) {
    if (token.empty() || token.size() > 6 || token.find_first_not_of("0123456789") != std::string::npos) throw bad;
    const int v = std::stoi(token);
    if (v < 1 || v > kMaxScalingSequences || !seen.insert(v).second) throw bad;
    out.push_back(v);
  }
  return out;
}

std::vector<ScalingMethod> parse_method_list(const std::string& text) {
  std::string names;
  for (ScalingMethod m : all_scaling_methods()) names += std::string(names.empty() ? "" : ", ") + to_string(m);
  const std::invalid_argument bad("expected a comma-separated list of distinct methods from " + names + " (got '" +
                                  text + "')");
  std::vector<ScalingMethod> out;
  std::set<ScalingMethod> seen;
  for (const std::string& token : split_commas(text)) {
    const std::optional<ScalingMethod> m = parse_scaling_method(token);
    if (!m || !seen.insert(*m).second) throw bad;
    out.push_back(*m);
  }
  return out;
}

bool is_dense(ScalingMethod m) { return m == ScalingMethod::dense_explicit || m == ScalingMethod::dense_lu; }

}  // namespace walkrun
