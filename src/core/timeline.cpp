#include "walkrun/core/timeline.h"

#include <algorithm>
#include <string>

#include "walkrun/core/check.h"

namespace walkrun {

namespace {

/// The two walking eCMP waypoints on support foot `centre` (ch. 6): both at the centre, or
/// heel-to-toe along the step direction `step` (horizontal; zero when stepping in place).
std::pair<Eigen::Vector3d, Eigen::Vector3d> support_waypoints(const Scenario& s, const Eigen::Vector3d& centre,
                                                              Eigen::Vector3d step) {
  if (s.walking.ecmp == EcmpPlacement::foot_center) return {centre, centre};
  step.z() = 0.0;
  const double len = step.norm();
  const Eigen::Vector3d dir = len > 1e-9 ? Eigen::Vector3d(step / len) : Eigen::Vector3d::Zero();
  return {centre - s.walking.heel_to_toe * dir, centre + s.walking.heel_to_toe * dir};
}

}  // namespace

Timeline build_timeline(const Scenario& s) {
  for (std::size_t i = 0; i < s.sequences.size(); ++i)
    if (s.sequences[i].gait == Gait::run)
      throw ScenarioError("sequences[" + std::to_string(i) + "].gait",
                          "expected walk: run sequences are not supported yet", "run");
  Timeline tl;
  tl.left_foot = FootTrack(s.start_left);
  tl.right_foot = FootTrack(s.start_right);

  // Walk and run alternate and the plan starts and ends walking (validate()), so without runs it is one
  // walk sequence from standing to standing.
  WALKRUN_CHECK(s.sequences.size() == 1, "a walk-only scenario has exactly one sequence");
  const std::vector<Footstep>& steps = s.sequences.front().footsteps;

  Eigen::Vector3d left = s.start_left, right = s.start_right;
  std::vector<Eigen::Vector3d> ecmp;
  double t = 0.0;
  auto add_phase = [&](double duration, PhaseKind kind, std::vector<Eigen::Vector3d> support) {
    tl.phases.push_back(TimelinePhase{t, t + duration, Gait::walk, kind, std::move(support), 0});
    t += duration;
  };

  WalkingWaypoints walk;
  walk.first_phase = 0;
  const Eigen::Vector3d stand_start = 0.5 * (left + right);
  ecmp.push_back(stand_start);  // standing eCMP between the feet (ch. 6)
  ecmp.push_back(stand_start);  // computed by 5.2.5
  walk.computed_rows.push_back(1);
  add_phase(s.walking.transfer, PhaseKind::double_support, {left, right});
  add_phase(s.walking.transfer, PhaseKind::double_support, {left, right});

  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Footstep& f = steps[k];
    Eigen::Vector3d& swing = f.foot == Foot::left ? left : right;
    const Eigen::Vector3d& support = f.foot == Foot::left ? right : left;
    const auto [heel, toe] = support_waypoints(s, support, f.position - swing);
    ecmp.push_back(heel);
    ecmp.push_back(toe);
    // Single support on `support`; the other foot swings to f (Table 6.1), apex clearance above the higher foothold.
    FootTrack& track = f.foot == Foot::left ? tl.left_foot : tl.right_foot;
    track.add_swing(t, f.position, std::max(swing.z(), f.position.z()) + s.swing.height, s.walking.single_support);
    add_phase(s.walking.single_support, PhaseKind::single_support, {support});
    swing = f.position;
    if (k + 1 < steps.size())
      add_phase(s.walking.double_support, PhaseKind::double_support, {left, right});
  }

  const Eigen::Vector3d stand_end = 0.5 * (left + right);
  ecmp.push_back(stand_end);  // computed by 5.2.5
  walk.computed_rows.push_back(static_cast<Eigen::Index>(ecmp.size()) - 1);
  ecmp.push_back(stand_end);  // standing eCMP between the final feet
  add_phase(s.walking.transfer, PhaseKind::double_support, {left, right});
  add_phase(s.walking.transfer, PhaseKind::double_support, {left, right});

  walk.ecmp.resize(static_cast<Eigen::Index>(ecmp.size()), 3);
  for (std::size_t i = 0; i < ecmp.size(); ++i) walk.ecmp.row(static_cast<Eigen::Index>(i)) = ecmp[i].transpose();
  tl.walks.push_back(std::move(walk));
  return tl;
}

}  // namespace walkrun
