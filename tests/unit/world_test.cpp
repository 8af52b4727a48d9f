#include <lgsst/core/error.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/world/detail/cells.hpp>
#include <lgsst/world/world.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "catch.hpp"

using lgsst::Rng;
using lgsst::Vec2;
using namespace lgsst::world;

namespace {

constexpr double kPi = std::numbers::pi;

/// Winding number by summed turning angles: a different algorithm from the library's crossing number.
bool inside_by_winding(const std::vector<Vec2>& pts, const Vec2& p) {
  double total = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i] - p;
    const Vec2 b = pts[(i + 1) % pts.size()] - p;
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return std::abs(total) > kPi;  // +-2 pi inside, 0 outside
}

/// Boundary of a shape sampled with spacing <= h.
std::vector<Vec2> boundary_samples(const Shape& s, double h) {
  std::vector<Vec2> out;
  auto polyline = [&](const std::vector<Vec2>& pts) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2 a = pts[i];
      const Vec2 b = pts[(i + 1) % pts.size()];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
      for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
    }
  };
  if (const auto* b = std::get_if<Box>(&s)) {
    polyline({b->min, Vec2(b->max.x(), b->min.y()), b->max, Vec2(b->min.x(), b->max.y())});
  } else if (const auto* c = std::get_if<Circle>(&s)) {
    const int n = static_cast<int>(std::ceil(2 * kPi * c->radius / h)) + 8;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * kPi * k / n;
      out.push_back(c->center + c->radius * Vec2(std::cos(t), std::sin(t)));
    }
  } else {
    polyline(std::get<Polygon>(s).points);
  }
  return out;
}

/// Oracle inside test per shape kind (winding number for polygons).
bool inside_oracle(const Shape& s, const Vec2& p) {
  if (const auto* b = std::get_if<Box>(&s))
    return p.x() >= b->min.x() && p.x() <= b->max.x() && p.y() >= b->min.y() && p.y() <= b->max.y();
  if (const auto* c = std::get_if<Circle>(&s)) return (p - c->center).norm() <= c->radius;
  return inside_by_winding(std::get<Polygon>(s).points, p);
}

double distance_oracle(const Shape& s, const std::vector<Vec2>& boundary, const Vec2& p) {
  if (inside_oracle(s, p)) return 0.0;
  double d = lgsst::kInf;
  for (const auto& q : boundary) d = std::min(d, (q - p).norm());
  return d;
}

/// A random simple polygon: star-shaped around a centre (sorted angles), often non-convex.
Polygon random_star(Rng& rng, const Vec2& c, double rmax) {
  const int n = static_cast<int>(rng.uniform_int(3, 12));
  std::vector<double> ang;
  for (int i = 0; i < n; ++i) ang.push_back(rng.uniform(0, 2 * kPi));
  std::sort(ang.begin(), ang.end());
  // Avoid near-duplicate angles (they make slivers that are simple but numerically nasty).
  for (int i = 1; i < n; ++i) ang[i] = std::max(ang[i], ang[i - 1] + 0.05);
  Polygon poly;
  for (double a : ang) {
    if (a >= ang[0] + 2 * kPi - 0.05) break;
    const double r = rng.uniform(0.2 * rmax, rmax);
    poly.points.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  if (poly.points.size() < 3) return Polygon{{c, c + Vec2(rmax, 0), c + Vec2(0, rmax)}};
  if (rng.bernoulli(0.5)) std::reverse(poly.points.begin(), poly.points.end());  // both orientations
  return poly;
}

Shape random_shape(Rng& rng) {
  const Vec2 c(rng.uniform(1, 9), rng.uniform(1, 9));
  switch (rng.uniform_int(0, 2)) {
    case 0: {
      const Vec2 h(rng.uniform(0.1, 1.5), rng.uniform(0.1, 1.5));
      return Box{c - h, c + h};
    }
    case 1:
      return Circle{c, rng.uniform(0.1, 1.5)};
    default:
      return random_star(rng, c, rng.uniform(0.3, 2.0));
  }
}

Vec2 random_point(Rng& rng) {
  return Vec2(rng.uniform(-1, 11), rng.uniform(-1, 11));
}

}  // namespace

TEST_CASE("shape distances: hand-worked cases", "[world]") {
  const Shape box = Box{Vec2(0, 0), Vec2(2, 1)};
  CHECK(distance(box, Vec2(3, 2)) == Approx(std::sqrt(2.0)));
  CHECK(distance(box, Vec2(1, 0.5)) == 0.0);
  CHECK(distance(box, Vec2(2, 0.5)) == 0.0);  // on the boundary
  CHECK(distance(box, Vec2(1, -3)) == Approx(3.0));
  const Shape disc = Circle{Vec2(0, 0), 1.0};
  CHECK(distance(disc, Vec2(3, 4)) == Approx(4.0));
  CHECK(distance(disc, Vec2(0.5, 0)) == 0.0);
  // An L-shaped (non-convex) polygon: the notch point (1.5, 1.5) is outside.
  const Shape ell = Polygon{{Vec2(0, 0), Vec2(2, 0), Vec2(2, 1), Vec2(1, 1), Vec2(1, 2), Vec2(0, 2)}};
  CHECK(distance(ell, Vec2(0.5, 0.5)) == 0.0);
  CHECK(distance(ell, Vec2(1.5, 1.5)) == Approx(0.5));
  CHECK(distance(ell, Vec2(3, 0.5)) == Approx(1.0));
  CHECK(distance(ell, Vec2(1, 1)) == 0.0);  // reflex vertex

  // Segments.
  CHECK(distance(box, Vec2(-1, 0.5), Vec2(3, 0.5)) == 0.0);      // crosses through
  CHECK(distance(box, Vec2(0.5, 0.2), Vec2(1.5, 0.8)) == 0.0);   // inside
  CHECK(distance(box, Vec2(-1, 2), Vec2(3, 2)) == Approx(1.0));  // parallel above
  CHECK(distance(box, Vec2(3, -1), Vec2(4, 3)) ==
        Approx(5.0 / std::sqrt(17.0)));  // corner (2, 0) to the segment
  CHECK(distance(box, Vec2(2.5, 2), Vec2(3.5, 1)) ==
        Approx(1.5 / std::sqrt(2.0)));  // corner (2, 1) to the interior
  CHECK(distance(disc, Vec2(-2, 2), Vec2(2, 2)) == Approx(1.0));
  CHECK(distance(disc, Vec2(-2, 0.5), Vec2(2, 0.5)) == 0.0);
  CHECK(distance(ell, Vec2(1.5, 1.5), Vec2(1.5, 3)) == Approx(0.5));
  CHECK(distance(ell, Vec2(1.5, 1.5), Vec2(0.5, 1.5)) == 0.0);  // into the arm
  CHECK(distance(ell, Vec2(0.2, 0.2), Vec2(0.3, 0.3)) == 0.0);  // fully inside
  // Degenerate segment = point.
  CHECK(distance(ell, Vec2(1.5, 1.5), Vec2(1.5, 1.5)) == Approx(0.5));
}

TEST_CASE("segment intersection predicate covers touching and collinear cases", "[world]") {
  using lgsst::world::detail::segments_intersect;
  CHECK(segments_intersect(Vec2(0, 0), Vec2(2, 2), Vec2(0, 2), Vec2(2, 0)));     // X
  CHECK(segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(1, 0), Vec2(1, 5)));     // T
  CHECK(segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(2, 0), Vec2(3, 1)));     // shared endpoint
  CHECK(segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(1, 0), Vec2(3, 0)));     // collinear overlap
  CHECK(!segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(2.5, 0), Vec2(3, 0)));  // collinear apart
  CHECK(!segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(0, 1), Vec2(2, 1)));    // parallel
  CHECK(!segments_intersect(Vec2(0, 0), Vec2(2, 0), Vec2(1, 0.1), Vec2(1, 5)));  // near T
}

TEST_CASE("point distance matches dense boundary sampling on random shapes", "[world]") {
  Rng rng(7);
  const double h = 2e-3;
  int inside_count = 0;
  for (int s = 0; s < 60; ++s) {
    const Shape shape = random_shape(rng);
    const auto boundary = boundary_samples(shape, h);
    for (int k = 0; k < 60; ++k) {
      // Half the points near the shape, to exercise inside/outside decisions.
      const Vec2 p = k % 2 ? random_point(rng)
                           : boundary[rng.uniform_int(0, boundary.size() - 1)] +
                                 Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
      const double d = distance(shape, p);
      const double oracle = distance_oracle(shape, boundary, p);
      if (oracle == 0.0) ++inside_count;
      // Sampling error <= h / 2; points right at the boundary may flip inside/outside by that much.
      INFO("shape " << s << " point (" << p.x() << ", " << p.y() << ")");
      REQUIRE(std::abs(d - oracle) <= h);
      REQUIRE(d >= 0.0);
    }
  }
  CHECK(inside_count > 100);
}

TEST_CASE("crossing number agrees with winding number on random polygons", "[world]") {
  Rng rng(11);
  int inside = 0;
  for (int s = 0; s < 200; ++s) {
    const Polygon poly = random_star(rng, Vec2(5, 5), 3.0);
    for (int k = 0; k < 200; ++k) {
      const Vec2 p(rng.uniform(1.5, 8.5), rng.uniform(1.5, 8.5));
      const bool w = inside_by_winding(poly.points, p);
      const bool c = lgsst::world::detail::point_in_polygon(poly.points, p);
      if (w != c) {
        // Only allowed on the boundary (to rounding).
        REQUIRE(distance(Shape(poly), p) == 0.0);
        double edge = lgsst::kInf;
        for (std::size_t i = 0; i < poly.points.size(); ++i)
          edge = std::min(edge, lgsst::point_segment_distance(p, poly.points[i],
                                                              poly.points[(i + 1) % poly.points.size()]));
        REQUIRE(edge < 1e-12);
      }
      inside += w;
    }
  }
  CHECK(inside > 1000);
}

TEST_CASE("segment distance matches fine subdivision on random shapes", "[world]") {
  Rng rng(13);
  for (int s = 0; s < 50; ++s) {
    const Shape shape = random_shape(rng);
    for (int k = 0; k < 40; ++k) {
      const Vec2 a = random_point(rng);
      const Vec2 b =
          k % 4 == 0 ? a + Vec2(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)) : random_point(rng);
      const int n = 2000;
      double sub = lgsst::kInf;
      for (int i = 0; i <= n; ++i)
        sub = std::min(sub, distance(shape, a + (b - a) * (static_cast<double>(i) / n)));
      const double d = distance(shape, a, b);
      const double tol = 0.5 * (b - a).norm() / n + 1e-12;  // distance is 1-Lipschitz along the segment
      INFO("shape " << s << " a (" << a.x() << ", " << a.y() << ") b (" << b.x() << ", " << b.y() << ")");
      REQUIRE(d <= sub + 1e-12);  // exact is a min over a superset of the samples
      REQUIRE(d >= sub - tol);
      // Endpoint symmetry.
      REQUIRE(distance(shape, b, a) == Approx(d).margin(1e-12));
    }
  }
}

TEST_CASE("workspace construction validates its arguments", "[world]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(Workspace(Vec2(0, 0), Vec2(0, 1)), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Workspace(Vec2(0, 2), Vec2(1, 1)), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Workspace(Vec2(nan, 0), Vec2(1, 1)), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Workspace(Vec2(0, 0), Vec2(lgsst::kInf, 1)), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Workspace(Vec2(0, 0), Vec2(1, 1), -0.1), lgsst::InvalidArgument);
  CHECK_THROWS_AS(Workspace(Vec2(0, 0), Vec2(1, 1), nan), lgsst::InvalidArgument);
  CHECK_THROWS_WITH(Workspace(Vec2(0, 0), Vec2(1, 1), -0.25), Catch::Contains("-0.25"));
  CHECK_NOTHROW(Workspace(Vec2(0, 0), Vec2(1, 1), 0.0));

  Workspace ws(Vec2(0, 0), Vec2(10, 10));
  CHECK_THROWS_AS(ws.add(Box{Vec2(1, 1), Vec2(1, 2)}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Box{Vec2(1, 1), Vec2(0, 2)}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Box{Vec2(nan, 1), Vec2(2, 2)}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Circle{Vec2(1, 1), 0.0}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Circle{Vec2(1, 1), -1.0}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Circle{Vec2(1, nan), 1.0}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Circle{Vec2(1, 1), lgsst::kInf}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(1, 0)}}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(1, 0), Vec2(nan, 1)}}), lgsst::InvalidArgument);
  // Bow tie: edges 0 and 2 cross.
  CHECK_THROWS_WITH(ws.add(Polygon{{Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)}}),
                    Catch::Contains("not simple"));
  // Collinear points: zero area.
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}}), lgsst::InvalidArgument);
  // Repeated consecutive vertex.
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(1, 0), Vec2(1, 0), Vec2(0, 1)}}), lgsst::InvalidArgument);
  // A spike folding back on the previous edge.
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(2, 0), Vec2(1, 0), Vec2(1, 1)}}), lgsst::InvalidArgument);
  // A vertex touching a non-adjacent edge.
  CHECK_THROWS_AS(ws.add(Polygon{{Vec2(0, 0), Vec2(4, 0), Vec2(4, 2), Vec2(2, 0), Vec2(0, 2)}}),
                  lgsst::InvalidArgument);
  CHECK(ws.obstacles().empty());  // nothing invalid was kept
  CHECK_NOTHROW(ws.add(Polygon{{Vec2(0, 0), Vec2(2, 0), Vec2(2, 1), Vec2(1, 1), Vec2(1, 2), Vec2(0, 2)}}));
  CHECK(ws.obstacles().size() == 1);
}

TEST_CASE("workspace bounds with a robot radius", "[world]") {
  const Workspace ws(Vec2(0, 0), Vec2(4, 3), 0.5);
  CHECK(ws.lo() == Vec2(0, 0));
  CHECK(ws.hi() == Vec2(4, 3));
  CHECK(ws.robot_radius() == 0.5);
  CHECK(ws.in_bounds(Vec2(0.5, 0.5)));  // touching the wall is allowed
  CHECK(ws.valid(Vec2(0.5, 2.5)));
  CHECK(!ws.in_bounds(Vec2(0.49, 1)));
  CHECK(!ws.valid(Vec2(3.6, 1)));
  CHECK(!ws.valid(Vec2(std::numeric_limits<double>::quiet_NaN(), 1)));
  CHECK(ws.clearance(Vec2(2, 1.5)) == Approx(1.0));
  CHECK(ws.clearance(Vec2(0.2, 1.5)) == Approx(-0.3));
  CHECK(ws.segment_valid(Vec2(0.5, 0.5), Vec2(3.5, 2.5)));
  CHECK(!ws.segment_valid(Vec2(0.5, 0.5), Vec2(3.6, 2.5)));
}

TEST_CASE("workspace checks agree with brute force on random worlds", "[world]") {
  Rng rng(17);
  for (int w = 0; w < 16; ++w) {
    const double r = w % 3 == 0 ? 0.0 : rng.uniform(0.0, 0.4);
    Workspace ws(Vec2(0, 0), Vec2(10, 10), r);
    const int n = static_cast<int>(rng.uniform_int(0, 8));
    for (int i = 0; i < n; ++i) ws.add(random_shape(rng));
    auto brute_clearance = [&](const Vec2& p) {
      double c = std::min({p.x(), 10 - p.x(), p.y(), 10 - p.y()});
      for (const auto& s : ws.obstacles()) c = std::min(c, distance(s, p));
      return c - r;
    };
    auto brute_valid = [&](const Vec2& p) {
      if (!(p.x() >= r && p.x() <= 10 - r && p.y() >= r && p.y() <= 10 - r)) return false;
      for (const auto& s : ws.obstacles())
        if (distance(s, p) <= r) return false;
      return true;
    };
    for (int k = 0; k < 400; ++k) {
      const Vec2 p = random_point(rng);
      REQUIRE(ws.valid(p) == brute_valid(p));
      REQUIRE(ws.clearance(p) == Approx(brute_clearance(p)).margin(1e-12));
      if (ws.clearance(p) > 1e-12) REQUIRE(ws.valid(p));
      if (ws.clearance(p) < -1e-12) REQUIRE(!ws.valid(p));
    }
    for (int k = 0; k < 150; ++k) {
      const Vec2 a(rng.uniform(0, 10), rng.uniform(0, 10));
      const Vec2 b = a + Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2));
      const bool exact = ws.segment_valid(a, b);
      const int m = 1000;
      bool samples_ok = true;
      double min_clear = lgsst::kInf;
      for (int i = 0; i <= m; ++i) {
        const Vec2 q = a + (b - a) * (static_cast<double>(i) / m);
        samples_ok = samples_ok && ws.valid(q);
        if (!exact) min_clear = std::min(min_clear, brute_clearance(q));
      }
      INFO("world " << w << " a (" << a.x() << ", " << a.y() << ") b (" << b.x() << ", " << b.y() << ")");
      if (exact) REQUIRE(samples_ok);
      // Sampling can miss a graze no deeper than half the sample spacing.
      if (!exact) REQUIRE((!samples_ok || min_clear <= 0.5 * (b - a).norm() / m + 1e-12));
    }
  }
}

TEST_CASE("first_invalid returns the first bad sample", "[world]") {
  Workspace ws(Vec2(0, 0), Vec2(10, 10), 0.1);
  ws.add(Circle{Vec2(5, 5), 1.0});
  std::vector<Vec2> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back(Vec2(2 + 0.25 * i, 5));  // hits the inflated disc at x = 3.9
  const auto idx = ws.first_invalid(pts);
  REQUIRE(idx == 8);  // x = 4.0 (3.75 still clear)
  REQUIRE(ws.valid(pts[7]));
  REQUIRE(!ws.valid(pts[8]));
  pts.resize(8);
  CHECK(ws.first_invalid(pts) == -1);
  CHECK(ws.first_invalid(std::vector<Vec2>{}) == -1);
  // With a projection from 3-d states.
  std::vector<std::array<double, 3>> states = {{1, 1, 0}, {4.5, 5, 1}, {9, 9, 2}};
  CHECK(ws.first_invalid(states, [](const auto& x) { return Vec2(x[0], x[1]); }) == 1);
}

TEST_CASE("touching an obstacle is a collision, touching a wall is not", "[world]") {
  Workspace ws(Vec2(0, 0), Vec2(10, 10));
  ws.add(Box{Vec2(2, 2), Vec2(3, 3)});
  ws.add(Polygon{{Vec2(6, 6), Vec2(8, 6), Vec2(7, 8)}});
  CHECK(!ws.valid(Vec2(2, 2.5)));
  CHECK(!ws.valid(Vec2(7, 6)));
  CHECK(ws.valid(Vec2(7, 5.999)));
  CHECK(ws.valid(Vec2(0, 0)));
  CHECK(ws.valid(Vec2(10, 5)));
  CHECK(!ws.segment_valid(Vec2(1, 2), Vec2(2, 2)));       // touches the box corner
  CHECK(ws.segment_valid(Vec2(1, 1.99), Vec2(4, 1.99)));  // passes just below
  CHECK(!ws.segment_valid(Vec2(7, 7), Vec2(7.1, 7.1)));   // inside the triangle, crossing no edge
}

namespace {

/// A map for the index tests: n shapes of size up to `size` (boxes, circles, star polygons) over [0, 10]^2,
/// some sticking out of the walls.
Workspace random_index_world(Rng& rng, int n, double size, double r) {
  Workspace ws(Vec2(0, 0), Vec2(10, 10), r);
  for (int i = 0; i < n; ++i) {
    const Vec2 c(rng.uniform(-0.5, 10.5), rng.uniform(-0.5, 10.5));
    switch (rng.uniform_int(0, 2)) {
      case 0: {
        const Vec2 h(rng.uniform(0.01, size), rng.uniform(0.01, size));
        ws.add(Box{c - h, c + h});
        break;
      }
      case 1:
        ws.add(Circle{c, rng.uniform(0.01, size)});
        break;
      default:
        try {
          ws.add(random_star(rng, c, rng.uniform(0.05, size)));
        } catch (const lgsst::InvalidArgument&) {
          // The star generator can fold a polygon onto itself; such shapes are refused, skip it.
        }
    }
  }
  return ws;
}

/// A query point: uniform (also outside the walls), or on / near an obstacle's boundary or box corner.
Vec2 index_query_point(Rng& rng, const Workspace& ws) {
  const auto& obs = ws.obstacles();
  if (obs.empty() || rng.bernoulli(0.4)) return Vec2(rng.uniform(-0.5, 10.5), rng.uniform(-0.5, 10.5));
  const Shape& s =
      obs[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(obs.size()) - 1))];
  Vec2 q;
  if (const auto* b = std::get_if<Box>(&s)) {
    q = Vec2(rng.bernoulli(0.5) ? b->min.x() : b->max.x(), rng.uniform(b->min.y(), b->max.y()));
  } else if (const auto* c = std::get_if<Circle>(&s)) {
    const double t = rng.uniform(0, 2 * kPi);
    q = c->center + c->radius * Vec2(std::cos(t), std::sin(t));
  } else {
    q = std::get<Polygon>(s).points.front();
  }
  // On the shape, at the robot radius from it (the collision boundary), or a little off.
  const double off = rng.bernoulli(0.3) ? ws.robot_radius() : rng.uniform(-0.3, 0.3);
  return q + Vec2(off, rng.bernoulli(0.5) ? 0.0 : rng.uniform(-0.05, 0.05));
}

}  // namespace

TEST_CASE("both cell indexes number cells by one clamped floor, NaN and huge values included",
          "[world][index]") {
  using lgsst::world::detail::clamp_cell;
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(clamp_cell(0.0, 5) == 0);
  CHECK(clamp_cell(4.999, 5) == 4);
  CHECK(clamp_cell(5.0, 5) == 4);
  CHECK(clamp_cell(-0.5, 5) == 0);
  CHECK(clamp_cell(2.5, 5) == 2);
  CHECK(clamp_cell(1e300, 5) == 4);  // beyond int: clamped before the cast
  CHECK(clamp_cell(-1e300, 5) == 0);
  CHECK(clamp_cell(inf, 5) == 4);
  CHECK(clamp_cell(-inf, 5) == 0);
  CHECK(clamp_cell(std::numeric_limits<double>::quiet_NaN(), 5) == 0);
  CHECK(clamp_cell(3.7, 1) == 0);
}

TEST_CASE("the obstacle grid gives the linear scan's answers to the bit", "[world][index]") {
  Rng rng(20261215);
  int grid_worlds = 0;
  for (int w = 0; w < 24; ++w) {
    const int n = std::array<int, 6>{0, 15, 16, 60, 400, 2500}[static_cast<std::size_t>(w % 6)];
    const double size = std::array<double, 4>{0.05, 0.3, 1.0, 3.0}[static_cast<std::size_t>(w % 4)];
    const double r = w % 5 == 0 ? 0.0 : rng.uniform(0.0, 0.5);
    const Workspace ws = random_index_world(rng, n, size, r);
    grid_worlds += n >= 16;
    INFO("world " << w << ", " << n << " obstacles of size " << size << ", robot radius " << r);
    for (int k = 0; k < 3000; ++k) {
      const Vec2 p = index_query_point(rng, ws);
      INFO("p = (" << p.x() << ", " << p.y() << ")");
      REQUIRE(ws.valid(p) == ws.valid_scan(p));
      const double c = ws.clearance(p);
      const double cs = ws.clearance_scan(p);
      REQUIRE(std::memcmp(&c, &cs, sizeof c) == 0);  // identical bits, not just close
    }
    for (int k = 0; k < 1500; ++k) {
      const Vec2 a = index_query_point(rng, ws);
      // Short, long, axis-parallel and zero-length segments.
      Vec2 b = a;
      switch (k % 4) {
        case 0:
          b = a + Vec2(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
          break;
        case 1:
          b = index_query_point(rng, ws);
          break;
        case 2:
          b = a + (rng.bernoulli(0.5) ? Vec2(rng.uniform(-4, 4), 0.0) : Vec2(0.0, rng.uniform(-4, 4)));
          break;
        default:
          break;
      }
      INFO("a = (" << a.x() << ", " << a.y() << "), b = (" << b.x() << ", " << b.y() << ")");
      REQUIRE(ws.segment_valid(a, b) == ws.segment_valid_scan(a, b));
      const double req = rng.uniform(-0.05, 0.4);
      REQUIRE(ws.segment_clear(a, b, req) == ws.segment_clear_scan(a, b, req));
    }
  }
  CHECK(grid_worlds == 16);
}

TEST_CASE("the obstacle grid finds a far nearest obstacle and obstacles outside the walls",
          "[world][index]") {
  // 20 tiny boxes in a row, the query 31 m away (several rings of cells): the ring search must reach them.
  Workspace ws(Vec2(0, 0), Vec2(100, 100), 0.1);
  for (int i = 0; i < 20; ++i) ws.add(Box{Vec2(20.5 + i, 20.5), Vec2(20.7 + i, 20.7)});
  ws.add(Circle{Vec2(150, 150), 75.0});  // centre outside the walls: reaches into the far corner
  const Vec2 p(50, 50);
  CHECK(ws.clearance(p) == ws.clearance_scan(p));
  CHECK(ws.clearance(p) == Approx(std::hypot(50 - 39.7, 50 - 20.7) - 0.1));  // the last box, not a wall
  CHECK(!ws.valid(Vec2(99, 99)));
  CHECK(ws.valid_scan(Vec2(99, 99)) == ws.valid(Vec2(99, 99)));
  CHECK(!ws.segment_valid(Vec2(60, 99), Vec2(99, 99)));
  CHECK(ws.segment_valid(Vec2(60, 99), Vec2(70, 99)));
  CHECK(ws.segment_valid(Vec2(50, 50), Vec2(60, 50)));
}
