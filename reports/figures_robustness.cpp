// The report's robustness figures (walkrun robustness; robustness.json): per phase class a polar plot of the largest
// survived push against its direction, open loop and with replanning, in units of m g. Top view with the robot
// facing up: θ = 0 (forward) points up and θ = 90° (the robot's left) to the left.
#include <fmt/core.h>

#include "figures_draw.h"
#include "figures_plplot.h"

namespace walkrun::report::figures_internal {

namespace {

constexpr int kOpen = kCom, kReplan = kDcm, kAdjust = kVrp;  // blue, red, green

/// A mode's colour, point symbol (PLplot's poin codes: 4 circle, 6 square, 3 star), line style and symbol name.
struct ModeStyle {
  int colour, symbol, line;
  const char* symbol_name;
};
ModeStyle mode_style(const std::string& mode) {
  if (mode == "open") return {kOpen, 4, kSolid, "circles"};
  if (mode == "replan") return {kReplan, 6, kDashed, "squares"};
  return {kAdjust, 3, kDotted, "stars"};
}

/// The plot coordinates of radius r at heading-frame angle θ (deg): up is forward, left the robot's left.
std::array<double, 2> polar(double r, double deg) {
  const double a = deg * M_PI / 180.0;
  return {-r * std::sin(a), r * std::cos(a)};
}

/// A ring step (m g) that gives 2–6 rings up to rmax.
double ring_step(double rmax) {
  for (double s : {0.05, 0.1, 0.25, 0.5, 1.0})
    if (rmax / s <= 6.0) return s;
  return std::ceil(rmax / 6.0);
}

}  // namespace

void draw_robustness_polar(plstream& p, const Frame& f, const RobustnessRun& r, const std::string& phase) {
  const RobustnessRun::Phase* ph = nullptr;
  for (const auto& x : r.phases)
    if (x.name == phase) ph = &x;
  if (ph == nullptr) return;
  double rmax = r.max_force_mg;
  for (const auto& c : r.cells)
    if (c.phase == phase && c.largest_mg) rmax = std::max(rmax, *c.largest_mg);
  if (!(rmax > 0.0)) rmax = 1.0;
  // The outermost ring: rmax rounded up to a ring (1e-9: 1.0 / 0.25 in floating point is not rounded up to 5).
  const double step = ring_step(rmax), outer = std::ceil(rmax / step - 1e-9) * step;
  // Equal scales on both axes (circles stay round), with room left and right for the spokes' labels; in the
  // frame's upper part, the legend below it.
  const double xlim = 2.0 * outer, ylim = 1.25 * outer;
  p.vpas(f.x0 + 0.02 * (f.x1 - f.x0), f.x1 - 0.02 * (f.x1 - f.x0), f.y0 + 0.14 * (f.y1 - f.y0),
         f.y1 - 0.08 * (f.y1 - f.y0), ylim / xlim);
  p.wind(-xlim, xlim, -ylim, ylim);
  // Rings and their labels (m g), between two spokes.
  p.schr(0, 0.7);
  for (double ring = step; ring <= outer + 1e-9; ring += step) {  // 1e-9: the sum of steps' rounding
    std::vector<PLFLT> xs, ys;
    for (int k = 0; k <= 180; ++k) {
      const auto [x, y] = polar(ring, 2.0 * k);
      xs.push_back(x), ys.push_back(y);
    }
    p.col0(kGrey);
    p.lsty(kDotted);
    p.width(0.8);
    p.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    const auto [lx, ly] = polar(ring, 180.0 / std::max(r.directions, 2) + 180.0);
    p.col0(kGrey);
    p.ptex(lx, ly, 1.0, 0.0, 0.5, fmt::format("{:g}{}", ring, ring + step > outer + 1e-9 ? " m g" : "").c_str());
  }
  p.lsty(kSolid);
  // Spokes at the scanned directions, labelled with the angle and its name relative to the reference foot.
  for (int k = 0; k < r.directions; ++k) {
    const double deg = 360.0 * k / r.directions;
    std::string label;
    for (const auto& c : r.cells)
      if (c.phase == phase && c.direction == k) label = c.label;
    const auto [x, y] = polar(outer, deg);
    p.col0(kGrey);
    p.width(0.6);
    p.join(0.0, 0.0, x, y);
    const auto [tx, ty] = polar(outer * 1.1, deg);
    // Left of the centre right-aligned, right of it left-aligned; on the vertical (|x| below sin's rounding of 0° and
    // 180°, 1e-16 relative) centred.
    const double just = tx < -1e-9 * outer ? 1.0 : tx > 1e-9 * outer ? 0.0 : 0.5;
    p.col0(kBlack);
    p.schr(0, 0.75);
    // Labels below the centre one text height lower (0.04 of the radius), so that they hang below their spoke.
    p.ptex(tx, ty - (ty < -1e-9 * outer ? 0.04 * outer : 0.0), 1.0, 0.0, just,
           plot_text(fmt::format("{:g}°{}", deg, label.empty() ? "" : " " + label)).c_str());
  }
  // One closed curve per mode through its directions' F*; survived-max points are lower bounds (triangles), an
  // unpushed fall sits at the centre (cross).
  std::vector<LegendItem> items;
  bool any_max = false, any_unpushed = false;
  for (const std::string& mode : r.modes) {
    const ModeStyle style = mode_style(mode);
    const int colour = style.colour;
    std::vector<PLFLT> xs, ys;
    for (int k = 0; k < r.directions; ++k)
      for (const auto& c : r.cells)
        if (c.phase == phase && c.mode == mode && c.direction == k) {
          const auto [x, y] = polar(c.largest_mg.value_or(0.0), c.angle_deg);
          xs.push_back(x), ys.push_back(y);
          PLFLT px = x, py = y;
          p.col0(colour);
          p.schr(0, 0.9);
          p.poin(1, &px, &py, c.unpushed_fell ? 5 : c.survived_max ? 7 : style.symbol);
          any_max = any_max || c.survived_max;
          any_unpushed = any_unpushed || c.unpushed_fell;
        }
    if (xs.size() >= 3) xs.push_back(xs.front()), ys.push_back(ys.front());
    p.col0(colour);
    p.lsty(style.line);
    p.width(2.0);
    if (xs.size() >= 2) p.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    p.lsty(kSolid);
    items.push_back({robustness_mode_name(mode) + " (" + style.symbol_name + ")", colour, style.line});
  }
  p.col0(kBlack);
  p.schr(0, 0.8);
  p.mtex("t", 2.4, 0.5, 0.5,
         plot_text(fmt::format("{}: push at {:.3f} s; rings in m g ({:.0f} N)", phase, ph->push_t, r.weight_n)).c_str());
  p.schr(0, 0.7);
  p.mtex("t", 0.8, 0.5, 0.5,
         plot_text(fmt::format("top view, robot facing up; outward = the {} foot's side", ph->reference_foot)).c_str());
  vp(p, f, 0.02, 0.98, 0.0, 0.11);
  p.wind(0, 1, 0, 1);
  if (any_max) items.push_back({"triangle: survived the maximum (a lower bound)", kBlack, kSolid, LegendItem::symbol});
  if (any_unpushed) items.push_back({"cross: the unpushed run fell", kBlack, kSolid, LegendItem::symbol});
  legend(p, items, kTopLeft, 2, 0.75, 0.0, 0.0);
}

}  // namespace walkrun::report::figures_internal

namespace walkrun::report {

std::string robustness_mode_name(const std::string& mode) {
  if (mode == "open") return "open loop";
  if (mode == "replan") return "replan (closed loop)";
  return "replan + step adjustment";
}

}  // namespace walkrun::report
