#pragma once
/// @file
/// Direct sparse solves of the planner's global system (ch. 5.2) with SuiteSparse: KLU (the default)
/// or UMFPACK. Both report the size of their LU factors and the reciprocal pivot ratio
/// min|u_ii| / max|u_ii| of the factorisation; KLU also a 1-norm condition estimate (Hager–Higham).
/// Why KLU is the default is measured and recorded in docs/performance.md.

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace walkrun {

/// The direct solver.
enum class SparseSolver {
  klu,     ///< KLU: BTF + AMD ordering, left-looking LU; built for circuit-like, very sparse matrices
  umfpack  ///< UMFPACK: multifrontal LU
};
[[nodiscard]] const char* to_string(SparseSolver s);

/// Result of one sparse solve A X = B.
struct SparseSolution {
  Eigen::MatrixXd x;               ///< X (n×k)
  SparseSolver solver = SparseSolver::klu;
  Eigen::Index matrix_nonzeros = 0;  ///< stored non-zeros of A
  Eigen::Index factor_nonzeros = 0;  ///< non-zeros of L + U (including both diagonals, KLU: and the off-diagonal blocks)
  double rcond = 0.0;              ///< min|u_ii| / max|u_ii| of the factorisation (klu_rcond, UMFPACK_RCOND)
  double condest = -1.0;           ///< 1-norm condition estimate ‖A‖₁‖A⁻¹‖₁ (KLU only; −1 for UMFPACK)
};

/// Solves A X = B with a sparse direct LU.
/// @param a square sparse matrix (n×n), column major
/// @param b right-hand sides (n×k)
/// @param solver KLU or UMFPACK
/// @throws std::invalid_argument if A is not square or B has the wrong number of rows
/// @throws std::runtime_error if A is structurally or numerically singular (names the solver and status)
[[nodiscard]] SparseSolution solve_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& b,
                                          SparseSolver solver = SparseSolver::klu);

}  // namespace walkrun
