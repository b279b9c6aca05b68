#pragma once
/// @file
/// Reference solution of the controller's box QP (thesis eq. 7.21; production solver walkrun::BoxQpSolver in
/// walkrun/sim/qp_solver.h) by Ipopt's interior-point method, an independent algorithm and implementation
/// (Debian coinor-libipopt 3.11, MUMPS linear solver) to cross-check the active-set solver against.

#include <Eigen/Core>
#include <string>

namespace walkrun {

/// Ipopt's solution of the box QP.
struct BoxQpReference {
  Eigen::VectorXd x;       ///< the solution (n); within the bounds (honor_original_bounds, no bound relaxation)
  double objective = 0.0;  ///< ½ xᵀHx + gᵀx at x, as Ipopt reports it (unscaled)
  std::string status;      ///< Ipopt's ApplicationReturnStatus by name, e.g. "Solve_Succeeded"
  bool success = false;    ///< status is Solve_Succeeded (the tolerance was met)
  int iterations = 0;      ///< Ipopt's iteration count
};

/// Solves min ½ xᵀHx + gᵀx s.t. lower ≤ x ≤ upper with Ipopt: the QP as a TNLP without constraints g(x), the exact
/// (constant) Hessian H, options print_level 0, sb yes (no banner), mu_strategy adaptive, tol = `tolerance`,
/// bound_relax_factor 0 (no relaxation of the bounds, so active components end on their bounds to Ipopt's
/// interior-point accuracy rather than outside them) and honor_original_bounds yes. The start is clip(0, l, u).
/// Only H's lower triangle is read (as by BoxQpSolver). Infinite bounds are passed to Ipopt as ±1e20 (beyond its
/// nlp_lower/upper_bound_inf = ∓1e19). Ipopt is not re-entrant across threads here: call from one thread at a time.
/// @param H n×n symmetric positive definite (lower triangle read); g, lower, upper: n, lower ≤ upper
/// @param tolerance Ipopt's `tol` (> 0): its scaled NLP error at which it stops
/// @throws std::invalid_argument ("expected …, got …") for mismatched sizes, non-finite H or g, lower > upper or a
///         non-positive tolerance; std::runtime_error if Ipopt fails to initialise or rejects an option
[[nodiscard]] BoxQpReference solve_box_qp_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                double tolerance = 1e-12);

}  // namespace walkrun
