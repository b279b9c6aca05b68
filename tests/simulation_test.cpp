// The whole-body simulation (thesis ch. 7–8): standing, walking with the torque limits,
// the thesis walk–run–walk scenario against the thesis' tracking errors, QPs recorded from the simulation against
// Ipopt, and what happens when the robot cannot follow.
#include <boost/test/unit_test.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <iomanip>
#include <random>
#include <sstream>

#include "test_support.h"
#include "walkrun/core/provenance.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/sim/qp_solver.h"
#include "walkrun/sim/robot_model.h"
#include "walkrun/sim/sim_output.h"
#include "walkrun/sim/simulation.h"
#include "walkrun/sim/whole_body_controller.h"
#include "walkrun/verify/ipopt_qp.h"
#include "../sim/simbody_world.h"  // private to walkrun::sim: the exception-safety test of its event handler

using namespace walkrun;

namespace {

Scenario scenario(const std::string& name) { return load_scenario(std::string(WALKRUN_SCENARIO_DIR) + "/" + name); }

// Thesis ch. 8 RMS tracking errors (mm, x/y/z): the targets of issue 8.
const Eigen::Vector3d kThesisDcm(6.3, 2.9, 12.1), kThesisCom(4.8, 2.1, 10.0), kThesisVrp(12.6, 5.8, 24.1);

/// Every RMS error (mm, per axis) at most the thesis' ch. 8 value.
void check_within_thesis_errors(const SimulationSummary& sum) {
  for (int i = 0; i < 3; ++i) {
    BOOST_TEST(sum.rms_dcm_mm(i) <= kThesisDcm(i));
    BOOST_TEST(sum.rms_com_mm(i) <= kThesisCom(i));
    BOOST_TEST(sum.rms_vrp_mm(i) <= kThesisVrp(i));
  }
}

/// A world for the shipped toro.urdf: its 0.22 × 0.10 m soles, their centre 0.02 m ahead of and 0.10 m below the
/// ankle (sole_from_urdf's value for it), everything else the WorldSetup defaults.
detail::WorldSetup toro_world_setup() {
  detail::WorldSetup setup;
  setup.corners = sole_corners(0.22, 0.10);
  setup.sole_center = Eigen::Vector3d(0.02, 0.0, -0.10);
  return setup;
}

/// Per actuated joint (RobotModel order): whether it lies on a root-to-foot chain (a leg joint).
std::vector<bool> leg_joints(const RobotModel& model) {
  std::vector<bool> leg(static_cast<std::size_t>(model.actuated_joints()), false);
  const std::vector<const RobotJoint*> actuated = model.actuated();
  for (const char* foot : {"left_foot", "right_foot"})
    for (const RobotJoint* j : joint_chain(model, foot))
      if (const auto a = std::find(actuated.begin(), actuated.end(), j); a != actuated.end())
        leg[static_cast<std::size_t>(a - actuated.begin())] = true;
  return leg;
}

/// The index of the actuated joint `name` in `r` (RobotModel order); fails the test when the run has none.
std::size_t joint_index(const SimulationResult& r, const std::string& name) {
  const auto j = static_cast<std::size_t>(std::find(r.joint_names.begin(), r.joint_names.end(), name) -
                                          r.joint_names.begin());
  BOOST_TEST_REQUIRE(j < r.joint_names.size(), name);
  return j;
}

}  // namespace

BOOST_AUTO_TEST_CASE(standing_three_seconds_drifts_less_than_a_millimetre) {
  const Scenario s = scenario("walk.yaml");
  const Plan plan = make_plan(s);
  SimulationOptions o;
  o.settle = 3.5;  // 0.5 s to load the contacts (sphere compression ≈ 0.5 mm), then 3 s of standing measured
  o.stop_time = 0.0;
  const SimulationResult r = simulate(load_robot_model(toro_urdf_path()), plan, o);
  BOOST_TEST(!r.fell);
  BOOST_REQUIRE(r.settle_com.size() > 3000);
  const Eigen::Vector3d c0 = r.settle_com[500];  // t = 0.5 s at 1 kHz
  double drift = 0.0;
  for (std::size_t i = 500; i < r.settle_com.size(); ++i) drift = std::max(drift, (r.settle_com[i] - c0).norm());
  BOOST_TEST_MESSAGE("standing CoM drift over 3 s: " << drift * 1e3 << " mm");
  BOOST_TEST(drift < 1e-3);  // issue 8's bound
}

BOOST_AUTO_TEST_CASE(walk_with_torque_limits_tracks_and_records_qps_that_match_ipopt) {
  const Scenario s = scenario("walk.yaml");
  const Plan plan = make_plan(s);
  SimulationOptions o;
  o.controller.torque_limit_scale = 1.0;  // the URDF limits enforced
  o.record_qp_every = 250;
  o.record_qp_limit = 24;
  const SimulationResult r = simulate(load_robot_model(toro_urdf_path()), plan, o);
  BOOST_TEST(!r.fell, r.fall_reason);
  BOOST_TEST(r.qp_failures == 0);
  const SimulationSummary sum = summarize(r);
  BOOST_TEST_MESSAGE("walk RMS DCM " << sum.rms_dcm_mm.transpose() << " CoM " << sum.rms_com_mm.transpose()
                                     << " VRP " << sum.rms_vrp_mm.transpose() << " mm");
  // Walking alone must do at least as well as the thesis did over its whole walk–run–walk scenario.
  check_within_thesis_errors(sum);
  // The active-set QP keeps every iterate inside its bounds exactly; 1e-9 N m is margin for the rounding of the
  // bound itself (scale · limit).
  for (std::size_t j = 0; j < r.joint_names.size(); ++j) BOOST_TEST(sum.peak_torque[j] <= r.torque_limits[j] + 1e-9);
  // The QPs of the simulation: the production solver is exact to its optimality conditions and agrees with Ipopt.
  BOOST_REQUIRE(r.qps.size() >= 20);
  for (const RecordedQp& q : r.qps) {
    BoxQpSolver solver(static_cast<int>(q.gradient.size()));
    const BoxQpResult mine = solver.solve(q.hessian, q.gradient, q.lower, q.upper);
    BOOST_TEST((mine.status == BoxQpStatus::optimal));
    BOOST_TEST(box_qp_kkt_residual(q.hessian, q.gradient, q.lower, q.upper, mine.x) <= 1e-10);  // issue 8's bound
    const auto ref = solve_box_qp_ipopt(q.hessian, q.gradient, q.lower, q.upper, 1e-12);
    const double f = 0.5 * mine.x.dot(q.hessian * mine.x) + q.gradient.dot(mine.x);
    // Issue 8's bound: objectives within 1e-9 relative (Ipopt at tol 1e-12 on a problem with cond(H) ≤ 1e10).
    BOOST_TEST(std::abs(f - ref.objective) <= 1e-9 * std::max(1.0, std::abs(ref.objective)),
               "walkrun " << std::setprecision(17) << f << ", Ipopt " << ref.objective << " (" << ref.status
                          << "), KKT residual of walkrun's " << box_qp_kkt_residual(q.hessian, q.gradient, q.lower, q.upper, mine.x)
                          << ", of Ipopt's "
                          << box_qp_kkt_residual(q.hessian, q.gradient, q.lower, q.upper, ref.x) << ", f(Ipopt's x) "
                          << 0.5 * ref.x.dot(q.hessian * ref.x) + q.gradient.dot(ref.x) << ", bound violation "
                          << std::max((q.lower - ref.x).maxCoeff(), (ref.x - q.upper).maxCoeff()));
  }
}

BOOST_AUTO_TEST_CASE(thesis_scenario_from_standing_to_standing_within_the_thesis_errors) {
  const Scenario s = scenario("thesis.yaml");
  const Plan plan = make_plan(s);
  const SimulationOptions o;  // the defaults: torque limits off as in the thesis (ch. 8)
  const SimulationResult r = simulate(load_robot_model(toro_urdf_path()), plan, o);
  BOOST_TEST(!r.fell, r.fall_reason);
  BOOST_TEST(r.ticks.back().t >= plan.duration());
  const SimulationSummary sum = summarize(r);
  BOOST_TEST_MESSAGE("thesis RMS DCM " << sum.rms_dcm_mm.transpose() << " CoM " << sum.rms_com_mm.transpose()
                                       << " VRP " << sum.rms_vrp_mm.transpose() << " mm");
  check_within_thesis_errors(sum);
  // The CSV has the exact header and one row per tick.
  std::ostringstream csv;
  write_simulation_csv(csv, r);
  const std::string text = csv.str();
  BOOST_TEST(text.rfind("t,ref_com_x,ref_com_y,ref_com_z,sim_com_x,sim_com_y,sim_com_z,ref_dcm_x,ref_dcm_y,"
                        "ref_dcm_z,sim_dcm_x,sim_dcm_y,sim_dcm_z,ref_vrp_x,ref_vrp_y,ref_vrp_z,des_vrp_x,des_vrp_y,"
                        "des_vrp_z,lfoot_fx,lfoot_fy,lfoot_fz,rfoot_fx,rfoot_fy,rfoot_fz,tau_",
                        0) == 0);
  for (const std::string& j : r.joint_names) BOOST_TEST(text.substr(0, text.find('\n')).find(",tau_" + j) != std::string::npos);
  // The header, one row per tick, and the provenance line naming the plan's scenario.
  BOOST_TEST(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) == r.ticks.size() + 2);
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  BOOST_TEST(parse_provenance_comment(last.substr(0, last.size() - 1)).value().scenario_hash ==
             plan.constants().scenario_hash);
}

BOOST_AUTO_TEST_CASE(a_plan_the_robot_cannot_follow_is_a_fall_not_a_crash) {
  const Scenario s = scenario("walk.yaml");
  const Plan plan = make_plan(s);
  SimulationOptions o;
  o.controller.torque_limit_scale = 0.05;  // 5 % of the URDF limits: the knees cannot carry the body
  const SimulationResult r = simulate(load_robot_model(toro_urdf_path()), plan, o);
  BOOST_TEST(r.fell);
  BOOST_TEST(!r.fall_reason.empty());
  BOOST_TEST(r.fell_at < plan.duration());
}

BOOST_AUTO_TEST_CASE(stone_tops_and_the_anchor_floor_carry_the_soles_like_simbodys_floor) {
  // Both scenarios start standing at (0, ±0.1, 0) with the CoM at 0.85 m: on the floor half-space (walk.yaml) and
  // on stones (stepping-stones.yaml, whose footholds are off the floor). After 0.5 s of settling the soles must have
  // sunk equally far into Simbody's compliant floor (the Stribeck friction's contact subsystem), into walkrun's
  // stone tops and into walkrun's own floor (the anchor friction's force element, which carries the floor too).
  // That holds only if both of walkrun's normal laws are Simbody's Hertz law with the same effective stiffness (a
  // √2 stiffer law sinks 0.1 mm less).
  const RobotModel robot = load_robot_model(toro_urdf_path());
  SimulationOptions o;
  o.stop_time = 0.01;  // the first recorded frame is at plan time 0
  const auto sunk = [&](const char* name, ContactParameters::Friction friction) {
    o.contact.friction = friction;
    const SimulationResult r = simulate(robot, make_plan(scenario(name)), o);
    BOOST_REQUIRE(!r.frames.empty());
    BOOST_TEST(r.stones.empty() == (std::string(name) == "walk.yaml"));
    return r.frames.front().links[static_cast<std::size_t>(&robot.link("left_foot") - robot.links.data())]
        .translation()
        .z();
  };
  using F = ContactParameters::Friction;
  const double simbody_floor = sunk("walk.yaml", F::stribeck), stone = sunk("stepping-stones.yaml", F::stribeck),
               own_floor = sunk("walk.yaml", F::anchor);
  BOOST_TEST_MESSAGE("left foot link height: Simbody's floor " << simbody_floor << " m, stone " << stone
                                                               << " m, walkrun's floor " << own_floor << " m");
  // 1 µm: the settled sinking is ≈ 0.5 mm; the runs differ only in the contact law (and the lowered floor). The
  // friction laws differ too, but a foot standing still carries no tangential force to speak of.
  BOOST_TEST(std::abs(simbody_floor - stone) < 1e-6);
  BOOST_TEST(std::abs(simbody_floor - own_floor) < 1e-6);
}

BOOST_AUTO_TEST_CASE(the_anchor_friction_holds_a_stance_foot_where_the_stribeck_law_lets_it_creep) {
  // walk.yaml, measured from the sole poses (SimulationResult::max_stance_slip, not from the contact forces): with
  // the anchor friction a carrying sole moves only by its anchors' elastic stretch, |f_t| / k_t per corner within
  // the static cone μ_s f_n. Its bound: the whole weight on one corner, μ_s m g / k_t = 1.0 · 777 N / 1e6 N/m =
  // 0.78 mm, unless a corner slid. The Stribeck law's regularised friction creeps at ≈ v_t (|f_t|/f_n)/μ_s under
  // any tangential load: ≈ 9 mm over a stance here (measured).
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const Plan plan = make_plan(scenario("walk.yaml"));
  SimulationOptions o;
  o.frame_period = 0.0;
  const SimulationResult anchored = simulate(robot, plan, o);
  BOOST_TEST(!anchored.fell, anchored.fall_reason);
  const double bound = o.contact.static_friction * robot.total_mass() * 9.81 / o.contact.anchor_stiffness;
  BOOST_TEST_MESSAGE("stance slip: anchor " << 1e3 * anchored.max_stance_slip << " mm (bound " << 1e3 * bound << " mm)");
  BOOST_TEST(anchored.max_stance_slip < bound);
  // The check can fail: the Stribeck law's creep is far beyond it.
  o.contact.friction = ContactParameters::Friction::stribeck;
  const SimulationResult creeping = simulate(robot, plan, o);
  BOOST_TEST_MESSAGE("stance slip: Stribeck " << 1e3 * creeping.max_stance_slip << " mm");
  BOOST_TEST(creeping.max_stance_slip > 5.0 * bound);
}

BOOST_AUTO_TEST_CASE(bad_options_are_rejected) {
  const Scenario s = scenario("walk.yaml");
  const Plan plan = make_plan(s);
  SimulationOptions o;
  o.control_period = 0.0;
  BOOST_CHECK_THROW((void)simulate(load_robot_model(toro_urdf_path()), plan, o), std::invalid_argument);
  // Pushes: a negative start, a duration of 0, a non-finite force.
  for (const Push& bad : {Push{-0.1, 0.1, Eigen::Vector3d(100, 0, 0)}, Push{1.0, 0.0, Eigen::Vector3d(100, 0, 0)},
                          Push{1.0, 0.1, Eigen::Vector3d(std::nan(""), 0, 0)}}) {
    SimulationOptions p;
    p.pushes = {bad};
    BOOST_CHECK_THROW((void)simulate(load_robot_model(toro_urdf_path()), plan, p), std::invalid_argument);
  }
}

BOOST_AUTO_TEST_CASE(a_scenario_robot_that_is_not_the_urdfs_is_rejected_naming_both_values) {
  // The DCM law would use one mass, the QP and the dynamics the other: beyond 1 % they are two robots.
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const auto message = [&](void (*edit)(Scenario&)) {
    Scenario s = scenario("walk.yaml");
    edit(s);
    try {
      (void)simulate(robot, make_plan(s), SimulationOptions{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  BOOST_TEST(message([](Scenario& s) { s.robot.mass = 60.0; }) ==
             "simulate: robot.mass: expected the URDF's total mass 79.2 kg within 1 %, got 60 kg");
  BOOST_TEST(message([](Scenario& s) { s.robot.foot_length = 0.25; }) ==
             "simulate: robot.foot.length: expected the URDF's left_foot box 0.22 m within 1 %, got 0.25 m");
  BOOST_TEST(message([](Scenario& s) { s.robot.foot_width = 0.12; }) ==
             "simulate: robot.foot.width: expected the URDF's left_foot box 0.1 m within 1 %, got 0.12 m");
  // Within 1 %: 79.9 kg against 79.2 (0.9 %) passes this check (the run itself is stopped at once).
  SimulationOptions o;
  o.stop_time = 0.0;
  o.settle = 0.01;
  o.hold = 0.0;
  o.frame_period = 0.0;
  Scenario s = scenario("walk.yaml");
  s.robot.mass = 79.9;
  BOOST_CHECK_NO_THROW((void)simulate(robot, make_plan(s), o));
}

BOOST_AUTO_TEST_CASE(robot_parts_are_found_by_their_exact_names) {
  const RobotModel robot = load_robot_model(toro_urdf_path());
  RobotLinkNames names;
  BOOST_CHECK_NO_THROW(check_link_names(robot, names));
  const auto message = [&](void (*edit)(RobotLinkNames&)) {
    RobotLinkNames n;
    edit(n);
    try {
      check_link_names(robot, n);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // "tors" is a substring of "torso": the former substring search would have found it.
  BOOST_TEST(message([](RobotLinkNames& n) { n.torso = "tors"; }).rfind(
                 "robot model: expected a link named tors (torso), got none among pelvis, left_hip_yaw_link,", 0) == 0);
  BOOST_TEST(message([](RobotLinkNames& n) { n.knees = {"knee"}; }).rfind(
                 "robot model: expected a revolute joint named knee (knees), got none among left_hip_yaw,", 0) == 0);
  BOOST_TEST(message([](RobotLinkNames& n) { n.left_foot = "l_sole"; }).find("l_sole (left_foot)") != std::string::npos);
  // simulate() checks them before anything else.
  SimulationOptions o;
  o.links.torso = "chest";
  BOOST_CHECK_THROW((void)simulate(robot, make_plan(scenario("walk.yaml")), o), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_controller_that_throws_leaves_the_world_as_it_was) {
  // ControlHandler::apply swaps the integrator's state into the world for reading; a throw between the swaps left
  // the world holding the integrator's advanced state (issue 15). Now the world is as before run(): the robot,
  // falling with zero torques, had moved ≈ ½g(2 ms)² = 2e-5 m by the third tick, where the controller throws.
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const detail::WorldSetup setup = toro_world_setup();
  detail::SimbodyWorld world(robot, setup);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 1.2;  // in the air: nothing but gravity acts
  world.set_configuration(base, Eigen::VectorXd::Zero(robot.actuated_joints()));
  const Eigen::Vector3d before = world.center_of_mass();
  int calls = 0;
  const auto throwing = [&](const RobotState&, const detail::WorldMeasurements&, Eigen::VectorXd&) {
    if (++calls == 3) throw std::runtime_error("controller failure");
    return true;
  };
  BOOST_CHECK_THROW((void)world.run(0.01, throwing), std::exception);
  BOOST_TEST(calls == 3);
  BOOST_TEST((world.center_of_mass() - before).norm() == 0.0);
  // And the world still runs: 2 ms of free fall from the same state.
  int ticks = 0;
  BOOST_TEST(world.run(0.002, [&](const RobotState&, const detail::WorldMeasurements&, Eigen::VectorXd&) {
    ++ticks;
    return true;
  }) == 0.002);
  BOOST_TEST(ticks >= 2);
  BOOST_TEST(world.center_of_mass().z() < before.z());
}

BOOST_AUTO_TEST_CASE(a_knee_driven_past_its_range_comes_to_rest_on_its_stop) {
  // Weightless, in the air: the left knee is driven by a constant −τ₀ toward and past its URDF lower limit (0,
  // straight) while a PD holds every other joint. At rest on the stop, the joint's equation of motion leaves the stop
  // carrying exactly what the motor commands, τ_stop = +τ₀ — a balance that shares nothing with the stop's law — and
  // the law τ = −k x (1 + d q̇) at q̇ = 0 puts the knee x = −τ₀/k past its bound. Without stops the same torque turns
  // the knee far past it (the failing case).
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const int nj = robot.actuated_joints();
  const std::vector<const RobotJoint*> actuated = robot.actuated();
  const auto knee = static_cast<Eigen::Index>(
      std::find_if(actuated.begin(), actuated.end(), [](const RobotJoint* j) { return j->name == "left_knee"; }) -
      actuated.begin());
  BOOST_TEST_REQUIRE(knee < nj);
  const double tau0 = 100.0;  // N m, below the knee's URDF effort of 180
  const auto drive = [&](bool stops) {
    detail::WorldSetup setup = toro_world_setup();
    setup.gravity = 0.0;
    setup.joint_stops.enabled = stops;
    detail::SimbodyWorld world(robot, setup);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = 1.2;  // in the air, clear of the floor
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(nj);
    q0(knee) = 0.3;
    world.set_configuration(base, q0);
    std::pair<double, double> last{0.0, 0.0};  // knee angle (rad), stop torque (N m) at the last tick
    (void)world.run(1.0, [&](const RobotState& s, const detail::WorldMeasurements& m, Eigen::VectorXd& tau) {
      // Hold the others at 0 by a PD scaled by each joint's own inertia M_jj (ω = 30 rad/s, ζ = 1): ω · 1 ms ≪ 1,
      // so the 1 ms hold stays stable down to the wrists.
      const Eigen::VectorXd inertia = s.mass_matrix.diagonal().tail(nj);
      tau = -inertia.cwiseProduct(900.0 * s.joint_positions + 60.0 * s.joint_velocities);
      tau(knee) = -tau0;
      last = {s.joint_positions(knee), m.stop_torques(knee)};
      return true;
    });
    return last;
  };
  const auto [q_stop, tau_stop] = drive(true);
  const double k = JointStops{}.stiffness;
  BOOST_TEST_MESSAGE(std::setprecision(12) << "with stops: knee " << q_stop << " rad, stop torque " << tau_stop << " N m");
  // The knee settles on the stop within 1 s: its mode √(k/I) ≈ 200 rad/s is damped by k x d ≈ 100 N m s/rad (ζ ≈ 1),
  // so 1e-3 of τ₀ and of x is left at most (measured: below 1e-6).
  BOOST_TEST(std::abs(tau_stop - tau0) <= 1e-3 * tau0);
  BOOST_TEST(std::abs(q_stop - (-tau0 / k)) <= 1e-3 * tau0 / k);
  const auto [q_free, tau_free] = drive(false);
  BOOST_TEST_MESSAGE("without stops: knee " << q_free << " rad");
  BOOST_TEST(q_free < -0.5);
  BOOST_TEST(tau_free == 0.0);
}

BOOST_AUTO_TEST_CASE(turning_in_place_the_torso_follows_the_planned_heading) {
  // turn-in-place.yaml turns 180° in six steps: the torso must end facing −x (|yaw| = π) and track the heading
  // reference (the mean planned foot yaw) within issue 16's 3° RMS. A controller that held the heading +x would end
  // 180° off, one that ignored the foot yaws would land the feet unturned (and the plan's contacts would not hold).
  const Plan plan = make_plan(scenario("turn-in-place.yaml"));
  const SimulationResult r = simulate(load_robot_model(toro_urdf_path()), plan, SimulationOptions{});
  BOOST_TEST(!r.fell, r.fall_reason);
  const SimulationSummary sum = summarize(r);
  BOOST_TEST_MESSAGE("turn-in-place heading RMS " << sum.rms_heading_deg << "°, max " << sum.max_heading_deg << "°");
  BOOST_TEST(sum.rms_heading_deg <= 3.0);
  BOOST_REQUIRE(!r.ticks.empty());
  // 3°: the RMS target; the end is standing still, where the error has settled.
  BOOST_TEST(std::abs(std::remainder(r.ticks.back().sim_heading - M_PI, 2 * M_PI)) <= 3.0 * M_PI / 180.0);
  check_within_thesis_errors(sum);
}

/// RMS of the DCM error in the reference heading's frame (forward, lateral, vertical; mm): on a route that turns by
/// 90°, world x and y exchange the forward and lateral errors halfway, while the thesis' x/y figures are forward and
/// lateral (its scenario walks along x).
Eigen::Vector3d heading_frame_rms_dcm_mm(const SimulationResult& r) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const SimulationTick& t : r.ticks) {
    if (t.t > r.plan_duration + 1e-9) break;  // the hold (1e-9 s: the plan's last tick is the plan's)
    const Eigen::Vector3d e = Eigen::AngleAxisd(-t.ref_heading, Eigen::Vector3d::UnitZ()) * (t.sim_dcm - t.ref_dcm);
    sum += e.cwiseAbs2();
    ++n;
  }
  return 1e3 * (sum / n).cwiseSqrt();
}

BOOST_AUTO_TEST_CASE(every_shipped_scenario_keeps_the_hands_down_and_the_arms_within_their_limits) {
  // Issue 17: the angular-momentum and torso tasks must not buy tracking with the arms. In every shipped scenario,
  // with the default options (the legs' torque limits off, as in the thesis): no fall, every hand below its
  // shoulder in every tick, the waist and arm torques within their URDF limits (the QP's bounds; 1e-9 relative:
  // the box QP returns its iterate projected onto the bounds), the posture weight holding the waist within 0.2 rad
  // (it twisted 0.4 rad against the hips on thesis.yaml before, with the legs' weight). corner.yaml (issue 16, a
  // 0.8 m/s walk through a 90° corner of radius 3 m) also tracks within the thesis' RMS values in its heading's
  // frame and 3° of heading. Measured on corner: DCM forward/lateral/vertical 3.9/1.6/2.7 mm; hands ≥ 0.33 m below.
  const RobotModel model = load_robot_model(toro_urdf_path());
  const std::vector<bool> leg = leg_joints(model);
  const std::vector<const RobotJoint*> actuated = model.actuated();
  const auto waist = static_cast<std::size_t>(
      std::find_if(actuated.begin(), actuated.end(), [](const RobotJoint* j) { return j->name == "waist_yaw"; }) -
      actuated.begin());
  BOOST_REQUIRE(waist < actuated.size());
  for (const auto& file : test::shipped_scenarios()) {
    const std::string name = file.filename().string();
    BOOST_TEST_CONTEXT(name) {
      const SimulationResult r = simulate(model, make_plan(load_scenario(file)), SimulationOptions{});
      BOOST_TEST(!r.fell, r.fall_reason);
      const SimulationSummary sum = summarize(r);
      BOOST_TEST(sum.max_hand_above_shoulder < 0.0);
      double waist_max = 0.0;
      for (const SimulationTick& t : r.ticks) waist_max = std::max(waist_max, std::abs(t.joint_angles(static_cast<Eigen::Index>(waist))));
      BOOST_TEST(waist_max <= 0.2);
      for (std::size_t j = 0; j < leg.size(); ++j)
        if (!leg[j]) BOOST_TEST(sum.peak_torque[j] <= (1.0 + 1e-9) * r.torque_limits[j], r.joint_names[j]);
      BOOST_TEST_MESSAGE(name << ": hands " << -sum.max_hand_above_shoulder << " m below the shoulders, waist "
                              << waist_max << " rad, RMS DCM " << sum.rms_dcm_mm.transpose() << " mm");
      if (name == "corner.yaml") {
        const Eigen::Vector3d e = heading_frame_rms_dcm_mm(r);
        BOOST_TEST_MESSAGE("corner.yaml: RMS DCM forward/lateral/vertical " << e.transpose() << " mm");
        for (int i = 0; i < 3; ++i) BOOST_TEST(e(i) <= kThesisDcm(i));
        BOOST_TEST(sum.rms_heading_deg <= 3.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(the_stepping_stones_run_within_the_joint_stops) {
  // The joints' stops (SimulationOptions::joint_stops, on by default) hold every joint within its URDF range up to
  // their compliance: a stop carrying τ lets its joint x = τ/k past the bound at rest, so no joint may be farther past
  // than the largest stop torque over k (1.05 ×: a tick may catch the joint moving, τ = k x (1 ± d q̇)).
  // stepping-stones.yaml runs at apex 0.91 m and touchdown 0.87 m: the run-to-walk landing at 0.88 m asked the ankle
  // for more dorsiflexion than its −0.8 rad and fell at 4.9 s (measured, before footstep moves kept the replan state
  // and the swing foot's target its leg's reach); now 0.88 m stands, and 0.90 m falls at 5.74 s — the check's
  // failing case.
  // Without stops, the heights before (0.92 / 0.89 m) bent the swing knee that lifts off the last walking stone
  // backward, to −1.77 rad, where the robot then stood (measured): what the stops now prevent.
  const RobotModel model = load_robot_model(toro_urdf_path());
  const auto run = [&](const Scenario& sc, bool stops) {
    SimulationOptions o;
    o.frame_period = 0.0;
    o.step_adjustment = StepAdjustmentOptions{};
    o.joint_stops.enabled = stops;
    Replanner replanner(sc);
    const SimulationResult r = simulate(model, replanner, o);
    const SimulationSummary s = summarize(r);
    BOOST_TEST_MESSAGE("fell " << r.fell << ", " << s.max_beyond_joint_range << " rad past a range, stop torque "
                               << s.max_stop_torque << " N m");
    return std::make_pair(r.fell, s);
  };
  const Scenario shipped = scenario("stepping-stones.yaml");
  const auto [fell, s] = run(shipped, true);
  BOOST_TEST(!fell);
  BOOST_TEST(s.max_stop_torque > 0.0);  // the ankles' stops carry the running's dorsiflexion
  BOOST_TEST(s.max_beyond_joint_range <= 1.05 * s.max_stop_torque / JointStops{}.stiffness);
  Scenario higher = shipped;
  higher.running->touchdown_height = 0.90;
  BOOST_TEST(run(higher, true).first);
  Scenario former = shipped;
  former.running->apex_height = 0.92;
  former.running->touchdown_height = 0.89;
  BOOST_TEST(run(former, false).second.max_beyond_joint_range > 0.5);
}

BOOST_AUTO_TEST_CASE(the_upright_walk_bends_the_stance_knee_at_most_30_degrees_within_every_torque_limit) {
  // Issue 17, item 1: in walking the stance knee bends ≤ 30° at mid single support (human: ≈ 15–20°, J. Perry, Gait
  // Analysis, 1992) — scenarios/walk-upright.yaml, whose heights fit the robot (its comments). In the default closed
  // loop with the torque limits off (the thesis' setting), every joint's peak stays within its URDF effort: the
  // robot needs no more than it has. walk.yaml at the thesis' 0.85 m bends it by more than 60° (the contrast: the
  // bound is one the geometry decides). Measured: 26° at every mid single support, the largest peak 0.83 × limit.
  const RobotModel model = load_robot_model(toro_urdf_path());
  const auto knees = [&](const char* name) {
    SimulationOptions o;
    o.step_adjustment = StepAdjustmentOptions{};
    Replanner replanner(scenario(name));
    return simulate(model, replanner, o);
  };
  const SimulationResult upright = knees("walk-upright.yaml");
  BOOST_TEST_REQUIRE(!upright.fell, upright.fall_reason);
  int walking = 0;
  for (const StanceKnee& k : upright.stance_knees) {
    BOOST_TEST(!k.running);
    BOOST_TEST(k.flexion * 180.0 / M_PI <= 30.0, k.joint << " at " << k.t << " s: " << k.flexion * 180.0 / M_PI << "°");
    ++walking;
  }
  BOOST_TEST(walking == 6);  // the six single supports of its six footsteps
  const SimulationSummary sum = summarize(upright);
  for (std::size_t j = 0; j < upright.joint_names.size(); ++j)
    BOOST_TEST(sum.peak_torque[j] <= upright.torque_limits[j], upright.joint_names[j] << ": " << sum.peak_torque[j]
                                                                                  << " N m of " << upright.torque_limits[j]);
  const SimulationSummary crouched = summarize(knees("walk.yaml"));
  BOOST_TEST(crouched.max_walk_knee_flexion * 180.0 / M_PI > 60.0);
}

BOOST_AUTO_TEST_CASE(thesis_limits_runs_from_standing_to_standing_within_every_torque_limit) {
  // Issue 17, item 3: scenarios/thesis-limits.yaml (thesis.yaml with taller heights, 0.20 s running stances, 5 mm
  // flight drops and 0.25 m running steps; its comments say why each) runs both of its runs from standing to
  // standing with the URDF torque limits enforced, in walkrun simulate's default closed loop: no fall, no QP
  // failure, every commanded torque within its limit (the box QP's bound, 1e-9 relative as above), and without
  // leaning on the mechanical stops: the leg joints' stops carry at most 5 % of their joint's effort (measured:
  // 0 N m), every stop at most a quarter (measured: the elbows', 3.6 N m of 40, holding the swinging forearm at its
  // range's end).
  // Two contrasts show what the check decides: without the limits the same run needs more than its limits (1.55 ×
  // the left ankle pitch's, measured), so they bind; and thesis.yaml with the limits falls in its first run.
  const RobotModel model = load_robot_model(toro_urdf_path());
  const auto run = [&](const char* name, bool limits) {
    SimulationOptions o;
    o.step_adjustment = StepAdjustmentOptions{};
    if (limits) o.controller.torque_limit_scale = 1.0;
    Replanner replanner(scenario(name));
    return simulate(model, replanner, o);
  };
  const SimulationResult r = run("thesis-limits.yaml", true);
  BOOST_TEST_REQUIRE(!r.fell, r.fall_reason);
  BOOST_TEST(r.qp_failures == 0);
  // Item 1's running bound: the stance knee bends ≤ 50° at peak force (human: ≈ 40–45° at mid stance, Novacheck,
  // Gait & Posture 7, 1998); measured 29.9–48.3° (55° with a 1 cm flight drop and touchdown at 0.93 m).
  int running = 0;
  for (const StanceKnee& k : r.stance_knees) {
    if (!k.running) continue;
    ++running;
    BOOST_TEST(k.flexion * 180.0 / M_PI <= 50.0, k.joint << " at " << k.t << " s: " << k.flexion * 180.0 / M_PI << "°");
  }
  BOOST_TEST(running == 10);  // both runs' five stances each, the gait-change stances among them
  const std::vector<bool> leg = leg_joints(model);
  const SimulationSummary sum = summarize(r);
  for (std::size_t j = 0; j < r.joint_names.size(); ++j) {
    BOOST_TEST(sum.peak_torque[j] <= (1.0 + 1e-9) * r.torque_limits[j], r.joint_names[j]);
    const double stop = sum.peak_stop_torque[j];  // its largest |stop torque| over the run
    BOOST_TEST(stop <= (leg[j] ? 0.05 : 0.25) * r.torque_limits[j], r.joint_names[j] << "'s stop: " << stop << " N m");
  }
  const SimulationSummary unlimited = summarize(run("thesis-limits.yaml", false));
  double ratio = 0.0;
  for (std::size_t j = 0; j < r.joint_names.size(); ++j)
    if (r.torque_limits[j] > 0.0) ratio = std::max(ratio, unlimited.peak_torque[j] / r.torque_limits[j]);
  BOOST_TEST(ratio > 1.2);
  const SimulationResult thesis = run("thesis.yaml", true);
  BOOST_TEST(thesis.fell);
  BOOST_TEST_MESSAGE("thesis-limits.yaml with the limits: RMS DCM " << sum.rms_dcm_mm.transpose() << " mm; without: "
                     << ratio << " × a limit; thesis.yaml with the limits falls at " << thesis.fell_at << " s");
}

BOOST_AUTO_TEST_CASE(a_push_in_flight_changes_the_com_momentum_by_its_impulse) {
  // Issue 18, item 4. In a flight only gravity and the push act on the robot from outside: whatever the controller's
  // torques do inside, the CoM's horizontal momentum changes by the push's impulse, m Δẋ = F Δt (Newton's second
  // law for the whole body) — a check of the push that shares nothing with its code. The same run without the push
  // is the baseline, so the controller's own motion cancels. The CoM velocity is read from the recorded DCM and CoM,
  // ẋ = (ξ − x)/b (3.1).
  const Plan plan = make_plan(scenario("thesis.yaml"));
  const PlanPhase* flight = nullptr;
  for (const PlanPhase& p : plan.phases())
    if (p.kind == PhaseKind::flight && (flight == nullptr || p.duration() > flight->duration())) flight = &p;
  BOOST_REQUIRE(flight != nullptr);
  const double start = std::ceil((flight->t0 + 0.02) * 1e3) / 1e3, duration = 0.05;  // on the 1 ms ticks
  BOOST_REQUIRE(start + duration + 0.01 < flight->t1);
  const Eigen::Vector3d force(150.0, -100.0, 0.0);  // N
  SimulationOptions o;
  o.stop_time = flight->t1 + 0.05;
  o.frame_period = 0.0;
  const RobotModel model = load_robot_model(toro_urdf_path());
  const SimulationResult free_run = simulate(model, plan, o);
  o.pushes = {Push{start, duration, force}};
  const SimulationResult pushed = simulate(model, plan, o);
  BOOST_REQUIRE(!free_run.fell && !pushed.fell);
  const double b = plan.constants().b, m = plan.constants().mass;
  const auto at = [](const SimulationResult& r, double t) {
    return *std::find_if(r.ticks.begin(), r.ticks.end(), [&](const SimulationTick& k) { return k.t >= t - 1e-9; });
  };
  const auto velocity = [&](const SimulationTick& k) { return Eigen::Vector3d((k.sim_dcm - k.sim_com) / b); };
  for (const SimulationResult* r : {&free_run, &pushed})
    for (const SimulationTick& k : r->ticks)
      if (k.t >= start - 1e-9 && k.t <= start + duration + 1e-9)
        BOOST_TEST(k.left_force.norm() + k.right_force.norm() == 0.0);  // in flight: no contact force at all
  const Eigen::Vector3d dv_free = velocity(at(free_run, start + duration)) - velocity(at(free_run, start));
  const Eigen::Vector3d dv_pushed = velocity(at(pushed, start + duration)) - velocity(at(pushed, start));
  const Eigen::Vector3d expected = force * duration / m;
  BOOST_TEST_MESSAGE("push in flight: Δẋ " << (dv_pushed - dv_free).transpose() << " m/s, F Δt / m "
                                           << expected.transpose() << " m/s");
  // 1e-3 relative: the two runs' velocity changes are integrated to the integrator's relative accuracy (3e-3 per
  // step, SimulationOptions::integrator_accuracy), and their difference is the push's alone only to that accuracy
  // (measured 1.3e-4). One tick more or less of push (2 % of its impulse) fails it.
  BOOST_TEST((dv_pushed - dv_free - expected).head<2>().norm() <= 1e-3 * expected.norm());
  // The push is recorded.
  BOOST_TEST(pushed.pushes.size() == 1u);
}

BOOST_AUTO_TEST_CASE(the_tick_mass_matrix_and_jacobians_equal_simbodys_operators) {
  // Every control tick builds M by the composite-rigid-body algorithm and the three frame Jacobians from the hinge
  // columns (simbody_world.cpp); Simbody's calcM (n passes of its O(n) M·v operator) and calcFrameJacobian compute
  // them by other recursions. 1e-12 relative: both are a few hundred flops of products of O(1) terms per element,
  // so rounding stays near 1e-15·‖M‖; a wrong shift, sign or missing ancestor term is O(‖M‖).
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const detail::WorldSetup setup = toro_world_setup();
  detail::SimbodyWorld world(robot, setup);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<const RobotJoint*> joints = robot.actuated();
  auto random_pose = [&](Eigen::Isometry3d& base) {
    base = Eigen::Translation3d(unit(rng), unit(rng), 1.0 + unit(rng)) *
           Eigen::AngleAxisd(2.0 * M_PI * unit(rng), Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized());
    Eigen::VectorXd q(robot.actuated_joints());
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      const RobotJoint& jt = *joints[static_cast<std::size_t>(j)];
      q(j) = jt.lower + (jt.upper - jt.lower) * unit(rng);
    }
    return q;
  };
  auto relative = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d base;
    const Eigen::VectorXd q = random_pose(base);
    world.set_configuration(base, q);
    const RobotState fast = world.robot_state(detail::DynamicsRoute::composite_rigid_body);
    const RobotState ref = world.robot_state(detail::DynamicsRoute::simbody_operators);
    BOOST_TEST(relative(fast.mass_matrix, ref.mass_matrix) < 1e-12);
    BOOST_TEST(relative(fast.left_foot.jacobian, ref.left_foot.jacobian) < 1e-12);
    BOOST_TEST(relative(fast.right_foot.jacobian, ref.right_foot.jacobian) < 1e-12);
    BOOST_TEST(relative(fast.torso.jacobian, ref.torso.jacobian) < 1e-12);
  }
  // The comparison can fail: against a robot whose last link (the right hand) is 1 % heavier, with Simbody's
  // operators on it, the nominal composite-rigid-body mass matrix is off by far more than the tolerance.
  RobotModel heavier = robot;
  RobotLink& hand = heavier.links.back();
  BOOST_TEST_REQUIRE(hand.name == "right_hand");
  hand.mass *= 1.01;
  hand.inertia *= 1.01;
  detail::SimbodyWorld other(heavier, setup);
  Eigen::Isometry3d base;
  const Eigen::VectorXd q = random_pose(base);
  world.set_configuration(base, q);
  other.set_configuration(base, q);
  const double off = relative(world.robot_state(detail::DynamicsRoute::composite_rigid_body).mass_matrix,
                              other.robot_state(detail::DynamicsRoute::simbody_operators).mass_matrix);
  BOOST_TEST(off > 1e-6);
}

namespace {

/// thesis.yaml pushed, simulated to `stop` (plan time, s) open loop and in the default closed loop (replanning and
/// step adjustment).
SimulationOptions pushed_options(const Push& push, double stop) {
  SimulationOptions o;
  o.stop_time = stop;
  o.frame_period = 0.0;
  o.pushes = {push};
  return o;
}

std::pair<SimulationResult, SimulationResult> open_and_closed_loop(const Push& push, double stop) {
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(push, stop);
  SimulationResult open = simulate(model, make_plan(sc), o);
  o.step_adjustment = StepAdjustmentOptions{};
  Replanner replanner(sc);
  return {std::move(open), simulate(model, replanner, o)};
}

/// thesis.yaml pushed, simulated to `stop` (plan time, s) in the default closed loop with the step adjustment
/// option `flag` off, then on.
std::pair<SimulationResult, SimulationResult> without_and_with(const Push& push, double stop,
                                                               bool StepAdjustmentOptions::*flag,
                                                               const StepAdjustmentOptions& base = {}) {
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(push, stop);
  o.step_adjustment = base;
  (*o.step_adjustment).*flag = false;
  Replanner replanner(sc);
  SimulationResult without = simulate(model, replanner, o);
  (*o.step_adjustment).*flag = true;
  return {std::move(without), simulate(model, replanner, o)};
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_push_the_open_loop_falls_from_is_survived_with_replanning_and_step_adjustment) {
  // Issue 18's closed-loop test. thesis.yaml, pushed forward at the torso's mass centre in the first walk's single
  // support (t = 1.2 s, 500 N ≈ 0.64 m g for 0.1 s, 50 N s): open loop the robot falls (at 2.25 s); replanning from
  // the measured state with the landing footsteps adjusted (StepAdjuster::adjust) it walks on. Until 4 s: the
  // open-loop fall comes 1 s after the push, and by 4 s the robot is running, two steps after the last adjustment.
  const auto [open, closed] = open_and_closed_loop(Push{1.2, 0.1, Eigen::Vector3d(500.0, 0.0, 0.0)}, 4.0);
  BOOST_TEST(open.fell);
  BOOST_TEST(!closed.fell, closed.fall_reason);
  BOOST_TEST_REQUIRE(!closed.step_shifts.empty());
  // The adjustments follow the push (one before it corrects the start's small transient) and move the feet forward.
  double largest_forward = 0.0;
  for (const SimulationResult::StepShift& k : closed.step_shifts) {
    BOOST_TEST(k.shift.norm() <= StepAdjustmentOptions{}.max_shift + 1e-12);
    if (k.t >= 1.2) largest_forward = std::max(largest_forward, k.shift.x());
  }
  BOOST_TEST(largest_forward > 0.1);
}

BOOST_AUTO_TEST_CASE(a_push_the_footstep_law_alone_falls_from_is_survived_by_landing_earlier) {
  // Step timing (StepAdjuster::adapt_timing). thesis.yaml pushed forward in mid single support (the robustness
  // scan's walk_single_support instant, 1.82 s), 800 N ≈ 1.03 m g for 0.1 s: with the footsteps adjusted but the
  // timing kept the robot falls (at 3.05 s, measured); with the default step timing the landing footstep, held at
  // max_shift, is landed earlier, and it walks and runs on. Until 5 s: 2 s after the fall without timing. (699 N
  // until footstep moves kept the replan state, which the footsteps alone now survive.)
  const Scenario sc = scenario("thesis.yaml");
  const auto [kept, timed] =
      without_and_with(Push{1.82, 0.1, Eigen::Vector3d(800.0, 0.0, 0.0)}, 5.0, &StepAdjustmentOptions::adapt_timing);
  BOOST_TEST(kept.fell);
  BOOST_TEST(kept.step_timings.empty());
  BOOST_TEST(!timed.fell, timed.fall_reason);
  BOOST_TEST_REQUIRE(!timed.step_timings.empty());
  const SimulationResult::StepRetime& r = timed.step_timings.front();
  BOOST_TEST(r.t >= 1.82);
  BOOST_TEST(r.touchdown < r.previous_touchdown - StepAdjustmentOptions{}.min_retime);
  // The other route to the retimed touchdown: the landing foot's measured normal force. The contact schedule follows
  // the retimed plan, so the foot carries weight from about T' on, long before the T it had: its first tick above
  // 50 N after the retime is within 20 ms of T' (the swing lands on the compliant floor as planned, ±the sole's
  // landing stray of a few mm at ≈ 0.5 m/s descent), and at least 50 ms before T. Measured: 10 ms after T'; without
  // the swing target's reach limit (WholeBodyControllerOptions::swing_reach_margin) 35 ms before, and at 850 N 58 ms
  // before with it too. With the joint stops but without the leg reach limit of the step adjustment
  // (StepAdjustmentOptions::leg_reach_margin), at 699 N before the replan state was kept, the footstep held at
  // max_shift was farther than the crouched leg reaches: the swing knee straightened onto its stop and the foot
  // landed 62 ms before T' (docs/replanning.md, "The swing leg's reach").
  const Foot landing = sc.sequences[r.sequence].footsteps[r.footstep].foot;
  double landed = std::numeric_limits<double>::infinity();
  for (const SimulationTick& k : timed.ticks)
    if (k.t > r.t && (landing == Foot::left ? k.left_force : k.right_force).z() > 50.0) {
      landed = k.t;
      break;
    }
  BOOST_TEST_MESSAGE("retimed " << r.previous_touchdown << " -> " << r.touchdown << " s; landed at " << landed << " s");
  BOOST_TEST(std::abs(landed - r.touchdown) < 0.02);
  BOOST_TEST(landed < r.previous_touchdown - 0.05);
  // The hold starts at the retimed plan's end.
  BOOST_TEST(timed.plan_duration < make_plan(sc).duration());
}

BOOST_AUTO_TEST_CASE(a_backward_push_the_held_path_falls_from_is_survived_with_the_shift_carried) {
  // StepAdjuster::carry. thesis.yaml pushed backward in mid single support (the robustness scan's instant, 1.82 s),
  // 562 N ≈ 0.72 m g for 0.1 s: with the later footsteps where the scenario has them the robot, each footstep held
  // short of its place by the limit, falls (at 3.41 s, measured); with each landed footstep's shift carried into the
  // later ones it walks and runs on (3 shifts carried, measured). Until 6 s, 2.6 s after the fall without. (540 N
  // until footstep moves kept the replan state, which the held path now survives; near the scan's 0.74 m g the
  // outcome is not monotone in the force: 555 and 585 N fall with the shift carried, 545–575 N otherwise stand.)
  const auto [held, carried] = without_and_with(Push{1.82, 0.1, Eigen::Vector3d(-562.0, 0.0, 0.0)}, 6.0,
                                                &StepAdjustmentOptions::carry_shift);
  BOOST_TEST_MESSAGE("held: fell " << held.fell << " at " << held.fell_at << "; carried: fell " << carried.fell
                                   << ", " << carried.carried_shifts.size() << " shifts carried");
  BOOST_TEST(held.fell);
  BOOST_TEST(held.carried_shifts.empty());
  BOOST_TEST(!carried.fell, carried.fall_reason);
  BOOST_TEST_REQUIRE(!carried.carried_shifts.empty());
  // The first carried shift is its footstep's last adjustment before its touchdown (both measured from that
  // footstep's nominal place, nothing carried into it yet), and it points back.
  const SimulationResult::StepShift& first = carried.carried_shifts.front();
  const SimulationResult::StepShift* last = nullptr;
  for (const SimulationResult::StepShift& k : carried.step_shifts)
    if (k.sequence == first.sequence && k.footstep == first.footstep && k.t <= first.t) last = &k;
  BOOST_TEST_REQUIRE(last != nullptr);
  BOOST_TEST((last->shift.array() == first.shift.array()).all());
  BOOST_TEST(first.shift.x() < -0.1);
}

BOOST_AUTO_TEST_CASE(the_walk_to_run_landing_carries_its_shift_and_the_swing_in_the_air_takes_over) {
  // StepAdjuster::carried_shift at the walk-to-run landing (the run's first footstep). thesis.yaml pushed forward in
  // the walk's last single support, 400 N ≈ 0.51 m g for 0.1 s at 3.2 s: the walk-to-run swing lands 0.22 m ahead
  // (measured), and the later footsteps move with it. At that touchdown the other foot is in the air (it took off at
  // the end of the walk-to-run stance) and its target moves by the carried shift: it takes its new track over within
  // the foot blend, as a moved footstep's swing does. Measured before (891 N at 1.82 s, without the joint stops and
  // the leg reach limit, which that push needed then), that swinging leg's hip roll, hip pitch and knee peaked at 16,
  // 71 and 69 N m in the 0.1 s after the touchdown with the hand-over, and at 180, 582 and 520 N m without it (its
  // reference jumping by a fifth of the shift): the bound is the joint's URDF effort (180 N m each), which only the
  // jump passes. Since footstep moves keep the replan state and the swing target stays within reach (2026-12-25) the
  // default closed loop, stops and reach limit on, lands this push and runs on: the peaks were 9, 67 and 29 N m
  // (measured). The window is the 40 ms after the touchdown: a reference jump drives the PD at once, and with the
  // torso's roll held (WholeBodyControllerOptions::weight_torso_roll) the flight's own swing drive reaches the hip
  // pitch later in the 0.1 s, 248 N m at +80 ms, as unpushed in that phase (218–250 N m). Measured with the roll held:
  // 4, 79 and 33 N m; with the carried swing's hand-over removed (take_over_swing skipped at the carry), 15, 1024 and
  // 321 N m.
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(Push{3.2, 0.1, Eigen::Vector3d(400.0, 0.0, 0.0)}, 6.0);
  o.step_adjustment = StepAdjustmentOptions{};
  Replanner replanner(sc);
  const SimulationResult r = simulate(model, replanner, o);
  BOOST_TEST(!r.fell, r.fall_reason);
  const auto w2r = std::find_if(r.carried_shifts.begin(), r.carried_shifts.end(),
                                [](const SimulationResult::StepShift& k) { return k.sequence == 1 && k.footstep == 0; });
  BOOST_TEST_REQUIRE((w2r != r.carried_shifts.end()));
  BOOST_TEST(w2r->shift.x() > 0.1);
  const std::string side = sc.sequences[1].footsteps[0].foot == Foot::left ? "right" : "left";
  for (const char* joint : {"_hip_roll", "_hip_pitch", "_knee"}) {
    const std::string name = side + joint;
    const std::size_t j = joint_index(r, name);
    double peak = 0.0;
    for (const SimulationTick& k : r.ticks)
      if (k.t >= w2r->t && k.t <= w2r->t + 0.04) peak = std::max(peak, std::abs(k.torques(static_cast<Eigen::Index>(j))));
    BOOST_TEST_MESSAGE(name << " peaks at " << peak << " N m in the 40 ms after the walk-to-run touchdown");
    BOOST_TEST(peak <= r.torque_limits[j], name << ": " << peak << " N m");
  }
}

BOOST_AUTO_TEST_CASE(a_running_push_the_footstep_alone_falls_from_is_survived_with_a_longer_stance) {
  // Stance timing (StepAdjuster::adapt_stance_timing). thesis.yaml pushed sideways (+y, toward the left) in the
  // flight after run 1's first middle stance (the robustness scan's run_flight instant, 3.907 s), 400 N ≈ 0.51 m g
  // for 0.1 s: the next footstep follows the focus until a limit holds it; with the stance times kept the robot falls
  // (measured); with stance timing the stance on that footstep lasts 0.2 s instead of 0.12 and the robot runs on.
  // Until 6 s, through the run-to-walk transition. (Until footstep moves kept the replan state: 580 N backward with
  // max_shift_backward = max_shift, which now falls either way and retimes no stance.)
  const Scenario sc = scenario("thesis.yaml");
  const auto [kept, timed] = without_and_with(Push{3.907, 0.1, Eigen::Vector3d(0.0, 400.0, 0.0)}, 6.0,
                                              &StepAdjustmentOptions::adapt_stance_timing);
  BOOST_TEST(kept.fell);
  BOOST_TEST(!timed.fell, timed.fall_reason);
  const auto stance_retime = std::find_if(timed.step_timings.begin(), timed.step_timings.end(),
                                          [](const SimulationResult::StepRetime& r) { return r.stance > 0.0; });
  BOOST_TEST_REQUIRE((stance_retime != timed.step_timings.end()));
  BOOST_TEST(stance_retime->sequence == 1u);
  BOOST_TEST(stance_retime->stance > stance_retime->previous_stance);
  // The other route: the stance foot's measured normal force carries weight for about the new T_s. Its longest run
  // of ticks above 50 N that begins within 20 ms of the stance's touchdown lasts within 30 ms of T_s (the fade of
  // contact_fade at both ends, the compliant floor's landing stray), well beyond the old one.
  const Foot foot = sc.sequences[stance_retime->sequence].footsteps[stance_retime->footstep].foot;
  double start = -1.0, carried = 0.0;
  for (const SimulationTick& k : timed.ticks) {
    const bool loaded = (foot == Foot::left ? k.left_force : k.right_force).z() > 50.0;
    if (loaded && start < 0.0 && std::abs(k.t - stance_retime->touchdown) < 0.02) start = k.t;
    if (start >= 0.0 && !loaded) {
      carried = k.t - start;
      break;
    }
  }
  BOOST_TEST_MESSAGE("stance " << stance_retime->previous_stance << " -> " << stance_retime->stance
                               << " s; the foot carried from " << start << " s for " << carried << " s");
  BOOST_TEST(std::abs(carried - stance_retime->stance) < 0.03);
}

BOOST_AUTO_TEST_CASE(a_strong_push_is_recovered_with_the_hands_below_the_shoulders) {
  // Issue 17, item 2, under a push: the angular-momentum task must not buy the recovery with flailing arms.
  // thesis.yaml pushed backward in mid single support (the robustness scan's walk_single_support instant, 1.82 s),
  // 520 N ≈ 0.67 m g for 0.1 s: without the hand-height task (weight 0) the robot recovers with a hand above its
  // shoulder (measured: 0.17 m); with it (the default) it recovers with both hands 0.22 m below. (At 560 N, the push
  // before the torso's roll was held, a hand rose 0.04 m above and both stayed 0.21 m below; it now falls.) The
  // height is the simulation's own record (SimulationTick::hand_above_shoulder, the links' poses as Simbody places
  // them), not the controller's task error. Until 6 s, through the first run and into the next walk.
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(Push{1.82, 0.1, Eigen::Vector3d(-520.0, 0.0, 0.0)}, 6.0);
  o.step_adjustment = StepAdjustmentOptions{};
  const auto highest_hand = [](const SimulationResult& r) {
    double h = -std::numeric_limits<double>::infinity();
    for (const SimulationTick& k : r.ticks) h = std::max(h, k.hand_above_shoulder);
    return h;
  };
  o.controller.weight_hand_height = 0.0;
  Replanner replanner(sc);
  const SimulationResult flailing = simulate(model, replanner, o);
  o.controller.weight_hand_height = WholeBodyControllerOptions{}.weight_hand_height;
  const SimulationResult held = simulate(model, replanner, o);
  BOOST_TEST_MESSAGE("highest hand above its shoulder: " << highest_hand(flailing) << " m without the task, "
                                                         << highest_hand(held) << " m with it");
  BOOST_TEST(!flailing.fell, flailing.fall_reason);
  BOOST_TEST(highest_hand(flailing) > 0.0);  // the defect this task removes: a hand above its shoulder
  BOOST_TEST(!held.fell, held.fall_reason);
  BOOST_TEST(highest_hand(held) < -0.1);  // 0.22 m below measured; the task's full weight is from 0.2 m below
}

BOOST_AUTO_TEST_CASE(a_sideways_push_is_recovered_within_every_stop_once_the_torso_roll_is_held) {
  // WholeBodyControllerOptions::weight_torso_roll. thesis.yaml pushed toward its stance foot's side (outward) in mid
  // single support (1.82 s, the robustness scan's instant), 215 N ≈ 0.28 m g for 0.1 s, in the default closed loop,
  // until 6 s. With the roll row weighted as the pitch row (weight_torso) the pelvis rolls toward the push and the
  // hip rolls pass their ±0.5 rad range, a hip roll's stop carrying more than its motor's effort (measured: 0.527 rad,
  // 2.26 ×); with the roll held (the default) they stay inside it and no joint's stop carries more than its effort
  // over the whole run (0.436 rad; 0.64 ×, an ankle's). The angles and stop torques are the simulation's own
  // (SimulationTick::joint_angles, stop_torques), not the controller's. (At 230 N the held run's hip rolls stay at
  // 0.383 rad too, but a knee's stop takes 12.8 × its effort in the run at 4.16 s: survival within the stops is not
  // monotone near the scan's threshold; docs/simulation.md, "Robustness scans".)
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(Push{1.82, 0.1, Eigen::Vector3d(0.0, -215.0, 0.0)}, 6.0);
  o.step_adjustment = StepAdjustmentOptions{};
  struct Stops {
    double hip_roll_angle = 0.0, hip_roll_ratio = 0.0, ratio = 0.0;  // largest |q| (rad), stop torque / effort
  };
  const auto stops = [](const SimulationResult& r) {
    Stops h;
    for (std::size_t j = 0; j < r.joint_names.size(); ++j) {
      const bool hip_roll = r.joint_names[j].find("hip_roll") != std::string::npos;
      for (const SimulationTick& k : r.ticks) {
        const auto i = static_cast<Eigen::Index>(j);
        const double ratio = std::abs(k.stop_torques(i)) / r.torque_limits[j];
        h.ratio = std::max(h.ratio, ratio);
        if (!hip_roll) continue;
        h.hip_roll_angle = std::max(h.hip_roll_angle, std::abs(k.joint_angles(i)));
        h.hip_roll_ratio = std::max(h.hip_roll_ratio, ratio);
      }
    }
    return h;
  };
  o.controller.weight_torso_roll = o.controller.weight_torso;
  Replanner replanner(sc);
  const SimulationResult rolled = simulate(model, replanner, o);
  o.controller.weight_torso_roll = WholeBodyControllerOptions{}.weight_torso_roll;
  const SimulationResult held = simulate(model, replanner, o);
  const Stops a = stops(rolled), b = stops(held);
  BOOST_TEST_MESSAGE("hip roll " << a.hip_roll_angle << " rad, its stop " << a.hip_roll_ratio
                                 << " x effort with the roll as the pitch; held " << b.hip_roll_angle
                                 << " rad, every stop within " << b.ratio << " x");
  BOOST_TEST(!rolled.fell, rolled.fall_reason);
  BOOST_TEST(!held.fell, held.fall_reason);
  BOOST_TEST(a.hip_roll_angle > 0.5);   // past the ±0.5 rad range (toro.urdf): on the stop
  BOOST_TEST(a.hip_roll_ratio > 1.0);   // the defect: a stop carrying more than the joint's motor could
  BOOST_TEST(b.hip_roll_angle < 0.5);
  BOOST_TEST(b.ratio < 1.0);            // every joint's stop, the whole run

  // The roll row is about the heading's forward axis, not world x: the same scenario and push turned by 90° about
  // the origin (every foothold, the start, every sole's yaw and the force) recover the same way. Measured: 0.436 rad
  // and 0.64 × as unturned; with the world-frame rows (weight_torso_roll on world x, here the pitch), a build with
  // the heading rotation removed, the turned run rolls its hips to 0.533 rad with a stop at 2.87 × its effort.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Scenario turned = sc;
  turned.start_left = turn * sc.start_left;
  turned.start_right = turn * sc.start_right;
  turned.start_yaw = sc.start_yaw + M_PI / 2;
  for (Sequence& q : turned.sequences)
    for (Footstep& f : q.footsteps) f.position = turn * f.position, f.yaw += M_PI / 2;
  o.pushes = {Push{1.82, 0.1, turn * Eigen::Vector3d(0.0, -215.0, 0.0)}};
  Replanner turned_replanner(turned);
  const SimulationResult turned_held = simulate(model, turned_replanner, o);
  const Stops c = stops(turned_held);
  BOOST_TEST_MESSAGE("turned by 90°: hip roll " << c.hip_roll_angle << " rad, every stop within " << c.ratio << " x");
  BOOST_TEST(!turned_held.fell, turned_held.fall_reason);
  BOOST_TEST(c.hip_roll_angle < 0.5);
  BOOST_TEST(c.ratio < 1.0);
}

BOOST_AUTO_TEST_CASE(a_swing_foot_planned_out_of_reach_is_lifted_toward_the_hip_and_the_robot_runs_on) {
  // WholeBodyControllerOptions::swing_reach_margin in the closed loop. thesis.yaml pushed backward with 310 N
  // (0.40 m g) for 0.1 s in the walk's second double support (2.18 s, the robustness scan's walk_double_support
  // instant): the walk's shortened step is carried into the later footsteps, and in the walk-to-run flight the
  // trailing right foot, held near its lift-off point by the swing polynomials, is planned out of its leg's reach.
  // Without the limit its knee goes straight onto its stop and the toe strikes the floor (2.4 kN, measured) — a fall
  // before 6 s; with it the robot runs on. The knee's straight stop torque is the simulation's own (the stops'
  // Simbody forces), not the controller's: its largest value over the walk-to-run flight (3.56–3.70 s).
  const Scenario sc = scenario("thesis.yaml");
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o = pushed_options(Push{2.18, 0.1, Eigen::Vector3d(-310.0, 0.0, 0.0)}, 6.0);
  o.step_adjustment = StepAdjustmentOptions{};
  const std::vector<const RobotJoint*> actuated = model.actuated();
  const auto knee = static_cast<std::size_t>(
      std::find_if(actuated.begin(), actuated.end(), [](const RobotJoint* j) { return j->name == "right_knee"; }) -
      actuated.begin());
  const auto flight_stop = [&](const SimulationResult& r) {
    double worst = 0.0;
    for (const SimulationTick& k : r.ticks)
      if (k.t >= 3.56 && k.t <= 3.70) worst = std::max(worst, std::abs(k.stop_torques(static_cast<Eigen::Index>(knee))));
    return worst;
  };
  Replanner replanner(sc);
  o.controller.swing_reach_margin = std::numeric_limits<double>::infinity();
  const SimulationResult unlimited = simulate(model, replanner, o);
  o.controller.swing_reach_margin = WholeBodyControllerOptions{}.swing_reach_margin;
  const SimulationResult within = simulate(model, replanner, o);
  BOOST_TEST_MESSAGE("right knee stop in the walk-to-run flight: " << flight_stop(unlimited) << " N m without the limit, "
                                                                  << flight_stop(within) << " N m with it");
  BOOST_TEST(unlimited.fell);
  BOOST_TEST(!within.fell, within.fall_reason);
  BOOST_TEST(flight_stop(within) < flight_stop(unlimited));
}

BOOST_AUTO_TEST_CASE(a_running_push_the_open_loop_falls_from_is_survived_with_the_footsteps_following_the_focus) {
  // Issue 18 in running. thesis.yaml, pushed toward the right (inward of the left stance foot) in the first run's
  // first middle stance (t = 3.757 s, the robustness scan's run_stance instant), 311 N ≈ 0.4 m g for 0.1 s: open
  // loop the robot falls (at 4.39 s, measured); in the closed loop the next footstep (the run's second, right foot)
  // follows the replanned focus outward (StepAdjuster::follow_focus) and it runs on. Until 6 s: 1.6 s after the
  // open-loop fall, through the run-to-walk transition and the next walk's first steps.
  const auto [open, closed] = open_and_closed_loop(Push{3.757, 0.1, Eigen::Vector3d(0.0, -311.0, 0.0)}, 6.0);
  BOOST_TEST(open.fell);
  BOOST_TEST(!closed.fell, closed.fall_reason);
  // The run's second footstep (sequence 1, footstep 1) moved right during the push, by more than 0.1 m.
  double largest_right = 0.0;
  for (const SimulationResult::StepShift& k : closed.step_shifts) {
    // The cap is max_shift, up to max_shift_backward for a move against the direction of travel and
    // max_shift_outward for one away from the stance foot.
    const StepAdjustmentOptions d{};
    BOOST_TEST(k.shift.norm() <= std::max({d.max_shift, d.max_shift_backward, d.max_shift_outward}) + 1e-12);
    if (k.sequence == 1 && k.footstep == 1) largest_right = std::max(largest_right, -k.shift.y());
  }
  BOOST_TEST(largest_right > 0.1);
}

BOOST_AUTO_TEST_CASE(a_push_that_makes_the_integrator_give_up_is_a_fall_not_an_internal_error) {
  // 700 N backward for 0.1 s at 1.2 s throws the robot so hard that Simbody's integrator cannot advance past 2.05 s
  // (measured: "Unable to advance time past 2.05344"). That ended `walkrun simulate` with an internal error; now the
  // run ends there as a fall, with Simbody's reason, and everything recorded so far is kept.
  const RobotModel model = load_robot_model(toro_urdf_path());
  SimulationOptions o;
  o.stop_time = 3.0;
  o.frame_period = 0.0;
  o.pushes = {Push{1.2, 0.1, Eigen::Vector3d(-700.0, 0.0, 0.0)}};
  SimulationResult r;
  BOOST_CHECK_NO_THROW(r = simulate(model, make_plan(scenario("thesis.yaml")), o));
  BOOST_TEST(r.fell);
  BOOST_TEST_MESSAGE("fell at " << r.fell_at << " s: " << r.fall_reason);
  BOOST_TEST(!r.ticks.empty());
  BOOST_TEST(r.fell_at <= 3.0);
}

BOOST_AUTO_TEST_CASE(the_arms_swing_in_counter_phase_to_the_legs) {
  // walk.yaml: the measured shoulder pitch angles against the plan's fore-aft feet separation d = x_R − x_L (it walks
  // along +x). In counter-phase the left arm goes forward (negative pitch, toro.urdf's +y axis) as the right foot
  // leads: corr(q_left, d) near −1, corr(q_right, d) near +1, an amplitude near the gain's 1.05 rad/m · 0.25 m = 15°.
  // 0.8: the arms follow a PD on the reference, so the correlation is not exactly ±1. With no swing (gain 0) the arms
  // stay within 2° of their posture: the check can fail.
  const RobotModel robot = load_robot_model(toro_urdf_path());
  const Plan plan = make_plan(scenario("walk.yaml"));
  const auto run = [&](double gain) {
    SimulationOptions o;
    o.frame_period = 0.0;
    o.controller.arm_swing_gain = gain;
    return simulate(robot, plan, o);
  };
  const auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
    const double n = static_cast<double>(a.size());
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
  };
  const SimulationResult swinging = run(WholeBodyControllerOptions{}.arm_swing_gain);
  BOOST_REQUIRE(!swinging.fell);
  std::vector<double> d, left, right;
  const auto left_pitch = static_cast<Eigen::Index>(joint_index(swinging, "left_shoulder_pitch"));
  const auto right_pitch = static_cast<Eigen::Index>(joint_index(swinging, "right_shoulder_pitch"));
  for (const SimulationTick& t : swinging.ticks) {
    if (t.t < 0.0 || t.t > plan.duration()) continue;
    const PlanSample p = plan.evaluate(t.t);
    d.push_back(p.right_foot.position.x() - p.left_foot.position.x());
    left.push_back(t.joint_angles(left_pitch));
    right.push_back(t.joint_angles(right_pitch));
  }
  const double cl = correlation(left, d), cr = correlation(right, d);
  const auto [lo, hi] = std::minmax_element(left.begin(), left.end());
  BOOST_TEST_MESSAGE("corr(left, d) " << cl << ", corr(right, d) " << cr << ", left arm from " << *lo * 180 / M_PI
                                      << "° to " << *hi * 180 / M_PI << "°");
  BOOST_TEST(cl < -0.8);
  BOOST_TEST(cr > 0.8);
  BOOST_TEST(*hi - *lo > 2.0 * 10.0 * M_PI / 180.0);  // ±15° asked, ≥ ±10° reached
  const SimulationResult still = run(0.0);
  BOOST_REQUIRE(!still.fell);
  double most = 0.0;
  for (const SimulationTick& t : still.ticks) most = std::max(most, std::abs(t.joint_angles(left_pitch)));
  BOOST_TEST_MESSAGE("no swing: the left arm within " << most * 180 / M_PI << "°");
  BOOST_TEST(most < 2.0 * M_PI / 180.0);
}
