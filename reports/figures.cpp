// The report's figures, drawn with PLplot: thesis Figs. 6.1–6.8 (plan), 5.3–5.5 (global system), the
// verification figures and the scaling study.
#include "figures.h"

#include <plstream.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/core.h>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "walkrun/verify/scaling.h"

namespace walkrun::report {

namespace {

// Colour map 0: one colour per quantity, the same in every figure.
enum Colour : int {
  kWhite = 0, kBlack = 1, kCom = 2, kDcm = 3, kVrp = 4, kEcmp = 5, kFeet = 6, kForce = 7, kGrey = 8, kLight = 9,
  kStand = 10, kDouble = 11, kSingle = 12, kStance = 13, kFlight = 14, kFail = 15, kMethod0 = 16, kLeftLight = 24,
  kRightLight = 25, kColours = 26
};

constexpr int kSolid = 1, kDashed = 3, kDotted = 2;  // PLplot's default line styles (lsty)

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

void vp(plstream& p, const Frame& f, double a, double b, double c, double d) {
  p.vpor(f.x0 + a * (f.x1 - f.x0), f.x0 + b * (f.x1 - f.x0), f.y0 + c * (f.y1 - f.y0), f.y0 + d * (f.y1 - f.y0));
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void add(const std::vector<double>& v) {
    for (double x : v) add(x);
  }
  [[nodiscard]] Range padded(double frac, double min_span = 1e-3) const {
    Range r = *this;
    if (!(r.lo <= r.hi)) r.lo = 0.0, r.hi = 1.0;
    double span = r.hi - r.lo;
    if (span < min_span) {
      const double m = 0.5 * (r.lo + r.hi);
      r.lo = m - 0.5 * min_span, r.hi = m + 0.5 * min_span, span = min_span;
    }
    r.lo -= frac * span, r.hi += frac * span;
    return r;
  }
};

void axes(plstream& p, const std::string& xl, const std::string& yl, const std::string& title = "",
          const char* xopt = "bcnst", const char* yopt = "bcnstv") {
  p.col0(kBlack);
  p.lsty(kSolid);
  p.width(1.0);
  p.box(xopt, 0.0, 0, yopt, 0.0, 0);
  p.lab(plot_text(xl).c_str(), plot_text(yl).c_str(), plot_text(title).c_str());
}

void grid(plstream& p, const char* xopt = "g", const char* yopt = "g") {
  p.col0(kLight);
  p.lsty(kSolid);
  p.width(0.5);
  p.box(xopt, 0.0, 0, yopt, 0.0, 0);
}

void curve(plstream& p, const std::vector<double>& x, const std::vector<double>& y, int colour, int style = kSolid,
           double width = 1.6) {
  if (x.size() < 2) return;
  p.col0(colour);
  p.lsty(style);
  p.width(width);
  p.line(static_cast<PLINT>(x.size()), x.data(), y.data());
  p.lsty(kSolid);
}

/// Draws the runs of samples where keep[i] holds.
void curve_where(plstream& p, const std::vector<double>& x, const std::vector<double>& y, const std::vector<bool>& keep,
                 int colour, int style = kSolid, double width = 1.6) {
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

void outline(plstream& p, double x0, double x1, double y0, double y1, int colour, double width = 1.0) {
  const PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
  p.col0(colour);
  p.lsty(kSolid);
  p.width(width);
  p.line(5, xs, ys);
}

struct LegendItem {
  std::string text;
  int colour = kBlack;
  int style = kSolid;
  enum Kind { line, box, symbol } kind = line;
};

void legend(plstream& p, const std::vector<LegendItem>& items, PLINT position, int columns = 1, double scale = 0.8,
            double x = 0.01, double y = 0.01) {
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

constexpr PLINT kTopRight = PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT;
constexpr PLINT kTopLeft = PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT;
constexpr PLINT kOutsideRight = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP;
constexpr PLINT kBelow = PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM;

/// Samples where the VRP/eCMP is drawn: walking and standing (in running stances the walking b puts the eCMP
/// metres below the floor; in flight it is undefined).
std::vector<bool> contact_mask(const Series& s) {
  std::vector<bool> m(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) m[i] = s.phase[i] != PhaseKind::flight && s.phase[i] != PhaseKind::stance;
  return m;
}

/// Distinct footholds of the plan (sole centres in contact at any phase).
std::vector<Eigen::Vector3d> footholds(const ReportData& d) {
  std::vector<Eigen::Vector3d> out;
  for (const PhaseInfo& ph : d.phases)
    for (const Eigen::Vector3d& s : ph.support)
      if (std::none_of(out.begin(), out.end(), [&](const Eigen::Vector3d& q) { return (q - s).norm() < 1e-9; }))
        out.push_back(s);
  return out;
}

/// Shades the plan's phases by kind over [ylo, yhi] (in the current window).
void shade_phases(plstream& p, const ReportData& d, double ylo, double yhi) {
  for (const PhaseInfo& ph : d.phases) rect(p, ph.t0, ph.t1, ylo, yhi, phase_colour(ph.kind));
}

std::vector<LegendItem> phase_legend(const ReportData& d) {
  std::vector<LegendItem> items;
  for (PhaseKind k : {PhaseKind::double_support, PhaseKind::single_support, PhaseKind::stance, PhaseKind::flight,
                      PhaseKind::stand})
    if (std::any_of(d.phases.begin(), d.phases.end(), [&](const PhaseInfo& ph) { return ph.kind == k; }))
      items.push_back({phase_label(k), phase_colour(k), kSolid, LegendItem::box});
  return items;
}

// ---------------------------------------------------------------------------------------------------------
// Plan figures (thesis ch. 6)

void draw_top_view(plstream& p, const Frame& f, const ReportData& d, const Series& s) {
  Range rx, ry;
  for (int a : {0}) rx.add(s.com[a]), rx.add(s.dcm[a]);
  ry.add(s.com[1]), ry.add(s.dcm[1]);
  const auto holds = footholds(d);
  for (const auto& h : holds) {
    rx.add(h.x() - d.foot_length / 2), rx.add(h.x() + d.foot_length / 2);
    ry.add(h.y() - d.foot_width / 2), ry.add(h.y() + d.foot_width / 2);
  }
  rx = rx.padded(0.03), ry = ry.padded(0.12);
  vp(p, f, 0.08, 0.98, 0.30, 0.95);
  p.wind(rx.lo, rx.hi, ry.lo, ry.hi);
  grid(p);
  for (const auto& h : holds) {
    rect(p, h.x() - d.foot_length / 2, h.x() + d.foot_length / 2, h.y() - d.foot_width / 2, h.y() + d.foot_width / 2,
         kLight);
    outline(p, h.x() - d.foot_length / 2, h.x() + d.foot_length / 2, h.y() - d.foot_width / 2,
            h.y() + d.foot_width / 2, kFeet, 1.5);
  }
  const auto contact = contact_mask(s);
  curve_where(p, s.ecmp[0], s.ecmp[1], contact, kEcmp, kSolid, 1.4);
  curve(p, s.dcm[0], s.dcm[1], kDcm, kDashed);
  curve(p, s.com[0], s.com[1], kCom);
  axes(p, "x (m)", "y (m)");
  vp(p, f, 0.08, 0.98, 0.0, 0.16);
  p.wind(0, 1, 0, 1);
  legend(p,
         {{"CoM x", kCom}, {"DCM ξ", kDcm, kDashed}, {"VRP = eCMP (walking)", kEcmp},
          {fmt::format("soles {:.2f} × {:.2f} m", d.foot_length, d.foot_width), kFeet}},
         PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 4, 0.7, 0.0, 0.0);
}

/// Force lines of action: from the eCMP to the CoM, every `step` seconds during contact.
void force_lines(plstream& p, const Series& s, int axis) {
  double next_stance = -1.0, next_walk = -1.0;
  p.col0(kForce);
  p.lsty(kSolid);
  p.width(0.6);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const PhaseKind k = s.phase[i];
    if (k == PhaseKind::flight || k == PhaseKind::stand) continue;
    double& next = k == PhaseKind::stance ? next_stance : next_walk;
    if (s.t[i] < next) continue;
    next = s.t[i] + (k == PhaseKind::stance ? 0.01 : 0.08);
    // The line of action through the CoM down to the floor under the stance foot (the lower foot).
    const auto a = static_cast<std::size_t>(axis);
    const double fz = s.force[2][i];
    if (!(fz > 1e-6)) continue;
    const double floor = std::min(s.lfoot[2][i], s.rfoot[2][i]);
    const double along = (s.com[2][i] - floor) / fz;
    p.join(s.com[a][i] - along * s.force[a][i], floor, s.com[a][i], s.com[2][i]);
  }
}

void draw_side_views(plstream& p, const Frame& f, const ReportData& d, const Series& full, const Series& s) {
  const auto contact = contact_mask(s);
  const auto holds = footholds(d);
  Range rz;
  rz.add(s.com[2]), rz.add(s.dcm[2]);
  for (const auto& h : holds) rz.add(h.z());
  rz = rz.padded(0.06);
  for (int axis : {0, 1}) {
    const auto a = static_cast<std::size_t>(axis);
    Range rh;
    rh.add(s.com[a]), rh.add(s.dcm[a]);
    for (std::size_t i = 0; i < s.size(); ++i)
      if (contact[i]) rh.add(s.ecmp[a][i]), rz.add(s.ecmp[2][i]);
    const double half = axis == 0 ? d.foot_length / 2 : d.foot_width / 2;
    for (const auto& h : holds) rh.add(h[axis] - half), rh.add(h[axis] + half);
    rh = rh.padded(0.03);
    if (axis == 0)
      vp(p, f, 0.07, 0.68, 0.22, 0.93);
    else
      vp(p, f, 0.76, 0.98, 0.22, 0.93);
    p.wind(rh.lo, rh.hi, rz.lo, rz.hi);
    grid(p);
    force_lines(p, full, axis);
    for (const auto& h : holds) {
      p.col0(kFeet);
      p.width(3.0);
      p.join(h[axis] - half, h.z(), h[axis] + half, h.z());
    }
    curve_where(p, s.ecmp[a], s.ecmp[2], contact, kEcmp, kSolid, 1.4);
    curve_where(p, s.vrp[a], s.vrp[2], contact, kVrp, kSolid, 1.4);
    curve(p, s.dcm[a], s.dcm[2], kDcm, kDashed);
    curve(p, s.com[a], s.com[2], kCom, kSolid, 2.0);
    axes(p, axis == 0 ? "x (m)" : "y (m)", "z (m)", axis == 0 ? "side view x–z" : "front view y–z");
  }
  vp(p, f, 0.07, 0.98, 0.0, 0.1);
  p.wind(0, 1, 0, 1);
  legend(p,
         {{"CoM x", kCom}, {"DCM ξ", kDcm, kDashed}, {"VRP v (walking)", kVrp}, {"eCMP (walking)", kEcmp},
          {"leg force, line of action", kForce}, {"soles", kFeet}},
         PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 3, 0.7, 0.0, 0.0);
}

void draw_time_axes(plstream& p, const Frame& f, const ReportData& d, const Series& s,
                    const std::vector<int>& axes_shown) {
  const auto contact = contact_mask(s);
  const int n = static_cast<int>(axes_shown.size());
  const double top = 0.95, bottom = 0.22, gap = 0.06;
  const double h = (top - bottom - gap * (n - 1)) / n;
  for (int k = 0; k < n; ++k) {
    const auto a = static_cast<std::size_t>(axes_shown[static_cast<std::size_t>(k)]);
    Range r;
    r.add(s.com[a]), r.add(s.dcm[a]);
    for (std::size_t i = 0; i < s.size(); ++i)
      if (contact[i]) r.add(s.vrp[a][i]);
    r = r.padded(0.05);
    const double y1 = top - k * (h + gap);
    vp(p, f, 0.08, 0.98, y1 - h, y1);
    p.wind(0.0, std::max(d.duration, s.t.back()), r.lo, r.hi);
    shade_phases(p, d, r.lo, r.hi);
    grid(p);
    curve_where(p, s.t, s.vrp[a], contact, kVrp, kSolid, 1.4);
    curve(p, s.t, s.dcm[a], kDcm, kDashed);
    curve(p, s.t, s.com[a], kCom, kSolid, 2.0);
    const char* name = a == 0 ? "x (m)" : a == 1 ? "y (m)" : "z (m)";
    axes(p, k + 1 == n ? "t (s)" : "", name);
  }
  vp(p, f, 0.08, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"CoM", kCom}, {"DCM", kDcm, kDashed}, {"VRP (walking)", kVrp}};
  for (const auto& it : phase_legend(d)) items.push_back(it);
  legend(p, items, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 4, 0.7, 0.0, 0.0);
}

void draw_forces(plstream& p, const Frame& f, const ReportData& d, const Series& s) {
  const double weight = d.mass * d.gravity;
  Range rz, rh;
  rz.add(s.force[2]), rz.add(0.0), rz.add(weight);
  rh.add(s.force[0]), rh.add(s.force[1]);
  rz = rz.padded(0.05), rh = rh.padded(0.08);
  const double tmax = std::max(d.duration, s.t.back());
  vp(p, f, 0.09, 0.98, 0.56, 0.95);
  p.wind(0.0, tmax, rz.lo, rz.hi);
  shade_phases(p, d, rz.lo, rz.hi);
  grid(p);
  p.col0(kGrey);
  p.lsty(kDashed);
  p.width(1.0);
  p.join(0.0, weight, tmax, weight);
  p.lsty(kSolid);
  curve(p, s.t, s.force[2], kForce, kSolid, 2.0);
  axes(p, "", "vertical F_z (N)", fmt::format("leg force F = m/b² (x − r_ecmp), m = {:.4g} kg", d.mass));
  vp(p, f, 0.09, 0.98, 0.22, 0.50);
  p.wind(0.0, tmax, rh.lo, rh.hi);
  shade_phases(p, d, rh.lo, rh.hi);
  grid(p);
  curve(p, s.t, s.force[0], kForce, kSolid, 1.6);
  curve(p, s.t, s.force[1], kForce, kDotted, 1.6);
  axes(p, "t (s)", "horizontal F_x, F_y (N)");
  vp(p, f, 0.09, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"F_z", kForce}, {"F_x", kForce}, {"F_y", kForce, kDotted},
                                {fmt::format("body weight mg = {:.0f} N", weight), kGrey, kDashed}};
  for (const auto& it : phase_legend(d)) items.push_back(it);
  legend(p, items, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 4, 0.7, 0.0, 0.0);
}

void draw_3d(plstream& p, const Frame& f, const ReportData& d, const Series& s) {
  const auto holds = footholds(d);
  Range rx, ry, rz;
  rx.add(s.com[0]), ry.add(s.com[1]), rz.add(s.com[2]);
  rx.add(s.lfoot[0]), rx.add(s.rfoot[0]), ry.add(s.lfoot[1]), ry.add(s.rfoot[1]), rz.add(s.lfoot[2]),
      rz.add(s.rfoot[2]);
  for (const auto& h : holds) rx.add(h.x() + d.foot_length / 2), rx.add(h.x() - d.foot_length / 2);
  rx = rx.padded(0.02), ry = ry.padded(0.15), rz = rz.padded(0.04);
  rz.lo = std::min(rz.lo, -0.05);
  vp(p, f, 0.0, 1.0, 0.12, 1.0);
  p.wind(-1.0, 1.0, -0.75, 1.15);
  const double span_x = rx.hi - rx.lo, span_y = ry.hi - ry.lo;
  p.w3d(1.9, 1.9 * std::max(0.25, span_y / span_x * 1.5), 0.9, rx.lo, rx.hi, ry.lo, ry.hi, rz.lo, rz.hi, 28.0, -60.0);
  p.col0(kBlack);
  p.width(1.0);
  p.box3("bnstu", "x (m)", 0.0, 0, "bnstu", "y (m)", 0.0, 0, "bcdmnstuv", "z (m)", 0.0, 0);
  // Stepping stones: each foothold's sole, with a block down to the lowest floor.
  const double floor = rz.lo;
  for (const auto& h : holds) {
    const double x0 = h.x() - d.foot_length / 2, x1 = h.x() + d.foot_length / 2, y0 = h.y() - d.foot_width / 2,
                 y1 = h.y() + d.foot_width / 2;
    const PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
    const PLFLT zs[5] = {h.z(), h.z(), h.z(), h.z(), h.z()};
    p.col0(kFeet);
    p.width(1.6);
    p.line3(5, xs, ys, zs);
    p.col0(kGrey);
    p.width(0.6);
    for (int c = 0; c < 4; ++c) {
      const PLFLT vx[2] = {xs[c], xs[c]}, vy[2] = {ys[c], ys[c]}, vz[2] = {h.z(), floor};
      p.line3(2, vx, vy, vz);
    }
  }
  auto line3 = [&](const std::array<std::vector<double>, 3>& v, int colour, int style, double width) {
    p.col0(colour);
    p.lsty(style);
    p.width(width);
    p.line3(static_cast<PLINT>(v[0].size()), v[0].data(), v[1].data(), v[2].data());
    p.lsty(kSolid);
  };
  line3(s.lfoot, kFeet, kSolid, 1.4);
  line3(s.rfoot, kFeet, kDashed, 1.4);
  line3(s.com, kCom, kSolid, 2.2);
  vp(p, f, 0.05, 0.95, 0.0, 0.1);
  p.wind(0, 1, 0, 1);
  legend(p, {{"CoM", kCom}, {"left foot (sole centre)", kFeet}, {"right foot", kFeet, kDashed}, {"footholds / stones", kGrey}},
         PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 4, 0.75, 0.0, 0.0);
}

// ---------------------------------------------------------------------------------------------------------
// Global system heatmaps (thesis Figs. 5.3–5.5)

struct Blocks {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> rows, cols;  // [first, end) of each sequence
  std::vector<std::string> names;
};

Blocks sequence_blocks(const GlobalSystem& sys) {
  Blocks b;
  // Sequences alternate walk, run, walk, …
  const auto& L = sys.layout;
  for (std::size_t w = 0; w < L.walks.size(); ++w) {
    const auto& W = L.walks[w];
    b.rows.push_back({W.first, W.first + W.size});
    b.cols.push_back({W.first_target, W.first_target + W.size / 2});
    b.names.push_back(fmt::format("walk {}", w + 1));
    if (w < L.runs.size()) {
      const auto& R = L.runs[w];
      b.rows.push_back({R.first, R.first + R.size()});
      b.cols.push_back({R.first_target, R.first_target + std::max<Eigen::Index>(0, R.stances - 2)});
      b.names.push_back(fmt::format("run {}", w + 1));
    }
  }
  return b;
}

void set_diverging_cmap1(plstream& p) {
  const PLFLT pos[5] = {0.0, 0.45, 0.5, 0.55, 1.0};
  const PLFLT r[5] = {0.02, 0.75, 1.0, 0.98, 0.55}, g[5] = {0.19, 0.85, 1.0, 0.80, 0.0}, bl[5] = {0.38, 0.95, 1.0, 0.72, 0.05};
  p.scmap1n(128);
  p.scmap1l(true, 5, pos, r, g, bl);
}

/// A matrix as a heatmap of sign and log10 magnitude; cells of one colour are merged along rows.
void draw_heatmap(plstream& p, const Frame& f, const Eigen::MatrixXd& m, const Blocks& blocks, bool square_cols,
                  const std::string& title, const std::string& xlab) {
  const double amax = m.cwiseAbs().maxCoeff();
  const double lo_cut = amax * 1e-12;
  double lmax = std::log10(std::max(amax, 1e-300)), lmin = lmax - 6.0;
  const Eigen::Index nr = m.rows(), nc = m.cols();
  vp(p, f, 0.10, 0.80, 0.08, 0.90);
  p.wind(0.0, static_cast<double>(nc), static_cast<double>(nr), 0.0);
  set_diverging_cmap1(p);
  auto level = [&](double v) -> int {
    if (std::abs(v) <= lo_cut) return -1;
    const double s = std::clamp((std::log10(std::abs(v)) - lmin) / (lmax - lmin), 0.0, 1.0);
    const int q = static_cast<int>(std::lround(s * 15.0));  // 16 levels per sign
    return v > 0 ? 16 + q : 15 - q;
  };
  auto colour_of = [](int lev) {  // 0 … 31 → cmap1 position
    return lev >= 16 ? 0.55 + 0.45 * (lev - 16) / 15.0 : 0.45 - 0.45 * (15 - lev) / 15.0;
  };
  for (Eigen::Index i = 0; i < nr; ++i) {
    Eigen::Index j = 0;
    while (j < nc) {
      const int lev = level(m(i, j));
      Eigen::Index k = j + 1;
      while (k < nc && level(m(i, k)) == lev) ++k;
      if (lev >= 0) {
        const PLFLT xs[4] = {double(j), double(k), double(k), double(j)}, ys[4] = {double(i), double(i), double(i + 1), double(i + 1)};
        p.col1(colour_of(lev));
        p.psty(0);
        p.fill(4, xs, ys);
      }
      j = k;
    }
  }
  // Sequence blocks.
  for (std::size_t b = 0; b < blocks.rows.size(); ++b) {
    const auto [r0, r1] = blocks.rows[b];
    const auto [c0, c1] = square_cols ? blocks.rows[b] : blocks.cols[b];
    if (r1 <= r0 || c1 <= c0) continue;
    outline(p, double(c0), double(c1), double(r0), double(r1), kBlack, 1.2);
    p.col0(kBlack);
    p.schr(0, 0.6);
    p.mtex("rv", 0.6, 1.0 - 0.5 * double(r0 + r1) / double(nr), 0.0, plot_text(blocks.names[b]).c_str());
    p.schr(0, 0.85);
  }
  axes(p, xlab, "row (waypoint)", title, "bcmst", "bcnstv");
  // Colour bar.
  vp(p, f, 0.86, 0.89, 0.08, 0.90);
  p.wind(0.0, 1.0, -1.0, 1.0);
  for (int lev = 0; lev < 32; ++lev) {
    const double y0 = -1.0 + lev / 16.0, y1 = y0 + 1.0 / 16.0;
    const PLFLT xs[4] = {0, 1, 1, 0}, ys[4] = {y0, y0, y1, y1};
    p.col1(colour_of(lev));
    p.fill(4, xs, ys);
  }
  p.col0(kBlack);
  p.box("bc", 0, 0, "bc", 0, 0);
  p.schr(0, 0.7);
  p.ptex(1.2, 0.97, 1, 0, 0, plot_text(fmt::format("+1e{:.0f}", lmax)).c_str());
  p.ptex(1.2, 0.03, 1, 0, 0, plot_text(fmt::format("+1e{:.0f}", lmin)).c_str());
  p.ptex(1.2, -0.03, 1, 0, 0, plot_text(fmt::format("−1e{:.0f}", lmin)).c_str());
  p.ptex(1.2, -0.97, 1, 0, 0, plot_text(fmt::format("−1e{:.0f}", lmax)).c_str());
  p.ptex(1.2, 0.0, 1, 0, 0, "");
  p.schr(0, 0.85);
  p.mtex("r", 6.5, 0.5, 0.5, "entry (sign, log₁₀ magnitude; white = 0)");
}

// ---------------------------------------------------------------------------------------------------------
// Verification figures

double logv(double v) { return std::log10(std::max(v, 1e-18)); }

void draw_ode(plstream& p, const Frame& f, const ReportData& d) {
  const auto& ode = d.verify_json->at("ode");
  const auto& phases = ode.at("phases");
  double bound = 1e-8;
  Range r;
  r.add(-16.0), r.add(-7.0);
  for (const auto& ph : phases) {
    r.add(logv(ph.value("com_m", 0.0))), r.add(logv(ph.value("dcm_m", 0.0)));
    bound = ph.value("bound_m", bound);
  }
  const double whole = ode.value("whole_plan_com_m", -1.0);
  if (whole > 0) r.add(logv(whole));
  r.add(logv(bound));
  r.lo = std::floor(r.lo) - 0.5, r.hi = std::ceil(r.hi) + 0.5;
  const double tmax = d.duration > 0 ? d.duration : static_cast<double>(phases.size());
  vp(p, f, 0.09, 0.98, 0.22, 0.93);
  p.wind(0.0, tmax, r.lo, r.hi);
  shade_phases(p, d, r.lo, r.hi);
  grid(p, "g", "g");
  p.col0(kFail);
  p.lsty(kDashed);
  p.join(0, logv(bound), tmax, logv(bound));
  if (whole > 0) {
    p.col0(kGrey);
    p.lsty(kDotted);
    p.join(0, logv(whole), tmax, logv(whole));
  }
  p.lsty(kSolid);
  std::vector<double> tc, ec, td, ed;
  for (const auto& ph : phases) {
    const auto i = ph.value("phase", 0ul);
    const double t0 = i < d.phases.size() ? d.phases[i].t0 : double(i), t1 = i < d.phases.size() ? d.phases[i].t1 : double(i + 1);
    tc.insert(tc.end(), {t0, t1}), ec.insert(ec.end(), 2, logv(ph.value("com_m", 0.0)));
    td.insert(td.end(), {t0, t1}), ed.insert(ed.end(), 2, logv(ph.value("dcm_m", 0.0)));
  }
  curve(p, td, ed, kDcm, kDashed, 1.8);
  curve(p, tc, ec, kCom, kSolid, 2.0);
  axes(p, d.duration > 0 ? "t (s)" : "phase", "max deviation, per phase (m)", "", "bcnst", "bcnstvl");
  vp(p, f, 0.09, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"CoM |x_CVODE − x|∞", kCom}, {"DCM |ξ_CVODE − ξ|∞", kDcm, kDashed},
                                {fmt::format("bound {:.0e} m", bound), kFail, kDashed}};
  if (whole > 0) items.push_back({fmt::format("whole plan, no restarts: {:.2e} m", whole), kGrey, kDotted});
  for (const auto& it : phase_legend(d)) items.push_back(it);
  legend(p, items, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 3, 0.68, 0.0, 0.0);
}

void draw_solvers(plstream& p, const Frame& f, const ReportData& d) {
  const auto& res = d.verify_json->at("solvers").at("results");
  const int n = static_cast<int>(res.size());
  Range r;
  r.add(-17.0), r.add(-9.0);
  for (const auto& x : res) r.add(logv(x.value("difference", 0.0))), r.add(logv(x.value("residual", 0.0))), r.add(logv(x.value("bound", 0.0)));
  r.lo = std::floor(r.lo), r.hi = std::ceil(r.hi) + 0.5;
  vp(p, f, 0.10, 0.98, 0.30, 0.93);
  p.wind(-0.5, n - 0.5, r.lo, r.hi);
  grid(p, "", "g");
  for (int i = 0; i < n; ++i) {
    const auto& x = res[static_cast<std::size_t>(i)];
    const double dv = logv(x.value("difference", 0.0)), rv = logv(x.value("residual", 0.0)), bv = logv(x.value("bound", 0.0));
    rect(p, i - 0.38, i - 0.02, r.lo, dv, kMethod0);
    rect(p, i + 0.02, i + 0.38, r.lo, rv, kMethod0 + 1);
    p.col0(kFail);
    p.lsty(kDashed);
    p.width(1.6);
    p.join(i - 0.45, bv, i + 0.45, bv);
    p.lsty(kSolid);
    p.col0(kBlack);
    p.schr(0, 0.7);
    p.mtex("b", 1.2, (i + 0.5) / n, 0.5, plot_text(x.value("method", std::string("?"))).c_str());
    p.schr(0, 0.85);
  }
  axes(p, "", "relative error (−)", "", "bc", "bcnvl");
  vp(p, f, 0.10, 0.98, 0.0, 0.14);
  p.wind(0, 1, 0, 1);
  legend(p,
         {{"difference from KLU ‖x − x_KLU‖∞/‖x_KLU‖∞", kMethod0, kSolid, LegendItem::box},
          {"residual ‖Kx − r‖∞/‖r‖∞", kMethod0 + 1, kSolid, LegendItem::box},
          {"bound (1e3·condest·ε; normal equations condest²)", kFail, kDashed}},
         PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 2, 0.7, 0.0, 0.0);
}

// ---------------------------------------------------------------------------------------------------------
// Scaling study

std::map<std::string, std::vector<std::pair<double, double>>> by_method(const std::vector<ScalingRow>& rows,
                                                                      double ScalingRow::*field) {
  std::map<std::string, std::vector<std::pair<double, double>>> m;
  for (const ScalingRow& r : rows)
    if (r.*field > 0 && r.waypoints > 0) m[r.method].push_back({r.waypoints, r.*field});
  for (auto& [k, v] : m) std::sort(v.begin(), v.end());
  return m;
}

std::optional<double> fit_exponent(const ReportData& d, const std::string& quantity,
                                   const std::vector<std::pair<double, double>>& pts) {
  if (d.scaling_json && d.scaling_json->contains("fits"))
    for (const auto& f : d.scaling_json->at("fits"))
      if (f.value("quantity", std::string()) == quantity && f.contains("exponent") && f["exponent"].is_number())
        return f["exponent"].get<double>();
  std::vector<double> x, y;
  for (auto [a, b] : pts) x.push_back(a), y.push_back(b);
  return fitted_exponent(x, y, 100.0);
}

void draw_scaling(plstream& p, const Frame& f, const ReportData& d) {
  const char* ylabels[2] = {"time per solve (s)", "memory (bytes)"};
  const char* suffix[2] = {".total_s", ".memory_bytes"};
  double ScalingRow::*fields[2] = {&ScalingRow::total_s, &ScalingRow::memory_bytes};
  for (int k = 0; k < 2; ++k) {
    const auto m = by_method(d.scaling, fields[k]);
    Range rx, ry;
    for (const auto& [name, pts] : m)
      for (auto [a, b] : pts) rx.add(std::log10(a)), ry.add(std::log10(b));
    rx = rx.padded(0.04, 0.5), ry = ry.padded(0.06, 0.5);
    vp(p, f, k == 0 ? 0.08 : 0.57, k == 0 ? 0.47 : 0.96, 0.30, 0.93);
    p.wind(rx.lo, rx.hi, ry.lo, ry.hi);
    grid(p);
    std::vector<LegendItem> items;
    int c = 0;
    for (const auto& [name, pts] : m) {
      std::vector<double> x, y;
      for (auto [a, b] : pts) x.push_back(std::log10(a)), y.push_back(std::log10(b));
      const int colour = kMethod0 + (c++ % 8);
      curve(p, x, y, colour, kSolid, 1.6);
      p.col0(colour);
      p.ssym(0, 0.8);
      p.poin(static_cast<PLINT>(x.size()), x.data(), y.data(), 9);
      const auto e = fit_exponent(d, name + suffix[k], pts);
      items.push_back({e ? fmt::format("{} (exponent {:.2f})", name, *e) : name, colour});
    }
    axes(p, "waypoints N_wp", ylabels[k], "", "bcnstl", "bcnstvl");
    vp(p, f, k == 0 ? 0.08 : 0.57, k == 0 ? 0.47 : 0.96, 0.0, 0.2);
    p.wind(0, 1, 0, 1);
    legend(p, items, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 2, 0.65, 0.0, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------------------
// Simulation (walkrun simulate; thesis Figs. 8.2/8.3)

constexpr int kAxisX = 20, kAxisY = 21, kAxisZ = 19;  // red, green, blue
constexpr int kLeftFoot = 19, kRightFoot = 20;
constexpr int kBar = 19;

/// One curve for drawing: NaN y values break the line.
struct Trace {
  std::vector<double> x, y;
};

/// At most ≈ n points of y(t): n/2 buckets, each drawn by its minimum and maximum in time order (impacts and
/// torque peaks survive the decimation), or by its first sample when the bucket is monotone (its extremes are
/// its ends) or flat to 1/2000 of the whole range, so smooth stretches cost one point per bucket; the last
/// sample is kept, and a bucket with a non-finite value ends with a break.
Trace envelope(const std::vector<double>& t, const std::vector<double>& y, std::size_t n, double scale = 1.0) {
  Trace c;
  const std::size_t m = t.size();
  if (m <= n || n < 4) {
    c.x = t;
    c.y.reserve(m);
    for (double v : y) c.y.push_back(v * scale);
    return c;
  }
  const std::size_t buckets = n / 2, k = (m + buckets - 1) / buckets;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (double v : y)
    if (std::isfinite(v)) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
  const double tol = ylo <= yhi ? (yhi - ylo) / 2000.0 : 0.0;
  for (std::size_t a = 0; a < m; a += k) {
    const std::size_t b = std::min(m, a + k);
    std::size_t lo = m, hi = m;
    bool broken = false;
    for (std::size_t i = a; i < b; ++i) {
      if (!std::isfinite(y[i])) {
        broken = true;
        continue;
      }
      if (lo == m || y[i] < y[lo]) lo = i;
      if (hi == m || y[i] > y[hi]) hi = i;
    }
    const bool ends = (lo == a || lo + 1 == b) && (hi == a || hi + 1 == b);
    if (lo != m && (ends || y[hi] - y[lo] <= tol)) {
      std::size_t first = a;
      while (!std::isfinite(y[first])) ++first;
      c.x.push_back(t[first]), c.y.push_back(y[first] * scale);
    } else if (lo != m) {
      for (std::size_t i : {std::min(lo, hi), std::max(lo, hi)}) {
        c.x.push_back(t[i]), c.y.push_back(y[i] * scale);
        if (lo == hi) break;
      }
    }
    if (broken) c.x.push_back(t[a]), c.y.push_back(nan);
  }
  if (std::isfinite(y[m - 1]) && (c.x.empty() || c.x.back() != t[m - 1])) c.x.push_back(t[m - 1]), c.y.push_back(y[m - 1] * scale);
  return c;
}

void trace(plstream& p, const Trace& c, int colour, int style = kSolid, double width = 1.6) {
  p.col0(colour);
  p.lsty(style);
  p.width(width);
  const std::size_t n = c.x.size();
  std::size_t a = 0;
  while (a < n) {
    while (a < n && !std::isfinite(c.y[a])) ++a;
    std::size_t b = a;
    while (b < n && std::isfinite(c.y[b])) ++b;
    if (b - a >= 2) p.line(static_cast<PLINT>(b - a), c.x.data() + a, c.y.data() + a);
    a = b;
  }
  p.lsty(kSolid);
}

void add(Range& r, const Trace& c) { r.add(c.y); }

/// Widens r by c's values, but by at most one span of r on either side (a desired VRP far off in a running
/// stance must not flatten the DCM and CoM curves; PLplot clips what lies outside).
void add_bounded(Range& r, const Trace& c) {
  if (!(r.lo <= r.hi)) return add(r, c);
  const double span = std::max(r.hi - r.lo, 1e-3), lo = r.lo - span, hi = r.hi + span;
  for (double v : c.y)
    if (std::isfinite(v)) r.add(std::clamp(v, lo, hi));
}

struct SimCurves {
  double t0 = 0.0, t1 = 1.0;
  std::array<Trace, 3> ref_dcm, sim_dcm, ref_com, sim_com, des_vrp, err_dcm, err_com, err_vrp, lf, rf;
  Trace fz_sum;
  struct Group {
    std::string name;
    std::vector<std::string> joints;
    std::vector<Trace> tau;
  };
  std::vector<Group> torque_groups;
  bool legs_named = true;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// 0 left, 1 right, 2 neither, from the joint's name.
int side_of(const std::string& name) {
  const std::string n = lower(name);
  auto has = [&](const char* w) { return n.find(w) != std::string::npos; };
  if (n.rfind("left", 0) == 0 || n.rfind("l_", 0) == 0 || n.rfind("l-", 0) == 0 || has("_left") || has("left_")) return 0;
  if (n.rfind("right", 0) == 0 || n.rfind("r_", 0) == 0 || n.rfind("r-", 0) == 0 || has("_right") || has("right_")) return 1;
  return 2;
}

bool is_leg_joint(const std::string& name) {
  const std::string n = lower(name);
  for (const char* w : {"hip", "knee", "ankle", "leg", "thigh", "shin", "shank", "foot", "toe"})
    if (n.find(w) != std::string::npos) return true;
  return false;
}

std::vector<Trace> vector_difference(const std::vector<double>& t, const std::array<std::vector<double>, 3>& a,
                                     const std::array<std::vector<double>, 3>& b, std::size_t n) {
  std::vector<Trace> out;
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<double> e(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) e[i] = a[k][i] - b[k][i];
    out.push_back(envelope(t, e, n, 1000.0));
  }
  return out;
}

SimCurves sim_curves(const SimRun& s, std::size_t n) {
  SimCurves c;
  c.t0 = std::min(0.0, s.t.front());
  c.t1 = s.t.back() > c.t0 ? s.t.back() : c.t0 + 1.0;
  for (std::size_t a = 0; a < 3; ++a) {
    c.ref_dcm[a] = envelope(s.t, s.ref_dcm[a], n);
    c.sim_dcm[a] = envelope(s.t, s.sim_dcm[a], n);
    c.ref_com[a] = envelope(s.t, s.ref_com[a], n);
    c.sim_com[a] = envelope(s.t, s.sim_com[a], n);
    c.des_vrp[a] = envelope(s.t, s.des_vrp[a], n);
    c.lf[a] = envelope(s.t, s.lforce[a], n);
    c.rf[a] = envelope(s.t, s.rforce[a], n);
  }
  const auto ed = vector_difference(s.t, s.sim_dcm, s.ref_dcm, n), ec = vector_difference(s.t, s.sim_com, s.ref_com, n),
             ev = vector_difference(s.t, s.des_vrp, s.ref_vrp, n);
  for (std::size_t a = 0; a < 3; ++a) c.err_dcm[a] = ed[a], c.err_com[a] = ec[a], c.err_vrp[a] = ev[a];
  std::vector<double> sum(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) sum[i] = s.lforce[2][i] + s.rforce[2][i];
  c.fz_sum = envelope(s.t, sum, n);
  // The legs' joints, grouped by side.
  std::vector<std::size_t> chosen;
  for (std::size_t j = 0; j < s.joints.size(); ++j)
    if (is_leg_joint(s.joints[j])) chosen.push_back(j);
  if (chosen.empty()) {
    c.legs_named = false;
    for (std::size_t j = 0; j < s.joints.size(); ++j) chosen.push_back(j);
  }
  const char* names[3] = {"left leg", "right leg", c.legs_named ? "legs, other" : "joints"};
  if (!c.legs_named) names[0] = "left", names[1] = "right";
  for (int side = 0; side < 3; ++side) {
    SimCurves::Group g{names[side], {}, {}};
    for (std::size_t j : chosen)
      if (side_of(s.joints[j]) == side) g.joints.push_back(s.joints[j]), g.tau.push_back(envelope(s.t, s.tau[j], n));
    if (!g.joints.empty()) c.torque_groups.push_back(std::move(g));
  }
  return c;
}

/// The fall as a red line in a time panel.
void fall_line(plstream& p, const SimRun& s, const Range& r) {
  if (!s.fell || !s.fell_at) return;
  p.col0(kFail);
  p.lsty(kDashed);
  p.width(1.6);
  p.join(*s.fell_at, r.lo, *s.fell_at, r.hi);
  p.lsty(kSolid);
}

void sim_legend_extras(const ReportData& d, const SimRun& s, std::vector<LegendItem>& items) {
  if (s.fell) items.push_back({s.fell_at ? fmt::format("fell at {:.3f} s", *s.fell_at) : "fell", kFail, kDashed});
  for (const auto& it : phase_legend(d)) items.push_back(it);
}

void time_window(plstream& p, const ReportData& d, const SimRun& s, const SimCurves& c, const Range& r) {
  p.wind(c.t0, c.t1, r.lo, r.hi);
  shade_phases(p, d, r.lo, r.hi);
  grid(p);
  fall_line(p, s, r);
}

/// Reference and simulated DCM or CoM per axis with the desired VRP (Figs. 8.2/8.3).
void draw_sim_tracking(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c, bool dcm) {
  const auto& ref = dcm ? c.ref_dcm : c.ref_com;
  const auto& sim = dcm ? c.sim_dcm : c.sim_com;
  const int colour = dcm ? kDcm : kCom;
  const double top = 0.95, bottom = 0.22, gap = 0.05, h = (top - bottom - 2 * gap) / 3;
  for (std::size_t a = 0; a < 3; ++a) {
    Range r;
    add(r, ref[a]), add(r, sim[a]);
    add_bounded(r, c.des_vrp[a]);
    r = r.padded(0.05);
    const double y1 = top - static_cast<double>(a) * (h + gap);
    vp(p, f, 0.08, 0.98, y1 - h, y1);
    time_window(p, d, s, c, r);
    trace(p, ref[a], kGrey, kSolid, 3.0);  // solid: PLplot draws dashes as one SVG path per dash
    trace(p, c.des_vrp[a], kVrp, kSolid, 1.0);
    trace(p, sim[a], colour, kSolid, 1.4);
    const char* name = a == 0 ? "x (m)" : a == 1 ? "y (m)" : "z (m)";
    axes(p, a == 2 ? "t (s)" : "", name);
  }
  vp(p, f, 0.08, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  const std::string q = dcm ? "DCM ξ" : "CoM x";
  std::vector<LegendItem> items{{"simulated " + q, colour}, {"reference " + q + " (plan)", kGrey},
                                {"desired VRP (controller)", kVrp}};
  sim_legend_extras(d, s, items);
  legend(p, items, kTopLeft, 4, 0.7, 0.0, 0.0);
}

void draw_sim_errors(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c) {
  const std::array<const std::array<Trace, 3>*, 3> qs{&c.err_dcm, &c.err_com, &c.err_vrp};
  const char* labels[3] = {"DCM ξ − ξ_ref (mm)", "CoM x − x_ref (mm)", "VRP v_des − v_ref (mm)"};
  const int colours[3] = {kAxisX, kAxisY, kAxisZ};
  const double top = 0.95, bottom = 0.22, gap = 0.05, h = (top - bottom - 2 * gap) / 3;
  for (std::size_t q = 0; q < 3; ++q) {
    Range r;
    r.add(0.0);
    for (const Trace& e : *qs[q]) add(r, e);
    r = r.padded(0.05, 0.5);
    const double y1 = top - static_cast<double>(q) * (h + gap);
    vp(p, f, 0.08, 0.98, y1 - h, y1);
    time_window(p, d, s, c, r);
    for (std::size_t a = 0; a < 3; ++a) trace(p, (*qs[q])[a], colours[a], kSolid, 1.2);
    axes(p, q == 2 ? "t (s)" : "", labels[q]);
  }
  vp(p, f, 0.08, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"x", kAxisX}, {"y", kAxisY}, {"z", kAxisZ}};
  sim_legend_extras(d, s, items);
  legend(p, items, kTopLeft, 5, 0.7, 0.0, 0.0);
}

void draw_sim_forces(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c) {
  const double weight = d.mass * d.gravity;
  Range rz, rh;
  rz.add(0.0), add(rz, c.lf[2]), add(rz, c.rf[2]), add(rz, c.fz_sum);
  if (weight > 0) rz.add(weight);
  for (std::size_t a = 0; a < 2; ++a) add(rh, c.lf[a]), add(rh, c.rf[a]);
  rh.add(0.0);
  rz = rz.padded(0.05, 1.0), rh = rh.padded(0.08, 1.0);
  vp(p, f, 0.09, 0.98, 0.56, 0.95);
  time_window(p, d, s, c, rz);
  if (weight > 0) {
    p.col0(kGrey);
    p.lsty(kDashed);
    p.width(1.0);
    p.join(c.t0, weight, c.t1, weight);
    p.lsty(kSolid);
  }
  trace(p, c.fz_sum, kForce, kSolid, 0.8);
  trace(p, c.lf[2], kLeftFoot, kSolid, 1.6);
  trace(p, c.rf[2], kRightFoot, kSolid, 1.6);
  axes(p, "", "vertical F_z (N)", "contact forces of the feet (simulation)");
  vp(p, f, 0.09, 0.98, 0.22, 0.50);
  time_window(p, d, s, c, rh);
  trace(p, c.lf[0], kLeftFoot, kSolid, 1.2);
  trace(p, c.lf[1], kLeftLight, kSolid, 1.2);
  trace(p, c.rf[0], kRightFoot, kSolid, 1.2);
  trace(p, c.rf[1], kRightLight, kSolid, 1.2);
  axes(p, "t (s)", "horizontal F_x, F_y (N)");
  vp(p, f, 0.09, 0.98, 0.0, 0.12);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"left foot F_z, F_x", kLeftFoot},  {"left F_y", kLeftLight},
                                {"right foot F_z, F_x", kRightFoot}, {"right F_y", kRightLight},
                                {"F_z left + right", kForce}};
  if (weight > 0) items.push_back({fmt::format("plan m g = {:.0f} N", weight), kGrey, kDashed});
  sim_legend_extras(d, s, items);
  legend(p, items, kTopLeft, 4, 0.7, 0.0, 0.0);
}

void draw_sim_torques(plstream& p, const Frame& f, const ReportData& d, const SimRun& s, const SimCurves& c) {
  const std::size_t n = c.torque_groups.size();
  const double top = 0.95, bottom = 0.16, gap = 0.05;
  const double h = (top - bottom - gap * static_cast<double>(n - 1)) / static_cast<double>(n);
  for (std::size_t g = 0; g < n; ++g) {
    const auto& grp = c.torque_groups[g];
    Range r;
    r.add(0.0);
    for (const Trace& t : grp.tau) add(r, t);
    r = r.padded(0.05, 1.0);
    const double y1 = top - static_cast<double>(g) * (h + gap);
    vp(p, f, 0.08, 0.80, y1 - h, y1);
    time_window(p, d, s, c, r);
    std::vector<LegendItem> items;
    for (std::size_t j = 0; j < grp.tau.size(); ++j) {
      const int colour = kMethod0 + static_cast<int>(j % 8);
      const int style = (j / 8) % 2 == 0 ? kSolid : kDashed;
      trace(p, grp.tau[j], colour, style, 1.2);
      items.push_back({grp.joints[j], colour, style});
    }
    axes(p, g + 1 == n ? "t (s)" : "", "τ (N m), " + grp.name);
    legend(p, items, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 1, 0.6, 0.01, 0.0);
  }
  vp(p, f, 0.08, 0.80, 0.0, 0.07);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items;
  sim_legend_extras(d, s, items);
  legend(p, items, kTopLeft, 6, 0.7, 0.0, 0.0);
}

}  // namespace

std::vector<std::string> torque_joints(const SimRun& s) {
  std::vector<std::string> out;
  for (const auto& j : s.joints)
    if (s.peak_torque.count(j)) out.push_back(j);
  for (const auto& [j, v] : s.peak_torque)
    if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  return out;
}

namespace {

void draw_peak_torques(plstream& p, const Frame& f, const SimRun& s) {
  const auto joints = torque_joints(s);
  const double n = static_cast<double>(joints.size());
  Range r;
  r.add(0.0);
  for (const auto& j : joints) {
    r.add(std::abs(s.peak_torque.at(j)));
    if (s.torque_limit.count(j)) r.add(std::abs(s.torque_limit.at(j)));
  }
  r.lo = 0.0, r.hi = r.hi > 0 ? r.hi * 1.08 : 1.0;
  vp(p, f, 0.08, 0.98, 0.36, 0.93);
  p.wind(-0.5, n - 0.5, r.lo, r.hi);
  grid(p, "", "g");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const double x = static_cast<double>(i), peak = std::abs(s.peak_torque.at(joints[i]));
    const auto lim = s.torque_limit.find(joints[i]);
    const bool over = lim != s.torque_limit.end() && peak > std::abs(lim->second);
    if (lim != s.torque_limit.end()) rect(p, x - 0.42, x + 0.42, 0.0, std::abs(lim->second), kLight);
    rect(p, x - 0.28, x + 0.28, 0.0, peak, over ? kFail : kBar);
    if (lim != s.torque_limit.end()) {
      p.col0(kBlack);
      p.width(2.0);
      p.join(x - 0.42, std::abs(lim->second), x + 0.42, std::abs(lim->second));
    }
    p.col0(kBlack);
    p.schr(0, 0.55);
    p.mtex("bv", 0.6, (x + 0.5) / n, 1.0, plot_text(joints[i]).c_str());
    p.schr(0, 0.85);
  }
  axes(p, "", "peak |τ| (N m)", "", "bc", "bcnstv");
  vp(p, f, 0.08, 0.98, 0.0, 0.08);
  p.wind(0, 1, 0, 1);
  std::vector<LegendItem> items{{"peak |τ| (sim.json)", kBar, kSolid, LegendItem::box}};
  if (!s.torque_limit.empty()) {
    items.push_back({"above its limit", kFail, kSolid, LegendItem::box});
    items.push_back({"torque limit", kBlack});
  }
  legend(p, items, kTopLeft, 3, 0.7, 0.0, 0.0);
}

}  // namespace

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

std::vector<Figure> make_figures(const ReportData& d, const ReportOptions& o) {
  std::vector<Figure> figs;
  if (d.has_plan()) {
    auto full = std::make_shared<Series>(d.series);
    auto dec = std::make_shared<Series>(d.series.decimated(o.max_points));
    const ReportData* dp = &d;
    figs.push_back({"top-view", "Plan", "Top view: CoM, DCM, VRP/eCMP and footsteps (cf. Figs. 6.1/6.2)",
                    "The CoM and DCM in the ground plane with the VRP (= eCMP in the top view) during contact and every "
                    "foothold's sole outline.",
                    0.42, [dp, dec](plstream& p, const Frame& f) { draw_top_view(p, f, *dp, *dec); }});
    figs.push_back({"side-views", "Plan", "Side views x–z and y–z with the leg-force lines of action (cf. Figs. 6.3/6.4)",
                    "The leg force's line of action through the CoM down to the floor: every 10 ms in running stances, "
                    "every 80 ms in walking supports (there it ends at the eCMP); in running stances the lines meet at "
                    "the focus points.",
                    0.5, [dp, full, dec](plstream& p, const Frame& f) { draw_side_views(p, f, *dp, *full, *dec); }});
    figs.push_back({"time-horizontal", "Plan", "Horizontal CoM, DCM and VRP over time (cf. Fig. 6.5)",
                    "x and y of the CoM, DCM and VRP; the background shades each phase by kind.", 0.62,
                    [dp, dec](plstream& p, const Frame& f) { draw_time_axes(p, f, *dp, *dec, {0, 1}); }});
    figs.push_back({"time-vertical", "Plan", "Vertical CoM, DCM and VRP over time (cf. Fig. 6.6)",
                    "z of the CoM, DCM and VRP; flights (VRP undefined) are left out of the VRP curve.", 0.45,
                    [dp, dec](plstream& p, const Frame& f) { draw_time_axes(p, f, *dp, *dec, {2}); }});
    figs.push_back({"leg-forces", "Plan", "Leg forces (cf. Fig. 6.7)",
                    fmt::format("F = m/b² (x − r_ecmp) (3.4) for m = {:.4g} kg; zero in flight.", d.mass), 0.6,
                    [dp, dec](plstream& p, const Frame& f) { draw_forces(p, f, *dp, *dec); }});
    figs.push_back({"view-3d", "Plan", "3D view of the CoM and the feet over the footholds (cf. Fig. 6.8)",
                    "CoM and both sole-centre tracks with each foothold drawn as a stone down to the lowest floor.", 0.55,
                    [dp, dec](plstream& p, const Frame& f) { draw_3d(p, f, *dp, *dec); }});
  }
  if (d.stages) {
    const GlobalSystem& sys = d.stages->system;
    const Eigen::Index n = sys.G.rows();
    if (n > 0 && n <= o.max_heatmap_size) {
      auto G = std::make_shared<Eigen::MatrixXd>(Eigen::MatrixXd(sys.G));
      auto T = std::make_shared<Eigen::MatrixXd>(Eigen::MatrixXd(sys.T));
      const Eigen::MatrixXd IG = Eigen::MatrixXd::Identity(n, n) - *G;
      auto inv = std::make_shared<Eigen::MatrixXd>(IG.partialPivLu().inverse());
      auto U = std::make_shared<Eigen::MatrixXd>(*inv * *T);
      auto blocks = std::make_shared<Blocks>(sequence_blocks(sys));
      const std::string dims = fmt::format("N_wp = {}, N_t = {}", n, sys.T.cols());
      figs.push_back({"heatmap-G", "Global system", "Global constraint mapping matrix G (cf. Fig. 5.3)",
                      "Σ_wp = G Σ_wp + T X_target (5.46), walkrun's local form; sequence blocks outlined. " + dims, 0.8,
                      [G, blocks](plstream& p, const Frame& f) { draw_heatmap(p, f, *G, *blocks, true, "G", "column (waypoint)"); }});
      figs.push_back({"heatmap-T", "Global system", "Global target mapping matrix T (cf. Fig. 5.3)",
                      "Columns: the walks' VRP targets and the middle stances' focus points. " + dims, 0.8,
                      [T, blocks](plstream& p, const Frame& f) { draw_heatmap(p, f, *T, *blocks, false, "T", "column (target)"); }});
      figs.push_back({"heatmap-inverse", "Global system", "(I − G)⁻¹ (cf. Fig. 5.4)",
                      "The explicit inverse of (5.47): couplings across sequences are what the global solve resolves.", 0.8,
                      [inv, blocks](plstream& p, const Frame& f) { draw_heatmap(p, f, *inv, *blocks, true, "(I − G)⁻¹", "column (waypoint)"); }});
      figs.push_back({"heatmap-U", "Global system", "U = (I − G)⁻¹ T (cf. Fig. 5.5)",
                      "Σ_wp = U X_target (5.47): how every target moves every waypoint.", 0.8,
                      [U, blocks](plstream& p, const Frame& f) { draw_heatmap(p, f, *U, *blocks, false, "U", "column (target)"); }});
    }
  }
  if (d.verify_json) {
    const ReportData* dp = &d;
    if (d.verify_json->contains("ode") && d.verify_json->at("ode").contains("phases"))
      figs.push_back({"ode-error", "Verification", "CVODE against the closed forms, per phase",
                      "Largest deviation of the CVODE integration (restarted at every phase start) from the plan's closed "
                      "forms in each phase, log axis; the dotted line is the whole plan integrated without restarts.",
                      0.5, [dp](plstream& p, const Frame& f) { draw_ode(p, f, *dp); }});
    if (d.verify_json->contains("solvers") && d.verify_json->at("solvers").contains("results"))
      figs.push_back({"solvers", "Verification", "Sparse and dense solve routes of the global system",
                      "Each route's distance from the production KLU solution and its residual, against its bound.", 0.5,
                      [dp](plstream& p, const Frame& f) { draw_solvers(p, f, *dp); }});
  }
  if (d.sim && d.sim->size() >= 2) {  // the time series (a fall while settling leaves none)
    const ReportData* dp = &d;
    const SimRun* sp = &*d.sim;
    auto c = std::make_shared<const SimCurves>(sim_curves(*d.sim, o.max_points));
    const std::string when = d.phases.empty() ? "" : " The background shades the plan's phases by kind.";
    figs.push_back({"sim-dcm", "Simulation", "Reference and simulated DCM with the desired VRP (cf. Fig. 8.2)",
                    "x, y and z of the planned DCM ξ_ref and of the simulated robot's DCM ξ, with the VRP the DCM "
                    "controller asked for (sim.csv, decimated for drawing, minima and maxima kept)." + when,
                    0.62, [dp, sp, c](plstream& p, const Frame& f) { draw_sim_tracking(p, f, *dp, *sp, *c, true); }});
    figs.push_back({"sim-com", "Simulation", "Reference and simulated CoM with the desired VRP (cf. Fig. 8.3)",
                    "x, y and z of the planned CoM and of the simulated robot's CoM, with the desired VRP." + when, 0.62,
                    [dp, sp, c](plstream& p, const Frame& f) { draw_sim_tracking(p, f, *dp, *sp, *c, false); }});
    figs.push_back({"sim-errors", "Simulation", "Tracking errors over time",
                    "Simulated minus reference DCM and CoM, and the desired minus the reference VRP, per axis (mm); "
                    "their RMS and maxima are in the tracking table.", 0.62,
                    [dp, sp, c](plstream& p, const Frame& f) { draw_sim_errors(p, f, *dp, *sp, *c); }});
    figs.push_back({"sim-contact-forces", "Simulation", "Contact forces of both feet",
                    "Vertical and horizontal contact force on each sole from the simulation, and their vertical sum.",
                    0.6, [dp, sp, c](plstream& p, const Frame& f) { draw_sim_forces(p, f, *dp, *sp, *c); }});
    if (!c->torque_groups.empty()) {
      const double aspect = 0.3 + 0.22 * static_cast<double>(c->torque_groups.size());
      figs.push_back({"sim-leg-torques", "Simulation", c->legs_named ? "Leg joint torques" : "Joint torques",
                      c->legs_named ? "Torques of the joints named like leg joints (hip, knee, ankle, …) from sim.csv's "
                                      "tau_ columns, by side."
                                    : "No joint in sim.csv is named like a leg joint (hip, knee, ankle, …): all joints.",
                      aspect, [dp, sp, c](plstream& p, const Frame& f) { draw_sim_torques(p, f, *dp, *sp, *c); }});
    }
  }
  if (d.sim) {
    const SimRun* sp = &*d.sim;
    if (!d.sim->peak_torque.empty())
      figs.push_back({"sim-peak-torques", "Simulation", "Peak joint torque against its limit",
                      "Peak |τ| per joint from sim.json" +
                          std::string(d.sim->torque_limit.empty() ? " (no torque_limit recorded)." : ", against the joint's torque limit (grey bar, black line)."),
                      0.5, [sp](plstream& p, const Frame& f) { draw_peak_torques(p, f, *sp); }});
  }
  if (!d.scaling.empty()) {
    const ReportData* dp = &d;
    figs.push_back({"scaling", "Scaling", "Solve time and memory against the size of the global system",
                    "walkrun scale: medians per method on log–log axes, exponents fitted over N_wp ≥ 100.", 0.5,
                    [dp](plstream& p, const Frame& f) { draw_scaling(p, f, *dp); }});
  }
  return figs;
}

std::string render_svg(const Figure& fig, double width_pt, const std::string& scratch) {
  {
    plstream p;
    p.sdev("svgcairo");
    p.sfnam(scratch.c_str());
    p.spage(0, 0, static_cast<PLINT>(width_pt), static_cast<PLINT>(width_pt * fig.aspect), 0, 0);
    setup_stream(p);
    p.init();
    p.schr(0, 0.85);
    p.adv(0);
    fig.draw(p, Frame{});
  }
  std::ifstream in(scratch, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  in.close();
  std::remove(scratch.c_str());
  return s.str();
}

}  // namespace walkrun::report
