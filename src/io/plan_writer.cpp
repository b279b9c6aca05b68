#include "walkrun/io/plan_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace walkrun {

const char* trajectory_csv_header() {
  return "t,gait,phase,com_x,com_y,com_z,com_vx,com_vy,com_vz,com_ax,com_ay,com_az,dcm_x,dcm_y,dcm_z,vrp_x,vrp_y,"
         "vrp_z,ecmp_x,ecmp_y,ecmp_z,force_x,force_y,force_z,lfoot_x,lfoot_y,lfoot_z,rfoot_x,rfoot_y,rfoot_z";
}

std::vector<double> sample_times(double duration, double dt) {
  if (!(std::isfinite(dt) && dt > 0.0))
    throw std::invalid_argument("sample_times: expected a positive finite dt, got " + std::to_string(dt));
  std::vector<double> t;
  const auto n = static_cast<long long>(std::floor(duration / dt));
  for (long long k = 0; k <= n + 1; ++k) {
    const double tk = static_cast<double>(k) * dt;  // k·dt, not accumulated: no drift
    if (tk > duration) break;
    t.push_back(tk);
  }
  // The final time: appended, or replacing the last grid point when that is the final time up to
  // the rounding of k·dt and of the summed phase durations (1 ns, far below any dt allowed).
  if (!t.empty() && duration - t.back() <= 1e-9)
    t.back() = duration;
  else
    t.push_back(duration);
  return t;
}

namespace {
void put(std::string& line, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.17g", v);
  line += buf;
}
void put(std::string& line, const Eigen::Vector3d& v) {
  put(line, v.x());
  put(line, v.y());
  put(line, v.z());
}
}  // namespace

void write_trajectory_csv(const Plan& plan, double dt, std::ostream& out) {
  out << trajectory_csv_header() << '\n';
  std::string line;
  for (double t : sample_times(plan.duration(), dt)) {
    const PlanSample s = plan.evaluate(t);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", t);
    line = buf;
    line += ',';
    line += to_string(s.gait);
    line += ',';
    line += to_string(s.phase);
    put(line, s.com);
    put(line, s.com_velocity);
    put(line, s.com_acceleration);
    put(line, s.dcm);
    put(line, s.vrp);
    put(line, s.ecmp);
    put(line, s.leg_force);
    put(line, s.left_foot.position);
    put(line, s.right_foot.position);
    line += '\n';
    out << line;
  }
}

nlohmann::json plan_json(const Plan& plan) {
  nlohmann::json j;
  j["b"] = plan.constants().b;
  j["mass"] = plan.constants().mass;
  j["gravity"] = plan.constants().gravity;
  j["duration"] = plan.duration();
  nlohmann::json phases = nlohmann::json::array();
  for (const TimelinePhase& p : plan.phases()) {
    nlohmann::json support = nlohmann::json::array();
    for (const Eigen::Vector3d& c : p.support) support.push_back({c.x(), c.y(), c.z()});
    phases.push_back({{"t0", p.t0}, {"t1", p.t1}, {"gait", to_string(p.gait)}, {"phase", to_string(p.kind)},
                      {"support", support}});
  }
  j["phases"] = std::move(phases);
  return j;
}

nlohmann::json global_system_json(const GlobalSystem& system, const GlobalSolution& solution) {
  return {{"waypoints", system.layout.waypoints},
          {"targets", system.layout.targets},
          {"unknowns", solution.unknowns},
          {"nonzeros", solution.nonzeros},
          {"factor_nonzeros", solution.factor_nonzeros},
          {"solver", to_string(solution.solver)},
          {"rcond", solution.rcond},
          {"condest", solution.condest}};
}

void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>>& files) {
  std::vector<std::filesystem::path> temporaries;
  auto cleanup = [&] {
    std::error_code ec;
    for (const auto& p : temporaries) std::filesystem::remove(p, ec);
  };
  for (const auto& [path, write] : files) {
    std::filesystem::path tmp = path;
    tmp += ".tmp" + std::to_string(::getpid());
    temporaries.push_back(tmp);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) write(out);
    out.flush();
    if (!out) {
      cleanup();
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(temporaries[i], files[i].first, ec);
    if (ec) {
      cleanup();
      throw std::runtime_error("cannot rename to " + files[i].first.string() + " (" + ec.message() + ")");
    }
  }
}

}  // namespace walkrun
