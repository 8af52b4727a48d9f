#pragma once
/// \file Planar double integrator (the model of most STL planning work): state (x, y, vx, vy), controls
/// (ax, ay): x' = vx, y' = vy, vx' = ax, vy' = ay, each velocity component kept inside the `velocity`
/// bounds by saturation (FORMATS.md section 3).
///
/// The dynamics are linear between the saturation events, so a step is integrated exactly
/// (`exact_step`, IntegrationMethod::Exact): within a step each axis follows v' = a until v reaches the
/// bound that a pushes it towards and then stays there; a v at a bound pushed inwards leaves it at once.
/// The arithmetic is the independent checker's `saturated_axis_step` (/work/shared/tools/validate.py),
/// operation for operation, so both give the same numbers.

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

namespace detail {

/// One axis of one exact step: position p and velocity v after h seconds of acceleration a, v kept in
/// [lo, hi]. Returns the new velocity and adds nothing else: `p` is updated in place.
inline double saturated_axis_step(double& p, double v, double a, double h, double lo, double hi) noexcept {
  if (a == 0.0) {
    p = p + v * h;
    return v;
  }
  const double bound = a > 0.0 ? hi : lo;
  double t = (bound - v) / a;  // time at which v reaches the bound a pushes it towards
  if (t >= h) {
    p = p + v * h + 0.5 * a * h * h;
    return std::clamp(v + a * h, lo, hi);
  }
  t = std::max(t, 0.0);  // already at (or past) the bound: saturated from the start
  p = p + v * t + 0.5 * a * t * t + bound * (h - t);
  return bound;
}

}  // namespace detail

/// Point mass with velocity components vx, vy each in [vmin, vmax] (saturation) and accelerations ax,
/// ay each in [amin, amax].
class DoubleIntegrator {
 public:
  static constexpr int kStateDim = 4;
  static constexpr int kControlDim = 2;
  static constexpr int kAngleCount = 0;  ///< no heading
  /// vx, vy are the state components 2 and 3, driven by the controls ax, ay (velocity pacing along the
  /// lead path's schedule, kinodynamic/pacing.hpp).
  static constexpr int kVelocityState = 2;
  /// Metres per (m/s) of the velocity components in SST's metric (default): a velocity difference of
  /// 1 m/s weighs as 0.25 m of distance, so that the witnesses keep nodes of clearly different velocity
  /// apart without splitting every place into many velocity classes.
  static constexpr double kDefaultVelocityWeight = 0.25;
  using State = Eigen::Matrix<double, kStateDim, 1>;
  using Control = Eigen::Matrix<double, kControlDim, 1>;

  /// Throws InvalidArgument (naming the value) unless both bounds are finite with lo <= hi, velocity is
  /// not [0, 0] and the velocity weight is finite and >= 0.
  explicit DoubleIntegrator(std::array<double, 2> velocity = {-1.0, 1.0},
                            std::array<double, 2> acceleration = {-1.0, 1.0},
                            double velocity_weight = kDefaultVelocityWeight)
      : velocity_(velocity), acceleration_(acceleration), velocity_weight_(velocity_weight) {
    detail::check_interval("double-integrator", "velocity", velocity);
    detail::check_interval("double-integrator", "acceleration", acceleration);
    if (velocity[0] == 0.0 && velocity[1] == 0.0)
      throw InvalidArgument("double-integrator: the robot cannot move: velocity is [0, 0]");
    if (!std::isfinite(velocity_weight) || !(velocity_weight >= 0.0))
      throw InvalidArgument("double-integrator: velocity_weight must be finite and >= 0, got " +
                            format_number(velocity_weight));
  }

  /// "x", "y", "vx", "vy".
  std::span<const std::string_view> state_names() const noexcept { return kStateNames; }
  /// "ax", "ay".
  std::span<const std::string_view> control_names() const noexcept { return kControlNames; }
  /// (amin, amin).
  Control control_lower() const noexcept { return Control(acceleration_[0], acceleration_[0]); }
  /// (amax, amax).
  Control control_upper() const noexcept { return Control(acceleration_[1], acceleration_[1]); }

  /// f(x, u) = (vx, vy, ax, ay) with the velocities clamped to their bounds and a velocity's rate 0
  /// while it is at a bound and pushed outwards (the saturated dynamics; exact_step integrates them).
  State derivative(const State& x, const Control& u) const noexcept {
    State f;
    f << std::clamp(x[2], velocity_[0], velocity_[1]), std::clamp(x[3], velocity_[0], velocity_[1]),
        rate(x[2], u[0]), rate(x[3], u[1]);
    return f;
  }
  /// The exact solution of the saturated dynamics after h seconds of u from x (both axes).
  State exact_step(const State& x, const Control& u, double h) const noexcept {
    State n = x;
    n[2] = detail::saturated_axis_step(n[0], x[2], u[0], h, velocity_[0], velocity_[1]);
    n[3] = detail::saturated_axis_step(n[1], x[3], u[1], h, velocity_[0], velocity_[1]);
    return n;
  }
  /// (x, y).
  Vec2 position(const State& x) const noexcept { return x.head<2>(); }
  /// Clamps vx and vy to the velocity bounds.
  void normalize(State& x) const noexcept {
    x[2] = std::clamp(x[2], velocity_[0], velocity_[1]);
    x[3] = std::clamp(x[3], velocity_[0], velocity_[1]);
  }
  /// No component is an angle.
  bool is_angle(int /*i*/) const noexcept { return false; }
  /// Bounds of the state (infinite for x, y): the SST sampler draws vx and vy in them.
  State state_lower() const noexcept { return State(-kInf, -kInf, velocity_[0], velocity_[0]); }
  /// See state_lower().
  State state_upper() const noexcept { return State(kInf, kInf, velocity_[1], velocity_[1]); }
  /// Weight of component i in SST's metric (metres per unit): 1 for x, y, velocity_weight() for vx, vy.
  double metric_weight(int i) const noexcept { return i < 2 ? 1.0 : velocity_weight_; }
  /// The top planar speed: both components at their largest magnitude, sqrt(2) max(|vmin|, |vmax|)
  /// (an upper bound, as deadline pruning and the propagation's skipped tests need).
  double max_speed() const noexcept {
    const double m = std::max(std::abs(velocity_[0]), std::abs(velocity_[1]));
    return std::hypot(m, m);
  }

  /// Velocity state bounds [vmin, vmax] (each of vx, vy; m/s).
  const std::array<double, 2>& velocity() const noexcept { return velocity_; }
  /// Acceleration control bounds [amin, amax] (each of ax, ay; m/s^2).
  const std::array<double, 2>& acceleration() const noexcept { return acceleration_; }
  /// How far from x's position the point may get before it moves along `bearing`: an estimate, the
  /// braking distance |v|^2 / (2 a) of its velocity v (a the smaller deceleration the acceleration
  /// bounds allow) times sin(phi / 2), phi the angle between v and the bearing: all of it to reverse,
  /// none to go on; 0 at rest, and 0 if it cannot decelerate both ways.
  double turn_room(const State& x, double bearing) const noexcept {
    const double v2 = x[2] * x[2] + x[3] * x[3];
    const double a = std::min(-acceleration_[0], acceleration_[1]);
    if (!(v2 > 0) || !(a > 0)) return 0.0;
    const double turn = wrap_angle(bearing - std::atan2(x[3], x[2]));
    return detail::turn_room_on_circles(v2 / (4.0 * a), turn);  // 2 R sin(phi / 2), R = |v|^2 / (4 a)
  }
  /// Metres per (m/s) of vx, vy in SST's metric.
  double velocity_weight() const noexcept { return velocity_weight_; }

 private:
  double rate(double v, double a) const noexcept {
    if ((a > 0.0 && v >= velocity_[1]) || (a < 0.0 && v <= velocity_[0])) return 0.0;
    return a;
  }

  static constexpr std::array<std::string_view, kStateDim> kStateNames{"x", "y", "vx", "vy"};
  static constexpr std::array<std::string_view, kControlDim> kControlNames{"ax", "ay"};
  std::array<double, 2> velocity_;
  std::array<double, 2> acceleration_;
  double velocity_weight_;
};

}  // namespace lgsst::dynamics
