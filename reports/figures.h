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

[[nodiscard]] std::vector<Figure> make_figures(const ReportData& data, const ReportOptions& options);
[[nodiscard]] std::vector<Table> make_tables(const ReportData& data);

/// Sets walkrun's colour map 0 (white background, one colour per quantity) on a stream before plinit.
void setup_stream(plstream& p);
/// Renders one figure as an SVG document (svgcairo; `scratch` is a temporary file it may use).
[[nodiscard]] std::string render_svg(const Figure& f, double width_pt, const std::string& scratch);

/// Escapes PLplot's text escape character '#'.
[[nodiscard]] std::string plot_text(const std::string& s);

}  // namespace walkrun::report
