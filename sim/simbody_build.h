#pragma once
// Private to walkrun::sim, C++17 translation units only (Simbody 3.7's headers do not compile as C++20): builds a
// RobotModel's mobilized bodies into a Simbody matter subsystem.
#include <Simbody.h>

#include <functional>
#include <map>
#include <string>

#include "walkrun/sim/robot_model.h"

namespace walkrun::simbody {

inline SimTK::Vec3 v3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// The mobilized body of each link (by name), and the Pin of each revolute joint in RobotModel order.
struct BuiltRobot {
  std::map<std::string, SimTK::MobilizedBodyIndex> bodies;
  std::vector<SimTK::MobilizedBodyIndex> joint_bodies;  ///< child body of revolute joint j (its Pin)
  SimTK::MobilizedBodyIndex base;
};

/// Adds the model under Ground: a Free mobilizer for the root, a Pin per revolute joint (axis rotated onto the
/// mobilizer z), a Weld per fixed joint. `decorate(link, body)` may add contact surfaces before each body is
/// mobilized.
BuiltRobot build_robot(const RobotModel& model, SimTK::SimbodyMatterSubsystem& matter,
                       const std::function<void(const RobotLink&, SimTK::Body::Rigid&)>& decorate = {});

}  // namespace walkrun::simbody
