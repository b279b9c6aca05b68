#pragma once
/// @file
/// The robot model as a Simbody multibody system with a free-floating base (thesis ch. 8): a Free mobilizer for
/// the root link, a Pin per revolute joint (its axis mapped onto the mobilizer's z) and a Weld per fixed joint.
/// Simbody types stay inside simbody_robot.cpp (SimTK's templated operators clash with Eigen's).

#include <Eigen/Core>
#include <memory>

#include "walkrun/sim/robot_model.h"

namespace walkrun {

/// A built Simbody system of a RobotModel, in its default state (all joint angles zero, base at the origin).
class SimbodyRobot {
 public:
  explicit SimbodyRobot(const RobotModel& model);
  ~SimbodyRobot();
  SimbodyRobot(const SimbodyRobot&) = delete;
  SimbodyRobot& operator=(const SimbodyRobot&) = delete;

  [[nodiscard]] int mobilities() const;        ///< generalized velocities: 6 (free base) + revolute joints
  [[nodiscard]] int bodies() const;            ///< mobilized bodies, ground excluded
  [[nodiscard]] double mass() const;           ///< total mass from Simbody (kg)
  /// Centre of mass in the ground frame in the default state (m).
  [[nodiscard]] Eigen::Vector3d center_of_mass() const;
  /// Origin of a link's frame in the ground frame in the default state (m).
  /// @throws std::invalid_argument for an unknown link
  [[nodiscard]] Eigen::Vector3d link_origin(const std::string& link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace walkrun
