// The whole-body simulation of thesis ch. 8 (simulation.h): reference, controller and recording around the
// Simbody world of simbody_world.h.
#include "walkrun/sim/simulation.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <tuple>
#include <chrono>
#include <fmt/core.h>
#include <cstdio>
#include <string>
#include <cmath>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>

#include "simbody_world.h"
#include "walkrun/core/check.h"
#include "walkrun/core/errors.h"
#include "walkrun/core/sole.h"
#include "walkrun/sim/delay_line.h"

namespace walkrun {

namespace {

/// Actuated-joint indices (0 … n_j − 1, RobotModel::actuated()) on the path from the root to `link`, root side first.
std::vector<int> chain_to(const RobotModel& model, const std::vector<const RobotJoint*>& actuated,
                          const std::string& link) {
  std::vector<int> chain;
  for (const RobotJoint* j : joint_chain(model, link)) {
    const auto a = std::find(actuated.begin(), actuated.end(), j);
    if (a != actuated.end()) chain.push_back(static_cast<int>(a - actuated.begin()));
  }
  return chain;
}

/// Contact intervals of one foot from its track: the complement of its swings.
struct ContactSchedule {
  std::vector<std::pair<double, double>> swings;  ///< [lift-off, touchdown] (plan time, s), in time order
  /// The fade of ch. 8: 1 in contact, 0 in swing, linear over `fade` after a touchdown and before a lift-off.
  /// Only the swings around t matter: the first lifting off after t and the last one before it (binary search).
  [[nodiscard]] double scale(double t, double fade) const {
    const auto next = std::upper_bound(swings.begin(), swings.end(), t,
                                       [](double x, const std::pair<double, double>& s) { return x < s.first; });
    double s = 1.0;
    if (next != swings.end()) s = std::min(s, (next->first - t) / fade);  // fade-out before lift-off
    if (next != swings.begin()) {
      const double touchdown = std::prev(next)->second;
      if (t < touchdown) return 0.0;                                      // in the swing
      s = std::min(s, (t - touchdown) / fade);                            // fade-in after touchdown
    }
    return std::clamp(s, 0.0, 1.0);
  }
  /// The swing in progress at t, as [lift-off, touchdown], if any.
  [[nodiscard]] std::optional<std::pair<double, double>> swing_at(double t) const {
    const auto next = std::upper_bound(swings.begin(), swings.end(), t,
                                       [](double x, const std::pair<double, double>& s) { return x < s.first; });
    if (next == swings.begin() || t >= std::prev(next)->second) return std::nullopt;
    return *std::prev(next);
  }
};

/// A foot carries weight above this normal force (N): it has landed early (a floor higher than planned,
/// `--floor-error K,+DZ`) when past half its swing, and it counts as a stance for the stance-slip figure. 50 N is
/// 6 % of thesis.yaml's body weight (777 N).
constexpr double kCarryingForce = 50.0;

ContactSchedule schedule_of(const FootTrack& track) {
  ContactSchedule c;
  for (const FootTrack::Swing& s : track.swings()) c.swings.emplace_back(s.t0, s.t0 + s.spec.duration);
  return c;
}

/// Places the robot in the plan's start state: soles flat on their footholds, CoM at the planned CoM. Gauss–Newton
/// on each leg's joints (6-D sole pose error, base fixed) inside a fixed-point iteration on the base position
/// (translating the base moves the CoM one to one).
Eigen::VectorXd initial_pose(detail::SimbodyWorld& world, const RobotModel& model, const RobotLinkNames& names,
                             const PlanSample& start, Eigen::Isometry3d& base) {
  const std::vector<const RobotJoint*> actuated = model.actuated();
  const int nj = static_cast<int>(actuated.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nj);
  const std::array<std::vector<int>, 2> chains = {chain_to(model, actuated, names.left_foot),
                                                  chain_to(model, actuated, names.right_foot)};
  const std::array<Eigen::Vector3d, 2> targets = {start.left_foot.position, start.right_foot.position};
  const std::array<double, 2> target_yaws = {start.left_foot.yaw, start.right_foot.yaw};
  // A slightly bent knee as the start guess keeps Gauss–Newton away from the stretched-leg singularity.
  for (int j = 0; j < nj; ++j) {
    const RobotJoint& joint = *actuated[static_cast<std::size_t>(j)];
    if (std::find(names.knees.begin(), names.knees.end(), joint.name) != names.knees.end())
      q(j) = std::clamp(0.4, joint.lower, joint.upper);
  }
  base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(torso_heading(start).yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d root_to_com = [&] {
    world.set_configuration(base, q);
    return Eigen::Vector3d(world.center_of_mass());
  }();
  base.translation() = start.com - root_to_com;
  for (int outer = 0; outer < 30; ++outer) {
    for (int inner = 0; inner < 20; ++inner) {
      world.set_configuration(base, q);
      const RobotState s = world.robot_state();
      double err = 0.0;
      for (int side = 0; side < 2; ++side) {
        const FrameState& f = side == 0 ? s.left_foot : s.right_foot;
        Vector6d e;
        // The rotation from the sole's to the target's (level at the foot's yaw), as an angle-axis vector.
        const Eigen::Matrix3d target =
            Eigen::AngleAxisd(target_yaws[static_cast<std::size_t>(side)], Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::AngleAxisd aa(target * f.pose.linear().transpose());
        e << aa.angle() * aa.axis(), targets[static_cast<std::size_t>(side)] - f.pose.translation();
        err = std::max(err, e.norm());
        const std::vector<int>& chain = chains[static_cast<std::size_t>(side)];
        Eigen::MatrixXd J(6, static_cast<Eigen::Index>(chain.size()));
        for (std::size_t c = 0; c < chain.size(); ++c) J.col(static_cast<Eigen::Index>(c)) = f.jacobian.col(6 + chain[c]);
        const Eigen::VectorXd dq = J.completeOrthogonalDecomposition().solve(e);
        for (std::size_t c = 0; c < chain.size(); ++c) q(chain[c]) += dq(static_cast<Eigen::Index>(c));
      }
      if (err < 1e-12) break;  // Gauss–Newton converges quadratically: 1e-12 (m, rad) is reached in a few steps
    }
    world.set_configuration(base, q);
    const Eigen::Vector3d dc = start.com - world.center_of_mass();
    base.translation() += dc;
    if (dc.norm() < 1e-12) break;  // the CoM moves with the base one to one: a contraction, 1e-12 m to rounding
  }
  world.set_configuration(base, q);
  // Reachability: the soles must be where the plan puts them (1 µm) — otherwise the legs are too short/long.
  for (int side = 0; side < 2; ++side) {
    const Eigen::Isometry3d T = world.sole_pose(side == 0);
    if ((T.translation() - targets[static_cast<std::size_t>(side)]).norm() > 1e-6)
      throw std::invalid_argument("simulate: expected a start state the legs can reach, got the " +
                                  std::string(side == 0 ? "left" : "right") + " sole " +
                                  std::to_string((T.translation() - targets[static_cast<std::size_t>(side)]).norm()) +
                                  " m from its foothold with the CoM at height " + std::to_string(start.com.z()));
  }
  for (int j = 0; j < nj; ++j) {
    const RobotJoint& joint = *actuated[static_cast<std::size_t>(j)];
    if (q(j) < joint.lower || q(j) > joint.upper)
      throw std::invalid_argument("simulate: expected the start pose within the joint limits, got " + joint.name +
                                  " = " + std::to_string(q(j)) + " rad");
  }
  return q;
}

/// The bottom-face centre of the feet's box geometry (the same for both feet).
Eigen::Vector3d sole_from_urdf(const RobotModel& model, const RobotLinkNames& names) {
  std::array<Eigen::Vector3d, 2> sole;
  int k = 0;
  for (const std::string& foot : {names.left_foot, names.right_foot}) {
    const std::optional<Eigen::Vector3d> c = sole_center(model.link(foot));
    if (!c)
      throw std::invalid_argument("simulate: expected a box collision or visual geometry on " + foot +
                                  " (its bottom face is the sole), got none");
    sole[static_cast<std::size_t>(k++)] = *c;
  }
  if ((sole[0] - sole[1]).norm() > 1e-9)
    throw std::invalid_argument("simulate: expected the same sole centre in both foot frames, got left " +
                                std::to_string(sole[0].x()) + " " + std::to_string(sole[0].z()) + " and right " +
                                std::to_string(sole[1].x()) + " " + std::to_string(sole[1].z()));
  return sole[0];
}

/// The stance knee at the middle of every walking single support and at the peak measured vertical force of every
/// running stance that the run's ticks cover (StanceKnee). The stance foot is the phase's one support foot; its knee
/// the joint of names.knees on the chain from the root to it (none: the phase is skipped).
std::vector<StanceKnee> stance_knees(const RobotModel& model, const RobotLinkNames& names, const Plan& plan,
                                     const SimulationResult& r) {
  const std::vector<const RobotJoint*> actuated = model.actuated();
  std::array<std::optional<int>, 2> knee;  // per foot (left, right), its index in the actuated joints
  for (int side = 0; side < 2; ++side)
    for (const int j : chain_to(model, actuated, side == 0 ? names.left_foot : names.right_foot))
      if (std::find(names.knees.begin(), names.knees.end(), actuated[static_cast<std::size_t>(j)]->name) != names.knees.end())
        knee[static_cast<std::size_t>(side)] = j;
  std::vector<StanceKnee> out;
  if (r.ticks.empty()) return out;
  const auto tick_at = [&](double t) {  // the first tick at or after t (ticks are in time order)
    return std::lower_bound(r.ticks.begin(), r.ticks.end(), t,
                            [](const SimulationTick& k, double x) { return k.t < x; });
  };
  for (const PlanPhase& p : plan.phases()) {
    const bool running = p.kind == PhaseKind::stance;
    if (!(running || (p.kind == PhaseKind::single_support && p.gait == Gait::walk)) || p.support_feet.size() != 1)
      continue;
    const int side = p.support_feet.front() == Foot::left ? 0 : 1;
    if (!knee[static_cast<std::size_t>(side)]) continue;
    auto it = tick_at(running ? p.t0 : 0.5 * (p.t0 + p.t1));
    if (running) {  // the peak measured vertical force of the stance foot within [t0, t1]
      auto best = r.ticks.end();
      for (; it != r.ticks.end() && it->t <= p.t1; ++it) {
        const double fz = (side == 0 ? it->left_force : it->right_force).z();
        if (best == r.ticks.end() || fz > (side == 0 ? best->left_force : best->right_force).z()) best = it;
      }
      it = best;
    }
    if (it == r.ticks.end() || it->t > p.t1) continue;  // not reached (a fall before it)
    out.push_back({it->t, running, actuated[static_cast<std::size_t>(*knee[static_cast<std::size_t>(side)])]->name,
                   it->joint_angles(*knee[static_cast<std::size_t>(side)])});
  }
  return out;
}

/// How far p lies outside the sole at `centre` with `yaw` along the sole's own axes (m, the larger of the two
/// excesses; negative inside): the widest margin a stone around the sole may have without reaching p (StoneContact's
/// footprint test in the box's frame).
double outside_sole(const Eigen::Vector2d& p, const Eigen::Vector3d& centre, double yaw, double length, double width) {
  const Eigen::Vector2d d = p - centre.head<2>(), u = sole_axis(yaw);
  return std::max(std::abs(u.dot(d)) - 0.5 * length, std::abs(u.x() * d.y() - u.y() * d.x()) - 0.5 * width);
}

/// A foothold of the plan with its stone: the start ones and every touchdown's.
struct Hold {
  Eigen::Vector3d x;
  double yaw = 0.0;
  std::string name;        ///< "footstep K" (plan_touchdowns() order, from 1) or "the left/right start foothold"
  double dz = 0.0;         ///< its floor error (m)
  bool perturbed = false;  ///< a floor error is given for it (also dz = 0: the same stones, no error)
};

/// The longest hand-over of a swing to its moved footstep (s; FootBlend): a sixth of thesis.yaml's 0.6 s walking
/// swing, so that the 150 m/s² a switched track would demand of the swing foot becomes ≈ 6 Δ/T² = 18 m/s² for a
/// 3 cm move.
constexpr double kFootBlend = 0.1;
/// The closed loop's step and stance timing checks come at most this often (s; plan time): a walking check costs
/// 14 plans (StepAdjuster::adapt_timing, 1.12 ms median on thesis.yaml), a running one 7 Replanners
/// (adapt_stance_timing, 4.48 ms; docs/performance.md), and a retime of less than min_retime (10 ms) is left out.
constexpr double kRetimePeriod = 0.01;
/// A sole this far above or below its reference at lift-off (m) starts its swing from where it is (see the lift-off
/// blend in simulate): 5 mm, above the ≤ 0.6 mm a loaded sole sinks into the compliant floor (measured at every
/// lift-off of the shipped scenarios), so that the undisturbed runs keep their planned swings, and below the 1–5 cm
/// floor errors. Vertical only: a sole's horizontal stray in stance (up to 9 mm on thesis.yaml) is the swing PD's to
/// close, as before.
constexpr double kLiftoffMismatch = 0.005;

/// The stones' margin around the sole (m): thesis Fig. 6.8's stones are the sole plus 3 cm on each side.
constexpr double kStoneMargin = 0.03;
/// The margin (m) of the stones that model a floor error on a flat floor: the floor is flat but for the erroneous
/// patch, so every stone reaches up to half-way to its neighbours' soles (stone_margin()) and at most this far. A foot
/// landing early on a raised patch lands short of its foothold (3.3 cm on thesis.yaml's footstep 6 raised 2 cm, a
/// running stance): on a 3 cm stone its heel was off the edge, the foot rocked by 0.57 rad and slammed back on lift-off.
constexpr double kFloorPatchMargin = 0.15;
/// How far a standing sole may stray from its foothold and still be on its own stone only (m): the least margin and
/// clearance stone_margin() keeps where a floor error makes neighbouring stones differ in height. The soles stray up
/// to 9.2 mm from their footholds (along the sole's axes, landing error and creep) in the stances of thesis.yaml
/// (4.8 mm running), 4.6 mm on stepping-stones.yaml (measured from the foot poses; docs/simulation.md,
/// "Disturbances").
constexpr double kLandingTolerance = 0.01;

/// The margin of the stone under `i` (m): `margin` (kStoneMargin, or kFloorPatchMargin on a flat floor), less where
/// a floor error makes it differ in height from a neighbour's (StoneContact takes the highest top under a corner, so
/// an overlap would put a corner at the other's height). Between a stone with a floor error and another foothold's sole corners the gap is split in half: its
/// margin at most half the corners' distance outside its sole, and the same for every other stone against the corners
/// of a foothold with a floor error.
/// @throws std::invalid_argument when that leaves less than kLandingTolerance
double stone_margin(const std::vector<Hold>& holds, std::size_t i, double length, double width, double margin) {
  const Hold& h = holds[i];
  for (std::size_t j = 0; j < holds.size(); ++j) {
    const Hold& other = holds[j];
    if (j == i || !(h.perturbed || other.perturbed)) continue;
    for (const Eigen::Vector2d& c : sole_corners(other.x, other.yaw, length, width)) {
      const double half = 0.5 * outside_sole(c, h.x, h.yaw, length, width);
      if (!(half >= kLandingTolerance))
        throw std::invalid_argument(fmt::format(
            "floor error on {}: expected every sole corner of {} at least {} m outside the sole of {} (half of it the "
            "stone's margin, half clearance), got {:.4g} m",
            h.perturbed ? h.name : other.name, other.name, 2 * kLandingTolerance, h.name, 2 * half));
      margin = std::min(margin, half);
    }
  }
  return margin;
}

}  // namespace

std::optional<long long> delay_in_ticks(double delay, double control_period) {
  if (!(std::isfinite(delay) && delay >= 0.0 && std::isfinite(control_period) && control_period > 0.0)) return std::nullopt;
  const double ticks = delay / control_period;
  // 1e-9 relative: 0.003 / 0.001 is 3 to a few ulps (1e-16), while the nearest non-multiple a user types (a
  // microsecond off at 1 kHz) is 1e-3 of a tick away. 2^53: beyond it a double does not hold every integer.
  if (!(ticks < 9007199254740992.0) || std::abs(ticks - std::round(ticks)) > 1e-9 * std::max(1.0, ticks))
    return std::nullopt;
  return std::llround(ticks);
}


SimulationGround simulation_ground(const Plan& plan, const std::vector<FloorError>& floor_errors) {
  const std::vector<Touchdown> touchdowns = plan_touchdowns(plan);
  for (std::size_t i = 0; i < floor_errors.size(); ++i) {
    const FloorError& e = floor_errors[i];
    if (!(e.footstep >= 1 && static_cast<std::size_t>(e.footstep) <= touchdowns.size()))
      throw std::invalid_argument(fmt::format("floor error: expected a footstep in [1, {}] (the plan's "
                                              "touchdowns in time order), got {}", touchdowns.size(), e.footstep));
    if (!(std::abs(e.dz) <= kMaxFloorError))
      throw std::invalid_argument(fmt::format("floor error: expected a height error within ±{} m, got {} m "
                                              "on footstep {}", kMaxFloorError, e.dz, e.footstep));
    for (std::size_t j = 0; j < i; ++j)
      if (floor_errors[j].footstep == e.footstep)
        throw std::invalid_argument(fmt::format("floor error: expected each footstep at most once, got "
                                                "footstep {} twice", e.footstep));
  }
  const double length = plan.constants().foot_length, width = plan.constants().foot_width;
  SimulationGround g;
  // Footholds off the floor (thesis Fig. 6.8), or floor errors: every foothold gets a stone, its top at the foothold
  // (plus its floor error), its footprint the sole plus kStoneMargin on each side (kFloorPatchMargin for floor errors
  // on a flat floor; less next to a floor error, stone_margin()); the floor goes 10 cm below the lowest one.
  std::vector<Hold> footholds = {{plan.left_foot().start_position(), plan.left_foot().start_yaw(), "the left start foothold"},
                                 {plan.right_foot().start_position(), plan.right_foot().start_yaw(), "the right start foothold"}};
  for (const FootTrack* track : {&plan.left_foot(), &plan.right_foot()})
    for (const FootTrack::Swing& sw : track->swings()) footholds.push_back({sw.spec.to, sw.spec.to_yaw, ""});
  const auto hold_of = [&](const Touchdown& d) -> Hold& {  // footholds: the starts, the left swings, the right swings
    return footholds[2 + (d.foot == Foot::left ? 0 : plan.left_foot().swings().size()) + d.swing];
  };
  for (std::size_t k = 0; k < touchdowns.size(); ++k) hold_of(touchdowns[k]).name = "footstep " + std::to_string(k + 1);
  for (const FloorError& e : floor_errors) {
    Hold& h = hold_of(touchdowns[static_cast<std::size_t>(e.footstep - 1)]);
    h.dz = e.dz;
    h.perturbed = true;
  }
  const bool off_floor = std::any_of(footholds.begin(), footholds.end(), [](const Hold& p) {
    return std::abs(p.x.z()) > 1e-9;  // footholds are given to mm in scenarios: 1e-9 m separates 0 from any of them
  });
  const bool stones = !floor_errors.empty() || off_floor;
  const double base_margin = off_floor ? kStoneMargin : kFloorPatchMargin;
  if (stones) {
    double lowest = footholds.front().x.z() + footholds.front().dz;
    for (const Hold& p : footholds) lowest = std::min(lowest, p.x.z() + p.dz);
    g.floor_z = lowest - 0.10;
    std::vector<bool> perturbed;  // per stone: it carries a floor error (never shared with another foothold)
    for (std::size_t i = 0; i < footholds.size(); ++i) {
      const Hold& h = footholds[i];
      const Eigen::Vector3d& p = h.x;
      const double top = p.z() + h.dz;
      bool seen = false;  // a stone at the same place and height, not one with a floor error
      for (std::size_t k = 0; k < g.stones.size() && !h.perturbed && !seen; ++k) {
        const GroundBox& b = g.stones[k];
        seen = !perturbed[k] && (b.center.head<2>() - p.head<2>()).norm() < 0.01 &&
               std::abs(b.center.z() + b.half_extents.z() - top) < 1e-9;
      }
      if (seen) continue;
      const double margin = stone_margin(footholds, i, length, width, base_margin);
      const double half = 0.5 * (top - g.floor_z);
      g.stones.push_back({Eigen::Vector3d(p.x(), p.y(), g.floor_z + half),
                          Eigen::Vector3d(0.5 * length + margin, 0.5 * width + margin, half), h.yaw});
      perturbed.push_back(h.perturbed);
    }
  }
  return g;
}


// The plan's robot against the simulated one: the DCM law and the plan use the scenario's mass, the QP and the
// dynamics the URDF's, and the contact corners the scenario's sole, the URDF's box the collision; beyond 1 % they
// are two robots. 1 %: the URDF's masses are given to 3 digits, the scenario's to what its author typed.
void check_robot_matches_plan(const RobotModel& model, const RobotLinkNames& names, const PlanConstants& pc) {
  constexpr double kTolerance = 0.01;
  const double urdf_mass = model.total_mass();
  if (!(std::abs(pc.mass - urdf_mass) <= kTolerance * urdf_mass))
    // The URDF's sum to 6 digits: its link masses sum with rounding (79.19999999999999 for Toro's 79.2 kg).
    throw std::invalid_argument(fmt::format("simulate: robot.mass: expected the URDF's total mass {:.6g} kg within "
                                            "1 %, got {} kg", urdf_mass, format_number(pc.mass)));
  for (const std::string& foot : {names.left_foot, names.right_foot}) {
    const RobotLink& l = model.link(foot);
    if (!l.box) continue;  // sole_from_urdf names a foot without a box when it needs one
    const Eigen::Vector3d& size = l.box->second;
    for (const auto& [field, planned, urdf] : {std::tuple{"robot.foot.length", pc.foot_length, size.x()},
                                               std::tuple{"robot.foot.width", pc.foot_width, size.y()}})
      if (!(std::abs(planned - urdf) <= kTolerance * urdf))
        throw std::invalid_argument(std::string("simulate: ") + field + ": expected the URDF's " + foot + " box " +
                                    format_number(urdf) + " m within 1 %, got " + format_number(planned) + " m");
  }
}


namespace {
SimulationResult simulate_impl(const RobotModel& model, const Plan& plan, const SimulationOptions& o, Replanner* replanner);
}  // namespace

SimulationResult simulate(const RobotModel& model, const Plan& plan, const SimulationOptions& o) {
  return simulate_impl(model, plan, o, nullptr);
}

SimulationResult simulate(const RobotModel& model, Replanner& replanner, const SimulationOptions& o) {
  replanner.reset();
  return simulate_impl(model, replanner.nominal(), o, &replanner);
}

namespace {

SimulationResult simulate_impl(const RobotModel& model, const Plan& plan, const SimulationOptions& o, Replanner* replanner) {
  if (!(o.control_period > 0.0) || !(o.settle >= 0.0) || !(o.hold >= 0.0) || !(o.contact_fade > 0.0))
    throw std::invalid_argument("simulate: expected a positive control period and fade, non-negative settle/hold");
  for (const Push& p : o.pushes)
    if (!(std::isfinite(p.start) && p.start >= 0.0 && std::isfinite(p.duration) && p.duration > 0.0 && p.force.allFinite()))
      throw std::invalid_argument(fmt::format("simulate: push: expected a start ≥ 0 s, a positive duration and a finite "
                                              "force, got start {} s, duration {} s, force [{}, {}, {}] N",
                                              p.start, p.duration, p.force.x(), p.force.y(), p.force.z()));
  if (o.joint_stops.enabled && !(std::isfinite(o.joint_stops.stiffness) && o.joint_stops.stiffness > 0.0 &&
                                 std::isfinite(o.joint_stops.dissipation) && o.joint_stops.dissipation >= 0.0))
    throw std::invalid_argument(fmt::format("simulate: joint stops: expected a positive finite stiffness and a "
                                            "non-negative finite dissipation, got {} N m/rad and {} s/rad",
                                            o.joint_stops.stiffness, o.joint_stops.dissipation));
  if (!(std::isfinite(o.mass_error) && o.mass_error > -1.0))
    throw std::invalid_argument(fmt::format("simulate: mass error: expected a number > -1, got {}", o.mass_error));
  const std::optional<long long> delay_ticks = delay_in_ticks(o.delay, o.control_period);
  if (!delay_ticks || !(o.delay <= kMaxDelay))
    throw std::invalid_argument(fmt::format("simulate: delay: expected a multiple of the control period {} s in [0, {}] "
                                            "s, got {} s", o.control_period, kMaxDelay, o.delay));
  check_link_names(model, o.links);
  // The plan against the nominal robot: the disturbances below change the simulated one only.
  check_robot_matches_plan(model, o.links, plan.constants());
  SimulationResult result;
  result.scenario_hash = plan.constants().scenario_hash;
  result.plan_duration = plan.duration();
  result.robot_mass = plan.constants().mass;
  result.links = o.links;
  for (const RobotJoint* j : model.actuated()) {
    result.joint_names.push_back(j->name);
    result.torque_limits.push_back(j->effort);
    result.joint_lower.push_back(j->lower);
    result.joint_upper.push_back(j->upper);
  }
  const PlanConstants& pc = plan.constants();
  const std::array<Eigen::Vector3d, 4> corners = sole_corners(pc.foot_length, pc.foot_width);

  detail::WorldSetup setup;
  setup.contact = o.contact;
  setup.joint_stops = o.joint_stops;
  result.joint_stops = o.joint_stops;
  setup.gravity = pc.gravity;
  setup.floor_z = 0.0;
  setup.sole_center = o.sole_center ? *o.sole_center : sole_from_urdf(model, o.links);
  setup.corners = corners;
  setup.integrator_accuracy = o.integrator_accuracy;
  setup.control_period = o.control_period;
  setup.torso = o.links.torso;
  setup.left_foot = o.links.left_foot;
  setup.right_foot = o.links.right_foot;
  for (Push p : o.pushes) {  // plan time → the world's clock, which starts with the settling
    p.start += o.settle;
    setup.pushes.push_back(p);
  }
  result.pushes = o.pushes;
  try {
    const SimulationGround ground = simulation_ground(plan, o.floor_errors);
    setup.floor_z = ground.floor_z;
    setup.stones = ground.stones;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("simulate: ") + e.what());
  }
  result.mass_error = o.mass_error;
  result.floor_errors = o.floor_errors;
  result.delay = o.delay;
  // The simulated robot; the controller and the checks above keep `model`, the nominal one.
  const RobotModel simulated = with_scaled_masses(model, 1.0 + o.mass_error);
  detail::SimbodyWorld world(simulated, setup, detail::ArmLinks{o.links.hands, o.links.shoulders});

  const PlanSample start = plan.evaluate(0.0);
  Eigen::Isometry3d base;
  const Eigen::VectorXd q0 = initial_pose(world, model, o.links, start, base);
  result.standing_com_height = start.com.z() - std::min(start.left_foot.position.z(), start.right_foot.position.z());
  result.floor_z = setup.floor_z;
  result.stones = setup.stones;

  WholeBodyController controller(model, o.links, corners, pc, q0, o.controller);
  // The contact schedule and duration of the reference's timing: the plan's, until a swing is retimed (step timing,
  // StepAdjuster::adapt_timing), then the retimed scenario's.
  std::array<ContactSchedule, 2> schedule = {schedule_of(plan.left_foot()), schedule_of(plan.right_foot())};
  double duration = plan.duration();
  const Plan* timing = &plan;  // the plan whose phases the reference keeps to
  // The run ends at the plan's end + hold as planned: after a retime the hold is longer by the time gained.
  const double plan_end = o.stop_time ? *o.stop_time : plan.duration() + o.hold;
  const double t_end = o.settle + plan_end;
  const auto wall0 = std::chrono::steady_clock::now();
  // Hands and shoulders, pairwise, as indices into model.links (link_poses' order).
  const auto link_index = [&](const std::string& name) {
    const auto it = std::find_if(model.links.begin(), model.links.end(), [&](const RobotLink& l) { return l.name == name; });
    return static_cast<std::size_t>(it - model.links.begin());  // check_link_names: every named link exists
  };
  std::vector<std::pair<std::size_t, std::size_t>> arms;
  for (std::size_t k = 0; k < o.links.hands.size(); ++k)
    arms.emplace_back(link_index(o.links.hands[k]), link_index(o.links.shoulders[k]));
  std::vector<std::size_t> non_feet;  // links that must never reach the floor (indices into model.links)
  for (std::size_t i = 0; i < model.links.size(); ++i)
    if (const std::string& n = model.links[i].name;
        n != o.links.left_foot && n != o.links.right_foot &&
        std::find(o.links.near_ground.begin(), o.links.near_ground.end(), n) == o.links.near_ground.end())
      non_feet.push_back(i);
  // The reference at every controller tick, sampled once (Plan::sample): tick k at s.time = k·period reads row k.
  // The integrator's event times are k·period up to rounding, so a tick whose time is not exactly the row's falls
  // back to Plan::evaluate at its own time (the same arithmetic: the reference is bit-identical either way).
  const auto reference_ticks = static_cast<std::size_t>(std::ceil(t_end / o.control_period)) + 2;
  std::vector<double> reference_times(reference_ticks);
  for (std::size_t k = 0; k < reference_ticks; ++k)
    reference_times[k] = std::clamp(static_cast<double>(k) * o.control_period - o.settle, 0.0, plan.duration());
  const PlanSamples reference = plan.sample(reference_times);
  // Closed loop: the current replanned plan, if any (the nominal plan's samples until the first replan).
  std::optional<Plan> replanned;
  // Each foot's hand-over to a moved swing (FootBlend; started where a footstep moves, see move_footstep).
  std::array<FootBlend, 2> foot_blends;
  auto reference_at = [&](double time) {
    const double tp = std::clamp(time - o.settle, 0.0, duration);
    const long long k = std::llround(time / o.control_period);
    PlanSample r = replanned                                                         ? replanned->evaluate(tp)
                   : k >= 0 && k < reference.size() && reference.times(k) == tp ? reference.row(k)
                                                                                    : plan.evaluate(tp);
    r.left_foot = foot_blends[0].apply(tp, r.left_foot);  // unchanged while no blend is in progress
    r.right_foot = foot_blends[1].apply(tp, r.right_foot);
    return r;
  };
  // Touchdowns of the plan (both feet), in time order: a replan at each.
  std::vector<double> touchdowns;
  std::size_t next_touchdown = 0;
  const auto list_touchdowns = [&](double after) {  // from `schedule`; the next one is the first later than `after`
    touchdowns.clear();
    for (const ContactSchedule& c : schedule)
      for (const auto& [liftoff, touchdown] : c.swings) touchdowns.push_back(touchdown);
    std::sort(touchdowns.begin(), touchdowns.end());
    next_touchdown = static_cast<std::size_t>(std::upper_bound(touchdowns.begin(), touchdowns.end(), after) -
                                              touchdowns.begin());
  };
  list_touchdowns(-std::numeric_limits<double>::infinity());
  long tick = 0;
  double next_frame = 0.0, next_progress = 0.0;
  int recorded = 0;
  Eigen::VectorXd last_tau = Eigen::VectorXd::Zero(model.actuated_joints());
  std::array<std::optional<Eigen::Vector2d>, 2> stance_anchor;  // each sole where its current stance began
  std::array<std::optional<double>, 2> early_landing;  // plan time a foot landed before its planned touchdown
  std::array<std::optional<double>, 2> lifted;  // the lift-off (plan time) of each foot's swing seen last
  // Closed loop with step adjustment: the adjuster (against the caller's scenario), the scenario with the footsteps
  // moved so far, and a Replanner of its own on it (built at the first adjustment; later ones move its footsteps,
  // Replanner::move_footsteps, keeping its factorisations). The caller's Replanner is never moved.
  Replanner* active = replanner;
  std::unique_ptr<Replanner> adjusted_replanner;
  std::optional<Scenario> adjusted_scenario;
  std::optional<StepAdjuster> adjuster;
  double next_timing_check = 0.0;  // plan time of the next step-timing check
  // A swing in the air whose target a carried shift moved (at the walk-to-run landing the other foot took off at the
  // end of the walk-to-run stance): that foot and its touchdown. It takes over its new track at the next replan that
  // succeeds (the one at the carry's touchdown, normally), as a moved footstep's swing does.
  std::optional<std::pair<std::size_t, double>> carried_swing;
  if (replanner != nullptr) result.control = o.step_adjustment ? "replan_step_adjust" : "replan";
  if (replanner != nullptr && o.step_adjustment) {
    if (replanner->scenario() == nullptr)
      throw std::invalid_argument("simulate: step adjustment: expected a Replanner built from a scenario, got one "
                                  "built from stages");
    adjusted_scenario = *replanner->scenario();
    StepAdjustmentOptions step_options = *o.step_adjustment;
    // On stones (stepping stones, floor errors) a foothold may move only within its own stone: by at most that
    // stone's margin around its sole (kStoneMargin, kFloorPatchMargin, less next to a floor error: stone_margin())
    // less kLandingTolerance, the soles' landing stray. A footstep moved by the whole margin lands with its edge on
    // the stone's: on stepping-stones.yaml a running footstep moved 3 cm of 3 landed with two corners over the edge,
    // which slid back onto the stone's top 8 cm above them (251 kN for a millisecond, the hip pitch at 2.1 kN m).
    // The stones are centred on the footholds (simulation_ground), 1 cm: the same test as its shared stones'.
    if (!setup.stones.empty()) {
      step_options.carry_shift = false;  // each foothold stays on its own stone: no shift carries into the next
      step_options.footstep_max_shift.clear();
      for (const Sequence& q : adjusted_scenario->sequences)
        for (const Footstep& f : q.footsteps) {
          double room = std::numeric_limits<double>::infinity();
          for (const GroundBox& b : setup.stones)
            if ((b.center.head<2>() - f.position.head<2>()).norm() < 0.01)
              room = std::min({room, b.half_extents.x() - 0.5 * pc.foot_length, b.half_extents.y() - 0.5 * pc.foot_width});
          WALKRUN_CHECK(std::isfinite(room), "a stone under every foothold when there are stones");
          step_options.footstep_max_shift.push_back(std::max(0.0, room - kLandingTolerance));
        }
    }
    adjuster.emplace(*adjusted_scenario, step_options);
  }
  // What the controller reads: the measured state delay_ticks ticks late, the dynamics as the nominal model's. A
  // uniform mass scaling (with_scaled_masses) scales M, h (gravity and velocity terms alike) and L by 1 + F and
  // leaves the kinematics and the mass centre unchanged, so dividing those three by 1 + F gives the nominal model
  // at the measured state (to rounding). Without a delay or mass error the controller reads the state itself.
  const bool measurement_disturbed = *delay_ticks > 0 || o.mass_error != 0.0;
  DelayLine<RobotState> delayed(static_cast<std::size_t>(*delay_ticks));

  const detail::ControlCallback control = [&](const RobotState& s, const detail::WorldMeasurements& m,
                                              Eigen::VectorXd& tau) -> bool {
    const auto c0 = std::chrono::steady_clock::now();
    const double tp = s.time - o.settle;  // plan time
    // What the controller and the replanner read (`sensed`): the state itself, or delayed and as the nominal model's.
    const RobotState* sensed = &s;
    if (measurement_disturbed) {
      RobotState nominal = s;
      if (o.mass_error != 0.0) {
        nominal.mass_matrix /= 1.0 + o.mass_error;
        nominal.bias /= 1.0 + o.mass_error;
        nominal.angular_momentum /= 1.0 + o.mass_error;
      }
      sensed = &delayed.push(std::move(nominal));
    }
    if (replanner != nullptr && tp >= 0.0 && tp < duration - o.replan_stop_before_end) {
      // The measurement is on the plan's clock at the tick it was taken (a delayed one at its own, earlier time).
      const MeasuredState measured{std::max(0.0, sensed->time - o.settle), sensed->com, sensed->com_velocity};
      // A moved footstep: the simulation's own Replanner moves to the adjusted scenario, and its replan from the
      // measured state is the reference (and its later replans continue it).
      // The swing of `foot` toward a moved or retimed footstep takes over from `before` (its reference so far, blend
      // included) within kFootBlend, or half the time to its touchdown (≥ 25 ms: moves stop min_time_left /
      // running_min_time_left before it), so that it lands on the new track.
      const auto take_over_swing = [&](std::size_t foot, const PlanSample& before, double touchdown) {
        const double t_ref = std::clamp(s.time - o.settle, 0.0, duration);
        const PlanSample after = replanned->evaluate(t_ref);
        if (touchdown - t_ref > 2.0 * o.control_period)  // (a delayed measurement may come later than that)
          foot_blends[foot].start(t_ref, foot == 0 ? before.left_foot : before.right_foot,
                                  foot == 0 ? after.left_foot : after.right_foot,
                                  std::min(kFootBlend, 0.5 * (touchdown - t_ref)));
      };
      const auto move_footstep = [&](const StepAdjustment& a) {
        Footstep& step = adjusted_scenario->sequences[a.sequence].footsteps[a.footstep];
        step.position.head<2>() = a.scenario.sequences[a.sequence].footsteps[a.footstep].position.head<2>();
        const std::size_t foot = step.foot == Foot::left ? 0 : 1;
        const PlanSample before = reference_at(s.time);  // the swinging foot's reference so far, blend included
        try {
          if (adjusted_replanner)
            adjusted_replanner->move_footsteps(*adjusted_scenario);
          else
            adjusted_replanner = std::make_unique<Replanner>(*adjusted_scenario);
          replanned = adjusted_replanner->replan(measured);
          active = adjusted_replanner.get();
          take_over_swing(foot, before, a.touchdown);
          result.replans.push_back(tp);
          result.step_shifts.push_back({tp, a.sequence, a.footstep, a.shift, a.clamped});
        } catch (const std::exception&) {  // ScenarioError/PlanningError: the adjusted scenario does not plan
          ++result.replan_failures;
        }
      };
      // A retimed swing (StepAdjuster::adapt_timing): the scenario's footstep gets its new single support, the
      // simulation's Replanner is rebuilt on it (another timing: other matrices, so no move_footsteps) and replans
      // from the measured state, and the contact schedule, touchdowns and plan end follow the retimed plan.
      // `take` lets the adjuster take the timing over; false (and nothing changed but the failure count) when the
      // retimed scenario does not plan or replan: the caller then restores its footstep.
      const auto rebuild_timed = [&](const auto& take) {
        try {
          auto rebuilt = std::make_unique<Replanner>(*adjusted_scenario);
          Plan next = rebuilt->replan(measured);
          take();
          adjusted_replanner = std::move(rebuilt);
          active = adjusted_replanner.get();
          replanned = std::move(next);
        } catch (const std::exception&) {  // ScenarioError/PlanningError
          ++result.replan_failures;
          return false;
        }
        timing = &adjusted_replanner->nominal();
        schedule = {schedule_of(timing->left_foot()), schedule_of(timing->right_foot())};
        duration = timing->duration();
        list_touchdowns(tp);
        result.replans.push_back(tp);
        return true;
      };
      const auto retime_swing = [&](const StepTiming& r) {
        Footstep& step = adjusted_scenario->sequences[r.sequence].footsteps[r.footstep];
        const std::optional<double> kept = step.single_support;
        step.single_support = r.single_support;
        const std::size_t foot = step.foot == Foot::left ? 0 : 1;
        const PlanSample before = reference_at(s.time);
        if (!rebuild_timed([&] { adjuster->retime(r); })) {
          step.single_support = kept;
          return;
        }
        take_over_swing(foot, before, r.touchdown);
        result.step_timings.push_back({tp, r.sequence, r.footstep, r.previous_touchdown, r.touchdown});
      };
      // A retimed running stance (StepAdjuster::adapt_stance_timing): as a retimed swing, the swing toward it
      // unchanged (its touchdown stays; the stance's end and every later event move).
      const auto retime_stance = [&](const StanceTiming& r) {
        Footstep& step = adjusted_scenario->sequences[r.sequence].footsteps[r.footstep];
        const std::optional<double> kept = step.stance;
        step.stance = r.stance;
        if (!rebuild_timed([&] { adjuster->retime(r); })) {
          step.stance = kept;
          return;
        }
        result.step_timings.push_back(
            {tp, r.sequence, r.footstep, r.touchdown, r.touchdown, r.previous_stance, r.stance});
      };
      // Walking step adjustment first, where the replanned eCMP would leave the sole (StepAdjuster::adjust(followed,
      // unreplanned, state)).
      if (adjuster) {
        std::optional<StepAdjustment> a;
        try {
          a = adjuster->adjust(replanned ? *replanned : plan, active->nominal(), measured);
        } catch (const std::invalid_argument&) {
          a.reset();  // a state the law does not take (e.g. not finite): the fall checks below see it
        }
        if (a) move_footstep(*a);
        // Step timing, where the eCMP still leaves the sole (a limit held the footstep), at most every
        // kRetimePeriod (each check costs 14 plans: StepAdjuster::adapt_timing).
        if (o.step_adjustment->adapt_timing && tp >= next_timing_check &&
            StepAdjuster::ecmp_leaves_sole(replanned ? *replanned : plan, measured.time)) {
          next_timing_check = tp + kRetimePeriod;
          std::optional<StepTiming> r;
          try {
            r = adjuster->adapt_timing(*adjusted_scenario, measured);
          } catch (const std::exception&) {
            r.reset();  // a state or scenario the law does not take: the fall checks below see it
          }
          if (r) retime_swing(*r);
        }
      }
      bool due = false;
      while (next_touchdown < touchdowns.size() && touchdowns[next_touchdown] <= tp) {
        // A moved walking footstep has landed: the later footsteps move with it (StepAdjuster::carry), before the
        // touchdown's replan below — the simulation's Replanner first, then the adjuster; if the adjuster cannot
        // take it (its carried scenario does not plan), the Replanner goes back to the footsteps as they were.
        if (adjuster && adjusted_replanner) {
          // The followed scenario is the adjuster's nominal one with footsteps moved and swings retimed: the same
          // shape, so carried_shift does not throw.
          if (const std::optional<CarriedShift> c = adjuster->carried_shift(*adjusted_scenario, touchdowns[next_touchdown])) {
            Scenario carried = *adjusted_scenario;
            carry_into_later_footsteps(carried, *c);
            try {
              adjusted_replanner->move_footsteps(carried);
              try {
                adjuster->carry(*c);
              } catch (const std::exception&) {
                adjusted_replanner->move_footsteps(*adjusted_scenario);  // as before: it planned them
                throw;
              }
              // The other foot, if it is in the air: it lands next (the feet alternate while one of them is).
              const std::size_t other = carried.sequences[c->sequence].footsteps[c->footstep].foot == Foot::left ? 1 : 0;
              const PlanSample now = reference_at(s.time);
              if (!(other == 0 ? now.left_foot : now.right_foot).in_contact && next_touchdown + 1 < touchdowns.size())
                carried_swing.emplace(other, touchdowns[next_touchdown + 1]);
              adjusted_scenario = std::move(carried);
              result.carried_shifts.push_back({tp, c->sequence, c->footstep, c->shift, false});
            } catch (const std::exception&) {  // ScenarioError/PlanningError: the path stays where it was
              ++result.replan_failures;
            }
          }
        }
        ++next_touchdown, due = true;
      }
      if (!due) {  // the DCM error against the current reference, ξ = x + b ẋ (3.1)
        const PlanSample r = reference_at(s.time);
        due = (sensed->com + pc.b * sensed->com_velocity - r.dcm).head<2>().norm() > o.replan_dcm_threshold;
      }
      if (due) {
        bool replanned_now = false;
        try {
          // The followed reference so far (replan() changes only `replanned`), for a carried swing's hand-over.
          const std::optional<PlanSample> before =
              carried_swing ? std::optional<PlanSample>(reference_at(s.time)) : std::nullopt;
          replanned = active->replan(measured);
          result.replans.push_back(tp);
          replanned_now = true;
          if (carried_swing) {
            take_over_swing(carried_swing->first, *before, carried_swing->second);
            carried_swing.reset();
          }
        } catch (const PlanningError&) {
          ++result.replan_failures;  // keep the current reference
        }
        // Running: the next footstep follows the focus this replan moved (StepAdjuster::follow_focus).
        if (adjuster && replanned_now && replanned->evaluate(measured.time).gait == Gait::run) {
          std::optional<StepAdjustment> a;
          try {
            a = adjuster->follow_focus(*active, *replanned, measured);
          } catch (const std::invalid_argument&) {
            a.reset();  // as above
          }
          if (a) move_footstep(*a);
          // Stance timing, where a limit held the footstep short of the focus, at most every kRetimePeriod.
          if (a && a->clamped && o.step_adjustment->adapt_timing && o.step_adjustment->adapt_stance_timing &&
              tp >= next_timing_check) {
            next_timing_check = tp + kRetimePeriod;
            std::optional<StanceTiming> r;
            try {
              r = adjuster->adapt_stance_timing(*adjusted_scenario, measured);
            } catch (const std::exception&) {
              r.reset();  // as above
            }
            if (r) {
              retime_stance(*r);
              // The footstep follows the retimed stance's focus (as after any running replan).
              std::optional<StepAdjustment> b;
              try {
                b = adjuster->follow_focus(*active, *replanned, measured);
              } catch (const std::invalid_argument&) {
                b.reset();
              }
              if (b) move_footstep(*b);
            }
          }
        }
      }
    }
    // A swing starts where its foot is. A stance on a floor higher than planned (a floor error) ends with the sole
    // above the planned foothold, and the planned swing, lifting from that foothold, would press the foot into the
    // floor it stands on: in a running flight that carries ≈ 500 N for the flight's 0.2 s, and the body rises 7 cm
    // above its plan (thesis.yaml, --floor-error 6,0.02: a fall at 5.34 s in the closed loop). So at each lift-off
    // the reference takes over from the measured sole through the FootBlend hand-over, until the swing's apex (half
    // its duration, where Table 6.1's lift reaches the apex height: the offset Δ h₀₀(s) plus the lift stays above
    // the sole's start but for −3Δs² + O(s³), under 0.1 mm for Δ = 2 cm and an 8 cm lift). Only past
    // kLiftoffMismatch: below it the sole's sinking into the compliant floor, which the swing's PD closes anyway.
    if (o.start_swings_at_sole && tp >= 0.0)
      for (std::size_t side = 0; side < 2; ++side) {
        const std::optional<std::pair<double, double>> swing = schedule[side].swing_at(tp);
        if (!swing || lifted[side] == swing->first) continue;
        lifted[side] = swing->first;
        const double t_ref = std::clamp(tp, 0.0, duration);
        const PlanSample now = reference_at(s.time);  // with any blend in progress
        FootState from = side == 0 ? now.left_foot : now.right_foot;
        // The sole's start: its centre in the ground plane, and its highest corner's height. A foot that landed early
        // (on the raised floor, short of its foothold) may rock on the stone and be tilted at lift-off (by up to
        // 0.4 rad here), its centre then below the top it stood on; the sole levelled at its highest corner clears it.
        const Eigen::Isometry3d& pose = (side == 0 ? sensed->left_foot : sensed->right_foot).pose;
        Eigen::Vector3d sole = pose.translation();
        sole.z() = -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& c : corners) sole.z() = std::max(sole.z(), (pose * c).z());
        if (std::abs(sole.z() - from.position.z()) <= kLiftoffMismatch) continue;
        const FootState track = from;
        from.position = sole;
        const double half_swing = 0.5 * (swing->second - swing->first);
        if (swing->second - t_ref > 2.0 * o.control_period)
          foot_blends[side].start(t_ref, from, track, std::max(half_swing - (t_ref - swing->first), o.control_period));
      }
    ControllerReference ref;
    ref.plan = reference_at(s.time);
    ref.left_contact = tp < 0.0 ? 1.0 : schedule[0].scale(tp, o.contact_fade);
    ref.right_contact = tp < 0.0 ? 1.0 : schedule[1].scale(tp, o.contact_fade);
    // A foot that lands before its planned touchdown (a raised floor) is in contact from then on: its contact force
    // fades in as after a touchdown and the controller stops driving it toward the planned foothold below the floor
    // (which would lift the robot on that leg: docs/simulation.md, "Disturbances"). Until the planned touchdown,
    // from which the schedule has it in contact anyway.
    if (o.early_touchdown && tp >= 0.0)
      for (std::size_t side = 0; side < 2; ++side) {
        double& scale = side == 0 ? ref.left_contact : ref.right_contact;
        const std::optional<std::pair<double, double>> swing = schedule[side].swing_at(tp);
        if (!swing) {
          early_landing[side].reset();
          continue;
        }
        const double fz = (side == 0 ? m.left_force : m.right_force).z();
        if (!early_landing[side] && tp > 0.5 * (swing->first + swing->second) && fz > kCarryingForce) {
          early_landing[side] = tp;
          ++result.early_touchdowns;
        }
        if (early_landing[side])  // the fade of a touchdown at the detection tick (> 0 from that tick on)
          scale = std::clamp((tp - *early_landing[side] + o.control_period) / o.contact_fade, 0.0, 1.0);
      }
    ControllerCommand cmd;
    bool qp_ok = true;
    try {
      cmd = controller.compute(*sensed, ref);
      qp_ok = cmd.qp_status == BoxQpStatus::optimal;
    } catch (const std::exception&) {
      qp_ok = false;
    }
    if (qp_ok) {
      tau = cmd.torques;
      last_tau = tau;
    } else {
      ++result.qp_failures;
      tau = last_tau;  // hold the last good torques for this tick
    }
    const double tick_s = m.read_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    if (o.record_qp_every > 0 && tick % o.record_qp_every == 0 && recorded < o.record_qp_limit && qp_ok) {
      result.qps.push_back(controller.last_qp());
      ++recorded;
    }
    ++tick;
    if (tp < -1e-12) result.settle_com.push_back(s.com);
    if (tp >= -1e-12) {
      for (int side = 0; side < 2; ++side) {  // stance slip (SimulationResult::max_stance_slip)
        const bool carrying = (side == 0 ? ref.left_contact : ref.right_contact) >= 1.0 &&
                              (side == 0 ? m.left_force : m.right_force).z() > kCarryingForce;
        const Eigen::Vector2d sole = (side == 0 ? s.left_foot : s.right_foot).pose.translation().head<2>();
        std::optional<Eigen::Vector2d>& anchor = stance_anchor[static_cast<std::size_t>(side)];
        if (!carrying) anchor.reset();
        else if (!anchor) anchor = sole;
        else result.max_stance_slip = std::max(result.max_stance_slip, (sole - *anchor).norm());
      }
      SimulationTick row;
      row.t = tp;
      row.ref_com = ref.plan.com;
      row.sim_com = s.com;
      row.ref_dcm = ref.plan.dcm;
      row.sim_dcm = s.com + pc.b * s.com_velocity;  // (3.1)
      row.ref_vrp = ref.plan.vrp;
      row.des_vrp = qp_ok ? cmd.dcm.vrp : Eigen::Vector3d::Constant(std::nan(""));
      row.left_force = m.left_force;
      row.right_force = m.right_force;
      row.ref_heading = torso_heading(ref.plan).yaw;
      row.gait = ref.plan.gait;
      row.sim_heading = std::atan2(s.torso.pose.linear()(1, 0), s.torso.pose.linear()(0, 0));
      row.torso_tilt = std::acos(std::clamp(s.torso.pose.linear()(2, 2), -1.0, 1.0));
      row.torques = tau;
      row.joint_angles = s.joint_positions;
      row.stop_torques = m.stop_torques;
      for (const auto& [hand, shoulder] : arms)
        row.hand_above_shoulder = std::max(row.hand_above_shoulder, m.link_poses[hand].translation().z() -
                                                                        m.link_poses[shoulder].translation().z());
      result.ticks.push_back(std::move(row));
      result.qp_seconds.push_back(qp_ok ? cmd.qp_seconds : 0.0);
      result.tick_seconds.push_back(tick_s);
      if (o.frame_period > 0.0 && tp >= next_frame - 1e-9) {
        result.frames.push_back({tp, m.link_poses});
        next_frame += o.frame_period;
        if (o.on_frame) o.on_frame(result, result.frames.back());
      }
    }
    if (o.progress && s.time >= next_progress) {
      o.progress(std::min(1.0, s.time / t_end));
      next_progress += 0.01 * t_end;
    }
    // Falls (ch. 8's criterion and this project's guards): CoM below 60 % of the standing height, a body other than
    // the feet near the ground, a diverging state, the wall-time watchdog.
    auto fall = [&](std::string why) {
      result.fell = true;
      result.fell_at = tp;
      result.fall_reason = std::move(why);
      return false;
    };
    if (!s.com.allFinite() || !s.com_velocity.allFinite()) return fall("the state is not finite");
    const double ground = std::min(s.left_foot.pose.translation().z(), s.right_foot.pose.translation().z());
    if (s.com.z() - std::max(ground, setup.floor_z) < 0.6 * result.standing_com_height)
      return fall("CoM below 60 % of its standing height");
    for (const std::size_t i : non_feet)
      if (m.link_poses[i].translation().z() < setup.floor_z + 0.05)
        return fall("link " + model.links[i].name + " touched the ground");
    if ((s.com - ref.plan.com).norm() > 0.5) return fall("CoM more than 0.5 m from its reference");
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() > o.max_wall_seconds)
      return fall("watchdog: wall time above " + std::to_string(o.max_wall_seconds) + " s");
    return true;
  };
  world.set_configuration(base, q0);
  const double reached = world.run(t_end, control);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.simulated_seconds = reached;
  if (!world.integrator_failure().empty() && !result.fell) {
    // The integrator gave up on a violent state (a robot thrown by a push): a run that cannot go on is not survived.
    result.fell = true;
    result.fell_at = reached - o.settle;
    std::string why;  // Simbody's message on one line, whitespace runs collapsed, at most 200 characters
    for (const char c : world.integrator_failure())
      if (!std::isspace(static_cast<unsigned char>(c))) why += c;
      else if (!why.empty() && why.back() != ' ') why += ' ';
    why = std::regex_replace(why, std::regex("SimTK Exception thrown at [^ ]*:[0-9]+: "), "");  // Simbody's source lines
    result.fall_reason = "the integrator failed: " + why.substr(0, 200);
  }
  const detail::IntegratorStats stats = world.integrator_stats();
  result.integrator_steps = stats.steps;
  result.integrator_realizations = stats.realizations;
  result.integrator_error_test_failures = stats.error_test_failures;
  result.plan_duration = duration;  // the retimed plan's, when a swing was retimed: the hold starts at its end
  result.stance_knees = stance_knees(model, o.links, *timing, result);
  if (o.progress) o.progress(1.0);
  return result;
}

}  // namespace

}  // namespace walkrun
