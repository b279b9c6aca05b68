#pragma once
// Private to walkrun::sim: the simulated world — a RobotModel as a Simbody multibody system with gravity, compliant
// sole contact against the floor and stepping stones, and torques held constant between control ticks. The
// header is Eigen-only; Simbody stays in the C++17 translation unit simbody_world.cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <string>
#include <memory>
#include <vector>

#include "walkrun/sim/contact.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/robot_state.h"

namespace walkrun::detail {

/// How the world is built.
struct WorldSetup {
  ContactParameters contact;
  JointStops joint_stops;                ///< the revolute joints' stops at their URDF ranges
  double gravity = 9.81;                 ///< g (m/s²), along −z
  double floor_z = 0.0;                  ///< floor half-space top (m)
  std::vector<GroundBox> stones;         ///< stepping stones on the floor (their tops carry the soles)
  Eigen::Vector3d sole_center = Eigen::Vector3d::Zero();  ///< sole centre in the foot link frame (m)
  std::array<Eigen::Vector3d, 4> corners;                 ///< contact points in the sole frame (m)
  double integrator_accuracy = 1e-3;
  double control_period = 1e-3;          ///< control ticks at 0, period, 2·period, … (s)
  std::string torso = "torso";           ///< link whose orientation the controller holds
  std::string left_foot = "left_foot", right_foot = "right_foot";  ///< the links carrying the soles
  std::vector<Push> pushes;              ///< external forces on the torso's mass centre, times on the world's clock
};

/// Measured per tick besides the controller's RobotState.
struct WorldMeasurements {
  Eigen::Vector3d left_force = Eigen::Vector3d::Zero(), right_force = Eigen::Vector3d::Zero();  ///< ground on foot (N)
  std::vector<Eigen::Isometry3d> link_poses;  ///< RobotModel link order
  Eigen::VectorXd stop_torques;  ///< the joint stops' torques on the joints (n_j, N m; zero inside their ranges)
  double read_seconds = 0.0;  ///< wall time of reading the dynamics (M, h, Jacobians, momentum) this tick (s)
};

/// What the integrator did in run() (Simbody's counters).
struct IntegratorStats {
  long long steps = 0, realizations = 0, error_test_failures = 0;
};

/// How robot_state() computes the mass matrix and the frame Jacobians.
enum class DynamicsRoute { composite_rigid_body, simbody_operators };

/// The control callback: reads the state at a tick, writes the torques (n_j) to hold until the next tick;
/// returns false to stop the run.
using ControlCallback = std::function<bool(const RobotState&, const WorldMeasurements&, Eigen::VectorXd& torques)>;

/// Hand links and the shoulder links they hang from, pairwise (RobotLinkNames): read into RobotState::hands and
/// ::shoulders at their origins. Passed by reference and never copied in the Simbody TU: a std::vector<std::string>
/// copy instantiated under -std=c++17 differs from the C++20 TUs' (tests/odr_check.sh).
struct ArmLinks {
  std::vector<std::string> hands, shoulders;
};

class SimbodyWorld {
 public:
  /// @throws std::invalid_argument if a link of `setup` or `arms` is not in the model, or `arms` pairs unequal lists
  SimbodyWorld(const RobotModel& model, const WorldSetup& setup, const ArmLinks& arms = {});
  ~SimbodyWorld();
  SimbodyWorld(const SimbodyWorld&) = delete;
  SimbodyWorld& operator=(const SimbodyWorld&) = delete;

  /// Sets the pose of the root link and the joint angles (n_j), all velocities zero.
  void set_configuration(const Eigen::Isometry3d& base, const Eigen::VectorXd& joints);
  /// In the current configuration: CoM (m) and the sole-centre poses.
  [[nodiscard]] Eigen::Vector3d center_of_mass() const;
  [[nodiscard]] Eigen::Isometry3d sole_pose(bool left) const;
  /// The controller's view of the current state (dynamics, frames, momentum), by `route`: the mass matrix and the
  /// frame Jacobians from the hinge columns (composite-rigid-body algorithm, what every control tick uses), or from
  /// Simbody's own operators (calcM, calcFrameJacobian; the independent route the tests compare with).
  [[nodiscard]] RobotState robot_state(DynamicsRoute route = DynamicsRoute::composite_rigid_body) const;
  /// Integrates from time 0 to t_end, calling `control` at t = 0, period, 2·period, … (zero-order hold).
  /// Once per world. @return the time reached
  double run(double t_end, const ControlCallback& control);
  /// The integrator's counters of the last run() (zero before it).
  [[nodiscard]] IntegratorStats integrator_stats() const;
  /// Why the last run() ended before t_end because the integrator failed (Simbody's message), or empty. What the
  /// control callback throws is not caught: run() rethrows it.
  [[nodiscard]] const std::string& integrator_failure() const;

  struct Impl;  // public so that the event handler in the .cpp can name it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace walkrun::detail
