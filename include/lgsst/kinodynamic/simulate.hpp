#pragma once
/// \file Re-integration of a control sequence with the planner's integrator (the reported signal).

#include <cstdint>
#include <span>
#include <vector>

#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"

namespace lgsst::kinodynamic {

/// Integrates a control sequence from `start` with the planner's integrator: the state after every
/// step, starting with `start` at t = 0 (the very signal whose robustness is reported).
template <Dynamics D>
void simulate(const D& dynamics, IntegrationMethod method, double step, const typename D::State& start,
              std::span<const typename D::Control> controls, std::span<const int> durations,
              std::vector<double>& times, std::vector<typename D::State>& states) {
  times.clear();
  states.clear();
  times.push_back(0.0);
  states.push_back(start);
  typename D::State x = start;
  std::int64_t k = 0;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    EdgeIntegrator<D> edge(dynamics, method, x, controls[i], step);  // as the tree integrated it
    for (int s = 0; s < durations[i]; ++s) {
      x = edge.next();
      ++k;
      times.push_back(static_cast<double>(k) * step);  // t_k = k h exactly, as in the tree
      states.push_back(x);
    }
  }
}

}  // namespace lgsst::kinodynamic
