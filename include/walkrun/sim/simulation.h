#pragma once
/// @file
/// The whole-body simulation of thesis ch. 8: a RobotModel as a Simbody multibody system with compliant sole
/// contact, driven at 1 kHz (zero-order hold) by the ch. 7 controller (whole_body_controller.h) tracking a Plan.
/// Simbody types stay inside sim/simulation.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "walkrun/core/plan.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/scenario.h"
#include "walkrun/core/step_adjust.h"
#include "walkrun/sim/contact.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/whole_body_controller.h"

namespace walkrun {

struct SimulationResult;
struct PoseFrame;

/// Options of a simulation run (plain struct, defaults are the shipped settings).
struct SimulationOptions {
  double control_period = 1e-3;        ///< controller tick (s), zero-order hold of the torques
  /// SemiExplicitEuler2Integrator accuracy. With the anchor friction (ContactParameters) the step is no longer the
  /// friction's: on thesis.yaml (open loop) 1e-2 takes 12 654 steps against 15 879 at 3e-3 and 14 257 at 5e-3, with
  /// the RMS DCM, CoM and VRP errors and the stance slip unchanged to 0.1 mm (docs/performance.md); 2e-2 took 11 866.
  double integrator_accuracy = 1e-2;
  double settle = 0.5;   ///< standing in the plan's start state before plan time 0 (s)
  double hold = 0.5;     ///< standing in the plan's end state after its end (s)
  /// Stop at this plan time instead of the plan end + hold (s); e.g. a standing test on the start state.
  std::optional<double> stop_time;
  double contact_fade = 0.01;   ///< linear fade-in/out of a foot's contact force bound around touchdown/lift-off (s)
  /// A swinging foot past half its swing that carries more than 50 N has landed (a floor higher than planned): it is
  /// in contact from then on, its force fading in over contact_fade, instead of driven on toward its planned foothold.
  bool early_touchdown = true;
  /// A sole more than 5 mm above or below its reference at lift-off (a floor higher or lower than planned) starts its
  /// swing from where it is: the reference takes over from the measured sole through FootBlend until the swing's apex,
  /// instead of the planned swing from the planned foothold pressing the foot into the floor it leaves.
  bool start_swings_at_sole = true;
  ContactParameters contact;
  /// The joints' mechanical stops at their URDF position ranges (`walkrun simulate --no-joint-stops` turns them off).
  JointStops joint_stops;
  /// Pushes on the torso's mass centre (start in plan time; `walkrun simulate --push T,FX,FY,FZ,DURATION`).
  std::vector<Push> pushes;
  /// Closed loop (issue 18, item 3), used when simulate() is given a Replanner: the reference is replanned from the
  /// measured CoM state at every touchdown of the plan and whenever the measured DCM is farther than this from the
  /// reference's (m). Replans stop `replan_stop_before_end` before the plan's end, where the last phase's system
  /// grows ill-conditioned as the time left to come to rest shrinks (docs/replanning.md).
  double replan_dcm_threshold = 0.01;
  double replan_stop_before_end = 0.5;  ///< (s)
  /// Step adjustment in the closed loop (issue 18, item 2; StepAdjuster): when set and the Replanner was built from a
  /// scenario, the landing footstep moves in every walking single support tick whose DCM error predicted at the
  /// touchdown exceeds the deadband (StepAdjuster::adjust), and in running after every replan whose focus of the
  /// next middle stance left its foothold (StepAdjuster::follow_focus). The simulation's own Replanner then moves to
  /// the adjusted footsteps (Replanner::move_footsteps; the caller's is never changed), the reference is replanned
  /// from the measured state, and the swinging foot's reference hands over to the new swing within 0.1 s
  /// (FootBlend). Unset: footsteps as planned. `walkrun simulate` sets it (the default closed loop).
  std::optional<StepAdjustmentOptions> step_adjustment;
  /// Mass error F (`--mass-error F`, > −1): the simulated robot's every link has mass × (1 + F) and inertia × (1 + F)
  /// (a uniformly denser or lighter link: its mass centre and shape unchanged), while the plan and the controller
  /// keep the nominal model — the controller's M, h and L are the nominal model's at the measured state.
  double mass_error = 0.0;
  /// Floors off the plan (`--floor-error K,DZ`): each footstep at most once, |dz| ≤ kMaxFloorError. When any is
  /// given every foothold stands on a stone (docs/simulation.md, "Disturbances").
  std::vector<FloorError> floor_errors;
  /// Measurement delay (s, `--delay S`): the controller at tick n reads the RobotState of tick n − S/control_period
  /// (before that, the first tick's); a multiple of control_period (delay_in_ticks()) in [0, kMaxDelay].
  double delay = 0.0;
  WholeBodyControllerOptions controller;
  /// Sole centre in each foot link's frame (m): the point the plan's foot trajectories and footholds refer to.
  /// Unset: the bottom-face centre of the feet's box geometry in the URDF (collision, else visual), the same for
  /// both feet; the shipped toro.urdf gives (0.02, 0, −0.10), its ankle 0.02 m behind and 0.10 m above the sole.
  std::optional<Eigen::Vector3d> sole_center;
  RobotLinkNames links;   ///< the feet, torso, knees and near-ground links in the URDF, by exact name
  double frame_period = 0.02;   ///< link poses recorded for rendering every … (s); 0 = none
  double max_wall_seconds = 1800.0;  ///< watchdog: abort (reported as a fall) after this wall time (s)
  int record_qp_every = 0;     ///< record the QP of every k-th tick (0 = none), at most record_qp_limit
  int record_qp_limit = 20;
  /// Called now and then with the fraction done in [0, 1] (e.g. a progress bar).
  std::function<void(double)> progress;
  /// Called on the simulating thread for every recorded frame (frame_period), right after it was appended to
  /// `run.frames`; `run` is the result so far (its robot, links, floor and stones are set). Lets a renderer draw the
  /// animation while the simulation runs (AnimationWriter, snapshots.h).
  std::function<void(const SimulationResult& run, const PoseFrame& frame)> on_frame;
};

/// One control tick (world frame, SI): reference and simulated CoM/DCM, reference and desired VRP, measured
/// contact force of each foot (sum over its contacts), the commanded joint torques.
struct SimulationTick {
  double t = 0.0;  ///< plan time (s)
  Eigen::Vector3d ref_com = Eigen::Vector3d::Zero(), sim_com = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_dcm = Eigen::Vector3d::Zero(), sim_dcm = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_vrp = Eigen::Vector3d::Zero(), des_vrp = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_force = Eigen::Vector3d::Zero(), right_force = Eigen::Vector3d::Zero();
  double ref_heading = 0.0;  ///< the controller's torso heading reference (rad; torso_heading())
  double sim_heading = 0.0;  ///< the simulated torso's yaw, atan2(R₁₀, R₀₀) of its orientation (rad)
  double torso_tilt = 0.0;   ///< the simulated torso's tilt from upright, acos(R₂₂) of its orientation (rad)
  /// The plan's gait at this tick (PlanSample::gait): `stand` in the hold and at a standing start or end.
  Gait gait = Gait::stand;
  Eigen::VectorXd torques;  ///< τ (n_j) (N m)
  Eigen::VectorXd joint_angles;  ///< q (n_j) (rad), the simulated joint positions, in the same order as torques
  /// The joint stops' torques (n_j, N m; zero inside the URDF ranges, and when SimulationOptions::joint_stops is off):
  /// what the robot's mechanical stops carried, beside the commanded `torques`.
  Eigen::VectorXd stop_torques;
  /// The highest hand's height above its shoulder (m), max over RobotLinkNames::hands of z_hand − z_shoulder of
  /// the link origins; −∞ when no hands are named. Negative: every hand below its shoulder.
  double hand_above_shoulder = -std::numeric_limits<double>::infinity();
};

/// The stance knee's flexion at one instant of the plan (issue 17): at the middle of each walking single support,
/// and at the peak measured vertical force of each running stance.
struct StanceKnee {
  double t = 0.0;          ///< plan time of the instant (s)
  bool running = false;    ///< a running stance (else a walking single support)
  std::string joint;       ///< the stance leg's knee (a RobotLinkNames::knees joint on the chain to its foot)
  double flexion = 0.0;    ///< its angle q (rad): 0 straight, positive bent (toro.urdf's knees range over [0, 2.3])
};

/// Link poses at one time, for rendering (links in RobotModel order).
struct PoseFrame {
  double t = 0.0;  ///< plan time (s)
  std::vector<Eigen::Isometry3d> links;
};

/// The result of a simulation run: immutable value.
struct SimulationResult {
  std::uint64_t scenario_hash = 0;        ///< the plan's scenario_content_hash (provenance of sim.csv / sim.json)
  RobotLinkNames links;                   ///< the names the run found the robot's parts by
  std::vector<std::string> joint_names;   ///< actuated joints in RobotModel order
  std::vector<double> torque_limits;      ///< their effort limits (N m)
  /// Their URDF position limits (rad), lower and upper: where the joint stops are (`joint_stops`), which let a joint
  /// past its bound only as far as the stop's compliance gives; SimulationSummary::max_beyond_joint_range reports how
  /// far the run went past them.
  std::vector<double> joint_lower, joint_upper;
  JointStops joint_stops;                 ///< the stops the run had (SimulationOptions::joint_stops)
  std::vector<SimulationTick> ticks;      ///< plan time ≥ 0 only
  double plan_duration = 0.0;             ///< the plan's duration (s): ticks after it are the hold
  std::vector<PoseFrame> frames;
  std::vector<GroundBox> stones;
  double floor_z = 0.0;                   ///< height of the floor half-space (m)
  bool fell = false;
  double fell_at = 0.0;      ///< plan time of the fall (s), when fell
  std::string fall_reason;   ///< why it counts as a fall
  double simulated_seconds = 0.0, wall_seconds = 0.0;
  std::vector<double> qp_seconds;    ///< per tick
  std::vector<double> tick_seconds;  ///< dynamics + controller per tick
  int qp_failures = 0;
  /// The integrator's work over the run (Simbody's counters): accepted steps, realizations of the equations of
  /// motion (every attempt and error estimate), rejected steps (error-test failures).
  long long integrator_steps = 0, integrator_realizations = 0, integrator_error_test_failures = 0;
  /// The largest horizontal distance a sole moved while it carried a stance (m): from the first tick of a stance
  /// (the plan's contact scale 1 and a measured normal force above 50 N) to its last — the friction model's creep
  /// (ContactParameters::transition_velocity) and any slipping.
  double max_stance_slip = 0.0;
  std::vector<RecordedQp> qps;
  double standing_com_height = 0.0;  ///< initial CoM height above the soles (m)
  /// The robot's mass the plan was made with (kg; PlanConstants::mass, the scenario's robot.mass, which
  /// check_robot_matches_plan() holds within 1 % of the URDF's total mass); 0 for a result not made by simulate().
  double robot_mass = 0.0;
  std::vector<StanceKnee> stance_knees;  ///< every walking single support and running stance the run reached
  std::vector<Push> pushes;              ///< the pushes applied (SimulationOptions::pushes, plan time)
  std::vector<double> replans;           ///< plan times of the replans (closed loop), in order
  int replan_failures = 0;               ///< replans the Replanner refused (PlanningError): the reference was kept
  /// One footstep moved by the closed loop's step adjustment.
  struct StepShift {
    double t = 0.0;                  ///< plan time of the adjustment (s)
    std::size_t sequence = 0, footstep = 0;  ///< which footstep (Scenario::sequences indices)
    /// From its nominal position as carried so far (m, world x/y; StepAdjuster::carry moves the later footsteps'
    /// nominal positions by a landed footstep's shift).
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    bool clamped = false;            ///< a kinematic limit cut it (StepAdjustment::clamped)
  };
  std::vector<StepShift> step_shifts;  ///< in time order
  /// The landed walking footsteps whose shift the later footsteps took over (StepAdjuster::carry): t its touchdown's
  /// tick, shift the landed footstep's, `clamped` false.
  std::vector<StepShift> carried_shifts;
  /// One swing or running stance retimed by the closed loop's step timing (StepAdjuster::adapt_timing,
  /// adapt_stance_timing).
  struct StepRetime {
    double t = 0.0;                          ///< plan time of the retime (s)
    std::size_t sequence = 0, footstep = 0;  ///< the footstep the swing lands on (Scenario::sequences indices)
    double previous_touchdown = 0.0;         ///< its touchdown before (plan time, s)
    double touchdown = 0.0;                  ///< after (plan time, s); every later event moves by the difference
    /// A running stance's T_s before and after (s; its touchdown stays, its end and every later event move by the
    /// difference); both 0 for a swing.
    double previous_stance = 0.0, stance = 0.0;
  };
  std::vector<StepRetime> step_timings;  ///< in time order
  int early_touchdowns = 0;  ///< feet that landed before their planned touchdown (SimulationOptions::early_touchdown)
  /// How the reference was made: "open_loop" (simulate(model, plan, …)), "replan" (with a Replanner, footsteps as
  /// planned) or "replan_step_adjust" (with SimulationOptions::step_adjustment).
  std::string control = "open_loop";
  double mass_error = 0.0;               ///< SimulationOptions::mass_error applied
  std::vector<FloorError> floor_errors;  ///< SimulationOptions::floor_errors applied
  double delay = 0.0;                    ///< SimulationOptions::delay applied (s)
  std::vector<Eigen::Vector3d> settle_com;  ///< CoM at each tick while settling (plan time < 0) (m)
  [[nodiscard]] double realtime_factor() const { return wall_seconds > 0 ? simulated_seconds / wall_seconds : 0.0; }
};

/// The largest floor error (m): StoneContact (sim/simbody_world.cpp) ignores penetrations beyond a stone's 5 cm top
/// layer, so a sole moving sideways onto a top raised by more could pass into the stone instead of hitting it.
constexpr double kMaxFloorError = 0.05;
/// The longest measurement delay (s): the delay line holds delay / control_period RobotStates (≈ 12 kB each for the
/// shipped Toro: M is 31 × 31), 12 MB at 1 s and 1 kHz — three orders beyond a real robot's milliseconds.
constexpr double kMaxDelay = 1.0;

/// The ground a run stands on (world frame, m).
struct SimulationGround {
  double floor_z = 0.0;            ///< the floor half-space's top
  std::vector<GroundBox> stones;   ///< stepping stones on it
};

/// The ground of a plan and its floor errors. Every foothold on z = 0 and no floor error: the floor at 0, no stones
/// (the thesis' flat ground). Else (thesis Fig. 6.8) every foothold — the two start ones and each touchdown's —
/// gets a stone, its top at the foothold's height plus its floor error, its footprint the sole plus 3 cm on each
/// side, and the floor goes 10 cm below the lowest top. Footholds at the same place and height share a stone, except
/// one with a floor error: its stone is its own, and between it and every other foothold the gap from a sole to the
/// other's sole corners is split in half, margin and clearance (the highest top under a corner is the one it stands
/// on), each at least 1 cm (how far a standing sole strays from its foothold).
/// @throws std::invalid_argument for a footstep outside 1 … plan_touchdowns(plan).size(), one given twice, |dz| >
///         kMaxFloorError or not finite, or a footstep with a floor error whose sole and another foothold's corners
///         (or whose corners and another foothold's sole) are less than 2 cm apart — at the same place one floor
///         cannot be at two heights
[[nodiscard]] SimulationGround simulation_ground(const Plan& plan, const std::vector<FloorError>& floor_errors = {});

/// A delay as a whole number of control ticks: delay / control_period when that is within 1e-9 of an integer
/// (relative: decimal inputs such as 0.003 / 0.001 are integers only to rounding) and ≥ 0; nullopt otherwise (also
/// for a non-finite or non-positive period).
[[nodiscard]] std::optional<long long> delay_in_ticks(double delay, double control_period);

/// Checks that the plan was made for the simulated robot: the scenario's robot.mass within 1 % of the URDF's total
/// mass, robot.foot.length and width within 1 % of the feet's box geometry.
/// @throws std::invalid_argument naming the scenario field and both values
void check_robot_matches_plan(const RobotModel& model, const RobotLinkNames& names, const PlanConstants& constants);

/// Simulates the robot following the plan from standing to standing.
/// The robot starts in the plan's start state (legs by inverse kinematics, arms at the posture), stands
/// `settle` s, follows the plan and stands `hold` s more. A fall (CoM below 60 % of its standing height, a body
/// other than a foot near the ground, a diverging state or the watchdog) ends the run and is reported, never thrown.
/// @param model the robot (needs links left_foot and right_foot)
/// @param plan the reference, with the sole size it was planned for (footholds above/below the floor become stones)
/// @throws std::invalid_argument for inconsistent options (also a mass error ≤ −1 or not finite, a floor error on
///         a footstep that is not the plan's, twice, beyond kMaxFloorError or on a stone another foothold's sole
///         reaches, a delay that is not a multiple of the control period in [0, kMaxDelay]), feet without a sole (no
///         box geometry and no sole_center) or a start state the legs cannot reach
[[nodiscard]] SimulationResult simulate(const RobotModel& model, const Plan& plan,
                                        const SimulationOptions& options = {});

/// As simulate(model, replanner.nominal(), options), in closed loop: the reference is replanned from the measured
/// CoM position and velocity (Replanner::replan) at every touchdown and whenever the DCM error exceeds
/// SimulationOptions::replan_dcm_threshold (issue 18, item 3). The replanner is reset first and left at its last replan.
/// @throws as simulate()
[[nodiscard]] SimulationResult simulate(const RobotModel& model, Replanner& replanner,
                                        const SimulationOptions& options = {});

}  // namespace walkrun
