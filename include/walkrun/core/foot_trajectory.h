#pragma once
/// @file
/// Foot trajectories (thesis 6.1): swing polynomials of Table 6.1 (5th order horizontally,
/// 6th order vertically through the swing apex) and fixed stance feet (6.4).

#include <Eigen/Core>
#include <vector>

namespace walkrun {

/// Foot position, velocity and acceleration (world frame; m, m/s, m/s²).
struct FootState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  bool in_contact = true;  ///< false while swinging
};

/// One swing from x_f,0 to x_f,T in T_sw with zero velocity and acceleration at both ends
/// and the height z_f,apex at T_sw/2 (Table 6.1).
struct SwingSpec {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< x_f,0 (m)
  Eigen::Vector3d to = Eigen::Vector3d::Zero();    ///< x_f,T (m)
  double apex_z = 0.0;                             ///< z_f,apex (m)
  double duration = 0.0;                           ///< T_sw > 0 (s)
};

/// The Table 6.1 polynomials of one swing, coefficients lowest order first.
struct SwingPolynomials {
  Eigen::Matrix<double, 6, 1> x, y;  ///< horizontal quintics
  Eigen::Matrix<double, 7, 1> z;     ///< vertical sextic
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
  /// Starts the track standing at `position` from time 0.
  explicit FootTrack(const Eigen::Vector3d& position);
  /// Appends a swing from the current foothold, starting at t0 ≥ the previous segment's end (s).
  /// The foot stands still from the previous end to t0.
  /// @throws std::invalid_argument if a value is not finite, duration ≤ 0 or the swing starts before the previous ends
  void add_swing(double t0, const Eigen::Vector3d& to, double apex_z, double duration);
  /// The foot state at plan time t (clamped: standing before the first and after the last swing).
  [[nodiscard]] FootState state(double t) const;
  /// Reserves room for this many swings (an optimisation only).
  void reserve(std::size_t swings) { swings_.reserve(swings); }
  /// The foothold at the start of the track (m).
  [[nodiscard]] const Eigen::Vector3d& start_position() const { return start_; }
  /// The foothold at the end of the track (m).
  [[nodiscard]] const Eigen::Vector3d& final_position() const { return position_; }

  struct Swing {
    double t0;               ///< lift-off time (s)
    SwingSpec spec;
    SwingPolynomials polynomials;  ///< built once, so evaluation does no std::pow
  };
  [[nodiscard]] const std::vector<Swing>& swings() const { return swings_; }

 private:
  Eigen::Vector3d start_;
  Eigen::Vector3d position_;
  std::vector<Swing> swings_;
};

}  // namespace walkrun
