// The report's PLplot helpers (figures_plplot.h): viewports within a frame, axes and grids, curves (whole or
// where a mask holds), filled and outlined boxes, legends, the plan's phases as shading and legend entries, and
// the stream set-up (colour map 0) and text escaping declared in figures.h.
#include "figures_plplot.h"

namespace walkrun::report {

namespace figures_internal {

namespace {

int phase_colour(PhaseKind k) {
  switch (k) {
    case PhaseKind::stand: return kStand;
    case PhaseKind::double_support: return kDouble;
    case PhaseKind::single_support: return kSingle;
    case PhaseKind::stance: return kStance;
    case PhaseKind::flight: return kFlight;
  }
  return kStand;
}

const char* phase_label(PhaseKind k) {
  switch (k) {
    case PhaseKind::stand: return "standing";
    case PhaseKind::double_support: return "double support";
    case PhaseKind::single_support: return "single support";
    case PhaseKind::stance: return "running stance";
    case PhaseKind::flight: return "flight";
  }
  return "";
}

}  // namespace

void vp(plstream& p, const Frame& f, double a, double b, double c, double d) {
  p.vpor(f.x0 + a * (f.x1 - f.x0), f.x0 + b * (f.x1 - f.x0), f.y0 + c * (f.y1 - f.y0), f.y0 + d * (f.y1 - f.y0));
}

void axes(plstream& p, const std::string& xl, const std::string& yl, const std::string& title,
          const char* xopt, const char* yopt) {
  p.col0(kBlack);
  p.lsty(kSolid);
  p.width(1.0);
  p.box(xopt, 0.0, 0, yopt, 0.0, 0);
  p.lab(plot_text(xl).c_str(), plot_text(yl).c_str(), plot_text(title).c_str());
}

void grid(plstream& p, const char* xopt, const char* yopt) {
  p.col0(kLight);
  p.lsty(kSolid);
  p.width(0.5);
  p.box(xopt, 0.0, 0, yopt, 0.0, 0);
}

void curve(plstream& p, const std::vector<double>& x, const std::vector<double>& y, int colour, int style,
           double width) {
  if (x.size() < 2) return;
  p.col0(colour);
  p.lsty(style);
  p.width(width);
  p.line(static_cast<PLINT>(x.size()), x.data(), y.data());
  p.lsty(kSolid);
}

void curve_where(plstream& p, const std::vector<double>& x, const std::vector<double>& y, const std::vector<bool>& keep,
                 int colour, int style, double width) {
  std::vector<double> xs, ys;
  auto flush = [&] {
    curve(p, xs, ys, colour, style, width);
    xs.clear(), ys.clear();
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (keep[i]) {
      xs.push_back(x[i]), ys.push_back(y[i]);
    } else {
      flush();
    }
  }
  flush();
}

void rect(plstream& p, double x0, double x1, double y0, double y1, int colour) {
  const PLFLT xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
  p.col0(colour);
  p.psty(0);
  p.fill(4, xs, ys);
}

void outline(plstream& p, double x0, double x1, double y0, double y1, int colour, double width) {
  const PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
  p.col0(colour);
  p.lsty(kSolid);
  p.width(width);
  p.line(5, xs, ys);
}

void fill_polygon(plstream& p, std::span<const Eigen::Vector2d> corners, int colour) {
  std::vector<PLFLT> xs, ys;
  for (const Eigen::Vector2d& c : corners) xs.push_back(c.x()), ys.push_back(c.y());
  p.col0(colour);
  p.psty(0);
  p.fill(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
}

void outline_polygon(plstream& p, std::span<const Eigen::Vector2d> corners, int colour, double width) {
  std::vector<PLFLT> xs, ys;
  for (const Eigen::Vector2d& c : corners) xs.push_back(c.x()), ys.push_back(c.y());
  if (!corners.empty()) xs.push_back(corners.front().x()), ys.push_back(corners.front().y());
  p.col0(colour);
  p.lsty(kSolid);
  p.width(width);
  p.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
}

void legend(plstream& p, const std::vector<LegendItem>& items, PLINT position, int columns, double scale,
            double x, double y) {
  const int n = static_cast<int>(items.size());
  if (n == 0) return;
  std::vector<PLINT> opt(n), text_colors(n, kBlack), box_colors(n), box_patterns(n, 0), line_colors(n),
      line_styles(n), symbol_colors(n), symbol_numbers(n, 1);
  std::vector<PLFLT> box_scales(n, 0.8), box_widths(n, 1.0), line_widths(n, 2.0), symbol_scales(n, 1.0);
  std::vector<std::string> texts(n), symbols(n, "#(728)");
  std::vector<const char*> tp(n), sp(n);
  for (int i = 0; i < n; ++i) {
    const LegendItem& it = items[static_cast<std::size_t>(i)];
    opt[i] = it.kind == LegendItem::box ? PL_LEGEND_COLOR_BOX : it.kind == LegendItem::line ? PL_LEGEND_LINE : PL_LEGEND_SYMBOL;
    box_colors[i] = line_colors[i] = symbol_colors[i] = it.colour;
    line_styles[i] = it.style;
    texts[static_cast<std::size_t>(i)] = plot_text(it.text);
    tp[i] = texts[static_cast<std::size_t>(i)].c_str();
    sp[i] = symbols[static_cast<std::size_t>(i)].c_str();
  }
  const int rows = (n + columns - 1) / columns;
  PLFLT w = 0.0, h = 0.0;
  p.lsty(kSolid);
  p.width(1.0);
  p.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX | (columns > 1 ? PL_LEGEND_ROW_MAJOR : 0), position,
           x, y, 0.05, kWhite, kGrey, kSolid, rows, columns, n, opt.data(), 0.8, scale, 1.8, 0.0, text_colors.data(),
           tp.data(), box_colors.data(), box_patterns.data(), box_scales.data(), box_widths.data(), line_colors.data(),
           line_styles.data(), line_widths.data(), symbol_colors.data(), symbol_scales.data(), symbol_numbers.data(),
           sp.data());
}

void shade_phases(plstream& p, const std::vector<PhaseInfo>& phases, double ylo, double yhi) {
  for (const PhaseInfo& ph : phases) rect(p, ph.t0, ph.t1, ylo, yhi, phase_colour(ph.kind));
}

void shade_phases(plstream& p, const ReportData& d, double ylo, double yhi) { shade_phases(p, d.phases, ylo, yhi); }

std::vector<LegendItem> phase_legend(const ReportData& d) {
  std::vector<LegendItem> items;
  for (PhaseKind k : {PhaseKind::double_support, PhaseKind::single_support, PhaseKind::stance, PhaseKind::flight,
                      PhaseKind::stand})
    if (std::any_of(d.phases.begin(), d.phases.end(), [&](const PhaseInfo& ph) { return ph.kind == k; }))
      items.push_back({phase_label(k), phase_colour(k), kSolid, LegendItem::box});
  return items;
}

}  // namespace figures_internal

using namespace figures_internal;  // the colour map (figures_plplot.h)

std::string plot_text(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    out += c;
    if (c == '#') out += '#';
  }
  return out;
}

void setup_stream(plstream& p) {
  struct Rgb { int r, g, b; };
  static const Rgb colours[kColours] = {
      {255, 255, 255}, {0, 0, 0},       {31, 119, 180}, {214, 39, 40},  {44, 160, 44},  {148, 103, 189},
      {140, 86, 75},   {255, 127, 14},  {127, 127, 127}, {225, 225, 225}, {238, 238, 238}, {205, 224, 242},
      {255, 241, 191}, {212, 238, 205}, {252, 218, 231}, {200, 0, 0},     {23, 190, 207}, {188, 189, 34},
      {227, 119, 194}, {31, 119, 180},  {214, 39, 40},   {44, 160, 44},   {148, 103, 189}, {140, 86, 75},
      {120, 180, 225}, {245, 140, 130}};
  p.scmap0n(kColours);
  for (int i = 0; i < kColours; ++i) p.scol0(i, colours[i].r, colours[i].g, colours[i].b);
  p.scolbg(255, 255, 255);
}

}  // namespace walkrun::report
