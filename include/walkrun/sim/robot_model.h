#pragma once
/// @file
/// A humanoid's kinematic tree from a URDF file (urdfdom): links with their mass properties, revolute and fixed
/// joints with limits. The simulation (thesis ch. 7–8) builds its Simbody system from it (simbody_robot.h).
/// walkrun ships its own Toro-like model, sim/models/toro.urdf.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <vector>
#include "walkrun/core/format.h"

namespace walkrun {

/// A rigid link: mass, centre of mass and central inertia in the link frame (kg, m, kg m²).
struct RobotLink {
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre of mass, link-frame axes
  /// The first rotation-free box among the link's collision, else visual, geometries: its centre and full size
  /// in the link frame (m). For a foot, its bottom face is the sole (simulation.h).
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> box;
};

/// A joint between two links. Origins and axes in the parent link frame (m); revolute limits in rad, N m, rad/s.
struct RobotJoint {
  enum class Type { revolute, fixed };
  std::string name, parent, child;
  Type type = Type::fixed;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< child frame origin in the parent frame (no rotation)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit rotation axis (revolute)
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
};

/// The whole tree, parents before children (joints in depth-first order from the root).
struct RobotModel {
  std::string name;
  std::string root;               ///< the floating base link
  std::vector<RobotLink> links;   ///< root first
  std::vector<RobotJoint> joints; ///< joints[i] has links[i + 1] as its child
  [[nodiscard]] double total_mass() const;
  [[nodiscard]] int actuated_joints() const;  ///< revolute joints
  /// The revolute joints in tree order: entry j is actuated joint j (q_j, τ_j of the simulation and controller).
  [[nodiscard]] std::vector<const RobotJoint*> actuated() const;
  [[nodiscard]] const RobotLink& link(const std::string& name) const;
};

/// The model with every link's mass and central inertia × `factor` (each link uniformly denser: its mass centre,
/// shape and joints unchanged). The whole robot's mass centre stays where it was, and its mass matrix, gravity and
/// Coriolis forces and momenta all scale by `factor` (`walkrun simulate --mass-error F`: factor 1 + F).
/// @throws std::invalid_argument for a factor that is not finite and > 0
[[nodiscard]] RobotModel with_scaled_masses(const RobotModel& model, double factor);

/// The joints on the path from the root to `link`, root side first.
/// @throws std::invalid_argument if `link` is not in the tree
[[nodiscard]] std::vector<const RobotJoint*> joint_chain(const RobotModel& model, const std::string& link);

/// The sole centre in a foot link's frame (m): the centre of the bottom face of its box (RobotLink::box); nullopt
/// for a link without a box.
[[nodiscard]] std::optional<Eigen::Vector3d> sole_center(const RobotLink& foot);

/// The names by which the simulation finds a humanoid's parts in its URDF, matched exactly (never as substrings).
/// The defaults are the shipped toro.urdf's.
struct RobotLinkNames {
  std::string left_foot = "left_foot";    ///< link whose box geometry's bottom face is the left sole
  std::string right_foot = "right_foot";  ///< the same for the right sole
  std::string torso = "torso";            ///< link whose orientation the controller holds upright
  /// Revolute joints bent 0.4 rad in the start guess of the initial pose (away from the stretched-leg singularity).
  std::vector<std::string> knees = {"left_knee", "right_knee"};
  /// Links besides the feet that may come near the ground without it counting as a fall: the ankle links, whose
  /// origins sit a few cm above the sole.
  std::vector<std::string> near_ground = {"left_ankle_pitch_link", "right_ankle_pitch_link"};
  /// Hand links and the shoulder links they hang from, pairwise (hands[i] from shoulders[i]): the simulation
  /// records how far each hand's origin rises above its shoulder's (issue 17: hands below the shoulders). Empty: not
  /// recorded.
  std::vector<std::string> hands = {"left_hand", "right_hand"};
  std::vector<std::string> shoulders = {"left_shoulder_pitch_link", "right_shoulder_pitch_link"};
};

/// Checks that every name of `names` is in the model: links for the feet, torso, near_ground, hands and shoulders
/// (as many hands as shoulders), revolute joints for the knees.
/// @throws std::invalid_argument naming the role, the missing name and the model's links (or revolute joints)
void check_link_names(const RobotModel& model, const RobotLinkNames& names);

/// Parses URDF text. Requires a tree with the two foot links of `names`, revolute or fixed joints with
/// rotation-free origins, positive masses and (for revolute joints) limits with lower < upper.
/// @throws std::invalid_argument naming the link or joint and what is expected
[[nodiscard]] RobotModel parse_robot_model(const std::string& urdf, const RobotLinkNames& names = {});
/// Reads and parses a URDF file.
/// @throws std::invalid_argument for an unreadable file (naming it) or as parse_robot_model()
[[nodiscard]] RobotModel load_robot_model(const std::filesystem::path& file, const RobotLinkNames& names = {});
/// Writes the model back as URDF (numbers in their shortest round-trip form, format_number()): parse_robot_model(robot_model_urdf(m)) reproduces m.
[[nodiscard]] std::string robot_model_urdf(const RobotModel& model);

/// The directory of the shipped models: `<bin>/../share/walkrun/models` (CMAKE_INSTALL_DATADIR relative to
/// CMAKE_INSTALL_BINDIR) next to the running executable (/proc/self/exe) when it holds toro.urdf — an installed
/// walkrun, also after its prefix was moved — else the source tree's sim/models (programs in the build tree).
[[nodiscard]] std::filesystem::path shipped_model_dir();
/// The shipped Toro-like model: shipped_model_dir() / "toro.urdf".
[[nodiscard]] std::filesystem::path toro_urdf_path();

}  // namespace walkrun
