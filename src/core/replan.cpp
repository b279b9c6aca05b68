#include "walkrun/core/replan.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "walkrun/core/check.h"
#include "walkrun/core/errors.h"
#include "walkrun/core/format.h"
#include "walkrun/core/polynomial.h"
#include "walkrun/core/sparse_solve.h"

namespace walkrun {

namespace {

using Row6 = Eigen::Matrix<double, 1, 6>;
using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor>;

enum class Kind { walk, stance, flight };

/// Where a phase sits among the sequences: walk `sequence`, transition phase `index` (between its waypoints index
/// and index + 1); or run `sequence`, stance `index`, or the flight after stance `index`.
struct Locus {
  Kind kind = Kind::walk;
  std::size_t sequence = 0;
  Eigen::Index index = 0;
};

/// One coefficient of a row: `value` on unknown (or target) `col`.
struct Term {
  Eigen::Index col = 0;
  double value = 0.0;
};

/// A row of the measured state, Σ_c waypoint_c Σ_c = Σ_t target_t X_t + d: waypoint terms on the left (columns of Σ),
/// target terms on the right as (5.46) has them (T X); the constant d (1×2) comes from the measured state.
struct Row {
  std::array<Term, 4> waypoint{};
  int waypoints = 0;
  std::array<Term, 2> target{};
  int targets = 0;
  void on_waypoint(Eigen::Index c, double v) { waypoint[static_cast<std::size_t>(waypoints++)] = {c, v}; }
  void on_target(Eigen::Index c, double v) { target[static_cast<std::size_t>(targets++)] = {c, v}; }
};

/// A term T(row, target) X_target of a row that is not replaced, moved to the right-hand side.
struct RhsTerm {
  Eigen::Index row = 0, target = 0;
  double value = 0.0;
};

/// The replan system of one phase: the bordered matrix of bordered_system() with the rows of the measured state in
/// place of one waypoint row and of the rest row (5.51), and the columns of its two free targets.
struct PhaseSystem {
  Locus at;
  std::array<Eigen::Index, 2> free{};  ///< the targets solved for (unknowns N_wp, N_wp + 1)
  Eigen::Index position_row = 0;       ///< the waypoint row that the measured position replaces
  Eigen::Index pinned = -1;            ///< a waypoint held at its last value (χ̈_TD,1 in the walk-to-run stance)
  Eigen::SparseMatrix<double> matrix;  ///< (N_wp + 2)², compressed; the pattern depends on the phase alone
  std::vector<Eigen::Index> slots;     ///< index into matrix.valuePtr() of every measured-row entry, in fill order
  std::vector<RhsTerm> rhs;            ///< the fixed-target terms of the rows kept
  std::optional<SparseFactorization> factorization;  ///< analysed once, refactored per replan

  [[nodiscard]] int free_slot(Eigen::Index target) const {
    return target == free[0] ? 0 : (target == free[1] ? 1 : -1);
  }
};

/// The coefficients of the two rows of the measured state at local time τ of the phase at `at`.
std::array<Row, 2> measured_rows(const GlobalSystem& sys, const VerticalPlan& vp, const Locus& at, double tau) {
  const GlobalLayout& L = sys.layout;
  std::array<Row, 2> rows;
  Row& position = rows[0];
  Row& velocity = rows[1];
  const Eigen::Index i = at.index;
  switch (at.kind) {
    case Kind::walk: {
      const GlobalLayout::Walk& w = L.walks[at.sequence];
      const WalkingPhase& phase = vp.walks[at.sequence].phases[static_cast<std::size_t>(i)];
      // (5.55)/(3.21) at τ: x(τ) = α_x v_k + β_x v_{k+1} + γ_x ξ_{k+1} + δ_x x_k, i.e.
      //   δ_x x_k + γ_x ξ_{k+1} = −α_x v_k − β_x v_{k+1} + x_measured.
      const ComWeights x = phase.com_weights(tau);
      position.on_waypoint(w.com(i), x.delta);
      position.on_waypoint(w.dcm(i + 1), x.gamma);
      position.on_target(w.vrp(i), -x.alpha);
      position.on_target(w.vrp(i + 1), -x.beta);
      // (5.54)/(3.16) at τ: ξ(τ) = α_ξ v_k + β_ξ v_{k+1} + γ_ξ ξ_{k+1} = ξ_measured = x + bẋ (3.1).
      const DcmWeights d = phase.dcm_weights(tau);
      velocity.on_waypoint(w.dcm(i + 1), d.gamma);
      velocity.on_target(w.vrp(i), -d.alpha);
      velocity.on_target(w.vrp(i + 1), -d.beta);
      break;
    }
    case Kind::stance: {
      const GlobalLayout::Run& R = L.runs[at.sequence];
      const HorizontalStanceMap& m = sys.stance_maps[at.sequence][static_cast<std::size_t>(i)];
      const Eigen::Index focus = sys.focus_targets[at.sequence][static_cast<std::size_t>(i)];
      // t_χ^{(k)}(τ)ᵀ P_χ,i (4.16) with P_χ,i = a_p χ_TD,i + a_v χ̇_TO,i + a_atd χ̈_TD,1 + a_ato χ̈_TO,N + e⊕ χ_foot,i
      // (5.24): the row of χ(τ) (k = 0) and χ̇(τ) (k = 1); the focus term moves to the right with its sign changed.
      auto add = [&](Row& row, const Row6& tr) {
        row.on_waypoint(R.touchdown(i), tr.dot(m.a_p));
        row.on_waypoint(R.takeoff_velocity(i), tr.dot(m.a_v));
        if (i == 0) row.on_waypoint(R.touchdown_acceleration(), tr.dot(m.a_atd));
        if (i + 1 == R.stances) row.on_waypoint(R.takeoff_acceleration(), tr.dot(m.a_ato));
        row.on_target(focus, -tr.dot(m.e_foot));
      };
      add(position, time_row<6>(tau, 0));
      add(velocity, time_row<6>(tau, 1));
      break;
    }
    case Kind::flight: {
      const GlobalLayout::Run& R = L.runs[at.sequence];
      // Horizontally the flight is ballistic without acceleration (4.2)/(4.3): the state at τ fixes the next
      // touchdown χ_TD,i+1 = χ + (T_f − τ)χ̇ (the constant) and the takeoff velocity χ̇_TO,i = χ̇.
      position.on_waypoint(R.touchdown(i + 1), 1.0);
      velocity.on_waypoint(R.takeoff_velocity(i), 1.0);
      break;
    }
  }
  return rows;
}

/// The targets a replan in the phase at `at` solves for; see the header. The first is the nearest target whose move
/// acts on the measured velocity (DCM) with a weight that stays O(1) over the whole phase:
/// - walking phase k: the end VRP v_{k+1}, which enters ξ(τ) by β_ξ(τ) + γ_ξ(τ) ∂ξ_{k+1}/∂v_{k+1} (3.16) — at τ = T
///   by the next phase's α_ξ,0 > 0 (3.26). (The start VRP v_k's weight α_ξ(τ) vanishes as τ → T.)
/// - stance i or the flight after it: the focus of stance i + 1, which sets the takeoff velocity χ̇_TO,i = b_{i+1}P_χ,i+1
///   (4.29). Stance i's own focus would not do: at τ = T_s its velocity row reads χ̇(T_s) = χ̇_TO,i (4.17), which
///   that focus does not enter (measured: condition estimate 6e5 at 0.99 T_s, 6e11 at 0.99999 T_s in the
///   walk-to-run stance, against ≤ 7e3 with the next focus).
/// - the run-to-walk stance (no stance follows): the next walk's v_2 (its first VRP waypoint after the stance's
///   focus v_1), which sets the takeoff velocity through ⑥ (5.20), χ̇_TO,N = (ξ_1 − x_1)/b, and ξ_1 by (3.26).
/// In the last walk, a choice at or after its computed waypoint becomes the standing point v_N: its final two phases
/// have no VRP waypoint left between them and the rest, and the robot comes to rest at a moved point.
std::array<Eigen::Index, 2> free_targets_of(const GlobalSystem& sys, const Locus& at) {
  const GlobalLayout& L = sys.layout;
  const Eigen::Index computed_last = L.free_targets[1];  // v_{N−1} of the last walk (5.50)
  Eigen::Index own = 0;
  std::size_t walk = at.sequence;  // the walk `own` belongs to, if it is a VRP waypoint
  switch (at.kind) {
    case Kind::walk: own = L.walks[at.sequence].vrp(at.index + 1); break;
    case Kind::stance:
    case Kind::flight: {
      const Eigen::Index next = at.index + 1;  // the stance after this stance or flight
      if (next < L.runs[at.sequence].stances) {
        own = sys.focus_targets[at.sequence][static_cast<std::size_t>(next)];
        walk = L.walks.size();  // a running focus (or the next walk's v_1, which is not after its computed waypoint)
      } else {
        walk = at.sequence + 1;
        own = L.walks[walk].vrp(1);
      }
      break;
    }
  }
  if (walk + 1 == L.walks.size() && own >= computed_last) own = L.rest_targets[1];
  return {own, computed_last};
}

/// Assembles the replan system of one phase with its measured rows at local time τ (any τ: the pattern does not
/// depend on it; every coefficient of the measured rows is stored, zero or not).
PhaseSystem assemble_phase(const GlobalSystem& sys, const RowMajor& G, const RowMajor& T, const VerticalPlan& vp,
                           const Locus& at, double tau) {
  const GlobalLayout& L = sys.layout;
  const Eigen::Index n = L.waypoints;
  PhaseSystem s;
  s.at = at;
  s.free = free_targets_of(sys, at);
  switch (at.kind) {
    case Kind::walk: s.position_row = L.walks[at.sequence].com(at.index); break;  // (3.32), or (5.42)/④ for k = 0
    case Kind::stance:
      s.position_row = L.runs[at.sequence].touchdown(at.index);  // ③ (5.15) for i = 0, else (4.28)
      if (at.index == 0) s.pinned = L.runs[at.sequence].touchdown_acceleration();  // ⑦ (5.21) happened at touchdown
      break;
    case Kind::flight: s.position_row = L.runs[at.sequence].touchdown(at.index + 1); break;  // (4.28)
  }
  if (s.free[0] == s.free[1])
    throw std::invalid_argument("Replanner: expected two distinct free targets, got target " +
                                std::to_string(s.free[0]) + " twice (a last walk too short to replan in)");
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(G.nonZeros() + T.nonZeros() + n + 16));
  auto add = [&trip](Eigen::Index r, Eigen::Index c, double v) {
    trip.emplace_back(static_cast<int>(r), static_cast<int>(c), v);
  };
  // The rows kept: (I − G) row i with the free targets' columns of −T (as bordered_system()).
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i == s.position_row) continue;
    if (i == s.pinned) {
      add(i, i, 1.0);  // χ̈_TD,1 = its last value (right-hand side)
      continue;
    }
    bool diagonal = false;
    for (RowMajor::InnerIterator it(G, i); it; ++it) {
      if (it.col() == i) {
        add(i, i, 1.0 - it.value());
        diagonal = true;
      } else {
        add(i, it.col(), -it.value());
      }
    }
    if (!diagonal) add(i, i, 1.0);
    for (RowMajor::InnerIterator it(T, i); it; ++it) {
      const int q = s.free_slot(it.col());
      if (q >= 0)
        add(i, n + q, -it.value());
      else
        s.rhs.push_back({i, it.col(), it.value()});
    }
  }
  // The end rest row (5.52): x_N,w_n = v_N,w_n.
  add(n + 1, L.rest_waypoints[1], 1.0);
  if (const int q = s.free_slot(L.rest_targets[1]); q >= 0)
    add(n + 1, n + q, -1.0);
  else
    s.rhs.push_back({n + 1, L.rest_targets[1], 1.0});
  // The measured rows: the position in position_row, the velocity (DCM) in place of the start rest row (5.51).
  const std::array<Row, 2> rows = measured_rows(sys, vp, at, tau);
  const std::array<Eigen::Index, 2> at_row{s.position_row, n};
  std::vector<std::pair<Eigen::Index, Eigen::Index>> entries;  // (row, column) in fill order
  for (std::size_t r = 0; r < 2; ++r) {
    const Row& row = rows[r];
    for (int k = 0; k < row.waypoints; ++k) {
      add(at_row[r], row.waypoint[static_cast<std::size_t>(k)].col, row.waypoint[static_cast<std::size_t>(k)].value);
      entries.emplace_back(at_row[r], row.waypoint[static_cast<std::size_t>(k)].col);
    }
    for (int k = 0; k < row.targets; ++k) {
      const int q = s.free_slot(row.target[static_cast<std::size_t>(k)].col);
      if (q < 0) continue;  // a fixed target: right-hand side, per replan
      add(at_row[r], n + q, -row.target[static_cast<std::size_t>(k)].value);
      entries.emplace_back(at_row[r], n + q);
    }
  }
  s.matrix.resize(n + 2, n + 2);
  s.matrix.setFromTriplets(trip.begin(), trip.end());
  s.matrix.makeCompressed();
  // Every (row, column) is set once (G's duplicates were summed when it was built), so the slots are unambiguous.
  WALKRUN_CHECK(s.matrix.nonZeros() == static_cast<Eigen::Index>(trip.size()), "replan rows without duplicates");
  s.slots.reserve(entries.size());
  for (const auto& [r, c] : entries) {
    const int* begin = s.matrix.innerIndexPtr() + s.matrix.outerIndexPtr()[c];
    const int* end = s.matrix.innerIndexPtr() + s.matrix.outerIndexPtr()[c + 1];
    const int* hit = std::lower_bound(begin, end, static_cast<int>(r));
    WALKRUN_CHECK(hit != end && *hit == r, "measured entry stored");
    s.slots.push_back(hit - s.matrix.innerIndexPtr());
  }
  return s;
}

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + ")";
}

}  // namespace

struct Replanner::Impl {
  PlanStages stages;
  SparseSolver solver;
  Plan nominal;
  std::vector<Locus> loci;          ///< per phase
  std::vector<PhaseSystem> systems;  ///< per phase
  GlobalSolution current;           ///< Σ and X of the last replan
  std::optional<Scenario> scenario;  ///< the scenario, when built from one
  PlannerOptions options;            ///< the options it was planned with, when built from one
  std::vector<Segment> segments;    ///< the segments of the last replan
  Eigen::MatrixXd rhs;              ///< workspace, (N_wp + 2) × 2

  Impl(PlanStages st, SparseSolver s) : stages(std::move(st)), solver(s), nominal(build_plan(stages)) {}

  /// Rebuilds segments q … end from `current`, (5.54)–(5.56) as build_plan; the current flight from the state.
  void rebuild_segments(std::size_t q, const MeasuredState& state, double tau);
};

void Replanner::Impl::rebuild_segments(std::size_t q, const MeasuredState& state, double tau) {
  const GlobalLayout& L = stages.system.layout;
  const PlanConstants& c = stages.constants;
  auto point = [](const Eigen::RowVector2d& xy, double z) { return Eigen::RowVector3d(xy.x(), xy.y(), z); };
  for (std::size_t p = q; p < loci.size(); ++p) {
    const Locus& at = loci[p];
    const auto i = static_cast<std::size_t>(at.index);
    switch (at.kind) {
      case Kind::walk: {
        const GlobalLayout::Walk& w = L.walks[at.sequence];
        const WalkVertical& v = stages.vertical.walks[at.sequence];
        const Eigen::Index k = at.index;
        // (5.54)/(5.55): the phase from its VRP, end DCM and start CoM waypoints; z as planned.
        segments[p] = WalkingSegment{v.phases[i], point(current.targets.row(w.vrp(k)), v.vrp(k)),
                                     point(current.targets.row(w.vrp(k + 1)), v.vrp(k + 1)),
                                     point(current.waypoints.row(w.dcm(k + 1)), v.dcm(k + 1)),
                                     point(current.waypoints.row(w.com(k)), v.com(k))};
        break;
      }
      case Kind::stance: {
        const Eigen::Matrix<double, 6, 2> P = stance_coefficients(stages.system, current, at.sequence, i);  // (5.56)
        segments[p] = StanceSegment{P.col(0), P.col(1), stages.vertical.runs[at.sequence].stances[i].coefficients};
        break;
      }
      case Kind::flight: {
        if (p == q) {
          // The current flight from the measured state: x(0) = x − τẋ, ẋ(0) = ẋ horizontally (4.2)/(4.3); z as planned.
          const FlightSegment& planned = std::get<FlightSegment>(segments[p]);
          FlightSegment f = planned;
          f.position.head<2>() = state.com.head<2>() - tau * state.com_velocity.head<2>();
          f.velocity.head<2>() = state.com_velocity.head<2>();
          segments[p] = f;
        } else {
          // From the takeoff state of the stance before it (4.2)/(4.3), as build_plan.
          const SegmentState to = evaluate_segment(segments[p - 1], c, stages.timeline.runs[at.sequence].params[i].stance);
          segments[p] = FlightSegment{to.com, to.com_velocity};
        }
        break;
      }
    }
  }
}

Replanner::Replanner(const Scenario& scenario, const PlannerOptions& options)
    : Replanner(plan_stages(scenario, options), options.solver) {
  impl_->scenario = scenario;
  impl_->options = options;
}

namespace {

/// Whether two sparse matrices are equal entry by entry, pattern included (compressed, as the assembly leaves them).
bool identical(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros() || !a.isCompressed() ||
      !b.isCompressed())
    return false;
  const auto nnz = static_cast<std::size_t>(a.nonZeros());
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + nnz, b.innerIndexPtr()) &&
         std::equal(a.valuePtr(), a.valuePtr() + nnz, b.valuePtr());
}

/// What of `b` differs from `a` in what the phase systems are built from (assemble_phase, measured_rows): the
/// matrices G and T, the stance maps, the timed phases and the constants; empty when nothing does.
std::string structural_difference(const PlanStages& a, const PlanStages& b) {
  if (!identical(a.system.G, b.system.G)) return "the global constraint matrix G";
  if (!identical(a.system.T, b.system.T)) return "the global target matrix T";
  if (a.phases.size() != b.phases.size()) return "the phase count";
  for (std::size_t q = 0; q < a.phases.size(); ++q)
    if (a.phases[q].t0 != b.phases[q].t0 || a.phases[q].t1 != b.phases[q].t1 || a.phases[q].kind != b.phases[q].kind)
      return "the timing of phase " + std::to_string(q);
  if (a.constants.b != b.constants.b) return "b (3.5)";
  if (a.system.stance_maps.size() != b.system.stance_maps.size()) return "the run count";
  for (std::size_t j = 0; j < a.system.stance_maps.size(); ++j) {
    if (a.system.stance_maps[j].size() != b.system.stance_maps[j].size()) return "the stance count of a run";
    for (std::size_t i = 0; i < a.system.stance_maps[j].size(); ++i) {
      const HorizontalStanceMap& p = a.system.stance_maps[j][i];
      const HorizontalStanceMap& r = b.system.stance_maps[j][i];
      if (p.a_p != r.a_p || p.a_v != r.a_v || p.a_atd != r.a_atd || p.a_ato != r.a_ato || p.e_foot != r.e_foot)
        return "the stance map (5.24) of run " + std::to_string(j) + " stance " + std::to_string(i);
    }
  }
  // The vertical plan enters the segments (z) and, through the durations and b checked above, measured_rows.
  return {};
}

}  // namespace

void Replanner::move_footsteps(const Scenario& moved) {
  Impl& m = *impl_;
  if (!m.scenario)
    throw std::invalid_argument("Replanner::move_footsteps: expected a Replanner built from a scenario, got one "
                                "built from stages");
  PlannerOptions options = m.options;
  options.condition_estimate = false;  // condest is plan.json's; the phase systems have their own
  PlanStages stages = plan_stages(moved, options);
  if (const std::string what = structural_difference(m.stages, stages); !what.empty())
    throw std::invalid_argument("Replanner::move_footsteps: expected a scenario that differs only in footstep x/y, "
                                "got one whose plan differs in " + what);
  Plan nominal = build_plan(stages);
  // What the replans moved stays: a target the move leaves at its nominal value (bit for bit: the same footsteps give
  // the same arithmetic) keeps its replanned value, and the plan before the last replan keeps its segments. Only the
  // moved footsteps' own targets take their new nominal values. A reset here put the current stance's focus, moved
  // by the flight's replans, back under its foot whenever a later footstep moved, and the plan the robot was
  // following jumped (thesis.yaml, the walk-to-run stance's floor 2 cm high: the CoM at the next touchdown 18 cm
  // further back, its foothold out of the swing leg's reach, a fall at 4.75 s; docs/replanning.md, "State").
  // Nothing replanned since the nominal plan (or a reset): the moved scenario's nominal state, as a new Replanner's.
  const bool replanned = !(m.current.targets.array() == m.stages.solution.targets.array()).all() ||
                         !(m.current.waypoints.array() == m.stages.solution.waypoints.array()).all();
  const Eigen::MatrixXd was_nominal = m.stages.solution.targets;
  GlobalSolution current = std::move(m.current);
  std::vector<Segment> followed = std::move(m.segments);
  m.stages = std::move(stages);
  m.nominal = std::move(nominal);
  m.scenario = moved;
  if (!replanned) {
    reset();
    return;
  }
  const Eigen::MatrixXd& now_nominal = m.stages.solution.targets;
  WALKRUN_CHECK(now_nominal.rows() == was_nominal.rows() && now_nominal.cols() == was_nominal.cols(),
                "the same target layout (structural_difference)");
  for (Eigen::Index r = 0; r < now_nominal.rows(); ++r)
    if (now_nominal.row(r) != was_nominal.row(r)) current.targets.row(r) = now_nominal.row(r);
  m.current = std::move(current);
  m.segments = std::move(followed);
}

const Scenario* Replanner::scenario() const { return impl_->scenario ? &*impl_->scenario : nullptr; }

Replanner::Replanner(PlanStages stages, SparseSolver solver) {
  const Timeline& tl = stages.timeline;
  const GlobalLayout& L = stages.system.layout;
  if (!(L.walks.size() == tl.walks.size() && L.runs.size() == tl.runs.size() && tl.walks.size() == tl.runs.size() + 1 &&
        stages.solution.waypoints.rows() == L.waypoints && stages.solution.targets.rows() == L.targets))
    throw std::invalid_argument("Replanner: expected solved stages (a layout and solution of the timeline's " +
                                std::to_string(tl.walks.size()) + " walks and " + std::to_string(tl.runs.size()) +
                                " runs), got a layout of " + std::to_string(L.walks.size()) + " walks and " +
                                std::to_string(L.runs.size()) + " runs");
  impl_ = std::make_unique<Impl>(std::move(stages), solver);  // `tl` and `L` refer to the moved-from stages now
  Impl& m = *impl_;
  const GlobalSystem& sys = m.stages.system;
  // The phases in timeline order, as build_plan lays out the segments.
  for (std::size_t j = 0; j < sys.layout.walks.size(); ++j) {
    for (Eigen::Index k = 0; k + 1 < sys.layout.walks[j].size; ++k) m.loci.push_back({Kind::walk, j, k});
    if (j < sys.layout.runs.size())
      for (Eigen::Index i = 0; i < sys.layout.runs[j].stances; ++i) {
        m.loci.push_back({Kind::stance, j, i});
        if (i + 1 < sys.layout.runs[j].stances) m.loci.push_back({Kind::flight, j, i});
      }
  }
  const std::vector<PlanPhase>& phases = m.nominal.phases();
  if (m.loci.size() != phases.size())
    throw std::invalid_argument("Replanner: expected one walking phase, stance or flight per timed phase (" +
                                std::to_string(m.loci.size()) + "), got " + std::to_string(phases.size()) + " phases");
  const RowMajor G = sys.G, T = sys.T;
  m.systems.reserve(phases.size());
  for (std::size_t q = 0; q < phases.size(); ++q) {
    // Assembled at mid-phase, analysed, and factored once so that a structurally or numerically singular replan
    // system is refused here rather than in the control loop.
    PhaseSystem s = assemble_phase(sys, G, T, m.stages.vertical, m.loci[q], 0.5 * phases[q].duration());
    try {
      s.factorization.emplace(s.matrix, solver);
      s.factorization->analyze();
      s.factorization->factor();
    } catch (const std::runtime_error& e) {
      throw PlanningError(phases[q].sequence, "phase " + std::to_string(q),
                          std::string("expected a regular replan system, got: ") + e.what(),
                          "a non-singular replan system (docs/replanning.md)");
    }
    m.systems.push_back(std::move(s));
  }
  m.current = m.stages.solution;
  m.segments = m.nominal.segments();
  m.rhs.setZero(sys.layout.waypoints + 2, 2);
}

Replanner::~Replanner() = default;
Replanner::Replanner(Replanner&&) noexcept = default;
Replanner& Replanner::operator=(Replanner&&) noexcept = default;

Plan Replanner::replan(const MeasuredState& state) {
  Impl& m = *impl_;
  const std::vector<PlanPhase>& phases = m.nominal.phases();
  const double duration = m.nominal.duration();
  if (!(state.time >= 0.0 && state.time < duration))  // also refuses NaN
    throw std::invalid_argument("Replanner::replan: expected a time in [0, " + format_number(duration) +
                                ") s on the plan's clock, got " + format_number(state.time));
  if (!state.com.allFinite())
    throw std::invalid_argument("Replanner::replan: expected a finite CoM position, got " + vector_text(state.com));
  if (!state.com_velocity.allFinite())
    throw std::invalid_argument("Replanner::replan: expected a finite CoM velocity, got " +
                                vector_text(state.com_velocity));
  // The phase whose [t0, t1) holds t (the later phase at a boundary, as Plan::evaluate).
  const auto it = std::upper_bound(phases.begin(), phases.end(), state.time,
                                   [](double t, const PlanPhase& p) { return t < p.t0; });
  const auto q = static_cast<std::size_t>(it - phases.begin()) - 1;
  const double tau = state.time - phases[q].t0;
  PhaseSystem& s = m.systems[q];
  const GlobalLayout& L = m.stages.system.layout;
  const Eigen::Index n = L.waypoints;
  const double b = m.stages.constants.b;

  // The constants of the measured rows (x, y).
  const Eigen::RowVector2d x = state.com.head<2>().transpose(), xd = state.com_velocity.head<2>().transpose();
  std::array<Eigen::RowVector2d, 2> d;
  switch (s.at.kind) {
    case Kind::walk: d = {x, x + b * xd}; break;  // x and ξ = x + bẋ (3.1)
    case Kind::stance: d = {x, xd}; break;        // χ and χ̇
    case Kind::flight: d = {x + (phases[q].duration() - tau) * xd, xd}; break;  // χ_TD,i+1 (4.2) and χ̇_TO,i (4.3)
  }
  // Right-hand side: the kept rows' fixed targets, the pinned waypoint, the measured constants and fixed targets;
  // the measured coefficients on unknowns go into their slots.
  m.rhs.setZero();
  for (const RhsTerm& r : s.rhs) m.rhs.row(r.row) += r.value * m.current.targets.row(r.target);
  if (s.pinned >= 0) m.rhs.row(s.pinned) = m.current.waypoints.row(s.pinned);
  const std::array<Row, 2> rows = measured_rows(m.stages.system, m.stages.vertical, s.at, tau);
  const std::array<Eigen::Index, 2> at_row{s.position_row, n};
  double* values = s.matrix.valuePtr();
  std::size_t slot = 0;
  for (std::size_t r = 0; r < 2; ++r) {
    const Row& row = rows[r];
    m.rhs.row(at_row[r]) += d[r];
    for (int k = 0; k < row.waypoints; ++k) values[s.slots[slot++]] = row.waypoint[static_cast<std::size_t>(k)].value;
    for (int k = 0; k < row.targets; ++k) {
      const Term& t = row.target[static_cast<std::size_t>(k)];
      if (s.free_slot(t.col) >= 0)
        values[s.slots[slot++]] = -t.value;
      else
        m.rhs.row(at_row[r]) += t.value * m.current.targets.row(t.col);
    }
  }
  Eigen::MatrixXd solved;
  try {
    s.factorization->set_values(s.matrix);  // KLU keeps its symbolic analysis (same pattern)
    s.factorization->factor();
    solved = s.factorization->solve(m.rhs);
    if (!solved.allFinite()) throw std::runtime_error("a solution that is not finite");
  } catch (const std::runtime_error& e) {
    throw PlanningError(phases[q].sequence, "phase " + std::to_string(q) + " at t = " + format_number(state.time) + " s",
                        std::string("expected a regular replan system, got: ") + e.what(),
                        "a non-singular replan system (docs/replanning.md)");
  }
  m.current.waypoints = solved.topRows(n);
  for (std::size_t k = 0; k < 2; ++k) m.current.targets.row(s.free[k]) = solved.row(n + static_cast<Eigen::Index>(k));
  m.rebuild_segments(q, state, tau);
  return Plan(m.stages.constants, phases, m.segments, m.nominal.left_foot(), m.nominal.right_foot());
}

void Replanner::reset() {
  impl_->current = impl_->stages.solution;
  impl_->segments = impl_->nominal.segments();
}

const Plan& Replanner::nominal() const { return impl_->nominal; }
const PlanStages& Replanner::stages() const { return impl_->stages; }
const GlobalSolution& Replanner::solution() const { return impl_->current; }

std::array<Eigen::Index, 2> Replanner::free_targets(std::size_t phase) const {
  if (phase >= impl_->systems.size())
    throw std::out_of_range("Replanner::free_targets: expected a phase index < " +
                            std::to_string(impl_->systems.size()) + ", got " + std::to_string(phase));
  return impl_->systems[phase].free;
}

std::size_t Replanner::symbolic_analyses() const {
  std::size_t n = 0;
  for (const PhaseSystem& s : impl_->systems) n += s.factorization->analyses();
  return n;
}

}  // namespace walkrun
