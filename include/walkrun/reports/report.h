#pragma once
/// @file
/// Reports (issue 6): `walkrun report DIR` reads what `walkrun plan`, `verify` and `scale` wrote into DIR
/// (plan.json, trajectory.csv, verify.json, scaling.csv/scaling.json) and writes DIR/report.html (one file,
/// SVG figures inline, tables as HTML tables, no external assets) and DIR/report.pdf (the same figures and
/// tables, one document), drawn with PLplot (cairo drivers). The scenario recorded in plan.json (`scenario`)
/// or verify.json (`scenario_path`), or given explicitly, is re-planned for its parameters, the sole outlines
/// and the global-system heatmaps (thesis Figs. 5.3–5.5); the time series come from trajectory.csv when it is
/// there (decimated for drawing only).
///
/// When DIR holds sim.csv and sim.json (`walkrun simulate SCENARIO --out DIR`, docs/formats.md) the report has a
/// Simulation section: whether the robot fell (PASS/FAIL, also in the header), the RMS and maximum tracking errors
/// against the thesis' anchors (ch. 8), reference and simulated DCM/CoM with the desired VRP (Figs. 8.2/8.3), the
/// tracking errors, the feet's contact forces, the legs' joint torques, peak torque per joint against its limit,
/// the controller's timing, and the PNG snapshots sim.json lists (inline in the HTML, named in the PDF).
///
/// When DIR holds robustness.json (`walkrun robustness SCENARIO --out DIR`) the report has a Robustness section: per
/// phase class a polar figure of the largest survived push (m g) against its direction, open loop and with
/// replanning, and a table of every cell.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace walkrun {

/// DIR holds nothing a report can be made of, or a file in it cannot be read or is malformed: what() names the
/// file and, for sim.csv/sim.json, the column or field ("…/sim.json: rms_mm.dcm: expected …, got …").
class ReportInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Options of write_report().
struct ReportOptions {
  /// The scenario to re-plan; when empty, the path recorded in DIR/plan.json (`scenario`) or DIR/verify.json
  /// (`scenario_path`) is used (relative paths: as given, else relative to DIR). Without a scenario the report
  /// is made from the files alone, without parameters, sole outlines and heatmaps.
  std::optional<std::filesystem::path> scenario;
  bool html = true;
  bool pdf = true;
  /// Most points per drawn curve (the data files are never decimated).
  std::size_t max_points = 1500;
  /// Largest global system (waypoints) drawn as heatmaps; larger ones are summarised only.
  long max_heatmap_size = 400;
  /// The directory the header names (and, without a scenario, the report's name comes from) when DIR is a staging
  /// directory that will become it (the CLI's OutputDir, walkrun/io/output_dir.h); unset: DIR itself.
  std::optional<std::filesystem::path> shown_dir;
};

/// What write_report() wrote.
struct ReportResult {
  std::filesystem::path html, pdf;  ///< empty when not written
  std::size_t html_bytes = 0;
  int pdf_pages = 0;
  std::vector<std::string> figures;  ///< figure ids, in order
  std::vector<std::string> tables;   ///< table ids, in order
  bool has_verification = false;
  bool has_simulation = false;       ///< DIR had sim.csv and sim.json
  bool fell = false;                 ///< sim.json's `fell`
  bool passed = true;                ///< verify.json's `passed` (true without verification) and the robot did not fall
  std::size_t snapshots_embedded = 0;  ///< snapshot PNGs inlined in the HTML
  double seconds = 0.0;
};

/// The walkrun version and git revision the reports library was built from: "0.1.0 (abc1234)".
[[nodiscard]] std::string report_version();

/// Writes DIR/report.html and DIR/report.pdf (both or neither: temporary names, renamed when complete).
/// @throws ReportInputError if DIR has no plan.json, trajectory.csv, verify.json, scaling.csv, sim.csv/sim.json or
///         robustness.json,
///         one is malformed, or only one of sim.csv and sim.json is there
/// @throws std::runtime_error if PLplot or the file system fails
ReportResult write_report(const std::filesystem::path& dir, const ReportOptions& options = {});

}  // namespace walkrun
