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
  // The hand-height task: a band that is not positive, a negative weight or gain, a limit that is not finite.
  const auto with = [](auto field, double value) {
    WholeBodyControllerOptions h;
    h.*field = value;
    return h;
  };
  for (const WholeBodyControllerOptions& h :
       {with(&WholeBodyControllerOptions::hand_height_band, 0.0), with(&WholeBodyControllerOptions::weight_hand_height, -1.0),
        with(&WholeBodyControllerOptions::hand_height_kd, -1.0),
        with(&WholeBodyControllerOptions::hand_height_limit, std::numeric_limits<double>::quiet_NaN())})
    BOOST_CHECK_THROW(WholeBodyController(model, RobotLinkNames{}, sole_corners(0.22, 0.1), pc, Eigen::VectorXd::Zero(25), h),
                      std::invalid_argument);
}
