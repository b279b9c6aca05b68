#pragma once
/// @file
/// Closed-form DCM walking (thesis ch. 3): one transition phase with VRP interpolation
/// (3.9)–(3.21), and the multi-step waypoint recursions and preview matrices (3.24)–(3.35),
/// with the initial-CoM / terminal-DCM separations (5.9)/(5.10) and (5.32)/(5.33) that the
/// gait-transition planner needs.
///
/// Naming: ξ → `dcm`, x → `com`, v → `vrp`, b → `b` (the DCM time constant, s),
/// T_φ → `duration` (s), t_φ → local phase time `t` ∈ [0, T_φ] (s).
/// Waypoint matrices hold one waypoint per row and the axes x, y, z (world frame, m) as columns.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "walkrun/core/polynomial.h"

namespace walkrun {

/// N×3 matrix of waypoints, one per row, columns x, y, z in the world frame (m).
using WaypointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// Weights of the DCM closed form (3.16):
/// ξ(t) = α·v_0 + β·v_T + γ·ξ_T.
struct DcmWeights {
  double alpha;  ///< α_ξ,φ(t), weight of the VRP start point
  double beta;   ///< β_ξ,φ(t), weight of the VRP end point
  double gamma;  ///< γ_ξ,φ(t), weight of the DCM end point
};

/// Weights of the CoM closed form (3.21):
/// x(t) = α·v_0 + β·v_T + γ·ξ_T + δ·x_0.
struct ComWeights {
  double alpha;  ///< α_x,φ(t), weight of the VRP start point
  double beta;   ///< β_x,φ(t), weight of the VRP end point
  double gamma;  ///< γ_x,φ(t), weight of the DCM end point
  double delta;  ///< δ_x,φ(t), weight of the CoM start point
};

/// One walking transition phase φ: the VRP moves from v_0 to v_T along
/// v(t) = (1 − f(t)) v_0 + f(t) v_T (3.9); DCM and CoM follow (3.7) and (3.2) exactly.
///
/// The interpolation f is a polynomial with f(0) = 0 and f(T) = 1; σ (3.14) and ρ (3.20)
/// are built from it generically, so a higher-order f (n_poly > 1) needs only a new factory.
class WalkingPhase {
 public:
  /// Linear VRP interpolation f(t) = t/T (3.10), the one walkrun uses (C⁰ leg force, ch. 3.2.1).
  /// @param duration T_φ > 0 (s)
  /// @param b DCM time constant b = √(Δz_vrp/g) > 0 (s), (3.5)
  /// @throws std::invalid_argument if duration or b is not positive and finite
  static WalkingPhase linear(double duration, double b);

  /// T_φ (s).
  [[nodiscard]] double duration() const { return duration_; }
  /// b (s).
  [[nodiscard]] double b() const { return b_; }
  /// f_φ(t) of (3.9).
  [[nodiscard]] double interpolation(double t) const { return f_(t); }
  /// σ_φ(t) = Σ_j b^j f^{(j)}(t), (3.14).
  [[nodiscard]] double sigma(double t) const { return sigma_(t); }
  /// ρ_φ(t) = Σ_j (−b)^j σ^{(j)}(t), (3.20).
  [[nodiscard]] double rho(double t) const { return rho_(t); }

  /// DCM weights (3.16) at local time t ∈ [0, T_φ].
  [[nodiscard]] DcmWeights dcm_weights(double t) const;
  /// CoM weights (3.21) at local time t ∈ [0, T_φ].
  [[nodiscard]] ComWeights com_weights(double t) const;

 private:
  WalkingPhase(double duration, double b, Polynomial f);
  double duration_;
  double b_;
  Polynomial f_, sigma_, rho_;
  double sigma_end_ = 0.0;  ///< σ_T,φ = σ(T), cached: every evaluation needs it
  double rho_start_ = 0.0;  ///< ρ_0,φ = ρ(0)
};

/// DCM waypoints by backward recursion (3.27) from the terminal DCM ξ_N.
/// @param phases the N−1 transition phases
/// @param vrp N×3 VRP waypoints v_wp (m)
/// @param dcm_terminal ξ_wp,N (m); (3.25) uses v_wp,N, (5.7)/(5.43) likewise, the horizontal
///        gait-transition plan an arbitrary ξ_TC (5.32)
/// @return N×3 DCM waypoints ξ_wp (m)
/// @throws std::invalid_argument if vrp.rows() ≠ phases.size() + 1
[[nodiscard]] WaypointMatrix dcm_waypoints(std::span<const WalkingPhase> phases, const WaypointMatrix& vrp,
                                           const Eigen::RowVector3d& dcm_terminal);

/// CoM waypoints by forward recursion (3.33) from the initial CoM x_1.
/// @param phases the N−1 transition phases
/// @param vrp N×3 VRP waypoints (m)
/// @param dcm N×3 DCM waypoints (m), from dcm_waypoints()
/// @param com_initial x_wp,1 (m); (3.30) uses v_wp,1, (5.9)/(5.36) an arbitrary x_IC
/// @return N×3 CoM waypoints x_wp (m)
[[nodiscard]] WaypointMatrix com_waypoints(std::span<const WalkingPhase> phases, const WaypointMatrix& vrp,
                                           const WaypointMatrix& dcm, const Eigen::RowVector3d& com_initial);

/// The dense multi-step preview matrices of one walking sequence (N waypoints).
///
/// DCM (5.32): ξ_wp = (I − A_ξ)⁻¹ (A_αβ v_wp + a_TC ξ_TC); with ξ_TC = v_wp,N this is (3.28)/(3.29),
/// where A_v = A_αβ + a_TC e_Nᵀ.
/// CoM (5.9)/(5.36): x_wp = (I − B_x)⁻¹ (B_ξ ξ_wp + B_αβ v_wp + b_IC x_IC); with x_IC = v_wp,1 this is
/// (3.34)/(3.35), where B_v = B_αβ + b_IC e_1ᵀ.
struct WalkingPreview {
  Eigen::MatrixXd A_xi;   ///< A_ξ (N×N), γ_ξ,0,φ on the super-diagonal, (3.28)
  Eigen::MatrixXd A_ab;   ///< A_αβ (N×N), α_ξ,0,φ / β_ξ,0,φ, last row zero, (5.33)
  Eigen::VectorXd a_tc;   ///< a_TC = e_N, (5.33)
  Eigen::MatrixXd B_x;    ///< B_x (N×N), δ_x,T,φ on the sub-diagonal, (3.34)
  Eigen::MatrixXd B_xi;   ///< B_ξ (N×N), γ_x,T,φ on the diagonal below row 1, (3.34)
  Eigen::MatrixXd B_ab;   ///< B_αβ (N×N), α_x,T,φ / β_x,T,φ, first row zero, (5.10)
  Eigen::VectorXd b_ic;   ///< b_IC = e_1, (5.10)

  /// ξ_wp from the dense form (5.32) (solves with I − A_ξ; never inverts explicitly).
  /// @throws std::invalid_argument if vrp has another number of rows than the preview
  [[nodiscard]] WaypointMatrix dcm(const WaypointMatrix& vrp, const Eigen::RowVector3d& dcm_terminal) const;
  /// x_wp from the dense form (5.36).
  /// @throws std::invalid_argument if vrp or dcm has another number of rows than the preview
  [[nodiscard]] WaypointMatrix com(const WaypointMatrix& vrp, const WaypointMatrix& dcm,
                                   const Eigen::RowVector3d& com_initial) const;
};

/// Builds the preview matrices of (3.28), (3.34), (5.10), (5.33) for the given phases.
[[nodiscard]] WalkingPreview walking_preview(std::span<const WalkingPhase> phases);

}  // namespace walkrun

namespace walkrun {

/// Stand–walk continuity (5.2.5) for one walking sequence between standing and standing:
/// solves the two free VRP waypoints `first_free` and `last_free` so that, with x_wp,1 = v_wp,1
/// (5.42) and ξ_wp,N = v_wp,N (5.43), also ξ_wp,1 = v_wp,1 (5.51) and x_wp,N = v_wp,N (5.52) hold,
/// i.e. the sequence starts and ends at rest (5.48)/(5.49). This is (5.50)–(5.53) for one sequence:
/// the two rows u_1 and u_N of the waypoint map are found in O(N) by the recursions with unit VRP
/// vectors, and the 2×2 system is solved for every axis.
/// @param phases the N−1 transition phases
/// @param vrp N×3 VRP waypoints; rows first_free and last_free are ignored on input
/// @return the VRP waypoints with rows first_free and last_free replaced
/// @throws std::invalid_argument if the indices are not 0 < first_free < last_free < N−1, or if the
///         two constraints do not determine the free waypoints (singular 2×2 system)
[[nodiscard]] WaypointMatrix solve_rest_waypoints(std::span<const WalkingPhase> phases, WaypointMatrix vrp,
                                                  Eigen::Index first_free, Eigen::Index last_free);

}  // namespace walkrun
