#pragma once
/// @file
/// The dynamics of one plan phase — walking transition phase, running stance or flight — and
/// their evaluation into CoM, DCM and VRP. Every consumer (Plan, RunningSequence) evaluates
/// phases through evaluate_segment().

#include <Eigen/Core>
#include <cstdint>
#include <variant>

#include "walkrun/core/dcm_walking.h"

namespace walkrun {

/// The robot constants a plan is made with (from the scenario's `robot` and `walking.vrp_height`).
struct PlanConstants {
  double mass = 0.0;         ///< m (kg)
  double gravity = 0.0;      ///< g (m/s²)
  double vrp_height = 0.0;   ///< Δz_vrp (m)
  double b = 0.0;            ///< √(Δz_vrp/g) (s), (3.5)
  double foot_length = 0.0;  ///< sole length along x (m)
  double foot_width = 0.0;   ///< sole width along y (m)
  double support_margin = 0.0;  ///< RobotParams::support_margin (m)
  double friction = 0.0;        ///< RobotParams::friction μ
  double leg_length = 0.0;      ///< RobotParams::leg_length (m)
  /// scenario_content_hash() of the scenario planned (walkrun/core/provenance.h); 0 for a plan of no scenario.
  std::uint64_t scenario_hash = 0;
};

/// A walking transition phase: the closed forms (5.54)/(5.55) with its waypoints.
struct WalkingSegment {
  WalkingPhase phase;
  Eigen::RowVector3d vrp_start;  ///< v_wp,φ (m)
  Eigen::RowVector3d vrp_end;    ///< v_wp,φ+1 (m)
  Eigen::RowVector3d dcm_end;    ///< ξ_wp,φ+1 (m)
  Eigen::RowVector3d com_start;  ///< x_wp,φ (m)
};

/// A running stance: quintic x, y (4.16) and quartic z (4.8) in local time t ∈ [0, T_s].
struct StanceSegment {
  Eigen::Matrix<double, 6, 1> x;  ///< p_x (lowest order first)
  Eigen::Matrix<double, 6, 1> y;  ///< p_y
  Eigen::Matrix<double, 5, 1> z;  ///< p_z
};

/// A ballistic flight (4.2)/(4.3) from the takeoff state.
struct FlightSegment {
  Eigen::Vector3d position;  ///< x at the phase start (m)
  Eigen::Vector3d velocity;  ///< ẋ at the phase start (m/s)
};

/// The per-phase dynamics of a plan.
using Segment = std::variant<WalkingSegment, StanceSegment, FlightSegment>;

/// CoM, DCM and VRP of a segment at local time t (world frame, SI).
struct SegmentState {
  Eigen::Vector3d com, com_velocity, com_acceleration;
  Eigen::Vector3d dcm, dcm_velocity;
  Eigen::Vector3d vrp;
};

/// Evaluates a segment. Walking: (5.54)/(5.55), (3.2), (3.7), (3.6). Stance and flight: the CoM
/// polynomial or parabola and its derivatives, then ξ = x + bẋ (3.1), v = x − b²ẍ ((3.6) with
/// F_com = mẍ), ξ̇ = ẋ + bẍ.
[[nodiscard]] SegmentState evaluate_segment(const Segment& segment, const PlanConstants& constants, double t);

}  // namespace walkrun
