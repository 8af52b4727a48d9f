#pragma once
/// \file What the planar-pose models share (Ackermann, Unicycle): state (x, y, theta), two controls
/// of which the first is the forward speed, the heading as the one angle, the position as (x, y).

#include <lgsst/core/geometry.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

namespace lgsst::dynamics::detail {

/// Base of the (x, y, theta) models with controls (v, turn): everything of the Dynamics concept but
/// the controls' names and bounds and the derivative, which the model adds.
class PlanarPose {
 public:
  static constexpr int kStateDim = 3;
  static constexpr int kControlDim = 2;
  static constexpr int kAngleCount = 1;    ///< theta
  static constexpr int kSpeedControl = 0;  ///< control v is the forward speed (schedule pacing)
  using State = Eigen::Matrix<double, kStateDim, 1>;
  using Control = Eigen::Matrix<double, kControlDim, 1>;

  /// "x", "y", "theta".
  std::span<const std::string_view> state_names() const noexcept { return kStateNames; }
  /// (x, y).
  Vec2 position(const State& x) const noexcept { return x.head<2>(); }
  /// Wraps theta to [-pi, pi).
  void normalize(State& x) const noexcept { x[2] = wrap_angle(x[2]); }
  /// Only theta (index 2) is an angle.
  bool is_angle(int i) const noexcept { return i == 2; }
  /// max(|vmin|, |vmax|).
  double max_speed() const noexcept { return std::max(std::abs(speed_[0]), std::abs(speed_[1])); }
  /// Speed bounds [vmin, vmax] (m/s).
  const std::array<double, 2>& speed() const noexcept { return speed_; }

 protected:
  explicit PlanarPose(std::array<double, 2> speed) noexcept : speed_(speed) {}

  std::array<double, 2> speed_;

 private:
  static constexpr std::array<std::string_view, kStateDim> kStateNames{"x", "y", "theta"};
};

}  // namespace lgsst::dynamics::detail
