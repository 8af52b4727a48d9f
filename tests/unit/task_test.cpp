#include <chrono>
#include <lgsst/core/random.hpp>
#include <lgsst/task/candidate_plans.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <vector>

#include "catch.hpp"

using lgsst::Region;
using lgsst::TimedGoal;
using lgsst::Vec2;
using lgsst::task::CandidateOptions;

namespace {

TimedGoal disc(double x, double y, double a, double b, double r = 0.3) {
  TimedGoal g;
  g.region = Region::circle(Vec2(x, y), r);
  g.a = a;
  g.b = b;
  return g;
}

std::vector<TimedGoal> exp2_goals() {
  return {disc(0.5, 4, 0, 3), disc(5, 4, 6, 20), disc(10, 4, 20, 40), disc(10, 1, 35, 65)};
}
std::vector<TimedGoal> exp3_goals() {
  return {disc(0.5, 4, 0, 2), disc(5, 4, 6, 20),        disc(4, 1, 20, 30),
          disc(1, 1, 25, 90), disc(1.25, 3.5, 30, 120), disc(4, 6, 35, 150)};
}

std::set<std::vector<int>> order_set(const lgsst::task::CandidatePlans& p) {
  std::set<std::vector<int>> s;
  for (const auto& o : p.orders) s.insert(o.order);
  return s;
}

/// Brute force with the same rules, written independently: walk every permutation, stop at the first
/// position that breaks a precedence (checked first) or a deadline, and count it there.
struct Oracle {
  std::set<std::vector<int>> survivors;
  std::map<std::vector<int>, double> bound;
  std::uint64_t by_precedence = 0, by_deadline = 0, total = 0;
};

Oracle brute_force(const std::vector<TimedGoal>& goals, const Vec2& start, double v, bool deadlines) {
  Oracle o;
  const int n = static_cast<int>(goals.size());
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  auto gap = [&](int i,
                 int j) {  // region to region, both discs or boxes, by dense sampling of neither: exact
    const Region& p = goals[static_cast<std::size_t>(i)].region;
    const Region& q = goals[static_cast<std::size_t>(j)].region;
    return lgsst::task::detail::region_gap(p, q);
  };
  do {
    ++o.total;
    double t = 0, len = 0;
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      const int g = perm[static_cast<std::size_t>(k)];
      for (int m = k + 1; m < n; ++m) {
        const int later = perm[static_cast<std::size_t>(m)];
        if (goals[static_cast<std::size_t>(later)].b < goals[static_cast<std::size_t>(g)].a) {
          ok = false;
        }
      }
      if (!ok) {
        ++o.by_precedence;
        break;
      }
      const double d = k == 0 ? goals[static_cast<std::size_t>(g)].region.distance(start)
                              : gap(perm[static_cast<std::size_t>(k - 1)], g);
      t = std::max(goals[static_cast<std::size_t>(g)].a, t + d / v);
      len += d;
      if (deadlines && t > goals[static_cast<std::size_t>(g)].b +
                               1e-9 * std::max(1.0, goals[static_cast<std::size_t>(g)].b)) {
        ok = false;
        ++o.by_deadline;
      }
    }
    if (ok) {
      o.survivors.insert(perm);
      o.bound[perm] = len;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return o;
}

}  // namespace

TEST_CASE("candidate_plans: paper experiment 2", "[task]") {
  const auto goals = exp2_goals();
  const auto p = lgsst::task::candidate_plans(goals, Vec2(0.5, 1.0), 1.5);
  // Precedences: goal 0 [0,3] before all; goal 1 [6,20] before goal 3 [35,65]. [6,20] and [20,40] touch:
  // none.
  const std::vector<std::pair<int, int>> prec{{0, 1}, {0, 2}, {0, 3}, {1, 3}};
  REQUIRE(p.precedences == prec);
  REQUIRE(p.permutations == 24);
  // Paper's Alg. 2 alone leaves 0123, 0132, 0213. The deadline test removes 0213 (goal 1 closes at 20 but
  // goal 2 opens at 20 and lies 4.4 m away). 0132 remains: goal 3 at t >= 35, goal 2 at t >= 36.6 <= 40.
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1, 2, 3}, {0, 1, 3, 2}});
  REQUIRE(p.orders.front().order == std::vector<int>{0, 1, 2, 3});
  // Hand-worked bound: 2.7 (start to G0) + 3.9 + 4.4 + 2.4.
  REQUIRE(p.orders.front().lower_bound == Approx(2.7 + 3.9 + 4.4 + 2.4));
  REQUIRE(p.orders.front().earliest_finish == Approx(35.0));
  REQUIRE(p.orders[1].earliest_finish == Approx(35.0 + 2.4 / 1.5));
  REQUIRE(p.pruned_by_precedence + p.pruned_by_deadline + p.feasible == 24);
  REQUIRE(p.pruned_by_deadline == 1);
  REQUIRE(p.explanation.find("goal 1 [6,20] must precede goal 3 [35,65]: its window closes first") !=
          std::string::npos);

  // Without the deadline test: exactly the paper's Alg. 2.
  CandidateOptions o;
  o.prune_deadlines = false;
  const auto q = lgsst::task::candidate_plans(goals, Vec2(0.5, 1.0), 1.5, o);
  REQUIRE(order_set(q) == std::set<std::vector<int>>{{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}});
  REQUIRE(q.pruned_by_deadline == 0);
  REQUIRE(q.pruned_by_precedence == 21);
}

TEST_CASE("candidate_plans: paper experiment 3 (3! orders, checked by brute force)", "[task]") {
  const auto goals = exp3_goals();
  const Vec2 start(0.1, 4.0);
  const auto p = lgsst::task::candidate_plans(goals, start, 1.5);
  const auto oracle = brute_force(goals, start, 1.5, true);
  REQUIRE(order_set(p) == oracle.survivors);
  // The paper counts 3! = 6 (goals 0, 1, 2 fixed, then 3, 4, 5 in any order). Two more are feasible:
  // 0 1 3 2 {4 5}: at (1,1) at t >= 25, then 2.4 m to (4,1) by t = 30 takes 1.6 s at 1.5 m/s.
  REQUIRE(p.orders.size() == 8);
  int paper_like = 0;
  for (const auto& o : p.orders) {
    const std::vector<int> head(o.order.begin(), o.order.begin() + 3);
    REQUIRE((head == std::vector<int>{0, 1, 2} || head == std::vector<int>{0, 1, 3}));
    paper_like += head == std::vector<int>{0, 1, 2};
    REQUIRE(o.lower_bound == Approx(oracle.bound.at(o.order)));
  }
  REQUIRE(paper_like == 6);
  REQUIRE(p.pruned_by_precedence == oracle.by_precedence);
  REQUIRE(p.pruned_by_deadline == oracle.by_deadline);
  REQUIRE(p.permutations == 720);
  // Ranked by lower bound, then lexicographically.
  for (std::size_t i = 1; i < p.orders.size(); ++i) {
    const auto& x = p.orders[i - 1];
    const auto& y = p.orders[i];
    REQUIRE((x.lower_bound < y.lower_bound || (x.lower_bound == y.lower_bound && x.order < y.order)));
  }
  // [6,20] and [20,30] touch: no precedence between goals 1 and 2; [20,30] closes before [35,150] opens.
  const auto& pr = p.precedences;
  REQUIRE(std::find(pr.begin(), pr.end(), std::pair<int, int>{1, 2}) == pr.end());
  REQUIRE(std::find(pr.begin(), pr.end(), std::pair<int, int>{2, 1}) == pr.end());
  REQUIRE(std::find(pr.begin(), pr.end(), std::pair<int, int>{2, 5}) != pr.end());
  REQUIRE(std::find(pr.begin(), pr.end(), std::pair<int, int>{2, 4}) == pr.end());  // 30 < 30 is false
  // The order 0,2,1,... is removed by the deadline test, not by precedence.
  REQUIRE(p.pruned_by_deadline > 0);
}

TEST_CASE("candidate_plans: touching and overlapping windows give no precedence", "[task]") {
  const std::vector<TimedGoal> goals{disc(1, 0, 6, 20), disc(2, 0, 20, 30)};
  auto p = lgsst::task::candidate_plans(goals, Vec2(0, 0), 100.0);
  REQUIRE(p.precedences.empty());
  // Goal 1 first, then goal 0: arrive at 20 then need 0.4 m more to goal 0 -> 20.004 > 20: deadline.
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1}});
  REQUIRE(p.pruned_by_deadline == 1);
  // Overlapping regions at the same instant t = 20 are feasible in both orders.
  const std::vector<TimedGoal> overlap{disc(1, 0, 6, 20), disc(1.1, 0, 20, 30)};
  p = lgsst::task::candidate_plans(overlap, Vec2(0, 0), 100.0);
  REQUIRE(p.orders.size() == 2);
  REQUIRE(p.pruned_by_deadline == 0);
  // The very same region: visited in window order (the other order's trajectories meet this one too).
  const std::vector<TimedGoal> same{disc(1, 0, 6, 20), disc(1, 0, 20, 30)};
  p = lgsst::task::candidate_plans(same, Vec2(0, 0), 100.0);
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1}});
  REQUIRE(p.precedences == std::vector<std::pair<int, int>>{{0, 1}});
  REQUIRE(p.pruned_by_deadline == 0);
  // Just apart: precedence.
  const std::vector<TimedGoal> apart{disc(1, 0, 6, 19.999), disc(2, 0, 20, 30)};
  p = lgsst::task::candidate_plans(apart, Vec2(0, 0), 100.0);
  REQUIRE(p.precedences == std::vector<std::pair<int, int>>{{0, 1}});
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1}});
  REQUIRE(p.pruned_by_precedence == 1);
}

TEST_CASE("candidate_plans: unbounded goals are free", "[task]") {
  // Paper experiment 1: two unbounded goals, both orders survive, ranked by length.
  const std::vector<TimedGoal> goals{disc(5, 4, 0, lgsst::kInf), disc(10, 4, 0, lgsst::kInf)};
  auto p = lgsst::task::candidate_plans(goals, Vec2(0.5, 4.0), 1.5);
  REQUIRE(p.precedences.empty());
  REQUIRE(p.orders.size() == 2);
  REQUIRE(p.orders[0].order == std::vector<int>{0, 1});
  REQUIRE(p.orders[0].lower_bound == Approx(4.2 + 4.4));
  REQUIRE(p.orders[1].lower_bound == Approx(9.2 + 4.4));
  // An unbounded goal among bounded ones: it may go anywhere except where a deadline forbids it.
  const std::vector<TimedGoal> mixed{disc(1, 0, 0, 10), disc(2, 0, 12, 20), disc(1.5, 3, 0, lgsst::kInf)};
  p = lgsst::task::candidate_plans(mixed, Vec2(0, 0), 1.0);
  REQUIRE(p.precedences == std::vector<std::pair<int, int>>{{0, 1}});
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1, 2}, {0, 2, 1}, {2, 0, 1}});
  // Ranking: 2 last is shortest.
  REQUIRE(p.orders.front().order == std::vector<int>{0, 1, 2});
}

TEST_CASE("candidate_plans: infeasible deadlines give no order and an explanation", "[task]") {
  const std::vector<TimedGoal> goals{disc(0.5, 4, 0, 2), disc(10, 4, 0, 3)};
  const auto p = lgsst::task::candidate_plans(goals, Vec2(0, 4), 1.5);
  REQUIRE(p.orders.empty());
  REQUIRE(p.feasible == 0);
  REQUIRE(p.pruned_by_deadline == 2);
  INFO(p.explanation);
  REQUIRE(p.explanation.find("no order meets the deadlines: goal") != std::string::npos);
  REQUIRE(p.explanation.find("cannot be reached before t=") != std::string::npos);
  // Too fast to be slow: a single goal that is too far.
  const std::vector<TimedGoal> far{disc(100, 0, 0, 10)};
  const auto q = lgsst::task::candidate_plans(far, Vec2(0, 0), 1.0);
  REQUIRE(q.orders.empty());
  REQUIRE(q.explanation.find("goal 0 [0,10] cannot be reached before t=99.7") != std::string::npos);
}

TEST_CASE("candidate_plans: bad input and edge cases", "[task]") {
  REQUIRE_THROWS_AS(lgsst::task::candidate_plans(exp2_goals(), Vec2(0, 0), 0.0), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(lgsst::task::candidate_plans(exp2_goals(), Vec2(0, 0), -1.0), lgsst::InvalidArgument);
  std::vector<TimedGoal> bad{disc(1, 1, 5, 2)};
  REQUIRE_THROWS_WITH(lgsst::task::candidate_plans(bad, Vec2(0, 0), 1.0), Catch::Contains("goal 0 [5,2]"));
  const auto empty = lgsst::task::candidate_plans({}, Vec2(0, 0), 1.0);
  REQUIRE(empty.orders.size() == 1);
  REQUIRE(empty.orders[0].order.empty());
  REQUIRE(empty.permutations == 1);
  // Box regions and mixed gaps.
  TimedGoal b;
  b.region = Region::box(Vec2(3, 0), Vec2(4, 1));
  b.a = 0;
  b.b = 2;
  const std::vector<TimedGoal> boxes{b, disc(6, 0.5, 0, 3, 0.5)};
  const auto p = lgsst::task::candidate_plans(boxes, Vec2(0, 0.5), 1.5);
  REQUIRE(order_set(p) == std::set<std::vector<int>>{{0, 1}});  // 3 m to the box: t=2; then 1.5 m: t=3
  REQUIRE(p.orders[0].lower_bound == Approx(3.0 + 1.5));
  // max_orders keeps the best ones.
  std::vector<TimedGoal> free_goals;
  for (int i = 0; i < 5; ++i) free_goals.push_back(disc(i, 0, 0, lgsst::kInf, 0.1));
  CandidateOptions o;
  o.max_orders = 3;
  const auto all = lgsst::task::candidate_plans(free_goals, Vec2(-1, 0), 1.0);
  const auto best = lgsst::task::candidate_plans(free_goals, Vec2(-1, 0), 1.0, o);
  REQUIRE(all.orders.size() == 120);
  REQUIRE(best.orders.size() == 3);
  // Branch and bound (prune_rank, the default) cuts what could not rank among the best 3.
  REQUIRE(best.feasible + best.pruned_by_rank == 120);
  REQUIRE(best.pruned_by_rank > 0);
  for (std::size_t i = 0; i < 3; ++i) REQUIRE(best.orders[i].order == all.orders[i].order);
  o.prune_rank = false;
  const auto every = lgsst::task::candidate_plans(free_goals, Vec2(-1, 0), 1.0, o);
  REQUIRE(every.feasible == 120);
  REQUIRE(every.pruned_by_rank == 0);
  for (std::size_t i = 0; i < 3; ++i) REQUIRE(every.orders[i].order == all.orders[i].order);
  REQUIRE(all.orders[0].order == std::vector<int>{0, 1, 2, 3, 4});
  // Node budget stops the search instead of hanging (without the bound, which would finish these
  // collinear goals in a few nodes).
  std::vector<TimedGoal> many;
  for (int i = 0; i < 14; ++i) many.push_back(disc(i, 0, 0, lgsst::kInf, 0.1));
  o.max_nodes = 10000;
  const auto cut = lgsst::task::candidate_plans(many, Vec2(-1, 0), 1.0, o);
  REQUIRE_FALSE(cut.complete);
  REQUIRE(cut.explanation.find("incomplete") != std::string::npos);
  // So does a deadline (checked every 65,536 nodes), and the explanation says which stopped it.
  CandidateOptions timed;
  timed.prune_rank = false;  // the bound would finish these collinear goals quickly
  timed.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  const auto t0 = std::chrono::steady_clock::now();
  const auto late = lgsst::task::candidate_plans(many, Vec2(-1, 0), 1.0, timed);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE_FALSE(late.complete);
  REQUIRE(late.explanation.find("stopped at the time limit") != std::string::npos);
  REQUIRE(!late.orders.empty());  // the orders found so far are kept
  REQUIRE(took < 2.0);            // 14! orders: hours without the deadline
}

TEST_CASE("candidate_plans: brute-force oracle on random small instances", "[task]") {
  lgsst::Rng rng(2024);
  int with_both = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(1, 6));
    std::vector<TimedGoal> goals;
    for (int i = 0; i < n; ++i) {
      TimedGoal g;
      if (rng.bernoulli(0.7))
        g.region = Region::circle(Vec2(rng.uniform(0, 10), rng.uniform(0, 10)), rng.uniform(0.1, 1.0));
      else {
        const Vec2 lo(rng.uniform(0, 9), rng.uniform(0, 9));
        g.region = Region::box(lo, lo + Vec2(rng.uniform(0.1, 1), rng.uniform(0.1, 1)));
      }
      // Integer-ish windows make touching windows common.
      if (rng.bernoulli(0.2)) {
        g.a = 0;
        g.b = lgsst::kInf;
      } else {
        g.a = static_cast<double>(rng.uniform_int(0, 20));
        g.b = g.a + static_cast<double>(rng.uniform_int(0, 15));
      }
      goals.push_back(g);
    }
    const Vec2 start(rng.uniform(0, 10), rng.uniform(0, 10));
    const double v = rng.uniform(0.5, 3.0);
    for (bool deadlines : {true, false}) {
      CandidateOptions o;
      o.prune_deadlines = deadlines;
      const auto p = lgsst::task::candidate_plans(goals, start, v, o);
      const auto oracle = brute_force(goals, start, v, deadlines);
      REQUIRE(order_set(p) == oracle.survivors);
      REQUIRE(p.orders.size() == oracle.survivors.size());
      REQUIRE(p.feasible == oracle.survivors.size());
      REQUIRE(p.pruned_by_precedence == oracle.by_precedence);
      REQUIRE(p.pruned_by_deadline == oracle.by_deadline);
      REQUIRE(p.permutations == oracle.total);
      for (std::size_t i = 0; i < p.orders.size(); ++i) {
        REQUIRE(p.orders[i].lower_bound == Approx(oracle.bound.at(p.orders[i].order)));
        if (i > 0) REQUIRE(p.orders[i - 1].lower_bound <= p.orders[i].lower_bound);
      }
      if (deadlines && p.pruned_by_deadline > 0 && p.pruned_by_precedence > 0) ++with_both;
    }
  }
  REQUIRE(with_both > 20);  // the random instances exercise both pruning rules together
}

TEST_CASE("candidate_plans: the deadline test never removes a feasible order", "[task]") {
  // Simulate straight-line trajectories at top speed that wait as needed; any order such a trajectory
  // satisfies (visiting each region's nearest point) must survive.
  lgsst::Rng rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(2, 5));
    std::vector<TimedGoal> goals;
    for (int i = 0; i < n; ++i) goals.push_back(disc(rng.uniform(0, 8), rng.uniform(0, 8), 0, 0, 0.3));
    const Vec2 start(rng.uniform(0, 8), rng.uniform(0, 8));
    // Drive a random order through the centres at speed 1 and give each goal a window around the arrival.
    std::vector<int> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i)
      std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(rng.uniform_int(0, i))]);
    Vec2 at = start;
    double t = 0;
    for (int g : perm) {
      auto& goal = goals[static_cast<std::size_t>(g)];
      t += (goal.region.center - at).norm();
      at = goal.region.center;
      goal.a = std::max(0.0, t - rng.uniform(0, 3));
      goal.b = t + rng.uniform(0, 0.01);
    }
    const auto p = lgsst::task::candidate_plans(goals, start, 1.0);
    REQUIRE(order_set(p).count(perm) == 1);
  }
}

TEST_CASE("candidate_plans: same-region goals in window order drop no trajectory", "[task]") {
  // A random trajectory through a few regions, each region visited two or three times, each visit a
  // goal whose window contains its visit time. Whatever the labels, some kept order must be met by the
  // same trajectory: the same region at every position, each goal's window holding that position's time.
  lgsst::Rng rng(99);
  int dropped_some = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int regions = static_cast<int>(rng.uniform_int(1, 3));
    std::vector<Vec2> centre;
    for (int r = 0; r < regions; ++r) centre.emplace_back(rng.uniform(0, 8), rng.uniform(0, 8));
    std::vector<int> visit_region;  // the trajectory: region of each visit, in time order
    for (int r = 0; r < regions; ++r)
      for (int k = 0, m = static_cast<int>(rng.uniform_int(2, 3)); k < m; ++k) visit_region.push_back(r);
    for (std::size_t i = visit_region.size() - 1; i > 0; --i)
      std::swap(visit_region[i],
                visit_region[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(i)))]);
    if (visit_region.size() > 6) visit_region.resize(6);
    const Vec2 start(rng.uniform(0, 8), rng.uniform(0, 8));
    std::vector<double> when;
    Vec2 at = start;
    double t = 0;
    for (int r : visit_region) {
      t += (centre[static_cast<std::size_t>(r)] - at).norm() + rng.uniform(0, 3);
      at = centre[static_cast<std::size_t>(r)];
      when.push_back(t);
    }
    // Goals: one per visit, shuffled labels; windows around the visit time (nested or ordered).
    const std::size_t n = visit_region.size();
    std::vector<std::size_t> label(n);
    std::iota(label.begin(), label.end(), 0);
    for (std::size_t i = n - 1; i > 0; --i)
      std::swap(label[i], label[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(i)))]);
    std::vector<TimedGoal> goals(n);
    for (std::size_t v = 0; v < n; ++v) {
      TimedGoal& g = goals[label[v]];
      g = disc(centre[static_cast<std::size_t>(visit_region[v])].x(),
               centre[static_cast<std::size_t>(visit_region[v])].y(),
               std::max(0.0, when[v] - static_cast<double>(rng.uniform_int(0, 8))), 0, 0.3);
      g.b = when[v] + static_cast<double>(rng.uniform_int(0, 8));
    }
    const auto p = lgsst::task::candidate_plans(goals, start, 1.0);
    bool met = false;
    for (const auto& o : p.orders) {
      bool ok = true;
      for (std::size_t v = 0; v < n && ok; ++v) {
        const TimedGoal& g = goals[static_cast<std::size_t>(o.order[v])];
        ok = g.region.center == centre[static_cast<std::size_t>(visit_region[v])] && g.a <= when[v] &&
             when[v] <= g.b;
      }
      met = met || ok;
    }
    INFO("trial " << trial);
    REQUIRE(met);
    // Every kept order visits each region's goals in window order where the windows are ordered.
    for (const auto& o : p.orders)
      for (std::size_t x = 0; x < n; ++x)
        for (std::size_t y = x + 1; y < n; ++y) {
          const TimedGoal& gi = goals[static_cast<std::size_t>(o.order[x])];
          const TimedGoal& gj = goals[static_cast<std::size_t>(o.order[y])];
          if (gi.region.center != gj.region.center) continue;
          REQUIRE_FALSE((gj.a <= gi.a && gj.b <= gi.b && (gj.a < gi.a || gj.b < gi.b)));
        }
    if (p.orders.size() < brute_force(goals, start, 1.0, true).survivors.size()) ++dropped_some;
  }
  REQUIRE(dropped_some > 50);  // the rule does remove orders
}

TEST_CASE("candidate_plans: branch and bound keeps exactly the orders of the full enumeration", "[task]") {
  // Random instances, many of them with wide windows (many feasible orders), and a small max_orders so
  // that the bound cuts: the kept orders (goals, bounds, rank) must equal those kept without it, and
  // every complete order is counted once.
  lgsst::Rng rng(99);
  std::uint64_t cut = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(1, 7));
    std::vector<TimedGoal> goals;
    for (int i = 0; i < n; ++i) {
      const double a = rng.bernoulli(0.5) ? 0.0 : static_cast<double>(rng.uniform_int(0, 30));
      const double b = rng.bernoulli(0.5) ? 200.0 : a + static_cast<double>(rng.uniform_int(0, 40));
      goals.push_back(disc(rng.uniform(0, 10), rng.uniform(0, 10), a, b, rng.uniform(0.1, 1.0)));
    }
    // Duplicated regions give equal bounds: ties must be broken the same way.
    if (n >= 3 && rng.bernoulli(0.3)) goals[1].region = goals[0].region;
    const Vec2 start(rng.uniform(0, 10), rng.uniform(0, 10));
    CandidateOptions with, without;
    with.max_orders = without.max_orders = static_cast<std::size_t>(rng.uniform_int(1, 30));
    without.prune_rank = false;
    const auto p = lgsst::task::candidate_plans(goals, start, 1.2, with);
    const auto q = lgsst::task::candidate_plans(goals, start, 1.2, without);
    REQUIRE(p.orders.size() == q.orders.size());
    for (std::size_t i = 0; i < p.orders.size(); ++i) {
      REQUIRE(p.orders[i].order == q.orders[i].order);
      REQUIRE(p.orders[i].lower_bound == q.orders[i].lower_bound);
      REQUIRE(p.orders[i].earliest_finish == q.orders[i].earliest_finish);
    }
    REQUIRE(p.feasible + p.pruned_by_precedence + p.pruned_by_deadline + p.pruned_by_rank == p.permutations);
    REQUIRE(p.feasible <= q.feasible);
    REQUIRE(q.pruned_by_rank == 0);
    cut += p.pruned_by_rank;
  }
  REQUIRE(cut > 1000);  // the bound did cut
}

TEST_CASE("candidate_plans: known precedences drop exactly the orders that break them, and no cycle",
          "[task]") {
  // Oracle, written independently: the orders of the windows alone, filtered by each known pair in
  // turn, a pair skipped when its later goal already reaches its earlier one in the graph of the
  // windows' precedences and the pairs taken so far (depth-first search).
  lgsst::Rng rng(77);
  int skipped = 0, removed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = static_cast<int>(rng.uniform_int(2, 6));
    std::vector<TimedGoal> goals;
    for (int i = 0; i < n; ++i)
      goals.push_back(disc(rng.uniform(0, 10), rng.uniform(0, 10),
                           static_cast<double>(rng.uniform_int(0, 10)), 0, rng.uniform(0.1, 0.8)));
    for (auto& g : goals) g.b = g.a + static_cast<double>(rng.uniform_int(0, 12));
    const auto nn = static_cast<std::size_t>(n);
    std::vector<std::vector<bool>> edge(nn, std::vector<bool>(nn, false));
    for (std::size_t i = 0; i < nn; ++i)
      for (std::size_t j = 0; j < nn; ++j) edge[i][j] = i != j && goals[i].b < goals[j].a;
    auto reaches = [&](std::size_t from, std::size_t to) {
      std::vector<bool> seen(nn, false);
      std::vector<std::size_t> stack{from};
      while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        if (k == to) return true;
        if (seen[k]) continue;
        seen[k] = true;
        for (std::size_t m = 0; m < nn; ++m)
          if (edge[k][m]) stack.push_back(m);
      }
      return false;
    };
    CandidateOptions o;
    o.prune_deadlines = false;
    const auto base = order_set(lgsst::task::candidate_plans(goals, Vec2(5, 5), 1.5, o));
    const int pairs = static_cast<int>(rng.uniform_int(1, 4));
    std::vector<std::pair<int, int>> taken;
    for (int k = 0; k < pairs; ++k) {
      const auto i = static_cast<int>(rng.uniform_int(0, n - 1));
      auto j = static_cast<int>(rng.uniform_int(0, n - 2));
      if (j >= i) ++j;
      o.known.push_back({i, j, "test"});
      if (reaches(static_cast<std::size_t>(j), static_cast<std::size_t>(i))) {
        ++skipped;
        continue;
      }
      edge[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = true;
      taken.emplace_back(i, j);
    }
    std::set<std::vector<int>> expected;
    for (const auto& order : base) {
      bool ok = true;
      for (const auto& [i, j] : taken) {
        const auto pi = std::find(order.begin(), order.end(), i),
                   pj = std::find(order.begin(), order.end(), j);
        ok = ok && pi < pj;
      }
      if (ok) expected.insert(order);
    }
    removed += static_cast<int>(base.size() - expected.size());
    const auto p = lgsst::task::candidate_plans(goals, Vec2(5, 5), 1.5, o);
    REQUIRE(order_set(p) == expected);
    REQUIRE(!p.orders.empty());  // windows' precedences and the taken pairs are acyclic
    for (const auto& [i, j] : taken)
      REQUIRE(std::find(p.precedences.begin(), p.precedences.end(), std::make_pair(i, j)) !=
              p.precedences.end());
  }
  REQUIRE(skipped > 20);  // the cycle guard is exercised
  REQUIRE(removed > 100);

  // A pair naming no goal is bad input.
  CandidateOptions bad;
  bad.known.push_back({0, 5, "test"});
  REQUIRE_THROWS_AS(lgsst::task::candidate_plans(exp2_goals(), Vec2(0.5, 1), 1.5, bad),
                    lgsst::InvalidArgument);
  bad.known = {{1, 1, "test"}};
  REQUIRE_THROWS_AS(lgsst::task::candidate_plans(exp2_goals(), Vec2(0.5, 1), 1.5, bad),
                    lgsst::InvalidArgument);
}
