#include "walkrun/core/vertical_plan.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"
#include "walkrun/core/errors.h"
#include "walkrun/core/format.h"
#include "walkrun/core/mutation.h"
#include "walkrun/core/polynomial.h"
#include "waypoint_recursion.h"

namespace walkrun {

std::vector<WalkingPhase> walking_phases(const Timeline& tl, const WalkingWaypoints& walk, double b) {
  std::vector<WalkingPhase> phases;
  phases.reserve(static_cast<std::size_t>(walk.size() - 1));
  for (Eigen::Index p = 0; p + 1 < walk.size(); ++p)
    phases.push_back(WalkingPhase::linear(*tl.phases[walk.first_phase + static_cast<std::size_t>(p)].duration, b));
  return phases;
}

namespace {

/// An N×3 waypoint matrix with z in its last column (solve_rest_waypoints() acts on all three axes).
WaypointMatrix z_only(const Eigen::VectorXd& z) {
  WaypointMatrix m = WaypointMatrix::Zero(z.size(), 3);
  m.col(2) = z;
  return m;
}
/// The recursions (3.27)/(3.33) of dcm_waypoints()/com_waypoints() on the z axis alone (the same arithmetic per
/// coordinate, without N×3 temporaries).
Eigen::VectorXd dcm_z(std::span<const WalkingPhase> ph, const Eigen::VectorXd& vrp, double terminal) {
  WALKRUN_CHECK(static_cast<std::size_t>(vrp.size()) == ph.size() + 1, "one VRP waypoint more than phases");
  Eigen::VectorXd dcm(vrp.size());
  dcm(vrp.size() - 1) = terminal;  // (3.25)/(5.7)
  recursion::dcm_backward(ph, vrp, dcm);
  return dcm;
}
Eigen::VectorXd com_z(std::span<const WalkingPhase> ph, const Eigen::VectorXd& vrp, const Eigen::VectorXd& dcm,
                      double initial) {
  WALKRUN_CHECK(static_cast<std::size_t>(vrp.size()) == ph.size() + 1 && dcm.size() == vrp.size(),
                "one VRP and DCM waypoint more than phases");
  Eigen::VectorXd com(vrp.size());
  com(0) = initial;  // (3.30)/(5.9)
  recursion::com_forward(ph, vrp, dcm, com);
  return com;
}

}  // namespace

VerticalPlan plan_vertical(const Timeline& tl, const PlanConstants& c) {
  const double g = c.gravity, b = c.b;
  VerticalPlan vp;
  vp.walks.resize(tl.walks.size());
  vp.runs.resize(tl.runs.size());
  for (std::size_t j = 0; j < tl.walks.size(); ++j) vp.walks[j].phases = walking_phases(tl, tl.walks[j], b);
  auto phases = [&vp](std::size_t j) -> const std::vector<WalkingPhase>& { return vp.walks[j].phases; };

  // Fig. 5.2, first: the vertical DCM of every walk, from its VRP waypoints and the terminal condition (5.7).
  for (std::size_t j = 0; j < tl.walks.size(); ++j) {
    const WalkingWaypoints& w = tl.walks[j];
    WalkVertical& wv = vp.walks[j];
    const Eigen::Index n = w.size();
    // mutant ecmp_vrp_offset_sign: v_z = z_ecmp − Δz_vrp (the offset of (3.8) subtracted).
    if (mutation::active(mutation::Mutant::ecmp_vrp_offset_sign))
      wv.vrp = w.ecmp.col(2).array() - c.vrp_height;
    else
      wv.vrp = w.ecmp.col(2).array() + c.vrp_height;  // (3.8)
    if (w.starts_standing && w.ends_standing) {
      // One walk from standing to standing: (5.48)–(5.53) for its two computed waypoints (in z as in x, y).
      WaypointMatrix v = solve_rest_waypoints(phases(j), z_only(wv.vrp), w.computed_rows[0], w.computed_rows[1]);
      wv.vrp = v.col(2);
    } else if (w.starts_standing && mutation::active(mutation::Mutant::rest_row_dropped)) {
      // mutant rest_row_dropped: (5.51) in z not imposed; the computed waypoint keeps its eCMP height (3.8).
    } else if (w.starts_standing) {
      // (5.51) in z: ξ_z,1 = v_z,1. ξ is affine in the computed waypoint c: ξ = ξ⁰ + c ξ^e (the recursion is linear).
      const Eigen::Index k = w.computed_rows.front();
      wv.vrp(k) = 0.0;
      const Eigen::VectorXd xi0 = dcm_z(phases(j), wv.vrp, wv.vrp(n - 1));
      const Eigen::VectorXd xie = dcm_z(phases(j), Eigen::VectorXd::Unit(n, k), 0.0);
      if (!(std::abs(xie(0)) > 1e-12))
        throw PlanningError(w.sequence, "waypoint " + std::to_string(k + 1),
                            "expected the computed stand-to-walk waypoint to move the first DCM, got a factor " +
                                format_number(xie(0)),
                            "|∂ξ_z,1/∂v_z,2| > 1e-12 (5.51)");
      wv.vrp(k) = (wv.vrp(0) - xi0(0)) / xie(0);
    }
    // A last walk after a run is solved with that run's last stance below; its DCM depends on its CoM there.
    if (!(w.ends_standing && !w.starts_standing)) wv.dcm = dcm_z(phases(j), wv.vrp, wv.vrp(n - 1));  // (5.7)/(5.8)
  }

  // Forward recursion: walk 1 (5.11), run 1, walk 2 (5.2), … .
  {
    WalkVertical& first = vp.walks.front();
    first.com = com_z(phases(0), first.vrp, first.dcm, first.vrp(0));  // (5.11)/(5.9)
  }
  for (std::size_t r = 0; r < tl.runs.size(); ++r) {
    const RunningStances& rs = tl.runs[r];
    const WalkVertical& prev = vp.walks[r];
    WalkVertical& next = vp.walks[r + 1];
    const WalkingWaypoints& next_w = tl.walks[r + 1];
    RunVertical& rv = vp.runs[r];
    const std::size_t n = rs.size();
    rv.stances.reserve(n);
    rv.apex_targets.reserve(n - 1);
    rv.flights.reserve(n - 1);
    try {
      // Stance 1 (walk-to-run): (5.1) z_TD = z_N, (5.4) ż_TD = (ξ_z,N − z_N)/b, (5.5) z̈_TD = (z_N − v_z,N)/b².
      const Eigen::Index m = prev.com.size();
      double z_td = prev.com(m - 1);
      double vz_td = (prev.dcm(m - 1) - prev.com(m - 1)) / b;
      double az_td = (prev.com(m - 1) - prev.vrp(m - 1)) / (b * b);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const double next_floor = rs.feet[i + 1].z();
        const double Ts = rs.params[i].stance;
        rv.apex_targets.push_back(next_floor + rs.params[i].apex_height);  // (4.10)
        rv.stances.push_back(vertical_stance(z_td, vz_td, az_td, Ts, rv.apex_targets.back(), g,
                                             static_cast<int>(i + 1)));  // (5.13), (4.15)
        FlightToTouchdown f;
        try {
          // (4.5)–(4.7), to the touchdown height of the next stance
          f = flight_to_touchdown(rv.stances.back().coefficients, Ts, next_floor, rs.params[i + 1], g);
        } catch (const PlanningError& e) {
          throw PlanningError(std::nullopt, "flight " + std::to_string(i + 1), e.reason(), e.limit());
        }
        rv.flights.push_back(f.duration);
        z_td = f.touchdown_height;
        vz_td = f.touchdown_vz;
        az_td = -g;
      }
      const double T = rs.params[n - 1].stance;
      const std::vector<WalkingPhase>& ph = phases(r + 1);
      const Eigen::Index nw = next_w.size();
      if (!next_w.ends_standing) {
        // Stance N (run-to-walk) by (5.14) with the next walk's first VRP (5.6) and DCM (5.3) waypoints.
        rv.stances.push_back(vertical_stance_to_walk(z_td, vz_td, T, next.vrp(0), next.dcm(0), b, g, static_cast<int>(n)));
      } else {
        // The last walk: its computed waypoint c (row N−2) and the last stance p_z,N solve together
        //   B_z,N p − [0 0 0 0 ξ^e_1]ᵀ c = [z_TD ż_TD −g v_z,1 ξ⁰_1]ᵀ          (5.14) with (5.3), (5.6)
        //   X^x t_zᵀ(T) p + X^c c = v_z,N − X⁰                                    (5.52): z_N = v_z,N
        // where ξ = ξ⁰ + c ξ^e and z_N = X⁰ + X^x z_1 + X^c c are the linear recursions (5.8)/(5.9) and z_1 = z_TO,N
        // (5.2). A forward-only recursion would leave a velocity jump at this last gait change.
        const Eigen::Index k = next_w.computed_rows.back();
        next.vrp(k) = 0.0;
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(nw, k);
        const Eigen::VectorXd xi0 = dcm_z(ph, next.vrp, next.vrp(nw - 1)), xie = dcm_z(ph, e, 0.0);
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nw);
        const double X0 = com_z(ph, next.vrp, xi0, 0.0)(nw - 1);
        const double Xx = com_z(ph, zero, zero, 1.0)(nw - 1);
        const double Xc = com_z(ph, e, xie, 0.0)(nw - 1);
        Eigen::Matrix<double, 6, 6> K = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> rhs;
        K.topLeftCorner<5, 5>() = run_to_walk_rows(T, b);
        K(4, 5) = -xie(0);
        K.block<1, 5>(5, 0) = Xx * time_row<5>(T, 0);
        K(5, 5) = Xc;
        rhs << z_td, vz_td, -g, next.vrp(0), xi0(0), next.vrp(nw - 1) - X0;
        if (mutation::active(mutation::Mutant::last_walk_forward_only)) {
          // mutant last_walk_forward_only: the stance by (5.14) with ξ⁰_1 (c taken as 0), then c from (5.52) for
          // its takeoff height — the DCM the stance was built for is no longer the walk's.
          rv.stances.push_back(vertical_stance_to_walk(z_td, vz_td, T, next.vrp(0), xi0(0), b, g, static_cast<int>(n)));
          const double z_to = polynomial_state<5>(rv.stances.back().coefficients, T)(0);
          next.vrp(k) = (next.vrp(nw - 1) - X0 - Xx * z_to) / Xc;
          next.dcm = dcm_z(ph, next.vrp, next.vrp(nw - 1));
        } else {
          const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(K);
          if (!lu.isInvertible())
            throw PlanningError(std::nullopt, "stance " + std::to_string(n),
                                "expected the final walk's computed waypoint to determine its rest, got a singular "
                                "coupled system",
                                "an invertible 6×6 system (5.14) with (5.52)");
          const Eigen::Matrix<double, 6, 1> u = lu.solve(rhs);
          next.vrp(k) = u(5);
          rv.stances.push_back(vertical_stance_to_walk(z_td, vz_td, T, next.vrp(0), (xi0 + u(5) * xie)(0), b, g,
                                                       static_cast<int>(n)));
          next.dcm = dcm_z(ph, next.vrp, next.vrp(nw - 1));
        }
      }
      // (5.2): the next walk starts at the last takeoff height.
      const double z_to = polynomial_state<5>(rv.stances.back().coefficients, T)(0);
      next.com = com_z(ph, next.vrp, next.dcm, z_to);
    } catch (const PlanningError& e) {
      throw e.in_sequence(rs.sequence, "run");
    }
  }
  return vp;
}

}  // namespace walkrun
