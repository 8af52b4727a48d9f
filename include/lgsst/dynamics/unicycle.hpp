#pragma once
/// \file Unicycle (differential drive): state (x, y, theta), controls (v, omega):
/// x' = v cos theta, y' = v sin theta, theta' = omega.

#include <lgsst/core/geometry.hpp>
#include <lgsst/dynamics/detail/checks.hpp>
#include <lgsst/dynamics/detail/constant_turn_rk4.hpp>
#include <lgsst/dynamics/detail/planar_pose.hpp>
#include <lgsst/dynamics/detail/turn_room.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string_view>

namespace lgsst::dynamics {

/// Unicycle with speed v in [vmin, vmax] and turn rate omega in [wmin, wmax].
class Unicycle : public detail::PlanarPose {
 public:
  /// Throws InvalidArgument (naming the value) unless all bounds are finite with lo <= hi.
  Unicycle(std::array<double, 2> speed, std::array<double, 2> turn_rate)
      : PlanarPose(speed), turn_rate_(turn_rate) {
    detail::check_interval("unicycle", "speed", speed);
    detail::check_interval("unicycle", "turn_rate", turn_rate);
  }

  /// "v", "omega".
  std::span<const std::string_view> control_names() const noexcept { return kControlNames; }
  /// (vmin, wmin).
  Control control_lower() const noexcept { return Control(speed_[0], turn_rate_[0]); }
  /// (vmax, wmax).
  Control control_upper() const noexcept { return Control(speed_[1], turn_rate_[1]); }

  /// f(x, u) = (v cos theta, v sin theta, omega).
  State derivative(const State& x, const Control& u) const noexcept {
    return State(u[0] * std::cos(x[2]), u[0] * std::sin(x[2]), u[1]);
  }
  /// RK4 along one edge for lgsst::EdgeIntegrator: the generic RK4 step after step, without its 8
  /// trigonometric calls per step (see detail/constant_turn_rk4.hpp).
  struct Rk4Stepper : detail::ConstantTurnRk4 {
    Rk4Stepper(const Unicycle&, const State& x0, const Control& u, double h) noexcept
        : ConstantTurnRk4(x0, u[0], u[1], h) {}
  };

  /// Turn-rate bounds [wmin, wmax] (rad/s).
  const std::array<double, 2>& turn_rate() const noexcept { return turn_rate_; }
  /// How far from x's position the unicycle gets while it turns to head along `bearing`: 0 if it can
  /// stop (vmin <= 0) and so turn on the spot, else the turn on circles of radius vmin / |omega| at
  /// the turn-rate bounds (detail/turn_room.hpp).
  double turn_room(const State& x, double bearing) const noexcept {
    if (!(speed_[0] > 0)) return 0.0;
    const double inf = std::numeric_limits<double>::infinity();
    const double left = turn_rate_[1] > 0 ? speed_[0] / turn_rate_[1] : inf;
    const double right = turn_rate_[0] < 0 ? speed_[0] / -turn_rate_[0] : inf;
    return detail::turn_room_two_sides(x[2], bearing, left, right);
  }

 private:
  static constexpr std::array<std::string_view, kControlDim> kControlNames{"v", "omega"};
  std::array<double, 2> turn_rate_;
};

}  // namespace lgsst::dynamics
