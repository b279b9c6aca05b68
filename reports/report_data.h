#pragma once
// Internal to walkrun::reports: what a report is made of, loaded from DIR (and the re-planned scenario).
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "walkrun/core/planner.h"
#include "walkrun/core/scenario.h"

namespace walkrun::report {

/// A time series of the plan (one row of trajectory.csv per sample).
struct Series {
  std::vector<double> t;
  std::vector<Gait> gait;
  std::vector<PhaseKind> phase;
  std::array<std::vector<double>, 3> com, dcm, vrp, ecmp, force, lfoot, rfoot;
  [[nodiscard]] std::size_t size() const { return t.size(); }
  /// Every k-th sample (and the last) so that at most n remain; phase changes are kept.
  [[nodiscard]] Series decimated(std::size_t n) const;
};

struct PhaseInfo {
  double t0 = 0.0, t1 = 0.0;
  Gait gait = Gait::walk;
  PhaseKind kind = PhaseKind::double_support;
  std::vector<Eigen::Vector3d> support;
};

/// One row of scaling.csv that was measured (status ok).
struct ScalingRow {
  std::string method;
  double waypoints = 0.0, total_s = 0.0, memory_bytes = 0.0, residual = 0.0;
};

struct ReportData {
  std::filesystem::path dir;
  std::string name;  ///< scenario name (file name) or DIR's name
  std::optional<std::filesystem::path> scenario_path;
  std::optional<Scenario> scenario;
  std::optional<PlanStages> stages;  ///< re-planned from the scenario
  std::optional<Plan> plan;
  std::optional<nlohmann::json> plan_json, verify_json, scaling_json;
  std::vector<std::string> sources;  ///< files read, for the header
  Series series;                     ///< full resolution (trajectory.csv or sampled from the plan at 1 ms)
  std::vector<PhaseInfo> phases;
  double mass = 0.0, gravity = 9.81, b = 0.0, duration = 0.0;
  double foot_length = 0.22, foot_width = 0.10;
  std::vector<ScalingRow> scaling;
  [[nodiscard]] bool has_plan() const { return !series.t.empty(); }
};

/// Loads DIR (see write_report()).
[[nodiscard]] ReportData load_report_data(const std::filesystem::path& dir,
                                          const std::optional<std::filesystem::path>& scenario);

}  // namespace walkrun::report
