#pragma once
/// \file The STL cost of LG-SST-STL (paper, section "Satisfy the Temporal constraints").

#include <algorithm>
#include <cmath>

namespace lgsst {

/// How node cost is built from the STL robustness.
enum class CostMode {
  Paper,       ///< Alg. 4 line 12: cost(child) = cost(parent) + J(child), J = -min(rho_bar, 0)
  Robustness,  ///< cost(child) = -rho_bar(child): keeps improving the margin after the first satisfying plan
};

inline const char* to_string(CostMode c) {
  return c == CostMode::Paper ? "paper" : "robustness";
}

namespace kinodynamic {

/// The paper's J(x) = -min(rho_bar(x), 0); rho_bar = NaN is the paper's star (nothing known yet): J = 0.
inline double paper_node_cost(double rho_bar) noexcept {
  if (std::isnan(rho_bar)) return 0.0;
  return -std::min(rho_bar, 0.0);
}

/// Cost of a new node whose parent has cost `parent_cost` and whose own star robustness is `rho_bar`.
inline double node_cost(CostMode mode, double parent_cost, double rho_bar) noexcept {
  if (mode == CostMode::Paper) return parent_cost + paper_node_cost(rho_bar);
  // Robustness: lower is better; star (unknown) sits between satisfied and violated.
  if (std::isnan(rho_bar)) return 0.0;
  return -rho_bar;
}

}  // namespace kinodynamic
}  // namespace lgsst
