#pragma once
/// \file A time parametrisation of the lead path (beyond the paper).
///
/// The paper's lead path is purely spatial; its time windows reach the tree only through the STL
/// cost. With a schedule along the path the sampler can also draw *when* a state should be at a
/// place, and best-near selection then prefers nodes that are on time. The schedule: drive each
/// sub-path at a nominal speed, arrive at goal i at tau_i = the earliest nominal arrival clamped into
/// [a_i + m_i, b_i - m_i], where the margin m_i = min(1 s, (b_i - a_i) / 4) keeps the target inside
/// the window; stay there for the goal's dwell time (reach-and-stay, 0 otherwise), then leave. A
/// sample at arc length s of sub-path i gets the time interpolated linearly between the knots of
/// that sub-path (its departure and arrival, and the waits below), a sample in goal layer i the middle
/// of its stay.
///
/// Time-varying keep-outs (`G[a,b] !R`, issue 10): where a sub-path crosses R and the nominal
/// traversal would overlap [a, b], the schedule waits on the stretch before R (kWaitStretch metres
/// driven very slowly) so as to enter R only after b + kWaitMargin. The tree, paced by
/// desired_speed(), then dawdles there instead of crossing R while it is forbidden. When the schedule
/// is early for a goal (its window opens later), the slack is not spread over a crossing of R that it
/// would push into [a, b]: R is crossed at nominal speed first, or waited for (spend_slack).

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/geometric/lead_path.hpp"

namespace lgsst::geometric {

/// Nominal departure/arrival times of every sub-path of a lead path, and the time of any point near it.
class TimedLead {
 public:
  /// Metres before a time-varying keep-out over which the schedule waits (driven slowly).
  static constexpr double kWaitStretch = 1.0;
  /// Seconds after a keep-out's interval ends at which the schedule enters it.
  static constexpr double kWaitMargin = 0.5;

  /// `goals_in_order[i]` is the goal sub-path i ends at; `speed` is the nominal driving speed (m/s);
  /// `dwell_in_order[i]` (missing = 0) the seconds to stay in goal i; `keep_outs` the time-varying
  /// keep-outs to wait for (regions as the lead path should avoid them, margins included).
  TimedLead(const LeadPath& lead, std::span<const TimedGoal> goals_in_order, double speed,
            std::span<const double> dwell_in_order = {}, std::span<const TimedRegion> keep_outs = {})
      : lead_(&lead) {
    const auto& subs = lead.subpaths();
    const std::size_t n = subs.size();
    const double v = std::max(speed, 1e-9);
    depart_.resize(n);
    arrive_.resize(n);
    dwell_.assign(n, 0.0);
    cumulative_.resize(n);
    knot_s_.resize(n);
    knot_t_.resize(n);
    double t = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      depart_[i] = t;
      auto& cum = cumulative_[i];
      cum.assign(1, 0.0);
      for (std::size_t k = 1; k < subs[i].size(); ++k)
        cum.push_back(cum.back() + (subs[i][k] - subs[i][k - 1]).norm());
      auto& ks = knot_s_[i];
      auto& kt = knot_t_[i];
      ks.assign(1, 0.0);
      kt.assign(1, t);
      add_waits(i, keep_outs, v);
      const bool waits = ks.size() > 1;
      const double earliest = kt.back() + (cum.back() - ks.back()) / v;
      double target = earliest;
      if (i < goals_in_order.size()) {
        const TimedGoal& g = goals_in_order[i];
        const double width = g.bounded() ? g.b - g.a : 4.0;
        const double margin = std::min(1.0, 0.25 * width);
        const double lo = g.a + margin;
        const double hi = g.bounded() ? g.b - margin : kInf;
        target = std::clamp(earliest, lo, std::max(lo, hi));
      }
      if (waits) target = std::max(target, kt.back());  // late after a wait: never back in time
      if (target > earliest + 1e-9) {
        // Early: the slack would slow the whole rest of the sub-path, maybe into a keep-out's interval.
        spend_slack(i, keep_outs, v, target);
        target = std::max(target, kt.back() + (cum.back() - ks.back()) / v);
      }
      ks.push_back(cum.back());
      kt.push_back(target);
      arrive_[i] = target;
      if (i < dwell_in_order.size() && dwell_in_order[i] > 0) dwell_[i] = dwell_in_order[i];
      t = target + dwell_[i];
    }
  }

  /// Nominal time of a point `p` of layer `layer` (Alg. 5's sample): interpolated along the sub-path's
  /// knots; in a goal layer, the middle of the stay.
  double time_at(int layer, const Vec2& p) const noexcept {
    if (layer % 2 == 1) {
      const auto g = static_cast<std::size_t>(layer / 2);
      return arrive_[g] + 0.5 * dwell_[g];
    }
    const auto i = static_cast<std::size_t>(layer / 2);
    const double s = arc_length(i, p);
    const auto& ks = knot_s_[i];
    const auto& kt = knot_t_[i];
    std::size_t k = 1;
    while (k + 1 < ks.size() && s > ks[k]) ++k;
    const double len = ks[k] - ks[k - 1];
    const double frac = len > 0 ? (s - ks[k - 1]) / len : 1.0;
    return kt[k - 1] + frac * (kt[k] - kt[k - 1]);
  }

  /// Speed that would bring a state at `p` (of layer `layer`) at time `t` to the next knot of its
  /// sub-path (a wait's start or end, the goal) on schedule: 0 while early in a goal region (or
  /// staying there) and past a wait's knot before its time, +inf when already late.
  double desired_speed(int layer, const Vec2& p, double t) const noexcept {
    std::size_t i;
    double s;
    if (layer % 2 == 1) {
      const auto g = static_cast<std::size_t>(layer / 2);
      if (t < arrive_[g] + dwell_[g]) return 0.0;  // wait inside the goal until its scheduled departure
      i = g + 1;
      if (i >= arrive_.size()) return 0.0;
      s = 0.0;
    } else {
      i = static_cast<std::size_t>(layer / 2);
      s = arc_length(i, p);
    }
    const auto& ks = knot_s_[i];
    const auto& kt = knot_t_[i];
    std::size_t k = 1;
    while (k + 1 < ks.size() && !(s < ks[k])) ++k;
    // Past a wait's knot before its time (the end of a wait before a keep-out, reached early by a
    // state a little off the path): hold, or the state would enter the keep-out before it ends.
    if (k >= 2 && t < kt[k - 1]) return 0.0;
    const double remaining = ks[k] - s;
    const double left = kt[k] - t;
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
  /// Whether the schedule waits anywhere before a time-varying keep-out.
  bool waits() const noexcept {
    for (const auto& ks : knot_s_)
      if (ks.size() > 2) return true;
    return false;
  }
  /// Seconds the schedule stays in each goal (reach-and-stay's dwell; 0 otherwise).
  const std::vector<double>& dwells() const noexcept { return dwell_; }
  /// Knots (arc length, time) of sub-path i: its departure, each wait's start and end, its arrival.
  const std::vector<double>& knot_lengths(std::size_t i) const noexcept { return knot_s_[i]; }
  const std::vector<double>& knot_times(std::size_t i) const noexcept { return knot_t_[i]; }

  /// The stretches [s_in, s_out] (arc length) of sub-path i inside region r, found on a 2 cm walk.
  std::vector<std::pair<double, double>> stretches_inside(std::size_t i, const Region& r) const {
    std::vector<std::pair<double, double>> out;
    const double total = cumulative_[i].back();
    constexpr double h = 0.02;
    const auto steps = static_cast<std::size_t>(std::ceil(total / h));
    bool inside = false;
    for (std::size_t k = 0; k <= steps; ++k) {
      const double s = std::min(total, static_cast<double>(k) * h);
      const bool in = r.contains(point_at(i, s));
      if (in && !inside) out.emplace_back(s, s);
      if (in) out.back().second = s;
      inside = in;
    }
    return out;
  }

 private:
  /// A stretch [s_in, s_out] of a sub-path inside a time-varying keep-out active during [a, b].
  struct Crossing {
    double s_in, s_out, a, b;
  };

  /// Every crossing of sub-path i through the keep-outs with an end, in order along it.
  std::vector<Crossing> crossings_of(std::size_t i, std::span<const TimedRegion> keep_outs) const {
    std::vector<Crossing> out;
    for (const TimedRegion& k : keep_outs) {
      if (!std::isfinite(k.b)) continue;
      for (const auto& [s_in, s_out] : stretches_inside(i, k.region)) out.push_back({s_in, s_out, k.a, k.b});
    }
    std::sort(out.begin(), out.end(), [](const Crossing& x, const Crossing& y) { return x.s_in < y.s_in; });
    return out;
  }

  /// Appends to sub-path i's knots, in order along it, a wait before every time-varying keep-out whose
  /// nominal traversal would overlap its interval (keep-outs without an end, or entered at the
  /// departure itself, cannot be waited for: left to the cost).
  void add_waits(std::size_t i, std::span<const TimedRegion> keep_outs, double v) {
    const std::vector<Crossing> crossings = crossings_of(i, keep_outs);
    auto& ks = knot_s_[i];
    auto& kt = knot_t_[i];
    for (const Crossing& c : crossings) {
      if (c.s_in <= ks.back() + 0.05) continue;
      const double t_in = kt.back() + (c.s_in - ks.back()) / v;
      const double t_out = t_in + (c.s_out - c.s_in) / v;
      if (t_out <= c.a || t_in >= c.b + kWaitMargin) continue;  // crossed while it is not active
      const double s_wait = std::max(ks.back(), c.s_in - kWaitStretch);
      ks.push_back(s_wait);
      kt.push_back(kt.back() + (s_wait - ks[ks.size() - 2]) / v);
      ks.push_back(c.s_in);
      kt.push_back(std::max(kt.back(), c.b + kWaitMargin));
    }
  }

  /// The rest of sub-path i after its last knot is driven slower than nominal when the arrival
  /// `target` is later than the earliest one (a window that opens later). For each time-varying
  /// keep-out crossed after the last knot whose traversal at that slower pace would overlap its
  /// interval, a pair of knots: across it at nominal speed when that ends before the interval starts
  /// and the goal lies beyond it (the slack is then spent after it), else a wait before it until the
  /// interval has ended (as add_waits).
  void spend_slack(std::size_t i, std::span<const TimedRegion> keep_outs, double v, double target) {
    const std::vector<Crossing> crossings = crossings_of(i, keep_outs);
    auto& ks = knot_s_[i];
    auto& kt = knot_t_[i];
    const double total = cumulative_[i].back();
    for (const Crossing& c : crossings) {
      const double s0 = ks.back(), t0 = kt.back();
      if (c.s_in <= s0 + 0.05 || total - s0 <= 1e-9) continue;
      const double pace = std::max(target - t0, 0.0) / (total - s0);  // seconds per metre
      const double t_in = t0 + (c.s_in - s0) * pace, t_out = t0 + (c.s_out - s0) * pace;
      if (t_out <= c.a || t_in >= c.b + kWaitMargin) continue;
      const double nominal_in = t0 + (c.s_in - s0) / v, nominal_out = t0 + (c.s_out - s0) / v;
      if (c.s_out < total - 0.05 && nominal_out <= c.a) {
        ks.push_back(c.s_in);
        kt.push_back(nominal_in);
        ks.push_back(c.s_out);
        kt.push_back(nominal_out);
      } else {
        const double s_wait = std::max(s0, c.s_in - kWaitStretch);
        ks.push_back(s_wait);
        kt.push_back(t0 + (s_wait - s0) / v);
        ks.push_back(c.s_in);
        kt.push_back(std::max(kt.back(), c.b + kWaitMargin));
      }
    }
  }

  const LeadPath* lead_;
  std::vector<double> depart_, arrive_, dwell_;
  std::vector<std::vector<double>> cumulative_;
  std::vector<std::vector<double>> knot_s_, knot_t_;  ///< per sub-path: arc lengths and times of its knots
};

}  // namespace lgsst::geometric
