// The sparse-solve scaling study (issue 7): scenarios, the six methods, repeats and medians, fits, CSV/JSON.
#include "walkrun/verify/scaling.h"

#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <thread>

#include "walkrun/core/global_system.h"
#include "walkrun/core/planner.h"
#include "walkrun/core/sparse_solve.h"
#include "walkrun/core/timeline.h"
#include "walkrun/core/vertical_plan.h"

namespace walkrun {

// --- scenarios -------------------------------------------------------------------------------------------------

Scenario scaling_scenario(int sequences) {
  if (sequences < 1)
    throw std::invalid_argument("scaling_scenario: expected at least one sequence, got " + std::to_string(sequences));
  // scenarios/thesis.yaml's parameters, set explicitly (not the struct defaults) so that the study stays the thesis'.
  Scenario s;
  s.robot = RobotParams{79.2, 9.81, 0.22, 0.10};
  s.walking.vrp_height = 0.85;
  s.walking.double_support = 0.12;
  s.walking.single_support = 0.60;
  s.walking.ecmp = EcmpPlacement::foot_center;
  s.walking.transfer = 0.40;
  s.swing.height = 0.08;
  s.start_left = {0.0, 0.1, 0.0};
  s.start_right = {0.0, -0.1, 0.0};
  const int runs = sequences / 2;
  if (runs > 0) s.running = RunningParams{0.12, 0.90, 0.86, 0.01, 0.0};
  Foot foot = Foot::right;
  double x = 0.0;
  auto step = [&](Sequence& seq, double dx) {
    x += dx;
    seq.footsteps.push_back(Footstep{foot, Eigen::Vector3d(x, foot == Foot::left ? 0.1 : -0.1, 0.0)});
    foot = foot == Foot::left ? Foot::right : Foot::left;
  };
  for (int q = 0; q < 2 * runs + 1; ++q) {
    Sequence seq;
    if (q % 2 == 1) {
      seq.gait = Gait::run;
      for (int k = 0; k < 3; ++k) step(seq, 0.40);
    } else {
      seq.gait = Gait::walk;
      step(seq, q == 0 ? 0.25 : 0.40);  // the run-to-walk stance lands 0.4 m after the last running footstep
      step(seq, 0.25);
      step(seq, q == 2 * runs ? 0.0 : 0.25);  // the final walk closes beside its second footstep
    }
    s.sequences.push_back(std::move(seq));
  }
  return s;
}

// --- methods ---------------------------------------------------------------------------------------------------

const char* to_string(ScalingMethod m) {
  switch (m) {
    case ScalingMethod::dense_explicit: return "dense_explicit";
    case ScalingMethod::dense_lu: return "dense_lu";
    case ScalingMethod::sparse_lu: return "sparse_lu";
    case ScalingMethod::klu: return "klu";
    case ScalingMethod::umfpack: return "umfpack";
    case ScalingMethod::banded: return "banded";
  }
  return "?";
}

std::vector<ScalingMethod> all_scaling_methods() {
  return {ScalingMethod::dense_explicit, ScalingMethod::dense_lu, ScalingMethod::sparse_lu,
          ScalingMethod::klu,            ScalingMethod::umfpack,  ScalingMethod::banded};
}

std::optional<ScalingMethod> parse_scaling_method(const std::string& name) {
  for (ScalingMethod m : all_scaling_methods())
    if (name == to_string(m)) return m;
  return std::nullopt;
}

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = s.find(',', from);
    parts.push_back(s.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) return parts;
    from = comma + 1;
  }
}

}  // namespace

std::vector<int> parse_sequence_list(const std::string& text) {
  const std::invalid_argument bad("expected a comma-separated list of distinct integers in [1, " +
                                  std::to_string(kMaxScalingSequences) + "] (got '" + text + "')");
  std::vector<int> out;
  std::set<int> seen;
  for (const std::string& token : split_commas(text)) {
    if (token.empty() || token.size() > 6 || token.find_first_not_of("0123456789") != std::string::npos) throw bad;
    const int v = std::stoi(token);
    if (v < 1 || v > kMaxScalingSequences || !seen.insert(v).second) throw bad;
    out.push_back(v);
  }
  return out;
}

std::vector<ScalingMethod> parse_method_list(const std::string& text) {
  std::string names;
  for (ScalingMethod m : all_scaling_methods()) names += std::string(names.empty() ? "" : ", ") + to_string(m);
  const std::invalid_argument bad("expected a comma-separated list of distinct methods from " + names + " (got '" +
                                  text + "')");
  std::vector<ScalingMethod> out;
  std::set<ScalingMethod> seen;
  for (const std::string& token : split_commas(text)) {
    const std::optional<ScalingMethod> m = parse_scaling_method(token);
    if (!m || !seen.insert(*m).second) throw bad;
    out.push_back(*m);
  }
  return out;
}

bool is_dense(ScalingMethod m) { return m == ScalingMethod::dense_explicit || m == ScalingMethod::dense_lu; }

namespace {

using Clock = std::chrono::steady_clock;
using Xy = Eigen::Matrix<double, Eigen::Dynamic, 2>;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Runs `once` (which returns its phase times) until the repeat policy of the options is met: the medians of each
/// phase, of the per-repeat totals and of the per-repeat thread CPU times, and the number of repeats.
template <std::size_t Phases, class F>
std::pair<std::array<double, Phases + 2>, int> repeat(const ScalingOptions& o, F&& once) {
  std::array<std::vector<double>, Phases + 2> samples;
  double spent = 0.0;
  int count = 0;
  while (count < o.max_repeats) {
    const double cpu0 = thread_cpu_seconds();
    const std::array<double, Phases> t = once();
    samples[Phases + 1].push_back(thread_cpu_seconds() - cpu0);
    double total = 0.0;
    for (std::size_t p = 0; p < Phases; ++p) {
      samples[p].push_back(t[p]);
      total += t[p];
    }
    samples[Phases].push_back(total);
    spent += total;
    ++count;
    if (spent >= o.max_seconds) break;
    if (count >= o.min_repeats && spent >= o.min_seconds) break;
  }
  std::array<double, Phases + 2> med{};
  for (std::size_t p = 0; p < Phases + 2; ++p) med[p] = median(samples[p]);
  return {med, count};
}

/// Flops of one run of a dense method (the LU and the triangular solves), for the time prediction.
double dense_flops(ScalingMethod m, double n, double t) {
  if (m == ScalingMethod::dense_lu) return 2.0 / 3.0 * (n + 2) * (n + 2) * (n + 2);
  return 2.0 / 3.0 * n * n * n + 2.0 * n * n * t + 2.0 / 3.0 * t * t * t + 2.0 * n * t * t;
}
double dense_bytes(ScalingMethod m, double n, double t) {
  if (m == ScalingMethod::dense_lu) return 8.0 * (n + 2) * (n + 2);
  return 8.0 * (n * n + 2.0 * n * t + t * t);  // I − G, T dense, U = (I − G)⁻¹T, K_tcm
}

std::string format_bytes(double b) {
  char buf[64];
  if (b >= 1e9)
    std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else
    std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  return buf;
}

/// The medians of repeat<3>(): setup, factor, solve, their total and the CPU time (s).
void set_timing(MethodResult& r, const std::array<double, 5>& med, int count) {
  r.setup_seconds = med[0];
  r.factor_seconds = med[1];
  r.solve_seconds = med[2];
  r.total_seconds = med[3];
  r.cpu_seconds = med[4];
  r.repeats = count;
}

/// The unknowns x = [Σ; X_F] (m × 2) of one method and its measurement.
struct Outcome {
  MethodResult result;
  Xy x;
};

Outcome run_dense_explicit(const ScalingOptions& o, const GlobalSystem& sys) {
  const GlobalLayout& L = sys.layout;
  const Eigen::Index n = L.waypoints, nt = L.targets;
  Outcome out;
  auto [med, count] = repeat<3>(o, [&] {
    Clock::time_point t0 = Clock::now();
    Eigen::MatrixXd a = -Eigen::MatrixXd(sys.G);
    a.diagonal().array() += 1.0;
    const Eigen::MatrixXd t = Eigen::MatrixXd(sys.T);
    const double setup = seconds_since(t0);
    t0 = Clock::now();
    Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>> lu(a);  // in place
    const Eigen::MatrixXd u = lu.solve(t);                   // U = (I − G)⁻¹T (5.47)
    const double factor = seconds_since(t0);
    t0 = Clock::now();
    // (5.50)–(5.53): X_target = K_tcm⁻¹ K_wpc; the rows of the free targets become the rest conditions.
    Eigen::MatrixXd ktcm = Eigen::MatrixXd::Identity(nt, nt);
    Eigen::MatrixXd wpc = sys.targets;
    for (std::size_t q = 0; q < 2; ++q) {
      ktcm.row(L.free_targets[q]) = u.row(L.rest_waypoints[q]);
      wpc.row(L.free_targets[q]) = sys.targets.row(L.rest_targets[q]);
    }
    const Eigen::MatrixXd x = ktcm.partialPivLu().solve(wpc);
    out.x.resize(n + 2, 2);
    out.x.topRows(n) = u * x;  // (5.47)
    for (std::size_t q = 0; q < 2; ++q) out.x.row(n + static_cast<Eigen::Index>(q)) = x.row(L.free_targets[q]);
    const double solve = seconds_since(t0);
    return std::array<double, 3>{setup, factor, solve};
  });
  MethodResult& r = out.result;
  set_timing(r, med, count);
  r.factor_nonzeros = n * n + n * nt;
  r.memory_bytes = dense_bytes(ScalingMethod::dense_explicit, static_cast<double>(n), static_cast<double>(nt));
  r.memory_source = "dense_storage";
  return out;
}

Outcome run_dense_lu(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs) {
  Outcome out;
  const Eigen::Index m = k.rows();
  auto [med, count] = repeat<3>(o, [&] {
    Clock::time_point t0 = Clock::now();
    Eigen::MatrixXd a = Eigen::MatrixXd(k);
    const double setup = seconds_since(t0);
    t0 = Clock::now();
    Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>> lu(a);
    const double factor = seconds_since(t0);
    t0 = Clock::now();
    out.x = lu.solve(rhs);
    const double solve = seconds_since(t0);
    return std::array<double, 3>{setup, factor, solve};
  });
  MethodResult& r = out.result;
  set_timing(r, med, count);
  r.factor_nonzeros = m * m;
  r.memory_bytes = 8.0 * static_cast<double>(m) * static_cast<double>(m);
  r.memory_source = "dense_storage";
  return out;
}

Outcome run_sparse_lu(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs) {
  Outcome out;
  Eigen::Index nnz = 0;
  auto [med, count] = repeat<3>(o, [&] {
    Clock::time_point t0 = Clock::now();
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.analyzePattern(k);
    const double setup = seconds_since(t0);
    t0 = Clock::now();
    lu.factorize(k);
    if (lu.info() != Eigen::Success) throw std::runtime_error("Eigen SparseLU: " + lu.lastErrorMessage());
    const double factor = seconds_since(t0);
    t0 = Clock::now();
    out.x = lu.solve(rhs);
    const double solve = seconds_since(t0);
    nnz = lu.nnzL() + lu.nnzU();
    return std::array<double, 3>{setup, factor, solve};
  });
  MethodResult& r = out.result;
  set_timing(r, med, count);
  r.factor_nonzeros = nnz;
  r.memory_bytes = 12.0 * static_cast<double>(nnz);
  r.memory_source = "factor_storage";
  return out;
}

Outcome run_suitesparse(const ScalingOptions& o, SparseSolver solver, const Eigen::SparseMatrix<double>& k,
                        const Xy& rhs) {
  Outcome out;
  Eigen::Index nnz = 0;
  std::size_t peak = 0;
  const Eigen::MatrixXd b = rhs;
  auto [med, count] = repeat<3>(o, [&] {
    Clock::time_point t0 = Clock::now();
    SparseFactorization f(k, solver);
    f.analyze();
    const double setup = seconds_since(t0);
    t0 = Clock::now();
    f.factor();
    const double factor = seconds_since(t0);
    t0 = Clock::now();
    out.x = f.solve(b);
    const double solve = seconds_since(t0);
    nnz = f.factor_nonzeros();
    peak = f.peak_memory_bytes();
    return std::array<double, 3>{setup, factor, solve};
  });
  MethodResult& r = out.result;
  set_timing(r, med, count);
  r.factor_nonzeros = nnz;
  r.memory_bytes = static_cast<double>(peak);
  r.memory_source = "solver_peak";
  return out;
}

Outcome run_banded(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs, Eigen::Index natural) {
  Outcome out;
  Eigen::Index stored = 0;
  std::size_t bytes = 0;
  auto [med, count] = repeat<3>(o, [&] {
    Clock::time_point t0 = Clock::now();
    const BandedOrdering ord = banded_ordering(k, natural);
    BandedLu lu(permute_symmetric(k, ord.perm), ord.lower, ord.upper);
    const double setup = seconds_since(t0);
    t0 = Clock::now();
    lu.factor();
    const double factor = seconds_since(t0);
    t0 = Clock::now();
    const Eigen::Index m = k.rows();
    Eigen::MatrixXd b(m, 2);
    for (Eigen::Index p = 0; p < m; ++p) b.row(p) = rhs.row(ord.perm[static_cast<std::size_t>(p)]);
    const Eigen::MatrixXd y = lu.solve(b);
    out.x.resize(m, 2);
    for (Eigen::Index p = 0; p < m; ++p) out.x.row(ord.perm[static_cast<std::size_t>(p)]) = y.row(p);
    const double solve = seconds_since(t0);
    stored = lu.stored_entries();
    bytes = lu.bytes();
    return std::array<double, 3>{setup, factor, solve};
  });
  MethodResult& r = out.result;
  set_timing(r, med, count);
  r.factor_nonzeros = stored;
  r.memory_bytes = static_cast<double>(bytes);
  r.memory_source = "band_storage";
  return out;
}

/// GB/s of first writes to a fresh 16 MB anonymous mapping (one byte per page faults it in).
double first_touch_rate() {
  const std::size_t bytes = std::size_t{16} << 20;
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return 0.0;
  const Clock::time_point t0 = Clock::now();
  volatile char* c = static_cast<volatile char*>(p);
  for (std::size_t i = 0; i < bytes; i += 4096) c[i] = 1;
  const double s = seconds_since(t0);
  munmap(p, bytes);
  return s > 0.0 ? static_cast<double>(bytes) / s / 1e9 : 0.0;
}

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

std::optional<double> fitted_exponent(const std::vector<double>& x, const std::vector<double>& y, double min_x) {
  if (x.size() != y.size()) throw std::invalid_argument("fitted_exponent: x and y differ in length");
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= min_x && x[i] > 0.0 && y[i] > 0.0 && std::isfinite(y[i])) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  if (lx.size() < 2) return std::nullopt;
  const double n = static_cast<double>(lx.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    mx += lx[i] / n;
    my += ly[i] / n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sxy += (lx[i] - mx) * (ly[i] - my);
  }
  if (!(sxx > 0.0)) return std::nullopt;
  return sxy / sxx;
}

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
    validate(scenario);
    PlanConstants c;
    c.mass = scenario.robot.mass;
    c.gravity = scenario.robot.gravity;
    c.vrp_height = scenario.walking.vrp_height;
    c.b = std::sqrt(c.vrp_height / c.gravity);
    const RunningParams* running = scenario.running ? &*scenario.running : nullptr;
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
      VerticalPlan vp = plan_vertical(tl, c, running);
      const double t_vertical = seconds_since(t0);
      t0 = Clock::now();
      std::vector<std::vector<double>> flights;
      flights.reserve(vp.runs.size());
      for (const RunVertical& rv : vp.runs) flights.push_back(rv.flights);
      set_flight_durations(tl, flights);  // as plan_stages(): one O(phases) pass
      const double t_flights = seconds_since(t0);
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

// --- output ----------------------------------------------------------------------------------------------------

const char* scaling_csv_header() {
  return "sequences,walks,runs,footsteps,phases,waypoints,targets,unknowns,nonzeros,lower_bandwidth,upper_bandwidth,"
         "timeline_s,vertical_s,flights_s,assembly_s,solve_global_system_s,method,status,repeats,setup_s,factor_s,"
         "solve_s,total_s,cpu_s,us_per_waypoint,factor_nonzeros,fill_in,memory_bytes,memory_source,residual,"
         "bordered_residual,max_difference,skip_reason";
}

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace

void write_scaling_csv(const ScalingStudy& study, std::ostream& out) {
  out << scaling_csv_header() << '\n';
  for (const ScalingSize& s : study.sizes)
    for (const MethodResult& r : s.methods) {
      out << s.sequences << ',' << s.walks << ',' << s.runs << ',' << s.footsteps << ',' << s.phases << ','
          << s.waypoints << ',' << s.targets << ',' << s.unknowns << ',' << s.nonzeros << ',' << s.lower_bandwidth
          << ',' << s.upper_bandwidth << ',' << num(s.timeline_seconds) << ',' << num(s.vertical_seconds) << ','
          << num(s.flights_seconds) << ',' << num(s.assembly_seconds()) << ',' << num(s.solve_global_system_seconds)
          << ',' << to_string(r.method) << ',' << (r.skipped ? "skipped" : "ok") << ',';
      if (r.skipped) {
        out << ",,,,,,,,," << num(r.memory_bytes) << ',' << r.memory_source << ",,,," << csv_text(r.skip_reason);
      } else {
        out << r.repeats << ',' << num(r.setup_seconds) << ',' << num(r.factor_seconds) << ','
            << num(r.solve_seconds) << ',' << num(r.total_seconds) << ',' << num(r.cpu_seconds) << ','
            << num(r.us_per_waypoint) << ','
            << r.factor_nonzeros << ',' << num(r.fill_in) << ',' << num(r.memory_bytes) << ',' << r.memory_source
            << ',' << num(r.residual) << ',' << num(r.bordered_residual) << ',' << num(r.max_difference) << ',';
      }
      out << '\n';
    }
}

nlohmann::json scaling_json(const ScalingStudy& study) {
  const ScalingOptions& o = study.options;
  nlohmann::json j;
  j["options"] = {{"sequences", o.sequences},
                  {"methods", [&] {
                     std::vector<std::string> v;
                     for (ScalingMethod m : o.methods) v.emplace_back(to_string(m));
                     return v;
                   }()},
                  {"min_repeats", o.min_repeats},
                  {"max_repeats", o.max_repeats},
                  {"min_seconds", o.min_seconds},
                  {"max_seconds", o.max_seconds},
                  {"dense_memory_limit_bytes", o.dense_memory_limit},
                  {"dense_time_limit_s", o.dense_time_limit},
                  {"fit_min_waypoints", o.fit_min_waypoints}};
  nlohmann::json sizes = nlohmann::json::array();
  for (const ScalingSize& s : study.sizes) {
    nlohmann::json js = {{"sequences", s.sequences},
                         {"walks", s.walks},
                         {"runs", s.runs},
                         {"footsteps", s.footsteps},
                         {"phases", s.phases},
                         {"waypoints", s.waypoints},
                         {"targets", s.targets},
                         {"unknowns", s.unknowns},
                         {"nonzeros", s.nonzeros},
                         {"lower_bandwidth", s.lower_bandwidth},
                         {"upper_bandwidth", s.upper_bandwidth},
                         {"stages",
                          {{"repeats", s.stage_repeats},
                           {"timeline_s", s.timeline_seconds},
                           {"vertical_s", s.vertical_seconds},
                           {"flights_s", s.flights_seconds},
                           {"assemble_s", s.assemble_seconds},
                           {"bordered_s", s.bordered_seconds},
                           {"assembly_s", s.assembly_seconds()},
                           {"solve_global_system_s", s.solve_global_system_seconds}}}};
    nlohmann::json ms = nlohmann::json::array();
    for (const MethodResult& r : s.methods) {
      nlohmann::json jm = {{"method", to_string(r.method)}, {"status", r.skipped ? "skipped" : "ok"}};
      if (r.skipped) {
        jm["skip_reason"] = r.skip_reason;
        jm["required_bytes"] = r.memory_bytes;
      } else {
        jm.update({{"repeats", r.repeats},
                   {"setup_s", r.setup_seconds},
                   {"factor_s", r.factor_seconds},
                   {"solve_s", r.solve_seconds},
                   {"total_s", r.total_seconds},
                   {"cpu_s", r.cpu_seconds},
                   {"us_per_waypoint", r.us_per_waypoint},
                   {"factor_nonzeros", r.factor_nonzeros},
                   {"fill_in", r.fill_in},
                   {"memory_bytes", r.memory_bytes},
                   {"memory_source", r.memory_source},
                   {"residual", r.residual},
                   {"bordered_residual", r.bordered_residual},
                   {"max_difference", r.max_difference}});
      }
      ms.push_back(std::move(jm));
    }
    js["methods"] = std::move(ms);
    sizes.push_back(std::move(js));
  }
  j["sizes"] = std::move(sizes);
  nlohmann::json fits = nlohmann::json::array();
  for (const ScalingFit& f : study.fits)
    fits.push_back({{"quantity", f.quantity},
                    {"exponent", f.exponent},
                    {"points", f.points},
                    {"from_waypoints", f.from_waypoints},
                    {"to_waypoints", f.to_waypoints}});
  j["fits"] = std::move(fits);
  j["wall_s"] = study.wall_seconds;
  j["peak_rss_bytes"] = study.peak_rss_bytes;
  j["machine"] = {{"hardware_threads", study.hardware_threads},
                  {"load_average_before", study.load_before},
                  {"load_average_after", study.load_after},
                  {"first_touch_gb_per_s", study.first_touch_gb_per_s}};
  return j;
}

}  // namespace walkrun
