#pragma once
/// @file
/// SUNDIALS CVODE cross-check of the closed-form plan (issue 5): the plan's dynamics integrated numerically and
/// compared with its closed forms.
///
/// Per phase, restarting from the plan's state at each phase start (the right-hand sides are only piecewise
/// smooth, and the forward DCM is unstable):
/// - walking phases: ẋ = (ξ − x)/b (3.2), ξ̇ = (ξ − v(t))/b (3.7), driven by the planned VRP v(t), integrated
///   forward over the phase — the DCM error grows by at most e^{T_φ/b} within a phase (≈ 8 for T_SS = 0.6 s,
///   b = 0.29 s), which the restarts keep from compounding;
/// - stances and flights: ẍ = F_leg(t)/m + g (4.1), driven by the planned leg force; ξ = x + bẋ (3.1).
/// Over the whole plan without restarts from the plan: ẍ = F_leg(t)/m + g from the start state (CVODE restarted at
/// each phase boundary from its own state, where the force has a kink), neutrally stable, so errors
/// grow only linearly.

#include <cstddef>
#include <vector>

#include "walkrun/core/plan.h"

namespace walkrun {

/// Options of ode_check(). CVODE: Adams–Moulton (variable order ≤ 12), Newton iteration with the dense linear solver.
struct OdeCheckOptions {
  double rtol = 1e-12;         ///< relative tolerance
  double atol = 1e-14;         ///< absolute tolerance (m, m/s): positions are O(1) m, so rtol dominates
  int samples_per_phase = 20;  ///< comparison points per phase (equally spaced, the phase end included)
  bool whole_plan = true;      ///< also integrate the whole plan without restarts
};

/// The deviation of the integration from the closed form in one phase (max over its samples, m).
struct OdePhaseDeviation {
  std::size_t phase = 0;
  Gait gait = Gait::walk;
  PhaseKind kind = PhaseKind::double_support;
  double com = 0.0;  ///< max |x_ode − x_plan|∞ (m)
  double dcm = 0.0;  ///< max |ξ_ode − ξ_plan|∞ (m)
};

/// Result of ode_check().
struct OdeCheckReport {
  std::vector<OdePhaseDeviation> phases;
  double whole_plan_com = -1.0;  ///< max |x_ode − x_plan|∞ over the whole plan without restarts (m); −1 if not run
  long steps = 0;                ///< CVODE steps taken in all integrations
  long rhs_evaluations = 0;
  /// Max of `com` (or `dcm`) over the phases of one kind.
  [[nodiscard]] double max_com(PhaseKind kind) const;
  [[nodiscard]] double max_dcm(PhaseKind kind) const;
};

/// Integrates the plan's dynamics with CVODE and compares with the closed forms.
/// @throws std::invalid_argument if a tolerance is not positive or samples_per_phase < 1
/// @throws std::runtime_error if CVODE fails (names the phase and the CVODE flag)
[[nodiscard]] OdeCheckReport ode_check(const Plan& plan, const OdeCheckOptions& options = {});

}  // namespace walkrun
