#pragma once
/// @file
/// The simulated ground contact's parameters and the stepping-stone boxes (thesis ch. 8), in one place.

#include <Eigen/Core>
#include <vector>

namespace walkrun {

/// Contact between the soles and the ground, in one place (Hertz + Hunt–Crossley normal forces, as Simbody's
/// CompliantContactSubsystem): four spheres per sole (at the corners), against the floor half-space and stepping-stone
/// bricks; the friction law below.
struct ContactParameters {
  /// Material stiffness E (Pa, plane-strain modulus) of spheres and ground; Hertz sphere–plane:
  /// F = 4/3 E_eff √R δ^{3/2} with E_eff = (½ E^{2/3})^{3/2} = E/(2√2) for two equal materials (Simbody's
  /// HuntCrossleyForce.h). 2e8 Pa and R = 1 cm give 0.75 mm compression for a quarter of a 79.2 kg robot's weight
  /// per corner (standing on one foot) and 1.6 mm at 3 body weights in running.
  double stiffness = 2e8;
  double dissipation = 1.0;        ///< Hunt–Crossley c (s/m): ≈ critically damped impacts at 1 m/s
  double static_friction = 1.0;    ///< μ_s (rubber sole on floor); the controller plans with μ = 0.5
  double dynamic_friction = 0.8;   ///< μ_d
  double viscous_friction = 0.0;   ///< μ_v (s/m)
  /// Stribeck transition velocity (m/s): below it friction grows linearly with the slip speed, so a stance foot
  /// creeps at ≈ v_t · (|f_t|/f_n)/μ_s. Smaller values stiffen the ODE: 0.01 m/s ran at a third of the speed of
  /// 0.1 m/s; 0.05 m/s halves the lateral tracking error of 0.1 m/s on thesis.yaml (measured, docs/simulation.md).
  double transition_velocity = 0.05;
  double sphere_radius = 0.01;     ///< corner spheres (m)
  /// The friction law. `anchor` (the default): true stiction, an elastic anchor per corner sphere — the tangential
  /// force is a spring-damper −k_t (p − a) − c_t v toward the point a where the corner's contact began, bounded by
  /// μ_s f_n, and a spring stretched past μ_s f_n / k_t drags its anchor along (then pulling with μ_d f_n); the
  /// anchors move at the 1 ms control ticks. `stribeck`: Simbody's compliant contact with Hollars' Stribeck law
  /// (transition_velocity), a regularised Coulomb friction: below v_t a damper μ f_n / v_t (≈ 4000 N s/m per
  /// stance corner), the stiff mode that set the integrator's step, and a stance foot creeps. Measured on thesis.yaml
  /// (docs/performance.md): 15 879 integrator steps against 24 910, stance slip 1.3 mm against 9.5 mm.
  enum class Friction { stribeck, anchor };
  Friction friction = Friction::anchor;
  /// k_t (N/m per corner sphere): 1e6 holds the ≈ 150 N a corner carries sideways at running's peak with 0.15 mm of
  /// stretch. Measured on thesis.yaml (open loop; steps, RMS VRP y, max stance slip): 2e5 — 14 960, 9.5 mm, 8.0 mm;
  /// 5e5 — 15 401, 5.2 mm, 3.0 mm; 1e6 — 15 879, 5.2 mm, 1.3 mm; 2e6 — 20 555, 4.6 mm, 0.8 mm (Stribeck: 4.2 mm).
  double anchor_stiffness = 1e6;
  /// c_t (N s/m per corner sphere): 900, ζ ≈ 0.55 for a quarter of the 2.7 kg foot and ankle on k_t,
  /// c_t = ζ · 2√(k_t m/4); 1200 took 19 053 steps against 15 879 for the same errors (the damper is stiff too).
  double anchor_damping = 900.0;
};

/// Mechanical joint stops: each revolute joint's URDF position range [lower, upper] enforced in the physics by a
/// compliant stop (Simbody's Force::MobilityLinearStop) — no torque inside the range, and past a bound by x a torque
/// τ = −k x (1 + d q̇) opposing it (never pulling back toward the range: Hunt–Crossley-like, zero at first touch).
/// The controller does not see the stops: a robot driven against one feels a torque it did not command, as a robot
/// against its hard stops does.
struct JointStops {
  bool enabled = true;
  /// k (N m/rad): 1e4 holds the knee's URDF effort of 180 N m within 0.018 rad (1°) past its bound; its mode
  /// √(k/I) ≈ 700 rad/s for the 0.02 kg m² of a foot about its ankle costs the integrator little (thesis.yaml's
  /// real-time factor 4.8 against 5.4 without the stops, measured on one machine in one session).
  double stiffness = 1e4;
  double dissipation = 1.0;  ///< d (s/rad): the stop's torque doubles at 1 rad/s further into it
};

/// A box of the ground (stepping stone), world frame (m).
struct GroundBox {
  Eigen::Vector3d center, half_extents;  ///< world centre; half-extents along the box's own axes (m)
  double yaw = 0.0;                      ///< rotation about +z (rad): the box's x axis is (cos yaw, sin yaw)
};

/// An external push (issue 18, item 4): a world-frame force on the torso's mass centre, constant over
/// [start, start + duration) and applied at the control ticks (held from one tick to the next, like the torques).
struct Push {
  double start = 0.0;     ///< start time (s): plan time in SimulationOptions, the world's clock inside the simulator
  double duration = 0.0;  ///< how long it acts (s), > 0
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< F (N), world frame

  /// Whether the push acts at time `t` (s, the clock of `start`): t ∈ [start, start + duration), both ends moved
  /// 1e-9 s earlier because tick and frame times are sums of 1 ms periods, exact only to ~1e-12 s; a push from T to
  /// T + D thus covers the ticks T, T + period, … before T + D. The one window the physics (ControlHandler) and the
  /// snapshots' push rods both use.
  [[nodiscard]] bool acting(double t) const { return t >= start - 1e-9 && t < start + duration - 1e-9; }
};

/// The sum of the forces (N, world frame) of the pushes acting at time `t` (s; Push::acting()).
[[nodiscard]] inline Eigen::Vector3d push_force(const std::vector<Push>& pushes, double t) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Push& p : pushes)
    if (p.acting(t)) sum += p.force;
  return sum;
}

/// A floor error (issue 18, item 4): the ground under one footstep of the plan is `dz` higher than planned, unknown
/// to the plan and the controller. Footstep K is the plan's K-th touchdown in time order, counted from 1 over both
/// feet (plan_touchdowns() in simulation.h); for a scenario with explicit footsteps, the K-th footstep listed.
struct FloorError {
  int footstep = 1;  ///< K, 1 … the plan's number of touchdowns
  double dz = 0.0;   ///< the floor's height error (m): positive higher, negative lower than planned
};

}  // namespace walkrun
