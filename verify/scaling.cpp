// The sparse-solve scaling study (issue 7): run_scaling_study() — the planner's stages and the six methods measured
// at each size, the residuals and differences of the solutions, the fits, the machine's load.
// The scenario generator and method list are scaling_generator.cpp, the repeat policy and the timed methods
// scaling_timing.cpp (scaling_internal.h), the exponent fit scaling_fit.cpp, CSV/JSON scaling_output.cpp and the
// banded LU scaling_banded.cpp.
#include "walkrun/verify/scaling.h"

#include "walkrun/core/check.h"

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "scaling_internal.h"
#include "walkrun/core/global_system.h"
#include "walkrun/core/planner.h"
#include "walkrun/core/timeline.h"
#include "walkrun/core/vertical_plan.h"

namespace walkrun {

using namespace scaling_internal;  // the clock, repeats and timed methods (scaling_internal.h)

namespace {

/// ‖(I − G)Σ − T X‖_F / ‖T X‖_F and ‖K x − rhs‖_F / ‖rhs‖_F.
std::pair<double, double> residuals(const GlobalSystem& sys, const BorderedSystem& k, const Xy& x) {
  const GlobalLayout& L = sys.layout;
  const Eigen::Index n = L.waypoints;
  Xy targets = sys.targets;
  for (std::size_t q = 0; q < 2; ++q) targets.row(L.free_targets[q]) = x.row(n + static_cast<Eigen::Index>(q));
  const Xy sigma = x.topRows(n);
  const Xy tx = sys.T * targets;
  const Xy r = sigma - sys.G * sigma - tx;
  const Xy rb = k.matrix * x - k.rhs;
  return {r.norm() / tx.norm(), rb.norm() / k.rhs.norm()};
}

}  // namespace

// --- the study -------------------------------------------------------------------------------------------------

ScalingStudy run_scaling_study(const ScalingOptions& options) {
  const ScalingOptions& o = options;
  if (o.sequences.empty()) throw std::invalid_argument("run_scaling_study: expected at least one size");
  if (o.methods.empty()) throw std::invalid_argument("run_scaling_study: expected at least one method");
  for (int s : o.sequences)
    if (s < 1) throw std::invalid_argument("run_scaling_study: expected sizes ≥ 1 sequence, got " + std::to_string(s));
  if (o.min_repeats < 1 || o.max_repeats < o.min_repeats || !(o.min_seconds >= 0.0) || !(o.max_seconds > 0.0) ||
      !(o.dense_memory_limit > 0.0) || !(o.dense_time_limit > 0.0))
    throw std::invalid_argument("run_scaling_study: expected 1 ≤ min_repeats ≤ max_repeats, min_seconds ≥ 0 and "
                                "positive max_seconds and dense limits");
  const Clock::time_point start = Clock::now();
  ScalingStudy study;
  study.options = o;
  study.hardware_threads = std::thread::hardware_concurrency();
  if (getloadavg(study.load_before.data(), 3) != 3) study.load_before.fill(-1.0);
  study.first_touch_gb_per_s = first_touch_rate();
  std::set<int> sizes(o.sequences.begin(), o.sequences.end());
  std::set<ScalingMethod> methods(o.methods.begin(), o.methods.end());
  // Per dense method: the largest size measured (unknowns, targets, seconds of one run) for the prediction.
  std::map<ScalingMethod, std::array<double, 3>> dense_measured;
  auto progress = [&](const std::string& m) {
    if (o.progress) o.progress(m);
  };
  for (int sequences : sizes) {
    ScalingSize size;
    size.sequences = sequences;
    const Scenario scenario = scaling_scenario(sequences);
    const PlanConstants c = plan_constants(scenario);  // validates
    progress("scale: " + std::to_string(sequences) + " sequences: planner stages");
    // The planner's stages as plan_stages() runs them, each timed, in two groups with their own repeats; the last
    // repeat's values are kept. Each repeat releases the previous one's values first, so that it reuses their
    // memory (as a replanning process would) instead of faulting in fresh pages (first_touch_gb_per_s).
    Timeline timeline;
    VerticalPlan vertical;
    auto [pre, pre_repeats] = repeat<3>(o, [&] {
      timeline = Timeline{};
      vertical = VerticalPlan{};
      Clock::time_point t0 = Clock::now();
      Timeline tl = build_timeline(scenario);
      const double t_timeline = seconds_since(t0);
      t0 = Clock::now();
      VerticalPlan vp = plan_vertical(tl, c);
      const double t_vertical = seconds_since(t0);
      t0 = Clock::now();
      const std::vector<PlanPhase> phases = schedule_phases(tl, vp);  // as plan_stages(): one O(phases) pass
      const double t_flights = seconds_since(t0);
      WALKRUN_CHECK(phases.size() == tl.phases.size(), "one timed phase per timeline phase");
      timeline = std::move(tl);
      vertical = std::move(vp);
      return std::array<double, 3>{t_timeline, t_vertical, t_flights};
    });
    GlobalSystem sys;
    BorderedSystem k;
    GlobalSolution planner_solution;
    auto [post, post_repeats] = repeat<3>(o, [&] {
      sys = GlobalSystem{};
      k = BorderedSystem{};
      planner_solution = GlobalSolution{};
      Clock::time_point t0 = Clock::now();
      GlobalSystem s = assemble_global_system(timeline, vertical, c);
      const double t_assemble = seconds_since(t0);
      t0 = Clock::now();
      BorderedSystem b = bordered_system(s);
      const double t_bordered = seconds_since(t0);
      t0 = Clock::now();
      planner_solution = solve_global_system(s);
      const double t_solve = seconds_since(t0);
      sys = std::move(s);
      k = std::move(b);
      return std::array<double, 3>{t_assemble, t_bordered, t_solve};
    });
    vertical = VerticalPlan{};
    size.timeline_seconds = pre[0];
    size.vertical_seconds = pre[1];
    size.flights_seconds = pre[2];
    size.assemble_seconds = post[0];
    size.bordered_seconds = post[1];
    size.solve_global_system_seconds = post[2];
    size.stage_repeats = std::min(pre_repeats, post_repeats);
    const GlobalLayout& L = sys.layout;
    size.walks = static_cast<int>(timeline.walks.size());
    size.runs = static_cast<int>(timeline.runs.size());
    for (const Sequence& q : scenario.sequences) size.footsteps += static_cast<Eigen::Index>(q.footsteps.size());
    size.phases = static_cast<Eigen::Index>(timeline.phases.size());
    size.waypoints = L.waypoints;
    size.targets = L.targets;
    size.unknowns = k.matrix.rows();
    size.nonzeros = k.matrix.nonZeros();
    const BandedOrdering ordering = banded_ordering(k.matrix, L.waypoints);
    size.lower_bandwidth = ordering.lower;
    size.upper_bandwidth = ordering.upper;
    const double nwp = static_cast<double>(L.waypoints), nt = static_cast<double>(L.targets);

    std::vector<Outcome> outcomes;
    for (ScalingMethod m : all_scaling_methods()) {
      if (methods.count(m) == 0) continue;
      Outcome out;
      out.result.method = m;
      if (is_dense(m)) {
        const double bytes = dense_bytes(m, nwp, nt);
        double predicted = dense_flops(m, nwp, nt) / 1e9;
        std::string basis = "at 1 GFLOP/s";
        if (auto it = dense_measured.find(m); it != dense_measured.end()) {
          predicted = it->second[2] * dense_flops(m, nwp, nt) / dense_flops(m, it->second[0], it->second[1]);
          basis = "cubic extrapolation from " + std::to_string(static_cast<long long>(it->second[0])) + " waypoints";
        }
        char buf[256];
        if (bytes > o.dense_memory_limit) {
          std::snprintf(buf, sizeof buf, "dense matrices need %s > the %s limit", format_bytes(bytes).c_str(),
                        format_bytes(o.dense_memory_limit).c_str());
          out.result.skipped = true;
        } else if (predicted > o.dense_time_limit) {
          std::snprintf(buf, sizeof buf, "predicted %.3g s per run (%s) > the %.3g s limit", predicted, basis.c_str(),
                        o.dense_time_limit);
          out.result.skipped = true;
        }
        if (out.result.skipped) {
          out.result.skip_reason = buf;
          out.result.memory_bytes = bytes;
          out.result.memory_source = "dense_storage";
          progress("scale: " + std::to_string(sequences) + " sequences: " + to_string(m) + " skipped: " + buf);
          outcomes.push_back(std::move(out));
          continue;
        }
      }
      progress("scale: " + std::to_string(sequences) + " sequences (" + std::to_string(L.waypoints) +
               " waypoints): " + to_string(m));
      switch (m) {
        case ScalingMethod::dense_explicit: out = run_dense_explicit(o, sys); break;
        case ScalingMethod::dense_lu: out = run_dense_lu(o, k.matrix, k.rhs); break;
        case ScalingMethod::sparse_lu: out = run_sparse_lu(o, k.matrix, k.rhs); break;
        case ScalingMethod::klu: out = run_suitesparse(o, SparseSolver::klu, k.matrix, k.rhs); break;
        case ScalingMethod::umfpack: out = run_suitesparse(o, SparseSolver::umfpack, k.matrix, k.rhs); break;
        case ScalingMethod::banded: out = run_banded(o, k.matrix, k.rhs, L.waypoints); break;
      }
      out.result.method = m;
      if (is_dense(m)) dense_measured[m] = {nwp, nt, out.result.total_seconds};
      out.result.us_per_waypoint = 1e6 * out.result.total_seconds / nwp;
      out.result.fill_in = static_cast<double>(out.result.factor_nonzeros) / static_cast<double>(size.nonzeros);
      std::tie(out.result.residual, out.result.bordered_residual) = residuals(sys, k, out.x);
      outcomes.push_back(std::move(out));
    }
    // Differences against KLU's solution (the planner's), or the first method measured.
    const Xy* reference = nullptr;
    for (const Outcome& out : outcomes)
      if (!out.result.skipped && (reference == nullptr || out.result.method == ScalingMethod::klu)) reference = &out.x;
    for (Outcome& out : outcomes) {
      if (!out.result.skipped && reference != nullptr)
        out.result.max_difference = (out.x - *reference).cwiseAbs().maxCoeff() / reference->cwiseAbs().maxCoeff();
      size.methods.push_back(std::move(out.result));
    }
    study.sizes.push_back(std::move(size));
  }

  // Fits of time (and memory) against waypoints.
  std::vector<double> wp;
  for (const ScalingSize& s : study.sizes) wp.push_back(static_cast<double>(s.waypoints));
  const double min_x = static_cast<double>(o.fit_min_waypoints);
  auto fit = [&](const std::string& quantity, const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<double> fx;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] >= min_x && y[i] > 0.0) fx.push_back(x[i]);
    const std::optional<double> e = fitted_exponent(x, y, min_x);
    if (!e) return;
    study.fits.push_back(ScalingFit{quantity, *e, static_cast<int>(fx.size()),
                                    static_cast<Eigen::Index>(*std::min_element(fx.begin(), fx.end())),
                                    static_cast<Eigen::Index>(*std::max_element(fx.begin(), fx.end()))});
  };
  auto stage = [&](const std::string& name, auto get) {
    std::vector<double> y;
    for (const ScalingSize& s : study.sizes) y.push_back(get(s));
    fit(name, wp, y);
  };
  stage("timeline_s", [](const ScalingSize& s) { return s.timeline_seconds; });
  stage("vertical_s", [](const ScalingSize& s) { return s.vertical_seconds; });
  stage("flights_s", [](const ScalingSize& s) { return s.flights_seconds; });
  stage("assembly_s", [](const ScalingSize& s) { return s.assembly_seconds(); });
  stage("solve_global_system_s", [](const ScalingSize& s) { return s.solve_global_system_seconds; });
  for (ScalingMethod m : all_scaling_methods()) {
    if (methods.count(m) == 0) continue;
    std::vector<double> x, total, factor, memory;
    for (const ScalingSize& s : study.sizes)
      for (const MethodResult& r : s.methods)
        if (r.method == m && !r.skipped) {
          x.push_back(static_cast<double>(s.waypoints));
          total.push_back(r.total_seconds);
          factor.push_back(r.factor_seconds);
          memory.push_back(r.memory_bytes);
        }
    const std::string name = to_string(m);
    fit(name + ".total_s", x, total);
    fit(name + ".factor_s", x, factor);
    fit(name + ".memory_bytes", x, memory);
  }
  if (getloadavg(study.load_after.data(), 3) != 3) study.load_after.fill(-1.0);
  study.wall_seconds = seconds_since(start);
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) study.peak_rss_bytes = static_cast<std::size_t>(usage.ru_maxrss) * 1024;
  return study;
}

}  // namespace walkrun
