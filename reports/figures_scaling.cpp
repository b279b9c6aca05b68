// The report's scaling figure (walkrun scale): solve time and memory per method against the waypoints, log–log,
// with the fitted exponents.
#include "figures_draw.h"
#include "figures_plplot.h"

#include <fmt/core.h>

#include <map>
#include <optional>

#include "walkrun/verify/scaling.h"

namespace walkrun::report::figures_internal {

// ---------------------------------------------------------------------------------------------------------
// Scaling study

namespace {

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

}  // namespace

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

}  // namespace walkrun::report::figures_internal
