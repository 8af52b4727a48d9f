#pragma once
/// \file Small plane geometry shared by every layer: points, goal regions, timed goals.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace lgsst {

using Vec2 = Eigen::Vector2d;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Margin against rounding in a grid's window query whose coordinates, cell size and pad sum to
/// `scale` (magnitudes): a relative 1e-9, far above the rounding of the window's arithmetic and far
/// below a cell. The grids' cell functions are monotone and shared with insertion, so this margin
/// replaces a whole cell per side (ObstacleGrid::visit_segment, OccupancyGrid::scan_window).
inline double window_margin(double scale) noexcept {
  return 1e-9 * scale;
}

/// Wrap an angle to [-pi, pi).
inline double wrap_angle(double a) noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a < 0) a += two_pi;
  return a - std::numbers::pi;
}

/// Distance from p to the segment [a, b].
inline double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) noexcept {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

/// Most vertices of a convex polygon region (Region::polygon): a conjunction of at most this many
/// half-planes.
inline constexpr std::size_t kMaxPolygonVertices = 8;

/// z of the cross product of (b - a) and (p - a): > 0 when p is left of the line a -> b.
inline double cross(const Vec2& a, const Vec2& b, const Vec2& p) noexcept {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

/// A goal region in the workspace plane: a disc (`dist((x,y),c) <= r`), an axis-aligned box, or a
/// convex polygon (a conjunction of half-planes `a x + b y <= c`; beyond the paper).
struct Region {
  enum class Kind { Circle, Box, Polygon };
  Kind kind = Kind::Circle;
  Vec2 center = Vec2::Zero();  ///< disc centre; for a box, the middle of min and max
  double radius = 0.0;         ///< disc radius (unused for a box)
  Vec2 min = Vec2::Zero();     ///< box lower corner (unused for a disc)
  Vec2 max = Vec2::Zero();     ///< box upper corner (unused for a disc); for a polygon, its bounding box
  /// Polygon vertices, counter-clockwise, the first `vertex_count` of them (a fixed array: regions are
  /// copied with goals and must not allocate).
  std::array<Vec2, kMaxPolygonVertices> vertices = zeros();
  std::size_t vertex_count = 0;

  /// Eigen's vectors are not zeroed by value-initialisation: the unused vertices are.
  static std::array<Vec2, kMaxPolygonVertices> zeros() noexcept {
    std::array<Vec2, kMaxPolygonVertices> z;
    z.fill(Vec2::Zero());
    return z;
  }

  static Region circle(const Vec2& c, double r) {
    Region g;
    g.kind = Kind::Circle;
    g.center = c;
    g.radius = r;
    g.min = c.array() - r;
    g.max = c.array() + r;
    return g;
  }
  static Region box(const Vec2& lo, const Vec2& hi) {
    Region g;
    g.kind = Kind::Box;
    g.min = lo;
    g.max = hi;
    g.center = 0.5 * (lo + hi);
    g.radius = 0.5 * (hi - lo).minCoeff();
    return g;
  }

  /// A convex polygon from its vertices, counter-clockwise (3 to kMaxPolygonVertices, none repeated):
  /// centre the vertices' mean (inside: convex), radius the distance from it to the nearest edge,
  /// min/max the bounding box.
  static Region polygon(std::span<const Vec2> ccw) {
    Region g;
    g.kind = Kind::Polygon;
    g.vertex_count = std::min(ccw.size(), kMaxPolygonVertices);
    Vec2 sum = Vec2::Zero();
    g.min = Vec2::Constant(kInf);
    g.max = Vec2::Constant(-kInf);
    for (std::size_t i = 0; i < g.vertex_count; ++i) {
      g.vertices[i] = ccw[i];
      sum += ccw[i];
      g.min = g.min.cwiseMin(ccw[i]);
      g.max = g.max.cwiseMax(ccw[i]);
    }
    g.center = sum / static_cast<double>(std::max<std::size_t>(g.vertex_count, 1));
    g.radius = kInf;
    for (std::size_t i = 0; i < g.vertex_count; ++i)
      g.radius = std::min(
          g.radius, point_segment_distance(g.center, g.vertices[i], g.vertices[(i + 1) % g.vertex_count]));
    if (!std::isfinite(g.radius)) g.radius = 0.0;
    return g;
  }
  std::span<const Vec2> polygon_vertices() const noexcept {
    return std::span<const Vec2>(vertices.data(), vertex_count);
  }

  /// Euclidean distance from p to the region (0 inside).
  double distance(const Vec2& p) const noexcept {
    if (kind == Kind::Circle) return std::max(0.0, (p - center).norm() - radius);
    if (kind == Kind::Polygon) {
      if (contains(p)) return 0.0;
      double d = kInf;
      for (std::size_t i = 0; i < vertex_count; ++i)
        d = std::min(d, point_segment_distance(p, vertices[i], vertices[(i + 1) % vertex_count]));
      return d;
    }
    const double dx = std::max({min.x() - p.x(), 0.0, p.x() - max.x()});
    const double dy = std::max({min.y() - p.y(), 0.0, p.y() - max.y()});
    return std::hypot(dx, dy);
  }
  bool contains(const Vec2& p) const noexcept {
    if (kind == Kind::Circle) return (p - center).squaredNorm() <= radius * radius;
    if (kind == Kind::Polygon) {
      for (std::size_t i = 0; i < vertex_count; ++i)
        if (cross(vertices[i], vertices[(i + 1) % vertex_count], p) < 0) return false;
      return vertex_count >= 3;
    }
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// `r` grown by `m` metres on every side (a disc's radius, a box's corners; a polygon's edges moved out
/// by m, the new vertices where consecutive moved edges meet: a superset of the points within m).
inline Region grown(const Region& r, double m) {
  if (r.kind == Region::Kind::Circle) return Region::circle(r.center, r.radius + m);
  if (r.kind == Region::Kind::Box) return Region::box(r.min.array() - m, r.max.array() + m);
  const std::size_t n = r.vertex_count;
  std::array<Vec2, kMaxPolygonVertices> out = Region::zeros();
  for (std::size_t i = 0; i < n; ++i) {
    // Vertex i is where edge (i-1, i) and edge (i, i+1), each moved out by m, meet.
    const Vec2 p = r.vertices[(i + n - 1) % n], q = r.vertices[i], s = r.vertices[(i + 1) % n];
    const Vec2 e1 = (q - p).normalized(), e2 = (s - q).normalized();
    const Vec2 n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward normals (counter-clockwise)
    const double c = 1.0 + n1.dot(n2);
    out[i] = c > 1e-9 ? Vec2(q + m * (n1 + n2) / c) : Vec2(q + m * n1);
  }
  return Region::polygon(std::span<const Vec2>(out.data(), n));
}

/// A region the robot must stay out of during [a, b] only: a time-varying keep-out `G[a,b] !R`
/// (beyond the paper; b = +inf for ever after a).
struct TimedRegion {
  Region region;
  double a = 0.0;
  double b = kInf;
};

/// One conjunct `F[a,b](x in region)` of the paper's fragment (Eq. fragment); b = +inf when unbounded.
struct TimedGoal {
  Region region;
  double a = 0.0;
  double b = kInf;
  int formula_node = -1;  ///< id of the `F` node in the parsed formula, -1 if not from a formula (or from a
                          ///< branch of a task-level disjunction: TaskWorld::branches)
  /// The trajectory ends in it (a patrol to the end, `G F R`, task/templates.hpp): a tree counts it met
  /// only once every other goal is (kinodynamic::LayeredSst), and CandidatePlans visits it last.
  bool last = false;
  bool bounded() const noexcept { return std::isfinite(b); }
};

}  // namespace lgsst
