#pragma once
/// \file Second-order car: the Ackermann car with speed and steering angle as states driven by
/// acceleration and steering rate. State (x, y, theta, v, steer), controls (a, steer_rate):
/// x' = v cos theta, y' = v sin theta, theta' = v tan(steer) / L, v' = a, steer' = steer_rate.
///
/// State bounds on v and steer are enforced by saturation: derivative() uses v and steer clamped to
/// their bounds (so intermediate Runge-Kutta stages never see tan near pi/2), and normalize() projects
/// the state back onto the bounds after every step. Inside the bounds the dynamics are smooth.

#include <lgsst/core/geometry.hpp>
#include <lgsst/dynamics/detail/checks.hpp>
#include <lgsst/dynamics/detail/turn_room.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

namespace lgsst::dynamics {

/// Ackermann car with first-order actuators: v in [vmin, vmax], steer in [smin, smax] are states,
/// acceleration in [amin, amax] and steering rate in [rmin, rmax] are the controls.
class SecondOrderCar {
 public:
  static constexpr int kStateDim = 5;
  static constexpr int kControlDim = 2;
  static constexpr int kAngleCount = 1;  ///< theta (steer is bounded, not periodic)
  using State = Eigen::Matrix<double, kStateDim, 1>;
  using Control = Eigen::Matrix<double, kControlDim, 1>;

  /// Throws InvalidArgument (naming the value) unless wheelbase > 0, all bounds are finite with lo <= hi,
  /// and |steering| < pi/2.
  SecondOrderCar(double wheelbase, std::array<double, 2> speed, std::array<double, 2> steering,
                 std::array<double, 2> acceleration, std::array<double, 2> steering_rate)
      : wheelbase_(wheelbase),
        speed_(speed),
        steering_(steering),
        acceleration_(acceleration),
        steering_rate_(steering_rate) {
    detail::check_positive("second-order-car", "wheelbase", wheelbase);
    detail::check_interval("second-order-car", "speed", speed);
    detail::check_steering("second-order-car", "steering", steering);
    detail::check_interval("second-order-car", "acceleration", acceleration);
    detail::check_interval("second-order-car", "steering_rate", steering_rate);
  }

  /// "x", "y", "theta", "v", "steer".
  std::span<const std::string_view> state_names() const noexcept { return kStateNames; }
  /// "a", "steer_rate".
  std::span<const std::string_view> control_names() const noexcept { return kControlNames; }
  /// (amin, rmin).
  Control control_lower() const noexcept { return Control(acceleration_[0], steering_rate_[0]); }
  /// (amax, rmax).
  Control control_upper() const noexcept { return Control(acceleration_[1], steering_rate_[1]); }

  /// f(x, u) with v and steer saturated at their bounds.
  State derivative(const State& x, const Control& u) const noexcept {
    const double v = std::clamp(x[3], speed_[0], speed_[1]);
    const double s = std::clamp(x[4], steering_[0], steering_[1]);
    State f;
    f << v * std::cos(x[2]), v * std::sin(x[2]), v * std::tan(s) / wheelbase_, u[0], u[1];
    return f;
  }
  /// (x, y).
  Vec2 position(const State& x) const noexcept { return x.head<2>(); }
  /// Wraps theta to [-pi, pi) and clamps v and steer to their bounds.
  void normalize(State& x) const noexcept {
    x[2] = wrap_angle(x[2]);
    x[3] = std::clamp(x[3], speed_[0], speed_[1]);
    x[4] = std::clamp(x[4], steering_[0], steering_[1]);
  }
  /// Only theta (index 2) is an angle.
  bool is_angle(int i) const noexcept { return i == 2; }
  /// Bounds of the state (infinite for x, y, theta): the SST sampler draws v and steer in them.
  State state_lower() const noexcept {
    State s;
    s << -kInf, -kInf, -kInf, speed_[0], steering_[0];
    return s;
  }
  /// See state_lower().
  State state_upper() const noexcept {
    State s;
    s << kInf, kInf, kInf, speed_[1], steering_[1];
    return s;
  }
  /// max(|vmin|, |vmax|).
  double max_speed() const noexcept { return std::max(std::abs(speed_[0]), std::abs(speed_[1])); }

  /// Wheelbase L (m).
  double wheelbase() const noexcept { return wheelbase_; }
  /// As Ackermann::turn_room: how far it gets while it turns on the tightest circles the steering
  /// bounds allow, forwards or (vmin < 0) backwards.
  double turn_room(const State& x, double bearing) const noexcept {
    return detail::car_turn_room(x[2], bearing, wheelbase_, speed_, steering_);
  }
  /// The same at the speeds in `allowed` only (those the specification allows: `G(v <= 0.9)` caps the
  /// state v, and then backing at 0.5 m/s is more than half the usable forward speed).
  double turn_room(const State& x, double bearing, const std::array<double, 2>& allowed) const noexcept {
    return detail::car_turn_room(x[2], bearing, wheelbase_, detail::usable_speed(speed_, allowed), steering_);
  }
  /// Speed state bounds [vmin, vmax].
  const std::array<double, 2>& speed() const noexcept { return speed_; }
  /// Steering-angle state bounds [smin, smax] (rad).
  const std::array<double, 2>& steering() const noexcept { return steering_; }
  /// Acceleration control bounds [amin, amax].
  const std::array<double, 2>& acceleration() const noexcept { return acceleration_; }
  /// Steering-rate control bounds [rmin, rmax] (rad/s).
  const std::array<double, 2>& steering_rate() const noexcept { return steering_rate_; }

 private:
  static constexpr std::array<std::string_view, kStateDim> kStateNames{"x", "y", "theta", "v", "steer"};
  static constexpr std::array<std::string_view, kControlDim> kControlNames{"a", "steer_rate"};
  double wheelbase_;
  std::array<double, 2> speed_;
  std::array<double, 2> steering_;
  std::array<double, 2> acceleration_;
  std::array<double, 2> steering_rate_;
};

}  // namespace lgsst::dynamics
