#pragma once
// Internal to walkrun::reports: the report's figures (drawn with PLplot) and tables, and their renderers.
#include <functional>
#include <string>
#include <vector>

#include "report_data.h"
#include "walkrun/reports/report.h"

class plstream;

namespace walkrun::report {

/// A part of the page in normalised subpage coordinates, where a figure places its panels.
struct Frame {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
};

struct Figure {
  std::string id, section, title, caption;
  double aspect = 0.6;  ///< height / width of the SVG
  std::function<void(plstream&, const Frame&)> draw;
};

/// A cell's status colours a table row: 0 none, 1 passed, −1 failed.
struct Table {
  std::string id, section, title, caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> status;
};

/// A one-line statement at the top of a section, PASS/FAIL style: status 1 pass, −1 fail, 0 neither.
struct Note {
  std::string id, section, text;
  int status = 0;
};

/// A PNG snapshot of the simulation: inline (base64) in the HTML, named in the PDF.
struct Snapshot {
  std::string file;            ///< as listed in sim.json
  int width = 0, height = 0;   ///< of the file (0 when unreadable)
  int shown_width = 0, shown_height = 0;
  std::size_t file_bytes = 0;
  std::string png;             ///< the PNG to inline (the file, or downsampled); empty when skipped
  std::string status;          ///< what became of it, for the snapshot table
};

[[nodiscard]] std::vector<Figure> make_figures(const ReportData& data, const ReportOptions& options);
[[nodiscard]] std::vector<Table> make_tables(const ReportData& data);

[[nodiscard]] std::vector<Note> make_notes(const ReportData& data);
/// The simulation's peak leg torques per body mass (N m/kg) in walking and running beside the human references of
/// human_torques.h, one row per leg joint of toro.urdf's naming (left and right merged as the larger). Needs data.sim.
[[nodiscard]] Table human_torque_table(const ReportData& data);
/// A robustness.json mode as the report names it: "open loop" or "replan (closed loop)".
[[nodiscard]] std::string robustness_mode_name(const std::string& mode);
/// "the robot did not fall", or "the robot fell at 4.250 s (reason)".
[[nodiscard]] std::string fall_text(const SimRun& s);

/// Reads sim.json's snapshots (relative to DIR), each downsampled to at most `max_width` pixels wide and
/// `max_bytes` of PNG, or skipped with the reason in `status`.
[[nodiscard]] std::vector<Snapshot> load_snapshots(const ReportData& data, int max_width, std::size_t max_bytes);
/// The table naming the snapshots and what became of each (the PDF's only trace of them).
[[nodiscard]] Table snapshot_table(const std::vector<Snapshot>& snapshots, bool html);
/// Base64 (RFC 4648) of bytes.
[[nodiscard]] std::string base64(const std::string& bytes);

/// The joints of the peak-torque figure and table: sim.csv's order, then any only in sim.json.
[[nodiscard]] std::vector<std::string> torque_joints(const SimRun& s);

/// Sets walkrun's colour map 0 (white background, one colour per quantity) on a stream before plinit.
void setup_stream(plstream& p);
/// Renders one figure as an SVG document (svgcairo; `scratch` is a temporary file it may use).
[[nodiscard]] std::string render_svg(const Figure& f, double width_pt, const std::string& scratch);

/// Escapes PLplot's text escape character '#'.
[[nodiscard]] std::string plot_text(const std::string& s);

}  // namespace walkrun::report
