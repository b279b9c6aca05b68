#pragma once
/// @file
/// Certificates of a plan (issue 5), computed from the exact left and right limits at each boundary (the phase
/// before at its duration, the phase after at 0), not from samples: continuity, the transition conditions ①–⑧ of
/// Tables 5.1/5.3 in the thesis' own form, flight apexes, force focusing, rest, and feasibility figures.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "walkrun/core/plan.h"

namespace walkrun {

/// One certified value: a figure against its bound (value ≤ bound passes).
struct CertifiedValue {
  std::string name;      ///< e.g. "com_velocity", "③", "apex"
  std::string where;     ///< e.g. "boundary 12 (single_support → stance, t = 2.52 s)"
  double value = 0.0;    ///< the measured figure (SI units; for conditions the ∞-norm over the axes)
  double bound = 0.0;    ///< the bound it is held to
  std::string unit;
  [[nodiscard]] bool passed() const { return value <= bound; }
};

/// Feasibility of the plan (informational unless stated).
struct Feasibility {
  /// Minimum vertical leg force m·min(z̈ + g) per stance (N); held to ≥ −1e-9·m (rounding where it vanishes).
  std::vector<CertifiedValue> min_vertical_force;
  /// Friction coefficient needed: max |F_horizontal|/F_z over contact phases, at 200 samples per phase where
  /// F_z ≥ 5 % of the body weight (below that the ratio of two vanishing forces says nothing).
  double max_friction_ratio = 0.0;
  std::string max_friction_where;
  /// Signed distance of the eCMP to the support polygon (convex hull of the soles in contact) during walking,
  /// minimum over 50 samples per walking phase (m; negative = outside).
  double min_ecmp_margin = 0.0;
  std::string min_ecmp_where;
  /// The computed stand–walk waypoints of 5.2.5 with their margin in the double-support polygon (m).
  std::vector<CertifiedValue> computed_waypoints;
};

/// All certificates of one plan.
struct Certificates {
  std::vector<CertifiedValue> jumps;       ///< per boundary and quantity
  std::vector<CertifiedValue> conditions;  ///< ①–⑧ per gait change, apex per flight, focus per stance, rest at both ends
  Feasibility feasibility;
  [[nodiscard]] bool passed() const;
  [[nodiscard]] double worst_jump(const std::string& quantity) const;  ///< max value of that quantity's jumps
};

/// Certifies a plan from the plan alone: its phases (supports, focus points, apex targets), its segments and the
/// robot constants it carries (mass, g, b, sole size).
[[nodiscard]] Certificates certify(const Plan& plan);

/// Signed distance of the point p to the convex polygon `hull` (counter-clockwise vertices), positive inside (m).
[[nodiscard]] double signed_distance_to_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull);
/// Convex hull (counter-clockwise, Andrew's monotone chain) of the corners of axis-aligned soles centred at
/// `centres` with the given length (x) and width (y).
[[nodiscard]] std::vector<Eigen::Vector2d> support_polygon(std::span<const Eigen::Vector3d> centres, double length,
                                                           double width);
/// @copydoc support_polygon(std::span<const Eigen::Vector3d>, double, double)
[[nodiscard]] inline std::vector<Eigen::Vector2d> support_polygon(const std::vector<Eigen::Vector3d>& centres,
                                                                  double length, double width) {
  return support_polygon(std::span<const Eigen::Vector3d>(centres), length, width);
}

}  // namespace walkrun
