#pragma once
/// \file Plans a loaded problem file the way lgsst-plan does (shared by the program and the Python
/// module, so both build the model, start state and specification, and report errors, identically).

#include <string>
#include <type_traits>
#include <utility>

#include "lgsst/core/error.hpp"
#include "lgsst/io/models.hpp"
#include "lgsst/io/problem.hpp"
#include "lgsst/planner.hpp"

namespace lgsst::io {

/// Builds the problem's robot model, start state and specification, plans with `problem.planner`,
/// and returns `on_result(model, start, result)` (`result` is a `PlanResult<D>&`, `D` the model type).
/// Bad input throws ProblemError at the JSON path it concerns: the robot at /robot, the start at
/// /start, the specification at /spec (the message then carries `spec:L:C`), a planner argument the
/// library rejects at the path its InvalidArgument::field() names (/planner when none).
template <class OnResult>
decltype(auto) plan_problem(const Problem& problem, const PlanHooks& hooks, OnResult&& on_result) {
  return visit_model(problem.robot, [&](const auto& model) -> decltype(auto) {
    using D = std::decay_t<decltype(model)>;
    const auto start = start_state(model, problem);
    const auto formula = parse_spec(model, problem);
    PlanResult<D> result;
    try {
      result = lgsst::plan(model, problem.workspace, start, formula, problem.planner, hooks);
    } catch (const InvalidArgument& e) {
      throw ProblemError("/" + (e.field().empty() ? std::string("planner") : e.field()), e.what());
    }
    return std::forward<OnResult>(on_result)(model, start, result);
  });
}

}  // namespace lgsst::io
