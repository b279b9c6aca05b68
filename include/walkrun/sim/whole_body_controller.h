#pragma once
/// @file
/// The whole-body controller of thesis ch. 7: DCM tracking (5.57)–(5.61) gives the desired leg force; one
/// weighted least-squares QP (7.21) over u = [τ; ρ] (joint torques and friction-pyramid contact weights) tracks
/// the centroidal momentum (7.13)–(7.15), the feet (7.16)–(7.20), the torso orientation and a posture (Table 7.1)
/// subject to torque bounds and ρ ≥ 0. Pure Eigen: the simulator fills a RobotState each tick.
///
/// Generalized velocities ν (size n_ν = 6 + n_j) are [ω_base; v_base; q̇_joints] with the base's angular and linear
/// velocity in the world frame (Simbody's Free mobilizer), the joints in RobotModel order.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "walkrun/core/dcm_tracking.h"
#include "walkrun/core/plan.h"
#include "walkrun/sim/qp_solver.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/robot_state.h"

namespace walkrun {

/// The four contact points of a sole, in the sole-centre frame (m): corners of a length × width rectangle.
[[nodiscard]] std::array<Eigen::Vector3d, 4> sole_corners(double length, double width);

/// Contact wrench map (7.5) of one foot: the wrench [moment about the frame origin; force] (world) that
/// contact weights ρ (16, ≥ 0) produce through four points × a four-sided friction pyramid (7.4)–(7.7).
/// Generator k of point i is (±μ e_x or ±μ e_y + e_z)/√(1 + μ²) in the world frame (flat ground, normal z).
/// @param foot the sole-centre pose in world
/// @param corners the contact points in the sole frame
/// @param friction μ of the pyramid (inner approximation of the friction cone)
[[nodiscard]] Eigen::Matrix<double, 6, 16> contact_wrench_map(const Eigen::Isometry3d& foot,
                                                              const std::array<Eigen::Vector3d, 4>& corners,
                                                              double friction);

/// Gains and weights (Table 7.1). Weights multiply squared residuals in acceleration units (m/s², rad/s²);
/// the centroidal rows are divided by the mass first.
struct WholeBodyControllerOptions {
  /// k_ξ (1/s), (5.57). With weight_momentum_linear below, chosen on the fast route scenarios (issue 16): at 6/s and
  /// 3000 the 2.6 m/s walk–run–walk of corner.yaml tracked the DCM to 13.0 / 8.4 / 8.1 mm RMS (thesis ch. 8:
  /// 6.3 / 2.9 / 12.1), at 12/s and 10⁴ to 4.9 / 2.6 / 4.3 mm (over the plan), with the peak joint torques of thesis.yaml within 1 %
  /// (8/s: 7.6 / 5.4 / 6.7; 15/s overshoots in x: 9.6 mm). docs/simulation.md gives the measurements.
  double dcm_gain = 12.0;
  double angular_momentum_gain = 5.0;   ///< L̇_des = −k_L L (1/s), (7.13)
  double friction = 0.5;                ///< μ of the pyramid (the simulated contact has μ = 1)
  double max_point_force = 3000.0;      ///< upper bound of each ρ_k (N)
  double foot_kp = 4900.0, foot_kd = 140.0;    ///< swing foot PD (1/s², 1/s), (7.20): critically damped, 70 rad/s
  double stance_kd = 20.0;              ///< stance foot: ν̇_des = −k_d ν (1/s), damps residual sliding
  double torso_kp = 200.0, torso_kd = 30.0;    ///< torso orientation PD
  double posture_kp = 100.0, posture_kd = 20.0;  ///< joint posture PD
  /// On (Σf)/m − F_des/m: the primary task (DCM tracking). 10⁴ rather than 3000: the other tasks then bend the
  /// force less (corner.yaml at k_ξ = 10/s: DCM 7.0 → 5.0 mm RMS in x); 3·10⁴ gave no further gain (4.5 / 2.8 / 6.0).
  double weight_momentum_linear = 10000.0;
  double weight_momentum_angular = 10.0;  ///< on (Σ r × f)/m + k_L L/m
  /// k_L and the angular weight while the plan's gait is running (PlanSample::gait == run). A flight cannot change
  /// the whole-body angular momentum L, so the L a stance takes off with turns the torso through the flight: with the
  /// walking 5/s and 10, thesis.yaml's walk-to-run stance took off with L_y = 15.4 N m s and the torso pitched 31°
  /// forward in the flight after it, the hips then pulling it back with 759 N m (4.2 × their limit). At 10/s and
  /// 1000: L_y 10.0 N m s at that takeoff, 17.8° at most, the largest peak 2.92 × its limit (left knee), RMS DCM
  /// 1.6 / 0.5 / 3.5 mm (was 1.9 / 0.9 / 3.8). Higher weights trade the torso for L (10⁴: L_y 4.0 N m s at takeoff,
  /// but the torso counter-rotates against the swing leg in the stance itself: 23.2° and 4.14 ×); walking keeps 5/s
  /// and 10, which track better there (walk.yaml at 1000: DCM 0.8 mm RMS in x instead of 0.2). docs/simulation.md.
  double angular_momentum_gain_running = 10.0;   ///< k_L (1/s) while running
  double weight_momentum_angular_running = 1000.0;  ///< the angular rows' weight while running
  double weight_stance_foot = 100.0;   ///< stance foot ν̇ = −k_d ν (soft: the compliant contact is not rigid)
  double weight_swing_foot = 1000.0;  ///< a lagging swing foot lands late and costs the next stance its force
  /// The swing leg's reach (m): a swing foot's reference is pulled toward the hip until its ankle is within the leg's
  /// length, thigh + shank (|knee origin| + |ankle origin|, 0.8 m on toro.urdf) less this margin, from the hip (the
  /// thigh's origin, found from the measured sole and joint angles; swing_foot_target()). Where the plan's foot lies
  /// beyond, the knee is driven onto its straight stop and the foot, no longer level, strikes the ground (thesis.yaml
  /// pushed backward with 310 N for 0.1 s at 2.18 s: the trailing foot of the walk-to-run flight 0.4 m behind the hip,
  /// its toe on the floor with 2.4 kN, a fall at 4.4 s; docs/simulation.md, "The swing leg's reach"). 0.01 m: a knee
  /// bent 18° at the limit, 2 · 0.4 m · cos(9°) = 0.790 m. Infinite: no limit.
  double swing_reach_margin = 0.01;
  /// Torso orientation, its pitch row (roll: weight_torso_roll). 2 rather than 5 since the arms hold their posture
  /// within their limits (issue 17): the torso then takes the legs' reaction moments, and at 5 it held so hard that
  /// thesis.yaml's VRP error (the DCM law's correction) rose to 17.7 / 4.7 / 20.3 mm RMS, above the thesis' 12.6 /
  /// 5.8 / 24.1 mm; at 2: 10.7 / 3.7 / 17.1 mm with a heading error of 2.67° RMS (1 gave 8.1 / 3.2 / 15.5 mm and
  /// 3.80°). The torso's largest tilt hardly depends on it (thesis.yaml: 34.1° at 2, 31.9° at 5, 30.1° at 10;
  /// sim.json `torso_tilt_deg`). docs/simulation.md.
  double weight_torso = 2.0;
  /// … on its yaw row (the world-z angular acceleration): the heading is the route scenarios' (issue 16: ≤ 3° RMS on
  /// corner.yaml), and holding it does not bend the sagittal force the way holding the pitch does.
  double weight_torso_yaw = 5.0;
  /// … on its roll row (the angular acceleration about the heading's forward axis; the torso rows are taken in the
  /// heading frame, so weight_torso stays on the pitch row). The waist turns only in yaw, so the torso's roll is the
  /// pelvis's, and with the roll at weight_torso a sideways push rolled the pelvis into both hip rolls' ±0.5 rad
  /// range (the QP's hip strategy once the CoP sits on the sole's edge): thesis.yaml pushed outward with 230 N for
  /// 0.1 s at 1.82 s had both hip rolls at −0.47 … −0.54 rad from 2.1 to 2.6 s, 523 N m on the right one's stop and
  /// its motor at 4.39 × its 150 N m limit. See docs/simulation.md, "The torso's roll", for the choice of 50.
  double weight_torso_roll = 50.0;
  double weight_posture = 0.05;  ///< posture of the leg joints (those on the root-to-foot chains)
  /// Posture of every other joint (waist, arms). With the legs' 0.05 the arms served the torso and swing-foot
  /// tasks: on thesis.yaml shoulder pitch 460 N m and elbow 218 N m, the arms thrown above the head in running, and
  /// the waist yaw twisting 0.4 rad against the hips. At 1 (with upper_body_torque_limit_scale below) every
  /// shipped scenario's shoulder and elbow stay within their URDF limits and the DCM within the thesis' RMS values
  /// (docs/simulation.md); at 20 without the bounds the arms hold but the torso's yaw then comes from the hips.
  double weight_posture_upper_body = 1.0;
  double weight_torque = 1e-7;          ///< regularisation of τ (per (N m)²)
  double weight_contact = 1e-8;         ///< regularisation of ρ (per N²)
  /// Bounds |τ| ≤ scale · τ_max from the URDF. Default ∞ (no bounds): the thesis disabled the limits in its
  /// simulation because running loads exceed them (ch. 8); 1 enforces the URDF limits (`--torque-limits`).
  double torque_limit_scale = std::numeric_limits<double>::infinity();
  /// Bounds |τ| ≤ scale · τ_max on the upper body (the joints off the root-to-foot chains), always: the arms are
  /// what the QP reaches for first when the legs cannot do what the plan asks, and a motor that saturates there
  /// does not hold the robot up (issue 17). ∞ returns to the thesis' unbounded arms.
  double upper_body_torque_limit_scale = 1.0;
  /// Arm swing in counter-phase to the legs (issue 17, item 2): the shoulder pitch joints' posture references move
  /// by ∓ k_arm · d, d = (p_R − p_L) · ê_h the planned feet's fore-aft separation along the torso heading (m): the
  /// left arm forward as the right foot is ahead, and back with it. Its amplitude follows the gait's step length:
  /// 1.05 rad/m gives ±15° at thesis.yaml's 0.25 m walking steps, J. Perry's "total arc" of ≈ 30° per arm in
  /// walking (Gait Analysis, 1992, ch. 8, "Arm swing"; read in an OCR excerpt), and ±24° at its 0.4 m running steps,
  /// as arm swing grows with speed. 0 holds the arms still. Within ±arm_swing_limit (rad).
  double arm_swing_gain = 1.05;
  double arm_swing_limit = 0.5;
  /// The joints that swing: left arm's, then right arm's (positive = the hand backward, toro.urdf's +y axis).
  std::array<std::string, 2> arm_swing_joints = {"left_shoulder_pitch", "right_shoulder_pitch"};
  /// Hands below the shoulders (issue 17, item 2: the angular-momentum task must not buy its accuracy with flailing
  /// arms). Per hand, h = z_hand − z_shoulder (RobotState::hands, ::shoulders: link origins, world z, m) gets a
  /// one-sided task ḧ = k_p (h_on − h) − k_d ḣ, h_on = hand_height_limit − hand_height_band, weighted
  /// weight_hand_height · σ², σ = (h − h_on)/band clamped to [0, 1]: off while the hand hangs below h_on, full
  /// weight from the limit up. Unpushed, the shipped scenarios keep the hands ≥ 0.30 m below the shoulders
  /// (stepping-stones.yaml at its former running heights; at its present ones 0.41 m, corner.yaml 0.40 m, thesis.yaml
  /// 0.43 m; sim.json `max_hand_above_shoulder_m`), where it is off.
  /// hand_height_limit (m): where the task reaches full weight. Measured on thesis.yaml's two strongest survived
  /// running pushes before the carried shift (`--push 3.757,-450,0,0,0.1`, `--push 3.907,-580,0,0,0.1`; without the
  /// task the hands rose 0.44 and 0.47 m above the shoulders): with a band of 0.15 m, at −0.1 m and weight 100 they
  /// still rose 0.18 / 0.27 m (1000: 0.04 / 0.06), at −0.2 m and 1000 they stayed 0.10 / 0.07 m below, and 10⁴ fell
  /// in both (the legs' torques diverge); at −0.2 m with the 0.1 m band (the default, which leaves
  /// stepping-stones.yaml's unpushed walk alone) 0.05 / 0.02 m below. docs/simulation.md, "Hands below the shoulders".
  double hand_height_limit = -0.20;
  double hand_height_band = 0.10;    ///< (m, > 0) the ramp of the weight below the limit
  double weight_hand_height = 1000.0;
  double hand_height_kp = 100.0, hand_height_kd = 20.0;  ///< (1/s², 1/s): critically damped, 10 rad/s
  BoxQpOptions qp;
};

/// The reference of one tick: the plan sample and each foot's contact scale in [0, 1] (0 = no contact force
/// allowed, 1 = full; in between the linear fade of ch. 8).
/// The torso's reference heading (rad, rad/s, rad/s² about +z).
struct TorsoHeading {
  double yaw = 0.0, rate = 0.0, acceleration = 0.0;
};
/// The torso heading of a plan state: the mean of the two planned foot yaws (and of their rates and accelerations)
/// — the mean of the standing feet's yaws in support; in flight it turns with the feet toward their touchdown yaws.
[[nodiscard]] TorsoHeading torso_heading(const PlanSample& plan);

struct ControllerReference {
  PlanSample plan;
  double left_contact = 1.0;
  double right_contact = 1.0;
};

/// The controller's output at one tick.
struct ControllerCommand {
  Eigen::VectorXd torques;             ///< τ (n_j) (N m)
  Eigen::VectorXd contact_weights;     ///< ρ (32): left foot 16, right foot 16 (N)
  DcmTrackingCommand dcm;              ///< (5.59)–(5.61)
  Eigen::Vector3d left_force = Eigen::Vector3d::Zero();   ///< planned contact force of the left foot (N)
  Eigen::Vector3d right_force = Eigen::Vector3d::Zero();  ///< … of the right foot (N)
  BoxQpStatus qp_status = BoxQpStatus::optimal;
  int qp_iterations = 0;
  double qp_seconds = 0.0;   ///< wall time of the QP solve alone (s)
};

/// One QP as built at one tick, recorded for tests (7.21): min ½ uᵀHu + gᵀu, l ≤ u ≤ u_max (H full and symmetric).
struct RecordedQp {
  Eigen::MatrixXd hessian;
  Eigen::VectorXd gradient, lower, upper;
};

/// The ch. 7 controller. Holds the QP workspace (warm start), so one instance per simulated robot.
class WholeBodyController {
 public:
  /// @param model the robot (joint torque limits, mass)
  /// @param links the feet (joints on their root-to-foot chains are the legs, the others the upper body)
  /// @param corners contact points of each sole in its frame
  /// @param constants m, g, b of the plan that is tracked
  /// @param posture q_j reference (n_j) (rad)
  /// @param options gains and weights
  /// @throws std::invalid_argument if posture has the wrong size or a gain is not positive (the hand-height weight
  ///         and gains, weight_torso_roll: not negative and finite; the band: positive)
  WholeBodyController(const RobotModel& model, const RobotLinkNames& links, std::array<Eigen::Vector3d, 4> corners,
                      PlanConstants constants,
                      Eigen::VectorXd posture, WholeBodyControllerOptions options = {});
  ~WholeBodyController();
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  /// Computes u for one tick.
  /// @throws std::invalid_argument if the state has not one hand and one shoulder frame per RobotLinkNames::hands
  [[nodiscard]] ControllerCommand compute(const RobotState& state, const ControllerReference& reference);
  /// The position target of a swing foot (m, world), the reference `ref` within the leg's reach
  /// (WholeBodyControllerOptions::swing_reach_margin): where the planned ankle lies farther than thigh + shank −
  /// margin from the hip, the target moves along the hip-to-ankle line onto that sphere. The hip is the thigh's
  /// origin, found from the measured sole pose and joint angles of `state`.
  /// @param side 0 for the left foot, 1 for the right
  /// @throws std::invalid_argument for another side, or joint positions that are not the model's
  [[nodiscard]] Eigen::Vector3d swing_foot_target(const RobotState& state, int side, const FootState& ref) const;
  /// The hip of a leg (m, world): the origin of its knee's parent link (the thigh) in `state`, nullopt for a leg
  /// without a knee of RobotLinkNames::knees or a foot without a box.
  /// @throws std::invalid_argument as swing_foot_target()
  [[nodiscard]] std::optional<Eigen::Vector3d> hip_position(const RobotState& state, int side) const;
  /// The QP of the last compute() call.
  [[nodiscard]] RecordedQp last_qp() const;
  [[nodiscard]] const WholeBodyControllerOptions& options() const { return options_; }

 private:
  struct Workspace;
  WholeBodyControllerOptions options_;
  PlanConstants constants_;
  std::array<Eigen::Vector3d, 4> corners_;
  Eigen::VectorXd posture_, posture_weight_, effort_;
  std::vector<bool> upper_body_;  ///< per actuated joint: off the root-to-foot chains
  std::array<int, 2> arm_swing_ = {-1, -1};  ///< arm_swing_joints' indices among the actuated joints (−1: none)
  std::size_t arms_ = 0;  ///< hand–shoulder pairs (RobotLinkNames::hands): rows of the hand-height task
  double mass_ = 0.0;
  /// One joint of a leg below its hip: its actuated index (−1 for a fixed joint), origin and axis in its parent.
  struct LegJoint {
    int index = -1;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  };
  /// Each leg (left, right) from its hip to its sole, for swing_reach_margin: the joints from the knee to the foot
  /// link, the foot link's origin in its sole frame, the ankle centre in the sole frame (at zero angles of any joints
  /// below the ankle) and thigh + shank (m). Empty: no limit (a foot link without a box, or no knee of
  /// RobotLinkNames::knees on its chain).
  struct Leg {
    std::vector<LegJoint> below_hip;
    Eigen::Vector3d foot_in_sole = Eigen::Vector3d::Zero(), ankle_in_sole = Eigen::Vector3d::Zero();
    double length = 0.0;
  };
  std::array<Leg, 2> legs_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace walkrun
