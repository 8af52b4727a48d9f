#pragma once
/// \file Obstacle shapes of the workspace (problem statement: the obstacle set O in the plane) and exact
/// Euclidean distances from points and segments to them.

#include <lgsst/core/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <variant>
#include <vector>

namespace lgsst::world {

/// Axis-aligned box [min, max] (closed set).
struct Box {
  Vec2 min;
  Vec2 max;
};

/// Closed disc of centre `center` and radius `radius`.
struct Circle {
  Vec2 center;
  double radius;
};

/// Closed simple polygon given by its vertices in order (either orientation, no repeated closing vertex).
struct Polygon {
  std::vector<Vec2> points;
};

/// Any obstacle shape.
using Shape = std::variant<Box, Circle, Polygon>;

namespace detail {

/// Twice the signed area of triangle (a, b, c): > 0 when c is left of a->b.
inline double cross(const Vec2& a, const Vec2& b, const Vec2& c) noexcept {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// True when q, known to be collinear with [a, b], lies within the segment's bounding box.
inline bool on_segment_bbox(const Vec2& a, const Vec2& b, const Vec2& q) noexcept {
  return std::min(a.x(), b.x()) <= q.x() && q.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= q.y() && q.y() <= std::max(a.y(), b.y());
}

inline int sign(double v) noexcept {
  return (v > 0.0) - (v < 0.0);
}

/// True when the closed segments [a, b] and [c, d] share at least one point (orientation tests).
inline bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) noexcept {
  const int o1 = sign(cross(a, b, c));
  const int o2 = sign(cross(a, b, d));
  const int o3 = sign(cross(c, d, a));
  const int o4 = sign(cross(c, d, b));
  // c, d on different sides of (or one on) line ab and vice versa: the lines meet inside both segments.
  if (o1 != o2 && o3 != o4) return true;
  // Remaining hits are collinear touches.
  if (o1 == 0 && on_segment_bbox(a, b, c)) return true;
  if (o2 == 0 && on_segment_bbox(a, b, d)) return true;
  if (o3 == 0 && on_segment_bbox(c, d, a)) return true;
  if (o4 == 0 && on_segment_bbox(c, d, b)) return true;
  return false;
}

/// Distance between the closed segments [a, b] and [c, d] (0 when they intersect).
inline double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) noexcept {
  if (segments_intersect(a, b, c, d)) return 0.0;
  // Disjoint segments: the closest pair always involves an endpoint of one of them.
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

/// Squared distance from p to the box (0 inside or on the boundary).
inline double box_distance_sq(const Vec2& lo, const Vec2& hi, const Vec2& p) noexcept {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return dx * dx + dy * dy;
}

/// True when the closed segment [a, b] meets the closed box [lo, hi] (Liang-Barsky clipping).
inline bool segment_intersects_box(const Vec2& lo, const Vec2& hi, const Vec2& a, const Vec2& b) noexcept {
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k];
    double tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Distance from segment [a, b] to the box [lo, hi] (0 when they meet).
inline double segment_box_distance(const Vec2& lo, const Vec2& hi, const Vec2& a, const Vec2& b) noexcept {
  if (segment_intersects_box(lo, hi, a, b)) return 0.0;
  // Disjoint convex sets: the closest pair is an endpoint to the box or a box corner to the segment.
  double d2 = std::min(box_distance_sq(lo, hi, a), box_distance_sq(lo, hi, b));
  double d = std::sqrt(d2);
  const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  for (const Vec2& c : corners) d = std::min(d, point_segment_distance(c, a, b));
  return d;
}

/// Crossing-number point-in-polygon test (half-open rule on y; boundary points may go either way,
/// callers combine it with the edge distance, which is 0 there).
inline bool point_in_polygon(const std::vector<Vec2>& pts, const Vec2& p) noexcept {
  bool inside = false;
  const std::size_t n = pts.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& vi = pts[i];
    const Vec2& vj = pts[j];
    if ((vi.y() > p.y()) != (vj.y() > p.y())) {
      const double x = vj.x() + (p.y() - vj.y()) * (vi.x() - vj.x()) / (vi.y() - vj.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace detail

/// Euclidean distance from p to the shape, 0 inside or on its boundary.
inline double distance(const Shape& s, const Vec2& p) {
  if (const auto* b = std::get_if<Box>(&s)) return std::sqrt(detail::box_distance_sq(b->min, b->max, p));
  if (const auto* c = std::get_if<Circle>(&s)) return std::max(0.0, (p - c->center).norm() - c->radius);
  const auto& pts = std::get<Polygon>(s).points;
  if (pts.empty()) return kInf;
  if (pts.size() >= 3 && detail::point_in_polygon(pts, p)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++)
    d = std::min(d, point_segment_distance(p, pts[j], pts[i]));
  return d;
}

/// Distance from the segment [a, b] to the shape (0 when they intersect or the segment lies inside).
inline double distance(const Shape& s, const Vec2& a, const Vec2& b) {
  if (const auto* bx = std::get_if<Box>(&s)) return detail::segment_box_distance(bx->min, bx->max, a, b);
  if (const auto* c = std::get_if<Circle>(&s))
    return std::max(0.0, point_segment_distance(c->center, a, b) - c->radius);
  const auto& pts = std::get<Polygon>(s).points;
  if (pts.empty()) return kInf;
  // A segment inside the polygon crosses no edge, so test one endpoint for containment.
  if (pts.size() >= 3 && detail::point_in_polygon(pts, a)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
    d = std::min(d, detail::segment_segment_distance(a, b, pts[j], pts[i]));
    if (d == 0.0) break;
  }
  return d;
}

}  // namespace lgsst::world
