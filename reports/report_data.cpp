// Loading a report's inputs: plan.json, trajectory.csv, verify.json, scaling.csv/.json and the scenario.
#include "report_data.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "walkrun/io/plan_writer.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/reports/report.h"

namespace walkrun::report {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ReportInputError(p.string() + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& p) {
  try {
    return nlohmann::json::parse(read_text(p));
  } catch (const nlohmann::json::exception& e) {
    throw ReportInputError(p.string() + ": not valid JSON (" + e.what() + ")");
  }
}

Gait parse_gait(const std::string& s, const fs::path& file) {
  if (s == "walk") return Gait::walk;
  if (s == "run") return Gait::run;
  if (s == "stand") return Gait::stand;
  throw ReportInputError(file.string() + ": unknown gait '" + s + "'");
}

PhaseKind parse_kind(const std::string& s, const fs::path& file) {
  for (PhaseKind k : {PhaseKind::stand, PhaseKind::double_support, PhaseKind::single_support, PhaseKind::stance,
                      PhaseKind::flight})
    if (s == to_string(k)) return k;
  throw ReportInputError(file.string() + ": unknown phase '" + s + "'");
}

void split(const std::string& line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t a = 0;
  while (true) {
    const std::size_t b = line.find(',', a);
    out.emplace_back(line.data() + a, (b == std::string::npos ? line.size() : b) - a);
    if (b == std::string::npos) break;
    a = b + 1;
  }
}

double to_double(std::string_view s, const fs::path& file, std::size_t line) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw ReportInputError(file.string() + ": line " + std::to_string(line) + ": expected a number (got '" +
                           std::string(s) + "')");
  return v;
}

Series read_trajectory(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw ReportInputError(p.string() + ": cannot open file");
  std::string line;
  std::getline(in, line);
  if (line != trajectory_csv_header())
    throw ReportInputError(p.string() + ": expected the trajectory.csv header of docs/formats.md");
  Series s;
  std::vector<std::string_view> f;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    split(line, f);
    if (f.size() != 30) throw ReportInputError(p.string() + ": line " + std::to_string(n) + ": expected 30 fields");
    s.t.push_back(to_double(f[0], p, n));
    s.gait.push_back(parse_gait(std::string(f[1]), p));
    s.phase.push_back(parse_kind(std::string(f[2]), p));
    std::array<std::vector<double>, 3>* groups[] = {&s.com, nullptr, nullptr, &s.dcm, &s.vrp, &s.ecmp, &s.force,
                                                    &s.lfoot, &s.rfoot};
    for (int g = 0; g < 9; ++g)
      for (int a = 0; a < 3; ++a) {
        const double v = to_double(f[static_cast<std::size_t>(3 + 3 * g + a)], p, n);
        if (groups[g] != nullptr) (*groups[g])[static_cast<std::size_t>(a)].push_back(v);
      }
  }
  if (s.t.empty()) throw ReportInputError(p.string() + ": no samples");
  return s;
}

Series sample_plan(const Plan& plan) {
  Series s;
  for (double t : sample_times(plan.duration(), 0.001)) {
    const PlanSample x = plan.evaluate(t);
    s.t.push_back(t);
    s.gait.push_back(x.gait);
    s.phase.push_back(x.phase);
    for (int a = 0; a < 3; ++a) {
      const auto i = static_cast<std::size_t>(a);
      s.com[i].push_back(x.com[a]);
      s.dcm[i].push_back(x.dcm[a]);
      s.vrp[i].push_back(x.vrp[a]);
      s.ecmp[i].push_back(x.ecmp[a]);
      s.force[i].push_back(x.leg_force[a]);
      s.lfoot[i].push_back(x.left_foot.position[a]);
      s.rfoot[i].push_back(x.right_foot.position[a]);
    }
  }
  return s;
}

std::vector<ScalingRow> read_scaling_csv(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw ReportInputError(p.string() + ": cannot open file");
  std::string line;
  std::getline(in, line);
  std::vector<std::string_view> head;
  const std::string header = line;
  split(header, head);
  auto col = [&](const char* name) -> std::size_t {
    for (std::size_t i = 0; i < head.size(); ++i)
      if (head[i] == name) return i;
    throw ReportInputError(p.string() + ": expected a column '" + name + "'");
  };
  const std::size_t c_method = col("method"), c_status = col("status"), c_wp = col("waypoints"),
                    c_total = col("total_s"), c_mem = col("memory_bytes"), c_res = col("residual");
  std::vector<ScalingRow> rows;
  std::vector<std::string_view> f;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    split(line, f);
    if (f.size() < head.size()) throw ReportInputError(p.string() + ": line " + std::to_string(n) + ": too few fields");
    if (f[c_status] != "ok") continue;
    rows.push_back({std::string(f[c_method]), to_double(f[c_wp], p, n), to_double(f[c_total], p, n),
                    to_double(f[c_mem], p, n), f[c_res].empty() ? 0.0 : to_double(f[c_res], p, n)});
  }
  return rows;
}

}  // namespace

Series Series::decimated(std::size_t n) const {
  if (size() <= n || n < 2) return *this;
  const std::size_t k = (size() + n - 1) / n;
  Series d;
  auto take = [&](std::size_t i) {
    d.t.push_back(t[i]);
    d.gait.push_back(gait[i]);
    d.phase.push_back(phase[i]);
    for (std::size_t a = 0; a < 3; ++a) {
      d.com[a].push_back(com[a][i]);
      d.dcm[a].push_back(dcm[a][i]);
      d.vrp[a].push_back(vrp[a][i]);
      d.ecmp[a].push_back(ecmp[a][i]);
      d.force[a].push_back(force[a][i]);
      d.lfoot[a].push_back(lfoot[a][i]);
      d.rfoot[a].push_back(rfoot[a][i]);
    }
  };
  for (std::size_t i = 0; i < size(); ++i) {
    const bool change = i > 0 && phase[i] != phase[i - 1];
    const bool before_change = i + 1 < size() && phase[i + 1] != phase[i];
    if (i % k == 0 || i + 1 == size() || change || before_change) take(i);
  }
  return d;
}

ReportData load_report_data(const fs::path& dir, const std::optional<fs::path>& scenario) {
  if (!fs::is_directory(dir)) throw ReportInputError(dir.string() + ": not a directory");
  ReportData d;
  d.dir = dir;
  const fs::path plan_file = dir / "plan.json", traj_file = dir / "trajectory.csv", verify_file = dir / "verify.json",
                 scaling_csv = dir / "scaling.csv", scaling_file = dir / "scaling.json";
  if (fs::exists(plan_file)) d.plan_json = read_json(plan_file), d.sources.push_back("plan.json");
  if (fs::exists(verify_file)) d.verify_json = read_json(verify_file), d.sources.push_back("verify.json");
  if (fs::exists(scaling_file)) d.scaling_json = read_json(scaling_file), d.sources.push_back("scaling.json");
  if (fs::exists(scaling_csv)) d.scaling = read_scaling_csv(scaling_csv), d.sources.push_back("scaling.csv");
  const bool have_traj = fs::exists(traj_file);

  // The scenario: given, or recorded by plan/verify.
  std::optional<fs::path> sp = scenario;
  if (!sp && d.plan_json && d.plan_json->contains("scenario") && (*d.plan_json)["scenario"].is_string())
    sp = fs::path((*d.plan_json)["scenario"].get<std::string>());
  if (!sp && d.verify_json && d.verify_json->contains("scenario_path") && (*d.verify_json)["scenario_path"].is_string())
    sp = fs::path((*d.verify_json)["scenario_path"].get<std::string>());
  if (sp && !fs::exists(*sp) && sp->is_relative() && fs::exists(dir / *sp)) sp = dir / *sp;
  if (sp) {
    if (!fs::exists(*sp)) throw ReportInputError(sp->string() + ": cannot open file (the scenario of the report)");
    try {
      d.scenario = load_scenario(*sp);
    } catch (const std::exception& e) {
      throw ReportInputError(sp->string() + ": " + e.what());
    }
    d.scenario_path = *sp;
    d.name = sp->filename().string();
    try {
      d.stages = plan_stages(*d.scenario);
    } catch (const std::invalid_argument& e) {
      throw ReportInputError(sp->string() + ": " + e.what());
    }
    d.plan = build_plan(*d.stages);
    d.foot_length = d.scenario->robot.foot_length;
    d.foot_width = d.scenario->robot.foot_width;
  }
  if (d.name.empty() && d.verify_json && d.verify_json->contains("scenario") && (*d.verify_json)["scenario"].is_string())
    d.name = (*d.verify_json)["scenario"].get<std::string>();
  if (d.name.empty()) d.name = fs::absolute(dir).lexically_normal().filename().string();

  if (have_traj) {
    d.series = read_trajectory(traj_file);
    d.sources.push_back("trajectory.csv");
  } else if (d.plan) {
    d.series = sample_plan(*d.plan);
  }
  // Phases and constants: plan.json, else the re-planned plan.
  if (d.plan_json) {
    try {
      const auto& j = *d.plan_json;
      d.b = j.at("b").get<double>();
      d.mass = j.at("mass").get<double>();
      d.gravity = j.at("gravity").get<double>();
      d.duration = j.at("duration").get<double>();
      for (const auto& p : j.at("phases")) {
        PhaseInfo ph;
        ph.t0 = p.at("t0").get<double>();
        ph.t1 = p.at("t1").get<double>();
        ph.gait = parse_gait(p.at("gait").get<std::string>(), plan_file);
        ph.kind = parse_kind(p.at("phase").get<std::string>(), plan_file);
        for (const auto& s : p.at("support")) ph.support.emplace_back(s.at(0).get<double>(), s.at(1).get<double>(), s.at(2).get<double>());
        d.phases.push_back(std::move(ph));
      }
    } catch (const nlohmann::json::exception& e) {
      throw ReportInputError(plan_file.string() + ": expected the plan.json of docs/formats.md (" + e.what() + ")");
    }
  } else if (d.plan) {
    d.b = d.plan->constants().b;
    d.mass = d.scenario->robot.mass;
    d.gravity = d.scenario->robot.gravity;
    d.duration = d.plan->duration();
    for (const TimelinePhase& p : d.plan->phases()) d.phases.push_back({p.t0, p.t1, p.gait, p.kind, p.support});
  }
  if (!d.has_plan() && !d.verify_json && d.scaling.empty())
    throw ReportInputError(dir.string() + ": expected plan.json/trajectory.csv, verify.json or scaling.csv "
                                          "(run walkrun plan, verify or scale with --out " + dir.string() + ")");
  return d;
}

}  // namespace walkrun::report
