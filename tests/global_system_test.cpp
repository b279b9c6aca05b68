// The global horizontal system (5.46)/(5.47): the sparse bordered solve against the thesis' dense route
// U = (I − G)⁻¹T with K_tcm⁻¹K_wpc (5.50)–(5.53) (explicit_inverse_solution()); the layout and waypoint counts (Fig. 5.3); the walk-only
// case against the ch. 3 recursions; linear sparsity.
#include <boost/test/unit_test.hpp>
#include <Eigen/Dense>
#include <random>

#include "test_support.h"
#include "walkrun/core/planner.h"
#include "walkrun/io/scenario_yaml.h"
#include "walkrun/verify/solver_check.h"

using namespace walkrun;

namespace {

void check_dense_agrees(const Scenario& s) {
  const PlanStages st = plan_stages(s);
  // The printed route: (5.47) with an explicit inverse, then (5.50)–(5.53) (verify/solver_check.cpp).
  const Eigen::MatrixXd dense = explicit_inverse_solution(st.system).topRows(st.system.layout.waypoints);
  const double scale = dense.cwiseAbs().maxCoeff();
  // Relative agreement 1e-10: both are backward stable; the explicit inverses add κ(I − G)·ε with
  // κ ≲ 1e4 on these systems (condest is reported and checked below).
  BOOST_TEST((dense - Eigen::MatrixXd(st.solution.waypoints)).cwiseAbs().maxCoeff() <= 1e-10 * scale);
  BOOST_TEST(st.solution.condest > 1.0);
  BOOST_TEST(st.solution.condest < 1e6);
  // Each row of the bordered system holds: residual at rounding level after refinement.
  const BorderedSystem k = bordered_system(st.system);
  Eigen::MatrixXd x(k.matrix.rows(), 2);
  x << st.solution.waypoints, st.solution.targets.row(st.system.layout.free_targets[0]),
      st.solution.targets.row(st.system.layout.free_targets[1]);
  BOOST_TEST((k.matrix * x - k.rhs).cwiseAbs().maxCoeff() <= 1e-13 * (1 + scale));
}

}  // namespace

BOOST_AUTO_TEST_CASE(sparse_solve_matches_the_dense_formulas_on_shipped_scenarios) {
  for (const auto& file : test::shipped_scenarios())
    BOOST_TEST_CONTEXT(file.filename().string()) { check_dense_agrees(load_scenario(file)); }
}

BOOST_AUTO_TEST_CASE(sparse_solve_matches_the_dense_formulas_on_random_scenarios) {
  std::mt19937 rng(547);
  for (int trial = 0; trial < 200; ++trial)
    BOOST_TEST_CONTEXT("trial " << trial) { check_dense_agrees(test::random_walk_run(rng)); }
}

BOOST_AUTO_TEST_CASE(thesis_layout_and_counts) {
  const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  const PlanStages st = plan_stages(s);
  const GlobalLayout& L = st.system.layout;
  BOOST_TEST(L.walks.size() == 3u);
  BOOST_TEST(L.runs.size() == 2u);
  // Runs: 3 footsteps + the two transition stances = 5 stances, 2·5 + 4 = 14 waypoints as in Fig. 5.3.
  for (const GlobalLayout::Run& r : L.runs) {
    BOOST_TEST(r.stances == 5);
    BOOST_TEST(r.size() == 14);
  }
  // Walks: 2N waypoints (5.39) — the middle walk 3 supports · 2 = 6 VRP waypoints, 12 waypoints as in Fig. 5.3;
  // the first walk also has the start foot s_0 and the standing + computed waypoints (10 → 20), the last walk
  // two supports and the computed + standing waypoints (6 → 12). docs/math.md explains the difference.
  BOOST_TEST(2 * L.walks[0].size == 20);
  BOOST_TEST(2 * L.walks[1].size == 12);
  BOOST_TEST(2 * L.walks[2].size == 12);
  BOOST_TEST(L.waypoints == 72);
  BOOST_TEST(L.targets == 28);
  BOOST_TEST(st.solution.unknowns == 74);
  // Sequences are stacked in order, without gaps.
  BOOST_TEST(L.runs[0].first == L.walks[0].first + 2 * L.walks[0].size);
  BOOST_TEST(L.walks[1].first == L.runs[0].first + L.runs[0].size());
  BOOST_TEST(L.walks[2].first + 2 * L.walks[2].size == L.waypoints);
}

BOOST_AUTO_TEST_CASE(global_matrix_has_a_bounded_number_of_entries_per_row) {
  // Local form: every row is one thesis equation with ≤ 5 waypoint couplings (a stance map row: χ_TD, χ̇_TO and up
  // to two accelerations, or a CoM step: ξ and x), so nnz(G) = O(N_wp) and the solve is linear in the steps.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    const PlanStages st = plan_stages(test::random_walk_run(rng));
    Eigen::SparseMatrix<double, Eigen::RowMajor> G = st.system.G;
    for (Eigen::Index r = 0; r < G.rows(); ++r) BOOST_TEST(G.row(r).nonZeros() <= 4);
    BOOST_TEST(st.solution.nonzeros <= 5 * st.solution.unknowns);
  }
}

BOOST_AUTO_TEST_CASE(walk_only_global_solve_equals_the_chapter_3_recursions) {
  std::mt19937 rng(33);
  for (int trial = 0; trial < 100; ++trial) {
    const Scenario s = test::random_walk(rng);
    const PlanStages st = plan_stages(s);
    const WalkingWaypoints& w = st.timeline.walks.front();
    const std::vector<WalkingPhase> phases = walking_phases(st.timeline, w, st.constants.b);
    WaypointMatrix vrp = w.ecmp;
    vrp.col(2).array() += st.constants.vrp_height;
    vrp = solve_rest_waypoints(phases, vrp, w.computed_rows[0], w.computed_rows[1]);  // (5.50)–(5.53) in O(N)
    const WaypointMatrix dcm = dcm_waypoints(phases, vrp, vrp.bottomRows<1>());        // (3.27)
    const WaypointMatrix com = com_waypoints(phases, vrp, dcm, vrp.topRows<1>());      // (3.33)
    const GlobalLayout::Walk& gw = st.system.layout.walks.front();
    // Two O(N) routes to the same waypoints; exponential weights ≤ e^{T/b} ≈ 40 amplify rounding of O(1) m values.
    for (Eigen::Index k = 0; k < w.size(); ++k) {
      BOOST_TEST((st.solution.waypoints.row(gw.dcm(k)) - dcm.row(k).head<2>()).cwiseAbs().maxCoeff() <= 1e-11);
      BOOST_TEST((st.solution.waypoints.row(gw.com(k)) - com.row(k).head<2>()).cwiseAbs().maxCoeff() <= 1e-11);
      BOOST_TEST((st.solution.targets.row(gw.vrp(k)) - vrp.row(k).head<2>()).cwiseAbs().maxCoeff() <= 1e-11);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_reused_solver_gives_the_fresh_solve_bit_for_bit) {
  // GlobalSolver keeps KLU's symbolic analysis for systems of the same pattern; a pattern change re-analyses.
  const PlanStages thesis = plan_stages(load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml"));
  const PlanStages walk = plan_stages(load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "walk.yaml"));
  std::mt19937 rng(5);
  const PlanStages random = plan_stages(test::random_walk_run(rng));
  GlobalSolver solver;
  for (const PlanStages* st : {&thesis, &thesis, &walk, &thesis, &random, &random}) {
    const BorderedSystem k = bordered_system(st->system);
    const SparseSolution fresh = solve_sparse(k.matrix, k.rhs);  // analysis + factorisation from scratch
    const GlobalSolution reused = solver.solve(st->system);
    BOOST_TEST((reused.waypoints.array() == fresh.x.topRows(st->system.layout.waypoints).array()).all());
    BOOST_TEST(reused.condest == fresh.condest);
    BOOST_TEST(reused.rcond == fresh.rcond);
  }
  // Without the condition estimate the solution is the same and condest says it was not computed.
  const GlobalSolution no_estimate = solver.solve(thesis.system, SparseSolver::klu, false);
  BOOST_TEST((no_estimate.waypoints.array() == thesis.solution.waypoints.array()).all());
  BOOST_TEST(no_estimate.condest == -1.0);
}

BOOST_AUTO_TEST_CASE(the_bordered_matrix_is_I_minus_G_with_the_rest_rows) {
  // bordered_system() writes compressed storage directly; rebuild K = [I − G, −T_F; R, 0] densely here.
  for (const char* name : {"thesis.yaml", "stepping-stones.yaml"}) {
    const PlanStages st = plan_stages(load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / name));
    const GlobalLayout& L = st.system.layout;
    const Eigen::Index n = L.waypoints;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 2, n + 2);
    K.topLeftCorner(n, n) = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd(st.system.G);
    const Eigen::MatrixXd T(st.system.T);
    for (int q = 0; q < 2; ++q) {
      K.col(n + q).head(n) = -T.col(L.free_targets[static_cast<std::size_t>(q)]);
      K(n + q, L.rest_waypoints[static_cast<std::size_t>(q)]) = 1.0;
    }
    const BorderedSystem b = bordered_system(st.system);
    BOOST_TEST((Eigen::MatrixXd(b.matrix) - K).cwiseAbs().maxCoeff() == 0.0);  // the same entries, not recomputed
  }
}
