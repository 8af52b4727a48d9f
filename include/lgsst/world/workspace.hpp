#pragma once
/// \file The workspace of the problem statement: a rectangle W = [lo, hi] with obstacles O; a robot of
/// radius r is collision-free at p when its disc stays inside W and keeps a distance > r from every obstacle.

#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/world/obstacle_grid.hpp>
#include <lgsst/world/occupancy_grid.hpp>
#include <lgsst/world/shapes.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace lgsst::world {

namespace detail {

inline std::string fmt_point(const Vec2& p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

inline bool finite(const Vec2& p) noexcept {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

/// One polygon edge prepared for fast point distance: start a, direction d = b - a, 1 / |d|^2.
struct Edge {
  Vec2 a;
  Vec2 d;
  double inv_len2;
};

/// Squared distance from p to a prepared edge.
inline double edge_distance_sq(const Edge& e, const Vec2& p) noexcept {
  const double px = p.x() - e.a.x();
  const double py = p.y() - e.a.y();
  double t = (px * e.d.x() + py * e.d.y()) * e.inv_len2;
  t = std::clamp(t, 0.0, 1.0);
  const double qx = px - t * e.d.x();
  const double qy = py - t * e.d.y();
  return qx * qx + qy * qy;
}

/// An obstacle laid out for the per-sample collision check: kind, bounding box inflated by the robot
/// radius (anything strictly outside it is farther than r), and the exact data of the shape.
struct Prepared {
  enum class Kind : std::uint8_t { Box, Circle, Polygon };
  Kind kind = Kind::Box;
  Vec2 lo = Vec2::Zero();  ///< shape bounding box
  Vec2 hi = Vec2::Zero();
  Vec2 ilo = Vec2::Zero();  ///< bounding box inflated by the robot radius
  Vec2 ihi = Vec2::Zero();
  Vec2 center = Vec2::Zero();  ///< circle centre
  double radius = 0.0;         ///< circle radius
  double reach_sq = 0.0;       ///< circle: (radius + robot radius)^2
  std::size_t edge_begin = 0;  ///< polygon edges in Workspace::edges_
  std::size_t edge_end = 0;
};

}  // namespace detail

/// The planar workspace: bounds, obstacle shapes and a robot radius, with exact collision queries.
class Workspace {
 public:
  /// Workspace [lo, hi] for a robot disc of radius robot_radius; throws InvalidArgument on NaN,
  /// infinite or reversed bounds (lo must be < hi in both axes) or a negative radius.
  Workspace(Vec2 lo, Vec2 hi, double robot_radius = 0.0)
      : lo_(std::move(lo)), hi_(std::move(hi)), r_(robot_radius) {
    if (!detail::finite(lo_) || !detail::finite(hi_))
      throw InvalidArgument("workspace bounds must be finite, got lo = " + detail::fmt_point(lo_) +
                            ", hi = " + detail::fmt_point(hi_));
    if (!(lo_.x() < hi_.x()))
      throw InvalidArgument("workspace x bounds must satisfy lo < hi, got [" + format_number(lo_.x()) + ", " +
                            format_number(hi_.x()) + "]");
    if (!(lo_.y() < hi_.y()))
      throw InvalidArgument("workspace y bounds must satisfy lo < hi, got [" + format_number(lo_.y()) + ", " +
                            format_number(hi_.y()) + "]");
    if (!std::isfinite(r_) || r_ < 0.0)
      throw InvalidArgument("robot radius must be finite and >= 0, got " + format_number(r_));
    r2_ = r_ * r_;
    grid_.reset(lo_, hi_, 0);
  }

  /// Add an obstacle; throws InvalidArgument for a non-finite value, a box with min >= max, a circle with
  /// radius <= 0, a polygon with fewer than 3 points, repeated consecutive vertices, zero area or
  /// self-intersections.
  void add(Shape s) {
    detail::Prepared p;
    const std::string where = "obstacle " + std::to_string(shapes_.size()) + ": ";
    if (const auto* b = std::get_if<Box>(&s)) {
      if (!detail::finite(b->min) || !detail::finite(b->max))
        throw InvalidArgument(where + "box corners must be finite, got min = " + detail::fmt_point(b->min) +
                              ", max = " + detail::fmt_point(b->max));
      if (!(b->min.x() < b->max.x()) || !(b->min.y() < b->max.y()))
        throw InvalidArgument(where + "box needs min < max in both axes, got min = " +
                              detail::fmt_point(b->min) + ", max = " + detail::fmt_point(b->max));
      p.kind = detail::Prepared::Kind::Box;
      p.lo = b->min;
      p.hi = b->max;
    } else if (const auto* c = std::get_if<Circle>(&s)) {
      if (!detail::finite(c->center))
        throw InvalidArgument(where + "circle centre must be finite, got " + detail::fmt_point(c->center));
      if (!std::isfinite(c->radius) || !(c->radius > 0.0))
        throw InvalidArgument(where + "circle radius must be finite and > 0, got " +
                              format_number(c->radius));
      p.kind = detail::Prepared::Kind::Circle;
      p.center = c->center;
      p.radius = c->radius;
      p.reach_sq = (c->radius + r_) * (c->radius + r_);
      p.lo = c->center.array() - c->radius;
      p.hi = c->center.array() + c->radius;
    } else {
      const auto& pts = std::get<Polygon>(s).points;
      validate_polygon(pts, where);
      p.kind = detail::Prepared::Kind::Polygon;
      p.lo = pts[0];
      p.hi = pts[0];
      p.edge_begin = edges_.size();
      for (std::size_t i = 0; i < pts.size(); ++i) {
        p.lo = p.lo.cwiseMin(pts[i]);
        p.hi = p.hi.cwiseMax(pts[i]);
        const Vec2 d = pts[(i + 1) % pts.size()] - pts[i];
        edges_.push_back({pts[i], d, 1.0 / d.squaredNorm()});
      }
      p.edge_end = edges_.size();
    }
    p.ilo = p.lo.array() - r_;
    p.ihi = p.hi.array() + r_;
    shapes_.push_back(std::move(s));
    prepared_.push_back(p);
    // Re-lay the grid whenever the count doubles (amortised O(1) per add), else register the new one.
    if (prepared_.size() >= 2 * grid_count_ && prepared_.size() >= detail::ObstacleGrid::kLinear) {
      grid_.reset(lo_, hi_, prepared_.size());
      for (std::size_t i = 0; i < prepared_.size(); ++i)
        grid_.insert(static_cast<std::uint32_t>(i), prepared_[i].ilo, prepared_[i].ihi);
      grid_count_ = prepared_.size();
    } else {
      grid_.insert(static_cast<std::uint32_t>(prepared_.size() - 1), p.ilo, p.ihi);
    }
  }

  /// Lower corner of the workspace rectangle.
  const Vec2& lo() const noexcept { return lo_; }
  /// Upper corner of the workspace rectangle.
  const Vec2& hi() const noexcept { return hi_; }
  /// Radius of the robot disc (obstacles and walls are inflated by it).
  double robot_radius() const noexcept { return r_; }
  /// The obstacles in the order they were added.
  const std::vector<Shape>& obstacles() const noexcept { return shapes_; }

  /// Adds an occupancy grid (FORMATS.md `workspace.map`): its non-free cells are obstacles as well. Cells
  /// are looked up where the grid lies; the workspace bounds normally are its extent. Replaces any earlier
  /// one.
  void set_map(std::shared_ptr<const OccupancyGrid> map) { map_ = std::move(map); }
  /// The occupancy grid, nullptr when there is none.
  const OccupancyGrid* map() const noexcept { return map_.get(); }

  /// p lies in [lo + r, hi - r]: the robot disc stays inside the walls (touching them is allowed).
  bool in_bounds(const Vec2& p) const noexcept {
    return p.x() >= lo_.x() + r_ && p.x() <= hi_.x() - r_ && p.y() >= lo_.y() + r_ && p.y() <= hi_.y() - r_;
  }

  /// in_bounds(p) and every obstacle is at distance > robot_radius (distance <= r is a collision).
  /// Called for every integration sample: only the obstacles listed in p's grid cell are tested (bounding-box
  /// reject, squared distances, no allocation); the same answer as valid_scan().
  bool valid(const Vec2& p) const noexcept {
    if (!in_bounds(p)) return false;  // also rejects NaN
    for (const std::uint32_t i : grid_.cell_of(p))
      if (point_hits(prepared_[i], p)) return false;
    return !(map_ && map_->hits(p, r_));
  }

  /// valid() by a linear scan of every obstacle (the reference the grid is tested against).
  bool valid_scan(const Vec2& p) const noexcept {
    if (!in_bounds(p)) return false;
    for (const auto& o : prepared_)
      if (point_hits(o, p)) return false;
    return !(map_ && map_->hits(p, r_));
  }

  /// Every point of the segment [a, b] is valid (exact: segment-shape distances, no sampling). Tests the
  /// obstacles of the grid cells along the segment; the same answer as segment_valid_scan().
  bool segment_valid(const Vec2& a, const Vec2& b) const noexcept {
    // The inflated bounds are convex, so both endpoints inside means the whole segment is.
    if (!in_bounds(a) || !in_bounds(b)) return false;
    const Vec2 slo = a.cwiseMin(b);
    const Vec2 shi = a.cwiseMax(b);
    const bool shapes_ok = grid_.nx() * grid_.ny() == 1
                               ? segment_valid_in(grid_.cell(0, 0), a, b, slo, shi)
                               : grid_.visit_segment(a, b, 0.0, [&](const std::vector<std::uint32_t>& cell) {
                                   return segment_valid_in(cell, a, b, slo, shi);
                                 });
    return shapes_ok && map_segment_valid(a, b);
  }

  /// segment_valid() by a linear scan of every obstacle.
  bool segment_valid_scan(const Vec2& a, const Vec2& b) const noexcept {
    if (!in_bounds(a) || !in_bounds(b)) return false;
    const Vec2 slo = a.cwiseMin(b);
    const Vec2 shi = a.cwiseMax(b);
    for (const auto& o : prepared_)
      if (segment_hits(o, a, b, slo, shi)) return false;
    return map_segment_valid(a, b);
  }

  /// Every point of [a, b] keeps clearance >= req from the walls and from every obstacle (distance to
  /// the shape minus robot_radius >= req); the obstacle part of the lead planner's edge test. Does not
  /// test segment_valid(). Same answer as segment_clear_scan().
  bool segment_clear(const Vec2& a, const Vec2& b, double req) const noexcept {
    if (!walls_clear(a, b, req)) return false;
    const double reach = req + r_;
    const Vec2 slo = a.cwiseMin(b).array() - reach;
    const Vec2 shi = a.cwiseMax(b).array() + reach;
    auto in = [&](const std::vector<std::uint32_t>& cell) {
      for (const std::uint32_t i : cell)
        if (!obstacle_clear(i, a, b, slo, shi, req)) return false;
      return true;
    };
    const bool shapes_ok = grid_.nx() * grid_.ny() == 1 ? in(grid_.cell(0, 0))
                                                        : grid_.visit_segment(a, b, std::max(req, 0.0), in);
    return shapes_ok && map_segment_clear(a, b, req);
  }

  /// segment_clear() by a linear scan of every obstacle.
  bool segment_clear_scan(const Vec2& a, const Vec2& b, double req) const noexcept {
    if (!walls_clear(a, b, req)) return false;
    const double reach = req + r_;
    const Vec2 slo = a.cwiseMin(b).array() - reach;
    const Vec2 shi = a.cwiseMax(b).array() + reach;
    for (std::size_t i = 0; i < prepared_.size(); ++i)
      if (!obstacle_clear(static_cast<std::uint32_t>(i), a, b, slo, shi, req)) return false;
    return map_segment_clear(a, b, req);
  }

  /// Signed margin: min over obstacles and the four walls of (distance - robot_radius).
  /// Negative means invalid; positive means valid (exactly 0 is a touch: invalid at an obstacle, valid at a
  /// wall). Searches the grid in rings of cells around p until no farther ring can hold a closer obstacle;
  /// the exact minimum, as clearance_scan(). With a map, the map's term is exact while it is <= 0 and a
  /// lower bound (from the distance transform, at most 2.2 cells low) beyond: the sign is always exact, the
  /// value always safe for "no collision within this distance".
  double clearance(const Vec2& p) const noexcept {
    const double c = shapes_clearance(p);
    // The map's distance is exact up to the robot radius (so the sign is), a lower bound beyond it.
    return map_ ? std::min(c, map_->distance(p, r_) - r_) : c;
  }

  /// valid(p) and clearance(p) >= req, exact also with a map (whose term clearance() only bounds from
  /// below beyond the robot radius): the lead planner's point test.
  bool point_clear(const Vec2& p, double req) const noexcept {
    if (!valid(p) || !(shapes_clearance(p) >= req)) return false;
    return !map_ || map_->distance(p, exact_need(req)) - r_ >= req;
  }

  /// clearance() by a linear scan of every obstacle.
  double clearance_scan(const Vec2& p) const noexcept {
    const double c = shapes_clearance_scan(p);
    return map_ ? std::min(c, map_->distance(p, r_) - r_) : c;
  }

  /// Batch check of an edge's samples: index of the first point that is not valid(), or -1 if all are.
  /// Elements must convert to `const Vec2&`.
  template <class Range>
  std::ptrdiff_t first_invalid(const Range& points) const {
    std::ptrdiff_t i = 0;
    for (const auto& p : points) {
      if (!valid(p)) return i;
      ++i;
    }
    return -1;
  }

  /// As first_invalid(points) with each element mapped to its workspace point by `to_point`
  /// (e.g. a lambda calling Dynamics::position on each state).
  template <class Range, class ToPoint>
  std::ptrdiff_t first_invalid(const Range& states, ToPoint&& to_point) const {
    std::ptrdiff_t i = 0;
    for (const auto& x : states) {
      if (!valid(to_point(x))) return i;
      ++i;
    }
    return -1;
  }

 private:
  double shapes_clearance(const Vec2& p) const noexcept {
    double best = wall_distance(p);
    // Outside the walls (or NaN): no obstacle can lower the (negative) wall term; NaN keeps the scan's value.
    // Few obstacles (one cell): the scan is cheaper than the ring walk (about 330 instructions a call
    // on experiment 2's single obstacle; docs/benchmarks.md); the same value either way.
    if (!(best >= 0.0) || !p.allFinite() || prepared_.size() < detail::ObstacleGrid::kLinear)
      return shapes_clearance_scan(p);
    const double side = grid_.min_side();
    auto scan = [&](const std::vector<std::uint32_t>& cell) {
      for (const std::uint32_t i : cell) {
        const auto& o = prepared_[i];
        const double lb2 = detail::box_distance_sq(o.lo, o.hi, p);
        if (lb2 > prune_bound_sq(best)) continue;
        best = std::min(best, obstacle_distance(o, p, lb2));
      }
    };
    for (int k = 0;; ++k) {
      // Ring k lies at least (k - 1) cell sides away from p: once that is beyond best, stop.
      if (k >= 1 && (k - 1) * side * (1.0 - 1e-9) > best) break;
      if (!grid_.visit_ring(p, k, scan)) break;
    }
    return best - r_;
  }

  double shapes_clearance_scan(const Vec2& p) const noexcept {
    double best = wall_distance(p);
    for (const auto& o : prepared_) {
      // The bounding-box distance is a lower bound on the exact one: skip obstacles that cannot win.
      const double lb2 = detail::box_distance_sq(o.lo, o.hi, p);
      if (best >= 0.0 && lb2 > prune_bound_sq(best)) continue;  // the grid walk's bound: the same minimum
      best = std::min(best, obstacle_distance(o, p, lb2));
    }
    return best - r_;
  }

  /// A distance threshold just above robot_radius + req (rounding of "d - r < req" is absorbed).
  double exact_need(double req) const noexcept { return (req + r_) * (1.0 + 1e-12) + 1e-12; }

  bool map_segment_valid(const Vec2& a, const Vec2& b) const {
    return !(map_ && map_->segment_hits(a, b, r_, [&](double d) { return d <= r_; }));
  }

  bool map_segment_clear(const Vec2& a, const Vec2& b, double req) const {
    return !(map_ && map_->segment_hits(a, b, exact_need(req), [&](double d) { return d - r_ < req; }));
  }

  /// Distance from p to the nearest wall (negative outside the rectangle).
  double wall_distance(const Vec2& p) const noexcept {
    return std::min(std::min(p.x() - lo_.x(), hi_.x() - p.x()), std::min(p.y() - lo_.y(), hi_.y() - p.y()));
  }

  /// Distance to the walls from inside the rectangle is concave along a segment: its minimum is at an end.
  bool walls_clear(const Vec2& a, const Vec2& b, double req) const noexcept {
    for (const Vec2* p : {&a, &b})
      if (wall_distance(*p) - r_ < req) return false;
    return true;
  }

  /// Squared lower-bound distance beyond which an obstacle cannot lower `best`, widened by a relative
  /// 1e-9 so that rounding of a shape's exact distance below its box distance never drops the minimum.
  static double prune_bound_sq(double best) noexcept {
    const double b = best * (1.0 + 1e-9) + 1e-12;
    return b * b;
  }

  /// The robot at p collides with obstacle o (bounding-box reject first).
  bool point_hits(const detail::Prepared& o, const Vec2& p) const noexcept {
    if (p.x() < o.ilo.x() || p.x() > o.ihi.x() || p.y() < o.ilo.y() || p.y() > o.ihi.y()) return false;
    switch (o.kind) {
      case detail::Prepared::Kind::Box:
        return detail::box_distance_sq(o.lo, o.hi, p) <= r2_;
      case detail::Prepared::Kind::Circle:
        return (p - o.center).squaredNorm() <= o.reach_sq;
      case detail::Prepared::Kind::Polygon:
        return polygon_hit(o, p);
    }
    return false;
  }

  /// Some point of [a, b] (bounding box [slo, shi]) collides with obstacle o.
  bool segment_hits(const detail::Prepared& o, const Vec2& a, const Vec2& b, const Vec2& slo,
                    const Vec2& shi) const noexcept {
    if (shi.x() < o.ilo.x() || slo.x() > o.ihi.x() || shi.y() < o.ilo.y() || slo.y() > o.ihi.y())
      return false;
    switch (o.kind) {
      case detail::Prepared::Kind::Box:
        return detail::segment_box_distance(o.lo, o.hi, a, b) <= r_;
      case detail::Prepared::Kind::Circle:
        return point_segment_distance(o.center, a, b) <= o.radius + r_;
      case detail::Prepared::Kind::Polygon: {
        if (polygon_contains(o, a)) return true;
        for (std::size_t i = o.edge_begin; i < o.edge_end; ++i) {
          const auto& e = edges_[i];
          if (detail::segment_segment_distance(a, b, e.a, e.a + e.d) <= r_) return true;
        }
        return false;
      }
    }
    return false;
  }

  bool segment_valid_in(const std::vector<std::uint32_t>& cell, const Vec2& a, const Vec2& b, const Vec2& slo,
                        const Vec2& shi) const noexcept {
    for (const std::uint32_t i : cell)
      if (segment_hits(prepared_[i], a, b, slo, shi)) return false;
    return true;
  }

  /// Obstacle i keeps distance - robot_radius >= req from [a, b]; [slo, shi] is the segment's box widened
  /// by req + robot_radius (a shape box outside it is farther than that).
  bool obstacle_clear(std::uint32_t i, const Vec2& a, const Vec2& b, const Vec2& slo, const Vec2& shi,
                      double req) const {
    const auto& o = prepared_[i];
    if (shi.x() < o.lo.x() || slo.x() > o.hi.x() || shi.y() < o.lo.y() || slo.y() > o.hi.y()) return true;
    return !(world::distance(shapes_[i], a, b) - r_ < req);
  }

  /// Exact distance from p to obstacle o, given lb2 = squared distance to its bounding box.
  double obstacle_distance(const detail::Prepared& o, const Vec2& p, double lb2) const noexcept {
    switch (o.kind) {
      case detail::Prepared::Kind::Box:
        return std::sqrt(lb2);
      case detail::Prepared::Kind::Circle:
        return std::max(0.0, (p - o.center).norm() - o.radius);
      case detail::Prepared::Kind::Polygon: {
        if (polygon_contains(o, p)) return 0.0;
        double d2 = kInf;
        for (std::size_t i = o.edge_begin; i < o.edge_end; ++i)
          d2 = std::min(d2, detail::edge_distance_sq(edges_[i], p));
        return std::sqrt(d2);
      }
    }
    return 0.0;
  }

  /// Point-in-polygon by crossing number over the prepared edges.
  bool polygon_contains(const detail::Prepared& o, const Vec2& p) const noexcept {
    if (p.x() < o.lo.x() || p.x() > o.hi.x() || p.y() < o.lo.y() || p.y() > o.hi.y()) return false;
    bool inside = false;
    for (std::size_t i = o.edge_begin; i < o.edge_end; ++i) {
      const auto& e = edges_[i];
      const double ay = e.a.y();
      const double by = e.a.y() + e.d.y();
      if ((ay > p.y()) != (by > p.y())) {
        const double x = e.a.x() + (p.y() - ay) * e.d.x() / e.d.y();
        if (p.x() < x) inside = !inside;
      }
    }
    return inside;
  }

  /// distance(polygon, p) <= robot radius.
  bool polygon_hit(const detail::Prepared& o, const Vec2& p) const noexcept {
    for (std::size_t i = o.edge_begin; i < o.edge_end; ++i)
      if (detail::edge_distance_sq(edges_[i], p) <= r2_) return true;
    return polygon_contains(o, p);
  }

  static void validate_polygon(const std::vector<Vec2>& pts, const std::string& where) {
    const std::size_t n = pts.size();
    if (n < 3) throw InvalidArgument(where + "polygon needs at least 3 points, got " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      if (!detail::finite(pts[i]))
        throw InvalidArgument(where + "polygon point " + std::to_string(i) +
                              " is not finite: " + detail::fmt_point(pts[i]));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (pts[i] == pts[(i + 1) % n])
        throw InvalidArgument(where + "polygon points " + std::to_string(i) + " and " +
                              std::to_string((i + 1) % n) + " coincide at " + detail::fmt_point(pts[i]));
    }
    // Simple polygon: non-adjacent edges share no point; adjacent edges share only their common vertex
    // (they must not fold back onto each other).
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = pts[i];
      const Vec2& b = pts[(i + 1) % n];
      for (std::size_t j = i + 1; j < n; ++j) {
        const Vec2& c = pts[j];
        const Vec2& d = pts[(j + 1) % n];
        const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
        bool bad = false;
        if (adjacent) {
          // Shared vertex v; the edges overlap iff they are collinear and point the same way from v.
          const Vec2& v = (j == i + 1) ? b : a;
          const Vec2& p = (j == i + 1) ? a : b;
          const Vec2& q = (j == i + 1) ? d : c;
          bad = detail::cross(v, p, q) == 0.0 && (p - v).dot(q - v) > 0.0;
        } else {
          bad = detail::segments_intersect(a, b, c, d);
        }
        if (bad)
          throw InvalidArgument(where + "polygon is not simple: edge " + std::to_string(i) + " " +
                                detail::fmt_point(a) + "-" + detail::fmt_point(b) + " meets edge " +
                                std::to_string(j) + " " + detail::fmt_point(c) + "-" + detail::fmt_point(d));
      }
    }
    double area2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) area2 += detail::cross(Vec2::Zero(), pts[i], pts[(i + 1) % n]);
    if (area2 == 0.0) throw InvalidArgument(where + "polygon has zero area");
  }

  Vec2 lo_;
  Vec2 hi_;
  double r_ = 0.0;
  double r2_ = 0.0;
  std::vector<Shape> shapes_;
  std::vector<detail::Prepared> prepared_;
  std::vector<detail::Edge> edges_;
  detail::ObstacleGrid grid_;   ///< obstacles by cell (a single cell below ObstacleGrid::kLinear obstacles)
  std::size_t grid_count_ = 0;  ///< obstacle count when the grid was last laid out
  std::shared_ptr<const OccupancyGrid> map_;  ///< the occupancy grid, if any (shared by copies)
};

}  // namespace lgsst::world
