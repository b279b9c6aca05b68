#include "walkrun/core/dcm_walking.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"
#include "walkrun/core/mutation.h"
#include "waypoint_recursion.h"

namespace walkrun {

WalkingPhase::WalkingPhase(double duration, double b, Polynomial f)
    : duration_(duration), b_(b), f_(std::move(f)) {
  // σ(t) = Σ_{j=0}^{n_poly} b^j f^{(j)}(t)                                     (3.14)
  // ρ(t) = Σ_{j=0}^{n_poly} (−1)^j b^j σ^{(j)}(t)                              (3.20)
  // For f = t/T: σ = (t + b)/T, ρ = t/T.
  const int n = f_.degree();
  double bj = 1.0;
  for (int j = 0; j <= n; ++j, bj *= b_) sigma_ += bj * f_.differentiated(j);
  bj = 1.0;
  for (int j = 0; j <= n; ++j, bj *= -b_) rho_ += bj * sigma_.differentiated(j);
  sigma_end_ = sigma_(duration_);
  rho_start_ = rho_(0.0);
}

WalkingPhase WalkingPhase::linear(double duration, double b) {
  if (!(std::isfinite(duration) && duration > 0.0))
    throw std::invalid_argument("WalkingPhase: expected a positive finite duration, got " + std::to_string(duration));
  if (!(std::isfinite(b) && b > 0.0))
    throw std::invalid_argument("WalkingPhase: expected a positive finite b, got " + std::to_string(b));
  return WalkingPhase(duration, b, Polynomial{0.0, 1.0 / duration});  // f(t) = t/T  (3.10)
}

DcmWeights WalkingPhase::dcm_weights(double t) const {
  // (3.16): ξ(t) = (1 − σ(t) − e^{(t−T)/b}(1 − σ_T)) v_0 + (σ(t) − e^{(t−T)/b} σ_T) v_T + e^{(t−T)/b} ξ_T
  const double sigma_t = sigma_(t);
  const double sigma_T = sigma_end_;
  // mutant dcm_positive_exponent: e^{(T−t)/b} (the stable and unstable directions confused).
  const double e = mutation::active(mutation::Mutant::dcm_positive_exponent) ? std::exp((duration_ - t) / b_)
                                                                             : std::exp((t - duration_) / b_);
  return {1.0 - sigma_t - e * (1.0 - sigma_T), sigma_t - e * sigma_T, e};
}

ComWeights WalkingPhase::com_weights(double t) const {
  // Solving ẋ = −(x − ξ)/b (3.17) with ξ(t) = v_Σ(t) + e^{(t−T)/b} c, c = ξ_T − v_Σ(T) (3.12)/(3.13):
  //   particular part of v_Σ:      v_0 + ρ(t)(v_T − v_0)       (ρ + bρ' = σ telescopes, (3.20))
  //   particular part of e^{(t−T)/b}c:  (c/2) e^{(t−T)/b}
  //   homogeneous part:            e^{−t/b} d, d fixed by x(0) = x_0.
  // Collecting terms gives (3.19)/(3.21) with
  //   γ_x(t) = (e^{(t−T)/b} − e^{−(t+T)/b})/2 = (e^{(2t−T)/b} − e^{−T/b}) / (2 e^{t/b})
  //   α_x(t) = 1 − e^{−t/b}(1 − ρ_0) − ρ(t) − γ_x(t)(1 − σ_T)
  //   β_x(t) = ρ(t) − e^{−t/b} ρ_0 − γ_x(t) σ_T
  //   δ_x(t) = e^{−t/b}.
  // (The extracted thesis text prints "1 + ρ_0" in α_x; the derivation gives 1 − ρ_0. For linear
  //  interpolation ρ_0 = 0 and both agree; tests/dcm_walking_test checks (3.17) numerically.)
  const double rho_t = rho_(t);
  const double rho_0 = rho_start_;
  const double sigma_T = sigma_end_;
  const double em = std::exp(-t / b_);
  // mutant com_closed_form_sign: γ_x = (e^{(t−T)/b} + e^{−(t+T)/b})/2, a sign slip in (3.21).
  const double gamma = mutation::active(mutation::Mutant::com_closed_form_sign)
                           ? 0.5 * (std::exp((t - duration_) / b_) + std::exp(-(t + duration_) / b_))
                           : 0.5 * (std::exp((t - duration_) / b_) - std::exp(-(t + duration_) / b_));
  return {1.0 - em * (1.0 - rho_0) - rho_t - gamma * (1.0 - sigma_T), rho_t - em * rho_0 - gamma * sigma_T, gamma,
          em};
}

namespace {
void require_waypoints(std::span<const WalkingPhase> phases, const WaypointMatrix& m, const char* what) {
  if (phases.empty()) throw std::invalid_argument("walking sequence: expected at least one phase, got 0");
  if (static_cast<std::size_t>(m.rows()) != phases.size() + 1)
    throw std::invalid_argument(std::string("walking sequence: expected ") + std::to_string(phases.size() + 1) + " " +
                                what + " waypoints (phases + 1), got " + std::to_string(m.rows()));
}
}  // namespace

WaypointMatrix dcm_waypoints(std::span<const WalkingPhase> phases, const WaypointMatrix& vrp,
                             const Eigen::RowVector3d& dcm_terminal) {
  require_waypoints(phases, vrp, "VRP");
  const Eigen::Index n = vrp.rows();
  WaypointMatrix dcm(n, 3);
  dcm.row(n - 1) = dcm_terminal;  // (3.25) / ξ_TC of (5.32)
  recursion::dcm_backward(phases, vrp, dcm);  // (3.27)
  return dcm;
}

WaypointMatrix com_waypoints(std::span<const WalkingPhase> phases, const WaypointMatrix& vrp,
                             const WaypointMatrix& dcm, const Eigen::RowVector3d& com_initial) {
  require_waypoints(phases, vrp, "VRP");
  require_waypoints(phases, dcm, "DCM");
  const Eigen::Index n = vrp.rows();
  WaypointMatrix com(n, 3);
  com.row(0) = com_initial;  // (3.30) / x_IC of (5.9)
  recursion::com_forward(phases, vrp, dcm, com);  // (3.33)
  return com;
}

WalkingPreview walking_preview(std::span<const WalkingPhase> phases) {
  if (phases.empty()) throw std::invalid_argument("walking sequence: expected at least one phase, got 0");
  const Eigen::Index n = static_cast<Eigen::Index>(phases.size()) + 1;
  WalkingPreview m;
  m.A_xi = Eigen::MatrixXd::Zero(n, n);
  m.A_ab = Eigen::MatrixXd::Zero(n, n);
  m.a_tc = Eigen::VectorXd::Unit(n, n - 1);
  m.B_x = Eigen::MatrixXd::Zero(n, n);
  m.B_xi = Eigen::MatrixXd::Zero(n, n);
  m.B_ab = Eigen::MatrixXd::Zero(n, n);
  m.b_ic = Eigen::VectorXd::Unit(n, 0);
  for (Eigen::Index p = 0; p + 1 < n; ++p) {
    const WalkingPhase& phase = phases[static_cast<std::size_t>(p)];
    const DcmWeights d = phase.dcm_weights(0.0);  // (3.24)
    m.A_xi(p, p + 1) = d.gamma;                   // (3.28)
    m.A_ab(p, p) = d.alpha;                       // (5.33)
    m.A_ab(p, p + 1) = d.beta;
    const ComWeights c = phase.com_weights(phase.duration());  // (3.31)
    m.B_x(p + 1, p) = c.delta;                                 // (3.34)
    m.B_xi(p + 1, p + 1) = c.gamma;
    m.B_ab(p + 1, p) = c.alpha;  // (5.10)
    m.B_ab(p + 1, p + 1) = c.beta;
  }
  return m;
}

WaypointMatrix WalkingPreview::dcm(const WaypointMatrix& vrp, const Eigen::RowVector3d& dcm_terminal) const {
  if (vrp.rows() != A_xi.rows())
    throw std::invalid_argument("WalkingPreview::dcm: expected " + std::to_string(A_xi.rows()) + " VRP waypoints, got " +
                                std::to_string(vrp.rows()));
  const Eigen::Index n = A_xi.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  return (I - A_xi).partialPivLu().solve(A_ab * vrp + a_tc * dcm_terminal);  // (5.32)
}

WaypointMatrix WalkingPreview::com(const WaypointMatrix& vrp, const WaypointMatrix& dcm,
                                   const Eigen::RowVector3d& com_initial) const {
  if (vrp.rows() != B_x.rows() || dcm.rows() != B_x.rows())
    throw std::invalid_argument("WalkingPreview::com: expected " + std::to_string(B_x.rows()) +
                                " VRP and DCM waypoints, got " + std::to_string(vrp.rows()) + " and " +
                                std::to_string(dcm.rows()));
  const Eigen::Index n = B_x.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  return (I - B_x).partialPivLu().solve(B_xi * dcm + B_ab * vrp + b_ic * com_initial);  // (5.36)
}

}  // namespace walkrun

namespace walkrun {

WaypointMatrix solve_rest_waypoints(std::span<const WalkingPhase> phases, WaypointMatrix vrp, Eigen::Index first_free,
                                    Eigen::Index last_free) {
  require_waypoints(phases, vrp, "VRP");
  const Eigen::Index n = vrp.rows();
  if (!(0 < first_free && first_free < last_free && last_free < n - 1))
    throw std::invalid_argument("solve_rest_waypoints: expected 0 < first_free < last_free < " +
                                std::to_string(n - 1) + ", got " + std::to_string(first_free) + ", " +
                                std::to_string(last_free));
  // Both ξ_wp,1 and x_wp,N are linear in v_wp (with ξ_N = v_N, x_1 = v_1):
  //   ξ_1 = u_1 v,  x_N = u_N v   (rows of U in (5.47) for a single sequence).
  // Split v = v_fixed + e_a c_a + e_b c_b and solve  [u_1a u_1b; u_Na u_Nb] [c_a; c_b] = [v_1; v_N] − [u_1; u_N] v_fixed.
  auto rows = [&](const WaypointMatrix& v) {
    const WaypointMatrix dcm = dcm_waypoints(phases, v, v.row(n - 1));  // (5.43)
    const WaypointMatrix com = com_waypoints(phases, v, dcm, v.row(0));  // (5.42)
    return std::pair<Eigen::RowVector3d, Eigen::RowVector3d>{dcm.row(0), com.row(n - 1)};
  };
  vrp.row(first_free).setZero();
  vrp.row(last_free).setZero();
  const auto [dcm1_fixed, comN_fixed] = rows(vrp);
  WaypointMatrix unit = WaypointMatrix::Zero(n, 3);
  unit.row(first_free).setOnes();
  const auto [dcm1_a, comN_a] = rows(unit);
  unit.row(first_free).setZero();
  unit.row(last_free).setOnes();
  const auto [dcm1_b, comN_b] = rows(unit);
  Eigen::Matrix2d K;
  K << dcm1_a(0), dcm1_b(0), comN_a(0), comN_b(0);  // same scalar weights in every axis
  const double scale = K.cwiseAbs().maxCoeff();
  if (!(std::abs(K.determinant()) > 1e-12 * scale * scale))
    throw std::invalid_argument("stand-walk transition: expected the free VRP waypoints to be determined by (5.51)/(5.52), "
                                "got a singular system (determinant " + std::to_string(K.determinant()) + ")");
  Eigen::Matrix<double, 2, 3> rhs;
  rhs.row(0) = vrp.row(0) - dcm1_fixed;
  rhs.row(1) = vrp.row(n - 1) - comN_fixed;
  const Eigen::Matrix<double, 2, 3> c = K.partialPivLu().solve(rhs);  // (5.53)
  vrp.row(first_free) = c.row(0);
  vrp.row(last_free) = c.row(1);
  return vrp;
}

}  // namespace walkrun
