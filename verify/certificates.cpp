#include "walkrun/verify/certificates.h"

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "walkrun/core/quadrature.h"
#include "walkrun/core/running.h"

namespace walkrun {

namespace {

double norm_inf(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

/// Jump bound in SI units (issue 5): 1e-9 m, m/s, m/s²; the leg force F = m(ẍ + g) is held to m·1e-9 N, the
/// same bound per unit mass — 1e-9 N on a body weight of ~800 N would be 1e-12 relative, stricter than every
/// other quantity and below the rounding of m/b²·(x − r_ecmp).
constexpr double kJump = 1e-9;

std::string boundary_name(const std::vector<PlanPhase>& ph, std::size_t i) {
  return fmt::format("boundary {} ({} {} → {} {}, t = {:.6g} s)", i, to_string(ph[i].gait), to_string(ph[i].kind),
                     to_string(ph[i + 1].gait), to_string(ph[i + 1].kind), ph[i].t1);
}

}  // namespace

bool Certificates::passed() const {
  for (const CertifiedValue& f : jumps)
    if (!f.passed()) return false;
  for (const CertifiedValue& f : conditions)
    if (!f.passed()) return false;
  for (const CertifiedValue& f : feasibility.min_vertical_force)
    if (!f.passed()) return false;
  return true;
}

double Certificates::worst_jump(const std::string& q) const {
  double m = 0.0;
  for (const CertifiedValue& f : jumps)
    if (f.name == q) m = std::max(m, f.value);
  return m;
}

std::vector<Eigen::Vector2d> support_polygon(std::span<const Eigen::Vector3d> centres, double length, double width) {
  std::vector<Eigen::Vector2d> pts;
  for (const Eigen::Vector3d& c : centres)
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) pts.emplace_back(c.x() + sx * length, c.y() + sy * width);
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double signed_distance_to_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull) {
  bool inside = true;
  double dist = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    const double side = e.x() * (p - a).y() - e.y() * (p - a).x();  // > 0: left of the edge (inside for CCW)
    if (side < 0) inside = false;
    const double s = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    dist = std::min(dist, (p - (a + s * e)).norm());
  }
  return inside ? dist : -dist;
}

Certificates certify(const Plan& plan) {
  Certificates out;
  const std::vector<PlanPhase>& ph = plan.phases();
  const PlanConstants& c = plan.constants();
  const double b = c.b, g = c.gravity;

  // Continuity at every phase and gait boundary.
  for (std::size_t i = 0; i + 1 < ph.size(); ++i) {
    const PlanSample l = plan.evaluate_in_phase(i, ph[i].duration());
    const PlanSample r = plan.evaluate_in_phase(i + 1, 0.0);
    const std::string where = boundary_name(ph, i);
    auto jump = [&](const char* name, const Eigen::Vector3d& a, const Eigen::Vector3d& bb, double bound, const char* unit) {
      out.jumps.push_back({name, where, norm_inf(a - bb), bound, unit});
    };
    jump("com", l.com, r.com, kJump, "m");
    jump("com_velocity", l.com_velocity, r.com_velocity, kJump, "m/s");
    jump("com_acceleration", l.com_acceleration, r.com_acceleration, kJump, "m/s²");
    jump("dcm", l.dcm, r.dcm, kJump, "m");
    jump("dcm_velocity", l.dcm_velocity, r.dcm_velocity, kJump, "m/s");
    jump("vrp", l.vrp, r.vrp, kJump, "m");
    jump("leg_force", l.leg_force, r.leg_force, kJump * c.mass, "N");
  }

  // ①–⑧ in the thesis' form: the running side against the walking side's expression (Tables 5.1/5.3).
  // A run is the phases from a walk-to-run boundary to the next run-to-walk boundary.
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // first and last stance phase
  for (std::size_t i = 1; i < ph.size(); ++i) {
    if (ph[i].gait == Gait::run && ph[i - 1].gait == Gait::walk) runs.emplace_back(i, i);
    if (ph[i].gait == Gait::walk && ph[i - 1].gait == Gait::run) runs.back().second = i - 1;
  }
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto [w2r, r2w] = runs[r];
    const PlanSample walk_end = plan.evaluate_in_phase(w2r - 1, ph[w2r - 1].duration());
    const PlanSample td = plan.evaluate_in_phase(w2r, 0.0);
    const PlanSample to = plan.evaluate_in_phase(r2w, ph[r2w].duration());
    const PlanSample walk_start = plan.evaluate_in_phase(r2w + 1, 0.0);
    const std::string a = fmt::format("run {} walk-to-run (t = {:.6g} s)", r, ph[w2r].t0);
    const std::string z = fmt::format("run {} run-to-walk (t = {:.6g} s)", r, ph[r2w].t1);
    auto cond = [&](const char* name, const std::string& where, const Eigen::Vector3d& v, const char* unit) {
      out.conditions.push_back({name, where, norm_inf(v), kJump, unit});
    };
    cond("① ξ_N,w = x_TD + b ẋ_TD (5.19)", a, walk_end.dcm - (td.com + b * td.com_velocity), "m");
    cond("③ x_TD = x_N,w (5.1)/(5.15)", a, td.com - walk_end.com, "m");
    cond("⑤ ẋ_TD = (ξ_N,w − x_N,w)/b (5.4)", a, td.com_velocity - (walk_end.dcm - walk_end.com) / b, "m/s");
    cond("⑦ ẍ_TD = (x_N,w − v_N,w)/b² (5.5)/(5.21)", a,
         td.com_acceleration - (walk_end.com - walk_end.vrp) / (b * b), "m/s²");
    cond("② ξ_1,w = x_TO + b ẋ_TO (5.3)", z, walk_start.dcm - (to.com + b * to.com_velocity), "m");
    cond("④ x_1,w = x_TO (5.2)/(5.17)", z, walk_start.com - to.com, "m");
    cond("⑥ ẋ_TO = (ξ_1,w − x_1,w)/b (5.20)", z, to.com_velocity - (walk_start.dcm - walk_start.com) / b, "m/s");
    cond("⑧ ẍ_TO = (x_1,w − v_1,w)/b² (5.6)/(5.22)", z,
         to.com_acceleration - (walk_start.com - walk_start.vrp) / (b * b), "m/s²");
    // Apex per flight (4.10)/(4.11) and the mean force-line intersection per stance (4.21)/(4.24).
    for (std::size_t p = w2r, i = 0; p <= r2w; p += 2, ++i) {
      if (p < r2w) {
        const PlanSample s = plan.evaluate_in_phase(p + 1, 0.0);
        const double apex = apex_height(s.com.z(), s.com_velocity.z(), g);
        out.conditions.push_back({"apex", fmt::format("run {} flight {} (t = {:.6g} s)", r, i + 1, ph[p + 1].t0),
                                  std::abs(apex - ph[p + 1].apex_target.value()), kJump, "m"});
      }
      const StanceSegment& seg = std::get<StanceSegment>(plan.segments()[p]);
      const Eigen::Vector3d& focus = ph[p].focus.value();
      const double T = ph[p].duration(), zf = focus.z();
      // 64 Gauss–Legendre nodes: the intersection is smooth inside the stance (bounded at the ends, see (4.21));
      // the planner's rules are 8/32 nodes, so this is an independent evaluation.
      const GaussLegendre q = gauss_legendre(64, 0.0, T);
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t k = 0; k < q.nodes.size(); ++k)
        mean += q.weights[k] / T *
                Eigen::Vector2d(focus_intersection(seg.x, seg.z, zf, g, q.nodes[k]), focus_intersection(seg.y, seg.z, zf, g, q.nodes[k]));
      out.conditions.push_back({"focus", fmt::format("run {} stance {} (t = {:.6g} s)", r, i + 1, ph[p].t0),
                                (mean - focus.head<2>()).cwiseAbs().maxCoeff(), kJump, "m"});
      out.feasibility.min_vertical_force.push_back(
          {"min_vertical_force", fmt::format("run {} stance {} (t = {:.6g} s)", r, i + 1, ph[p].t0),
           -c.mass * min_vertical_force_per_mass(seg.z, T, g), 1e-9 * c.mass, "N (negated: ≤ bound means ≥ −bound)"});
    }
  }
  // Rest at both ends (5.48)/(5.49).
  for (const auto& [s, where] : {std::pair{plan.evaluate(0.0), std::string("start")},
                                 std::pair{plan.evaluate(plan.duration()), std::string("end")}}) {
    out.conditions.push_back({"rest x = v", where, norm_inf(s.com - s.vrp), kJump, "m"});
    out.conditions.push_back({"rest ξ = v", where, norm_inf(s.dcm - s.vrp), kJump, "m"});
    out.conditions.push_back({"rest ẋ = 0", where, norm_inf(s.com_velocity), kJump, "m/s"});
    out.conditions.push_back({"rest ẍ = 0", where, norm_inf(s.com_acceleration), kJump, "m/s²"});
  }

  // Feasibility: friction needed and the eCMP in the support polygon.
  Feasibility& f = out.feasibility;
  f.min_ecmp_margin = std::numeric_limits<double>::infinity();
  const double weight = c.mass * g;
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (ph[i].kind == PhaseKind::flight) continue;
    // The support polygon is fixed within a phase: build it once, not per sample.
    const std::vector<Eigen::Vector2d> polygon =
        support_polygon(ph[i].support, c.foot_length, c.foot_width);
    for (int k = 0; k <= 200; ++k) {
      const PlanSample s = plan.evaluate_in_phase(i, ph[i].duration() * k / 200.0);
      if (s.leg_force.z() >= 0.05 * weight) {
        const double ratio = s.leg_force.head<2>().norm() / s.leg_force.z();
        if (ratio > f.max_friction_ratio) {
          f.max_friction_ratio = ratio;
          f.max_friction_where = fmt::format("phase {} ({}), t = {:.6g} s", i, to_string(ph[i].kind), s.t);
        }
      }
      if (ph[i].gait == Gait::walk && k % 4 == 0) {
        const double m = signed_distance_to_polygon(s.ecmp.head<2>(), polygon);
        if (m < f.min_ecmp_margin) {
          f.min_ecmp_margin = m;
          f.min_ecmp_where = fmt::format("phase {} ({}), t = {:.6g} s", i, to_string(ph[i].kind), s.t);
        }
      }
    }
  }
  // The computed stand–walk waypoints of 5.2.5: the VRP between the two transfer phases at the start (waypoint 1
  // of walk 0) and at the end (waypoint N − 2 of the last walk, whose N − 1 phases are the last ones), each inside
  // the standing double-support polygon.
  std::size_t last_walk_phases = 0;
  while (last_walk_phases < ph.size() && ph[ph.size() - 1 - last_walk_phases].gait == Gait::walk) ++last_walk_phases;
  const std::array<std::tuple<std::size_t, std::size_t, std::size_t>, 2> computed{
      {{0, 1, 1}, {runs.size(), last_walk_phases - 1, ph.size() - 1}}};  // walk, waypoint row, phase starting there
  for (const auto& [walk, row, p] : computed) {
    const Eigen::Vector2d xy = plan.evaluate_in_phase(p, 0.0).vrp.head<2>();
    f.computed_waypoints.push_back(
        {"computed waypoint margin", fmt::format("walk {} waypoint {} at ({:.4f}, {:.4f}) m", walk, row, xy.x(), xy.y()),
         signed_distance_to_polygon(xy, support_polygon(ph[p].support, c.foot_length, c.foot_width)), 0.0,
         "m (positive = inside the double-support polygon)"});
  }
  return out;
}

}  // namespace walkrun
