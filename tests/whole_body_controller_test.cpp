// The ch. 7 controller's pieces: the contact wrench map (7.5) by hand, the sole corners, and its input checks.
// The controller as a whole is tested in the simulation (tests/simulation_test.cpp).
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <limits>

#include "walkrun/sim/whole_body_controller.h"

using namespace walkrun;

BOOST_AUTO_TEST_CASE(contact_wrench_map_hand_computed) {
  // A sole rotated 90° about z at p_f = (1, 2, 0): corner (a, c, 0) of the sole frame is at p_f + (−c, a, 0) in
  // the world. Generator 0 of point 0 with μ = 0.75: n = (0.75, 0, 1)/1.25 = (0.6, 0, 0.8). Its moment about p_f is
  // r × n with r = (−0.05, 0.11, 0): (0.11·0.8 − 0, 0 − (−0.05)·0.8, −0.05·0 − 0.11·0.6) = (0.088, 0.04, −0.066).
  Eigen::Isometry3d foot = Eigen::Isometry3d::Identity();
  foot.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  foot.translation() = Eigen::Vector3d(1, 2, 0);
  const auto corners = sole_corners(0.22, 0.10);
  const Eigen::Matrix<double, 6, 16> A = contact_wrench_map(foot, corners, 0.75);
  const Eigen::Vector3d moment = A.block<3, 1>(0, 0), force = A.block<3, 1>(3, 0);
  // Rounding: a handful of products of O(1) numbers.
  BOOST_TEST((force - Eigen::Vector3d(0.6, 0, 0.8)).norm() < 1e-15);
  BOOST_TEST((moment - Eigen::Vector3d(0.088, 0.04, -0.066)).norm() < 1e-15);
  // Equal weights on all 16 generators give a pure normal force through the sole centre (symmetry).
  const Vector6d w = A * Eigen::Matrix<double, 16, 1>::Ones();
  BOOST_TEST(w.head<3>().norm() < 1e-14);
  BOOST_TEST(std::abs(w(5) - 16 * 0.8) < 1e-13);
  BOOST_TEST(w.segment<2>(3).norm() < 1e-14);
}

BOOST_AUTO_TEST_CASE(sole_corners_span_the_sole) {
  const auto c = sole_corners(0.22, 0.10);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : c) {
    BOOST_TEST(std::abs(std::abs(p.x()) - 0.11) < 1e-15);
    BOOST_TEST(std::abs(std::abs(p.y()) - 0.05) < 1e-15);
    sum += p;
  }
  BOOST_TEST(sum.norm() < 1e-15);
}

BOOST_AUTO_TEST_CASE(constructor_rejects_bad_input) {
  const RobotModel model = load_robot_model(toro_urdf_path());
  const PlanConstants pc{79.2, 9.81, 0.85, std::sqrt(0.85 / 9.81)};
  BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(3)),
                    std::invalid_argument);
  WholeBodyControllerOptions o;
  o.dcm_gain = 0.0;
  BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), o),
                    std::invalid_argument);
  BOOST_CHECK_NO_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25)));
  // The arm swing: a negative or non-finite gain, and a joint the robot does not have (unless the gain is 0).
  for (const double gain : {-1.0, std::numeric_limits<double>::infinity()}) {
    WholeBodyControllerOptions a;
    a.arm_swing_gain = gain;
    BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), a),
                      std::invalid_argument);
  }
  WholeBodyControllerOptions missing;
  missing.arm_swing_joints[1] = "right_shoulder_swing";
  try {
    WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), missing);
    BOOST_ERROR("a missing arm swing joint was accepted");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()) ==
               "WholeBodyController: arm swing: expected an actuated joint named right_shoulder_swing, got none");
  }
  missing.arm_swing_gain = 0.0;
  BOOST_CHECK_NO_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), missing));
  // The hand-height task: a band that is not positive, a negative weight or gain, a limit that is not finite; a
  // torso roll weight that is negative or not finite.
  const auto with = [](auto field, double value) {
    WholeBodyControllerOptions h;
    h.*field = value;
    return h;
  };
  for (const WholeBodyControllerOptions& h :
       {with(&WholeBodyControllerOptions::hand_height_band, 0.0), with(&WholeBodyControllerOptions::weight_hand_height, -1.0),
        with(&WholeBodyControllerOptions::hand_height_kd, -1.0),
        with(&WholeBodyControllerOptions::hand_height_limit, std::numeric_limits<double>::quiet_NaN()),
        with(&WholeBodyControllerOptions::weight_torso_roll, -1.0),
        with(&WholeBodyControllerOptions::weight_torso_roll, std::numeric_limits<double>::infinity())})
    BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), h),
                      std::invalid_argument);
}

namespace {

/// The toro.urdf left leg's sole pose by hand, for a pelvis pose and the leg's joint angles: the hip 0.1 m left of
/// and 0.1 m below the pelvis origin, yaw (z), roll (x) and pitch (y) about it, the knee 0.4 m down the thigh and the
/// ankle 0.4 m down the shank, the sole centre 0.10 m below and 0.02 m ahead of the ankle (the bottom face of the
/// foot link's box, centred at (0.02, 0, −0.075) with height 0.05 m in toro.urdf).
/// Explicit rotations in the joints' order, no chain product: the route shares no formula with the controller's.
struct HandLeg {
  Eigen::Vector3d hip, knee, ankle;
  Eigen::Isometry3d sole;
};
HandLeg hand_left_leg(const Eigen::Isometry3d& pelvis, double yaw, double roll, double pitch, double knee,
                      double ankle_pitch, double ankle_roll) {
  using A = Eigen::AngleAxisd;
  const Eigen::Matrix3d thigh = pelvis.linear() * A(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                A(roll, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                                A(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d shank = thigh * A(knee, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d foot = shank * A(ankle_pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                               A(ankle_roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  HandLeg l;
  l.hip = pelvis * Eigen::Vector3d(0.0, 0.1, -0.1);
  l.knee = l.hip + thigh * Eigen::Vector3d(0.0, 0.0, -0.4);
  l.ankle = l.knee + shank * Eigen::Vector3d(0.0, 0.0, -0.4);
  l.sole = Eigen::Isometry3d::Identity();
  l.sole.linear() = foot;
  l.sole.translation() = l.ankle + foot * Eigen::Vector3d(0.02, 0.0, -0.10);
  return l;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_swing_foot_target_stays_within_the_legs_reach_of_the_hip) {
  // WholeBodyControllerOptions::swing_reach_margin. The hip the controller finds from the sole pose and the joint
  // angles (its chain product, inverted) against the hand-built leg above, in a tilted, turned pelvis; then targets
  // beyond and within thigh + shank − margin = 0.8 − 0.01 m. Tolerances: a few rotations of O(1) numbers, 1e-14 m.
  const RobotModel model = load_robot_model(toro_urdf_path());
  const PlanConstants pc{79.2, 9.81, 0.85, std::sqrt(0.85 / 9.81)};
  const WholeBodyController c(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25));
  Eigen::Isometry3d pelvis = Eigen::Isometry3d::Identity();
  pelvis.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX())).toRotationMatrix();
  pelvis.translation() = Eigen::Vector3d(1.2, -0.3, 0.95);
  const double q[6] = {0.15, -0.1, -0.6, 0.9, -0.35, 0.05};  // hip yaw, roll, pitch, knee, ankle pitch, roll
  const HandLeg leg = hand_left_leg(pelvis, q[0], q[1], q[2], q[3], q[4], q[5]);
  RobotState s;
  s.joint_positions = Eigen::VectorXd::Zero(25);
  const std::vector<const RobotJoint*> actuated = model.actuated();
  const char* names[6] = {"left_hip_yaw", "left_hip_roll", "left_hip_pitch", "left_knee", "left_ankle_pitch",
                          "left_ankle_roll"};
  for (int k = 0; k < 6; ++k)
    for (std::size_t j = 0; j < actuated.size(); ++j)
      if (actuated[j]->name == names[k]) s.joint_positions(static_cast<Eigen::Index>(j)) = q[k];
  s.left_foot.pose = leg.sole;
  const std::optional<Eigen::Vector3d> hip = c.hip_position(s, 0);
  BOOST_TEST_REQUIRE(hip.has_value());
  BOOST_TEST((*hip - leg.hip).norm() < 1e-14);
  // The knee's law of cosines, a third route: |ankle − hip| = 2 · 0.4 · cos(θ/2).
  BOOST_TEST(std::abs((leg.ankle - *hip).norm() - 0.8 * std::cos(0.5 * q[3])) < 1e-14);

  // A level foot at yaw 0.4 whose ankle (R_z(0.4) (−0.02, 0, 0.10) from the sole centre) lies 0.9 m from the hip:
  // pulled onto 0.79 m along the hip-to-ankle line; one at 0.7 m is left alone.
  const Eigen::Vector3d away = Eigen::Vector3d(0.3, 0.2, -0.9).normalized();
  const Eigen::Vector3d sole_to_ankle = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(-0.02, 0.0, 0.10);
  FootState far;
  far.yaw = 0.4;
  far.position = *hip + 0.9 * away - sole_to_ankle;
  const Eigen::Vector3d t = c.swing_foot_target(s, 0, far);
  const Eigen::Vector3d ankle = t + sole_to_ankle;
  BOOST_TEST(std::abs((ankle - *hip).norm() - 0.79) < 1e-14);
  BOOST_TEST(((ankle - *hip).normalized() - away).norm() < 1e-14);
  FootState near = far;
  near.position = *hip + 0.7 * away - sole_to_ankle;
  BOOST_TEST((c.swing_foot_target(s, 0, near) - near.position).norm() == 0.0);
  // No limit: the reference itself.
  WholeBodyControllerOptions unlimited;
  unlimited.swing_reach_margin = std::numeric_limits<double>::infinity();
  const WholeBodyController u(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), unlimited);
  BOOST_TEST((u.swing_foot_target(s, 0, far) - far.position).norm() == 0.0);
  // Bad arguments.
  BOOST_CHECK_THROW((void)c.hip_position(s, 2), std::invalid_argument);
  RobotState short_state = s;
  short_state.joint_positions = Eigen::VectorXd::Zero(3);
  BOOST_CHECK_THROW((void)c.hip_position(short_state, 0), std::invalid_argument);
  for (const double margin : {-0.01, 0.8, std::numeric_limits<double>::quiet_NaN()}) {  // below 0, the whole leg
    WholeBodyControllerOptions bad;
    bad.swing_reach_margin = margin;
    BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), bad),
                      std::invalid_argument);
  }
}
