#pragma once
/// @file
/// The immutable result of planning: evaluable at any time, safe to share between threads. A Plan carries
/// everything its consumers need — the timed phases with their supports, focus points and apex targets, the
/// per-phase dynamics, the foot tracks and the robot constants it was planned with — so writers, certificates,
/// the controller and the reports read only the Plan.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "walkrun/core/foot_trajectory.h"
#include "walkrun/core/scenario.h"
#include "walkrun/core/segment.h"
#include "walkrun/core/support.h"

namespace walkrun {

/// One timed phase of a plan, [t0, t1] in plan time (s).
struct PlanPhase {
  double t0 = 0.0;
  double t1 = 0.0;
  Gait gait = Gait::walk;
  PhaseKind kind = PhaseKind::double_support;
  SupportPositions support;  ///< sole centres in contact (m): 2 in double support, 1 in single support/stance
  SupportFeet support_feet;  ///< which foot each `support` entry is
  SupportYaws support_yaw;   ///< the yaw of each `support` sole (rad about +z)
  std::size_t sequence = 0;              ///< index of the scenario sequence the phase belongs to
  std::optional<Eigen::Vector3d> focus;  ///< stance: the leg-force focus point (m), (4.21)/(4.24)
  std::optional<double> apex_target;     ///< flight: the desired apex height z_apex,des (m), (4.10)
  [[nodiscard]] double duration() const { return t1 - t0; }
};

/// The state of a plan at one time (world frame; SI units).
struct PlanSample {
  double t = 0.0;                                         ///< plan time (s)
  Gait gait = Gait::stand;
  PhaseKind phase = PhaseKind::stand;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< CoM position x (m)
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero(); ///< ẋ (m/s)
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();  ///< ẍ (m/s²)
  Eigen::Vector3d dcm = Eigen::Vector3d::Zero();          ///< ξ = x + b ẋ (m), (3.1)
  Eigen::Vector3d dcm_velocity = Eigen::Vector3d::Zero(); ///< ξ̇ (m/s)
  Eigen::Vector3d vrp = Eigen::Vector3d::Zero();          ///< v (m), (3.5)/(3.6)
  Eigen::Vector3d ecmp = Eigen::Vector3d::Zero();         ///< r_ecmp = v − [0 0 Δz_vrp]ᵀ (m), (3.5)
  Eigen::Vector3d leg_force = Eigen::Vector3d::Zero();    ///< F_leg = m/b² (x − r_ecmp) (N), (3.4)
  FootState left_foot;
  FootState right_foot;
};

/// A plan sampled at many times: row k of every matrix is the state at times(k), as PlanSample holds it.
struct PlanSamples {
  using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  // row k contiguous, as NumPy (n, 3)
  Eigen::VectorXd times;                          ///< t (s), n
  Rows3 com, com_velocity, com_acceleration;      ///< x, ẋ, ẍ (m, m/s, m/s²), n×3
  Rows3 dcm, dcm_velocity;                        ///< ξ, ξ̇ (m, m/s), n×3
  Rows3 vrp, ecmp;                                ///< v, r_ecmp (m), n×3
  Rows3 leg_force;                                ///< F_leg (N), n×3
  Rows3 left_foot, left_foot_velocity, left_foot_acceleration;     ///< left sole centre (m, m/s, m/s²), n×3
  Rows3 right_foot, right_foot_velocity, right_foot_acceleration;  ///< right sole centre, n×3
  Eigen::VectorXd left_foot_yaw, left_foot_yaw_rate, left_foot_yaw_acceleration;     ///< ψ, ψ̇, ψ̈ (rad, /s, /s²), n
  Eigen::VectorXd right_foot_yaw, right_foot_yaw_rate, right_foot_yaw_acceleration;  ///< right sole, n
  Eigen::Array<bool, Eigen::Dynamic, 1> left_contact, right_contact;  ///< foot in contact (not swinging), n
  std::vector<Gait> gait;                         ///< n; `stand` before 0 and after the end
  std::vector<PhaseKind> phase;                   ///< n; `stand` before 0 and after the end
  /// Index into Plan::phases() of the phase each time falls in (0 before the start, the last after the end), n.
  Eigen::VectorXi phase_index;
  [[nodiscard]] Eigen::Index size() const { return times.size(); }
  /// Row k as a PlanSample (equal to Plan::evaluate(times(k)) bit for bit).
  /// @throws std::out_of_range if k is not in [0, size())
  [[nodiscard]] PlanSample row(Eigen::Index k) const;
};

/// A planned trajectory. Immutable; every method is const and thread-safe.
class Plan {
 public:
  /// @param constants physical constants the plan was made with (mass, g, Δz_vrp, b, sole size)
  /// @param phases the timed phases, contiguous from t = 0
  /// @param segments one per phase, with finite coefficients
  /// @param left_foot, right_foot foot tracks
  /// Phases without support yaws get yaw 0 for each sole.
  /// @throws std::invalid_argument if phases and segments differ in number, a phase has not one foot and one
  ///         finite yaw per sole, the phases are not contiguous with
  ///         positive durations, a segment has a non-finite coefficient or a constant is not positive and finite
  Plan(PlanConstants constants, std::vector<PlanPhase> phases, std::vector<Segment> segments, FootTrack left_foot,
       FootTrack right_foot);

  /// The state at plan time t (s); before 0 and after duration() the robot stands in the
  /// start/end state (gait and phase `stand`). At a phase boundary the later phase is used.
  /// @throws std::invalid_argument if t is NaN
  [[nodiscard]] PlanSample evaluate(double t) const;
  /// The state in phase `index` at local time t_local ∈ [0, T] — evaluate both sides of a
  /// boundary exactly (left limit: phase i at its duration; right limit: phase i+1 at 0).
  /// @throws std::out_of_range if index is out of range; std::invalid_argument if t_local is not finite
  [[nodiscard]] PlanSample evaluate_in_phase(std::size_t index, double t_local) const;
  /// The states at many times at once, equal to evaluate() at each (the same arithmetic, bit for bit). Times in
  /// increasing order are located by a forward scan, others by bisection.
  /// @throws std::invalid_argument if a time is NaN (naming its index)
  [[nodiscard]] PlanSamples sample(std::span<const double> times) const;
  /// As sample(times), into `out`, whose storage is reused when it already has times.size() rows: fresh memory
  /// costs a page fault per 4 KiB on first touch (≈ 0.9 µs per sample of 370 bytes on the project's VM, ten times the
  /// evaluation itself; docs/performance.md), so a caller that samples repeatedly keeps one PlanSamples.
  /// @throws std::invalid_argument if a time is NaN (naming its index); `out` is then unchanged
  void sample(std::span<const double> times, PlanSamples& out) const;

  [[nodiscard]] double duration() const { return phases_.back().t1; }
  [[nodiscard]] const PlanConstants& constants() const { return constants_; }
  [[nodiscard]] const std::vector<PlanPhase>& phases() const { return phases_; }
  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }
  [[nodiscard]] const FootTrack& left_foot() const { return left_foot_; }
  [[nodiscard]] const FootTrack& right_foot() const { return right_foot_; }

 private:
  /// The phase index and local time of plan time t (not NaN), with the standing flag outside [0, duration].
  struct Locus {
    std::size_t index;
    double t_local;
    bool standing;
  };
  [[nodiscard]] Locus locate(double t, std::size_t hint) const;

  PlanConstants constants_;
  std::vector<PlanPhase> phases_;
  std::vector<Segment> segments_;
  FootTrack left_foot_, right_foot_;
};

/// One touchdown of the plan: a swing's landing.
struct Touchdown {
  Foot foot = Foot::left;
  std::size_t swing = 0;   ///< index into that foot's FootTrack::swings()
  double t = 0.0;          ///< touchdown time (s): the swing's t0 + duration
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the foothold, the swing's `to` (m)
  double yaw = 0.0;        ///< the foothold's yaw (rad)
};

/// The plan's touchdowns in time order (both feet): entry K − 1 is footstep K (FloorError, StepAdjuster). For a scenario with
/// explicit footsteps these are its footsteps in the order listed (every footstep is one swing).
[[nodiscard]] std::vector<Touchdown> plan_touchdowns(const Plan& plan);

}  // namespace walkrun
