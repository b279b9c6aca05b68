#include "walkrun/core/global_system.h"

#include <string>

#include "walkrun/core/check.h"
#include "walkrun/core/errors.h"
#include "walkrun/core/mutation.h"
#include "walkrun/core/polynomial.h"

namespace walkrun {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;
using Row6 = Eigen::Matrix<double, 1, 6>;

/// Collects the entries of G and T row by row; every row is one equation of the thesis.
struct Assembly {
  Triplets g, t;
  void G(Eigen::Index r, Eigen::Index c, double v) { g.emplace_back(static_cast<int>(r), static_cast<int>(c), v); }
  void T(Eigen::Index r, Eigen::Index c, double v) { t.emplace_back(static_cast<int>(r), static_cast<int>(c), v); }
};

}  // namespace

GlobalSystem assemble_global_system(const Timeline& tl, const VerticalPlan& vp, const PlanConstants& c) {
  if (!(tl.walks.size() == tl.runs.size() + 1 && vp.walks.size() == tl.walks.size() && vp.runs.size() == tl.runs.size()))
    throw std::invalid_argument("assemble_global_system: expected a timeline of alternating walks and runs and its "
                                "vertical plan, got " + std::to_string(tl.walks.size()) + " walks, " +
                                std::to_string(tl.runs.size()) + " runs and a vertical plan of " +
                                std::to_string(vp.walks.size()) + " walks, " + std::to_string(vp.runs.size()) + " runs");
  GlobalSystem sys;
  GlobalLayout& L = sys.layout;
  L.walks.reserve(tl.walks.size());
  L.runs.reserve(tl.runs.size());
  // Layout: sequences in order, waypoints and targets alike (Fig. 5.3).
  Eigen::Index wp = 0, tg = 0;
  for (std::size_t j = 0; j < tl.walks.size(); ++j) {
    GlobalLayout::Walk w{wp, tl.walks[j].size(), tg};
    wp += 2 * w.size;
    tg += w.size;
    L.walks.push_back(w);
    if (j < tl.runs.size()) {
      GlobalLayout::Run r{wp, static_cast<Eigen::Index>(tl.runs[j].size()), tg};
      wp += r.size();
      tg += r.stances - 2;
      L.runs.push_back(r);
    }
  }
  L.waypoints = wp;
  L.targets = tg;
  const GlobalLayout::Walk& w_first = L.walks.front();
  const GlobalLayout::Walk& w_last = L.walks.back();
  L.free_targets = {w_first.vrp(tl.walks.front().computed_rows.front()),
                    w_last.vrp(tl.walks.back().computed_rows.back())};
  L.rest_waypoints = {w_first.dcm(0), w_last.com(w_last.size - 1)};
  L.rest_targets = {w_first.vrp(0), w_last.vrp(w_last.size - 1)};

  // Targets: walking VRP waypoints (x, y) — the eCMP's horizontal position (3.8) — and middle-stance foci.
  sys.targets.resize(tg, 2);
  for (std::size_t j = 0; j < tl.walks.size(); ++j)
    sys.targets.middleRows(L.walks[j].first_target, L.walks[j].size) = tl.walks[j].ecmp.leftCols<2>();
  for (std::size_t r = 0; r < tl.runs.size(); ++r)
    for (Eigen::Index i = 1; i + 1 < L.runs[r].stances; ++i)
      sys.targets.row(L.runs[r].first_target + i - 1) = tl.runs[r].focus[static_cast<std::size_t>(i)].head<2>().transpose();

  Assembly a;
  a.g.reserve(static_cast<std::size_t>(8 * wp));
  a.t.reserve(static_cast<std::size_t>(4 * wp));
  const double b = c.b;

  // --- walking rows (3.26), (3.32), (5.17), (5.19), (5.42), (5.43) ---------------------------------------------
  for (std::size_t j = 0; j < tl.walks.size(); ++j) {
    const GlobalLayout::Walk& w = L.walks[j];
    const std::vector<WalkingPhase>& phases = vp.walks[j].phases;
    const Eigen::Index n = w.size;
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
      const WalkingPhase& ph = phases[static_cast<std::size_t>(k)];
      // (3.26): ξ_k = α_ξ,0 v_k + β_ξ,0 v_{k+1} + γ_ξ,0 ξ_{k+1}.
      const DcmWeights d = ph.dcm_weights(0.0);
      a.G(w.dcm(k), w.dcm(k + 1), d.gamma);
      a.T(w.dcm(k), w.vrp(k), d.alpha);
      a.T(w.dcm(k), w.vrp(k + 1), d.beta);
      // (3.32): x_{k+1} = α_x,T v_k + β_x,T v_{k+1} + γ_x,T ξ_{k+1} + δ_x,T x_k.
      const ComWeights x = ph.com_weights(ph.duration());
      a.G(w.com(k + 1), w.com(k), x.delta);
      // mutant waypoint_off_by_one: ξ_k instead of ξ_{k+1} in (3.32).
      a.G(w.com(k + 1), mutation::active(mutation::Mutant::waypoint_off_by_one) ? w.dcm(k) : w.dcm(k + 1), x.gamma);
      a.T(w.com(k + 1), w.vrp(k), x.alpha);
      a.T(w.com(k + 1), w.vrp(k + 1), x.beta);
    }
    if (j + 1 == tl.walks.size()) {
      a.T(w.dcm(n - 1), w.vrp(n - 1), 1.0);  // (5.43): ξ_N,w_N = v_N,w_N
    } else {
      const GlobalLayout::Run& r = L.runs[j];
      // ① (5.19): ξ_N,w_j = χ_TD,1,r_j + b χ̇_TD,1,r_j (the DCM definition (3.1) at the touchdown).
      a.G(w.dcm(n - 1), r.touchdown(0), 1.0);
      a.G(w.dcm(n - 1), r.touchdown_velocity(), b);
    }
    if (j == 0) {
      a.T(w.com(0), w.vrp(0), 1.0);  // (5.42): x_1,w_1 = v_1,w_1
    } else {
      a.G(w.com(0), L.runs[j - 1].takeoff_position(), 1.0);  // ④ (5.17): x_1,w_{j+1} = χ_TO,N,r_j
    }
  }

  // --- running rows (4.28), (4.29), (5.15), (5.16), (5.18), (5.20)–(5.22), with (5.24) --------------------------
  const Row6 velocity_row = time_row<6>(0.0, 1);  // b_i = t_χ̇ᵀ(0) (4.29)/(5.18)
  sys.stance_maps.resize(tl.runs.size());
  sys.focus_targets.resize(tl.runs.size());
  for (std::size_t r = 0; r < tl.runs.size(); ++r) {
    const GlobalLayout::Run& R = L.runs[r];
    const RunningStances& rs = tl.runs[r];
    const RunVertical& rv = vp.runs[r];
    const GlobalLayout::Walk& prev = L.walks[r];
    const GlobalLayout::Walk& next = L.walks[r + 1];
    const Eigen::Index n = R.stances;
    auto Ts = [&rs](Eigen::Index i) { return rs.params[static_cast<std::size_t>(i)].stance; };  // T_s,i
    std::vector<HorizontalStanceMap>& maps = sys.stance_maps[r];
    std::vector<Eigen::Index>& focus = sys.focus_targets[r];
    maps.reserve(static_cast<std::size_t>(n));
    focus.reserve(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      StanceMapOptions o;
      o.free_touchdown_acceleration = i == 0;
      o.free_takeoff_acceleration = i + 1 == n;
      o.quadrature_order = (o.free_touchdown_acceleration || o.free_takeoff_acceleration)
                               ? transition_quadrature_order(rv.stances[static_cast<std::size_t>(i)].coefficients, Ts(i), c.gravity)
                               : 8;  // StanceMapOptions
      const double Tf = i + 1 < n ? rv.flights[static_cast<std::size_t>(i)] : 0.0;  // T_f,N = 0 (docs/math.md)
      try {
        maps.push_back(horizontal_stance_map(rv.stances[static_cast<std::size_t>(i)].coefficients, Ts(i), Tf,
                                             rs.focus[static_cast<std::size_t>(i)].z(), c.gravity, o));
      } catch (const PlanningError& e) {
        throw PlanningError(std::nullopt, "stance " + std::to_string(i + 1), e.reason(), e.limit())
            .in_sequence(rs.sequence, "run");
      }
      // Transition stances focus on the adjacent walking eCMP waypoints: the same targets as those VRP waypoints.
      focus.push_back(i == 0 ? prev.vrp(prev.size - 1) : (i + 1 == n ? next.vrp(0) : R.first_target + i - 1));
    }
    // Row `row` gets c · P_χ,i with P_χ,i from (5.24): a_p χ_TD,i + a_v χ̇_TO,i + a_atd χ̈_TD,1 + a_ato χ̈_TO,N + e⊕ χ_foot,i.
    auto add_P = [&](Eigen::Index row, const Row6& coeff, Eigen::Index i) {
      const HorizontalStanceMap& m = maps[static_cast<std::size_t>(i)];
      a.G(row, R.touchdown(i), coeff.dot(m.a_p));
      a.G(row, R.takeoff_velocity(i), coeff.dot(m.a_v));
      if (i == 0) a.G(row, R.touchdown_acceleration(), coeff.dot(m.a_atd));
      if (i + 1 == n) a.G(row, R.takeoff_acceleration(), coeff.dot(m.a_ato));
      a.T(row, focus[static_cast<std::size_t>(i)], coeff.dot(m.e_foot));
    };
    const Eigen::Index x_prev = prev.com(prev.size - 1), v_prev = prev.vrp(prev.size - 1);
    a.G(R.touchdown(0), x_prev, 1.0);                  // ③ (5.15): χ_TD,1 = x_N,w_j
    add_P(R.touchdown_velocity(), velocity_row, 0);    // (5.18): χ̇_TD,1 = b_1 P_χ,1
    a.G(R.touchdown_acceleration(), x_prev, 1.0 / (b * b));  // ⑦ (5.21): χ̈_TD,1 = (x_N,w_j − v_N,w_j)/b²
    a.T(R.touchdown_acceleration(), v_prev, -1.0 / (b * b));
    for (Eigen::Index i = 0; i + 1 < n; ++i) {
      add_P(R.takeoff_velocity(i), velocity_row, i + 1);  // (4.29): χ̇_TO,i = b_{i+1} P_χ,i+1
      const double Tf = vp.runs[r].flights[static_cast<std::size_t>(i)];
      const Row6 f = time_row<6>(Ts(i), 0) + Tf * time_row<6>(Ts(i), 1);  // f_i (4.18)/(4.28)
      add_P(R.touchdown(i + 1), f, i);                            // (4.28): χ_TD,i+1 = f_i P_χ,i
    }
    add_P(R.takeoff_position(), time_row<6>(Ts(n - 1), 0), n - 1);  // (5.16): χ_TO,N = l_N P_χ,N
    const Eigen::Index x_next = next.com(0), xi_next = next.dcm(0), v_next = next.vrp(0);
    // mutant takeoff_velocity_factor: ⑥ with 1/b² (the factor of ⑧ copied), instead of 1/b.
    const double to_factor = mutation::active(mutation::Mutant::takeoff_velocity_factor) ? 1.0 / (b * b) : 1.0 / b;
    a.G(R.takeoff_velocity(n - 1), xi_next, to_factor);  // ⑥ (5.20): χ̇_TO,N = (ξ_1,w_{j+1} − x_1,w_{j+1})/b
    a.G(R.takeoff_velocity(n - 1), x_next, -to_factor);
    a.G(R.takeoff_acceleration(), x_next, 1.0 / (b * b));  // ⑧ (5.22): χ̈_TO,N = (x_1,w_{j+1} − v_1,w_{j+1})/b²
    a.T(R.takeoff_acceleration(), v_next, -1.0 / (b * b));
  }

  sys.G.resize(wp, wp);
  sys.G.setFromTriplets(a.g.begin(), a.g.end());
  sys.T.resize(wp, tg);
  sys.T.setFromTriplets(a.t.begin(), a.t.end());
  return sys;
}

BorderedSystem bordered_system(const GlobalSystem& sys) {
  // K = [I − G, −T_F; R, 0] assembled column by column straight into compressed storage (no triplet sort): column
  // j < n holds the entries of −G's column j with 1 added on the diagonal, then the rest rows (5.51)/(5.52) that
  // read waypoint j; columns n, n + 1 are −T's free-target columns.
  const GlobalLayout& L = sys.layout;
  const Eigen::Index n = L.waypoints, m = n + 2;
  BorderedSystem out;
  out.rhs.setZero(m, 2);
  const Eigen::SparseMatrix<double>& G = sys.G;
  const Eigen::SparseMatrix<double>& T = sys.T;
  if (!G.isCompressed() || !T.isCompressed() || G.rows() != n || G.cols() != n || T.rows() != n)
    throw std::invalid_argument("bordered_system: expected the compressed G (N_wp²) and T (N_wp rows) of "
                                "assemble_global_system");
  Eigen::SparseMatrix<double>& K = out.matrix;
  K.resize(m, m);
  K.reserve(G.nonZeros() + n + 2 + T.col(L.free_targets[0]).nonZeros() + T.col(L.free_targets[1]).nonZeros());
  auto rest_row = [&](Eigen::Index j) -> int {
    return j == L.rest_waypoints[0] ? 0 : (j == L.rest_waypoints[1] ? 1 : -1);
  };
  for (Eigen::Index j = 0; j < n; ++j) {
    K.startVec(j);
    bool diagonal = false;
    for (Eigen::SparseMatrix<double>::InnerIterator it(G, j); it; ++it) {
      if (!diagonal && it.row() > j) {
        K.insertBack(j, j) = 1.0;
        diagonal = true;
      }
      if (it.row() == j) {
        K.insertBack(j, j) = 1.0 - it.value();
        diagonal = true;
      } else {
        K.insertBack(it.row(), j) = -it.value();
      }
    }
    if (!diagonal) K.insertBack(j, j) = 1.0;
    const int q = rest_row(j);
    if (q >= 0) K.insertBack(n + q, j) = 1.0;  // (5.51)/(5.52): ξ_1,w_1 = v_1,w_1 and x_N,w_N = v_N,w_N
  }
  // T X = T_K X_K + T_F X_F: the free targets move to the left as unknowns n, n + 1.
  for (int q = 0; q < 2; ++q) {
    K.startVec(n + q);
    for (Eigen::SparseMatrix<double>::InnerIterator it(T, L.free_targets[static_cast<std::size_t>(q)]); it; ++it)
      K.insertBack(it.row(), n + q) = -it.value();
  }
  K.finalize();
  for (int col = 0; col < T.outerSize(); ++col) {
    if (col == L.free_targets[0] || col == L.free_targets[1]) continue;
    for (Eigen::SparseMatrix<double>::InnerIterator it(T, col); it; ++it)
      out.rhs.row(it.row()) += it.value() * sys.targets.row(col);
  }
  for (int q = 0; q < 2; ++q) out.rhs.row(n + q) = sys.targets.row(L.rest_targets[static_cast<std::size_t>(q)]);
  return out;
}

GlobalSolution GlobalSolver::solve(const GlobalSystem& sys, SparseSolver solver, bool condition_estimate) {
  BorderedSystem k = bordered_system(sys);
  k.matrix.makeCompressed();
  const Eigen::Index n = sys.layout.waypoints;
  GlobalSolution out;
  try {
    const bool same = factorization_ && factorization_->solver() == solver && factorization_->same_pattern(k.matrix);
    if (same && mutation::active(mutation::Mutant::stale_factorisation)) {
      // mutant stale_factorisation: the same pattern taken for the same matrix — the previous numeric factors (and
      // values) are kept, so the new right-hand side is solved with the old system.
    } else {
      if (same)
        factorization_->set_values(k.matrix);
      else
        factorization_.emplace(k.matrix, solver);
      factorization_->factor();
    }
    SparseFactorization& f = *factorization_;
    const Eigen::MatrixXd x = f.solve(k.rhs);
    if (!x.allFinite())
      throw std::runtime_error(std::string(to_string(solver)) + ": the solution is not finite (rcond " +
                               std::to_string(f.rcond()) + ")");
    out.waypoints = x.topRows(n);
    out.targets = sys.targets;
    for (int q = 0; q < 2; ++q) out.targets.row(sys.layout.free_targets[static_cast<std::size_t>(q)]) = x.row(n + q);
    out.solver = solver;
    out.unknowns = k.matrix.rows();
    out.nonzeros = f.matrix_nonzeros();
    out.factor_nonzeros = f.factor_nonzeros();
    out.rcond = f.rcond();
    out.condest = condition_estimate ? f.condest() : -1.0;
  } catch (const std::runtime_error& e) {  // singular, or a solution that overflowed
    factorization_.reset();
    throw PlanningError(std::nullopt, "global system", std::string("expected a regular system, got: ") + e.what(),
                        "a non-singular (I − G) with the rest rows (5.47), (5.50)–(5.53)");
  }
  return out;
}

GlobalSolution solve_global_system(const GlobalSystem& sys, SparseSolver solver, bool condition_estimate) {
  thread_local GlobalSolver workspace;
  return workspace.solve(sys, solver, condition_estimate);
}

Eigen::Matrix<double, 6, 2> stance_coefficients(const GlobalSystem& sys, const GlobalSolution& sol, std::size_t r,
                                                std::size_t i) {
  const GlobalLayout::Run& R = sys.layout.runs[r];
  const HorizontalStanceMap& m = sys.stance_maps[r][i];
  const auto ii = static_cast<Eigen::Index>(i);
  // (5.56) = (5.24) row by row.
  Eigen::Matrix<double, 6, 2> P = m.a_p * sol.waypoints.row(R.touchdown(ii)) +
                                  m.a_v * sol.waypoints.row(R.takeoff_velocity(ii)) +
                                  m.e_foot * sol.targets.row(sys.focus_targets[r][i]);
  if (i == 0) P += m.a_atd * sol.waypoints.row(R.touchdown_acceleration());
  if (ii + 1 == R.stances) P += m.a_ato * sol.waypoints.row(R.takeoff_acceleration());
  return P;
}

}  // namespace walkrun
