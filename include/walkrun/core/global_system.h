#pragma once
/// @file
/// The horizontal plan of a walk–run–walk scenario as one global sparse linear system (thesis 5.2):
/// Σ_wp = G Σ_wp + T X_target (5.46), Σ_wp = (I − G)⁻¹ T X_target (5.47), with the stand–walk rest
/// conditions (5.50)–(5.53) solved in the same factorisation.
///
/// walkrun assembles G in its *local* form: every row of (I − G) Σ = T X is one equation of the thesis —
/// a walking recursion step (3.26)/(3.32), a running touchdown/takeoff map (4.28)/(4.29), (5.16), (5.18), or a
/// transition condition ①–⑧ (5.15)–(5.22) — so G has O(1) entries per row and the solve is linear in the
/// number of steps. The thesis' condensed blocks R_j, W_j (5.30)/(5.40) are these rows with each sequence's
/// interior eliminated; docs/math.md gives the correspondence and the waypoint counts.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <optional>
#include <vector>

#include "walkrun/core/running.h"
#include "walkrun/core/segment.h"
#include "walkrun/core/sparse_solve.h"
#include "walkrun/core/timeline.h"
#include "walkrun/core/vertical_plan.h"

namespace walkrun {

/// Where each sequence's waypoints and targets sit in Σ_wp and X_target.
struct GlobalLayout {
  /// A walk's 2N waypoints [ξ_1, x_1, …, ξ_N, x_N] (5.39) start at `first`; its N VRP targets at `first_target`.
  struct Walk {
    Eigen::Index first = 0, size = 0, first_target = 0;
    [[nodiscard]] Eigen::Index dcm(Eigen::Index k) const { return first + 2 * k; }      ///< row of ξ_{k+1}
    [[nodiscard]] Eigen::Index com(Eigen::Index k) const { return first + 2 * k + 1; }  ///< row of x_{k+1}
    [[nodiscard]] Eigen::Index vrp(Eigen::Index k) const { return first_target + k; }   ///< target v_{k+1}
  };
  /// A run's 2N + 4 waypoints (Table 5.4) start at `first`: [χ_TD,1, χ̇_TD,1, χ̇_TO,1, χ̈_TD,1,
  /// χ_TD,2, χ̇_TO,2, …, χ_TD,N, χ_TO,N, χ̇_TO,N, χ̈_TO,N]; the focus targets of stances 2 … N−1 at `first_target`.
  struct Run {
    Eigen::Index first = 0, stances = 0, first_target = 0;
    [[nodiscard]] Eigen::Index touchdown(Eigen::Index i) const { return i == 0 ? first : first + 4 + 2 * (i - 1); }
    [[nodiscard]] Eigen::Index takeoff_velocity(Eigen::Index i) const {
      return i == 0 ? first + 2 : (i + 1 == stances ? first + 2 * stances + 2 : touchdown(i) + 1);
    }
    [[nodiscard]] Eigen::Index touchdown_velocity() const { return first + 1; }             ///< χ̇_TD,1 (5.18)
    [[nodiscard]] Eigen::Index touchdown_acceleration() const { return first + 3; }         ///< χ̈_TD,1 (5.21)
    [[nodiscard]] Eigen::Index takeoff_position() const { return first + 2 * stances + 1; }  ///< χ_TO,N (5.16)
    [[nodiscard]] Eigen::Index takeoff_acceleration() const { return first + 2 * stances + 3; }  ///< χ̈_TO,N (5.22)
    [[nodiscard]] Eigen::Index size() const { return 2 * stances + 4; }
  };
  std::vector<Walk> walks;
  std::vector<Run> runs;
  Eigen::Index waypoints = 0;  ///< N_wp
  Eigen::Index targets = 0;    ///< N_t
  /// The targets whose freedom (5.50) gives up for rest: v_2 of the first walk and v_{N−1} of the last.
  std::array<Eigen::Index, 2> free_targets{};
  /// The rest conditions (5.51)/(5.52): waypoint ξ_1,w_1 equals target v_1,w_1; x_N,w_N equals v_N,w_N.
  std::array<Eigen::Index, 2> rest_waypoints{}, rest_targets{};
};

/// The assembled global system of one scenario.
struct GlobalSystem {
  GlobalLayout layout;
  Eigen::SparseMatrix<double> G;  ///< global constraint mapping matrix (N_wp × N_wp), (5.46)
  Eigen::SparseMatrix<double> T;  ///< global target mapping matrix (N_wp × N_t), (5.46)
  /// X_target (N_t × 2, x and y): VRP waypoints of the walks and focus points of the middle running stances;
  /// the two free rows hold the standing waypoint until solved.
  Eigen::Matrix<double, Eigen::Dynamic, 2> targets;
  /// Per run, per stance: the map (5.24) from the stance's waypoints and focus to P_χ,i.
  std::vector<std::vector<HorizontalStanceMap>> stance_maps;
  /// Per run, per stance: the column of X_target holding its focus point.
  std::vector<std::vector<Eigen::Index>> focus_targets;
};

/// Assembles G, T and X_target from the timeline and the vertical plan (which fixes every stance's p_z and
/// flight time, hence the maps (5.24)).
/// @throws PlanningError (naming the sequence and stance) for a degenerate stance map
/// @throws std::invalid_argument if the vertical plan is not the timeline's
[[nodiscard]] GlobalSystem assemble_global_system(const Timeline& timeline, const VerticalPlan& vertical,
                                                  const PlanConstants& constants);

/// The solved horizontal plan.
struct GlobalSolution {
  Eigen::Matrix<double, Eigen::Dynamic, 2> waypoints;  ///< Σ_wp (N_wp × 2)
  Eigen::Matrix<double, Eigen::Dynamic, 2> targets;    ///< X_target with the free rows solved (5.53)
  SparseSolver solver = SparseSolver::klu;
  Eigen::Index unknowns = 0;         ///< N_wp + 2 (the waypoints and the two free targets)
  Eigen::Index nonzeros = 0;         ///< non-zeros of the factored matrix
  Eigen::Index factor_nonzeros = 0;  ///< non-zeros of its L + U
  double rcond = 0.0;                ///< pivot ratio min|u_ii|/max|u_ii| of the factorisation
  double condest = -1.0;             ///< 1-norm condition estimate (KLU; −1 for UMFPACK or when not asked for)
};

/// The bordered matrix [I − G, −T_F; R, 0] and right-hand side [T_K X_K; X_rest] of the system solved:
/// (5.47) with the two free targets F as unknowns and the two rest rows R of (5.51)/(5.52) — the same
/// solution as (5.50)–(5.53), without forming U = (I − G)⁻¹T.
struct BorderedSystem {
  Eigen::SparseMatrix<double> matrix;                 ///< (N_wp + 2)²
  Eigen::Matrix<double, Eigen::Dynamic, 2> rhs;      ///< (N_wp + 2) × 2
};
/// @throws std::invalid_argument if G or T are not the compressed matrices assemble_global_system() makes
[[nodiscard]] BorderedSystem bordered_system(const GlobalSystem& system);

/// The reusable workspace of the global solve (Pinocchio's Model/Data split): it keeps the factorisation of the
/// last bordered system, so that a system with the same sparsity pattern — the same scenario structure planned
/// again, or replanned — skips KLU's symbolic analysis (BTF + AMD: 117k of the 864k instructions a thesis plan
/// took before, callgrind) and only refactors. Results are bit-identical to a fresh solve (KLU's ordering depends on the pattern alone; the numeric
/// factorisation is redone with pivoting). One per thread: solve() modifies the workspace.
class GlobalSolver {
 public:
  /// Solves the bordered system with SuiteSparse.
  /// @param condition_estimate compute GlobalSolution::condest (KLU; a few extra solves), else it is −1
  /// @throws PlanningError if the system is singular or its solution not finite
  [[nodiscard]] GlobalSolution solve(const GlobalSystem& system, SparseSolver solver = SparseSolver::klu,
                                     bool condition_estimate = true);

 private:
  std::optional<SparseFactorization> factorization_;
};

/// Solves the bordered system with SuiteSparse, reusing a per-thread GlobalSolver.
/// @throws PlanningError if the system is singular or its solution not finite
[[nodiscard]] GlobalSolution solve_global_system(const GlobalSystem& system, SparseSolver solver = SparseSolver::klu,
                                                 bool condition_estimate = true);

/// P_χ,i (6×2) of stance i of run r from the solution, (5.56).
[[nodiscard]] Eigen::Matrix<double, 6, 2> stance_coefficients(const GlobalSystem& system,
                                                              const GlobalSolution& solution, std::size_t run,
                                                              std::size_t stance);

}  // namespace walkrun
