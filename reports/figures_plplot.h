#pragma once
// Internal to walkrun::reports: the PLplot helpers every figure of figures_*.cpp draws with — walkrun's colour
// map 0 and line styles, viewports, ranges, axes, grids, curves, boxes, legends and the plan's phase shading
// (figures_plplot.cpp).
#include <plstream.h>

#include <Eigen/Core>
#include <span>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "figures.h"

namespace walkrun::report::figures_internal {

// Colour map 0: one colour per quantity, the same in every figure.
enum Colour : int {
  kWhite = 0, kBlack = 1, kCom = 2, kDcm = 3, kVrp = 4, kEcmp = 5, kFeet = 6, kForce = 7, kGrey = 8, kLight = 9,
  kStand = 10, kDouble = 11, kSingle = 12, kStance = 13, kFlight = 14, kFail = 15, kMethod0 = 16, kLeftLight = 24,
  kRightLight = 25, kColours = 26
};

constexpr int kSolid = 1, kDashed = 3, kDotted = 2;  // PLplot's default line styles (lsty)

void vp(plstream& p, const Frame& f, double a, double b, double c, double d);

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
          const char* xopt = "bcnst", const char* yopt = "bcnstv");

void grid(plstream& p, const char* xopt = "g", const char* yopt = "g");

void curve(plstream& p, const std::vector<double>& x, const std::vector<double>& y, int colour, int style = kSolid,
           double width = 1.6);

/// Draws the runs of samples where keep[i] holds.
void curve_where(plstream& p, const std::vector<double>& x, const std::vector<double>& y, const std::vector<bool>& keep,
                 int colour, int style = kSolid, double width = 1.6);

void rect(plstream& p, double x0, double x1, double y0, double y1, int colour);

void outline(plstream& p, double x0, double x1, double y0, double y1, int colour, double width = 1.0);
/// A filled / outlined polygon (world coordinates of the current window).
void fill_polygon(plstream& p, std::span<const Eigen::Vector2d> corners, int colour);
void outline_polygon(plstream& p, std::span<const Eigen::Vector2d> corners, int colour, double width = 1.0);

struct LegendItem {
  std::string text;
  int colour = kBlack;
  int style = kSolid;
  enum Kind { line, box, symbol } kind = line;
};

void legend(plstream& p, const std::vector<LegendItem>& items, PLINT position, int columns = 1, double scale = 0.8,
            double x = 0.01, double y = 0.01);

constexpr PLINT kTopRight = PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT;
constexpr PLINT kTopLeft = PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT;
constexpr PLINT kOutsideRight = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT | PL_POSITION_TOP;
constexpr PLINT kBelow = PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM;

/// Shades the plan's phases by kind over [ylo, yhi] (in the current window).
void shade_phases(plstream& p, const ReportData& d, double ylo, double yhi);
/// … the given phases (a simulated run's, phases_as_run()).
void shade_phases(plstream& p, const std::vector<PhaseInfo>& phases, double ylo, double yhi);

std::vector<LegendItem> phase_legend(const ReportData& d);

}  // namespace walkrun::report::figures_internal
