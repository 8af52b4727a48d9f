#pragma once
/// \file The geometric lead path GP (Alg. 3), its layers (Alg. 3 line 4, Alg. 6) and the spatial bias
/// sampler (Alg. 5).
///
/// Layers. For n goals visited in order g_0 .. g_{n-1} after the start, sub-path i runs from waypoint i-1
/// (the start for i = 0, else the centre of g_{i-1}) to the centre of g_i. The paper counts one layer per
/// sub-path and one per intermediate goal, L_max = 2n - 1:
///     layer 2i     = sub-path i           (i = 0 .. n-1), geometry: its polyline
///     layer 2i + 1 = region of goal g_i   (i = 0 .. n-2), geometry: the region (distance 0 inside)
/// The final goal g_{n-1} has no layer of its own: it lies in the last sub-path's layer 2n-2 (the sub-path
/// ends at its centre, and no later layer competes for it), which keeps the count at the paper's 2n - 1.
/// Alg. 6 assigns a point to the layer whose geometry is nearest; ties go to the lower layer index, so a
/// point on a sub-path inside the goal region it ends in stays on the sub-path's layer.
///
/// Speed. distance(), assign_layer() and sample() run once or more per planner iteration. A uniform grid
/// over the bounding box of the path (padded) stores, for each cell, the primitives (segments, regions)
/// that can be nearest to some point of the cell: those whose lower bound (exact cell-to-primitive
/// distance) does not exceed the smallest upper bound (the largest corner distance; distance to a convex
/// set is convex, so its maximum over a cell is at a corner). A query evaluates only those, exactly as the
/// exhaustive loop would, so the result is the same; points outside the grid fall back to the exhaustive
/// loop. Nothing allocates after construction.

#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/geometric/rrt_star.hpp>
#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace lgsst::geometric {

namespace detail {

/// One geometric primitive of a layer: a segment of a sub-path, or a goal region.
struct LeadPrimitive {
  enum class Kind : std::uint8_t { Segment, Circle, Box };
  Kind kind = Kind::Segment;
  int layer = 0;
  Vec2 a = Vec2::Zero();  ///< segment start; circle centre; box min
  Vec2 d = Vec2::Zero();  ///< segment direction b - a; box max
  double inv_len2 = 0.0;  ///< 1 / |d|^2 (0 for a degenerate segment)
  double radius = 0.0;    ///< circle radius

  /// Exact distance from p (0 inside a region).
  double distance(const Vec2& p) const noexcept {
    if (kind == Kind::Circle) {  // not through distance_sq(): no square of a square root
      const double dx = p.x() - a.x();
      const double dy = p.y() - a.y();
      return std::max(0.0, std::sqrt(dx * dx + dy * dy) - radius);
    }
    return std::sqrt(distance_sq(p));
  }

  /// Squared distance (what the queries compare: no square root for segments and boxes).
  double distance_sq(const Vec2& p) const noexcept {
    switch (kind) {
      case Kind::Segment: {
        const double px = p.x() - a.x();
        const double py = p.y() - a.y();
        double t = (px * d.x() + py * d.y()) * inv_len2;
        t = std::clamp(t, 0.0, 1.0);
        const double qx = px - t * d.x();
        const double qy = py - t * d.y();
        return qx * qx + qy * qy;
      }
      case Kind::Circle: {
        const double dx = p.x() - a.x();
        const double dy = p.y() - a.y();
        const double e = std::max(0.0, std::sqrt(dx * dx + dy * dy) - radius);
        return e * e;
      }
      case Kind::Box: {
        const double dx = std::max({a.x() - p.x(), 0.0, p.x() - d.x()});
        const double dy = std::max({a.y() - p.y(), 0.0, p.y() - d.y()});
        return dx * dx + dy * dy;
      }
    }
    return kInf;
  }

  /// Exact distance from the closed box [lo, hi] to the primitive (a lower bound over the box).
  double box_lower_bound(const Vec2& lo, const Vec2& hi) const noexcept {
    switch (kind) {
      case Kind::Segment:
        return world::detail::segment_box_distance(lo, hi, a, Vec2(a + d));
      case Kind::Circle:
        return std::max(0.0, std::sqrt(world::detail::box_distance_sq(lo, hi, a)) - radius);
      case Kind::Box: {
        const double dx = std::max({0.0, a.x() - hi.x(), lo.x() - d.x()});
        const double dy = std::max({0.0, a.y() - hi.y(), lo.y() - d.y()});
        return std::sqrt(dx * dx + dy * dy);
      }
    }
    return 0.0;
  }

  /// Largest distance from a point of [lo, hi] to the primitive (convexity: the max is at a corner).
  double box_upper_bound(const Vec2& lo, const Vec2& hi) const noexcept {
    return std::max(
        {distance(lo), distance(hi), distance(Vec2(lo.x(), hi.y())), distance(Vec2(hi.x(), lo.y()))});
  }
};

}  // namespace detail

/// The lead path GP: n sub-path polylines and the goal regions they end in, with layers and the sampler.
class LeadPath {
 public:
  /// Alg. 3: one RRT* sub-path per goal of `order`, from the start (then each goal centre) to the next
  /// goal's centre. Throws lgsst::Error naming the goal when a sub-path cannot be found or a centre is
  /// invalid, InvalidArgument for a bad order.
  static LeadPath plan(const world::Workspace& ws, const Vec2& start, std::span<const TimedGoal> goals,
                       std::span<const int> order, const RrtStarOptions& options, Rng& rng) {
    return plan_per_subpath([&](std::size_t) -> const world::Workspace& { return ws; }, start, goals, order,
                            options, rng);
  }

  /// The same, each sub-path i planned in its own world `world_for(i)` (a `const world::Workspace&`):
  /// beyond the paper, obstacles that hold only until some goal has been visited (a precedence's door).
  template <class WorldFor>
  static LeadPath plan_per_subpath(WorldFor&& world_for, const Vec2& start, std::span<const TimedGoal> goals,
                                   std::span<const int> order, const RrtStarOptions& options, Rng& rng) {
    if (order.empty()) throw InvalidArgument("lead path: the order is empty");
    std::vector<bool> seen(goals.size(), false);
    for (int g : order) {
      if (g < 0 || static_cast<std::size_t>(g) >= goals.size())
        throw InvalidArgument("lead path: order names goal " + std::to_string(g) + " but there are " +
                              std::to_string(goals.size()) + " goals");
      if (seen[static_cast<std::size_t>(g)])
        throw InvalidArgument("lead path: goal " + std::to_string(g) + " appears twice in the order");
      seen[static_cast<std::size_t>(g)] = true;
    }
    if (!start.allFinite() || !world_for(std::size_t{0}).valid(start))
      throw Error("lead path: start " + detail::point_text(start) + " is out of bounds or in collision");
    std::vector<std::vector<Vec2>> subpaths;
    std::vector<Region> regions;
    Vec2 from = start;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const int g = order[i];
      const world::Workspace& ws = world_for(i);
      const Region& region = goals[static_cast<std::size_t>(g)].region;
      const Vec2 to = region.center;
      if (!to.allFinite() || !ws.valid(to))
        throw Error("lead path: the centre " + detail::point_text(to) + " of goal " + std::to_string(g) +
                    " is out of bounds or in collision");
      auto path = rrt_star(ws, from, to, options, rng);
      if (!path)
        throw Error("lead path: no collision-free path (clearance " + std::to_string(options.margin) +
                    " m) from " + detail::point_text(from) + " to goal " + std::to_string(g) + " at " +
                    detail::point_text(to) + " in " + std::to_string(options.iterations) +
                    " RRT* iterations");
      subpaths.push_back(std::move(*path));
      regions.push_back(region);
      from = to;
    }
    return LeadPath(std::move(subpaths), std::move(regions), std::vector<int>(order.begin(), order.end()));
  }

  /// Direct construction: subpaths[i] ends in goal_regions[i] (sizes equal, >= 1; each sub-path has at
  /// least one point, all finite). `order` (optional) names the goal, in the planner's numbering, that
  /// each sub-path leads to; empty when unknown. Throws InvalidArgument otherwise.
  LeadPath(std::vector<std::vector<Vec2>> subpaths, std::vector<Region> goal_regions,
           std::vector<int> order = {})
      : subpaths_(std::move(subpaths)), regions_(std::move(goal_regions)), order_(std::move(order)) {
    if (subpaths_.empty()) throw InvalidArgument("lead path: needs at least one sub-path");
    if (subpaths_.size() != regions_.size())
      throw InvalidArgument("lead path: " + std::to_string(subpaths_.size()) + " sub-paths but " +
                            std::to_string(regions_.size()) + " goal regions");
    if (!order_.empty() && order_.size() != subpaths_.size())
      throw InvalidArgument("lead path: an order of " + std::to_string(order_.size()) + " goals for " +
                            std::to_string(subpaths_.size()) + " sub-paths");
    for (std::size_t i = 0; i < subpaths_.size(); ++i) {
      if (subpaths_[i].empty())
        throw InvalidArgument("lead path: sub-path " + std::to_string(i) + " is empty");
      for (const auto& p : subpaths_[i])
        if (!p.allFinite())
          throw InvalidArgument("lead path: sub-path " + std::to_string(i) + " has a non-finite point");
      if (!regions_[i].center.allFinite() || !(regions_[i].radius >= 0.0))
        throw InvalidArgument("lead path: goal region " + std::to_string(i) + " is invalid");
    }
    build_primitives();
    build_grid();
  }

  /// 2n - 1 (Alg. 3 line 4).
  int num_layers() const noexcept { return static_cast<int>(2 * subpaths_.size() - 1); }
  /// True for the odd layers, which are goal regions.
  static bool is_goal_layer(int layer) noexcept { return layer % 2 == 1; }
  /// The index (in visiting order) of the goal whose region is `layer`, or whose sub-path ends there.
  static int goal_of_layer(int layer) noexcept { return layer / 2; }

  /// Distance from p to the whole lead path (the union of the sub-path polylines), exact.
  double distance(const Vec2& p) const noexcept { return query(p).second; }

  /// Alg. 6: argmin over layers of dist(p, GP_l); goal layers' geometry is their region; ties -> lower layer.
  int assign_layer(const Vec2& p) const noexcept { return query(p).first; }

  /// Alg. 6 restricted to the layers lo..hi (clamped to the valid ones): the nearest of them and its
  /// distance, ties -> lower layer; {lo, inf} for an empty range. Measures each layer of the range
  /// (for the rare point whose nearest layer is not one its parent may connect to).
  std::pair<int, double> nearest_layer_among(const Vec2& p, int lo, int hi) const noexcept {
    lo = std::max(lo, 0);
    hi = std::min(hi, num_layers() - 1);
    std::pair<int, double> best{lo, kInf};
    for (int l = lo; l <= hi; ++l) {
      const double d = layer_distance(p, l);
      if (d < best.second) best = {l, d};
    }
    return best;
  }

  /// assign_layer(p) and distance(p) in one grid look-up.
  std::pair<int, double> assign_layer_and_distance(const Vec2& p) const noexcept { return query(p); }

  /// Reference: the same result computed by checking every primitive (tests and benchmarks).
  std::pair<int, double> assign_layer_and_distance_exhaustive(const Vec2& p) const noexcept {
    return evaluate(p, all_.data(), all_.data() + all_.size());
  }

  /// Distance from p to one layer's geometry (its polyline, or its goal region).
  double layer_distance(const Vec2& p, int layer) const noexcept {
    const auto& r = layer_prims_[static_cast<std::size_t>(layer)];
    double best = kInf;
    for (std::uint32_t k = r.first; k < r.second; ++k) best = std::min(best, prims_[k].distance(p));
    return best;
  }

  /// Alg. 5: layer L uniform in [0, num_layers), then a point uniform by area within s_r of layer L's
  /// geometry (sub-path: union of segment capsules; goal: region dilated by s_r). Returns L.
  int sample(Rng& rng, double s_r, Vec2& out) const noexcept {
    const int layer = static_cast<int>(rng.uniform_int(0, num_layers() - 1));
    sample_in_layer(rng, layer, s_r, out);
    return layer;
  }

  /// A point uniform by area within s_r of one layer's geometry (s_r = 0: on it, uniform by length/area).
  void sample_in_layer(Rng& rng, int layer, double s_r, Vec2& out) const noexcept {
    s_r = std::max(0.0, s_r);
    const auto& range = layer_prims_[static_cast<std::size_t>(layer)];
    if (is_goal_layer(layer)) {
      sample_region(rng, prims_[range.first], s_r, out);
      return;
    }
    const double len = layer_length_[static_cast<std::size_t>(layer)];
    if (s_r == 0.0) {  // on the polyline, uniform by length (a zero-length sub-path: its point)
      double u = rng.uniform(0.0, len);
      for (std::uint32_t k = range.first; k < range.second; ++k) {
        const auto& s = prims_[k];
        const double l = seg_len_[k];
        if (u <= l || k + 1 == range.second) {
          out = s.a + (l > 0 ? std::min(1.0, u / l) : 0.0) * s.d;
          return;
        }
        u -= l;
      }
    }
    const auto count = static_cast<double>(range.second - range.first);
    const double disc = std::numbers::pi * s_r * s_r;
    const double total = count * disc + 2.0 * s_r * len;
    for (;;) {
      // Capsule k with probability proportional to its area pi s_r^2 + 2 s_r |seg_k|.
      double u = rng.uniform(0.0, total);
      std::uint32_t k = range.first;
      for (; k + 1 < range.second; ++k) {
        const double area = disc + 2.0 * s_r * seg_len_[k];
        if (u < area) break;
        u -= area;
      }
      const auto& s = prims_[k];
      const double l = seg_len_[k];
      const double rect = 2.0 * s_r * l;
      if (rng.uniform(0.0, rect + disc) < rect) {
        const Vec2 dir = s.d / l;
        const Vec2 nrm(-dir.y(), dir.x());
        out = s.a + rng.uniform01() * s.d + rng.uniform(-s_r, s_r) * nrm;
      } else {
        // Uniform in a disc of radius s_r; the half facing along the segment goes to its end, the other to
        // its start: together the two half-discs of the capsule.
        Vec2 q;
        do {
          q = Vec2(rng.uniform(-s_r, s_r), rng.uniform(-s_r, s_r));
        } while (q.squaredNorm() > s_r * s_r);
        out = (l > 0 && q.dot(s.d) > 0.0) ? Vec2(s.a + s.d + q) : Vec2(s.a + q);
      }
      // Accept with probability 1 / (number of this layer's capsules containing the point): the union is
      // then sampled uniformly.
      int c = 0;
      for (std::uint32_t j = range.first; j < range.second; ++j) c += prims_[j].distance(out) <= s_r ? 1 : 0;
      if (c <= 1 || rng.uniform01() * c < 1.0) return;
    }
  }

  /// Total length of the sub-paths (m).
  double length() const noexcept { return total_length_; }
  /// The sub-path polylines, in visiting order.
  const std::vector<std::vector<Vec2>>& subpaths() const noexcept { return subpaths_; }
  /// The goal regions, in visiting order (regions[i] is where sub-path i ends).
  const std::vector<Region>& goal_regions() const noexcept { return regions_; }
  /// The goal (planner numbering) of each sub-path, in visiting order; empty when not known.
  const std::vector<int>& order() const noexcept { return order_; }
  /// All sub-paths joined into one polyline (shared joints once).
  std::vector<Vec2> polyline() const {
    std::vector<Vec2> out;
    for (const auto& sp : subpaths_)
      for (const auto& p : sp)
        if (out.empty() || (out.back() - p).squaredNorm() > 0.0) out.push_back(p);
    return out;
  }
  /// Time at each goal centre when driving the lead path at `speed` (m/s) from t = 0.
  std::vector<double> arrival_times(double speed) const {
    std::vector<double> t;
    double s = 0.0;
    for (std::size_t i = 0; i < subpaths_.size(); ++i) {
      s += layer_length_[2 * i];
      t.push_back(s / speed);
    }
    return t;
  }

  /// Grid resolution used by the queries (cells along x and y); for benchmarks and tests.
  std::pair<int, int> grid_size() const noexcept { return {nx_, ny_}; }
  /// Mean number of primitives a grid query evaluates; for benchmarks and tests.
  double mean_candidates() const noexcept {
    return cells_.empty() ? 0.0 : static_cast<double>(cand_.size()) / static_cast<double>(cells_.size() - 1);
  }

 private:
  using Prim = detail::LeadPrimitive;

  void build_primitives() {
    const std::size_t n = subpaths_.size();
    layer_prims_.resize(2 * n - 1);
    layer_length_.assign(2 * n - 1, 0.0);
    total_length_ = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& sp = subpaths_[i];
      const auto begin = static_cast<std::uint32_t>(prims_.size());
      const int layer = static_cast<int>(2 * i);
      auto add_segment = [&](const Vec2& a, const Vec2& b) {
        Prim s;
        s.kind = Prim::Kind::Segment;
        s.layer = layer;
        s.a = a;
        s.d = b - a;
        const double l2 = s.d.squaredNorm();
        s.inv_len2 = l2 > 0 ? 1.0 / l2 : 0.0;
        prims_.push_back(s);
        seg_len_.push_back(std::sqrt(l2));
        layer_length_[2 * i] += seg_len_.back();
      };
      for (std::size_t k = 1; k < sp.size(); ++k)
        if ((sp[k] - sp[k - 1]).squaredNorm() > 0.0) add_segment(sp[k - 1], sp[k]);
      if (prims_.size() == begin) add_segment(sp[0], sp[0]);  // a single point, or all points equal
      layer_prims_[2 * i] = {begin, static_cast<std::uint32_t>(prims_.size())};
      total_length_ += layer_length_[2 * i];
      if (i + 1 < n) {
        const auto rb = static_cast<std::uint32_t>(prims_.size());
        const Region& g = regions_[i];
        Prim r;
        r.layer = layer + 1;
        // A polygon's layer is its bounding box: a superset, so the band and the layers are never
        // narrower than the polygon's (the goal test itself uses the polygon, Region::contains).
        if (g.kind == Region::Kind::Circle) {
          r.kind = Prim::Kind::Circle;
          r.a = g.center;
          r.radius = g.radius;
        } else {
          r.kind = Prim::Kind::Box;
          r.a = g.min;
          r.d = g.max;
        }
        prims_.push_back(r);
        seg_len_.push_back(0.0);
        layer_prims_[2 * i + 1] = {rb, rb + 1};
      }
    }
    all_.resize(prims_.size());
    for (std::size_t k = 0; k < prims_.size(); ++k) all_[k] = static_cast<std::uint32_t>(k);
  }

  void build_grid() {
    Vec2 lo = prims_[0].a;
    Vec2 hi = prims_[0].a;
    for (const auto& p : prims_) {
      if (p.kind == Prim::Kind::Segment) {
        lo = lo.cwiseMin(p.a).cwiseMin(p.a + p.d);
        hi = hi.cwiseMax(p.a).cwiseMax(p.a + p.d);
      } else if (p.kind == Prim::Kind::Circle) {
        lo = lo.cwiseMin(Vec2(p.a.array() - p.radius));
        hi = hi.cwiseMax(Vec2(p.a.array() + p.radius));
      } else {
        lo = lo.cwiseMin(p.a);
        hi = hi.cwiseMax(p.d);
      }
    }
    const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-3});
    // Pad: the planner asks about points within r_prop (about a metre) of the path; farther ones use the
    // exhaustive loop, which is still exact.
    const double pad = std::max(2.0, 0.25 * extent);
    lo.array() -= pad;
    hi.array() += pad;
    constexpr int kMaxCells = 128;
    h_ = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / kMaxCells;
    nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / h_)));
    ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / h_)));
    origin_ = lo;
    inv_h_ = 1.0 / h_;
    const double eps = 1e-9 * (extent + 2 * pad);
    cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    std::vector<double> lb(prims_.size());
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const Vec2 clo(origin_.x() + ix * h_, origin_.y() + iy * h_);
        const Vec2 chi(clo.x() + h_, clo.y() + h_);
        double ub_seg = kInf;
        double ub_all = kInf;
        for (std::size_t k = 0; k < prims_.size(); ++k) {
          lb[k] = prims_[k].box_lower_bound(clo, chi);
          const double ub = prims_[k].box_upper_bound(clo, chi);
          ub_all = std::min(ub_all, ub);
          if (prims_[k].kind == Prim::Kind::Segment) ub_seg = std::min(ub_seg, ub);
        }
        for (std::size_t k = 0; k < prims_.size(); ++k) {
          const bool seg = prims_[k].kind == Prim::Kind::Segment;
          if (lb[k] <= ub_all + eps || (seg && lb[k] <= ub_seg + eps))
            cand_.push_back(static_cast<std::uint32_t>(k));
        }
        cells_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix) +
               1] = static_cast<std::uint32_t>(cand_.size());
      }
    cand_.shrink_to_fit();
  }

  std::pair<int, double> evaluate(const Vec2& p, const std::uint32_t* begin,
                                  const std::uint32_t* end) const noexcept {
    // Squared distances: the same order as distances, and sqrt(min) == min(sqrt) exactly.
    double best_seg = kInf;
    double best = kInf;
    int layer = 0;
    for (const std::uint32_t* it = begin; it != end; ++it) {
      const Prim& pr = prims_[*it];
      const double d = pr.distance_sq(p);
      if (d < best || (d == best && pr.layer < layer)) {
        best = d;
        layer = pr.layer;
      }
      if (pr.kind == Prim::Kind::Segment && d < best_seg) best_seg = d;
    }
    return {layer, std::sqrt(best_seg)};
  }

  std::pair<int, double> query(const Vec2& p) const noexcept {
    const double fx = (p.x() - origin_.x()) * inv_h_;
    const double fy = (p.y() - origin_.y()) * inv_h_;
    if (fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(nx_) && fy < static_cast<double>(ny_)) {
      const auto c = static_cast<std::size_t>(static_cast<int>(fy)) * static_cast<std::size_t>(nx_) +
                     static_cast<std::size_t>(static_cast<int>(fx));
      return evaluate(p, cand_.data() + cells_[c], cand_.data() + cells_[c + 1]);
    }
    return evaluate(p, all_.data(), all_.data() + all_.size());
  }

  static void sample_region(Rng& rng, const Prim& r, double s_r, Vec2& out) noexcept {
    if (r.kind == Prim::Kind::Circle) {
      const double R = r.radius + s_r;
      const double rho = R * std::sqrt(rng.uniform01());
      const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      out = r.a + Vec2(rho * std::cos(phi), rho * std::sin(phi));
      return;
    }
    // Box dilated by s_r: rejection from its bounding box (acceptance >= pi/4).
    for (;;) {
      out = Vec2(rng.uniform(r.a.x() - s_r, r.d.x() + s_r), rng.uniform(r.a.y() - s_r, r.d.y() + s_r));
      if (r.distance(out) <= s_r) return;
    }
  }

  std::vector<std::vector<Vec2>> subpaths_;
  std::vector<Region> regions_;
  std::vector<int> order_;
  std::vector<Prim> prims_;
  std::vector<double> seg_len_;                                       // per primitive (0 for regions)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> layer_prims_;  // [begin, end) per layer
  std::vector<double> layer_length_;
  double total_length_ = 0.0;
  std::vector<std::uint32_t> all_;
  // Grid.
  Vec2 origin_ = Vec2::Zero();
  double h_ = 1.0;
  double inv_h_ = 1.0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::uint32_t> cells_;  // prefix offsets into cand_, size nx*ny + 1
  std::vector<std::uint32_t> cand_;
};

}  // namespace lgsst::geometric
