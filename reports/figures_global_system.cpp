// The report's global-system figures (thesis Figs. 5.3–5.5): G, T, (I − G)⁻¹ and U as heatmaps of sign and
// log10 magnitude with the sequence blocks outlined.
#include "figures_draw.h"
#include "figures_plplot.h"

#include <fmt/core.h>

#include <Eigen/Dense>

namespace walkrun::report::figures_internal {

// ---------------------------------------------------------------------------------------------------------
// Global system heatmaps (thesis Figs. 5.3–5.5)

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

namespace {

void set_diverging_cmap1(plstream& p) {
  const PLFLT pos[5] = {0.0, 0.45, 0.5, 0.55, 1.0};
  const PLFLT r[5] = {0.02, 0.75, 1.0, 0.98, 0.55}, g[5] = {0.19, 0.85, 1.0, 0.80, 0.0}, bl[5] = {0.38, 0.95, 1.0, 0.72, 0.05};
  p.scmap1n(128);
  p.scmap1l(true, 5, pos, r, g, bl);
}

}  // namespace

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

}  // namespace walkrun::report::figures_internal
