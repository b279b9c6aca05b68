#pragma once
/// @file
/// What the whole-body controller reads from a robot at one tick (thesis ch. 7): dynamics, controlled frames,
/// centroidal quantities. Eigen only (the simulator's C++17 translation unit fills it).
///
/// Generalized velocities ν (size n_ν = 6 + n_j) are [ω_base; v_base; q̇_joints] with the base's angular and linear
/// velocity in the world frame (Simbody's Free mobilizer), the joints in RobotModel order.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace walkrun {

/// Spatial quantities are [angular; linear] (Simbody's SpatialVec order), world frame.
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Kinematics of one controlled frame of the robot (a foot's sole centre, the torso).
struct FrameState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< frame in world (m)
  Vector6d velocity = Vector6d::Zero();                    ///< [ω; v] of the frame origin (rad/s, m/s)
  Matrix6Xd jacobian;            ///< J (6 × n_ν): [ω; v] = J ν, (7.17)
  Vector6d bias_acceleration = Vector6d::Zero();  ///< J̇ν (rad/s², m/s²), (7.18)
};

/// What the controller reads from the robot at one tick (world frame, SI).
struct RobotState {
  double time = 0.0;               ///< simulation time (s)
  Eigen::MatrixXd mass_matrix;     ///< M (n_ν × n_ν), (7.8): M ν̇ + h = Sᵀτ + Σ Jᵀ w
  Eigen::VectorXd bias;            ///< h (n_ν): Coriolis, centrifugal and gravity forces, (7.8)
  Eigen::VectorXd joint_positions;   ///< q_j (n_j) (rad)
  Eigen::VectorXd joint_velocities;  ///< q̇_j (n_j) (rad/s)
  FrameState left_foot, right_foot;  ///< at the sole centres
  FrameState torso;
  /// The hands and the shoulders they hang from, pairwise (RobotLinkNames::hands[i] from ::shoulders[i]), at their
  /// link origins: the whole-body controller keeps each hand below its shoulder (WholeBodyControllerOptions::
  /// hand_height_limit). Empty when the robot names none.
  std::vector<FrameState> hands, shoulders;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();               ///< x (m)
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();      ///< ẋ (m/s)
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  ///< L about the CoM (N m s), (7.11)
};

}  // namespace walkrun
