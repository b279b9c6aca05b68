#include <boost/test/unit_test.hpp>

#include "walkrun/core/timeline.h"

using namespace walkrun;

namespace {
Scenario three_steps(EcmpPlacement ecmp) {
  Scenario s;
  s.walking.ecmp = ecmp;
  s.sequences = {Sequence{Gait::walk,
                          {Footstep{Foot::right, {0.25, -0.1, 0.0}}, Footstep{Foot::left, {0.5, 0.1, 0.0}},
                           Footstep{Foot::right, {0.75, -0.1, 0.0}}}}};
  return s;
}
}  // namespace

BOOST_AUTO_TEST_CASE(walk_phases_supports_and_waypoints) {
  const Scenario s = three_steps(EcmpPlacement::foot_center);
  const Timeline tl = build_timeline(s);
  // n = 3 footsteps: 2n + 3 = 9 phases, 2n + 4 = 10 waypoints.
  BOOST_TEST(tl.phases.size() == 9u);
  BOOST_TEST(tl.walks.size() == 1u);
  BOOST_TEST(tl.walks[0].ecmp.rows() == 10);
  BOOST_TEST((tl.walks[0].computed_rows == std::vector<Eigen::Index>{1, 8}));
  const PhaseKind expected[] = {PhaseKind::double_support, PhaseKind::double_support, PhaseKind::single_support,
                                PhaseKind::double_support, PhaseKind::single_support, PhaseKind::double_support,
                                PhaseKind::single_support, PhaseKind::double_support, PhaseKind::double_support};
  for (std::size_t i = 0; i < 9; ++i) {
    BOOST_TEST((tl.phases[i].kind == expected[i]));
    BOOST_TEST(tl.phases[i].support.size() == (expected[i] == PhaseKind::single_support ? 1u : 2u));
    if (i > 0) BOOST_TEST(tl.phases[i].t0 == tl.phases[i - 1].t1);
  }
  BOOST_TEST(tl.phases[2].duration() == s.walking.single_support, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(tl.phases[3].duration() == s.walking.double_support, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(tl.phases[0].duration() == s.walking.transfer, boost::test_tools::tolerance(1e-15));
  // First single support is on the left start foot while the right swings to its first footstep.
  BOOST_TEST((tl.phases[2].support[0] - s.start_left).norm() == 0.0);
  BOOST_TEST((tl.walks[0].ecmp.row(2) - s.start_left.transpose()).norm() == 0.0);
  BOOST_TEST((tl.walks[0].ecmp.row(0) - Eigen::RowVector3d(0, 0, 0)).norm() == 0.0);
  // Final standing point between the last two footholds.
  BOOST_TEST((tl.walks[0].ecmp.row(9) - Eigen::RowVector3d(0.625, 0.0, 0.0)).norm() <= 1e-15);
  // Swings: the right foot twice, the left once, each lasting T_SS and starting with its single support.
  BOOST_TEST(tl.right_foot.swings().size() == 2u);
  BOOST_TEST(tl.left_foot.swings().size() == 1u);
  BOOST_TEST(tl.right_foot.swings()[0].t0 == tl.phases[2].t0);
  BOOST_TEST((tl.right_foot.final_position() - Eigen::Vector3d(0.75, -0.1, 0.0)).norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(heel_to_toe_waypoints_lie_along_the_step) {
  const Scenario s = three_steps(EcmpPlacement::heel_to_toe);
  const Timeline tl = build_timeline(s);
  const double h = s.walking.heel_to_toe;
  // Support foot s_1 = first right footstep (0.25, −0.1); the left foot swings from (0, 0.1) to (0.5, 0.1): along +x.
  BOOST_TEST((tl.walks[0].ecmp.row(4) - Eigen::RowVector3d(0.25 - h, -0.1, 0)).norm() <= 1e-15);
  BOOST_TEST((tl.walks[0].ecmp.row(5) - Eigen::RowVector3d(0.25 + h, -0.1, 0)).norm() <= 1e-15);
}

BOOST_AUTO_TEST_CASE(run_sequences_are_not_supported_yet) {
  Scenario s = three_steps(EcmpPlacement::foot_center);
  s.sequences.push_back(Sequence{Gait::run, {Footstep{Foot::left, {1.0, 0.1, 0}}}});
  try {
    (void)build_timeline(s);
    BOOST_FAIL("accepted a run sequence");
  } catch (const ScenarioError& e) {
    BOOST_TEST(e.field() == "sequences[1].gait");
    BOOST_TEST(std::string(e.what()).find("not supported yet") != std::string::npos);
  }
}
