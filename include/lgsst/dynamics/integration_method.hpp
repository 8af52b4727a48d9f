#pragma once
/// \file How the dynamics are integrated between control changes (problem key "planner.integration";
/// the result file's "integration.method"). Lives in the dynamics layer so that integrators.hpp needs
/// nothing from the planner; lgsst/planner/options.hpp includes it.

namespace lgsst {

/// Numerical integration of the dynamics between control changes.
enum class IntegrationMethod { Rk4, Euler };

/// "rk4" or "euler", the spelling of the problem and result files.
inline const char* to_string(IntegrationMethod m) {
  return m == IntegrationMethod::Rk4 ? "rk4" : "euler";
}

}  // namespace lgsst
