// The controller's box QP solver (thesis eq. 7.21, walkrun/sim/qp_solver.h) on seeded random instances of the
// controller's shape, against Ipopt (walkrun/verify/ipopt_qp.h), Eigen's LDLT and hand-computed cases; its warm
// start, iteration cap and input checks; and a mutation check that the KKT residual it is judged by can fail.
#include <boost/test/unit_test.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "walkrun/sim/qp_solver.h"
#include "walkrun/verify/ipopt_qp.h"

using namespace walkrun;

namespace walkrun {
// For Boost.Test's messages about statuses.
std::ostream& operator<<(std::ostream& out, BoxQpStatus status) { return out << to_string(status); }
}  // namespace walkrun

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kN = 57;     // decision variables of the Toro-like controller
constexpr int kTasks = 45; // task rows of A: fewer than n, so AᵀWA is singular and εI sets the conditioning

// A random instance of the controller's QP with a planted solution: H = AᵀWA + εI (A: kTasks×kN Gaussian task
// Jacobian, W: weights 10^U(−2, 2), H normalised to λ_max = 1, ε = 1/(κ − 1) so that cond(H) = κ exactly as AᵀWA
// has a null space), x* with per-variable scales 10^U(−1, 1), `active` bounds active at x* with multipliers of
// magnitude 10^U(−2, 0) (strict complementarity), the inactive bounds 0.05–1 scales away from x*, about a quarter of
// all non-active bounds infinite, and g = ν − Hx* so that Hx* + g = ν (the multipliers) makes x* the KKT point.
struct Instance {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lower, upper, x_star;
  int active = 0;
  double condition = 0.0;  // measured cond(H)
};

// The random draws behind an Instance, kept so that a controller-like perturbation of them can be rebuilt.
struct Draws {
  Eigen::MatrixXd A;
  Eigen::VectorXd log_w, x_star, scale, multiplier, gap_low, gap_up;
  std::vector<int> side;  // −1: upper active, +1: lower active, 0: inactive
  std::vector<char> low_inf, up_inf;
  double kappa = 0.0;
};

Draws draw(unsigned seed, double kappa, int active) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit;
  Draws d;
  d.kappa = kappa;
  d.A = Eigen::MatrixXd::NullaryExpr(kTasks, kN, [&] { return normal(rng); });
  d.log_w = Eigen::VectorXd::NullaryExpr(kTasks, [&] { return -2.0 + 4.0 * unit(rng); });
  d.scale = Eigen::VectorXd::NullaryExpr(kN, [&] { return std::pow(10.0, -1.0 + 2.0 * unit(rng)); });
  d.x_star = Eigen::VectorXd::NullaryExpr(kN, [&] { return -1.0 + 2.0 * unit(rng); }).cwiseProduct(d.scale);
  d.multiplier = Eigen::VectorXd::NullaryExpr(kN, [&] { return std::pow(10.0, -2.0 * unit(rng)); });
  d.gap_low = Eigen::VectorXd::NullaryExpr(kN, [&] { return 0.05 + 0.95 * unit(rng); }).cwiseProduct(d.scale);
  d.gap_up = Eigen::VectorXd::NullaryExpr(kN, [&] { return 0.05 + 0.95 * unit(rng); }).cwiseProduct(d.scale);
  std::vector<int> order(kN);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  d.side.assign(kN, 0);
  for (int a = 0; a < active; ++a) d.side[order[a]] = unit(rng) < 0.5 ? 1 : -1;
  d.low_inf.resize(kN);
  d.up_inf.resize(kN);
  for (int i = 0; i < kN; ++i) {
    d.low_inf[i] = d.side[i] != 1 && unit(rng) < 0.25;
    d.up_inf[i] = d.side[i] != -1 && unit(rng) < 0.25;
  }
  return d;
}

Instance build(const Draws& d) {
  Instance p;
  const Eigen::VectorXd w = d.log_w.unaryExpr([](double e) { return std::pow(10.0, e); });
  Eigen::MatrixXd H = d.A.transpose() * w.asDiagonal() * d.A;
  H = 0.5 * (H + H.transpose()).eval();
  H /= Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  H.diagonal().array() += 1.0 / (d.kappa - 1.0);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues();
  p.condition = ev.maxCoeff() / ev.minCoeff();
  p.H = H;
  p.x_star = d.x_star;
  p.lower.resize(kN);
  p.upper.resize(kN);
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(kN);
  for (int i = 0; i < kN; ++i) {
    const double x = d.x_star(i);
    p.lower(i) = d.side[i] == 1 ? x : d.low_inf[i] ? -kInf : x - d.gap_low(i);
    p.upper(i) = d.side[i] == -1 ? x : d.up_inf[i] ? kInf : x + d.gap_up(i);
    nu(i) = d.side[i] * d.multiplier(i);
    p.active += d.side[i] != 0;
  }
  p.g = nu - H * d.x_star;
  return p;
}

Instance controller_instance(unsigned seed, double kappa, int active) { return build(draw(seed, kappa, active)); }

// The next control tick: every draw changed by a relative δ (task Jacobian, weights, planted solution, multipliers
// and bound gaps), the active set kept.
Draws perturbed(Draws d, unsigned seed, double delta) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  d.A += delta * Eigen::MatrixXd::NullaryExpr(kTasks, kN, [&] { return normal(rng); });
  d.log_w += delta * Eigen::VectorXd::NullaryExpr(kTasks, [&] { return normal(rng); });
  d.x_star += delta * Eigen::VectorXd::NullaryExpr(kN, [&] { return normal(rng); }).cwiseProduct(d.scale);
  d.multiplier = d.multiplier.cwiseProduct(
      Eigen::VectorXd::NullaryExpr(kN, [&] { return 1.0 + delta * normal(rng); }));
  d.gap_low = d.gap_low.cwiseProduct(Eigen::VectorXd::NullaryExpr(kN, [&] { return 1.0 + delta * normal(rng); }));
  d.gap_up = d.gap_up.cwiseProduct(Eigen::VectorXd::NullaryExpr(kN, [&] { return 1.0 + delta * normal(rng); }));
  return d;
}

int active_count(unsigned seed) { return 5 + static_cast<int>(seed % 11); }  // 5…15 active bounds

bool within_bounds(const Eigen::VectorXd& x, const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  return (x.array() >= l.array()).all() && (x.array() <= u.array()).all();
}

double max_abs_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>();
}

const std::vector<double> kConditions{1e2, 1e4, 1e6, 1e8};

}  // namespace

BOOST_AUTO_TEST_CASE(generator_has_the_controller_shape) {
  for (const double kappa : kConditions)
    for (unsigned seed = 0; seed < 3; ++seed) {
      const Instance p = controller_instance(seed, kappa, active_count(seed));
      BOOST_TEST(p.H.rows() == kN);
      // cond(H) = κ by construction; the eigensolver's error on λ_min = 1/(κ−1) is ~ε·λ_max = 2e-16 ≪ 1e-8.
      BOOST_TEST(std::abs(p.condition / kappa - 1.0) <= 1e-3);
      BOOST_TEST(p.active >= 5);
      BOOST_TEST(p.active <= 15);
      const int infinite = static_cast<int>((p.lower.array() == -kInf).count() + (p.upper.array() == kInf).count());
      BOOST_TEST(infinite > 0);
      BOOST_TEST(within_bounds(p.x_star, p.lower, p.upper));
    }
}

BOOST_AUTO_TEST_CASE(random_instances_meet_kkt_and_agree_with_ipopt) {
  int cases = 0;
  for (const double kappa : kConditions)
    for (unsigned seed = 10; seed < 16; ++seed) {
      const Instance p = controller_instance(seed, kappa, active_count(seed));
      BoxQpSolver solver(kN);
      const BoxQpResult r = solver.solve(p.H, p.g, p.lower, p.upper);
      const BoxQpReference ref = solve_box_qp_ipopt(p.H, p.g, p.lower, p.upper, 1e-12);
      const double f = box_qp_objective(p.H, p.g, r.x);
      const double f_ref = box_qp_objective(p.H, p.g, ref.x);
      const double kkt = box_qp_kkt_residual(p.H, p.g, p.lower, p.upper, r.x);
      const double kkt_ref = box_qp_kkt_residual(p.H, p.g, p.lower, p.upper, ref.x);
      const double dx_ref = max_abs_difference(r.x, ref.x) / (1.0 + ref.x.lpNorm<Eigen::Infinity>());
      const double dx_star = max_abs_difference(r.x, p.x_star) / (1.0 + p.x_star.lpNorm<Eigen::Infinity>());
      BOOST_TEST_MESSAGE("κ " << kappa << " seed " << seed << ": active " << p.active << ", iterations "
                              << r.iterations << ", kkt " << kkt << " (Ipopt " << kkt_ref << ", " << ref.status
                              << " in " << ref.iterations << "), f " << f << ", f − f_Ipopt " << f - f_ref
                              << ", Δx(Ipopt) " << dx_ref << ", Δx(x*) " << dx_star);
      BOOST_TEST(r.status == BoxQpStatus::optimal);
      // (a) The production bar: a backward-stable solve leaves r_F ≲ nε‖H‖‖x‖, i.e. ≲ 1e-14 scaled (observed
      // ~1e-17); 1e-10 is the acceptance threshold, four orders above that and far below any physical error.
      BOOST_TEST(kkt <= 1e-10);
      BOOST_TEST(r.kkt_residual == kkt);  // the reported residual is the public definition, bit for bit
      // A primal active-set method keeps the bounds exactly (no tolerance).
      BOOST_TEST(within_bounds(r.x, p.lower, p.upper));
      // Strict complementarity is planted (|ν_i| ≥ 0.01 vs multiplier noise ≲ κε‖H‖‖x‖ ≲ 1e-6), so the active set
      // is identified exactly.
      BOOST_TEST(r.active_bounds == p.active);
      // (b) Ipopt at tol 1e-12 stops ~μ/ν inside each active bound, which costs f ≈ μ per active bound (observed
      // f_Ipopt − f ≈ 5e-13 per active bound, ≤ 1e-11 in all); |f| is 2–22 here, so 1e-9 relative (the brief's bar)
      // holds with a margin of ≥ 1e3, while a wrong working set costs far more (holding a variable whose multiplier
      // is −ν < 0 costs ≥ ν²/(2H_ii), a one-coordinate Newton step).
      BOOST_TEST(ref.success);
      BOOST_TEST(std::abs(f - f_ref) <= 1e-9 * std::max(1.0, std::abs(f_ref)));
      // The production solution is the exact minimiser over the box Ipopt also stays in: not worse than Ipopt's
      // beyond the rounding of evaluating f twice, each ≤ γ_n φ with γ_n ≈ nε ≤ 64ε and
      // φ = ½|x|ᵀ|H||x| + |g|ᵀ|x| (the standard bound for a sum of products).
      const Eigen::VectorXd ax = r.x.cwiseAbs();
      const double phi = 0.5 * ax.dot(p.H.cwiseAbs() * ax) + p.g.cwiseAbs().dot(ax);
      BOOST_TEST(f <= f_ref + 2.0 * 64.0 * std::numeric_limits<double>::epsilon() * phi);
      if (kappa <= 1e4) {
        // x itself, in the well-conditioned cases: Ipopt's x is off by ≲ κ·(its final dual infeasibility and
        // complementarity, ~1e-12 here; observed Δx ≈ κ·3e-12), so κ·1e-10 relative to (1 + ‖x‖∞) with a margin of
        // ~30. (At κ = 1e8 Ipopt's x is only good to ~1e-4 along H's weak directions, while its f still is to 1e-12.)
        BOOST_TEST(dx_ref <= kappa * 1e-10);
      }
      // Against the planted x*: g = ν − Hx* is rounded by ~ε‖H‖‖x*‖, moving the exact minimiser by ≲ κ·ε·‖x*‖
      // times a small constant; 100·κ·ε relative bounds it with the constant's margin (1e-14 at κ = 100).
      BOOST_TEST(dx_star <= 100.0 * kappa * std::numeric_limits<double>::epsilon());
      ++cases;
    }
  BOOST_TEST(cases == 24);
}

BOOST_AUTO_TEST_CASE(warm_start_from_perturbed_problem_gives_the_same_answer_in_fewer_iterations) {
  for (const double kappa : kConditions)
    for (unsigned seed = 20; seed < 24; ++seed) {
      const Draws d = draw(seed, kappa, active_count(seed));
      const Instance p0 = build(d);
      const Instance p1 = build(perturbed(d, seed + 1000, 1e-3));  // one 1 ms tick of slowly varying data
      BoxQpSolver warm(kN);
      const BoxQpResult r0 = warm.solve(p0.H, p0.g, p0.lower, p0.upper);
      const BoxQpResult r1 = warm.solve(p1.H, p1.g, p1.lower, p1.upper);
      BoxQpSolver cold(kN);
      const BoxQpResult c1 = cold.solve(p1.H, p1.g, p1.lower, p1.upper);
      BOOST_TEST_MESSAGE("κ " << kappa << " seed " << seed << ": cold " << c1.iterations << " iterations, warm "
                              << r1.iterations << ", Δx " << max_abs_difference(r1.x, c1.x));
      BOOST_TEST(r0.status == BoxQpStatus::optimal);
      BOOST_TEST(r1.status == BoxQpStatus::optimal);
      BOOST_TEST(c1.status == BoxQpStatus::optimal);
      BOOST_TEST(r1.kkt_residual <= 1e-10);  // as in the cold case
      BOOST_TEST(r1.iterations < c1.iterations);
      BOOST_TEST(r1.iterations == 1);  // the active set is unchanged by the perturbation: one subspace solve
      BOOST_TEST(r1.active_bounds == c1.active_bounds);
      // Both are the unique minimiser computed by backward-stable solves from different paths: they differ by
      // ≲ κ·ε·‖x‖ times a small constant (100, as against x* above).
      BOOST_TEST(max_abs_difference(r1.x, c1.x) / (1.0 + c1.x.lpNorm<Eigen::Infinity>()) <=
                 100.0 * kappa * std::numeric_limits<double>::epsilon());
    }
}

/// Solves p1 warm-started from p0 and cold: the warm solve is optimal with p1's active set, takes fewer
/// iterations, and agrees with the cold one to 100 κ ε (relative), as in the cold-start comparisons above.
void check_warm_start(const Instance& p0, const Instance& p1, double kappa, const char* what, unsigned seed) {
  BoxQpSolver warm(kN);
  (void)warm.solve(p0.H, p0.g, p0.lower, p0.upper);
  const BoxQpResult r1 = warm.solve(p1.H, p1.g, p1.lower, p1.upper);
  BoxQpSolver cold(kN);
  const BoxQpResult c1 = cold.solve(p1.H, p1.g, p1.lower, p1.upper);
  BOOST_TEST_MESSAGE(what << ", κ " << kappa << " seed " << seed << ": cold " << c1.iterations << ", warm "
                          << r1.iterations);
  BOOST_TEST(r1.status == BoxQpStatus::optimal);
  BOOST_TEST(r1.kkt_residual <= 1e-10);  // as in the cold case
  BOOST_TEST(r1.active_bounds == p1.active);
  BOOST_TEST(r1.iterations < c1.iterations);
  BOOST_TEST(max_abs_difference(r1.x, c1.x) / (1.0 + c1.x.lpNorm<Eigen::Infinity>()) <=
             100.0 * kappa * std::numeric_limits<double>::epsilon());  // as in the cold-start comparisons
}

BOOST_AUTO_TEST_CASE(warm_start_follows_a_smooth_active_set_change) {
  for (const double kappa : kConditions)
    for (unsigned seed = 25; seed < 29; ++seed) {
      Draws d = draw(seed, kappa, active_count(seed));
      const Instance p0 = build(d);
      // The next tick: one active variable leaves its bound by 1e-3 scales (the bound stays), and the inactive
      // variable nearest its finite lower bound moves onto it with a small multiplier; the rest drifts by 1e-3.
      int released = -1, added = -1;
      for (int i = 0; i < kN; ++i) {
        if (released < 0 && d.side[i] != 0) released = i;
        const bool nearer = added < 0 || d.gap_low(i) / d.scale(i) < d.gap_low(added) / d.scale(added);
        if (d.side[i] == 0 && !d.low_inf[i] && nearer) added = i;
      }
      const double step = 1e-3 * d.scale(released);
      d.x_star(released) += d.side[released] * step;
      (d.side[released] == 1 ? d.gap_low : d.gap_up)(released) = step;
      (d.side[released] == 1 ? d.low_inf : d.up_inf)[released] = 0;
      (d.side[released] == 1 ? d.gap_up : d.gap_low)(released) = 0.5 * d.scale(released);
      d.side[released] = 0;
      d.x_star(added) -= d.gap_low(added);
      d.side[added] = 1;
      d.multiplier(added) = 1e-3;
      const Instance p1 = build(perturbed(d, seed + 3000, 1e-3));
      check_warm_start(p0, p1, kappa, "smooth change", seed);
    }
}

BOOST_AUTO_TEST_CASE(warm_start_follows_an_active_set_jump) {
  for (const double kappa : {1e2, 1e6, 1e8})
    for (unsigned seed = 30; seed < 34; ++seed) {
      Draws d = draw(seed, kappa, active_count(seed));
      const Instance p0 = build(d);
      // The next problem releases one active bound (moved 0.5 scales away) and activates one inactive one (its bound
      // moved 0.05–1 scales onto the solution): the warm start holds the first on its far new bound, and the steps
      // from there hit other bounds, so this takes more iterations than a smooth change, but still fewer than cold.
      int released = -1, added = -1;
      for (int i = 0; i < kN && (released < 0 || added < 0); ++i) {
        if (released < 0 && d.side[i] != 0) released = i;
        if (added < 0 && d.side[i] == 0) added = i;
      }
      d.gap_low(released) = d.gap_up(released) = 0.5 * d.scale(released);
      d.low_inf[released] = d.up_inf[released] = 0;
      d.side[released] = 0;
      d.side[added] = 1;
      const Instance p1 = build(perturbed(d, seed + 2000, 1e-3));
      check_warm_start(p0, p1, kappa, "jump", seed);
    }
}

BOOST_AUTO_TEST_CASE(warm_start_survives_bounds_that_disappear_or_collapse) {
  const Instance p = controller_instance(40, 1e4, 10);
  BoxQpSolver solver(kN);
  (void)solver.solve(p.H, p.g, p.lower, p.upper);
  // Every previously active bound removed, and one variable pinned (l = u): the held variables must be released or
  // re-held where they can be.
  Eigen::VectorXd lower = p.lower, upper = p.upper;
  for (int i = 0; i < kN; ++i) {
    if (lower(i) == p.x_star(i)) lower(i) = -kInf;
    if (upper(i) == p.x_star(i)) upper(i) = kInf;
  }
  lower(3) = upper(3) = 0.5 * p.x_star(3);
  const BoxQpResult r = solver.solve(p.H, p.g, lower, upper);
  BoxQpSolver cold(kN);
  const BoxQpResult c = cold.solve(p.H, p.g, lower, upper);
  BOOST_TEST(r.status == BoxQpStatus::optimal);
  BOOST_TEST(r.kkt_residual <= 1e-10);  // as for the random instances
  BOOST_TEST(r.x(3) == lower(3));       // pinned exactly
  BOOST_TEST(within_bounds(r.x, lower, upper));
  // Same minimiser by two paths: 100·κ·ε as above.
  BOOST_TEST(max_abs_difference(r.x, c.x) / (1.0 + c.x.lpNorm<Eigen::Infinity>()) <=
             100.0 * 1e4 * std::numeric_limits<double>::epsilon());
}

BOOST_AUTO_TEST_CASE(reset_forgets_the_warm_start) {
  const Instance p = controller_instance(41, 1e4, 12);
  BoxQpSolver solver(kN);
  const int cold = solver.solve(p.H, p.g, p.lower, p.upper).iterations;
  BOOST_TEST(solver.solve(p.H, p.g, p.lower, p.upper).iterations == 1);  // warm from the optimum itself
  solver.reset();
  BOOST_TEST(solver.solve(p.H, p.g, p.lower, p.upper).iterations == cold);
  BOOST_TEST(cold > 1);  // so that the equality above tells a cold start from a warm one
}

BOOST_AUTO_TEST_CASE(unconstrained_case_equals_ldlt_solution) {
  for (const double kappa : {1e2, 1e4, 1e6}) {
    const Instance p = controller_instance(50, kappa, 0);
    const Eigen::VectorXd x_ldlt = p.H.ldlt().solve(-p.g);
    const Eigen::VectorXd none_low = Eigen::VectorXd::Constant(kN, -kInf);
    const Eigen::VectorXd none_up = Eigen::VectorXd::Constant(kN, kInf);
    BoxQpSolver solver(kN);
    const BoxQpResult r = solver.solve(p.H, p.g, none_low, none_up);
    BOOST_TEST(r.status == BoxQpStatus::optimal);
    BOOST_TEST(r.iterations == 1);
    BOOST_TEST(r.active_bounds == 0);
    // Cholesky and LDLT are both backward stable: their solutions differ by ≲ κ·ε·‖x‖ times a small constant
    // (100, as for the planted solutions).
    const double scale = 1.0 + x_ldlt.lpNorm<Eigen::Infinity>();
    BOOST_TEST(max_abs_difference(r.x, x_ldlt) / scale <= 100.0 * kappa * std::numeric_limits<double>::epsilon());
    // Finite bounds inactive at the minimiser (all 0.05–1 scales away from it) change nothing, although the cold
    // start clip(0) holds some variables on them first: same tolerance.
    BoxQpSolver boxed(kN);
    const BoxQpResult b = boxed.solve(p.H, p.g, p.lower, p.upper);
    BOOST_TEST(b.status == BoxQpStatus::optimal);
    BOOST_TEST(b.active_bounds == 0);
    BOOST_TEST(max_abs_difference(b.x, x_ldlt) / scale <= 100.0 * kappa * std::numeric_limits<double>::epsilon());
  }
}

BOOST_AUTO_TEST_CASE(hand_computed_two_variable_cases) {
  // H = [2 1; 1 2], g = (−4, −4), x₁ ≤ 1: the unconstrained minimiser (4/3, 4/3) violates x₁ ≤ 1, so x₁ = 1 and
  // ∂f/∂x₂ = x₁ + 2x₂ − 4 = 0 gives x₂ = 3/2; the multiplier ∂f/∂x₁ = 2 + 3/2 − 4 = −1/2 ≤ 0 is right for an upper
  // bound; f = ½(2 + 3 + 4.5) − 4 − 6 = −21/4.
  Eigen::MatrixXd H(2, 2);
  H << 2, 1, 1, 2;
  const Eigen::Vector2d g(-4, -4);
  BoxQpSolver solver(2);
  const BoxQpResult r = solver.solve(H, g, Eigen::Vector2d(-kInf, -kInf), Eigen::Vector2d(1, kInf));
  BOOST_TEST(r.status == BoxQpStatus::optimal);
  BOOST_TEST(r.x(0) == 1.0);  // held on its bound exactly
  // x₂ = (4 − 1)/2 through the 1×1 factor √2: a few roundings, so 4ε.
  BOOST_TEST(std::abs(r.x(1) - 1.5) <= 4 * std::numeric_limits<double>::epsilon());
  BOOST_TEST(std::abs(box_qp_objective(H, g, r.x) + 5.25) <= 1e-14);  // f to a few ulps of 5.25
  BOOST_TEST(r.active_bounds == 1);

  // g = (−4, 1), x ≥ 0: the cold start is the unconstrained minimiser H⁻¹(4, −1) = (3, −2) clipped to (3, 0),
  // holding x₂; the subspace minimiser 2x₁ − 4 = 0 gives x₁ = 2 (a feasible full step) with λ₂ = x₁ + 1 = 3 ≥ 0:
  // x = (2, 0) in one iteration, f = 4 − 8 = −4.
  BoxQpSolver second(2);
  const BoxQpResult s = second.solve(H, Eigen::Vector2d(-4, 1), Eigen::Vector2d(0, 0), Eigen::Vector2d(kInf, kInf));
  BOOST_TEST(s.status == BoxQpStatus::optimal);
  BOOST_TEST(s.iterations == 1);
  BOOST_TEST(std::abs(s.x(0) - 2.0) <= 4 * std::numeric_limits<double>::epsilon());  // 4/√2/√2: a few roundings
  BOOST_TEST(s.x(1) == 0.0);
  BOOST_TEST(std::abs(box_qp_objective(H, Eigen::Vector2d(-4, 1), s.x) + 4.0) <= 1e-14);  // a few ulps of 4
}

BOOST_AUTO_TEST_CASE(fixed_variables_and_a_box_excluding_the_origin) {
  const Instance p = controller_instance(60, 1e4, 8);
  // Five variables pinned (l = u) where the planted solution has them.
  Eigen::VectorXd lower = p.lower, upper = p.upper;
  for (int i = 0; i < 5; ++i) lower(i) = upper(i) = p.x_star(i);
  BoxQpSolver solver(kN);
  const BoxQpResult r = solver.solve(p.H, p.g, lower, upper);
  BOOST_TEST(r.status == BoxQpStatus::optimal);
  BOOST_TEST(r.kkt_residual <= 1e-10);  // as for the random instances
  for (int i = 0; i < 5; ++i) BOOST_TEST(r.x(i) == p.x_star(i));
  // Pinning variables at their optimal values keeps x* optimal: 100·κ·ε relative as for the planted solutions.
  BOOST_TEST(max_abs_difference(r.x, p.x_star) / (1.0 + p.x_star.lpNorm<Eigen::Infinity>()) <=
             100.0 * 1e4 * std::numeric_limits<double>::epsilon());

  // A box strictly above the origin, x ≥ 1, with the unconstrained minimiser 0.5·1 below it: the cold start (that
  // minimiser clipped) holds every variable, an empty free block, and frees them one by one.
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(kN);
  BoxQpSolver above(kN);
  const BoxQpResult a = above.solve(p.H, p.H * (-0.5 * one), one, Eigen::VectorXd::Constant(kN, kInf));
  BOOST_TEST(a.status == BoxQpStatus::optimal);
  BOOST_TEST(a.kkt_residual <= 1e-10);  // as above
  BOOST_TEST(within_bounds(a.x, one, Eigen::VectorXd::Constant(kN, kInf)));
}

BOOST_AUTO_TEST_CASE(iteration_limit_is_reported) {
  const Instance p = controller_instance(70, 1e4, 12);
  BoxQpSolver capped(kN, BoxQpOptions{.max_iterations = 1, .optimality_tolerance = 1e-12});
  const BoxQpResult r = capped.solve(p.H, p.g, p.lower, p.upper);
  BOOST_TEST(r.status == BoxQpStatus::iteration_limit);
  BOOST_TEST(r.iterations == 1);
  BOOST_TEST(within_bounds(r.x, p.lower, p.upper));  // still feasible
  BOOST_TEST(r.kkt_residual > 1e-10);                // and not optimal
  // It descends: no worse than the start clip(0).
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(kN).cwiseMax(p.lower).cwiseMin(p.upper);
  BOOST_TEST(box_qp_objective(p.H, p.g, r.x) <= box_qp_objective(p.H, p.g, start));
  BoxQpSolver full(kN);
  BOOST_TEST(full.solve(p.H, p.g, p.lower, p.upper).iterations > 1);  // the case does need more than one
}

BOOST_AUTO_TEST_CASE(kkt_residual_detects_perturbed_optima) {
  const Instance p = controller_instance(80, 1e4, 10);
  BoxQpSolver solver(kN);
  const BoxQpResult r = solver.solve(p.H, p.g, p.lower, p.upper);
  BOOST_TEST(r.kkt_residual <= 1e-10);
  int free_i = -1, low_i = -1;
  for (int i = 0; i < kN; ++i) {
    if (free_i < 0 && r.x(i) > p.lower(i) && r.x(i) < p.upper(i)) free_i = i;
    if (low_i < 0 && r.x(i) == p.lower(i)) low_i = i;
  }
  BOOST_REQUIRE(free_i >= 0);
  BOOST_REQUIRE(low_i >= 0);
  const double step = 1e-6 * (1.0 + r.x.lpNorm<Eigen::Infinity>());
  // Each mutation is 1e-6 of the solution's scale, which moves the gradient by ~1e-6·H_ii (H_ii ≳ 1e-2 here) or
  // leaves the box by 1e-6: residuals ≳ 1e-9, so "clearly > 1e-10" is asserted as > 1e-9.
  Eigen::VectorXd x = r.x;
  x(free_i) += step;  // off the stationary point along a free variable
  BOOST_TEST(box_qp_kkt_residual(p.H, p.g, p.lower, p.upper, x) > 1e-9);
  x = r.x;
  x(low_i) -= step;  // out of the box
  BOOST_TEST(box_qp_kkt_residual(p.H, p.g, p.lower, p.upper, x) > 1e-9);
  Eigen::VectorXd g = p.g;
  g(low_i) -= 2.0 * (r.x.dot(p.H.row(low_i)) + p.g(low_i));  // multiplier λ ↦ −λ: the bound should be released
  BOOST_TEST(box_qp_kkt_residual(p.H, g, p.lower, p.upper, r.x) > 1e-9);
  // Only H's lower triangle counts: garbage above the diagonal changes nothing (bit for bit).
  Eigen::MatrixXd H = p.H;
  H.triangularView<Eigen::StrictlyUpper>().setConstant(1e6);
  BOOST_TEST(box_qp_kkt_residual(H, p.g, p.lower, p.upper, r.x) == r.kkt_residual);
  BoxQpSolver lower_only(kN);
  BOOST_TEST(max_abs_difference(lower_only.solve(H, p.g, p.lower, p.upper).x, r.x) == 0.0);
}

BOOST_AUTO_TEST_CASE(bad_input_throws) {
  const Instance p = controller_instance(90, 1e2, 6);
  BoxQpSolver solver(kN);
  const auto throws = [&](const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& l,
                          const Eigen::VectorXd& u) {
    try {
      (void)solver.solve(H, g, l, u);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      return what.find("expected") != std::string::npos && what.find("got") != std::string::npos;
    }
    return false;
  };
  const Eigen::VectorXd short_vector = Eigen::VectorXd::Zero(kN - 1);
  BOOST_TEST(throws(Eigen::MatrixXd::Identity(3, 3), p.g, p.lower, p.upper));
  BOOST_TEST(throws(Eigen::MatrixXd::Identity(kN, kN - 1), p.g, p.lower, p.upper));
  BOOST_TEST(throws(p.H, short_vector, p.lower, p.upper));
  BOOST_TEST(throws(p.H, p.g, short_vector, p.upper));
  BOOST_TEST(throws(p.H, p.g, p.lower, short_vector));
  Eigen::VectorXd lower = p.lower;
  lower(7) = p.upper(7) + 1.0;  // lower > upper
  BOOST_TEST(throws(p.H, p.g, lower, p.upper));
  lower = p.lower;
  lower(8) = std::nan("");
  BOOST_TEST(throws(p.H, p.g, lower, p.upper));
  lower = p.lower;
  lower(9) = kInf;  // no feasible x₉
  BOOST_TEST(throws(p.H, p.g, lower, Eigen::VectorXd::Constant(kN, kInf)));
  Eigen::MatrixXd H = p.H;
  H(4, 2) = std::nan("");
  BOOST_TEST(throws(H, p.g, p.lower, p.upper));
  Eigen::VectorXd g = p.g;
  g(5) = kInf;
  BOOST_TEST(throws(p.H, g, p.lower, p.upper));
  // Not positive definite: −I (every pivot negative) and a matrix with one negative eigenvalue, all bounds infinite
  // so that the whole H is factored.
  const Eigen::VectorXd none_low = Eigen::VectorXd::Constant(kN, -kInf);
  const Eigen::VectorXd none_up = Eigen::VectorXd::Constant(kN, kInf);
  BOOST_TEST(throws(-Eigen::MatrixXd::Identity(kN, kN), p.g, none_low, none_up));
  H = p.H;
  H -= 2.0 * Eigen::VectorXd::Unit(kN, 11) * Eigen::VectorXd::Unit(kN, 11).transpose() * H(11, 11);
  BOOST_TEST(throws(H, p.g, none_low, none_up));
  // An indefinite H met only when a variable is freed (the append's pivot): x₀ held at 0 by the cold start, then
  // freed by g₀ < 0.
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2);
  K(1, 0) = 2.0;  // [1 2; 2 1]: eigenvalues 3, −1
  BoxQpSolver small(2);
  BOOST_CHECK_THROW((void)small.solve(K, Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, -kInf),
                                      Eigen::Vector2d(kInf, kInf)),
                    std::invalid_argument);
  // The solver is usable after a throw (cold).
  const BoxQpResult r = solver.solve(p.H, p.g, p.lower, p.upper);
  BOOST_TEST(r.status == BoxQpStatus::optimal);
  BOOST_TEST(r.kkt_residual <= 1e-10);  // as for the random instances
  // Constructor and residual checks.
  BOOST_CHECK_THROW(BoxQpSolver(-1), std::invalid_argument);
  BOOST_CHECK_THROW(BoxQpSolver(kN, BoxQpOptions{.max_iterations = 0}), std::invalid_argument);
  BOOST_CHECK_THROW(BoxQpSolver(kN, BoxQpOptions{.optimality_tolerance = -1.0}), std::invalid_argument);
  BOOST_CHECK_THROW((void)box_qp_kkt_residual(p.H, short_vector, p.lower, p.upper, r.x), std::invalid_argument);
  BOOST_CHECK_THROW((void)box_qp_kkt_residual(Eigen::MatrixXd::Zero(kN, kN), p.g, p.lower, p.upper, r.x),
                    std::invalid_argument);
  BOOST_CHECK_THROW((void)solve_box_qp_ipopt(p.H, short_vector, p.lower, p.upper), std::invalid_argument);
  BOOST_CHECK_THROW((void)solve_box_qp_ipopt(p.H, p.g, p.lower, p.upper, 0.0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(empty_problem_is_trivially_optimal) {
  BoxQpSolver solver(0);
  const Eigen::VectorXd none(0);
  const BoxQpResult r = solver.solve(Eigen::MatrixXd(0, 0), none, none, none);
  BOOST_TEST(r.status == BoxQpStatus::optimal);
  BOOST_TEST(r.x.size() == 0);
  BOOST_TEST(r.kkt_residual == 0.0);
}
