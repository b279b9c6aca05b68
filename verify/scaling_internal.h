#pragma once
// Private to verify/scaling*.cpp: the timing machinery of the sparse-solve scaling study (issue 7) — the clock,
// the repeat policy with its medians, the dense methods' cost model, and the timed run of each of the six
// methods (scaling_timing.cpp) — that the study itself (scaling.cpp) drives.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "walkrun/core/global_system.h"
#include "walkrun/core/sparse_solve.h"
#include "walkrun/verify/scaling.h"

namespace walkrun::scaling_internal {

using Clock = std::chrono::steady_clock;
using Xy = Eigen::Matrix<double, Eigen::Dynamic, 2>;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v);

double thread_cpu_seconds();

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
double dense_flops(ScalingMethod m, double n, double t);
double dense_bytes(ScalingMethod m, double n, double t);

std::string format_bytes(double b);

/// The unknowns x = [Σ; X_F] (m × 2) of one method and its measurement.
struct Outcome {
  MethodResult result;
  Xy x;
};

Outcome run_dense_explicit(const ScalingOptions& o, const GlobalSystem& sys);
Outcome run_dense_lu(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs);
Outcome run_sparse_lu(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs);
Outcome run_suitesparse(const ScalingOptions& o, SparseSolver solver, const Eigen::SparseMatrix<double>& k,
                        const Xy& rhs);
Outcome run_banded(const ScalingOptions& o, const Eigen::SparseMatrix<double>& k, const Xy& rhs, Eigen::Index natural);

/// GB/s of first writes to a fresh 16 MB anonymous mapping (one byte per page faults it in).
double first_touch_rate();

}  // namespace walkrun::scaling_internal
