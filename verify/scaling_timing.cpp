// The timing of the sparse-solve scaling study (issue 7): the repeat policy's clocks and medians, the dense
// methods' cost model, and one timed run (setup, factor, solve, memory) of each of the six methods of
// ScalingMethod. Declarations in scaling_internal.h.
#include "scaling_internal.h"

#include <sys/mman.h>
#include <time.h>

#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace walkrun::scaling_internal {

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

namespace {

/// The medians of repeat<3>(): setup, factor, solve, their total and the CPU time (s).
void set_timing(MethodResult& r, const std::array<double, 5>& med, int count) {
  r.setup_seconds = med[0];
  r.factor_seconds = med[1];
  r.solve_seconds = med[2];
  r.total_seconds = med[3];
  r.cpu_seconds = med[4];
  r.repeats = count;
}

}  // namespace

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

}  // namespace walkrun::scaling_internal
