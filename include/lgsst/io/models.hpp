#pragma once
/// \file From a problem file's robot description to a concrete Dynamics model, and the checks that
/// need both (start state, spec signals), reported with the JSON path of the offending value.

#include <string>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/dynamics/dynamics.hpp"
#include "lgsst/io/problem.hpp"
#include "lgsst/stl/stl.hpp"

namespace lgsst::io {

namespace detail {

/// Builds a model, reporting a bad parameter at /robot.
template <class Make>
auto make_model(Make&& make) {
  try {
    return std::forward<Make>(make)();
  } catch (const ProblemError&) {
    throw;
  } catch (const Error& e) {
    throw ProblemError("/robot", e.what());
  }
}

}  // namespace detail

/// Calls `f(model)` with the Dynamics model the problem's robot names. Bad parameters throw
/// ProblemError at /robot; whatever `f` throws passes through unchanged (only building the model is
/// inside the try, so an error of the caller's own work is never blamed on /robot).
template <class F>
decltype(auto) visit_model(const RobotSpec& robot, F&& f) {
  if (robot.model == "ackermann")
    return std::forward<F>(f)(detail::make_model(
        [&] { return dynamics::Ackermann(robot.wheelbase, robot.speed, robot.steering); }));
  if (robot.model == "unicycle")
    return std::forward<F>(f)(
        detail::make_model([&] { return dynamics::Unicycle(robot.speed, robot.turn_rate); }));
  if (robot.model == "second-order-car")
    return std::forward<F>(f)(detail::make_model([&] {
      return dynamics::SecondOrderCar(robot.wheelbase, robot.speed, robot.steering, robot.acceleration,
                                      robot.steering_rate);
    }));
  if (robot.model == "double-integrator")
    return std::forward<F>(f)(
        detail::make_model([&] { return dynamics::DoubleIntegrator(robot.velocity, robot.acceleration); }));
  throw ProblemError("/robot/model",
                     "unknown model " + detail::quote_text(robot.model) +
                         " (expected ackermann, unicycle, second-order-car or double-integrator)");
}

/// The start state of `D` from the problem's `start` array (the loader checked its length).
template <Dynamics D>
typename D::State start_state(const D& d, const Problem& p) {
  typename D::State x;
  if (p.start.size() != static_cast<std::size_t>(D::kStateDim))
    throw ProblemError("/start", "expected " + std::to_string(D::kStateDim) + " numbers, got " +
                                     std::to_string(p.start.size()));
  for (int i = 0; i < D::kStateDim; ++i) x[i] = p.start[static_cast<std::size_t>(i)];
  d.normalize(x);
  return x;
}

/// Parses the problem's spec against the model's state names; errors are reported at /spec.
template <Dynamics D>
stl::Formula parse_spec(const D& d, const Problem& p) {
  std::vector<std::string> names;
  for (const auto& n : d.state_names()) names.emplace_back(n);
  try {
    return stl::parse(p.spec, names);
  } catch (const SpecError& e) {
    throw ProblemError("/spec", e.what());
  }
}

}  // namespace lgsst::io
