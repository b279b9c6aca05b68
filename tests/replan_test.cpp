// Replanning from a measured state (walkrun/core/replan.h, docs/replanning.md): the plan's own state reproduces the
// plan; a perturbed state is matched exactly and continued C² to rest; the DCM ODE integrated from the measured state
// gives the replanned DCM; consecutive replans continue each other; bad arguments throw.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "plan_checks.h"
#include "walkrun/core/replan.h"
#include "walkrun/io/scenario_yaml.h"

using namespace walkrun;

namespace {

double max_abs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

const Scenario& thesis() {
  static const Scenario s = load_scenario(std::filesystem::path(WALKRUN_SCENARIO_DIR) / "thesis.yaml");
  return s;
}

/// The plan's state at t as a measurement.
MeasuredState state_of(const Plan& plan, double t) {
  const PlanSample s = plan.evaluate(t);
  return {t, s.com, s.com_velocity};
}

/// Times from t to the end every `step` s, plus every later phase's start, middle and end (both sides of each
/// boundary are then compared through evaluate at t0 and the previous phase at its end via evaluate_in_phase).
std::vector<double> grid_after(const Plan& plan, double t, double step) {
  std::vector<double> times;
  for (double s = t; s < plan.duration(); s += step) times.push_back(s);
  for (const PlanPhase& p : plan.phases())
    if (p.t0 > t) {
      times.push_back(p.t0);
      times.push_back(0.5 * (p.t0 + p.t1));
    }
  times.push_back(plan.duration());
  return times;
}

/// Largest difference of CoM, DCM and VRP between two plans at the times given (m).
double max_difference(const Plan& a, const Plan& b, const std::vector<double>& times) {
  double worst = 0.0;
  for (double t : times) {
    const PlanSample x = a.evaluate(t), y = b.evaluate(t);
    worst = std::max({worst, max_abs(x.com - y.com), max_abs(x.dcm - y.dcm), max_abs(x.vrp - y.vrp)});
  }
  return worst;
}

/// Every phase index of a plan: the thesis scenario's walking double and single supports in its three walks (the
/// last walk's final two transfer phases too, where the standing point is the freedom), and the stances and flights
/// of its two runs (thesis_phases_cover_walking_and_running counts them).
std::vector<std::size_t> every_phase(const Plan& plan) {
  std::vector<std::size_t> out(plan.phases().size());
  for (std::size_t q = 0; q < out.size(); ++q) out[q] = q;
  return out;
}

/// Bound on a jump at a phase boundary in SI units after scaling velocities by b and accelerations by b², the
/// planner's (tests/planner_test.cpp, kJump): the solve's backward error is O(ε) after refinement and the replan
/// systems' condition estimates (klu_condest) are ≤ 3.3e3 in every phase but the last over the whole phase, and
/// ≤ 7.1e3 up to 0.9 T in the last (docs/replanning.md), so rounding is ≲ 7.1e3 · 2.2e-16 · 5 m ≈ 1e-11 m.
constexpr double kJump = 1e-9;

/// Checks C² continuity (and DCM, VRP) at every boundary after phase q, and rest at the end (5.48)/(5.49).
void check_continuous_to_rest(const Plan& plan, std::size_t q) {
  const std::vector<PlanPhase>& ph = plan.phases();
  const double b = plan.constants().b;
  for (std::size_t i = q; i + 1 < ph.size(); ++i) (void)test::check_boundary_continuity(plan, i, kJump);
  const PlanSample end = plan.evaluate_in_phase(ph.size() - 1, ph.back().duration());
  BOOST_TEST(max_abs(end.com - end.vrp) <= kJump);
  BOOST_TEST(max_abs(end.dcm - end.vrp) <= kJump);
  BOOST_TEST(b * max_abs(end.com_velocity) <= kJump);
  BOOST_TEST(b * b * max_abs(end.com_acceleration) <= kJump);
}

/// A seeded perturbation of the plan's state at t: the CoM moved 2 cm and its velocity 5 cm/s horizontally, in
/// random directions.
MeasuredState perturbed(const Plan& plan, double t, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  MeasuredState s = state_of(plan, t);
  const double a = angle(rng), c = angle(rng);
  s.com += 0.02 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  s.com_velocity += 0.05 * Eigen::Vector3d(std::cos(c), std::sin(c), 0.0);
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(thesis_phases_cover_walking_and_running) {
  // The cases below replan in every phase; this says which kinds that covers.
  Replanner r(thesis());
  int ds = 0, ss = 0, stance = 0, flight = 0;
  for (const PlanPhase& p : r.nominal().phases()) {
    ds += p.kind == PhaseKind::double_support;
    ss += p.kind == PhaseKind::single_support;
    stance += p.kind == PhaseKind::stance;
    flight += p.kind == PhaseKind::flight;
  }
  BOOST_TEST(ds > 0);
  BOOST_TEST(ss > 0);
  BOOST_TEST(stance == 10);  // two runs of 3 footsteps: 5 stances each
  BOOST_TEST(flight == 8);
}

BOOST_AUTO_TEST_CASE(replanning_from_the_planned_state_reproduces_the_plan) {
  // At three local times of every phase (the start, and two seeded fractions below 0.9: the final phase's system
  // degenerates as the time left to come to rest shrinks). Tolerance 1e-9 m: the replan systems' condition estimates
  // are ≤ 7.1e3 there (kJump) and the waypoints O(5 m), so the re-solved waypoints differ from the plan's by
  // ≲ 7.1e3 · ε · 5 m ≈ 1e-11 m (measured worst: 4e-14 m); the closed forms evaluated from them add ≲ 3e-13 m
  // (tests/planner_test.cpp).
  Replanner r(thesis());
  const Plan& nominal = r.nominal();
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> fraction(0.0, 0.9);
  double worst = 0.0;
  for (std::size_t q : every_phase(nominal)) {
    const PlanPhase& p = nominal.phases()[q];
    for (double f : {0.0, fraction(rng), fraction(rng)}) {
      const double t = p.t0 + f * p.duration();
      BOOST_TEST_CONTEXT("phase " << q << " (" << to_string(p.kind) << "), t = " << t) {
        r.reset();
        const Plan replanned = r.replan(state_of(nominal, t));
        const double d = max_difference(replanned, nominal, grid_after(nominal, t, 0.005));
        BOOST_TEST(d <= 1e-9);
        worst = std::max(worst, d);
      }
    }
  }
  BOOST_TEST_MESSAGE("worst CoM/DCM/VRP difference of a replan from the plan's state: " << worst << " m");
}

BOOST_AUTO_TEST_CASE(a_perturbed_state_is_matched_and_continued_to_rest) {
  Replanner r(thesis());
  const Plan& nominal = r.nominal();
  const double b = nominal.constants().b;
  std::mt19937 rng(1802);
  std::uniform_real_distribution<double> fraction(0.05, 0.9);
  for (std::size_t q : every_phase(nominal)) {
    const PlanPhase& p = nominal.phases()[q];
    const double t = p.t0 + fraction(rng) * p.duration();
    BOOST_TEST_CONTEXT("phase " << q << " (" << to_string(p.gait) << " " << to_string(p.kind) << "), t = " << t) {
      r.reset();
      const MeasuredState m = perturbed(nominal, t, rng);
      const Plan replanned = r.replan(m);
      const PlanSample s = replanned.evaluate(t);
      // Matched at t: the measured rows are solved to a backward error O(ε) (one refinement step) with O(1)
      // coefficients on O(5 m) values, and evaluating at t recomputes the same weights: ≲ 1e-14 m, bound 1e-12
      // (velocities scaled by b). z is not replanned and not perturbed: it is the plan's, to rounding.
      BOOST_TEST(max_abs(s.com - m.com) <= 1e-12);
      BOOST_TEST(b * max_abs(s.com_velocity - m.com_velocity) <= 1e-12);
      BOOST_TEST(max_abs(s.dcm - (m.com + b * m.com_velocity)) <= 1e-12);  // (3.1)
      // The replan is another plan: it differs from the nominal one after t by at least the perturbation's order.
      BOOST_TEST(max_difference(replanned, nominal, grid_after(nominal, t, 0.01)) >= 1e-3);
      // Only the two free targets move (every other VRP waypoint and focus stays as planned, bit for bit).
      const auto free = r.free_targets(q);
      const auto& X = r.solution().targets;
      const auto& X0 = r.stages().solution.targets;
      for (Eigen::Index k = 0; k < X.rows(); ++k)
        if (k != free[0] && k != free[1]) BOOST_TEST((X.row(k).array() == X0.row(k).array()).all());
      BOOST_TEST(!(X.row(free[0]).array() == X0.row(free[0]).array()).all());
      check_continuous_to_rest(replanned, q);
    }
  }
}

BOOST_AUTO_TEST_CASE(every_shipped_scenario_replans_in_every_phase) {
  // Walks alone (one walk is first and last: walk.yaml, corner, turn-in-place), stepping stones (floors at other
  // heights), heel-to-toe eCMPs and a route of 143 phases: in every phase at a seeded local time below 0.9 T, the
  // plan's own state reproduces the plan and a perturbed state is matched and continued C² to rest (tolerances as
  // above; kJump's condition bound is the thesis scenario's, and the worst difference is printed).
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> fraction(0.0, 0.9);
  int scenarios = 0;
  double worst = 0.0;
  // The shipped scenarios and issue 16's 3.5 m/s route, which plans (143 phases) though the robot's swing leg cannot
  // follow it (tests/data/route-sprint-3.5.yaml): replanning is a property of the planner, not of the robot.
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(WALKRUN_SCENARIO_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  files.push_back(std::filesystem::path(WALKRUN_TEST_DATA_DIR) / "route-sprint-3.5.yaml");
  for (const std::filesystem::path& file : files) {
    BOOST_TEST_CONTEXT(file.filename().string()) {
      Replanner r(load_scenario(file));
      const Plan& nominal = r.nominal();
      const double b = nominal.constants().b;
      for (std::size_t q : every_phase(nominal)) {
        const PlanPhase& p = nominal.phases()[q];
        const double t = p.t0 + fraction(rng) * p.duration();
        BOOST_TEST_CONTEXT("phase " << q << " (" << to_string(p.kind) << "), t = " << t) {
          r.reset();
          const double d = max_difference(r.replan(state_of(nominal, t)), nominal, grid_after(nominal, t, 0.02));
          BOOST_TEST(d <= 1e-9);
          worst = std::max(worst, d);
          r.reset();
          const MeasuredState m = perturbed(nominal, t, rng);
          const Plan replanned = r.replan(m);
          const PlanSample s = replanned.evaluate(t);
          BOOST_TEST(max_abs(s.com - m.com) <= 1e-12);
          BOOST_TEST(max_abs(s.dcm - (m.com + b * m.com_velocity)) <= 1e-12);
          check_continuous_to_rest(replanned, q);
        }
      }
      ++scenarios;
    }
  }
  BOOST_TEST(scenarios >= 7);
  BOOST_TEST_MESSAGE("worst difference of a replan from the plan's state over the shipped scenarios: " << worst << " m");
}

BOOST_AUTO_TEST_CASE(seeded_variants_of_the_thesis_scenario_replan_in_every_phase) {
  // thesis.yaml with seeded footsteps (±3 cm in x and y), walking and running timings (T_SS 0.5–0.7 s, T_DS 0.1–0.2 s,
  // T_s 0.1–0.14 s) and apex heights (0.88–0.92 m): the checks of every_shipped_scenario… on other stance maps, flight
  // times and conditioning. A variant the planner refuses (PlanningError) is skipped; most plan.
  std::mt19937 rng(1818);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03), t_ss(0.5, 0.7), t_ds(0.1, 0.2), t_s(0.1, 0.14),
      apex(0.88, 0.92), fraction(0.0, 0.9);
  int planned = 0;
  double worst = 0.0;
  for (int v = 0; v < 30; ++v) {
    Scenario sc = thesis();
    sc.walking.single_support = t_ss(rng);
    sc.walking.double_support = t_ds(rng);
    sc.running->stance = t_s(rng);
    sc.running->apex_height = apex(rng);
    for (Sequence& q : sc.sequences)
      for (Footstep& f : q.footsteps) f.position += Eigen::Vector3d(jitter(rng), jitter(rng), 0.0);
    std::optional<Replanner> r;
    try {
      r.emplace(sc);
    } catch (const PlanningError&) {
      continue;
    }
    ++planned;
    const Plan& nominal = r->nominal();
    const double b = nominal.constants().b;
    for (std::size_t q : every_phase(nominal)) {
      const PlanPhase& p = nominal.phases()[q];
      const double t = p.t0 + fraction(rng) * p.duration();
      BOOST_TEST_CONTEXT("variant " << v << ", phase " << q << " (" << to_string(p.kind) << "), t = " << t) {
        r->reset();
        const double d = max_difference(r->replan(state_of(nominal, t)), nominal, grid_after(nominal, t, 0.02));
        BOOST_TEST(d <= 1e-9);
        worst = std::max(worst, d);
        r->reset();
        const MeasuredState m = perturbed(nominal, t, rng);
        const Plan replanned = r->replan(m);
        const PlanSample s = replanned.evaluate(t);
        BOOST_TEST(max_abs(s.com - m.com) <= 1e-12);
        BOOST_TEST(max_abs(s.dcm - (m.com + b * m.com_velocity)) <= 1e-12);
        check_continuous_to_rest(replanned, q);
      }
    }
  }
  BOOST_TEST(planned >= 20);
  BOOST_TEST_MESSAGE(planned << " of 30 variants planned; worst difference of a replan from the plan's state " << worst
                             << " m");
}

BOOST_AUTO_TEST_CASE(the_dcm_ode_from_the_measured_state_gives_the_replanned_com_and_dcm) {
  // Independent of the closed forms (3.16)/(3.21): integrate ẋ = (ξ − x)/b (3.2), ξ̇ = (ξ − v)/b (3.7) by RK4 from the
  // measured x and ξ = x + bẋ, with the replanned VRP v(t) (the linear interpolation (3.9) between its waypoints), to
  // the end of the current walk, and compare with the replanned CoM and DCM at every step.
  Replanner r(thesis());
  const Plan& nominal = r.nominal();
  const double b = nominal.constants().b;
  const std::vector<PlanPhase>& ph = nominal.phases();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> fraction(0.05, 0.9);
  int checked = 0;
  for (std::size_t q = 0; q < ph.size(); ++q) {
    if (ph[q].gait != Gait::walk) continue;
    const double t = ph[q].t0 + fraction(rng) * ph[q].duration();
    BOOST_TEST_CONTEXT("phase " << q << " (" << to_string(ph[q].kind) << "), t = " << t) {
      r.reset();
      const MeasuredState m = perturbed(nominal, t, rng);
      const Plan plan = r.replan(m);
      Eigen::Vector2d x = m.com.head<2>(), xi = (m.com + b * m.com_velocity).head<2>();
      double err = 0.0, window = 0.0;
      // Phase by phase (v is only C⁰ at the boundaries: steps end on them), ≤ 1.2 s (e^{1.2/b} = 59 amplifies the
      // DCM's errors).
      for (std::size_t p = q; p < ph.size() && ph[p].gait == Gait::walk && window < 1.2; ++p) {
        const double from = p == q ? t - ph[p].t0 : 0.0, to = ph[p].duration();
        const int n = std::max(1, static_cast<int>(std::ceil((to - from) / 5e-4)));
        const double h = (to - from) / n;
        auto v = [&](double tl) -> Eigen::Vector2d { return plan.evaluate_in_phase(p, tl).vrp.head<2>(); };
        for (int k = 0; k < n; ++k) {
          const double t0 = from + k * h;
          const Eigen::Vector2d v0 = v(t0), vm = v(t0 + 0.5 * h), v1 = v(t0 + h);
          auto f = [b](const Eigen::Vector2d& xx, const Eigen::Vector2d& xxi, const Eigen::Vector2d& vv) {
            return std::pair<Eigen::Vector2d, Eigen::Vector2d>{(xxi - xx) / b, (xxi - vv) / b};
          };
          const auto [k1x, k1x_] = f(x, xi, v0);
          const auto [k2x, k2x_] = f(x + 0.5 * h * k1x, xi + 0.5 * h * k1x_, vm);
          const auto [k3x, k3x_] = f(x + 0.5 * h * k2x, xi + 0.5 * h * k2x_, vm);
          const auto [k4x, k4x_] = f(x + h * k3x, xi + h * k3x_, v1);
          x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
          xi += h / 6.0 * (k1x_ + 2.0 * k2x_ + 2.0 * k3x_ + k4x_);
          const PlanSample s = plan.evaluate_in_phase(p, t0 + h);
          err = std::max({err, (s.com.head<2>() - x).cwiseAbs().maxCoeff(), (s.dcm.head<2>() - xi).cwiseAbs().maxCoeff()});
        }
        window += to - from;
      }
      // RK4's local error (h/b)⁵/120 · |ξ − v| ≈ (1.7e-3)⁵/120 · 0.1 m ≈ 1e-16 m per step and the rounding of each step,
      // ≈ ε · 5 m, over ≤ 2400 steps, grow at most by e^{1.2/b} = 59 (the DCM's divergence): ≲ 2e-10 m. Bound 1e-8 m.
      BOOST_TEST(err <= 1e-8);
      BOOST_TEST(window > 0.0);  // something was integrated
      ++checked;
    }
  }
  BOOST_TEST(checked >= 10);
}

BOOST_AUTO_TEST_CASE(consecutive_replans_continue_each_other) {
  // The closed loop: a replan in phase q, then one in phase q + 1 from the first replan's state there, continues the
  // first. Phase q + 1 starts from what phase q's replan moved — a walking phase from its start VRP, a stance from its
  // own focus, the walk-to-run stance also from the touchdown acceleration (5.21) the walk left — unless that is
  // also q + 1's freedom (a flight after its stance, whose freedom is the next focus as the stance's is; the first
  // walking phase after a run; the last walk's final phase). The Replanner keeps what it moved: a reset in between
  // then starts from the nominal values and gives another plan; where q + 1 reads nothing q moved, the same plan.
  Replanner r(thesis());
  const Plan& nominal = r.nominal();
  const std::vector<PlanPhase>& ph = nominal.phases();
  std::mt19937 rng(99);
  int kept = 0, independent = 0;
  for (std::size_t q = 0; q + 1 < ph.size(); ++q) {
    r.reset();
    const double t1 = ph[q].t0 + 0.5 * ph[q].duration(), t2 = ph[q + 1].t0 + 0.4 * ph[q + 1].duration();
    BOOST_TEST_CONTEXT("phases " << q << " → " << q + 1 << " (" << to_string(ph[q + 1].kind) << ")") {
      const Plan first = r.replan(perturbed(nominal, t1, rng));
      const Plan second = r.replan(state_of(first, t2));
      const std::vector<double> times = grid_after(nominal, t2, 0.005);
      BOOST_TEST(max_difference(first, second, times) <= 1e-9);  // as replanning_from_the_planned_state…
      r.reset();
      const Plan restarted = r.replan(state_of(first, t2));
      const auto moved = r.free_targets(q)[0];
      const auto next_free = r.free_targets(q + 1);
      const bool walk_to_run = ph[q].gait == Gait::walk && ph[q + 1].gait == Gait::run;
      const bool reads_previous = walk_to_run || (moved != next_free[0] && moved != next_free[1]);
      if (reads_previous) {
        BOOST_TEST(max_difference(first, restarted, times) >= 1e-6);
        ++kept;
      } else {
        BOOST_TEST(max_difference(first, restarted, times) <= 1e-9);
        ++independent;
      }
    }
  }
  BOOST_TEST_MESSAGE("boundaries reading the previous replan: " << kept << ", independent of it: " << independent);
  BOOST_TEST(kept >= 20);  // 25 of the thesis scenario's 36 boundaries, 11 independent
  BOOST_TEST(independent >= 8);
}

BOOST_AUTO_TEST_CASE(each_phase_is_analysed_once) {
  // KLU: one symbolic analysis per phase, in the constructor; replans in every phase only refactor. UMFPACK (whose
  // analysis may read the values) redoes it per replan: the count sees re-analysis.
  std::mt19937 rng(31);
  for (SparseSolver solver : {SparseSolver::klu, SparseSolver::umfpack}) {
    BOOST_TEST_CONTEXT(to_string(solver)) {
      PlannerOptions o;
      o.solver = solver;
      Replanner r(thesis(), o);
      const Plan& nominal = r.nominal();
      const std::size_t phases = nominal.phases().size();
      BOOST_TEST(r.symbolic_analyses() == phases);
      for (int k = 0; k < 2 * static_cast<int>(phases); ++k)
        (void)r.replan(perturbed(nominal, nominal.duration() * (k + 0.5) / (2.0 * static_cast<double>(phases) + 1.0), rng));
      if (solver == SparseSolver::klu)
        BOOST_TEST(r.symbolic_analyses() == phases);
      else
        BOOST_TEST(r.symbolic_analyses() == 3 * phases);
    }
  }
}

BOOST_AUTO_TEST_CASE(reset_returns_to_the_nominal_plan) {
  Replanner r(thesis());
  Replanner fresh(thesis());
  const Plan& nominal = r.nominal();
  std::mt19937 rng(5);
  for (double f : {0.1, 0.35, 0.6}) (void)r.replan(perturbed(nominal, f * nominal.duration(), rng));
  r.reset();
  BOOST_TEST((r.solution().waypoints.array() == r.stages().solution.waypoints.array()).all());
  BOOST_TEST((r.solution().targets.array() == r.stages().solution.targets.array()).all());
  const MeasuredState m = perturbed(nominal, 0.45 * nominal.duration(), rng);
  const Plan a = r.replan(m), b = fresh.replan(m);
  BOOST_TEST(max_difference(a, b, grid_after(nominal, m.time, 0.01)) == 0.0);  // same arithmetic, bit for bit
}

BOOST_AUTO_TEST_CASE(bad_arguments_throw_and_leave_the_replanner_unchanged) {
  Replanner r(thesis());
  const Plan& nominal = r.nominal();
  const MeasuredState good = state_of(nominal, 0.3 * nominal.duration());
  auto says = [](const std::string& expected) {
    return [expected](const std::invalid_argument& e) {
      const std::string w = e.what();
      return w.find("expected " + expected) != std::string::npos && w.find(", got ") != std::string::npos;
    };
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double t : {-0.01, nominal.duration(), nominal.duration() + 1.0, nan, inf}) {
    MeasuredState s = good;
    s.time = t;
    BOOST_CHECK_EXCEPTION((void)r.replan(s), std::invalid_argument, says("a time in [0, "));
  }
  for (int k = 0; k < 3; ++k) {
    MeasuredState s = good;
    s.com(k) = nan;
    BOOST_CHECK_EXCEPTION((void)r.replan(s), std::invalid_argument, says("a finite CoM position"));
    s = good;
    s.com_velocity(k) = inf;
    BOOST_CHECK_EXCEPTION((void)r.replan(s), std::invalid_argument, says("a finite CoM velocity"));
  }
  BOOST_CHECK_THROW((void)r.free_targets(nominal.phases().size()), std::out_of_range);
  BOOST_TEST((r.solution().targets.array() == r.stages().solution.targets.array()).all());
  BOOST_TEST((r.solution().waypoints.array() == r.stages().solution.waypoints.array()).all());
}

BOOST_AUTO_TEST_CASE(moving_footsteps_equals_a_replanner_built_on_the_moved_scenario) {
  // move_footsteps keeps every phase system and its analysis; a Replanner built from scratch on the moved scenario
  // factors its own. Both replan the same state with the same arithmetic on the same matrices (checked equal), so the
  // plans agree bit for bit — in a walk (footstep 2 of the first walk) and in a run (a touchdown of the first run).
  // The replan before the move, forgotten by reset(), has refactored the phase systems with other values.
  Scenario moved = thesis();
  moved.sequences[0].footsteps[2].position.head<2>() += Eigen::Vector2d(0.04, -0.03);
  moved.sequences[1].footsteps[1].position.head<2>() += Eigen::Vector2d(-0.02, 0.05);
  Replanner r(thesis());
  const std::size_t analyses = r.symbolic_analyses();
  std::mt19937 rng(17);
  (void)r.replan(perturbed(r.nominal(), 0.2 * r.nominal().duration(), rng));
  r.reset();
  r.move_footsteps(moved);
  Replanner fresh(moved);
  BOOST_TEST(r.symbolic_analyses() == analyses);  // nothing re-analysed
  BOOST_TEST(r.scenario()->sequences[0].footsteps[2].position.x() == moved.sequences[0].footsteps[2].position.x());
  const std::vector<double> all = grid_after(fresh.nominal(), 0.0, 0.01);
  BOOST_TEST(max_difference(r.nominal(), fresh.nominal(), all) == 0.0);
  // The moved footstep is where the foot lands: the nominal plans differ from the unmoved one's.
  BOOST_TEST(max_difference(r.nominal(), Replanner(thesis()).nominal(), all) > 0.01);
  // Consecutive replans on both, in a walk, in the walk-to-run stance (3.5 s: its pinned touchdown acceleration is
  // read from the replan state, replan.h) and in a run, compared over the whole plan (the segments before t too).
  for (double t : {1.47, 2.94, 3.5, 4.41, 5.88}) {
    const MeasuredState m = perturbed(fresh.nominal(), t, rng);
    const Plan a = r.replan(m), b = fresh.replan(m);
    BOOST_TEST(max_difference(a, b, grid_after(fresh.nominal(), 0.0, 0.01)) == 0.0);
  }
}

BOOST_AUTO_TEST_CASE(moving_the_next_footstep_in_a_stance_keeps_the_plan_being_followed) {
  // In a middle running stance the replan's freedom is the next stance's focus (replan.h), which its footstep follows
  // (StepAdjuster::follow_focus); the current stance starts from the focus the flight's replan before it moved. Moving
  // the next footstep then changes nothing before its touchdown: the freed focus takes the foothold's place in (5.24),
  // and the current stance keeps its replanned focus. The other route: the same replans with the move, and without
  // it, compared over the stance and flight before the moved footstep's touchdown (1e-9 m: kJump's rounding bound).
  // Broken on purpose, as move_footsteps was: a reset() with the move puts the current stance's focus back under its
  // foot, and the plan being followed jumps (by centimetres).
  const Plan nominal = Replanner(thesis()).nominal();
  const std::vector<PlanPhase>& ph = nominal.phases();
  std::mt19937 rng(41);
  int stances = 0;
  for (std::size_t q = 1; q + 2 < ph.size(); ++q) {
    if (ph[q].gait != Gait::run || ph[q].kind != PhaseKind::stance || ph[q - 1].kind != PhaseKind::flight) continue;
    const std::size_t next = q + 2;  // stance, flight, the next stance
    if (ph[next].kind != PhaseKind::stance || ph[next].sequence != ph[q].sequence || next + 1 >= ph.size() ||
        ph[next + 1].sequence != ph[q].sequence)
      continue;  // a middle stance of the same run follows (the run-to-walk stance's freedom is another)
    // The footstep of the next stance: the scenario's footstep at its foothold.
    Scenario moved = thesis();
    Footstep* step = nullptr;
    for (Sequence& seq : moved.sequences)
      for (Footstep& f : seq.footsteps)
        if ((f.position - ph[next].support.front()).norm() < 1e-12) step = &f;  // the planned foothold itself
    BOOST_TEST_REQUIRE(step != nullptr);
    step->position.head<2>() += Eigen::Vector2d(0.03, -0.02);
    BOOST_TEST_CONTEXT("stance phase " << q << " at " << ph[q].t0 << " s") {
      const double t1 = ph[q - 1].t0 + 0.5 * ph[q - 1].duration(), t2 = ph[q].t0 + 0.3 * ph[q].duration();
      std::vector<double> before_touchdown;
      for (double t = t2; t < ph[next].t0; t += 0.002) before_touchdown.push_back(t);
      Replanner r(thesis());
      const MeasuredState m1 = perturbed(nominal, t1, rng);
      const MeasuredState m2 = perturbed(r.replan(m1), t2, rng);
      const Plan followed = r.replan(m2);
      r.move_footsteps(moved);
      const double kept = max_difference(r.replan(m2), followed, before_touchdown);
      BOOST_TEST(kept <= kJump);
      Replanner broken(thesis());
      (void)broken.replan(m1);
      (void)broken.replan(m2);
      broken.move_footsteps(moved);
      broken.reset();
      const double jumped = max_difference(broken.replan(m2), followed, before_touchdown);
      BOOST_TEST(jumped >= 1e-3);
      BOOST_TEST_MESSAGE("stance at " << ph[q].t0 << " s: the plan moves " << kept << " m with the move, "
                                      << jumped << " m with a reset");
      ++stances;
    }
  }
  BOOST_TEST(stances >= 4);  // thesis.yaml: in each of its two runs, the second and third of its five stances
}

BOOST_AUTO_TEST_CASE(moving_footsteps_refuses_other_timings_and_leaves_the_replanner_unchanged) {
  Replanner r(thesis());
  const Plan before = r.nominal();
  Scenario slower = thesis();
  slower.sequences[0].footsteps[2].single_support = 0.65;  // thesis.yaml: 0.60 s
  BOOST_CHECK_EXCEPTION(r.move_footsteps(slower), std::invalid_argument, [](const std::invalid_argument& e) {
    const std::string w = e.what();
    return w.find("expected a scenario that differs only in footstep x/y") != std::string::npos &&
           w.find("got one whose plan differs in") != std::string::npos;
  });
  BOOST_TEST(max_difference(r.nominal(), before, grid_after(before, 0.0, 0.01)) == 0.0);
  PlanStages stages = plan_stages(thesis());
  Replanner from_stages(std::move(stages));
  BOOST_CHECK_THROW(from_stages.move_footsteps(thesis()), std::invalid_argument);
}
