#pragma once
/// @file
/// Replanning from a measured state (issue 18, item 1): the remaining horizontal plan re-solved from a measured CoM
/// position and velocity at a time on the plan's clock, with the global system's structure reused — one symbolic
/// analysis per phase index, built with the Replanner, and one numeric refactorisation per replan.
///
/// **Formulation** (docs/replanning.md derives it). The contact sequence, the timings, the footsteps and the vertical
/// plan stay as planned; the horizontal waypoints Σ and two VRP/focus targets are re-solved. walkrun's global system
/// has one thesis equation per row (global_system.h), and its rows (5.42) x_1 = v_1 and (5.51) ξ_1 = v_1 are the plan's
/// *initial state*. A replan at time t, local time τ in phase q, replaces rows with the measured state instead:
///
/// | current phase | row replaced by the measured position | by the measured velocity (rest row (5.51)) | free targets |
/// |---|---|---|---|
/// | walking φ (waypoints k, k+1) | x(τ) = α_x v_k + β_x v_{k+1} + γ_x ξ_{k+1} + δ_x x_k (3.21), in row x_k | ξ(τ) = α_ξ v_k + β_ξ v_{k+1} + γ_ξ ξ_{k+1} = x + bẋ (3.16), (3.1) | v_{k+1} (v_N in the last walk's final two phases); the last walk's computed waypoint (5.50) |
/// | running stance i | t_χᵀ(τ) P_χ,i = χ (4.16), P_χ,i by (5.24), in row χ_TD,i | t_χ̇ᵀ(τ) P_χ,i = χ̇ | the next stance's focus (the next walk's v_2 after the last stance); (5.50) |
/// | flight after stance i | χ_TD,i+1 = χ + (T_f − τ) χ̇ (4.2), (4.28), in row χ_TD,i+1 | χ̇_TO,i = χ̇ (4.3) | the next stance's focus; (5.50) |
///
/// The DCM diverges (3.7): matching a measured DCM needs one VRP degree of freedom after t, and resting at the end
/// the two of (5.50). The freedom is the nearest target whose move acts on the measured DCM (velocity) with a weight
/// that stays O(1) over the whole phase: the end VRP of the current walking phase (the start VRP's weight α_ξ(τ)
/// vanishes as τ → T), the focus of the stance after the current stance or flight (it sets the takeoff velocity
/// (4.29); the current stance's own focus has no weight on χ̇(T_s) = χ̇_TO), after the run-to-walk stance the next
/// walk's second VRP waypoint (through ⑥ (5.20)). In the last walk's final two phases the freedom would be the
/// computed waypoint itself, and the final standing point v_N becomes free instead: the robot comes to rest at a
/// moved point. In the walk-to-run stance the touchdown acceleration (5.21) happened at the touchdown and is pinned
/// to its last value. The replan systems' condition estimates stay ≤ 3.3e3 over every phase but the last (thesis
/// scenario; the nominal system's is 332); in the last they grow as the time left to come to rest shrinks.
///
/// Rows of phases before q only determine waypoints before t, which nothing after t reads: the system is block
/// triangular, and the returned plan keeps the previous segments there. The matrix pattern depends on q alone (all
/// entries of the replaced rows are stored, zero or not), so each phase's KLU analysis is done once.
///
/// **State.** A Replanner keeps the targets and waypoints of its last replan (starting from the nominal plan's): each
/// replan moves only its two free targets, so that a replan in the next phase starts from the VRP, focus or
/// touchdown acceleration the previous one left (the closed loop stays continuous across phase boundaries). reset()
/// returns to the nominal plan.
///
/// **Not replanned:** the vertical direction (the measured z and ż are checked for finiteness and otherwise not used:
/// the vertical plan fixes the flight times, and with them the timeline and the stance maps), the footsteps and the
/// timings. A footstep moved horizontally (step adjustment) changes the targets X and the foot tracks, not the
/// replan systems: move_footsteps() swaps in the moved scenario's plan and keeps every factorisation and what the
/// replans moved.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>

#include "walkrun/core/global_system.h"
#include "walkrun/core/plan.h"
#include "walkrun/core/planner.h"
#include "walkrun/core/scenario.h"

namespace walkrun {

/// A measured robot state (world frame, SI units).
struct MeasuredState {
  double time = 0.0;                                       ///< t (s) on the plan's clock, in [0, duration)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< CoM position x (m); x and y are replanned from
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();  ///< CoM velocity ẋ (m/s); x and y are replanned from
};

/// Replans the horizontal plan of one scenario from measured states (Pinocchio's Model/Data split: the stages, the
/// per-phase matrices and their KLU analyses are built once by the constructor; replan() refactors and solves).
/// Not thread-safe: replan() and reset() modify the Replanner; use one per thread.
class Replanner {
 public:
  /// Plans the scenario (plan_stages) and prepares one replan system per phase (analysed at once).
  /// @throws ScenarioError, PlanningError as plan_stages(); std::invalid_argument, PlanningError as
  ///         Replanner(PlanStages, SparseSolver)
  explicit Replanner(const Scenario& scenario, const PlannerOptions& options = {});
  /// As Replanner(const Scenario&, const PlannerOptions&), from solved stages (plan_stages()'s).
  /// @param solver KLU keeps each phase's symbolic analysis across replans; UMFPACK redoes it in every replan (its
  ///        analysis may read the values, SparseFactorization::set_values)
  /// @throws std::invalid_argument if the stages' layout, solution and timed phases do not belong together, or a last
  ///         walk is too short to leave two distinct free targets
  /// @throws PlanningError if a phase's replan system is singular (each is factored once here, at mid-phase)
  explicit Replanner(PlanStages stages, SparseSolver solver = SparseSolver::klu);
  ~Replanner();
  Replanner(Replanner&&) noexcept;
  Replanner& operator=(Replanner&&) noexcept;
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  /// The plan continued from `state`: on the plan's clock, with the nominal phases, footsteps and vertical plan; from
  /// state.time on its horizontal CoM and DCM start at the measured ones (x, y; ξ = x + bẋ (3.1)), it is C² at every
  /// later phase boundary and ends at rest. Before state.time it holds the previous plan's segments (the current
  /// phase's replanned segment, extended backwards, from that phase's start).
  /// @throws std::invalid_argument if state.time is not in [0, duration) or a state component is not finite
  /// @throws PlanningError if the replan system is numerically singular (the final phase's conditioning grows
  ///         without bound as the time left to come to rest shrinks) or its solution not finite; the Replanner is
  ///         then unchanged
  [[nodiscard]] Plan replan(const MeasuredState& state);

  /// Forgets every replan: targets and waypoints are the nominal plan's again.
  void reset();

  /// The Replanner of `moved`, a scenario that differs from scenario() only in footstep positions x and y (step
  /// adjustment): equivalent to `*this = Replanner(moved, options)` with this Replanner's options, at the cost of one
  /// plan (plan_stages, build_plan) instead of one analysis and factorisation per phase. The footholds enter the
  /// global system only through its targets X and the foot tracks; its matrices G, T, the stance maps and the timed
  /// phases are the moved scenario's exactly (checked), so every phase system and its KLU analysis stays valid.
  /// Afterwards nominal(), scenario() and stages() are the moved scenario's. The replan state stays: every target
  /// whose nominal value the move leaves unchanged keeps what the replans made of it (the current stance's focus, the
  /// current walking phase's start VRP), the moved footsteps' targets take the moved scenario's nominal values, and
  /// the plan before the last replan keeps its segments. So the next replan continues the plan being followed; reset()
  /// forgets the replans. With no replan before it, the Replanner equals `Replanner(moved, options)` bit for bit.
  /// @throws ScenarioError, PlanningError as plan_stages(moved); the Replanner is then unchanged
  /// @throws std::invalid_argument if the Replanner was built from stages, or `moved` plans to other timings, heights
  ///         or matrices (anything but the footholds differs); the Replanner is then unchanged
  void move_footsteps(const Scenario& moved);

  /// The plan of the scenario as planned (make_plan's).
  [[nodiscard]] const Plan& nominal() const;
  /// The scenario the Replanner was built from, or nullptr when it was built from stages.
  [[nodiscard]] const Scenario* scenario() const;
  /// The stages the Replanner was built from.
  [[nodiscard]] const PlanStages& stages() const;
  /// The waypoints Σ (N_wp × 2) and targets X (N_t × 2) of the last replan (the nominal ones before the first).
  [[nodiscard]] const GlobalSolution& solution() const;
  /// The two targets (rows of X) a replan in phase `phase` solves for, the current phase's freedom first.
  /// @throws std::out_of_range if phase is not a phase index
  [[nodiscard]] std::array<Eigen::Index, 2> free_targets(std::size_t phase) const;
  /// The symbolic analyses run so far over all phase systems (SparseFactorization::analyses): one per phase with KLU,
  /// however many replans follow.
  [[nodiscard]] std::size_t symbolic_analyses() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walkrun
