#pragma once
/// \file How the dynamics are integrated between control changes (problem key "planner.integration";
/// the result file's "integration.method"). Lives in the dynamics layer so that integrators.hpp needs
/// nothing from the planner; lgsst/planner/options.hpp includes it.

namespace lgsst {

/// Integration of the dynamics between control changes: numerical (RK4, Euler), or the closed-form
/// solution of a model that has one (the double integrator; see integration_method_for()).
enum class IntegrationMethod { Rk4, Euler, Exact };

/// "rk4", "euler" or "exact", the spelling of the problem and result files.
inline const char* to_string(IntegrationMethod m) {
  return m == IntegrationMethod::Rk4 ? "rk4" : m == IntegrationMethod::Euler ? "euler" : "exact";
}

}  // namespace lgsst
