// The report's simulation figures (walkrun simulate; thesis Figs. 8.2/8.3): reference and simulated DCM and CoM
// with the desired VRP, tracking errors, contact forces, joint torques and peak torques against their limits,
// from sim.csv decimated to envelopes that keep the extremes.
#include "figures_draw.h"
#include "figures_plplot.h"

#include <fmt/core.h>

#include <cctype>

namespace walkrun::report {

namespace figures_internal {

namespace {

// ---------------------------------------------------------------------------------------------------------
// Simulation (walkrun simulate; thesis Figs. 8.2/8.3)

constexpr int kAxisX = 20, kAxisY = 21, kAxisZ = 19;  // red, green, blue
constexpr int kLeftFoot = 19, kRightFoot = 20;
constexpr int kBar = 19;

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

}  // namespace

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

namespace {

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
  if (!s.pushes.empty()) items.push_back({"push", kForce, kSolid, LegendItem::box});
  for (const auto& it : phase_legend(d)) items.push_back(it);
}

void time_window(plstream& p, const SimRun& s, const SimCurves& c, const Range& r) {
  p.wind(c.t0, c.t1, r.lo, r.hi);
  shade_phases(p, c.phases, r.lo, r.hi);  // a retimed run's phases where it kept them
  // Each push as an orange band over its interval (at least 0.02 s wide, to be seen on a 10 s axis).
  for (const SimRun::PushMark& m : s.pushes) {
    const double w = std::max(m.duration, 0.02);
    PLFLT xs[4] = {m.t, m.t + w, m.t + w, m.t}, ys[4] = {r.lo, r.lo, r.hi, r.hi};
    p.col0(kForce);
    p.fill(4, xs, ys);
  }
  grid(p);
  fall_line(p, s, r);
}

}  // namespace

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
    time_window(p, s, c, r);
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
    time_window(p, s, c, r);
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
  time_window(p, s, c, rz);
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
  time_window(p, s, c, rh);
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
    time_window(p, s, c, r);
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

}  // namespace figures_internal

std::vector<std::string> torque_joints(const SimRun& s) {
  std::vector<std::string> out;
  for (const auto& j : s.joints)
    if (s.peak_torque.count(j)) out.push_back(j);
  for (const auto& [j, v] : s.peak_torque)
    if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  return out;
}

namespace figures_internal {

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

}  // namespace figures_internal

}  // namespace walkrun::report
