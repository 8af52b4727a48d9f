#pragma once
/// \file Small plane geometry shared by every layer: points, goal regions, timed goals.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace lgsst {

using Vec2 = Eigen::Vector2d;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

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

/// A goal region in the workspace plane: a disc (`dist((x,y),c) <= r`) or an axis-aligned box.
struct Region {
  enum class Kind { Circle, Box };
  Kind kind = Kind::Circle;
  Vec2 center = Vec2::Zero();  ///< disc centre; for a box, the middle of min and max
  double radius = 0.0;         ///< disc radius (unused for a box)
  Vec2 min = Vec2::Zero();     ///< box lower corner (unused for a disc)
  Vec2 max = Vec2::Zero();     ///< box upper corner (unused for a disc)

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

  /// Euclidean distance from p to the region (0 inside).
  double distance(const Vec2& p) const noexcept {
    if (kind == Kind::Circle) return std::max(0.0, (p - center).norm() - radius);
    const double dx = std::max({min.x() - p.x(), 0.0, p.x() - max.x()});
    const double dy = std::max({min.y() - p.y(), 0.0, p.y() - max.y()});
    return std::hypot(dx, dy);
  }
  bool contains(const Vec2& p) const noexcept {
    if (kind == Kind::Circle) return (p - center).squaredNorm() <= radius * radius;
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// `r` grown by `m` metres on every side (a disc's radius, a box's corners).
inline Region grown(const Region& r, double m) {
  return r.kind == Region::Kind::Circle ? Region::circle(r.center, r.radius + m)
                                        : Region::box(r.min.array() - m, r.max.array() + m);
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
  int formula_node = -1;  ///< id of the `F` node in the parsed formula, -1 if not from a formula
  bool bounded() const noexcept { return std::isfinite(b); }
};

}  // namespace lgsst
