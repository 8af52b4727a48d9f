#pragma once
/// \file The Dynamics concept: a control-affine-or-not ODE x' = f(x, u) with fixed-size Eigen state and
/// control vectors, named coordinates (the STL signals), control bounds, and the projection of a state
/// to the workspace plane. Satisfied by dynamics::Ackermann, dynamics::Unicycle, dynamics::SecondOrderCar.

#include <lgsst/core/geometry.hpp>

#include <Eigen/Core>
#include <concepts>
#include <span>
#include <string_view>
#include <type_traits>

namespace lgsst {

namespace detail {

/// Satisfied by exactly Eigen::Matrix<double, N, 1> with N > 0 (fixed size, no allocation on the hot path).
template <class V, int N>
concept FixedColumnVector = N >
0 && std::same_as<V, Eigen::Matrix<double, N, 1>>;

/// Satisfied by a class whose `kStateDim` and `kControlDim` are integral constant expressions.
template <class D>
concept HasStaticDims = requires {
  typename std::integral_constant<int, D::kStateDim>;
  typename std::integral_constant<int, D::kControlDim>;
};

/// Satisfied when T converts to Target and, if T is an Eigen expression, has Target's compile-time shape
/// (Eigen's converting constructor accepts any size and would only fail when instantiated).
template <class T, class Target>
concept ConvertsWithShape = std::convertible_to<T, Target> &&(!requires {
  std::remove_cvref_t<T>::RowsAtCompileTime;
} || (std::remove_cvref_t<T>::RowsAtCompileTime == Target::RowsAtCompileTime &&
      std::remove_cvref_t<T>::ColsAtCompileTime == Target::ColsAtCompileTime));

}  // namespace detail

/// A robot model x' = f(x, u). Satisfied by a type D with
/// - `D::State` = Eigen::Matrix<double, D::kStateDim, 1>, `D::Control` = Eigen::Matrix<double,
/// D::kControlDim, 1>;
/// - `state_names()` / `control_names()`: one name per coordinate (the STL signal names, "x", "y", ...);
/// - `control_lower()` / `control_upper()`: the box of admissible controls;
/// - `derivative(x, u)`: f(x, u) (any Eigen expression convertible to State);
/// - `position(x)`: the workspace point used for collision and lead-path distance;
/// - `normalize(x)`: wraps angles (and projects onto state bounds) in place;
/// - `is_angle(i)`: whether coordinate i is a periodic angle (for metrics);
/// - `max_speed()`: the top planar speed (deadline pruning of the task layer).
template <class D>
concept Dynamics = detail::HasStaticDims<D> && requires {
  typename D::State;
  typename D::Control;
} && detail::FixedColumnVector<typename D::State, D::kStateDim> &&
    detail::FixedColumnVector<typename D::Control, D::kControlDim> &&
    requires(const D& d, typename D::State& x, const typename D::State& cx, const typename D::Control& u,
             int i) {
  { d.state_names() } -> std::convertible_to<std::span<const std::string_view>>;
  { d.control_names() } -> std::convertible_to<std::span<const std::string_view>>;
  { d.control_lower() } -> detail::ConvertsWithShape<typename D::Control>;
  { d.control_upper() } -> detail::ConvertsWithShape<typename D::Control>;
  { d.derivative(cx, u) } -> detail::ConvertsWithShape<typename D::State>;
  { d.position(cx) } -> detail::ConvertsWithShape<Vec2>;
  d.normalize(x);
  { d.is_angle(i) } -> std::convertible_to<bool>;
  { d.max_speed() } -> std::convertible_to<double>;
};

// Optional members of a model. A Dynamics type may declare any of these; each is probed by the named
// concept below, and what it buys is:
// - HasSpeedControl (`static constexpr int kSpeedControl`: the control index that sets the forward
//   speed): the lead path's schedule paces that control (kinodynamic/guidance.hpp, speed_bias).
// - HasStateBounds (`state_lower()` / `state_upper()`: finite bounds of non-angle components beyond
//   x, y, e.g. a second-order car's speed and steering): the SST sampler draws those components over
//   their range instead of leaving them 0 (kinodynamic/guidance.hpp).
// - HasRk4Stepper (`Rk4Stepper(d, x0, u, h).next()`: the model's own RK4, step after step along an
//   edge): EdgeIntegrator and integrate_step() use it instead of the generic RK4, doing the work that
//   is constant along the edge once (dynamics/integrators.hpp).
// - HasAngleCount (`static constexpr int kAngleCount`: how many coordinates are angles): the SST
//   metric embeds states in kStateDim + kAngleCount dimensions instead of 2 kStateDim
//   (kinodynamic/state_metric.hpp; smaller points, faster neighbour queries).
// - HasTurnRoom (`turn_room(x, bearing)`: how far from x's position the model gets while it turns
//   to move along `bearing`, in radians): LG-SST-STL keeps room around the start inside its r_prop
//   test when that is more than r_prop, so that a car that starts facing away from its lead path can
//   turn onto it (kinodynamic/guidance.hpp). Without it the test is the paper's. A model may also
//   offer `turn_room(x, bearing, allowed)`, the same at the speeds in allowed = {lo, hi} only (the
//   cars): Guidance then passes SstOptions::allowed_speed, the caps the specification puts on a
//   speed state.

template <class D>
concept HasSpeedControl = requires {
  { D::kSpeedControl } -> std::convertible_to<int>;
};

template <class D>
concept HasStateBounds = requires(const D& d) {
  { d.state_lower() } -> std::convertible_to<typename D::State>;
  { d.state_upper() } -> std::convertible_to<typename D::State>;
};

template <class D>
concept HasRk4Stepper = requires(const D& d, const typename D::State& x, const typename D::Control& u,
                                 double h) {
  { typename D::Rk4Stepper(d, x, u, h).next() } -> std::convertible_to<typename D::State>;
};

template <class D>
concept HasAngleCount = requires {
  { D::kAngleCount } -> std::convertible_to<int>;
};

template <class D>
concept HasTurnRoom = requires(const D& d, const typename D::State& x, double bearing) {
  { d.turn_room(x, bearing) } -> std::convertible_to<double>;
};

namespace dynamics {
using lgsst::Dynamics;
}  // namespace dynamics

}  // namespace lgsst
