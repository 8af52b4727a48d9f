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

/// Throws InvalidArgument for a bad option or end point of rrt_star().
inline void validate_rrt_star(const world::Workspace& ws, const Vec2& from, const Vec2& to,
                              const RrtStarOptions& options) {
  if (!(options.range > 0.0) || !std::isfinite(options.range))
    throw InvalidArgument("rrt_star: range must be finite and > 0, got " + std::to_string(options.range));
  if (!(options.margin >= 0.0) || !std::isfinite(options.margin))
    throw InvalidArgument("rrt_star: margin must be finite and >= 0, got " + std::to_string(options.margin));
  if (!(options.goal_bias >= 0.0 && options.goal_bias <= 1.0))
    throw InvalidArgument("rrt_star: goal_bias must be in [0, 1], got " + std::to_string(options.goal_bias));
  if (options.iterations < 0)
    throw InvalidArgument("rrt_star: iterations must be >= 0, got " + std::to_string(options.iterations));
  if (!from.allFinite() || !ws.valid(from))
    throw InvalidArgument("rrt_star: from point " + point_text(from) +
                          " is not valid (out of bounds or in collision)");
  if (!to.allFinite() || !ws.valid(to))
    throw InvalidArgument("rrt_star: to point " + point_text(to) +
                          " is not valid (out of bounds or in collision)");
}

/// The RRT* tree: points with parent, cost from the root and the clearance their incident edges need,
/// children lists (for pushing a cost change down after a rewire) and a k-d tree over the points.
class RrtStarTree {
 public:
  RrtStarTree(const ClearanceChecker& cc, std::size_t capacity) : cc_(cc) {
    pts_.reserve(capacity);
    parent_.reserve(capacity);
    cost_.reserve(capacity);
    req_.reserve(capacity);
    children_.reserve(capacity);
  }

  std::size_t size() const noexcept { return pts_.size(); }
  const Vec2& point(std::size_t id) const { return pts_[id]; }

  int add(const Vec2& p, int par, double c, double rq) {
    const auto id = static_cast<int>(pts_.size());
    pts_.push_back(p);
    parent_.push_back(par);
    cost_.push_back(c);
    req_.push_back(rq);
    children_.emplace_back();
    if (par >= 0) children_[static_cast<std::size_t>(par)].push_back(id);
    kd_.insert(static_cast<std::size_t>(id), {p.x(), p.y()});
    return id;
  }

  /// The node nearest to q, if any.
  auto nearest(const Vec2& q) const { return kd_.nearest({q.x(), q.y()}); }

  /// Karaman & Frazzoli's k = ceil(e (1 + 1/d) log(n + 1)), d = 2, at most n: the k nearest of p into hits_.
  void k_nearest(const Vec2& p) {
    constexpr double k_rrt = std::numbers::e * (1.0 + 1.0 / 2.0);
    auto k = static_cast<std::size_t>(std::ceil(k_rrt * std::log(static_cast<double>(pts_.size()) + 1.0)));
    k = std::clamp<std::size_t>(k, 1, pts_.size());
    kd_.k_nearest({p.x(), p.y()}, k, hits_);
  }

  /// One RRT* extension to xnew (clearance rq_new on its edges): the cheapest collision-free parent
  /// among the k nearest, then the neighbours rewired through the new node. Returns the new node's
  /// id, or -1 (a duplicate point or no visible parent).
  int extend(const Vec2& xnew, double rq_new) {
    k_nearest(xnew);
    if (hits_.empty() || hits_.front().distance < 1e-9) return -1;  // duplicate point
    cands_.clear();
    for (const auto& h : hits_)
      cands_.push_back({static_cast<int>(h.id), cost_[h.id] + (pts_[h.id] - xnew).norm(), -1});
    std::sort(cands_.begin(), cands_.end(), [](const Cand& x, const Cand& y) {
      return x.through != y.through ? x.through < y.through : x.id < y.id;
    });
    for (auto& c : cands_) {
      c.ok = cc_.segment(pts_[static_cast<std::size_t>(c.id)], xnew, edge_req(c.id, rq_new)) ? 1 : 0;
      if (c.ok) {
        const int id = add(xnew, c.id, c.through, rq_new);
        rewire(id, c.id, rq_new);
        return id;
      }
    }
    return -1;
  }

  /// When no sample landed on the target: the target joined to the near node through which it is
  /// cheapest and visible. Returns its id, or -1.
  int connect(const Vec2& to, double req_to) {
    k_nearest(to);
    int best = -1;
    double best_cost = kInf;
    for (const auto& h : hits_) {
      const double c = cost_[h.id] + (pts_[h.id] - to).norm();
      if (c < best_cost && cc_.segment(pts_[h.id], to, edge_req(static_cast<int>(h.id), req_to))) {
        best = static_cast<int>(h.id);
        best_cost = c;
      }
    }
    return best < 0 ? -1 : add(to, best, best_cost, req_to);
  }

  /// The points from the root to node `id`.
  std::vector<Vec2> path_to(int id) const {
    std::vector<Vec2> path;
    for (int v = id; v >= 0; v = parent_[static_cast<std::size_t>(v)])
      path.push_back(pts_[static_cast<std::size_t>(v)]);
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  struct Cand {
    int id;
    double through;  // cost via this parent
    int ok;          // -1 unknown, 0 blocked, 1 free
  };

  double edge_req(int a, double rq_new) const { return std::min(req_[static_cast<std::size_t>(a)], rq_new); }

  /// RRT*'s rewire: every candidate (the k nearest of node `id`) that is cheaper through `id` and
  /// sees it gets `id` as parent; its subtree's costs follow.
  void rewire(int id, int parent_of_id, double rq_new) {
    const Vec2 xnew = pts_[static_cast<std::size_t>(id)];
    const double base = cost_[static_cast<std::size_t>(id)];
    for (auto& c : cands_) {
      if (c.id == parent_of_id) continue;
      const auto cid = static_cast<std::size_t>(c.id);
      const double via = base + (pts_[cid] - xnew).norm();
      if (via >= cost_[cid] - 1e-12) continue;
      if (c.ok == 0) continue;  // same segment, already known blocked
      if (c.ok < 0 && !cc_.segment(xnew, pts_[cid], edge_req(c.id, rq_new))) continue;
      auto& sib = children_[static_cast<std::size_t>(parent_[cid])];
      sib.erase(std::find(sib.begin(), sib.end(), c.id));
      parent_[cid] = id;
      children_[static_cast<std::size_t>(id)].push_back(c.id);
      const double delta = via - cost_[cid];
      stack_.assign(1, c.id);
      while (!stack_.empty()) {
        const auto v = static_cast<std::size_t>(stack_.back());
        stack_.pop_back();
        cost_[v] += delta;
        for (int ch : children_[v]) stack_.push_back(ch);
      }
    }
  }

  const ClearanceChecker& cc_;
  std::vector<Vec2> pts_;
  std::vector<int> parent_;
  std::vector<double> cost_;
  std::vector<double> req_;  // per-node clearance requirement of incident edges
  std::vector<std::vector<int>> children_;
  spatial::KdTree<2> kd_;
  std::vector<spatial::KdTree<2>::Hit> hits_;  // buffers reused by every extension
  std::vector<Cand> cands_;
  std::vector<int> stack_;
};

}  // namespace detail

/// RRT* from `from` to `to` in the plane of `ws`; the path starts at `from` and ends exactly at `to`, keeps
/// clearance >= options.margin (see the file comment for end points closer than that) and is shortcut when
/// options.simplify. Returns nullopt when no path was found in options.iterations samples. Throws
/// InvalidArgument when `from` or `to` is out of bounds, in collision or not finite, or an option is bad.
inline std::optional<std::vector<Vec2>> rrt_star(const world::Workspace& ws, const Vec2& from, const Vec2& to,
                                                 const RrtStarOptions& options, Rng& rng) {
  detail::validate_rrt_star(ws, from, to, options);
  const detail::ClearanceChecker cc(ws);
  const double margin = options.margin;
  const double req_from = std::min(margin, ws.clearance(from));
  const double req_to = std::min(margin, ws.clearance(to));
  if ((to - from).squaredNorm() == 0.0) return std::vector<Vec2>{from, to};
  if (options.simplify && cc.segment(from, to, std::min(req_from, req_to)))
    return std::vector<Vec2>{from, to};

  detail::RrtStarTree tree(cc, static_cast<std::size_t>(options.iterations) + 2);
  tree.add(from, -1, 0.0, req_from);
  int goal = -1;
  const Vec2 lo = ws.lo();
  const Vec2 hi = ws.hi();
  for (int it = 0; it < options.iterations; ++it) {
    if (it % 64 == 63 && options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) break;
    const bool to_goal = rng.bernoulli(options.goal_bias);
    const Vec2 q = to_goal ? to : Vec2(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
    const auto nearest = tree.nearest(q);
    if (!nearest) break;
    const Vec2 xn = tree.point(nearest->id);
    const double d = (q - xn).norm();
    if (d < 1e-12) continue;  // already in the tree (e.g. the target once reached)
    const Vec2 xnew = d > options.range ? Vec2(xn + (q - xn) * (options.range / d)) : q;
    const bool is_target = (xnew - to).squaredNorm() == 0.0;
    if (is_target && goal >= 0) continue;
    const double rq_new = is_target ? req_to : margin;
    if (!cc.point(xnew, rq_new)) continue;
    const int id = tree.extend(xnew, rq_new);
    if (is_target && id >= 0) goal = id;
  }
  if (goal < 0) goal = tree.connect(to, req_to);
  if (goal < 0) return std::nullopt;

  std::vector<Vec2> path = tree.path_to(goal);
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
