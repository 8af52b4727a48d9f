#pragma once
/// \file Embedding of robot states into Euclidean points for the SST nearest-neighbour indexes.
///
/// Angles are embedded as (w cos a, w sin a), so the metric is the chordal distance on the circle
/// (2 w sin(|da|/2), within 5% of w |da| up to 0.3 rad) and a k-d tree can index it exactly.

#include <array>
#include <cmath>
#include <concepts>

#include "lgsst/dynamics/concepts.hpp"

namespace lgsst::kinodynamic {

namespace detail {
/// Number of angle components a model declares at compile time; models that do not say are
/// given one slot per state component (always enough, a little slower).
template <class D>
constexpr int angle_slots() {
  if constexpr (HasAngleCount<D>) {
    return D::kAngleCount;
  } else {
    return D::kStateDim;
  }
}
}  // namespace detail

/// Maps a state of `D` to a point of dimension `kDim`: angles as weighted (cos, sin), other components
/// weighted. A model may weigh its non-angle components itself with `metric_weight(i)` (metres per
/// unit of component i: the double integrator's velocities); otherwise they weigh `other_weight`.
template <Dynamics D>
class StateMetric {
 public:
  static constexpr int kDim = D::kStateDim + detail::angle_slots<D>();
  using Point = std::array<double, kDim>;

  StateMetric(const D& dynamics, double angle_weight, double other_weight = 1.0) {
    for (int i = 0; i < D::kStateDim; ++i) {
      angle_[i] = dynamics.is_angle(i);
      if constexpr (requires {
                      { dynamics.metric_weight(i) } -> std::convertible_to<double>;
                    })
        weight_[i] = angle_[i] ? angle_weight : dynamics.metric_weight(i);
      else
        weight_[i] = angle_[i] ? angle_weight : other_weight;
    }
  }

  /// Writes the embedding of x into the first kDim entries of out (unused slots are zero).
  template <class Out>
  void embed(const typename D::State& x, Out& out) const noexcept {
    int k = 0;
    for (int i = 0; i < D::kStateDim; ++i) {
      if (angle_[i]) {
        out[k++] = weight_[i] * std::cos(x[i]);
        out[k++] = weight_[i] * std::sin(x[i]);
      } else {
        out[k++] = weight_[i] * x[i];
      }
    }
    for (; k < kDim; ++k) out[k] = 0.0;
  }

  Point embed(const typename D::State& x) const noexcept {
    Point p{};
    embed(x, p);
    return p;
  }

 private:
  std::array<bool, D::kStateDim> angle_{};
  std::array<double, D::kStateDim> weight_{};
};

}  // namespace lgsst::kinodynamic
