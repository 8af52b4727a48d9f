#pragma once
/// \file CandidatePlans (Alg. 2): the orders in which the goal regions of the fragment (Eq. fragment) may be
/// visited.
///
/// The paper enumerates every permutation and drops those that violate a precedence "goal i's window closes
/// before goal j's opens". This implementation goes further, in three ways that never drop a feasible order:
///  - precedences prune a depth-first search instead of filtering n! permutations;
///  - a deadline test removes orders that cannot meet the windows even driving straight lines at top speed.
///    The earliest time the robot can be inside goal g after goal p is
///        t_g >= max(a_g, t_p + gap(p, g) / v_max),
///    gap = Euclidean distance between the two regions (0 when they overlap; from the start point for the
///    first goal). By induction this is a lower bound of any trajectory's visiting time, so "t_g > b_g"
///    proves the order infeasible;
///  - two goals on the same region with ordered windows are visited in window order (an order that swaps
///    them is met by no trajectory that the kept order does not also meet: see candidate_plans());
///  - survivors are ranked by the sum of those gaps, a lower bound of the path length (ties: lexicographic);
///  - once max_orders orders are kept, a branch whose length bound (the prefix's gaps plus, for every goal
///    still to visit, the smallest gap into it) exceeds the worst kept order's is cut (branch and bound):
///    none of its orders could be kept, so the kept orders are exactly those of the full enumeration, found
///    in a fraction of the nodes when many orders are feasible (goals with wide windows).
///
/// Counting: a pruned DFS branch removes every complete order below it, so pruned_by_* count complete orders
/// ((n - depth - 1)! per pruned child) and feasible + pruned_by_precedence + pruned_by_deadline +
/// pruned_by_rank = n! when the enumeration is complete. At one position the precedence test runs before
/// the deadline test, and both before the rank bound.
///
/// Goals are numbered from 0 (their index in `goals`) in every message, as in `CandidateOrder::order`.

#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace lgsst::task {

/// One visiting order that survived Alg. 2 and the deadline test.
struct CandidateOrder {
  std::vector<int> order;        ///< goal indices in visiting order
  double lower_bound = 0.0;      ///< straight-line length lower bound (m): start -> region -> region ...
  double earliest_finish = 0.0;  ///< lower bound of the time the last goal can be reached (s)
  int alternative = 0;  ///< which alternative of the either-or goals (TaskWorld::goals_of); 0 without
};

/// Result of candidate_plans(): the surviving orders, best-ranked first, and why the others were removed.
struct CandidatePlans {
  std::vector<CandidateOrder> orders;      ///< best-ranked first (at most CandidateOptions::max_orders)
  std::uint64_t permutations = 0;          ///< n! (saturating at UINT64_MAX)
  std::uint64_t pruned_by_precedence = 0;  ///< complete orders removed because they break a precedence
  std::uint64_t pruned_by_deadline = 0;    ///< complete orders removed because a window cannot be met
  std::uint64_t pruned_by_rank = 0;  ///< complete orders not enumerated: they could not rank among the kept
  std::uint64_t feasible = 0;        ///< enumerated orders surviving both tests (>= orders.size())
  bool complete = true;  ///< false when CandidateOptions::max_nodes or ::deadline stopped the search
  std::vector<std::pair<int, int>> precedences;  ///< (i, j): goal i must be visited before goal j
  std::string explanation;                       ///< human-readable: precedences, deadline failures, summary
};

/// A precedence the caller knows beyond the windows' own (goal `before` is visited before goal
/// `after`), and why (for the explanation).
struct KnownPrecedence {
  int before = -1, after = -1;
  std::string why;
};

/// Options of candidate_plans().
struct CandidateOptions {
  bool prune_deadlines = true;  ///< apply the straight-line, top-speed deadline test
  bool prune_rank = true;  ///< branch and bound on the length bound once max_orders are kept (same orders)
  std::size_t max_orders = 100000;  ///< keep at most this many (the best-ranked) orders
  std::uint64_t max_nodes =
      50000000;  ///< DFS node budget: a guard against hanging on huge unconstrained sets
  /// Wall-clock limit of the search (checked every 65,536 nodes); the planner passes its own.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Precedences the task layer knows (beyond the paper; TaskWorld's stay-within goals), each of
  /// which must drop orders only, never every order a trajectory meets. One that would close a cycle
  /// with those already there (the windows' own first, then these in turn) is skipped.
  std::vector<KnownPrecedence> known;
};

namespace detail {

/// Whether two regions are the same set (same kind and parameters).
inline bool same_region(const Region& p, const Region& q) noexcept {
  if (p.kind != q.kind) return false;
  if (p.kind == Region::Kind::Circle) return p.center == q.center && p.radius == q.radius;
  if (p.kind == Region::Kind::Polygon) {
    if (p.vertex_count != q.vertex_count) return false;
    for (std::size_t i = 0; i < p.vertex_count; ++i)
      if (p.vertices[i] != q.vertices[i]) return false;
    return true;
  }
  return p.min == q.min && p.max == q.max;
}

/// Euclidean distance between two regions (0 when they overlap); exact for disc/box pairs, a lower
/// bound when a polygon is involved.
inline double region_gap(const Region& p0, const Region& q0) noexcept {
  using K = Region::Kind;
  // A polygon counts as its bounding box: a lower bound of the gap, as deadline pruning needs.
  auto hull = [](const Region& r) { return r.kind == K::Polygon ? Region::box(r.min, r.max) : r; };
  const Region p = hull(p0), q = hull(q0);
  if (p.kind == K::Circle && q.kind == K::Circle)
    return std::max(0.0, (p.center - q.center).norm() - p.radius - q.radius);
  if (p.kind == K::Box && q.kind == K::Box) {
    const double dx = std::max({0.0, q.min.x() - p.max.x(), p.min.x() - q.max.x()});
    const double dy = std::max({0.0, q.min.y() - p.max.y(), p.min.y() - q.max.y()});
    return std::hypot(dx, dy);
  }
  const Region& disc = p.kind == K::Circle ? p : q;
  const Region& box = p.kind == K::Circle ? q : p;
  return std::max(0.0, box.distance(disc.center) - disc.radius);
}

inline std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) noexcept {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
    return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}
inline std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) noexcept {
  return b > std::numeric_limits<std::uint64_t>::max() - a ? std::numeric_limits<std::uint64_t>::max()
                                                           : a + b;
}

inline std::string goal_text(std::span<const TimedGoal> goals, int i) {
  const auto& g = goals[static_cast<std::size_t>(i)];
  return "goal " + std::to_string(i) + " [" + format_significant(g.a) + "," + format_significant(g.b) + "]";
}

/// Depth-first enumeration state of candidate_plans().
struct CandidateSearch {
  std::span<const TimedGoal> goals;
  Vec2 start;
  double inv_speed = 0.0;
  CandidateOptions options;
  std::vector<std::uint64_t> pred_mask;  // pred_mask[j]: goals that must come before j
  std::vector<double> start_gap;         // gap start -> goal
  std::vector<double> gap;               // n x n region gaps
  std::vector<double> min_in;            // smallest gap into each goal (from the start or any other goal)
  std::vector<std::uint64_t> factorial;  // saturating k!
  std::vector<int> prefix;
  std::vector<CandidateOrder> heap;  // max-heap by "worse"
  CandidatePlans* out = nullptr;
  std::uint64_t nodes = 0;
  bool stopped_by_deadline = false;
  // Most informative deadline failure: deepest, then least late.
  int fail_depth = -1;
  double fail_late = kInf;
  double fail_time = 0.0;
  int fail_goal = -1;
  std::vector<int> fail_prefix;

  std::size_t n() const noexcept { return goals.size(); }

  // Rank: shorter length bound first, ties lexicographic.
  static bool ranks_before(double length, const std::vector<int>& order, const CandidateOrder& y) noexcept {
    if (length != y.lower_bound) return length < y.lower_bound;
    return order < y.order;
  }
  static bool worse(const CandidateOrder& x, const CandidateOrder& y) noexcept {
    return ranks_before(x.lower_bound, x.order, y);  // heap top = the worst kept order
  }

  // Deadline tolerance: floating error in gap/v must never remove a feasible order.
  static bool misses(double arrival, double deadline) noexcept {
    return arrival > deadline + 1e-9 * std::max(1.0, std::abs(deadline));
  }

  void keep(double length, double finish) {
    if (heap.size() < options.max_orders) {
      heap.push_back(CandidateOrder{prefix, length, finish, 0});
      std::push_heap(heap.begin(), heap.end(), worse);
      return;
    }
    if (heap.empty()) return;
    // Compared before anything is copied: most orders of a large enumeration are not kept.
    if (!ranks_before(length, prefix, heap.front())) return;
    std::pop_heap(heap.begin(), heap.end(), worse);
    heap.back().order.assign(prefix.begin(), prefix.end());  // reuses the evicted order's storage
    heap.back().lower_bound = length;
    heap.back().earliest_finish = finish;
    std::push_heap(heap.begin(), heap.end(), worse);
  }

  // True when every order below a prefix of length bound `bound` ranks after the worst kept order (the
  // tolerance keeps an order whose true length equals the bound up to rounding).
  bool cannot_rank(double bound) const noexcept {
    if (!options.prune_rank || heap.size() < options.max_orders || heap.empty()) return false;
    const double worst = heap.front().lower_bound;
    return bound > worst + 1e-9 * std::max(1.0, std::abs(worst));
  }

  void dfs(std::uint64_t placed, int last, double time, double length, double rest) {
    const std::size_t depth = prefix.size();
    if (depth == n()) {
      out->feasible = saturating_add(out->feasible, 1);
      keep(length, time);
      return;
    }
    const std::uint64_t below = factorial[n() - depth - 1];  // complete orders under one child
    for (std::size_t g = 0; g < n(); ++g) {
      const std::uint64_t bit = std::uint64_t{1} << g;
      if (placed & bit) continue;
      if (++nodes > options.max_nodes ||
          ((nodes & 0xFFFF) == 0 && std::chrono::steady_clock::now() >= options.deadline)) {
        out->complete = false;
        stopped_by_deadline = nodes <= options.max_nodes;
        return;
      }
      // Alg. 2 line 8 (no_violation): a goal that must come first is still unvisited.
      if (pred_mask[g] & ~placed) {
        out->pruned_by_precedence = saturating_add(out->pruned_by_precedence, below);
        continue;
      }
      const double d = last < 0 ? start_gap[g] : gap[static_cast<std::size_t>(last) * n() + g];
      const TimedGoal& goal = goals[g];
      const double arrival = std::max(goal.a, time + d * inv_speed);
      if (options.prune_deadlines && misses(arrival, goal.b)) {
        out->pruned_by_deadline = saturating_add(out->pruned_by_deadline, below);
        const double late = arrival - goal.b;
        const int dep = static_cast<int>(depth);
        if (dep > fail_depth || (dep == fail_depth && late < fail_late)) {
          fail_depth = dep;
          fail_late = late;
          fail_time = arrival;
          fail_goal = static_cast<int>(g);
          fail_prefix = prefix;
        }
        continue;
      }
      // Branch and bound: the gaps still to drive are at least the smallest gap into each remaining goal.
      const double rest_after = rest - min_in[g];
      if (cannot_rank(length + d + std::max(0.0, rest_after))) {
        out->pruned_by_rank = saturating_add(out->pruned_by_rank, below);
        continue;
      }
      prefix.push_back(static_cast<int>(g));
      dfs(placed | bit, static_cast<int>(g), arrival, length + d, rest_after);
      prefix.pop_back();
      if (!out->complete) return;
    }
  }
};

}  // namespace detail

/// Alg. 2 (CandidatePlans) with precedence-pruned DFS, a straight-line deadline test and ranking.
/// Throws InvalidArgument for a bad goal window, a non-positive speed or more than 64 goals; an infeasible
/// set gives empty `orders` and says why in `explanation`.
inline CandidatePlans candidate_plans(std::span<const TimedGoal> goals, const Vec2& start, double max_speed,
                                      CandidateOptions options = {}) {
  const std::size_t n = goals.size();
  if (n > 64) throw InvalidArgument("candidate_plans: at most 64 goals, got " + std::to_string(n), "spec");
  if (!(max_speed > 0.0))
    throw InvalidArgument("candidate_plans: max_speed must be > 0, got " + format_significant(max_speed));
  if (!start.allFinite()) throw InvalidArgument("candidate_plans: start is not finite");
  for (std::size_t i = 0; i < n; ++i) {
    const TimedGoal& g = goals[i];
    if (!std::isfinite(g.a) || std::isnan(g.b) || g.a < 0.0 || g.a > g.b)
      throw InvalidArgument("candidate_plans: " + detail::goal_text(goals, static_cast<int>(i)) +
                            " has an invalid window (need 0 <= a <= b)");
    if (!g.region.center.allFinite() || !(g.region.radius >= 0.0))
      throw InvalidArgument("candidate_plans: goal " + std::to_string(i) + " has an invalid region");
  }

  CandidatePlans out;
  detail::CandidateSearch s;
  s.goals = goals;
  s.start = start;
  s.inv_speed = std::isinf(max_speed) ? 0.0 : 1.0 / max_speed;
  s.options = options;
  s.out = &out;
  s.factorial.assign(n + 1, 1);
  for (std::size_t k = 1; k <= n; ++k) s.factorial[k] = detail::saturating_mul(s.factorial[k - 1], k);
  out.permutations = s.factorial[n];

  // Alg. 2 lines 2-5: i before j when i's window closes strictly before j's opens. Touching windows
  // ([6,20], [20,30]) allow a visit of both at t = 20, so they give no precedence; an unbounded goal
  // (b = inf) never has to come first, and one with a = 0 (the paper's F phi) never has to come later either.
  // (An unbounded F[a,inf] with a > b_i does come after i: the same rule, and still a true precedence.)
  s.pred_mask.assign(n, 0);
  std::string text;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && goals[i].b < goals[j].a) {
        out.precedences.emplace_back(static_cast<int>(i), static_cast<int>(j));
        s.pred_mask[j] |= std::uint64_t{1} << i;
        text += detail::goal_text(goals, static_cast<int>(i)) + " must precede " +
                detail::goal_text(goals, static_cast<int>(j)) + ": its window closes first\n";
      }

  // Beyond the paper: two goals on the same region whose windows are ordered (a_i <= a_j, b_i <= b_j;
  // equal windows by index) are visited in window order. This drops orders, never a trajectory: if j
  // is visited first, at t_j < t_i, then t_j >= a_j >= a_i and t_j < t_i <= b_i, so t_j is in i's window,
  // and likewise t_i in j's: the same trajectory meets the order with i first. (A bounded recurrence
  // unrolls into such visits: issue-recurrence keeps 8 of its 18 orders.)
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || !detail::same_region(goals[i].region, goals[j].region)) continue;
      const bool first = goals[i].a < goals[j].a || (goals[i].a == goals[j].a && goals[i].b < goals[j].b) ||
                         (goals[i].a == goals[j].a && goals[i].b == goals[j].b && i < j);
      if (!first || !(goals[i].b <= goals[j].b) || goals[i].b < goals[j].a) continue;  // the latter: above
      out.precedences.emplace_back(static_cast<int>(i), static_cast<int>(j));
      s.pred_mask[j] |= std::uint64_t{1} << i;
      text += detail::goal_text(goals, static_cast<int>(i)) + " goes before " +
              detail::goal_text(goals, static_cast<int>(j)) + ": the same region, the earlier window\n";
    }

  // The caller's precedences, each unless the goal it puts later already (transitively) precedes the
  // other: a cycle would remove every order. `before[j]`: the goals known to come before j.
  if (!options.known.empty()) {
    std::vector<std::uint64_t> before(s.pred_mask);
    for (std::size_t k = 0; k < n; ++k)  // transitive closure (n <= 64: n^2 mask operations)
      for (std::size_t j = 0; j < n; ++j)
        if (before[j] >> k & 1U) before[j] |= before[k];
    for (const KnownPrecedence& p : options.known) {
      if (p.before < 0 || p.after < 0 || static_cast<std::size_t>(p.before) >= n ||
          static_cast<std::size_t>(p.after) >= n || p.before == p.after)
        throw InvalidArgument("candidate_plans: known precedence (" + std::to_string(p.before) + ", " +
                              std::to_string(p.after) + ") names no pair of the " + std::to_string(n) +
                              " goals");
      const auto i = static_cast<std::size_t>(p.before), j = static_cast<std::size_t>(p.after);
      if (before[i] >> j & 1U) continue;       // j already comes before i
      if (s.pred_mask[j] >> i & 1U) continue;  // already known
      s.pred_mask[j] |= std::uint64_t{1} << i;
      out.precedences.emplace_back(p.before, p.after);
      text += detail::goal_text(goals, p.before) + " goes before " + detail::goal_text(goals, p.after) +
              ": " + p.why + "\n";
      for (std::size_t k = 0; k < n; ++k)
        if (k == j || (before[k] >> j & 1U)) before[k] |= before[i] | (std::uint64_t{1} << i);
    }
  }

  s.start_gap.resize(n);
  s.gap.assign(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.start_gap[i] = goals[i].region.distance(start);
    for (std::size_t j = 0; j < n; ++j)
      s.gap[i * n + j] = detail::region_gap(goals[i].region, goals[j].region);
  }
  s.min_in.assign(n, kInf);
  double rest = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    s.min_in[j] = s.start_gap[j];
    for (std::size_t i = 0; i < n; ++i)
      if (i != j) s.min_in[j] = std::min(s.min_in[j], s.gap[i * n + j]);
    rest += s.min_in[j];
  }
  s.prefix.reserve(n);
  s.dfs(0, -1, 0.0, 0.0, rest);

  std::sort_heap(s.heap.begin(), s.heap.end(), detail::CandidateSearch::worse);
  out.orders = std::move(s.heap);

  if (s.fail_goal >= 0) {
    std::string after = "start";
    for (int k : s.fail_prefix) after += " -> " + std::to_string(k);
    const std::string why = detail::goal_text(goals, s.fail_goal) +
                            " cannot be reached before t=" + format_significant(s.fail_time) + " (after " +
                            after + ", straight lines at " + format_significant(max_speed) + " m/s)";
    text += out.feasible == 0 ? "no order meets the deadlines: " + why + "\n"
                              : "deadline pruning example: " + why + "\n";
  }
  text += std::to_string(out.feasible) + " of " + std::to_string(out.permutations) +
          " orders survive: " + std::to_string(out.pruned_by_precedence) + " removed by precedence, " +
          std::to_string(out.pruned_by_deadline) + " by deadlines";
  if (out.pruned_by_rank > 0)
    text += ", " + std::to_string(out.pruned_by_rank) +
            " not enumerated (they could not rank among the best " + std::to_string(options.max_orders) + ")";
  if (out.orders.size() < out.feasible) text += ", best " + std::to_string(out.orders.size()) + " kept";
  if (!out.complete)
    text +=
        s.stopped_by_deadline
            ? "; search stopped at the time limit after " + std::to_string(s.nodes) + " nodes (incomplete)"
            : "; search stopped after " + std::to_string(options.max_nodes) + " nodes (incomplete)";
  out.explanation = std::move(text);
  return out;
}

}  // namespace lgsst::task
