#pragma once
/// \file How the lead path guides LG-SST-STL (Alg. 4 lines 3 and 5-9): the state sampler (Alg. 5
/// near the lead path, with goal bias and a scheduled time), the control sampler (uniform, or the
/// speed paced along the lead path's schedule), and propagation with its culling tests (workspace
/// validity, distance r_prop to the lead path - and, beyond the paper, the room to turn onto it at the
/// start and at its sharp turns at goals - the horizon). Without a lead path the same class is SST-STL's
/// uniform sampler.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/kinodynamic/pacing.hpp"
#include "lgsst/kinodynamic/sst_options.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst::kinodynamic {

/// Why an edge was not added.
enum class Rejection { None, Horizon, Collision, Propagation };

template <Dynamics D>
class Guidance {
 public:
  using State = typename D::State;
  using Control = typename D::Control;

  /// A state sample, the layer it was drawn for (-1 = none) and its time (0 without a schedule).
  struct Sample {
    State state;
    int layer;
    double time;
  };
  /// An edge's outcome: the steps integrated (possibly cut at the horizon), or why it was rejected.
  struct Propagation {
    int steps;
    Rejection rejected;
  };

  /// `lead` and `schedule` may be null; all references must outlive the guidance. `start` is the
  /// tree's root (its position and heading decide start_room()).
  Guidance(const D& dynamics, const world::Workspace& workspace, const State& start,
           std::span<const TimedGoal> goals, const geometric::LeadPath* lead,
           const geometric::TimedLead* schedule, const SstOptions& options)
      : dyn_(dynamics),
        ws_(workspace),
        goals_(goals.begin(), goals.end()),
        lead_(lead),
        schedule_(lead != nullptr ? schedule : nullptr),
        opt_(options),
        start_room_(lead != nullptr ? start_turn_room(dynamics, start, *lead, options.propagation_radius,
                                                      options.allowed_speed)
                                    : 0.0) {
    if (lead_ == nullptr) return;
    const double r = opt_.propagation_radius;
    if (start_room_ > 0) add_room(0, dynamics.position(start), r + start_room_);  // layer 0 leaves the start
    const auto& sub = lead_->subpaths();
    for (std::size_t i = 0; i + 1 < sub.size(); ++i) {
      const Vec2 v = sub[i].back();
      std::vector<Vec2> back(sub[i].rbegin(), sub[i].rend()), ahead{v};
      ahead.insert(ahead.end(), sub[i + 1].begin(), sub[i + 1].end());
      const double room =
          goal_turn_room(dynamics, point_along(back, r), v, point_along(ahead, r), r, opt_.allowed_speed);
      if (room > 0) add_room(2 * i + 1, v, r + room);  // goal i's layer
    }
  }

  const std::vector<TimedGoal>& goals() const noexcept { return goals_; }
  const geometric::LeadPath* lead() const noexcept { return lead_; }
  const geometric::TimedLead* schedule() const noexcept { return schedule_; }
  /// Beyond the paper: how far beyond r_prop from the start the propagation test keeps states that
  /// are farther than r_prop from the lead path (0: the paper's test). See start_turn_room().
  double start_room() const noexcept { return start_room_; }
  /// A disc the r_prop test keeps besides the band around the lead path.
  struct Room {
    Vec2 centre;
    double radius;
  };
  /// The start's room (if any), then those of the goals where the lead path turns too sharply for the
  /// band (goal_turn_room()); fixed at construction.
  const std::vector<Room>& rooms() const noexcept { return rooms_; }

  /// Alg. 4 line 3: a position (Alg. 5 near the lead path, else uniform; goal-biased), its layer and
  /// scheduled time, and the other state components drawn over their ranges.
  Sample sample(Rng& rng) const {
    Sample s{State::Zero(), -1, 0.0};
    const Vec2 p = sample_position(rng, s.layer);
    if (schedule_ != nullptr && s.layer < 0) s.layer = lead_->assign_layer(p);
    if (schedule_ != nullptr)
      s.time = schedule_->time_at(s.layer, p) + rng.uniform(-opt_.time_spread, opt_.time_spread);
    s.state[0] = p.x();
    s.state[1] = p.y();
    sample_other_components(rng, s.state);
    return s;
  }

  /// Alg. 4 line 5: a random control; with a schedule, the speed is paced (with probability
  /// speed_bias) around the one that keeps the parent (layer, position, time) on schedule.
  Control control(Rng& rng, int parent_layer, const State& parent_state, double parent_time) const {
    Control u;
    const Control lo = dyn_.control_lower();
    const Control hi = dyn_.control_upper();
    for (int i = 0; i < D::kControlDim; ++i) u[i] = rng.uniform(lo[i], hi[i]);
    if constexpr (HasSpeedControl<D>) {
      if (schedule_ != nullptr && opt_.speed_bias > 0 && rng.bernoulli(opt_.speed_bias)) {
        constexpr int k = D::kSpeedControl;
        const double v = schedule_->desired_speed(parent_layer, dyn_.position(parent_state), parent_time);
        const double vlo = std::isinf(v) ? 0.8 * hi[k] : std::max(lo[k], 0.5 * v);
        const double vhi = std::isinf(v) ? hi[k] : std::min(hi[k], 1.5 * v);
        if (vlo < vhi)
          u[k] = rng.uniform(vlo, vhi);
        else
          u[k] = std::clamp(v, lo[k], hi[k]);
      }
    } else if constexpr (VelocityPaced<D>) {
      // No speed control (a double integrator): accelerate towards the scheduled velocity (pacing.hpp).
      if (schedule_ != nullptr && opt_.speed_bias > 0 && rng.bernoulli(opt_.speed_bias))
        pace_acceleration(dyn_, *schedule_, parent_layer, parent_state, parent_time, opt_.propagation_radius,
                          rng, u);
    }
    return u;
  }

  /// Alg. 4 lines 7-9: integrates `steps` steps of `u` from `from` (at step index `k0`) into `out`,
  /// cut at the horizon, testing every step for validity and for the distance to the lead path. Both
  /// tests are distances (clearance, distance to GP) and the position moves at most h * max_speed per
  /// step, so after one exact test the next floor(slack / (h v)) steps are known to pass and are not
  /// tested again: the same answers as testing every step, for less work.
  Propagation propagate(const State& from, std::int64_t k0, const Control& u, int steps,
                        std::span<State> out) const {
    // A horizon beyond 2^62 steps (a caller's 1e308 s) is no limit; the cast of a larger double would
    // be undefined (it gave a tree that never grew past its root).
    const double last_step = std::floor(opt_.horizon / opt_.step + 1e-9);
    const std::int64_t max_k =
        last_step < 0x1p62 ? static_cast<std::int64_t>(last_step) : std::int64_t{1} << 62;
    if (k0 + steps > max_k) {
      steps = static_cast<int>(max_k - k0);
      if (steps < 1) return {0, Rejection::Horizon};
    }
    const bool check_prop = lead_ != nullptr && opt_.propagation_check;
    const double reach = opt_.step * dyn_.max_speed() * (1.0 + 1e-9);
    int free_steps = 0, near_steps = 0;
    EdgeIntegrator<D> edge(dyn_, opt_.integration, from, u, opt_.step);
    for (int s = 0; s < steps; ++s) {
      const State x = edge.next();
      const bool test_free = free_steps == 0;
      const bool test_near = check_prop && near_steps == 0;
      if (!test_free) --free_steps;
      if (check_prop && !test_near) --near_steps;
      if (test_free || test_near) {
        const Vec2 p = dyn_.position(x);
        if (test_free) {
          const double c = ws_.clearance(p);
          if (!(c > 0) || !ws_.valid(p)) return {0, Rejection::Collision};
          free_steps = safe_steps(c, reach);
        }
        if (test_near) {
          double slack = opt_.propagation_radius - lead_->distance(p);
          // Or inside a room (a disc): still 1-Lipschitz in p, so safe_steps holds for the maximum.
          for (const Room& room : rooms_) slack = std::max(slack, room.radius - (p - room.centre).norm());
          if (slack < 0) return {0, Rejection::Propagation};  // Alg. 4 line 9: farther than r_prop from GP
          near_steps = safe_steps(slack, reach);
        }
      }
      out[static_cast<std::size_t>(s)] = x;
    }
    return {steps, Rejection::None};
  }

  /// Steps after a test at distance `slack` that cannot cross the boundary (moving at most `reach` per step).
  static int safe_steps(double slack, double reach) noexcept {
    if (!(reach > 0)) return std::numeric_limits<int>::max();
    const double n = std::floor(slack / reach);
    return n >= 1e6 ? 1000000 : static_cast<int>(n);
  }

  /// Beyond the paper. Alg. 4 line 9 rejects every state farther than r_prop from the lead path, and
  /// the lead path leaves the start position whatever the start heading. A car facing away from it
  /// must turn first, and a turn on circles of radius R takes it up to 2 R off its start: with 2 R >
  /// r_prop no guided tree can ever turn onto its lead path, and only the portfolio's unguided job
  /// solves (docs/benchmarks.md, "Room to turn at the start"). The model says how far it gets while
  /// it turns to move along the lead path's first r_prop metres (HasTurnRoom; the chord of the turn
  /// for a car). A turn that keeps within r_prop stays inside the band already, which holds the disc
  /// of radius r_prop around the start: then the room is 0 and the test is the paper's, as for a
  /// start that heads along its lead path (the paper's experiments). Else the test also keeps the
  /// states within r_prop + sqrt(2) turn of the start: the way back onto the lead path after the turn
  /// takes about as much again (2 R after a quarter turn, whose chord is sqrt(2) R).
  static double start_turn_room(const D& dyn, const State& start, const geometric::LeadPath& lead,
                                double r_prop, const std::array<double, 2>& allowed_speed = {-kInf, kInf}) {
    if constexpr (HasTurnRoom<D>) {
      const Vec2 from = dyn.position(start);
      const Vec2 ahead = point_along(lead.polyline(), r_prop);
      const Vec2 d = ahead - from;
      if (!(d.norm() > 0)) return 0.0;
      const double turn = turn_room_of(dyn, start, std::atan2(d.y(), d.x()), allowed_speed);
      return std::isfinite(turn) && turn > r_prop ? std::numbers::sqrt2 * turn : 0.0;
    } else {
      return 0.0;
    }
  }

  /// Beyond the paper, the same limit where the lead path turns at a goal: a car that arrives at the
  /// goal's vertex `v` from `from` and leaves it towards `to` turns by phi there. Turning early on its
  /// tightest circle (radius R) it cuts the corner by R (1 - cos(phi / 2)) from the lead path, which
  /// is (c / 2) tan(phi / 4) for the turn's chord c = 2 R sin(phi / 2) that the model reports
  /// (HasTurnRoom, for a state at v heading from `from`); for a U-turn that is R, the swing out to
  /// one side of the band and across to the other. When that is more than r_prop (a car with R >
  /// r_prop that must double back, as algorithm.md section 2 warns), no state of the turn passes line
  /// 9: then, as at the start, the states within r_prop + sqrt(2) c of v are kept too and this returns
  /// sqrt(2) c; else 0. 0 also for a model without a heading (a double integrator stops and turns).
  static double goal_turn_room(const D& dyn, const Vec2& from, const Vec2& v, const Vec2& to, double r_prop,
                               const std::array<double, 2>& allowed_speed = {-kInf, kInf}) {
    if constexpr (HasTurnRoom<D>) {
      const Vec2 in = v - from, out = to - v;
      int heading = -1;  // the first angle after the position (the models' heading)
      for (int i = D::kStateDim - 1; i >= 2; --i)
        if (dyn.is_angle(i)) heading = i;
      if (heading < 0 || !(in.norm() > 0) || !(out.norm() > 0)) return 0.0;
      State x = State::Zero();
      x[0] = v.x();
      x[1] = v.y();
      x[heading] = std::atan2(in.y(), in.x());
      const double bearing = std::atan2(out.y(), out.x());
      const double phi = std::abs(wrap_angle(bearing - x[heading]));
      const double chord = turn_room_of(dyn, x, bearing, allowed_speed);
      const double cut = chord / 2 * std::tan(phi / 4);
      return std::isfinite(chord) && cut > r_prop ? std::numbers::sqrt2 * chord : 0.0;
    } else {
      return 0.0;
    }
  }

  /// The model's turn_room at the speeds the specification allows (SstOptions::allowed_speed), for a
  /// model that can take them (the cars); else at its own bounds.
  static double turn_room_of(const D& dyn, const State& x, double bearing,
                             const std::array<double, 2>& allowed_speed) {
    if constexpr (requires { dyn.turn_room(x, bearing, allowed_speed); })
      return dyn.turn_room(x, bearing, allowed_speed);
    else
      return dyn.turn_room(x, bearing);
  }

  /// The point at arc length `s` along `poly` (its last point if it is shorter; (0, 0) if empty).
  static Vec2 point_along(const std::vector<Vec2>& poly, double s) {
    if (poly.empty()) return Vec2::Zero();
    for (std::size_t i = 1; i < poly.size(); ++i) {
      const double len = (poly[i] - poly[i - 1]).norm();
      if (len >= s) return poly[i - 1] + (s / len) * (poly[i] - poly[i - 1]);
      s -= len;
    }
    return poly.back();
  }

 private:
  /// Alg. 5 (layer first, then a point near it) or uniform; then, with probability goal_bias, a
  /// point in a goal (with a lead path: the goal of the drawn layer, whose goal layer is returned).
  Vec2 sample_position(Rng& rng, int& layer) const {
    Vec2 p;
    if (lead_ != nullptr && opt_.spatial_bias) {
      layer = lead_->sample(rng, opt_.sampler_radius, p);
      // A layer with a room (the first sub-path's for the start's, a goal's for goal_turn_room): half
      // of its samples are drawn in the room, where the turn is, up to 2R off the lead path, which the
      // band of s_r around it does not reach. No draw at all without a room, so the paper's sampler
      // and results are unchanged.
      if (!room_of_layer_.empty()) {
        const int k = room_of_layer_[static_cast<std::size_t>(layer)];
        if (k >= 0 && rng.bernoulli(0.5)) {
          const Room& room = rooms_[static_cast<std::size_t>(k)];
          p = sample_in_disc(rng, room.centre, room.radius);
          layer = -1;  // its layer is Alg. 6's, as for any point off the band
        }
      }
    } else {
      p = Vec2(rng.uniform(ws_.lo().x(), ws_.hi().x()), rng.uniform(ws_.lo().y(), ws_.hi().y()));
    }
    if (goals_.empty() || !(opt_.goal_bias > 0) || !rng.bernoulli(opt_.goal_bias)) return p;
    if (lead_ == nullptr) {
      const auto g =
          static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(goals_.size()) - 1));
      return sample_in_region(rng, goals_[g].region);
    }
    // The goal this layer leads to (sub-path 2i and goal layer 2i+1 both belong to goal i).
    if (layer < 0) layer = static_cast<int>(rng.uniform_int(0, lead_->num_layers() - 1));
    const auto& regions = lead_->goal_regions();
    const auto gi = std::min<std::size_t>(static_cast<std::size_t>(layer / 2), regions.size() - 1);
    layer = std::min(2 * static_cast<int>(gi) + 1, lead_->num_layers() - 1);
    return sample_in_region(rng, regions[gi]);
  }

  /// Angles uniformly; bounded components (a second-order car's speed and steering) over their
  /// range, as SST samples the whole state space; without bounds they stay 0.
  void sample_other_components(Rng& rng, State& out) const {
    for (int i = 2; i < D::kStateDim; ++i)
      if (dyn_.is_angle(i)) out[i] = rng.uniform(-std::numbers::pi, std::numbers::pi);
    if constexpr (HasStateBounds<D>) {
      const State lo = dyn_.state_lower(), hi = dyn_.state_upper();
      for (int i = 2; i < D::kStateDim; ++i)
        if (!dyn_.is_angle(i) && std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] < hi[i])
          out[i] = rng.uniform(lo[i], hi[i]);
    }
  }

  static Vec2 sample_in_region(Rng& rng, const Region& r) {
    if (r.kind == Region::Kind::Box)
      return Vec2(rng.uniform(r.min.x(), r.max.x()), rng.uniform(r.min.y(), r.max.y()));
    if (r.kind == Region::Kind::Polygon) {
      // Rejection from the bounding box, a bounded number of times (then the centre, which is inside).
      for (int k = 0; k < 32; ++k) {
        const Vec2 p(rng.uniform(r.min.x(), r.max.x()), rng.uniform(r.min.y(), r.max.y()));
        if (r.contains(p)) return p;
      }
      return r.center;
    }
    return sample_in_disc(rng, r.center, r.radius);
  }

  /// A room, and the layer whose samples are half drawn in it (sample_position()).
  void add_room(std::size_t layer, const Vec2& centre, double radius) {
    if (room_of_layer_.empty()) room_of_layer_.assign(static_cast<std::size_t>(lead_->num_layers()), -1);
    room_of_layer_[layer] = static_cast<int>(rooms_.size());
    rooms_.push_back({centre, radius});
  }

  static Vec2 sample_in_disc(Rng& rng, const Vec2& centre, double radius) {
    const double rad = radius * std::sqrt(rng.uniform01());
    const double ang = rng.uniform(-std::numbers::pi, std::numbers::pi);
    return centre + rad * Vec2(std::cos(ang), std::sin(ang));
  }

  const D& dyn_;
  const world::Workspace& ws_;
  std::vector<TimedGoal> goals_;
  const geometric::LeadPath* lead_;
  const geometric::TimedLead* schedule_;
  SstOptions opt_;
  double start_room_;
  std::vector<Room> rooms_;
  std::vector<int> room_of_layer_;  ///< per layer, its room's index in rooms_ or -1; empty without rooms
};

}  // namespace lgsst::kinodynamic
