#pragma once
/// \file Re-integration of a control sequence with the planner's integrator (the reported signal).

#include <cstdint>
#include <span>
#include <vector>

#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"
#include "lgsst/stl/ast.hpp"
#include "lgsst/stl/robustness.hpp"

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

/// Reusable buffers of resimulated_robustness(): the re-integrated signal and its flat copy.
template <Dynamics D>
struct Resimulation {
  std::vector<double> times;
  std::vector<typename D::State> states;
  std::vector<double> flat;  ///< states one after another, kStateDim values each (stl::SignalView)
};

/// The ground truth for a control sequence: re-integrates it from `start` (simulate()) and evaluates
/// `spec` offline (stl::robustness) on that signal. The planner's online check of candidates, the
/// choice among jobs and the re-check of the returned trajectory all go through here, so they agree
/// bit for bit. The signal stays in `buf` (times, states) for the caller.
template <Dynamics D>
double resimulated_robustness(const D& dynamics, IntegrationMethod method, double step,
                              const typename D::State& start, std::span<const typename D::Control> controls,
                              std::span<const int> durations, const stl::Formula& spec,
                              Resimulation<D>& buf) {
  simulate(dynamics, method, step, start, controls, durations, buf.times, buf.states);
  buf.flat.clear();
  buf.flat.reserve(buf.states.size() * D::kStateDim);
  for (const auto& x : buf.states) buf.flat.insert(buf.flat.end(), x.data(), x.data() + D::kStateDim);
  return stl::robustness(spec, stl::SignalView{buf.times, buf.flat, D::kStateDim});
}

}  // namespace lgsst::kinodynamic
