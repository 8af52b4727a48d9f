#pragma once
/// \file Extraction of the paper's fragment: the top-level conjuncts `F[a,b](x,y in region)`
/// that become the spatial goals of the lead path (paper, Sec. "Satisfy the spatial constraints").

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/stl/ast.hpp"
#include "lgsst/stl/normalize.hpp"
#include "lgsst/stl/robustness.hpp"

namespace lgsst::stl {

/// The fragment of a formula: its goal conjuncts, in source order, and every other conjunct.
struct Fragment {
  std::vector<TimedGoal> goals;      ///< `F[a,b] region` conjuncts (b = inf for `F region`)
  std::vector<int> other_conjuncts;  ///< node ids of the top-level conjuncts that are not goals
};

/// The part of the plane a goal's region is cut to: the workspace, which a trajectory never leaves,
/// so that a goal may be written as a half-plane, a strip or a quadrant (`F(x >= 9)`: the workspace's
/// part right of x = 9). Unbounded by default: such a region is then none (nullopt).
struct Clip {
  Vec2 lo = Vec2::Constant(-kInf);
  Vec2 hi = Vec2::Constant(kInf);
};

/// A chain of temporal nodes of one kind folded: `F[a1,b1] F[a2,b2] phi` read as `F[a1+a2, b1+b2] phi`,
/// `G[a1,b1] G[a2,b2] phi` as `G[a1+a2, b1+b2] phi`. Equal in continuous time; on samples the folded
/// window holds every instant the chain looks at, so a folded G asks no less (a keep-out, stay-within
/// or recurrence read from it is a sufficient condition), and a folded F's goal window lets no visit
/// out. Only the guidance reads chains folded: the planned and checked formula stays as written.
struct Chain {
  Interval interval{0.0, 0.0};  ///< the bounds summed ([0, 0] when `id` is not of the kind)
  int body = -1;                ///< the first node below the chain (`id` itself when it is not of the kind)
  int depth = 0;                ///< how many nodes were folded
};

inline Chain fold_chain(const Formula& f, int id, Kind kind) {
  Chain out;
  for (out.body = id; f.node(out.body).kind == kind; out.body = f.child(out.body, 0)) {
    out.interval.a += f.node(out.body).interval.a;
    out.interval.b += f.node(out.body).interval.b;
    ++out.depth;
  }
  return out;
}

namespace detail {

/// Value of an expression subtree without signals (numbers, + - * / abs sqrt min max dist); nullopt
/// otherwise.
inline std::optional<double> constant_value(const Formula& f, int id) {
  if (!is_expression(f.node(id).kind)) return std::nullopt;
  std::vector<double> st;
  bool ok = true;
  for_each_postorder(
      f, id,
      [&](int v) {
        if (!ok) return;
        const Node& n = f.node(v);
        const std::size_t c = n.child_count;
        switch (n.kind) {
          case Kind::Number:
            st.push_back(n.number);
            return;
          case Kind::Signal:
            ok = false;
            return;
          case Kind::Neg:
          case Kind::Abs:
          case Kind::Sqrt:
            st.back() = apply_unary(n.kind, st.back());
            return;
          case Kind::Dist: {
            const std::size_t m = c / 2, base = st.size() - c;
            double acc = 0.0;
            for (std::size_t d = 0; d < m; ++d) acc = dist_term(acc, st[base + d], st[base + m + d]);
            st.resize(base);
            st.push_back(std::sqrt(acc));
            return;
          }
          default: {
            const double b = st.back();
            st.pop_back();
            st.back() = apply_binary(n.kind, st.back(), b);
            return;
          }
        }
      },
      [&](int) { return ok; });
  if (!ok || st.size() != 1 || !std::isfinite(st[0])) return std::nullopt;
  return st[0];
}

/// Bounds of a box being assembled from linear and abs() bounds.
struct BoxBounds {
  double lo[2] = {-kInf, -kInf};
  double hi[2] = {kInf, kInf};
  void lower(int axis, double v) { lo[axis] = std::max(lo[axis], v); }
  void upper(int axis, double v) { hi[axis] = std::min(hi[axis], v); }
};

/// Which axis (0 = x, 1 = y) node `id` is, or -1.
inline int axis_of(const Formula& f, int id, std::size_t xi, std::size_t yi) {
  const Node& n = f.node(id);
  if (n.kind != Kind::Signal) return -1;
  return n.signal == xi ? 0 : n.signal == yi ? 1 : -1;
}

/// An affine function ax x + ay y + c of the signals x and y.
struct Affine {
  double ax = 0.0, ay = 0.0, c = 0.0;
};

/// Expression `id` as an affine function of x and y (numbers, x, y, unary -, +, -, * and / by a
/// constant); nullopt for anything else.
inline std::optional<Affine> affine_of(const Formula& f, int id, std::size_t xi, std::size_t yi) {
  if (!is_expression(f.node(id).kind)) return std::nullopt;
  std::vector<Affine> st;
  bool ok = true;
  for_each_postorder(
      f, id,
      [&](int v) {
        if (!ok) return;
        const Node& n = f.node(v);
        switch (n.kind) {
          case Kind::Number:
            st.push_back({0.0, 0.0, n.number});
            return;
          case Kind::Signal: {
            const int ax = axis_of(f, v, xi, yi);
            if (ax < 0) ok = false;
            st.push_back({ax == 0 ? 1.0 : 0.0, ax == 1 ? 1.0 : 0.0, 0.0});
            return;
          }
          case Kind::Neg:
            st.back() = {-st.back().ax, -st.back().ay, -st.back().c};
            return;
          case Kind::Add:
          case Kind::Sub:
          case Kind::Mul:
          case Kind::Div: {
            const Affine r = st.back();
            st.pop_back();
            Affine& l = st.back();
            const double s = n.kind == Kind::Sub ? -1.0 : 1.0;
            if (n.kind == Kind::Add || n.kind == Kind::Sub) {
              l = {l.ax + s * r.ax, l.ay + s * r.ay, l.c + s * r.c};
            } else if (n.kind == Kind::Mul && r.ax == 0.0 && r.ay == 0.0) {
              l = {l.ax * r.c, l.ay * r.c, l.c * r.c};
            } else if (n.kind == Kind::Mul && l.ax == 0.0 && l.ay == 0.0) {
              l = {r.ax * l.c, r.ay * l.c, r.c * l.c};
            } else if (n.kind == Kind::Div && r.ax == 0.0 && r.ay == 0.0 && r.c != 0.0) {
              l = {l.ax / r.c, l.ay / r.c, l.c / r.c};
            } else {
              ok = false;
            }
            return;
          }
          default:
            ok = false;
            return;
        }
      },
      [&](int) { return ok; });
  if (!ok || st.size() != 1 || !std::isfinite(st[0].ax) || !std::isfinite(st[0].ay) ||
      !std::isfinite(st[0].c))
    return std::nullopt;
  return st[0];
}

/// Add the bound `e <= c` (`upper`) or `e >= c` of one side of a box atom to `box`: e affine in one of
/// x and y (`x`, `2 * (y - 1)`), the abs() of such a term (`abs(x - 1)`, `abs(3 - y)`; upper bounds
/// only), or `max(e1, e2) <= c` (both bounded above) and `min(e1, e2) >= c` (both bounded below),
/// which hold exactly when both operands' bounds do: `max(abs(x - 1), abs(y - 2)) <= 0.5` is a square.
/// False if e is none of these.
inline bool add_box_bound(const Formula& f, int e, double c, bool upper, std::size_t xi, std::size_t yi,
                          BoxBounds& box) {
  if (const int ax = axis_of(f, e, xi, yi); ax >= 0) {  // the common case, without rounding
    upper ? box.upper(ax, c) : box.lower(ax, c);
    return true;
  }
  if (const auto a = affine_of(f, e, xi, yi); a && (a->ax == 0.0) != (a->ay == 0.0)) {
    // k s + m <= c: s <= (c - m) / k for k > 0, s >= (c - m) / k for k < 0.
    const int ax = a->ax != 0.0 ? 0 : 1;
    const double slope = ax == 0 ? a->ax : a->ay, v = (c - a->c) / slope;
    if (!std::isfinite(v)) return false;
    (upper == (slope > 0)) ? box.upper(ax, v) : box.lower(ax, v);
    return true;
  }
  const Kind k = f.node(e).kind;
  if ((k == Kind::Max && upper) || (k == Kind::Min && !upper))
    return add_box_bound(f, f.child(e, 0), c, upper, xi, yi, box) &&
           add_box_bound(f, f.child(e, 1), c, upper, xi, yi, box);
  if (k != Kind::Abs || !upper || c < 0) return false;
  // abs(k s + m) <= c: s within c / |k| of -m / k.
  const auto a = affine_of(f, f.child(e, 0), xi, yi);
  if (!a || (a->ax == 0.0) == (a->ay == 0.0)) return false;
  const int ax = a->ax != 0.0 ? 0 : 1;
  const double slope = ax == 0 ? a->ax : a->ay, centre = -a->c / slope, half = c / std::abs(slope);
  if (!std::isfinite(centre) || !std::isfinite(half)) return false;
  box.lower(ax, centre - half);
  box.upper(ax, centre + half);
  return true;
}

/// Add one atom of a box (`x >= c`, `c >= x`, `abs(x - c) <= e`, `max(abs(x - a), abs(y - b)) <= r`,
/// ...) to `box`; false if it is not one. `flip`: the atom is read negated (`x > c` as `x <= c`: one
/// side of the outside of a box).
inline bool add_box_atom(const Formula& f, int id, std::size_t xi, std::size_t yi, BoxBounds& box,
                         bool flip = false) {
  const Node& n = f.node(id);
  if (!is_comparison(n.kind)) return false;
  const bool le = (n.kind == Kind::Le || n.kind == Kind::Lt) != flip;
  const int l = f.child(id, 0), r = f.child(id, 1);
  // The constant on either side: `e <= c` bounds e above, `c <= e` below.
  if (const auto c = constant_value(f, r)) return add_box_bound(f, l, *c, le, xi, yi, box);
  if (const auto c = constant_value(f, l)) return add_box_bound(f, r, *c, !le, xi, yi, box);
  return false;
}

/// A polynomial of degree <= 2 in x and y: xx x^2 + yy y^2 + xy x y + x x + y y + c.
struct Quadratic {
  double xx = 0.0, yy = 0.0, xy = 0.0, x = 0.0, y = 0.0, c = 0.0;
  int degree = 0;
  Quadratic operator+(const Quadratic& o) const {
    return {xx + o.xx, yy + o.yy, xy + o.xy, x + o.x, y + o.y, c + o.c, std::max(degree, o.degree)};
  }
  Quadratic scaled(double s) const { return {s * xx, s * yy, s * xy, s * x, s * y, s * c, degree}; }
  /// The product; nullopt when its degree would pass 2.
  std::optional<Quadratic> times(const Quadratic& o) const {
    if (degree + o.degree > 2) return std::nullopt;
    if (degree == 0) return o.scaled(c);
    if (o.degree == 0) return scaled(o.c);
    // Both linear: (x a + y b + c)(x d + y e + f).
    return Quadratic{x * o.x, y * o.y, x * o.y + y * o.x, x * o.c + c * o.x, y * o.c + c * o.y, c * o.c, 2};
  }
};

/// Expression `id` as a polynomial of degree <= 2 in x and y (constant expressions, x, y, unary -, +,
/// -, *, and / by a constant); nullopt for anything else (another signal, or abs, sqrt, min, max, dist
/// of a signal).
inline std::optional<Quadratic> quadratic_of(const Formula& f, int id, std::size_t xi, std::size_t yi) {
  if (!is_expression(f.node(id).kind)) return std::nullopt;
  std::vector<Quadratic> st;
  bool ok = true;
  for_each_postorder(
      f, id,
      [&](int v) {
        if (!ok) return;
        const Node& n = f.node(v);
        if (n.kind != Kind::Number && n.kind != Kind::Signal) {
          if (const auto k = constant_value(f, v)) {  // sqrt(2), min(1, 2): a number
            st.push_back({0, 0, 0, 0, 0, *k, 0});
            return;
          }
        }
        switch (n.kind) {
          case Kind::Number:
            st.push_back({0, 0, 0, 0, 0, n.number, 0});
            return;
          case Kind::Signal: {
            const int ax = axis_of(f, v, xi, yi);
            ok = ax >= 0;
            st.push_back({0, 0, 0, ax == 0 ? 1.0 : 0.0, ax == 1 ? 1.0 : 0.0, 0, 1});
            return;
          }
          case Kind::Neg:
            st.back() = st.back().scaled(-1.0);
            return;
          case Kind::Add:
          case Kind::Sub:
          case Kind::Mul:
          case Kind::Div: {
            const Quadratic r = st.back();
            st.pop_back();
            Quadratic& l = st.back();
            if (n.kind == Kind::Add) {
              l = l + r;
            } else if (n.kind == Kind::Sub) {
              l = l + r.scaled(-1.0);
            } else if (n.kind == Kind::Mul) {
              const auto p = l.times(r);
              ok = p.has_value();
              if (ok) l = *p;
            } else if (r.degree == 0 && r.c != 0.0) {
              l = l.scaled(1.0 / r.c);
            } else {
              ok = false;
            }
            return;
          }
          default:
            ok = false;
            return;
        }
      },
      [&](int v) { return ok && !constant_value(f, v); });
  if (!ok || st.size() != 1) return std::nullopt;
  const Quadratic& q = st[0];
  for (double v : {q.xx, q.yy, q.xy, q.x, q.y, q.c})
    if (!std::isfinite(v)) return std::nullopt;
  return q;
}

/// The disc where the comparison `small <= big` holds, for its two sides: `dist((x,y),(a,b)) <= r`
/// with the points in either order and the coordinates in either order (`dist((b,a),(y,x))`), or any
/// other spelling of the distance to a point: `sqrt(S) <= r` and `dist(P, Q) <= r` with r >= 0, and
/// `S <= T`, S and T polynomials of degree 2 in x and y whose difference has equal positive x^2 and
/// y^2 terms and no x y term (`(x - a)*(x - a) + (y - b)*(y - b) <= r*r`, `x*x + y*y <= 4`). nullopt
/// when the sides are none of these or the disc is empty. The spellings but the first get their
/// centre and radius by completing the square: exact up to rounding, and these regions only guide.
inline std::optional<Region> disc_of(const Formula& f, int small, int big, std::size_t xi, std::size_t yi) {
  const Kind sk = f.node(small).kind;
  if (sk == Kind::Dist && f.node(small).child_count == 4) {
    const auto k = f.children(small);
    const auto r = constant_value(f, big);
    for (int first : {0, 2}) {
      const int other = 2 - first;
      const int a0 = axis_of(f, k[first], xi, yi), a1 = axis_of(f, k[first + 1], xi, yi);
      const auto c0 = constant_value(f, k[other]), c1 = constant_value(f, k[other + 1]);
      if (a0 >= 0 && a1 >= 0 && a0 != a1 && c0 && c1 && r && *r >= 0) {
        Vec2 c;
        c[a0] = *c0;
        c[a1] = *c1;
        return Region::circle(c, *r);
      }
    }
  }
  std::optional<Quadratic> p;  // the disc is where p <= 0
  if (sk == Kind::Dist || sk == Kind::Sqrt) {
    const auto r = constant_value(f, big);
    if (!r || *r < 0) return std::nullopt;
    Quadratic s;
    if (sk == Kind::Sqrt) {
      const auto q = quadratic_of(f, f.child(small, 0), xi, yi);
      if (!q) return std::nullopt;
      s = *q;
    } else {
      const auto k = f.children(small);
      const std::size_t m = k.size() / 2;
      for (std::size_t d = 0; d < m; ++d) {
        const auto a = quadratic_of(f, k[d], xi, yi), b = quadratic_of(f, k[m + d], xi, yi);
        if (!a || !b) return std::nullopt;
        const Quadratic diff = *a + b->scaled(-1.0);
        const auto sq = diff.times(diff);
        if (!sq) return std::nullopt;
        s = s + *sq;
      }
    }
    p = s + Quadratic{0, 0, 0, 0, 0, -*r * *r, 0};
    // Under sqrt the polynomial must not go negative (its least value, at the centre, >= 0): else the
    // robustness is NaN where it does, and no disc is what the formula means.
    if (sk == Kind::Sqrt && s.xx > 0 && s.c - (s.x * s.x + s.y * s.y) / (4 * s.xx) < 0) return std::nullopt;
  } else {
    const auto a = quadratic_of(f, small, xi, yi), b = quadratic_of(f, big, xi, yi);
    if (!a || !b) return std::nullopt;
    p = *a + b->scaled(-1.0);
  }
  if (!(p->xx > 0) || p->yy != p->xx || p->xy != 0.0) return std::nullopt;
  const Vec2 c(-p->x / (2 * p->xx), -p->y / (2 * p->xx));
  const double r2 = c.squaredNorm() - p->c / p->xx;
  if (!(r2 >= 0) || !std::isfinite(r2)) return std::nullopt;
  return Region::circle(c, std::sqrt(r2));
}

/// The convex polygon that the conjunction (`junction` And) or, with `complement`, the outside of the
/// disjunction (`junction` Or, each atom read negated) of the half-planes under `id` is; nullopt when an
/// atom is not linear in x and y, or the polygon is empty, unbounded, or has more than
/// kMaxPolygonVertices vertices. Half-planes are clipped off a large square (`within`'s box where it is
/// finite), counter-clockwise.
inline std::optional<Region> polygon_of(const Formula& f, int id, std::size_t xi, std::size_t yi,
                                        bool complement, const Clip& within = {}) {
  const Kind junction = complement ? Kind::Or : Kind::And;
  constexpr double kFar = 1e6;
  const Vec2 lo = within.lo.cwiseMax(Vec2::Constant(-kFar)), hi = within.hi.cwiseMin(Vec2::Constant(kFar));
  std::vector<Vec2> poly{lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  bool ok = true;
  // Keeps the part of the polygon where ax x + ay y + c <= 0.
  auto clip = [&](const Affine& h) {
    auto value = [&](const Vec2& p) { return h.ax * p.x() + h.ay * p.y() + h.c; };
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& p = poly[i];
      const Vec2& q = poly[(i + 1) % poly.size()];
      const double vp = value(p), vq = value(q);
      if (vp <= 0) out.push_back(p);
      if ((vp < 0 && vq > 0) || (vp > 0 && vq < 0)) out.push_back(p + (vp / (vp - vq)) * (q - p));
    }
    poly = std::move(out);
  };
  for_each_postorder(
      f, id,
      [&](int v) {
        const Node& n = f.node(v);
        if (!ok || n.kind == junction) return;
        if (!is_comparison(n.kind)) {
          ok = false;
          return;
        }
        const auto l = affine_of(f, f.child(v, 0), xi, yi), r = affine_of(f, f.child(v, 1), xi, yi);
        if (!l || !r) {
          ok = false;
          return;
        }
        // l <= r (or l >= r), read negated when complement: the half-plane sign * (l - r) <= 0.
        const bool le = (n.kind == Kind::Le || n.kind == Kind::Lt) != complement;
        const double sign = le ? 1.0 : -1.0;
        const Affine h{sign * (l->ax - r->ax), sign * (l->ay - r->ay), sign * (l->c - r->c)};
        if (h.ax == 0.0 && h.ay == 0.0) {
          ok = false;  // a constant comparison: no region
          return;
        }
        clip(h);
      },
      [&](int v) { return ok && f.node(v).kind == junction; });
  if (!ok) return std::nullopt;
  // Drop repeated vertices (a clip through a vertex), then check what is left.
  std::vector<Vec2> v;
  for (const Vec2& p : poly)
    if (v.empty() || (p - v.back()).norm() > 1e-9) v.push_back(p);
  while (v.size() > 1 && (v.front() - v.back()).norm() <= 1e-9) v.pop_back();
  if (v.size() < 3 || v.size() > kMaxPolygonVertices) return std::nullopt;
  for (const Vec2& p : v)
    if (std::abs(p.x()) >= 0.5 * kFar || std::abs(p.y()) >= 0.5 * kFar) return std::nullopt;  // unbounded
  double area = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) area += cross(Vec2::Zero(), v[i], v[(i + 1) % v.size()]);
  if (!(area > 1e-12)) return std::nullopt;
  return Region::polygon(v);
}

/// The region of a goal's operand: `dist((x,y),(cx,cy)) <= r` (or `<`, `r >= dist`, `r > dist`),
/// a conjunction of bounds on x and y giving a bounded non-empty box, or else a conjunction of
/// half-planes linear in x and y (`x + y <= 9`, `2*x - y >= 1`) giving a bounded convex polygon; a box
/// or polygon unbounded on some side is cut to `within` (a goal's region: Clip). With
/// `complement`, the region whose outside the operand is: `dist(...) > r`, or a disjunction of negated bounds
/// such as `x < 4 | x > 6 | y < 3 | y > 7` (the normal form of `!(box)`), in any order and on either side.
inline std::optional<Region> region_of(const Formula& f, int id, std::size_t xi, std::size_t yi,
                                       bool complement = false, const Clip& within = {}) {
  const Node& n = f.node(id);
  const Kind junction = complement ? Kind::Or : Kind::And;
  if (is_comparison(n.kind)) {
    const bool le = (n.kind == Kind::Le || n.kind == Kind::Lt) != complement;
    const int d = le ? f.child(id, 0) : f.child(id, 1);
    const int rn = le ? f.child(id, 1) : f.child(id, 0);
    if (auto disc = disc_of(f, d, rn, xi, yi)) return disc;
    const Kind dk = f.node(d).kind;
    if (dk == Kind::Dist || dk == Kind::Sqrt) return std::nullopt;
  }
  if (!is_comparison(n.kind) && n.kind != junction) return std::nullopt;
  BoxBounds box;
  bool ok = true;
  for_each_postorder(
      f, id,
      [&](int v) {
        if (ok && f.node(v).kind != junction) ok = add_box_atom(f, v, xi, yi, box, complement);
      },
      [&](int v) { return ok && f.node(v).kind == junction; });
  if (!ok) {  // some half-plane is not axis-aligned: a polygon, cut to `within` only if unbounded
    if (auto poly = polygon_of(f, id, xi, yi, complement)) return poly;
    return complement ? std::nullopt : polygon_of(f, id, xi, yi, complement, within);
  }
  if (!complement)
    for (int ax = 0; ax < 2; ++ax) {  // only the missing sides come from `within`: a box stays as written
      if (!std::isfinite(box.lo[ax])) box.lo[ax] = within.lo[ax];
      if (!std::isfinite(box.hi[ax])) box.hi[ax] = within.hi[ax];
    }
  for (int ax = 0; ax < 2; ++ax)
    if (!std::isfinite(box.lo[ax]) || !std::isfinite(box.hi[ax]) || box.lo[ax] > box.hi[ax])
      return std::nullopt;
  return Region::box(Vec2(box.lo[0], box.lo[1]), Vec2(box.hi[0], box.hi[1]));
}

}  // namespace detail

/// Split the top-level conjunction of `f` into timed goals (`F[a,b] region` over signals x_index,
/// y_index: disc by dist, or box by bounds / abs()) and other conjuncts, both in source order.
inline Fragment extract_fragment(const Formula& f, std::size_t x_index, std::size_t y_index,
                                 const Clip& within = {}) {
  Fragment out;
  if (f.empty() || f.root() < 0) return out;
  for_each_postorder(
      f, f.root(),
      [&](int v) {
        const Node& n = f.node(v);
        if (n.kind == Kind::And) return;
        if (n.kind == Kind::Eventually) {
          if (const auto region = detail::region_of(f, f.child(v, 0), x_index, y_index, false, within)) {
            TimedGoal g;
            g.region = *region;
            g.a = n.interval.a;
            g.b = n.interval.b;
            g.formula_node = v;
            out.goals.push_back(g);
            return;
          }
        }
        out.other_conjuncts.push_back(v);
      },
      [&](int v) { return f.node(v).kind == Kind::And; });
  return out;
}

/// The region of a safety conjunct `G(!region)` (interval [0, inf]), region as for goals; nullopt for
/// any other conjunct.
inline std::optional<Region> keep_out_region(const Formula& f, int id, std::size_t x_index,
                                             std::size_t y_index) {
  const Node& n = f.node(id);
  if (n.kind != Kind::Always || n.interval.a != 0.0 || !std::isinf(n.interval.b)) return std::nullopt;
  const int inner = f.child(id, 0);
  if (f.node(inner).kind != Kind::Not) return std::nullopt;
  return detail::region_of(f, f.child(inner, 0), x_index, y_index);
}

/// Regions a safety conjunct keeps the robot out of for the whole trajectory: the other conjuncts of
/// the form `G(!region)` (interval [0, inf]), region as for goals. The planner hands them to the lead
/// path planner as obstacles (beyond the paper); the STL cost and goal test still enforce them.
inline std::vector<Region> keep_out_regions(const Formula& f, const Fragment& fragment, std::size_t x_index,
                                            std::size_t y_index) {
  std::vector<Region> out;
  for (int id : fragment.other_conjuncts)
    if (auto r = keep_out_region(f, id, x_index, y_index)) out.push_back(*r);
  return out;
}

/// A keep-out of the normalised specification: `G[a,b]` of the outside of a region.
struct KeepOut {
  Region region;
  Interval interval;
  int origin = -1;  ///< node id of the original top-level conjunct
};

/// The keep-outs among the normalised conjuncts: `G_I(outside of a disc or box)`, which covers
/// `G_I !(region)` as well as the outside written out (`x <= x0 | x >= x1 | y <= y0 | y >= y1`).
inline std::vector<KeepOut> keep_outs(const Normalized& nf, std::size_t x_index, std::size_t y_index) {
  std::vector<KeepOut> out;
  const Formula& f = nf.formula;
  for (std::size_t i = 0; i < nf.conjuncts.size(); ++i) {
    const Chain g = fold_chain(f, nf.conjuncts[i], Kind::Always);  // G[a,b] G[c,d] !R: G[a+c, b+d] !R
    if (g.depth == 0) continue;
    if (auto r = detail::region_of(f, g.body, x_index, y_index, /*complement=*/true))
      out.push_back(KeepOut{*r, g.interval, nf.origin[i]});
  }
  return out;
}

/// The responses among the normalised conjuncts: `G_I(!T | phi)` (`G_I(T -> phi)`, T a region, phi
/// anything else) is met whenever the robot keeps out of T during I, so T serves as a keep-out of
/// the lead path (a stronger condition than the response; the planned and checked formula stays the
/// original). The first disjunct, or disjunction of disjuncts, that is a region's outside is taken. Conjuncts
/// keep_outs() reads whole are not responses.
inline std::vector<KeepOut> response_keep_outs(const Normalized& nf, std::size_t x_index,
                                               std::size_t y_index) {
  std::vector<KeepOut> out;
  const Formula& f = nf.formula;
  for (std::size_t i = 0; i < nf.conjuncts.size(); ++i) {
    const Chain g = fold_chain(f, nf.conjuncts[i], Kind::Always);
    if (g.depth == 0 || f.node(g.body).kind != Kind::Or) continue;
    if (detail::region_of(f, g.body, x_index, y_index, /*complement=*/true)) continue;
    std::optional<Region> r;
    for_each_postorder(
        f, g.body,
        [&](int v) {  // postorder: the disjuncts, then the disjunctions of them (`!(box)` is one)
          if (!r) r = detail::region_of(f, v, x_index, y_index, /*complement=*/true);
        },
        [&](int v) { return !r && f.node(v).kind == Kind::Or; });
    if (r) out.push_back(KeepOut{*r, g.interval, nf.origin[i]});
  }
  return out;
}

/// Whether a keep-out holds while the lead path is followed: from t = 0 until every goal's window
/// has closed (or for ever). Such a keep-out is an obstacle for every lead path; a keep-out active
/// only part of the time (a time-varying obstacle) is left to the cost.
inline bool covers_lead(const Interval& i, std::span<const TimedGoal> goals) {
  if (i.a != 0.0) return false;
  if (std::isinf(i.b)) return true;
  if (goals.empty()) return false;
  for (const auto& g : goals)
    if (!(g.b <= i.b)) return false;
  return true;
}

/// The speeds a specification allows for the whole lead path: the intersection of its top-level
/// conjuncts `G_I(atoms)`, I covering the lead path (covers_lead), whose atoms are comparisons affine
/// in the signal `v_index` against a constant (`v <= 0.9`, `2 * v > -1`, `0.5 >= v`) or `abs(v) <= c`,
/// joined by `&`. Any other conjunct allows every speed. [-inf, inf] when there is none; an empty
/// intersection is returned as it is (lo > hi). A bound is not made strict for `<`: the planner only
/// compares speeds with it (usable_speed in dynamics/detail/turn_room.hpp).
inline std::array<double, 2> allowed_speed(const Formula& f, std::size_t v_index,
                                           std::span<const TimedGoal> goals) {
  std::array<double, 2> out{-kInf, kInf};
  if (f.empty() || f.root() < 0) return out;
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  // The bounds of one atom, or false when it is not a speed bound.
  auto atom = [&](int id, std::array<double, 2>& w) {
    const Node& n = f.node(id);
    if (!is_comparison(n.kind)) return false;
    const bool le = n.kind == Kind::Le || n.kind == Kind::Lt;  // lhs <= rhs
    const int lhs = f.child(id, 0), rhs = f.child(id, 1);
    // abs(v) <= c, c >= abs(v)
    const int abs_side = le ? lhs : rhs, c_side = le ? rhs : lhs;
    if (f.node(abs_side).kind == Kind::Abs) {
      const int arg = f.child(abs_side, 0);
      const auto c = detail::constant_value(f, c_side);
      if (f.node(arg).kind != Kind::Signal || f.node(arg).signal != v_index || !c) return false;
      w[0] = std::max(w[0], -*c);
      w[1] = std::min(w[1], *c);
      return true;
    }
    const auto l = detail::affine_of(f, lhs, v_index, none), r = detail::affine_of(f, rhs, v_index, none);
    if (!l || !r) return false;
    const double a = l->ax - r->ax, c = r->c - l->c;  // a v (<= or >=) c
    if (a == 0.0 || !std::isfinite(c / a)) return false;
    const bool upper = le == (a > 0);
    if (upper)
      w[1] = std::min(w[1], c / a);
    else
      w[0] = std::max(w[0], c / a);
    return true;
  };
  for_each_postorder(
      f, f.root(),
      [&](int id) {
        const Node& n = f.node(id);
        if (n.kind != Kind::Always || !covers_lead(n.interval, goals)) return;
        std::array<double, 2> w{-kInf, kInf};
        bool ok = true;
        for_each_postorder(
            f, f.child(id, 0),
            [&](int v) {
              if (ok && f.node(v).kind != Kind::And) ok = atom(v, w);
            },
            [&](int v) { return ok && f.node(v).kind == Kind::And; });
        if (!ok) return;
        out[0] = std::max(out[0], w[0]);
        out[1] = std::min(out[1], w[1]);
      },
      [&](int id) { return f.node(id).kind == Kind::And; });
  return out;
}

/// A stay-within `G[a,b] R` of the original formula: R a conjunction of bounds on x and y (a box, or
/// a half-plane or strip when some sides are missing: those bounds are +-inf).
struct StayWithin {
  Vec2 lo = Vec2::Constant(-kInf);
  Vec2 hi = Vec2::Constant(kInf);
  Interval interval;
  int origin = -1;  ///< node id of the top-level conjunct
};

/// The stay-within region of conjunct `id` (`G_I`, or a chain of G folded, of a conjunction of bounds on x
/// and y with at least one finite, non-empty), nullopt for anything else. Discs are not stay-withins the lead
/// path can be kept in with boxes (their outside is no union of boxes): they stay unguided.
inline std::optional<StayWithin> stay_within_of(const Formula& f, int id, std::size_t x_index,
                                                std::size_t y_index) {
  const Chain chain = fold_chain(f, id, Kind::Always);  // G[a,b] G[c,d] R: G[a+c, b+d] R
  if (chain.depth == 0) return std::nullopt;
  const int body = chain.body;
  if (!is_comparison(f.node(body).kind) && f.node(body).kind != Kind::And) return std::nullopt;
  detail::BoxBounds box;
  bool ok = true;
  for_each_postorder(
      f, body,
      [&](int v) {
        if (ok && f.node(v).kind != Kind::And) ok = detail::add_box_atom(f, v, x_index, y_index, box);
      },
      [&](int v) { return ok && f.node(v).kind == Kind::And; });
  if (!ok) return std::nullopt;
  bool finite = false;
  for (int ax = 0; ax < 2; ++ax) {
    if (box.lo[ax] > box.hi[ax]) return std::nullopt;
    finite = finite || std::isfinite(box.lo[ax]) || std::isfinite(box.hi[ax]);
  }
  if (!finite) return std::nullopt;
  return StayWithin{Vec2(box.lo[0], box.lo[1]), Vec2(box.hi[0], box.hi[1]), chain.interval, id};
}

/// What the task layer takes from a specification for the lead path.
struct Guidance {
  Fragment fragment;                       ///< goals (from the original formula, as before)
  std::vector<KeepOut> keep_outs;          ///< every keep-out of the normalised formula
  std::vector<Region> lead_obstacles;      ///< the keep-outs that hold for every lead path (covers_lead)
  std::vector<int> lead_obstacle_origins;  ///< per lead obstacle: node id of its original top-level conjunct
  /// The keep-outs active for part of the lead path only, with an end (`G[a,b] !R`, b finite): the lead
  /// path's schedule waits for them (geometric/timed_lead.hpp).
  std::vector<KeepOut> timed_obstacles;
  /// Stay-withins `G[a,b] R`, R of bounds on x and y: the lead path keeps out of R's outside during
  /// [a,b] (planner/task_world.hpp cuts that outside into boxes of the workspace).
  std::vector<StayWithin> stay_within;
  std::vector<std::string> unguided;  ///< original top-level conjuncts not (wholly) turned into guidance
};

/// Goals, keep-outs and the unguided rest of `f` over signals x_index, y_index. An original top-level
/// conjunct is guided when it is a goal, or when every piece of its normal form is a keep-out (or a
/// response's trigger, response_keep_outs) that holds for the whole lead path (`G(!A & !B)` is two of them)
/// or a keep-out with an end, which the schedule waits for, or when it is a stay-within (stay_within_of);
/// otherwise it is listed, as the parser prints it (FORMATS.md section 4, `unguided_conjuncts`).
inline Guidance guidance(const Formula& f, std::size_t x_index, std::size_t y_index,
                         const Clip& within = {}) {
  Guidance g;
  if (f.empty() || f.root() < 0) return g;
  g.fragment = extract_fragment(f, x_index, y_index, within);
  const Normalized nf = normalize(f);
  g.keep_outs = keep_outs(nf, x_index, y_index);
  for (auto& k : response_keep_outs(nf, x_index, y_index)) g.keep_outs.push_back(k);
  std::vector<int> pieces(f.size(), 0), guided(f.size(), 0);
  for (int o : nf.origin) ++pieces[static_cast<std::size_t>(o)];
  for (const auto& k : g.keep_outs)
    if (covers_lead(k.interval, g.fragment.goals)) {
      ++guided[static_cast<std::size_t>(k.origin)];
      g.lead_obstacles.push_back(k.region);
      g.lead_obstacle_origins.push_back(k.origin);
    } else if (std::isfinite(k.interval.b)) {
      ++guided[static_cast<std::size_t>(k.origin)];
      g.timed_obstacles.push_back(k);
    }
  for (int id : g.fragment.other_conjuncts)
    if (auto w = stay_within_of(f, id, x_index, y_index)) {
      g.stay_within.push_back(*w);
      guided[static_cast<std::size_t>(id)] = pieces[static_cast<std::size_t>(id)];
    }
  for (int id : g.fragment.other_conjuncts) {
    const auto i = static_cast<std::size_t>(id);
    if (guided[i] == 0 || guided[i] != pieces[i]) g.unguided.push_back(f.to_string(id));
  }
  return g;
}

/// Every top-level conjunct of `f`, as the parser prints them (a model without x and y: nothing is
/// guided).
inline std::vector<std::string> top_level_conjuncts(const Formula& f) {
  std::vector<std::string> out;
  if (f.empty() || f.root() < 0) return out;
  for_each_postorder(
      f, f.root(),
      [&](int v) {
        if (f.node(v).kind != Kind::And) out.push_back(f.to_string(v));
      },
      [&](int v) { return f.node(v).kind == Kind::And; });
  return out;
}

/// The latest time any finite part of `f` looks at: a temporal operator adds its interval's end b to
/// its operand's extent (Until: the larger of both operands'), a predicate looks at t = 0 only;
/// unbounded intervals (b = inf) count as their start a. Sizes the planning horizon: a trajectory
/// shorter than this cannot decide e.g. `G[0,30] F[0,20] A`.
inline double time_extent(const Formula& f) {
  if (f.empty() || f.root() < 0) return 0.0;
  std::vector<double> extent(f.size(), 0.0);
  for_each_postorder(
      f, f.root(),
      [&](int v) {
        const Node& n = f.node(v);
        double inner = 0.0;
        for (int c : f.children(v)) inner = std::max(inner, extent[static_cast<std::size_t>(c)]);
        if (is_temporal(n.kind)) inner += std::isfinite(n.interval.b) ? n.interval.b : n.interval.a;
        extent[static_cast<std::size_t>(v)] = inner;
      },
      [](int) { return true; });
  return extent[static_cast<std::size_t>(f.root())];
}

}  // namespace lgsst::stl
