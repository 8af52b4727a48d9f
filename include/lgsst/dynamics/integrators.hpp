#pragma once
/// \file Fixed-step integration of a Dynamics model under a constant control (the paper's propagation
/// between control changes): classical Runge-Kutta 4 or explicit Euler, then normalize(); a model with a
/// closed-form solution (`exact_step`, the double integrator) is always integrated exactly.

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
    throw InvalidArgument("integration step must be finite and > 0, got " + format_number(h));
}

[[noreturn]] inline void no_exact_solution() {
  throw InvalidArgument(
      "integration \"exact\" needs a model with a closed-form solution (double-integrator); use rk4 or euler",
      "planner");
}
}  // namespace detail

/// Satisfied by a model whose dynamics have a closed-form solution: `d.exact_step(x, u, h)` is the
/// state after h seconds of the constant control u from x (dynamics::DoubleIntegrator).
template <class D>
concept HasExactStep = Dynamics<D> &&
    requires(const D& d, const typename D::State& x, const typename D::Control& u, double h) {
  { d.exact_step(x, u, h) } -> std::convertible_to<typename D::State>;
};

/// The method a model is really integrated with when `requested` is asked for: IntegrationMethod::Exact
/// for a model with an exact solution, whatever is requested (RK4 and Euler would only approximate
/// it; the result file names "exact"), else `requested`. Throws InvalidArgument (field "planner") when
/// Exact is requested for a model without a closed-form solution.
template <Dynamics D>
IntegrationMethod integration_method_for(const D& /*d*/, IntegrationMethod requested) {
  if constexpr (HasExactStep<D>) {
    return IntegrationMethod::Exact;
  } else {
    if (requested == IntegrationMethod::Exact) detail::no_exact_solution();
    return requested;
  }
}

/// One step of length h from x under control u (RK4 or Euler; exactly for a model with exact_step,
/// whatever `method` says), normalized; throws InvalidArgument unless h is finite and > 0, or for
/// IntegrationMethod::Exact on a model without a closed-form solution.
template <Dynamics D>
typename D::State integrate_step(const D& d, IntegrationMethod method, const typename D::State& x,
                                 const typename D::Control& u, double h) {
  using State = typename D::State;
  detail::check_step(h);
  State next;
  if constexpr (HasExactStep<D>) {
    (void)method;
    next = d.exact_step(x, u, h);
  } else if (method == IntegrationMethod::Exact) {
    detail::no_exact_solution();
  } else if (method == IntegrationMethod::Euler) {
    const State k1 = d.derivative(x, u);
    next = x + h * k1;
  } else if constexpr (HasRk4Stepper<D>) {
    // The model's own RK4 (the same method, less redundant work), as EdgeIntegrator runs it: one
    // RK4 path per model.
    next = typename D::Rk4Stepper(d, x, u, h).next();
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

namespace detail {
/// A model's own RK4 stepper along an edge (D::Rk4Stepper), else a placeholder.
struct NoStepper {};
template <class D>
struct Rk4StepperOf {
  using type = NoStepper;
};
template <HasRk4Stepper D>
struct Rk4StepperOf<D> {
  using type = typename D::Rk4Stepper;
};
}  // namespace detail

/// One edge of a tree: a constant control integrated step after step from x0; next() returns the
/// state after one more step. The planner, simulate() and the pictures integrate every edge through
/// this class, so the tree, the reported trajectory and its samples are the same numbers. It uses a
/// model's own `Rk4Stepper` when it has one (the same method with the work that is constant along
/// the edge done once), else integrate_step(). Throws InvalidArgument unless h is finite and > 0.
template <Dynamics D>
class EdgeIntegrator {
 public:
  using State = typename D::State;
  using Control = typename D::Control;

  EdgeIntegrator(const D& d, IntegrationMethod method, const State& x0, const Control& u, double h)
      : d_(d), method_(method), u_(u), h_(h), x_(x0), fast_(make_fast(d, method, x0, u, h)) {}

  /// The state after one more step.
  State next() {
    if constexpr (kHasStepper) {
      if (method_ == IntegrationMethod::Rk4) return fast_.next();
    }
    x_ = integrate_step(d_, method_, x_, u_, h_);
    return x_;
  }

 private:
  using Fast = typename detail::Rk4StepperOf<D>::type;
  static constexpr bool kHasStepper = !std::same_as<Fast, detail::NoStepper>;

  static Fast make_fast(const D& d, IntegrationMethod method, const State& x0, const Control& u, double h) {
    detail::check_step(h);
    (void)integration_method_for(d, method);  // Exact without a closed-form solution throws here
    if constexpr (kHasStepper) {
      (void)method;
      return Fast(d, x0, u, h);
    } else {
      (void)d, (void)method, (void)x0, (void)u, (void)h;
      return Fast{};
    }
  }

  const D& d_;
  IntegrationMethod method_;
  Control u_;
  double h_;
  State x_;
  Fast fast_;
};

/// `steps` steps of length h from x0 under u (through EdgeIntegrator); out[i] receives the state after i + 1
/// steps (caller storage of at least `steps` states, no allocation). Throws InvalidArgument for h <= 0, steps
/// < 0 or a null out with steps > 0.
template <Dynamics D>
void integrate(const D& d, IntegrationMethod method, const typename D::State& x0,
               const typename D::Control& u, double h, int steps, typename D::State* out) {
  detail::check_step(h);
  if (steps < 0) throw InvalidArgument("integrate: steps must be >= 0, got " + std::to_string(steps));
  if (steps > 0 && out == nullptr)
    throw InvalidArgument("integrate: null output for " + std::to_string(steps) + " steps");
  EdgeIntegrator<D> edge(d, method, x0, u, h);
  for (int i = 0; i < steps; ++i) out[i] = edge.next();
}

/// As integrate() with one step per element of out.
template <Dynamics D>
void integrate(const D& d, IntegrationMethod method, const typename D::State& x0,
               const typename D::Control& u, double h, std::span<typename D::State> out) {
  detail::check_step(h);
  EdgeIntegrator<D> edge(d, method, x0, u, h);
  for (auto& s : out) s = edge.next();
}

namespace dynamics {
using lgsst::EdgeIntegrator;
using lgsst::integrate;
using lgsst::integrate_step;
}  // namespace dynamics

}  // namespace lgsst
