#pragma once
/// \file A time parametrisation of the lead path (beyond the paper).
///
/// The paper's lead path is purely spatial; its time windows reach the tree only through the STL
/// cost. With a schedule along the path the sampler can also draw *when* a state should be at a
/// place, and best-near selection then prefers nodes that are on time. The schedule: drive each
/// sub-path at a nominal speed, arrive at goal i at tau_i = the earliest nominal arrival clamped into
/// [a_i + m_i, b_i - m_i], where the margin m_i = min(1 s, (b_i - a_i) / 4) keeps the target inside
/// the window; leave at once. A sample at arc length s of sub-path i gets the time interpolated
/// linearly between the departure and the arrival of that sub-path, a sample in goal layer i the
/// arrival time tau_i.

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/geometric/lead_path.hpp"

namespace lgsst::geometric {

/// Nominal departure/arrival times of every sub-path of a lead path, and the time of any point near it.
class TimedLead {
 public:
  /// `goals_in_order[i]` is the goal sub-path i ends at; `speed` is the nominal driving speed (m/s).
  TimedLead(const LeadPath& lead, std::span<const TimedGoal> goals_in_order, double speed) : lead_(&lead) {
    const auto& subs = lead.subpaths();
    const std::size_t n = subs.size();
    depart_.resize(n);
    arrive_.resize(n);
    cumulative_.resize(n);
    double t = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      depart_[i] = t;
      auto& cum = cumulative_[i];
      cum.assign(1, 0.0);
      for (std::size_t k = 1; k < subs[i].size(); ++k)
        cum.push_back(cum.back() + (subs[i][k] - subs[i][k - 1]).norm());
      const double earliest = t + cum.back() / std::max(speed, 1e-9);
      double target = earliest;
      if (i < goals_in_order.size()) {
        const TimedGoal& g = goals_in_order[i];
        const double width = g.bounded() ? g.b - g.a : 4.0;
        const double margin = std::min(1.0, 0.25 * width);
        const double lo = g.a + margin;
        const double hi = g.bounded() ? g.b - margin : kInf;
        target = std::clamp(earliest, lo, std::max(lo, hi));
      }
      arrive_[i] = target;
      t = target;
    }
  }

  /// Nominal time of a point `p` of layer `layer` (Alg. 5's sample): interpolated along the sub-path.
  double time_at(int layer, const Vec2& p) const noexcept {
    if (layer % 2 == 1) return arrive_[static_cast<std::size_t>(layer / 2)];
    const auto i = static_cast<std::size_t>(layer / 2);
    const auto& cum = cumulative_[i];
    const double s_best = arc_length(i, p);
    const double total = cum.back();
    const double frac = total > 0 ? s_best / total : 1.0;
    return depart_[i] + frac * (arrive_[i] - depart_[i]);
  }

  /// Speed that would bring a state at `p` (of layer `layer`) at time `t` to the end of its sub-path on
  /// schedule: 0 while early in a goal region, +inf when already late.
  double desired_speed(int layer, const Vec2& p, double t) const noexcept {
    std::size_t i;
    double remaining;
    if (layer % 2 == 1) {
      const auto g = static_cast<std::size_t>(layer / 2);
      if (t < arrive_[g]) return 0.0;  // wait inside the goal until its scheduled time
      i = g + 1;
      if (i >= arrive_.size()) return 0.0;
      remaining = cumulative_[i].back();
    } else {
      i = static_cast<std::size_t>(layer / 2);
      remaining = cumulative_[i].back() - arc_length(i, p);
    }
    const double left = arrive_[i] - t;
    if (left <= 1e-9) return remaining > 1e-9 ? kInf : 0.0;
    return std::max(0.0, remaining) / left;
  }

  /// Velocity that keeps a state at `p` (of layer `layer`) at time `t` on schedule, for models whose
  /// velocity is a state (the double integrator): desired_speed() towards the point `lookahead` metres
  /// further along the sub-path than the point nearest to p (so a state off the path is steered back to
  /// it); zero while early in a goal region. The speed is at most `max_speed` (which it is when late).
  Vec2 desired_velocity(int layer, const Vec2& p, double t, double lookahead,
                        double max_speed) const noexcept {
    const double speed = std::min(desired_speed(layer, p, t), max_speed);
    if (!(speed > 0)) return Vec2::Zero();
    std::size_t i = static_cast<std::size_t>(layer / 2);
    if (layer % 2 == 1) i += 1;  // leaving goal layer `layer`: the next sub-path (desired_speed > 0)
    if (i >= cumulative_.size()) return Vec2::Zero();
    const double s = std::min(arc_length(i, p) + std::max(lookahead, 0.0), cumulative_[i].back());
    const Vec2 d = point_at(i, s) - p;
    const double n = d.norm();
    if (!(n > 1e-12)) return Vec2::Zero();
    return speed * (d / n);
  }

  /// The point at arc length s along sub-path i (s clamped to the sub-path).
  Vec2 point_at(std::size_t i, double s) const noexcept {
    const auto& poly = lead_->subpaths()[i];
    const auto& cum = cumulative_[i];
    if (poly.size() < 2 || s <= 0) return poly.front();
    for (std::size_t k = 1; k < poly.size(); ++k) {
      if (s > cum[k] && k + 1 < poly.size()) continue;
      const double len = cum[k] - cum[k - 1];
      const double u = len > 0 ? std::clamp((s - cum[k - 1]) / len, 0.0, 1.0) : 1.0;
      return poly[k - 1] + u * (poly[k] - poly[k - 1]);
    }
    return poly.back();
  }

  /// Arc length along sub-path i of the point of it nearest to p.
  double arc_length(std::size_t i, const Vec2& p) const noexcept {
    const auto& poly = lead_->subpaths()[i];
    const auto& cum = cumulative_[i];
    double best = kInf, s_best = 0.0;
    for (std::size_t k = 1; k < poly.size(); ++k) {
      const Vec2 a = poly[k - 1];
      const Vec2 ab = poly[k] - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (p - (a + u * ab)).squaredNorm();
      if (d < best) {
        best = d;
        s_best = cum[k - 1] + u * (cum[k] - cum[k - 1]);
      }
    }
    return s_best;
  }

  const std::vector<double>& departures() const noexcept { return depart_; }
  const std::vector<double>& arrivals() const noexcept { return arrive_; }

 private:
  const LeadPath* lead_;
  std::vector<double> depart_, arrive_;
  std::vector<std::vector<double>> cumulative_;
};

}  // namespace lgsst::geometric
