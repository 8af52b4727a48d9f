#pragma once
/// \file Geometric RRT* in the workspace plane (Alg. 3 line 3: GP = sum of RRT*(X_goal_i, X_goal_i+1)),
/// with k-nearest rewiring (Karaman & Frazzoli 2011: k = ceil(e (1 + 1/d) log n), d = 2), goal bias, a
/// maximum extension `range`, a clearance margin and greedy + random shortcutting of the result.
///
/// Clearance: an edge [a, b] is accepted when Workspace::segment_valid(a, b) holds and the exact clearance
/// of the whole segment (distance to every obstacle minus the robot radius, and to the walls minus the robot
/// radius) is >= margin, so the returned polyline keeps clearance >= margin everywhere. One exception keeps
/// problems solvable when an end point itself is closer than `margin` to an obstacle or wall: on the edges
/// touching that end point the requirement drops to the end point's own clearance (the path never gets
/// closer to anything than its end points are).

#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/spatial/kdtree.hpp>
#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lgsst::geometric {

/// Parameters of rrt_star().
struct RrtStarOptions {
  int iterations = 3000;    ///< samples drawn (the tree keeps improving for all of them)
  double range = 1.0;       ///< longest extension per iteration (m)
  double goal_bias = 0.05;  ///< probability of sampling the target point
  double margin = 0.1;   ///< clearance the path keeps from obstacles and walls, beyond the robot radius (m)
  bool simplify = true;  ///< shortcut the raw tree path (greedy, then random partial shortcuts)
  /// Raised: stop drawing samples (polled every 64), keeping the path found so far, if any.
  const std::atomic<bool>* cancel = nullptr;
};

namespace detail {

inline std::string point_text(const Vec2& p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

/// Exact clearance tests of points and segments against a workspace (its spatial index does the
/// rejection of far obstacles).
class ClearanceChecker {
 public:
  explicit ClearanceChecker(const world::Workspace& ws) : ws_(ws) {}

  /// Point valid and clearance >= req.
  bool point(const Vec2& p, double req) const { return ws_.point_clear(p, req); }

  /// Every point of [a, b] valid and at clearance >= req.
  bool segment(const Vec2& a, const Vec2& b, double req) const {
    return ws_.segment_valid(a, b) && ws_.segment_clear(a, b, req);
  }

  const world::Workspace& workspace() const noexcept { return ws_; }

 private:
  const world::Workspace& ws_;
};

/// Length of a polyline.
inline double polyline_length(const std::vector<Vec2>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

/// Greedy shortcutting: from each kept vertex jump to the farthest later vertex it sees.
inline void shortcut_greedy(std::vector<Vec2>& path, const ClearanceChecker& cc, double margin,
                            double req_first, double req_last) {
  if (path.size() <= 2) return;
  std::vector<Vec2> out;
  out.reserve(path.size());
  out.push_back(path.front());
  std::size_t i = 0;
  const std::size_t last = path.size() - 1;
  while (i < last) {
    std::size_t j = last;
    for (; j > i + 1; --j) {
      double req = margin;
      if (i == 0) req = std::min(req, req_first);
      if (j == last) req = std::min(req, req_last);
      if (cc.segment(path[i], path[j], req)) break;
    }
    out.push_back(path[j]);
    i = j;
  }
  path.swap(out);
}

/// Random partial shortcuts (points inside two different segments joined directly when that is collision
/// free and shorter), then a final greedy pass. Keeps the end points.
inline void shortcut_random(std::vector<Vec2>& path, const ClearanceChecker& cc, double margin,
                            double req_first, double req_last, Rng& rng, int rounds) {
  std::vector<Vec2> next;
  for (int round = 0; round < rounds && path.size() > 2; ++round) {
    const auto nseg = static_cast<std::int64_t>(path.size() - 1);
    auto i = static_cast<std::size_t>(rng.uniform_int(0, nseg - 1));
    auto j = static_cast<std::size_t>(rng.uniform_int(0, nseg - 1));
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    const double s = rng.uniform01();
    const double t = rng.uniform01();
    const Vec2 p = path[i] + s * (path[i + 1] - path[i]);
    const Vec2 q = path[j] + t * (path[j + 1] - path[j]);
    // Length of the part replaced: p -> path[i+1] -> ... -> path[j] -> q.
    double old_len = (path[i + 1] - p).norm() + (q - path[j]).norm();
    for (std::size_t k = i + 1; k < j; ++k) old_len += (path[k + 1] - path[k]).norm();
    if ((q - p).norm() >= old_len - 1e-12) continue;
    // p lies on the first segment: when i == 0 it may be as close to a wall as the start point is.
    double req = margin;
    if (i == 0) req = std::min(req, req_first);
    if (j + 1 == path.size() - 1) req = std::min(req, req_last);
    if (!cc.segment(p, q, req)) continue;
    next.clear();
    for (std::size_t k = 0; k <= i; ++k) next.push_back(path[k]);
    if ((p - path[i]).squaredNorm() > 0) next.push_back(p);
    if ((q - path[j + 1]).squaredNorm() > 0) next.push_back(q);
    for (std::size_t k = j + 1; k < path.size(); ++k) next.push_back(path[k]);
    path.swap(next);
  }
  shortcut_greedy(path, cc, margin, req_first, req_last);
}

}  // namespace detail

/// RRT* from `from` to `to` in the plane of `ws`; the path starts at `from` and ends exactly at `to`, keeps
/// clearance >= options.margin (see the file comment for end points closer than that) and is shortcut when
/// options.simplify. Returns nullopt when no path was found in options.iterations samples. Throws
/// InvalidArgument when `from` or `to` is out of bounds, in collision or not finite, or an option is bad.
inline std::optional<std::vector<Vec2>> rrt_star(const world::Workspace& ws, const Vec2& from, const Vec2& to,
                                                 const RrtStarOptions& options, Rng& rng) {
  if (!(options.range > 0.0) || !std::isfinite(options.range))
    throw InvalidArgument("rrt_star: range must be finite and > 0, got " + std::to_string(options.range));
  if (!(options.margin >= 0.0) || !std::isfinite(options.margin))
    throw InvalidArgument("rrt_star: margin must be finite and >= 0, got " + std::to_string(options.margin));
  if (!(options.goal_bias >= 0.0 && options.goal_bias <= 1.0))
    throw InvalidArgument("rrt_star: goal_bias must be in [0, 1], got " + std::to_string(options.goal_bias));
  if (options.iterations < 0)
    throw InvalidArgument("rrt_star: iterations must be >= 0, got " + std::to_string(options.iterations));
  if (!from.allFinite() || !ws.valid(from))
    throw InvalidArgument("rrt_star: from point " + detail::point_text(from) +
                          " is not valid (out of bounds or in collision)");
  if (!to.allFinite() || !ws.valid(to))
    throw InvalidArgument("rrt_star: to point " + detail::point_text(to) +
                          " is not valid (out of bounds or in collision)");

  const detail::ClearanceChecker cc(ws);
  const double margin = options.margin;
  const double req_from = std::min(margin, ws.clearance(from));
  const double req_to = std::min(margin, ws.clearance(to));

  if ((to - from).squaredNorm() == 0.0) return std::vector<Vec2>{from, to};
  if (options.simplify && cc.segment(from, to, std::min(req_from, req_to)))
    return std::vector<Vec2>{from, to};

  // Tree storage.
  std::vector<Vec2> pts;
  std::vector<int> parent;
  std::vector<double> cost;
  std::vector<double> req;  // per-node clearance requirement of incident edges
  std::vector<std::vector<int>> children;
  const auto cap = static_cast<std::size_t>(options.iterations) + 2;
  pts.reserve(cap);
  parent.reserve(cap);
  cost.reserve(cap);
  req.reserve(cap);
  children.reserve(cap);
  spatial::KdTree<2> kd;
  auto add_node = [&](const Vec2& p, int par, double c, double rq) {
    const auto id = static_cast<int>(pts.size());
    pts.push_back(p);
    parent.push_back(par);
    cost.push_back(c);
    req.push_back(rq);
    children.emplace_back();
    if (par >= 0) children[static_cast<std::size_t>(par)].push_back(id);
    kd.insert(static_cast<std::size_t>(id), {p.x(), p.y()});
    return id;
  };
  add_node(from, -1, 0.0, req_from);
  int goal = -1;

  const double k_rrt = std::numbers::e * (1.0 + 1.0 / 2.0);
  const Vec2 lo = ws.lo();
  const Vec2 hi = ws.hi();
  std::vector<spatial::KdTree<2>::Hit> hits;
  struct Cand {
    int id;
    double through;  // cost via this parent
    int ok;          // -1 unknown, 0 blocked, 1 free
  };
  std::vector<Cand> cands;
  std::vector<int> stack;

  auto edge_req = [&](int a, double rq_new) { return std::min(req[static_cast<std::size_t>(a)], rq_new); };

  for (int it = 0; it < options.iterations; ++it) {
    if (it % 64 == 63 && options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) break;
    const bool to_goal = rng.bernoulli(options.goal_bias);
    Vec2 q = to_goal ? to : Vec2(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
    const auto nearest = kd.nearest({q.x(), q.y()});
    if (!nearest) break;
    const Vec2 xn = pts[nearest->id];
    const double d = (q - xn).norm();
    if (d < 1e-12) continue;  // already in the tree (e.g. the target once reached)
    Vec2 xnew = d > options.range ? Vec2(xn + (q - xn) * (options.range / d)) : q;
    const bool is_target = (xnew - to).squaredNorm() == 0.0;
    if (is_target && goal >= 0) continue;
    const double rq_new = is_target ? req_to : margin;
    if (!cc.point(xnew, rq_new)) continue;

    // Alg. RRT*: k nearest neighbours, choose the cheapest collision-free parent.
    const double n = static_cast<double>(pts.size());
    auto k = static_cast<std::size_t>(std::ceil(k_rrt * std::log(n + 1.0)));
    k = std::clamp<std::size_t>(k, 1, pts.size());
    kd.k_nearest({xnew.x(), xnew.y()}, k, hits);
    if (hits.empty() || hits.front().distance < 1e-9) continue;  // duplicate point
    cands.clear();
    for (const auto& h : hits) {
      const auto id = static_cast<int>(h.id);
      cands.push_back({id, cost[h.id] + (pts[h.id] - xnew).norm(), -1});
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) {
      return x.through != y.through ? x.through < y.through : x.id < y.id;
    });
    int best = -1;
    double best_cost = kInf;
    for (auto& c : cands) {
      c.ok = cc.segment(pts[static_cast<std::size_t>(c.id)], xnew, edge_req(c.id, rq_new)) ? 1 : 0;
      if (c.ok) {
        best = c.id;
        best_cost = c.through;
        break;
      }
    }
    if (best < 0) continue;
    const int id = add_node(xnew, best, best_cost, rq_new);
    if (is_target) goal = id;

    // Rewire the neighbours through the new node when that is cheaper.
    for (auto& c : cands) {
      if (c.id == best) continue;
      const auto cid = static_cast<std::size_t>(c.id);
      const double via = best_cost + (pts[cid] - xnew).norm();
      if (via >= cost[cid] - 1e-12) continue;
      if (c.ok == 0) continue;  // same segment, already known blocked
      if (c.ok < 0 && !cc.segment(xnew, pts[cid], edge_req(c.id, rq_new))) continue;
      auto& sib = children[static_cast<std::size_t>(parent[cid])];
      sib.erase(std::find(sib.begin(), sib.end(), c.id));
      parent[cid] = id;
      children[static_cast<std::size_t>(id)].push_back(c.id);
      const double delta = via - cost[cid];
      stack.assign(1, c.id);
      while (!stack.empty()) {
        const auto v = static_cast<std::size_t>(stack.back());
        stack.pop_back();
        cost[v] += delta;
        for (int ch : children[v]) stack.push_back(ch);
      }
    }
  }

  if (goal < 0) {
    // No sample landed on the target: connect it to the cheapest visible near node.
    const double n = static_cast<double>(pts.size());
    auto k = static_cast<std::size_t>(std::ceil(k_rrt * std::log(n + 1.0)));
    k = std::clamp<std::size_t>(k, 1, pts.size());
    kd.k_nearest({to.x(), to.y()}, k, hits);
    int best = -1;
    double best_cost = kInf;
    for (const auto& h : hits) {
      const double c = cost[h.id] + (pts[h.id] - to).norm();
      if (c < best_cost && cc.segment(pts[h.id], to, edge_req(static_cast<int>(h.id), req_to))) {
        best = static_cast<int>(h.id);
        best_cost = c;
      }
    }
    if (best < 0) return std::nullopt;
    goal = add_node(to, best, best_cost, req_to);
  }

  std::vector<Vec2> path;
  for (int v = goal; v >= 0; v = parent[static_cast<std::size_t>(v)])
    path.push_back(pts[static_cast<std::size_t>(v)]);
  std::reverse(path.begin(), path.end());
  path.front() = from;
  path.back() = to;
  if (options.simplify) {
    detail::shortcut_greedy(path, cc, margin, req_from, req_to);
    detail::shortcut_random(path, cc, margin, req_from, req_to, rng,
                            40 * static_cast<int>(path.size()) + 100);
  }
  return path;
}

}  // namespace lgsst::geometric
