#pragma once
/// @file
/// Foot trajectories (thesis 6.1): swing polynomials of Table 6.1 (5th order horizontally,
/// 6th order vertically through the swing apex) and fixed stance feet (6.4).

#include <Eigen/Core>
#include <vector>

namespace walkrun {

/// Foot position, velocity and acceleration (world frame; m, m/s, m/s²) and sole yaw (rad, rad/s, rad/s²).
struct FootState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;               ///< ψ about +z (rad)
  double yaw_rate = 0.0;          ///< ψ̇ (rad/s)
  double yaw_acceleration = 0.0;  ///< ψ̈ (rad/s²)
  bool in_contact = true;  ///< false while swinging
};

/// One swing from x_f,0 to x_f,T in T_sw with zero velocity and acceleration at both ends
/// and the height z_f,apex at T_sw/2 (Table 6.1); the yaw from ψ_0 to ψ_T like a horizontal coordinate.
struct SwingSpec {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< x_f,0 (m)
  Eigen::Vector3d to = Eigen::Vector3d::Zero();    ///< x_f,T (m)
  double apex_z = 0.0;                             ///< z_f,apex (m)
  double duration = 0.0;                           ///< T_sw > 0 (s)
  double from_yaw = 0.0;                           ///< ψ_0 (rad)
  double to_yaw = 0.0;                             ///< ψ_T (rad)
};

/// The Table 6.1 polynomials of one swing, coefficients lowest order first.
struct SwingPolynomials {
  Eigen::Matrix<double, 6, 1> x, y;  ///< horizontal quintics
  Eigen::Matrix<double, 7, 1> z;     ///< vertical sextic
  Eigen::Matrix<double, 6, 1> yaw;   ///< the yaw's quintic (the horizontal one of Table 6.1 from ψ_0 to ψ_T)
};

/// Builds the polynomials of a swing.
/// @throws std::invalid_argument if duration is not positive
[[nodiscard]] SwingPolynomials swing_polynomials(const SwingSpec& swing);
/// Swing state at local time t ∈ [0, T_sw] from precomputed polynomials (6.3).
[[nodiscard]] FootState swing_state(const SwingPolynomials& swing, double t);
/// Swing state at local time t ∈ [0, T_sw] from the closed forms of Table 6.1.
/// @throws std::invalid_argument if duration is not positive
[[nodiscard]] FootState swing_state(const SwingSpec& swing, double t);

/// Coefficients p (lowest order first) of the horizontal quintic of Table 6.1 for one axis.
[[nodiscard]] Eigen::Matrix<double, 6, 1> swing_horizontal_coefficients(double from, double to, double duration);
/// Coefficients p (lowest order first) of the vertical sextic of Table 6.1.
[[nodiscard]] Eigen::Matrix<double, 7, 1> swing_vertical_coefficients(double from, double to, double apex,
                                                                      double duration);

/// A foot's whole reference trajectory (6.5): stances (fixed foot, (6.4)) and swings, in time order,
/// contiguous from the plan start to its end.
class FootTrack {
 public:
  /// Starts the track standing at `position` (m) with yaw `yaw` (rad) from time 0.
  explicit FootTrack(const Eigen::Vector3d& position, double yaw = 0.0);
  /// Appends a swing from the current foothold and yaw to `to` (m) and `to_yaw` (rad), starting at t0 ≥ the
  /// previous segment's end (s). The foot stands still from the previous end to t0.
  /// @throws std::invalid_argument if a value is not finite, duration ≤ 0 or the swing starts before the previous ends
  void add_swing(double t0, const Eigen::Vector3d& to, double apex_z, double duration, double to_yaw = 0.0);
  /// The foot state at plan time t (clamped: standing before the first and after the last swing).
  [[nodiscard]] FootState state(double t) const;
  /// Reserves room for this many swings (an optimisation only).
  void reserve(std::size_t swings) { swings_.reserve(swings); }
  /// The foothold at the start of the track (m).
  [[nodiscard]] const Eigen::Vector3d& start_position() const { return start_; }
  /// The foothold at the end of the track (m).
  [[nodiscard]] const Eigen::Vector3d& final_position() const { return position_; }
  /// The yaw at the start and at the end of the track (rad).
  [[nodiscard]] double start_yaw() const { return start_yaw_; }
  [[nodiscard]] double final_yaw() const { return yaw_; }

  struct Swing {
    double t0;               ///< lift-off time (s)
    SwingSpec spec;
    SwingPolynomials polynomials;  ///< built once, so evaluation does no std::pow
  };
  [[nodiscard]] const std::vector<Swing>& swings() const { return swings_; }

 private:
  Eigen::Vector3d start_;
  Eigen::Vector3d position_;
  double start_yaw_ = 0.0, yaw_ = 0.0;
  std::vector<Swing> swings_;
};

/// A smooth hand-over of one foot's reference when its swing's target moves mid-swing (the closed loop's footstep
/// moves, StepAdjuster): the new track's state plus an offset that starts at the difference of the old reference and
/// the new track and decays to zero over T, as the cubic Hermite blend
///   o(t) = h₀₀(s) Δp + h₁₀(s) T Δv,  s = (t − t_m)/T ∈ [0, 1],  h₀₀ = 2s³ − 3s² + 1,  h₁₀ = s³ − 2s² + s,
/// with Δp, Δv the position and velocity differences at t_m: the reference stays continuous in position and velocity
/// (o(t_m) = Δp, ȯ(t_m) = Δv; o = ȯ = 0 from t_m + T on), where switching tracks would jump it by the move times the
/// swing's progress. Without it the swing foot's PD (kp = 4900/s²) answers a 3 cm jump with 150 m/s², whose reaction
/// on the body moves the measured DCM and with it the next adjustment: a chatter of ±3 cm every few ms (thesis.yaml,
/// pushed in running, 2026-12-18). The yaw is not blended (a move keeps it).
class FootBlend {
 public:
  /// Starts a blend at t_m (s) from `from`, the reference the foot had at t_m (with any blend in progress applied),
  /// to `to`, the new track's state at t_m, over `duration` T (s). Restarting replaces the blend in progress.
  /// @throws std::invalid_argument if t_m is not finite or T is not positive and finite
  void start(double t_move, const FootState& from, const FootState& to, double duration);
  /// The reference at t (s): `track`, the new track's state at t, plus the offset o(t) in position, ȯ(t) in
  /// velocity and ö(t) in acceleration; `track` unchanged before t_m, after t_m + T and when no blend was started.
  [[nodiscard]] FootState apply(double t, FootState track) const;
  /// Whether a blend is in progress at t.
  [[nodiscard]] bool active(double t) const { return started_ && t >= t0_ && t < t0_ + duration_; }

 private:
  bool started_ = false;
  double t0_ = 0.0, duration_ = 0.0;
  Eigen::Vector3d dp_ = Eigen::Vector3d::Zero(), dv_ = Eigen::Vector3d::Zero();
};

}  // namespace walkrun
