#pragma once
/// \file Fixed-step integration of a Dynamics model under a constant control (the paper's propagation
/// between control changes): classical Runge-Kutta 4 or explicit Euler, then normalize().

#include <lgsst/core/error.hpp>
#include <lgsst/dynamics/concepts.hpp>
#include <lgsst/dynamics/integration_method.hpp>

#include <cmath>
#include <concepts>
#include <span>
#include <string>

namespace lgsst {

namespace detail {
inline void check_step(double h) {
  if (!std::isfinite(h) || !(h > 0.0))
    throw InvalidArgument("integration step must be finite and > 0, got " + std::to_string(h));
}
}  // namespace detail

/// One step of length h from x under control u (RK4 or Euler), normalized; throws InvalidArgument
/// unless h is finite and > 0.
template <Dynamics D>
typename D::State integrate_step(const D& d, IntegrationMethod method, const typename D::State& x,
                                 const typename D::Control& u, double h) {
  using State = typename D::State;
  detail::check_step(h);
  State next;
  if (method == IntegrationMethod::Euler) {
    const State k1 = d.derivative(x, u);
    next = x + h * k1;
  } else if constexpr (requires {
                         { d.rk4_step(x, u, h) } -> std::convertible_to<State>;
                       }) {
    next = d.rk4_step(x, u, h);  // a model's own RK4 (same method, less redundant work)
  } else {
    const State k1 = d.derivative(x, u);
    const State k2 = d.derivative(State(x + (0.5 * h) * k1), u);
    const State k3 = d.derivative(State(x + (0.5 * h) * k2), u);
    const State k4 = d.derivative(State(x + h * k3), u);
    next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  d.normalize(next);
  return next;
}

/// `steps` steps of length h from x0 under u; out[i] receives the state after i + 1 steps (caller
/// storage of at least `steps` states, no allocation). Throws InvalidArgument for h <= 0, steps < 0
/// or a null out with steps > 0.
template <Dynamics D>
void integrate(const D& d, IntegrationMethod method, const typename D::State& x0,
               const typename D::Control& u, double h, int steps, typename D::State* out) {
  detail::check_step(h);
  if (steps < 0) throw InvalidArgument("integrate: steps must be >= 0, got " + std::to_string(steps));
  if (steps > 0 && out == nullptr)
    throw InvalidArgument("integrate: null output for " + std::to_string(steps) + " steps");
  typename D::State x = x0;
  for (int i = 0; i < steps; ++i) {
    x = integrate_step(d, method, x, u, h);
    out[i] = x;
  }
}

/// As integrate() with one step per element of out.
template <Dynamics D>
void integrate(const D& d, IntegrationMethod method, const typename D::State& x0,
               const typename D::Control& u, double h, std::span<typename D::State> out) {
  detail::check_step(h);
  typename D::State x = x0;
  for (auto& s : out) {
    x = integrate_step(d, method, x, u, h);
    s = x;
  }
}

namespace dynamics {
using lgsst::integrate;
using lgsst::integrate_step;
}  // namespace dynamics

}  // namespace lgsst
