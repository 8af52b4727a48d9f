#pragma once
/// \file The paper's car (case studies): kinematic Ackermann steering, state (x, y, theta), controls
/// (v, steer): x' = v cos theta, y' = v sin theta, theta' = v tan(steer) / L.

#include <lgsst/core/geometry.hpp>
#include <lgsst/dynamics/detail/checks.hpp>
#include <lgsst/dynamics/detail/constant_turn_rk4.hpp>
#include <lgsst/dynamics/detail/planar_pose.hpp>
#include <lgsst/dynamics/detail/turn_room.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

namespace lgsst::dynamics {

/// Kinematic car with wheelbase L, speed v in [vmin, vmax] and steering angle in [smin, smax].
class Ackermann : public detail::PlanarPose {
 public:
  /// Throws InvalidArgument (naming the value) unless wheelbase > 0, all bounds are finite with lo <= hi,
  /// and |steering| < pi/2.
  Ackermann(double wheelbase, std::array<double, 2> speed, std::array<double, 2> steering)
      : PlanarPose(speed), wheelbase_(wheelbase), steering_(steering) {
    detail::check_positive("ackermann", "wheelbase", wheelbase);
    detail::check_interval("ackermann", "speed", speed);
    detail::check_steering("ackermann", "steering", steering);
  }

  /// "v", "steer".
  std::span<const std::string_view> control_names() const noexcept { return kControlNames; }
  /// (vmin, smin).
  Control control_lower() const noexcept { return Control(speed_[0], steering_[0]); }
  /// (vmax, smax).
  Control control_upper() const noexcept { return Control(speed_[1], steering_[1]); }

  /// f(x, u) = (v cos theta, v sin theta, v tan(steer) / L).
  State derivative(const State& x, const Control& u) const noexcept {
    const double v = u[0];
    return State(v * std::cos(x[2]), v * std::sin(x[2]), v * std::tan(u[1]) / wheelbase_);
  }
  /// Classical RK4 along one edge (lgsst::EdgeIntegrator, and integrate_step() for one step): theta'
  /// does not depend on the state, so stages 2 and 3 share a heading and tan(steer) is needed once;
  /// along an edge the headings are rotated instead of recomputed (see detail/constant_turn_rk4.hpp).
  struct Rk4Stepper : detail::ConstantTurnRk4 {
    Rk4Stepper(const Ackermann& car, const State& x0, const Control& u, double h) noexcept
        : ConstantTurnRk4(x0, u[0], u[0] * std::tan(u[1]) / car.wheelbase_, h) {}
  };

  /// Wheelbase L (m).
  double wheelbase() const noexcept { return wheelbase_; }
  /// How far from x's position the car gets while it turns to move along `bearing`, on its tightest
  /// circles, the short way round where it can (detail/turn_room.hpp): driving forwards (left on the
  /// upper steering bound, right on the lower) or, if vmin < 0, backwards (its motion then points
  /// against the heading and turns the other way), whichever keeps nearer of those it drives at half
  /// the other's top speed or more.
  double turn_room(const State& x, double bearing) const noexcept {
    return detail::car_turn_room(x[2], bearing, wheelbase_, speed_, steering_);
  }
  /// The same at the speeds in `allowed` only (those a specification allows, e.g. G(v <= 1)).
  double turn_room(const State& x, double bearing, const std::array<double, 2>& allowed) const noexcept {
    return detail::car_turn_room(x[2], bearing, wheelbase_, detail::usable_speed(speed_, allowed), steering_);
  }
  /// Steering angle bounds [smin, smax] (rad).
  const std::array<double, 2>& steering() const noexcept { return steering_; }

 private:
  static constexpr std::array<std::string_view, kControlDim> kControlNames{"v", "steer"};
  double wheelbase_;
  std::array<double, 2> steering_;
};

}  // namespace lgsst::dynamics
