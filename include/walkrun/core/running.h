#pragma once
/// @file
/// Biologically inspired running (thesis ch. 4): ballistic flights (4.1), vertical quartic
/// stance splines with apex targets (4.2), horizontal quintic stance splines with leg-force
/// focusing on the foot (4.3). The multi-step sequence (4.25)–(4.32) is part of the global system
/// (walkrun/core/global_system.h): a run is always planned between two walks, in one solve with them.
///
/// Naming: z_TD, ż_TD → `touchdown_height`, `touchdown_vz`; χ_TD, χ̇_TO → `touchdown`, `takeoff_velocity`;
/// T_s → `stance_duration`, T_f → `flight_duration`; p_z, P_χ → polynomial coefficients (lowest order
/// first, local stance time t ∈ [0, T_s]). Frames: world, z up; units SI.

#include <Eigen/Core>
#include <vector>

#include "walkrun/core/errors.h"
#include "walkrun/core/scenario.h"

namespace walkrun {

using Vector5d = Eigen::Matrix<double, 5, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// ---------------------------------------------------------------- flight (4.1)

/// Time to apex Δt_apex = ż/g (4.4) (s; negative after the apex).
[[nodiscard]] double time_to_apex(double vz, double gravity);
/// Time to touchdown at height z_TD (4.5): Δt_apex + √(Δt_apex² + 2(z − z_TD)/g) (s).
/// @throws PlanningError if the ballistic CoM never reaches z_TD (negative radicand)
[[nodiscard]] double time_to_touchdown(double z, double vz, double touchdown_z, double gravity);
/// Apex height z + ż²/(2g) of a ballistic flight (4.11) (m).
[[nodiscard]] double apex_height(double z, double vz, double gravity);
/// Touchdown height above the floor (4.7): min(Δz_TD,des, z − z_floor + ż²/(2g) − Δz_apex,TD,min) (m).
[[nodiscard]] double touchdown_height_above_floor(double z, double vz, double floor_z, double desired, double min_drop,
                                                  double gravity);

/// A ballistic CoM state (4.2)/(4.3).
struct BallisticState {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
};
/// x(t) = x₀ + ẋ₀t + g t²/2, ẋ(t) = ẋ₀ + g t with g = [0 0 −g]ᵀ (4.2)/(4.3); with t = Δt_TD this is (4.6).
[[nodiscard]] BallisticState ballistic_state(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                             double gravity, double t);

/// The flight after a stance to the next touchdown (4.5)–(4.7).
struct FlightToTouchdown {
  double duration = 0.0;          ///< T_f (s), (4.5)
  double touchdown_height = 0.0;  ///< z_TD of the next stance (m): its floor + Δz_TD (4.7)
  double touchdown_vz = 0.0;      ///< ż_TD of the next stance (m/s), (4.6)
};
/// Flies from the takeoff of the stance p_z (duration T_s) to the next stance on the floor `next_floor`.
/// @throws PlanningError if the ballistic CoM never reaches that touchdown height
[[nodiscard]] FlightToTouchdown flight_to_touchdown(const Vector5d& vertical, double stance_duration,
                                                    double next_floor, const RunningParams& params, double gravity);

// ---------------------------------------------------------------- vertical stance (4.2)

/// The vertical stance spline z(t) = t_zᵀ(t) p_z (4.8) meeting (4.9) and the apex target (4.10)/(4.11).
struct VerticalStance {
  Vector5d coefficients;  ///< p_z = p_z,0 + r_z p̃_z (4.12)
  Vector5d particular;    ///< p_z,0 = B_zᵀ(B_z B_zᵀ)⁻¹ b_z, the minimum-norm particular solution (4.12)
  Vector5d nullspace;     ///< r_z (4.13) = [0 0 0 −2T 1]ᵀ
  double multiplier;      ///< p̃_z (4.15)
};

/// Solves one vertical stance with four linear boundary conditions and the apex target in the nullspace:
/// b_z = [z_TD ż_TD z̈_TD −g]ᵀ = B_z p_z (4.9) and z_TO + ż_TO²/(2g) = z_apex,des (4.10)/(4.11).
/// The root is (5.13) on the minimum-norm particular solution; with z̈_TD = −g (a touchdown after a flight,
/// the middle stances of Table 5.2) it reduces to (4.15); with the walking z̈_TD of (5.5) it is the
/// walk-to-run stance (Table 5.2, stance 1).
/// @param touchdown_height z_TD,i (m)
/// @param touchdown_vz ż_TD,i (m/s)
/// @param touchdown_az z̈_TD,i (m/s²): −g after a flight, (5.5) after walking
/// @param stance_duration T_s,i > 0 (s)
/// @param apex_target z_apex,i,des (m)
/// @param gravity g > 0 (m/s²)
/// @param stance index i (for error messages)
/// @throws std::invalid_argument if T_s ≤ 0 or values are not finite
/// @throws PlanningError if the apex target is below the lowest apex reachable from this touchdown (negative
///         radicand of Γ in (5.13)/(4.15)), the stance would need a pulling vertical leg force (z̈ + g < 0
///         somewhere), or it takes off falling (ż_TO ≤ 0: the flight that follows would have its apex before the
///         takeoff); it names the stance, the values and the limit
[[nodiscard]] VerticalStance vertical_stance(double touchdown_height, double touchdown_vz, double touchdown_az,
                                             double stance_duration, double apex_target, double gravity, int stance);

/// The run-to-walk stance (Table 5.2, stance N), fully determined: B_z,N p_z = b_z,N, solved by (5.14), with
/// rows t_zᵀ(0), t_żᵀ(0), t_z̈ᵀ(0), t_zᵀ(T) − b²t_z̈ᵀ(T) (5.6), t_zᵀ(T) + b t_żᵀ(T) (5.3).
/// @return B_z,N (5×5)
[[nodiscard]] Eigen::Matrix<double, 5, 5> run_to_walk_rows(double stance_duration, double b);

/// Solves (5.14): touchdown after a flight (z̈_TD = −g), takeoff into walking with the VRP (5.6) and DCM (5.3)
/// of the next walk's first waypoint.
/// @param vrp_z v_z,1,w_{j+1} (m)
/// @param dcm_z ξ_z,1,w_{j+1} (m)
/// @param b DCM time constant (s)
/// @throws std::invalid_argument if T_s ≤ 0 or values are not finite
/// @throws PlanningError if the stance would need a pulling vertical leg force
[[nodiscard]] VerticalStance vertical_stance_to_walk(double touchdown_height, double touchdown_vz,
                                                     double stance_duration, double vrp_z, double dcm_z, double b,
                                                     double gravity, int stance);

/// Minimum over t ∈ [0, T] of z̈(t) + g, the vertical leg force per unit mass (m/s²), of a quartic p_z.
[[nodiscard]] double min_vertical_force_per_mass(const Vector5d& vertical, double stance_duration, double gravity);

// ---------------------------------------------------------------- horizontal stance (4.3)

/// The per-stance map (4.24)/(5.24): P_χ,i = a_p χ_TD,i + a_v χ̇_TO,i + a_atd χ̈_TD,i + a_ato χ̈_TO,i + e⊕ χ_foot,i
/// (one column per axis). χ̈_TD and χ̈_TO are zero except in the transition stances (Table 5.4): the
/// walk-to-run stance has a free touchdown acceleration (5.21), the run-to-walk stance a free takeoff
/// acceleration (5.22); the corresponding a_atd / a_ato are zero otherwise.
struct HorizontalStanceMap {
  Vector6d a_p;       ///< q_c1: maps the touchdown position
  Vector6d a_v;       ///< q_c2: maps the takeoff velocity
  Vector6d a_atd;     ///< q_c3: maps the touchdown acceleration (zero unless free)
  Vector6d a_ato;     ///< q_c4: maps the takeoff acceleration (zero unless free)
  Vector6d e_foot;    ///< e⊕, maps the foot (focus) position
  Vector6d nullspace; ///< r_χ (4.20)
  /// M of (4.21) in the basis W = [μ ν π r α_TD α_TO] (see docs/math.md), 1/T ∫ (l−l̄)(l−l̄)ᵀ; rows and columns
  /// of accelerations that are not free are zero.
  Eigen::Matrix<double, 6, 6> variation;
  Vector6d mean;      ///< l̄ in the basis W: mean intersection = l̄ᵀ (coordinates)
  /// W: columns 1, 2, 5 of a right inverse B_χ⁺ of (4.17), r_χ, and columns 3, 4 of B_χ⁺ where that acceleration
  /// is free (else zero). walkrun uses the square right inverse (p₅ = 0); the focused map does not depend on it.
  Eigen::Matrix<double, 6, 6> basis;
};

/// Options of horizontal_stance_map().
struct StanceMapOptions {
  bool free_touchdown_acceleration = false;  ///< walk-to-run stance: χ̈_TD is a variable (5.21)
  bool free_takeoff_acceleration = false;    ///< run-to-walk stance: χ̈_TO is a variable (5.22)
  /// Gauss–Legendre nodes for M. With both end accelerations zero the integrand is a polynomial of degree ≤ 10
  /// (6 nodes are exact, 8 the default); at a free end z̈ + g ≠ 0 and the integrand is a smooth rational function
  /// whose pole (the other root of z̈ + g) may lie just outside the stance: the planner uses
  /// transition_quadrature_order() there.
  int quadrature_order = 8;
};

/// Gauss–Legendre nodes for the focusing integrals (4.21) of a transition stance (one walking end, where
/// z̈ + g ≠ 0): sized from the distance of the integrand's pole (the root of z̈ + g that is not at the ballistic
/// end) to the stance, so that the rule's error bound ρ^(−2n) is ≈ 1e-20; at least 32, at most 200 (200 also when
/// the pole lies on the stance). The fixed 32-node rule left relative errors up to 7e-10 on the 0.05 s stances of
/// the sweep domain (ρ ≈ 1.1–1.3).
/// @param vertical p_z of the stance, @param stance_duration T_s (s), @param gravity g (m/s²)
[[nodiscard]] int transition_quadrature_order(const Vector5d& vertical, double stance_duration, double gravity);

/// Builds (4.24)/(5.24) for one stance.
/// @param vertical p_z of the stance (known first)
/// @param stance_duration T_s,i (s)
/// @param flight_duration T_f,i ≥ 0 after the stance (s), in the fifth row of (4.17); 0 for the run-to-walk
///        stance, where the fifth row becomes χ_TO,N = l_N P (5.16)
/// @param focus_z height of the focus plane z_f (m)
/// @param gravity g (m/s²)
/// @throws std::invalid_argument for non-finite inputs, T_s ≤ 0, T_f < 0, g ≤ 0 or a node count outside [6, 200]
/// @throws PlanningError for a degenerate stance whose force line never turns
[[nodiscard]] HorizontalStanceMap horizontal_stance_map(const Vector5d& vertical, double stance_duration,
                                                        double flight_duration, double focus_z, double gravity,
                                                        const StanceMapOptions& options = {});

/// The focus intersection χ_int(t) = χ(t) − κ(t) χ̈(t), κ = (z − z_f)/(z̈ + g), of the leg-force line with the
/// focus plane for one axis (m). Defined inside the stance (0 < t < T_s).
[[nodiscard]] double focus_intersection(const Vector6d& horizontal, const Vector5d& vertical, double focus_z,
                                        double gravity, double t);

}  // namespace walkrun
