// The whole-body controller of thesis ch. 7 (whole_body_controller.h).
#include "walkrun/sim/whole_body_controller.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace walkrun {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Rotation error e_R (world frame) with R = exp([e_R]×) R_ref, R_ref = R_z(ψ_ref): flat and heading ψ_ref (feet
/// level, torso upright).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& R, double yaw_ref) {
  const Eigen::AngleAxisd aa(R * Eigen::AngleAxisd(yaw_ref, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

TorsoHeading torso_heading(const PlanSample& plan) {
  // The mean of the two planned foot yaws: in support it is the mean of the feet standing; in flight both feet
  // turn toward their touchdown yaws with Table 6.1's quintic, so the mean turns smoothly from one to the other.
  return {0.5 * (plan.left_foot.yaw + plan.right_foot.yaw), 0.5 * (plan.left_foot.yaw_rate + plan.right_foot.yaw_rate),
          0.5 * (plan.left_foot.yaw_acceleration + plan.right_foot.yaw_acceleration)};
}

std::array<Eigen::Vector3d, 4> sole_corners(double length, double width) {
  const double a = 0.5 * length, c = 0.5 * width;
  return {Eigen::Vector3d(a, c, 0), Eigen::Vector3d(a, -c, 0), Eigen::Vector3d(-a, -c, 0), Eigen::Vector3d(-a, c, 0)};
}

Eigen::Matrix<double, 6, 16> contact_wrench_map(const Eigen::Isometry3d& foot,
                                                const std::array<Eigen::Vector3d, 4>& corners, double friction) {
  // (7.4)–(7.7): f_i = Σ_k ρ_ik n_k with the pyramid generators n_k = (±μ t + n)/√(1 + μ²), n = e_z, t ∈ {e_x, e_y};
  // the wrench about the sole origin p_f is w = Σ_i [ (p_i − p_f) × f_i ; f_i ]  (7.5).
  const double s = 1.0 / std::sqrt(1.0 + friction * friction);
  const std::array<Eigen::Vector3d, 4> generators = {
      Eigen::Vector3d(friction * s, 0, s), Eigen::Vector3d(-friction * s, 0, s), Eigen::Vector3d(0, friction * s, s),
      Eigen::Vector3d(0, -friction * s, s)};
  Eigen::Matrix<double, 6, 16> A;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = foot.linear() * corners[static_cast<std::size_t>(i)];  // p_i − p_f in world
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& n = generators[static_cast<std::size_t>(k)];
      A.block<3, 1>(0, 4 * i + k) = r.cross(n);
      A.block<3, 1>(3, 4 * i + k) = n;
    }
  }
  return A;
}

struct WholeBodyController::Workspace {
  int nj = 0, nv = 0, nu = 0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::MatrixXd B, Q, D, H;
  Eigen::MatrixXd Ds;
  Eigen::VectorXd d, w, sqrt_w, ds, acc_free, g, lower, upper;
  Eigen::VectorXd q_ref, qd_ref;  // the posture task's reference (with the arm swing)
  Eigen::RowVectorXd hand_row;    // e_zᵀ(J_hand − J_shoulder)_v of the hand-height task (1 × n_ν)
  BoxQpSolver qp;
  Workspace(int joints)
      : nj(joints), nv(6 + joints), nu(joints + 32), q_ref(joints), qd_ref(joints), hand_row(6 + joints),
        qp(joints + 32) {}
};

WholeBodyController::WholeBodyController(const RobotModel& model, const RobotLinkNames& links,
                                         std::array<Eigen::Vector3d, 4> corners,
                                         PlanConstants constants, Eigen::VectorXd posture,
                                         WholeBodyControllerOptions options)
    : options_(options), constants_(constants), corners_(corners), posture_(std::move(posture)) {
  const int nj = model.actuated_joints();
  if (posture_.size() != nj)
    throw std::invalid_argument("WholeBodyController: expected a posture of " + std::to_string(nj) +
                                " joint angles, got " + std::to_string(posture_.size()));
  for (double gain : {options_.dcm_gain, options_.foot_kp, options_.foot_kd, options_.torso_kp, options_.torso_kd,
                      options_.posture_kp, options_.posture_kd, options_.friction, options_.max_point_force})
    if (!(gain > 0.0) || !std::isfinite(gain))
      throw std::invalid_argument("WholeBodyController: expected positive gains, got " + std::to_string(gain));
  if (!(options_.weight_torso_roll >= 0.0) || !std::isfinite(options_.weight_torso_roll))
    throw std::invalid_argument("WholeBodyController: expected a finite, non-negative weight_torso_roll, got " +
                                std::to_string(options_.weight_torso_roll));
  if (!(options_.weight_posture_upper_body >= 0.0) || !(options_.upper_body_torque_limit_scale > 0.0))
    throw std::invalid_argument("WholeBodyController: expected a non-negative upper-body posture weight and a "
                                "positive upper-body torque limit scale, got " +
                                std::to_string(options_.weight_posture_upper_body) + " and " +
                                std::to_string(options_.upper_body_torque_limit_scale));
  effort_.resize(nj);
  const std::vector<const RobotJoint*> actuated = model.actuated();
  for (int j = 0; j < nj; ++j) effort_(j) = actuated[static_cast<std::size_t>(j)]->effort;
  // Leg joints: those on a root-to-foot chain; the others (waist, arms) take the upper-body posture weight.
  upper_body_.assign(static_cast<std::size_t>(nj), true);
  for (const std::string& foot : {links.left_foot, links.right_foot})
    for (const RobotJoint* j : joint_chain(model, foot)) {
      const auto a = std::find(actuated.begin(), actuated.end(), j);
      if (a != actuated.end()) upper_body_[static_cast<std::size_t>(a - actuated.begin())] = false;
    }
  posture_weight_.resize(nj);
  for (int j = 0; j < nj; ++j)
    posture_weight_(j) = upper_body_[static_cast<std::size_t>(j)] ? options_.weight_posture_upper_body
                                                                    : options_.weight_posture;
  if (!(options_.arm_swing_gain >= 0.0) || !std::isfinite(options_.arm_swing_gain) || !(options_.arm_swing_limit >= 0.0))
    throw std::invalid_argument("WholeBodyController: expected a non-negative finite arm swing gain and limit, got " +
                                std::to_string(options_.arm_swing_gain) + " and " +
                                std::to_string(options_.arm_swing_limit));
  for (std::size_t k = 0; k < 2; ++k) {
    const auto a = std::find_if(actuated.begin(), actuated.end(),
                                [&](const RobotJoint* j) { return j->name == options_.arm_swing_joints[k]; });
    if (a != actuated.end()) arm_swing_[k] = static_cast<int>(a - actuated.begin());
    else if (options_.arm_swing_gain > 0.0)
      throw std::invalid_argument("WholeBodyController: arm swing: expected an actuated joint named " +
                                  options_.arm_swing_joints[k] + ", got none");
  }
  if (!(options_.hand_height_band > 0.0) || !std::isfinite(options_.hand_height_limit) ||
      !(options_.weight_hand_height >= 0.0) || !(options_.hand_height_kp >= 0.0) || !(options_.hand_height_kd >= 0.0) ||
      !std::isfinite(options_.weight_hand_height + options_.hand_height_band + options_.hand_height_kp +
                     options_.hand_height_kd))
    throw std::invalid_argument("WholeBodyController: hand height: expected a finite limit, a positive band and "
                                "non-negative finite weight and gains, got limit " +
                                std::to_string(options_.hand_height_limit) + " m, band " +
                                std::to_string(options_.hand_height_band) + " m, weight " +
                                std::to_string(options_.weight_hand_height) + ", gains " +
                                std::to_string(options_.hand_height_kp) + " and " +
                                std::to_string(options_.hand_height_kd));
  if (!(options_.swing_reach_margin >= 0.0))
    throw std::invalid_argument("WholeBodyController: expected a swing reach margin >= 0 m, got " +
                                std::to_string(options_.swing_reach_margin));
  for (std::size_t side = 0; side < 2; ++side) {
    const std::string& foot = side == 0 ? links.left_foot : links.right_foot;
    const std::optional<Eigen::Vector3d> sole = sole_center(model.link(foot));
    const std::vector<const RobotJoint*> chain = joint_chain(model, foot);
    const auto knee = std::find_if(chain.begin(), chain.end(), [&](const RobotJoint* j) {
      return std::find(links.knees.begin(), links.knees.end(), j->name) != links.knees.end();
    });
    if (!sole || knee == chain.end()) continue;
    Leg& leg = legs_[side];
    for (auto j = knee; j != chain.end(); ++j) {
      const auto a = std::find(actuated.begin(), actuated.end(), *j);
      leg.below_hip.push_back({a == actuated.end() ? -1 : static_cast<int>(a - actuated.begin()), (*j)->origin,
                               (*j)->axis});
    }
    // The ankle: the first revolute joint below the knee. Thigh = |knee origin| (in the thigh, whose origin is the
    // hip), shank = |ankle origin| (in the shank); the foot link lies Σ origin below the ankle at zero angles.
    const auto ankle = std::find_if(std::next(knee), chain.end(),
                                    [](const RobotJoint* j) { return j->type == RobotJoint::Type::revolute; });
    if (ankle == chain.end()) {
      leg.below_hip.clear();
      continue;
    }
    Eigen::Vector3d foot_in_ankle = Eigen::Vector3d::Zero();
    for (auto j = std::next(ankle); j != chain.end(); ++j) foot_in_ankle += (*j)->origin;
    leg.foot_in_sole = -*sole;
    leg.ankle_in_sole = -foot_in_ankle - *sole;
    leg.length = (*knee)->origin.norm() + (*ankle)->origin.norm();
    if (std::isfinite(options_.swing_reach_margin) && !(options_.swing_reach_margin < leg.length))
      throw std::invalid_argument("WholeBodyController: expected a swing reach margin below the leg's " +
                                  std::to_string(leg.length) + " m (thigh + shank of " + foot + "), got " +
                                  std::to_string(options_.swing_reach_margin) + " m");
  }
  arms_ = links.hands.size();
  mass_ = model.total_mass();
  ws_ = std::make_unique<Workspace>(nj);
  Workspace& w = *ws_;
  w.B = Eigen::MatrixXd::Zero(w.nv, w.nu);
  w.B.block(6, 0, nj, nj).setIdentity();  // Sᵀ: torques act on the joints only
  const int rows = 6 + 6 + 6 + 3 + nj + static_cast<int>(arms_);  // centroidal, two feet, torso, posture, hands
  w.D.resize(rows, w.nu);
  w.d.resize(rows);
  w.w.resize(rows);
  w.lower.resize(w.nu);
  w.upper.resize(w.nu);
}

WholeBodyController::~WholeBodyController() = default;

std::optional<Eigen::Vector3d> WholeBodyController::hip_position(const RobotState& s, int side) const {
  if (side != 0 && side != 1)
    throw std::invalid_argument("WholeBodyController::hip_position: expected side 0 (left) or 1 (right), got " +
                                std::to_string(side));
  if (s.joint_positions.size() != posture_.size())
    throw std::invalid_argument("WholeBodyController::hip_position: expected " + std::to_string(posture_.size()) +
                                " joint positions, got " + std::to_string(s.joint_positions.size()));
  const Leg& leg = legs_[static_cast<std::size_t>(side)];
  if (leg.below_hip.empty()) return std::nullopt;
  // T_thigh = T_foot (Π_knee…foot Trans(o_j) Rot(a_j, q_j))⁻¹ with the measured q_j and sole pose (T_foot = T_sole
  // Trans(foot_in_sole)); the hip is its origin.
  Eigen::Isometry3d down = Eigen::Isometry3d::Identity();
  for (const LegJoint& j : leg.below_hip) {
    down.translate(j.origin);
    if (j.index >= 0) down.rotate(Eigen::AngleAxisd(s.joint_positions(j.index), j.axis));
  }
  const FrameState& sole = side == 0 ? s.left_foot : s.right_foot;
  return (sole.pose * Eigen::Translation3d(leg.foot_in_sole) * down.inverse()).translation();
}

Eigen::Vector3d WholeBodyController::swing_foot_target(const RobotState& s, int side, const FootState& ref) const {
  const std::optional<Eigen::Vector3d> hip = hip_position(s, side);
  if (!hip || !std::isfinite(options_.swing_reach_margin)) return ref.position;
  const Leg& leg = legs_[static_cast<std::size_t>(side)];
  // The planned foot level at its yaw ψ: its ankle at p + R_z(ψ) a. Beyond |ankle − hip| = ℓ − margin the target
  // moves along the hip-to-ankle line onto that sphere.
  const Eigen::Vector3d ankle = ref.position + Eigen::AngleAxisd(ref.yaw, Eigen::Vector3d::UnitZ()) * leg.ankle_in_sole;
  const Eigen::Vector3d d = ankle - *hip;
  const double reach = leg.length - options_.swing_reach_margin;
  if (d.norm() <= reach) return ref.position;
  return ref.position + (*hip + d * (reach / d.norm()) - ankle);
}

ControllerCommand WholeBodyController::compute(const RobotState& s, const ControllerReference& ref) {
  Workspace& w = *ws_;
  const WholeBodyControllerOptions& o = options_;
  const int nj = w.nj, nv = w.nv;
  ControllerCommand cmd;

  // DCM tracking (5.57)–(5.61): ξ = x + b ẋ (3.1) measured, F_leg,des from the plan's ξ_ref, v_ref.
  const Eigen::Vector3d dcm = s.com + constants_.b * s.com_velocity;
  cmd.dcm = dcm_tracking(ref.plan, s.com, dcm, o.dcm_gain, constants_);

  // Contact wrench maps (7.5) about each sole origin and, shifted, about the CoM: w_G = [m + (p_f − x) × f ; f].
  const Eigen::Matrix<double, 6, 16> AL = contact_wrench_map(s.left_foot.pose, corners_, o.friction);
  const Eigen::Matrix<double, 6, 16> AR = contact_wrench_map(s.right_foot.pose, corners_, o.friction);
  w.B.block(0, nj, nv, 16).noalias() = s.left_foot.jacobian.transpose() * AL;
  w.B.block(0, nj + 16, nv, 16).noalias() = s.right_foot.jacobian.transpose() * AR;

  // (7.9): M ν̇ + h = B u  ⇒  ν̇ = Q u + ν̇_MB with Q = M⁻¹B, ν̇_MB = −M⁻¹h.
  w.llt.compute(s.mass_matrix);
  if (w.llt.info() != Eigen::Success) throw std::logic_error("WholeBodyController: mass matrix not positive definite");
  w.Q = w.llt.solve(w.B);
  w.acc_free = -w.llt.solve(s.bias);

  w.D.setZero();
  int r = 0;
  // Centroidal momentum (7.13)–(7.15) in Newton–Euler form: ḣ_G = A_G ν̇ + Ȧ_G ν = Σ w_G + [0; m g], exact for the
  // whole body, so the task rows act on ρ alone. Linear: Σ f = F_leg,des (5.61); angular: Σ m_G = −k_L L (7.13).
  const double inv_m = 1.0 / mass_;
  for (int side = 0; side < 2; ++side) {
    const Eigen::Matrix<double, 6, 16>& A = side == 0 ? AL : AR;
    const Eigen::Vector3d lever = (side == 0 ? s.left_foot : s.right_foot).pose.translation() - s.com;
    w.D.block(r, nj + 16 * side, 3, 16) = inv_m * A.bottomRows<3>();
    w.D.block(r + 3, nj + 16 * side, 3, 16) = inv_m * (A.topRows<3>() + skew(lever) * A.bottomRows<3>());
  }
  w.d.segment<3>(r) = inv_m * cmd.dcm.leg_force;
  // While the plan runs, the running gain and weight: a flight keeps the L it took off with (Σ m_G = 0 in (7.13)),
  // and the torso then turns with it (WholeBodyControllerOptions::weight_momentum_angular_running).
  const bool running = ref.plan.gait == Gait::run;
  w.d.segment<3>(r + 3) =
      -inv_m * (running ? o.angular_momentum_gain_running : o.angular_momentum_gain) * s.angular_momentum;
  w.w.segment<3>(r).setConstant(o.weight_momentum_linear);
  w.w.segment<3>(r + 3).setConstant(running ? o.weight_momentum_angular_running : o.weight_momentum_angular);
  r += 6;

  // Feet (7.16)–(7.20): J ν̇ + J̇ν = a_des. In contact a_des = −k_d V (zero acceleration, damped); in swing the
  // plan's foot acceleration with PD feedback on position and on a level orientation at the planned yaw ψ (its
  // rate ψ̇ e_z and acceleration ψ̈ e_z fed forward).
  const std::array<const FrameState*, 2> feet = {&s.left_foot, &s.right_foot};
  const std::array<const FootState*, 2> foot_refs = {&ref.plan.left_foot, &ref.plan.right_foot};
  const std::array<double, 2> contact = {ref.left_contact, ref.right_contact};
  for (int side = 0; side < 2; ++side) {
    const FrameState& f = *feet[static_cast<std::size_t>(side)];
    const FootState& fr = *foot_refs[static_cast<std::size_t>(side)];
    Vector6d a;
    const bool stance = contact[static_cast<std::size_t>(side)] > 0.0;
    if (stance) {
      a = -o.stance_kd * f.velocity;
    } else {
      const Eigen::Vector3d target = swing_foot_target(s, side, fr);
      a.head<3>() = fr.yaw_acceleration * Eigen::Vector3d::UnitZ() - o.foot_kp * rotation_error(f.pose.linear(), fr.yaw) +
                    o.foot_kd * (fr.yaw_rate * Eigen::Vector3d::UnitZ() - f.velocity.head<3>());
      a.tail<3>() = fr.acceleration + o.foot_kd * (fr.velocity - f.velocity.tail<3>()) +
                    o.foot_kp * (target - f.pose.translation());
    }
    w.D.block(r, 0, 6, w.nu).noalias() = f.jacobian * w.Q;
    w.d.segment<6>(r) = a - f.bias_acceleration - f.jacobian * w.acc_free;
    w.w.segment<6>(r).setConstant(stance ? o.weight_stance_foot : o.weight_swing_foot);
    r += 6;
  }

  // Torso orientation: ω̇ = ψ̈_h e_z − k_p e_R + k_d (ψ̇_h e_z − ω), upright at the heading ψ_h (torso_heading()).
  const TorsoHeading h = torso_heading(ref.plan);  // also the arm swing's heading below
  {
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d alpha = h.acceleration * z - o.torso_kp * rotation_error(s.torso.pose.linear(), h.yaw) +
                                  o.torso_kd * (h.rate * z - s.torso.velocity.head<3>());
    // The rows in the heading frame, Rᵀ(ψ_h) ω̇ = Rᵀ(ψ_h) α: roll about the heading's forward axis, pitch about its
    // left one, yaw about z (unchanged by a rotation about z). With equal roll and pitch weights the cost is the
    // world-frame one, ‖Rᵀ x‖ = ‖x‖.
    const Eigen::Matrix3d to_heading = Eigen::AngleAxisd(h.yaw, z).toRotationMatrix().transpose();
    w.D.block(r, 0, 3, w.nu).noalias() = to_heading * (s.torso.jacobian.topRows<3>() * w.Q);
    w.d.segment<3>(r) =
        to_heading * (alpha - s.torso.bias_acceleration.head<3>() - s.torso.jacobian.topRows<3>() * w.acc_free);
    w.w.segment<3>(r) << o.weight_torso_roll, o.weight_torso, o.weight_torso_yaw;
    r += 3;
  }
  // Posture: q̈_j = k_p (q_ref − q) + k_d (q̇_ref − q̇), q_ref the posture plus the arm swing on the shoulder pitch
  // joints, ∓ k_arm d with d = (p_R − p_L) · ê_h (WholeBodyControllerOptions::arm_swing_gain), q̇_ref its rate
  // ∓ k_arm ḋ (ê_h's turning neglected: ψ̇_h d ≤ 0.2 rad/s · 0.4 m on the shipped turns), both zero past the limit.
  w.q_ref = posture_;
  w.qd_ref.setZero();
  if (o.arm_swing_gain > 0.0) {
    const Eigen::Vector3d e(std::cos(h.yaw), std::sin(h.yaw), 0.0);
    const double d = (ref.plan.right_foot.position - ref.plan.left_foot.position).dot(e);
    const double d_dot = (ref.plan.right_foot.velocity - ref.plan.left_foot.velocity).dot(e);
    const double swing = o.arm_swing_gain * d;
    const bool within = std::abs(swing) < o.arm_swing_limit;
    const double q = std::clamp(swing, -o.arm_swing_limit, o.arm_swing_limit), qd = within ? o.arm_swing_gain * d_dot : 0.0;
    w.q_ref(arm_swing_[0]) -= q;  // the left hand forward (−) as the right foot leads
    w.qd_ref(arm_swing_[0]) = -qd;
    w.q_ref(arm_swing_[1]) += q;
    w.qd_ref(arm_swing_[1]) = qd;
  }
  w.D.block(r, 0, nj, w.nu) = w.Q.bottomRows(nj);
  w.d.segment(r, nj) = o.posture_kp * (w.q_ref - s.joint_positions) + o.posture_kd * (w.qd_ref - s.joint_velocities) -
                       w.acc_free.tail(nj);
  w.w.segment(r, nj) = posture_weight_;
  r += nj;

  // Hands below the shoulders: h = z_hand − z_shoulder, ḣ = J_h ν with J_h = e_zᵀ(J_hand − J_shoulder)_v, and
  // ḧ = J_h ν̇ + (J̇ν)_hand,z − (J̇ν)_shoulder,z; the task ḧ = k_p (h_on − h) − k_d ḣ, weighted w σ² (the options).
  if (s.hands.size() != arms_ || s.shoulders.size() != arms_)
    throw std::invalid_argument("WholeBodyController: expected " + std::to_string(arms_) +
                                " hand and shoulder frames in the state, got " + std::to_string(s.hands.size()) +
                                " and " + std::to_string(s.shoulders.size()));
  for (std::size_t k = 0; k < arms_; ++k) {
    const FrameState &hand = s.hands[k], &shoulder = s.shoulders[k];
    const double h = hand.pose.translation().z() - shoulder.pose.translation().z();
    const double h_dot = hand.velocity(5) - shoulder.velocity(5);
    const double h_on = o.hand_height_limit - o.hand_height_band;
    const double sigma = std::clamp((h - h_on) / o.hand_height_band, 0.0, 1.0);
    w.hand_row = hand.jacobian.row(5) - shoulder.jacobian.row(5);  // into the workspace's row: no allocation
    w.D.row(r).noalias() = w.hand_row * w.Q;
    w.d(r) = o.hand_height_kp * (h_on - h) - o.hand_height_kd * h_dot -
             (hand.bias_acceleration(5) - shoulder.bias_acceleration(5)) - w.hand_row.dot(w.acc_free);
    w.w(r) = o.weight_hand_height * sigma * sigma;
    ++r;
  }

  // (7.21): H = Σ Dᵢᵀ Wᵢ Dᵢ + regularisation, g = −Σ Dᵢᵀ Wᵢ dᵢ.
  // With D̃ = W^{1/2} D, d̃ = W^{1/2} d: H = D̃ᵀD̃ and g = −D̃ᵀd̃. The solver reads only H's lower triangle, so the
  // symmetric rank update fills only that half (half the flops of the full product).
  w.sqrt_w = w.w.cwiseSqrt();
  w.Ds.noalias() = w.sqrt_w.asDiagonal() * w.D;
  w.ds = w.sqrt_w.cwiseProduct(w.d);
  w.H.setZero(w.nu, w.nu);
  w.H.selfadjointView<Eigen::Lower>().rankUpdate(w.Ds.transpose());
  w.g.noalias() = -(w.Ds.transpose() * w.ds);
  w.H.diagonal().head(nj).array() += o.weight_torque;
  w.H.diagonal().tail(32).array() += o.weight_contact;

  // Bounds: |τ| ≤ τ_max; 0 ≤ ρ ≤ s ρ_max with the contact scale s (fade-in/out, ch. 8; s = 0 in swing).
  if (std::isinf(o.torque_limit_scale)) {  // limits off (not ∞ · τ_max: a URDF effort of 0 would give NaN)
    w.lower.head(nj).setConstant(-std::numeric_limits<double>::infinity());
    w.upper.head(nj).setConstant(std::numeric_limits<double>::infinity());
  } else {
    w.lower.head(nj) = -o.torque_limit_scale * effort_;
    w.upper.head(nj) = o.torque_limit_scale * effort_;
  }
  // The upper body within its limits always (upper_body_torque_limit_scale), the legs as the option above says.
  if (std::isfinite(o.upper_body_torque_limit_scale))
    for (int j = 0; j < nj; ++j)
      if (upper_body_[static_cast<std::size_t>(j)]) {
        w.lower(j) = std::max(w.lower(j), -o.upper_body_torque_limit_scale * effort_(j));
        w.upper(j) = std::min(w.upper(j), o.upper_body_torque_limit_scale * effort_(j));
      }
  w.lower.tail(32).setZero();
  w.upper.segment(nj, 16).setConstant(std::clamp(ref.left_contact, 0.0, 1.0) * o.max_point_force);
  w.upper.segment(nj + 16, 16).setConstant(std::clamp(ref.right_contact, 0.0, 1.0) * o.max_point_force);

  const auto t0 = std::chrono::steady_clock::now();
  const BoxQpResult& sol = w.qp.solve(w.H, w.g, w.lower, w.upper);  // a reference: no allocation
  cmd.qp_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cmd.qp_status = sol.status;
  cmd.qp_iterations = sol.iterations;
  cmd.torques = sol.x.head(nj);
  cmd.contact_weights = sol.x.tail(32);
  cmd.left_force = AL.bottomRows<3>() * sol.x.segment(nj, 16);
  cmd.right_force = AR.bottomRows<3>() * sol.x.segment(nj + 16, 16);
  return cmd;
}

RecordedQp WholeBodyController::last_qp() const {
  RecordedQp q{ws_->H, ws_->g, ws_->lower, ws_->upper};
  q.hessian.triangularView<Eigen::StrictlyUpper>() = q.hessian.transpose();  // the full symmetric H
  return q;
}

}  // namespace walkrun
