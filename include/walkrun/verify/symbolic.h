#pragma once
/// @file
/// Symbolic cross-checks of the planner's closed forms (issue 5): every closed form the core hard-codes is
/// re-derived with GiNaC from its boundary conditions or ODE alone (never from the library's formula), evaluated
/// at seeded random parameter sets and compared with the library's numeric code.
///
/// | check                          | derived from                                   | compared with                     |
/// |--------------------------------|------------------------------------------------|-----------------------------------|
/// | `dcm_weights`                  | ODE (3.11) + terminal ξ_T                       | α, β, γ of (3.16)                 |
/// | `vrp_sigma_rho`                | polynomial parts of (3.11), (3.17)             | σ (3.14), ρ (3.20)                |
/// | `com_weights`                  | ODE (3.17) driven by the derived ξ + x(0)       | α, β, γ, δ of (3.21)              |
/// | `vertical_stance_flight`       | (4.9), min-norm (4.12), null space, apex (4.11) | p_z,0, r_z, p̃ (4.15), p_z          |
/// | `vertical_stance_walk_to_run`  | Table 5.2 stance 1, (4.11)                      | p_z,0, r_z, p̃ (5.13), p_z          |
/// | `vertical_stance_run_to_walk`  | Table 5.2 stance N: (3.1), (3.6) at takeoff     | B_z,N and p_z,N (5.14)            |
/// | `horizontal_stance_rows`       | (4.17), Table 5.4                               | r_χ (4.20), W, boundary rows      |
/// | `horizontal_stance_focus`      | (4.17) + minimum variance + mean = foot (4.21)  | a_p, a_v, e⊕ of (4.24)            |
/// | `horizontal_stance_focus_transition` | the same with a free end acceleration       | a_p, a_v, e⊕, a_atd/a_ato (5.24)  |
/// | `swing_horizontal`             | Table 6.1 order 5 boundary conditions           | swing_horizontal_coefficients     |
/// | `swing_vertical`               | Table 6.1 order 6 boundary conditions           | swing_vertical_coefficients       |
///
/// GiNaC is an implementation detail of verify/symbolic.cpp. The numeric side of each check is a
/// SymbolicTargets member, by default the library function, so that a test can substitute a deliberately wrong
/// implementation and see the check fail. The error measures (relative, on each quantity's own scale) are
/// defined at the top of verify/symbolic.cpp. Not thread-safe: GiNaC's evaluation precision is global state
/// (set for the duration of a check and restored).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "walkrun/core/dcm_walking.h"
#include "walkrun/core/foot_trajectory.h"
#include "walkrun/core/running.h"

namespace walkrun {

/// One symbolic cross-check: a closed form re-derived from its boundary conditions with GiNaC, evaluated at
/// seeded random parameter sets and compared with the library's numeric code.
struct SymbolicCheck {
  std::string name;        ///< e.g. "dcm_weights"
  std::string equations;   ///< thesis equations covered, e.g. "(3.16)"
  int samples = 0;         ///< parameter sets evaluated
  double max_relative_error = 0.0;
  double bound = 1e-12;    ///< the bound it is held to
  std::string worst;       ///< the quantity and parameters of the largest error (empty if none)
  int skipped = 0;         ///< parameter sets drawn outside the library's domain (e.g. pulling stances), not counted
  [[nodiscard]] bool passed() const { return samples > 0 && max_relative_error <= bound; }
};

/// The numeric implementations the checks compare with the derivations; the defaults call the library.
/// Replacing one (tests do) must make the corresponding check fail unless the replacement agrees with the
/// derivation.
struct SymbolicTargets {
  /// (3.16) of a linear-interpolation phase (duration T, time constant b) at local time t.
  std::function<DcmWeights(double duration, double b, double t)> dcm_weights = [](double T, double b, double t) {
    return WalkingPhase::linear(T, b).dcm_weights(t);
  };
  /// (3.21), as dcm_weights.
  std::function<ComWeights(double duration, double b, double t)> com_weights = [](double T, double b, double t) {
    return WalkingPhase::linear(T, b).com_weights(t);
  };
  /// σ(t) of (3.14).
  std::function<double(double duration, double b, double t)> sigma = [](double T, double b, double t) {
    return WalkingPhase::linear(T, b).sigma(t);
  };
  /// ρ(t) of (3.20).
  std::function<double(double duration, double b, double t)> rho = [](double T, double b, double t) {
    return WalkingPhase::linear(T, b).rho(t);
  };
  /// (4.9)–(4.15)/(5.13): vertical_stance() (stance index 1).
  std::function<VerticalStance(double z_td, double vz_td, double az_td, double T, double z_apex, double g)>
      vertical_stance = [](double z, double vz, double az, double T, double za, double g) {
        return walkrun::vertical_stance(z, vz, az, T, za, g, 1);
      };
  /// B_z,N of Table 5.2: run_to_walk_rows().
  std::function<Eigen::Matrix<double, 5, 5>(double T, double b)> run_to_walk_rows = [](double T, double b) {
    return walkrun::run_to_walk_rows(T, b);
  };
  /// (5.14): vertical_stance_to_walk() (stance index 1).
  std::function<VerticalStance(double z_td, double vz_td, double T, double vrp_z, double dcm_z, double b, double g)>
      vertical_stance_to_walk = [](double z, double vz, double T, double v, double xi, double b, double g) {
        return walkrun::vertical_stance_to_walk(z, vz, T, v, xi, b, g, 1);
      };
  /// (4.17)–(4.24)/(5.24): horizontal_stance_map().
  std::function<HorizontalStanceMap(const Vector5d& vertical, double T, double T_f, double focus_z, double g,
                                    const StanceMapOptions& options)>
      horizontal_stance_map = [](const Vector5d& p, double T, double Tf, double zf, double g,
                                 const StanceMapOptions& o) { return walkrun::horizontal_stance_map(p, T, Tf, zf, g, o); };
  /// Table 6.1, order 5.
  std::function<Eigen::Matrix<double, 6, 1>(double from, double to, double T)> swing_horizontal =
      [](double from, double to, double T) { return swing_horizontal_coefficients(from, to, T); };
  /// Table 6.1, order 6.
  std::function<Eigen::Matrix<double, 7, 1>(double from, double to, double apex, double T)> swing_vertical =
      [](double from, double to, double apex, double T) { return swing_vertical_coefficients(from, to, apex, T); };
};

/// Names of all checks, in the order symbolic_checks() runs them.
[[nodiscard]] std::vector<std::string> symbolic_check_names();

/// Runs one check.
/// @param name one of symbolic_check_names()
/// @param samples parameter sets (≥ 1; the suite uses ≥ 100)
/// @param seed seed of the std::mt19937 drawing the parameters (each check mixes in its own index, so one check
///        draws the same parameters alone as inside symbolic_checks())
/// @param targets the numeric implementations to compare (default: the library)
/// @throws std::invalid_argument for an unknown name or samples < 1
/// @throws std::logic_error if a derivation itself fails (an internal error, never a mismatch with the library)
[[nodiscard]] SymbolicCheck symbolic_check(std::string_view name, int samples = 100, unsigned seed = 1,
                                           const SymbolicTargets& targets = {});

/// Runs every symbolic check.
/// @param samples parameter sets per check (≥ 100 for the suite)
/// @param seed seed of the std::mt19937 drawing the parameters
/// @throws std::invalid_argument if samples < 1
[[nodiscard]] std::vector<SymbolicCheck> symbolic_checks(int samples = 100, unsigned seed = 1);

/// Runs every symbolic check against the given implementations.
[[nodiscard]] std::vector<SymbolicCheck> symbolic_checks(const SymbolicTargets& targets, int samples = 100,
                                                         unsigned seed = 1);

}  // namespace walkrun
