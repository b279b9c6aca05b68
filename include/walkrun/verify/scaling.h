#pragma once
/// @file
/// The sparse-solve scaling study (issue 7, `walkrun scale`): plans of growing length — walk, run, walk, … of
/// three footsteps each with the parameters of `scenarios/thesis.yaml` — and, for each size, the planner's
/// stages (timeline, vertical plan, assembly of (5.46) and of the bordered system) and the solve of the bordered
/// system [I − G, −T_F; R, 0] (thesis 5.2, docs/math.md) by six methods: the dense explicit (I − G)⁻¹T of (5.47)
/// with (5.53), Eigen's dense LU, Eigen's SparseLU, KLU (the planner's solver), UMFPACK, and a banded LU with
/// partial pivoting over the sequences' natural order (the block-banded structure of (5.46)). Times are
/// medians of repeats; memory, fill-in, residuals and the fitted exponents of time against waypoints are
/// recorded. docs/performance.md ("Scaling") has the results.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "walkrun/core/scenario.h"

namespace walkrun {

/// The scenario of `sequences` gait sequences (≥ 1): walk, run, walk, …, each of three footsteps, with the
/// robot, gait and step parameters of `scenarios/thesis.yaml` (walking steps 0.25 m, running steps 0.4 m, feet
/// at y = ±0.1 m, the final walk closing with its third footstep beside the second). A plan must start and end
/// with a walk, so an even count gets one more (closing) walk: `sequences = 2k` and `2k + 1` both give k runs
/// and k + 1 walks. sequences = 5 is thesis.yaml itself.
/// @throws std::invalid_argument if sequences < 1
[[nodiscard]] Scenario scaling_scenario(int sequences);

/// The methods of the study.
enum class ScalingMethod {
  dense_explicit,  ///< (5.47) as printed: dense LU of I − G, U = (I − G)⁻¹T explicitly, then (5.53) and Σ = U X
  dense_lu,        ///< Eigen PartialPivLU of the dense bordered matrix
  sparse_lu,       ///< Eigen SparseLU (COLAMD ordering, supernodal)
  klu,             ///< SuiteSparse KLU with one refinement step (the planner's solver, SparseFactorization)
  umfpack,         ///< SuiteSparse UMFPACK (its own refinement)
  banded           ///< BandedLu: banded LU with partial pivoting in the natural (sequence) order
};
[[nodiscard]] const char* to_string(ScalingMethod m);
/// Parses a method name as to_string() prints it; nullopt if unknown.
[[nodiscard]] std::optional<ScalingMethod> parse_scaling_method(const std::string& name);
/// Every method, in the order above.
[[nodiscard]] std::vector<ScalingMethod> all_scaling_methods();
/// The largest size `walkrun scale` accepts (≈ 1.3·10⁶ waypoints).
constexpr int kMaxScalingSequences = 100000;
/// Parses `walkrun scale --sequences`: a comma-separated list of distinct integers in [1, kMaxScalingSequences].
/// @throws std::invalid_argument "expected a comma-separated list … (got 'TEXT')"
[[nodiscard]] std::vector<int> parse_sequence_list(const std::string& text);
/// Parses `walkrun scale --methods`: a comma-separated list of distinct method names (to_string()).
/// @throws std::invalid_argument "expected a comma-separated list … (got 'TEXT')"
[[nodiscard]] std::vector<ScalingMethod> parse_method_list(const std::string& text);
/// Whether the method stores dense n×n matrices (and is subject to the dense limits of ScalingOptions).
[[nodiscard]] bool is_dense(ScalingMethod m);

/// A banded LU with partial pivoting (row interchanges, as LAPACK dgbtrf/dgbtrs, unblocked): O(n·kl·(kl + ku))
/// time and n·(2kl + ku + 1) storage for lower/upper bandwidths kl, ku. It is applied to the bordered system
/// after the symmetric permutation of banded_ordering().
class BandedLu {
 public:
  /// Copies the band of A, which must be square with A(i, j) = 0 for i − j > lower or j − i > upper.
  /// @throws std::invalid_argument if A is not square or has an entry outside the band
  BandedLu(const Eigen::SparseMatrix<double>& a, Eigen::Index lower, Eigen::Index upper);
  /// Gaussian elimination with partial pivoting within the band.
  /// @throws std::runtime_error on a zero pivot (A singular)
  void factor();
  /// X = A⁻¹B. @throws std::logic_error before factor(); std::invalid_argument for a wrong number of rows
  [[nodiscard]] Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  [[nodiscard]] Eigen::Index rows() const { return n_; }
  [[nodiscard]] Eigen::Index lower() const { return kl_; }
  [[nodiscard]] Eigen::Index upper() const { return ku_; }
  /// Stored entries of the factors: n·(2kl + ku + 1) (L's kl multipliers and U's kl + ku + 1 diagonals per column).
  [[nodiscard]] Eigen::Index stored_entries() const { return n_ * ldab_; }
  /// Bytes held: the band storage and the pivot indices.
  [[nodiscard]] std::size_t bytes() const;

 private:
  Eigen::Index n_ = 0, kl_ = 0, ku_ = 0, ldab_ = 0;
  std::vector<double> ab_;  ///< column-major band storage, A(i, j) at ab_[kl + ku + i − j + j·ldab]
  std::vector<Eigen::Index> pivots_;
  bool factored_ = false;
};

/// A symmetric permutation that makes a nearly banded matrix banded: the natural order, with each "extra"
/// index (row and column ≥ `natural`, the bordered system's two free targets and rest rows) moved next to the
/// middle of the natural indices it couples to. `perm[new] = old`.
struct BandedOrdering {
  std::vector<int> perm;
  Eigen::Index lower = 0, upper = 0;  ///< bandwidths of the permuted matrix
};
[[nodiscard]] BandedOrdering banded_ordering(const Eigen::SparseMatrix<double>& a, Eigen::Index natural);
/// P A Pᵀ for the ordering (row and column `new` = `perm[new]` of A).
[[nodiscard]] Eigen::SparseMatrix<double> permute_symmetric(const Eigen::SparseMatrix<double>& a,
                                                            const std::vector<int>& perm);

/// Options of the study.
struct ScalingOptions {
  std::vector<int> sequences{1, 10, 100, 1000, 10000};  ///< sizes (scaling_scenario), measured in ascending order
  std::vector<ScalingMethod> methods = all_scaling_methods();
  /// Repeats of each measurement: at least `min_repeats`, then more until `min_seconds` have been spent, at most
  /// `max_repeats`; a measurement that has spent `max_seconds` stops at once (after at least one run).
  int min_repeats = 3;
  int max_repeats = 21;
  double min_seconds = 0.25;
  double max_seconds = 5.0;
  /// Dense methods are skipped at sizes whose dense matrices exceed this many bytes …
  double dense_memory_limit = 4e9;
  /// … or whose one run is predicted (cubic extrapolation from the largest size measured, or 1 GFLOP/s before
  /// any) to take longer than this (s).
  double dense_time_limit = 20.0;
  /// Fits use the sizes with at least this many waypoints.
  Eigen::Index fit_min_waypoints = 100;
  /// Called with a one-line progress message before each measurement (the CLI prints it when stderr is a tty).
  std::function<void(const std::string&)> progress;
};

/// One method at one size.
struct MethodResult {
  ScalingMethod method = ScalingMethod::klu;
  bool skipped = false;
  std::string skip_reason;  ///< why it was skipped (memory or predicted time), empty otherwise
  int repeats = 0;
  /// Medians over the repeats (s): setup (dense: forming the dense matrices; sparse: conversion and symbolic
  /// analysis — ordering; banded: ordering, permutation and band copy), factorisation (dense_explicit: with
  /// U = (I − G)⁻¹T), solve (dense_explicit: (5.53) and Σ = U X; KLU: with the refinement step), and the median
  /// of the per-repeat totals.
  double setup_seconds = 0.0, factor_seconds = 0.0, solve_seconds = 0.0, total_seconds = 0.0;
  /// Median thread CPU time of a repeat (s): ≈ total_seconds on an idle machine (every method is single-threaded);
  /// a wall time well above it means the machine was busy.
  double cpu_seconds = 0.0;
  double us_per_waypoint = 0.0;  ///< total_seconds / waypoints, in µs
  /// Stored entries of the factors: L + U (KLU: with its off-diagonal blocks); dense_lu all m² entries of its LU,
  /// dense_explicit the n² of the LU of I − G and the n·N_t of U; banded the band n·(2kl + ku + 1).
  Eigen::Index factor_nonzeros = 0;
  double fill_in = 0.0;              ///< factor_nonzeros / non-zeros of the bordered matrix
  double memory_bytes = 0.0;         ///< see memory_source
  /// How memory_bytes is measured: "solver_peak" (KLU klu_common.mempeak, UMFPACK UMFPACK_PEAK_MEMORY —
  /// SparseFactorization::peak_memory_bytes), "factor_storage" (Eigen SparseLU reports no peak: 12 bytes per
  /// L + U entry, a lower bound), "dense_storage" (8 bytes per entry of the dense matrices held at once),
  /// "band_storage" (BandedLu::bytes()).
  std::string memory_source;
  /// ‖(I − G)Σ − T X‖_F / ‖T X‖_F over both axes, X the targets with the two free ones solved (issue 7).
  double residual = 0.0;
  double bordered_residual = 0.0;  ///< ‖K x − rhs‖_F / ‖rhs‖_F of the whole bordered system
  double max_difference = 0.0;     ///< max|x − x_ref| / max|x_ref|, x_ref = KLU's solution (or the first method's)
};

/// One size.
struct ScalingSize {
  int sequences = 0;  ///< as requested
  int walks = 0, runs = 0;
  Eigen::Index footsteps = 0, phases = 0;
  Eigen::Index waypoints = 0, targets = 0, unknowns = 0;  ///< N_wp, N_t, N_wp + 2
  Eigen::Index nonzeros = 0;                              ///< of the bordered matrix K
  Eigen::Index lower_bandwidth = 0, upper_bandwidth = 0;  ///< of K in the banded ordering
  /// Planner stages (s, medians): build_timeline, plan_vertical, set_flight_durations (all runs),
  /// assemble_global_system, bordered_system, and the planner's own solve_global_system (bordered_system +
  /// solve_sparse with rcond and condest).
  double timeline_seconds = 0.0, vertical_seconds = 0.0, flights_seconds = 0.0;
  double assemble_seconds = 0.0, bordered_seconds = 0.0, solve_global_system_seconds = 0.0;
  int stage_repeats = 0;  ///< repeats of the stages (the fewer of the two groups: timeline–flights, assembly–solve)
  [[nodiscard]] double assembly_seconds() const { return assemble_seconds + bordered_seconds; }
  std::vector<MethodResult> methods;
};

/// A fitted power law: the least-squares slope of log(quantity) against log(waypoints).
struct ScalingFit {
  std::string quantity;  ///< e.g. "klu.total_s", "klu.memory_bytes", "assembly_s"
  double exponent = 0.0;
  int points = 0;
  Eigen::Index from_waypoints = 0, to_waypoints = 0;
};

/// The whole study.
struct ScalingStudy {
  ScalingOptions options;
  std::vector<ScalingSize> sizes;
  std::vector<ScalingFit> fits;
  double wall_seconds = 0.0;
  std::size_t peak_rss_bytes = 0;  ///< the process's peak resident set (getrusage ru_maxrss) at the end
  /// The machine's 1-, 5- and 15-minute load averages (getloadavg) before and after: the times are only as
  /// good as the machine was idle (on the shared 2-core machine a load above ~1 inflates them).
  std::array<double, 3> load_before{}, load_after{};
  unsigned hardware_threads = 0;  ///< std::thread::hardware_concurrency()
  /// Rate of first touches of fresh anonymous memory (GB/s; a 16 MB mmap written once, page by page), measured
  /// at the start: the cost of every allocation the allocator takes from the kernel anew. On the project's
  /// microVM it is ≈ 0.24 GB/s (17 µs per 4 kB page), which is why `walkrun scale` keeps freed memory in the
  /// process (docs/performance.md).
  double first_touch_gb_per_s = 0.0;
};

/// Runs the study. Every repeat allocates anew; to time the methods rather than the kernel's first touches of fresh
/// pages, run it in a process whose allocator keeps freed memory (`walkrun scale` sets glibc's M_MMAP_MAX to 0
/// and M_TRIM_THRESHOLD to INT_MAX; see first_touch_gb_per_s).
/// @throws std::invalid_argument for no sizes or methods, a size < 1, or bad repeat/limit options
[[nodiscard]] ScalingStudy run_scaling_study(const ScalingOptions& options = {});

/// The least-squares slope of log y against log x over the points with x ≥ min_x and y > 0 (nullopt for fewer
/// than two such points or equal x).
[[nodiscard]] std::optional<double> fitted_exponent(const std::vector<double>& x, const std::vector<double>& y,
                                                    double min_x = 0.0);

/// The exact header line of scaling.csv (without the newline).
[[nodiscard]] const char* scaling_csv_header();
/// scaling.csv: the header, then one row per size and method (numbers with 6–17 significant digits).
void write_scaling_csv(const ScalingStudy& study, std::ostream& out);
/// scaling.json: options, sizes with their stages and methods, fits, wall time and peak RSS.
[[nodiscard]] nlohmann::json scaling_json(const ScalingStudy& study);

}  // namespace walkrun
