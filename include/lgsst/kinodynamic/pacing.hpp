#pragma once
/// \file Schedule pacing for models whose velocity is a state (beyond the paper; the double integrator).
///
/// LayeredSst paces a car by drawing its speed control around the speed that keeps the parent on the
/// lead path's schedule (SstOptions::speed_bias). A double integrator has no speed control: its
/// controls are accelerations. Here the acceleration is chosen to steer the parent's velocity towards
/// the scheduled velocity along the lead path (TimedLead::desired_velocity) within a random time
/// constant, so that the edges drawn this way are on time and head along the path.

#include <algorithm>
#include <cmath>
#include <concepts>

#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/geometric/timed_lead.hpp"

namespace lgsst::kinodynamic {

/// Satisfied by a model whose planar velocity is the pair of states D::kVelocityState, +1, accelerated
/// by the controls 0 and 1, with bounded velocity states (state_lower / state_upper): dynamics::
/// DoubleIntegrator.
template <class D>
concept VelocityPaced = Dynamics<D> && D::kControlDim >= 2 && requires(const D& d) {
  { D::kVelocityState } -> std::convertible_to<int>;
  { d.state_lower() } -> std::convertible_to<typename D::State>;
  { d.state_upper() } -> std::convertible_to<typename D::State>;
}
&&D::kVelocityState >= 0 && D::kVelocityState + 1 < D::kStateDim;

/// The acceleration that brings the velocity of `x` (a node of layer `layer` at time `t`) to the
/// scheduled one in tau seconds, tau uniform in [0.25, 1] s, clamped to the control bounds; the other
/// controls keep their value in `u`. `lookahead` (m) is passed to TimedLead::desired_velocity.
template <VelocityPaced D>
void pace_acceleration(const D& d, const geometric::TimedLead& schedule, int layer,
                       const typename D::State& x, double t, double lookahead, Rng& rng,
                       typename D::Control& u) {
  constexpr int k = D::kVelocityState;
  const typename D::State lo = d.state_lower(), hi = d.state_upper();
  const typename D::Control alo = d.control_lower(), ahi = d.control_upper();
  Vec2 v = schedule.desired_velocity(layer, d.position(x), t, lookahead, d.max_speed());
  // Shrink (never turn) the scheduled velocity into the velocity box, so its direction is kept.
  double scale = 1.0;
  for (int i = 0; i < 2; ++i) {
    if (v[i] > hi[k + i] && v[i] > 0) scale = std::min(scale, std::max(hi[k + i], 0.0) / v[i]);
    if (v[i] < lo[k + i] && v[i] < 0) scale = std::min(scale, std::min(lo[k + i], 0.0) / v[i]);
  }
  v *= scale;
  const double tau = rng.uniform(0.25, 1.0);
  for (int i = 0; i < 2; ++i) {
    const double target = std::clamp(v[i], lo[k + i], hi[k + i]);
    u[i] = std::clamp((target - x[k + i]) / tau, alo[i], ahi[i]);
  }
}

}  // namespace lgsst::kinodynamic
