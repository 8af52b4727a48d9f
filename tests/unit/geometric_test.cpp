#include <lgsst/core/random.hpp>
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/geometric/rrt_star.hpp>
#include <lgsst/geometric/timed_lead.hpp>
#include <lgsst/world/workspace.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "catch.hpp"

using lgsst::Region;
using lgsst::Rng;
using lgsst::TimedGoal;
using lgsst::Vec2;
using lgsst::geometric::LeadPath;
using lgsst::geometric::RrtStarOptions;
using lgsst::world::Workspace;

namespace {

double path_length(const std::vector<Vec2>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

/// Smallest Workspace::clearance over points every `step` metres along the path (and its vertices).
double dense_min_clearance(const Workspace& ws, const std::vector<Vec2>& path, double step = 1e-3) {
  double best = lgsst::kInf;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2 a = path[i - 1], b = path[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k <= n; ++k)
      best = std::min(best, ws.clearance(a + (b - a) * (static_cast<double>(k) / n)));
  }
  return best;
}

/// Length of the shortest path from A to B (both below the top of a vertical wall) over the wall's top,
/// the wall being the box [x0, x1] x [.., top] inflated by R (a rounded rectangle): tangent, arc around the
/// left corner, the flat top, arc around the right corner, tangent.
double over_wall_length(const Vec2& A, const Vec2& B, double x0, double x1, double top, double R) {
  auto side = [&](const Vec2& P, const Vec2& C, bool left) {
    const Vec2 v = P - C;
    const double d = v.norm();
    const double tangent = std::sqrt(d * d - R * R);
    const double alpha = std::atan2(v.y(), v.x());
    const double beta = std::acos(R / d);
    // Tangent point angle on the outer side; the arc runs from it to the top (pi/2).
    double t = left ? alpha + beta : alpha - beta;
    while (t < -std::numbers::pi) t += 2 * std::numbers::pi;
    while (t > std::numbers::pi) t -= 2 * std::numbers::pi;
    const double arc = std::abs(t - std::numbers::pi / 2);
    return tangent + R * arc;
  };
  // A is left of the wall: its tangent touches the left corner circle on the upper-left.
  const Vec2 c0(x0, top), c1(x1, top);
  const double left = side(A, c0, false);  // alpha + beta would be the lower tangent for A below-left
  const double right = side(B, c1, true);
  return left + (x1 - x0) + right;
}

}  // namespace

// ------------------------------------------------------------------------------------------------ RRT*

TEST_CASE("rrt_star: empty workspace converges to the straight line", "[geometric]") {
  const Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 from(1, 1), to(9, 7);
  const double straight = (to - from).norm();
  RrtStarOptions o;
  o.simplify = false;
  o.iterations = 3000;
  o.range = 1.0;
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    const auto path = lgsst::geometric::rrt_star(ws, from, to, o, rng);
    REQUIRE(path);
    REQUIRE(path->front() == from);
    REQUIRE(path->back() == to);
    worst = std::max(worst, path_length(*path) / straight - 1.0);
  }
  INFO("raw RRT* excess over the straight line: " << worst);
  REQUIRE(worst < 0.02);
  // Simplified: the exact straight line.
  o.simplify = true;
  Rng rng(1);
  const auto path = lgsst::geometric::rrt_star(ws, from, to, o, rng);
  REQUIRE(path);
  REQUIRE(path->size() == 2);
  REQUIRE(path_length(*path) == Approx(straight));
}

TEST_CASE("rrt_star: around a wall, within 5% of the true shortest path and collision free", "[geometric]") {
  Workspace ws(Vec2(0, 0), Vec2(10, 10), 0.2);
  ws.add(lgsst::world::Box{Vec2(4.8, 0.0), Vec2(5.2, 7.0)});
  const Vec2 from(2, 2), to(8, 2);
  RrtStarOptions o;
  o.margin = 0.1;
  const double R = 0.2 + 0.1;
  const double truth = over_wall_length(from, to, 4.8, 5.2, 7.0, R);
  REQUIRE(truth == Approx(12.514).margin(2e-3));  // hand-worked: 2 (5.723 + 0.334) + 0.4
  for (bool simplify : {false, true}) {
    o.simplify = simplify;
    o.iterations = 3000;
    double worst = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Rng rng(seed);
      const auto path = lgsst::geometric::rrt_star(ws, from, to, o, rng);
      REQUIRE(path);
      const double len = path_length(*path);
      REQUIRE(len >= truth * (1 - 1e-9));  // nothing beats the true shortest path
      worst = std::max(worst, len / truth - 1.0);
      REQUIRE(dense_min_clearance(ws, *path) >= o.margin - 1e-9);
      for (std::size_t i = 1; i < path->size(); ++i) REQUIRE(ws.segment_valid((*path)[i - 1], (*path)[i]));
    }
    INFO("simplify = " << simplify << ", worst excess " << worst);
    REQUIRE(worst < (simplify ? 0.01 : 0.05));
  }
}

TEST_CASE("rrt_star: clearance margin holds in clutter, for every shape", "[geometric]") {
  Workspace ws(Vec2(0, 0), Vec2(8, 6), 0.1);
  ws.add(lgsst::world::Box{Vec2(2, 0), Vec2(2.5, 4)});
  ws.add(lgsst::world::Circle{Vec2(4.5, 3), 0.8});
  ws.add(lgsst::world::Polygon{{Vec2(5.5, 4), Vec2(7, 4.5), Vec2(6, 6)}});
  ws.add(lgsst::world::Polygon{{Vec2(5.5, 0.5), Vec2(7.5, 0.5), Vec2(7.5, 2.5), Vec2(6.5, 1.2)}});  // concave
  RrtStarOptions o;
  o.margin = 0.15;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    const Vec2 from(0.5, 0.5);
    const Vec2 to = seed % 2 ? Vec2(6.3, 1.6) : Vec2(7.5, 5.0);  // the pocket of the concave polygon
    const auto path = lgsst::geometric::rrt_star(ws, from, to, o, rng);
    REQUIRE(path);
    REQUIRE(dense_min_clearance(ws, *path) >= o.margin - 1e-9);
  }
}

TEST_CASE("rrt_star: end points nearer than the margin, bad input, no path", "[geometric]") {
  Workspace ws(Vec2(0, 0), Vec2(6, 7));
  RrtStarOptions o;
  o.margin = 0.2;
  Rng rng(3);
  // Paper experiment 3 starts 0.1 m from the wall: the first edge may stay as close as the start is.
  const auto path = lgsst::geometric::rrt_star(ws, Vec2(0.1, 4), Vec2(0.5, 4), o, rng);
  REQUIRE(path);
  REQUIRE(dense_min_clearance(ws, *path) >= 0.1 - 1e-12);

  ws.add(lgsst::world::Circle{Vec2(3, 3), 0.5});
  REQUIRE_THROWS_WITH(lgsst::geometric::rrt_star(ws, Vec2(3, 3), Vec2(1, 1), o, rng),
                      Catch::Contains("from point (3, 3)"));
  REQUIRE_THROWS_WITH(lgsst::geometric::rrt_star(ws, Vec2(1, 1), Vec2(7, 1), o, rng),
                      Catch::Contains("to point (7, 1)"));
  REQUIRE_THROWS_AS(lgsst::geometric::rrt_star(ws, Vec2(1, 1), Vec2(NAN, 1), o, rng), lgsst::InvalidArgument);
  RrtStarOptions bad = o;
  bad.range = 0;
  REQUIRE_THROWS_AS(lgsst::geometric::rrt_star(ws, Vec2(1, 1), Vec2(2, 1), bad, rng), lgsst::InvalidArgument);

  // A target walled in: nullopt, not a hang.
  Workspace closed(Vec2(0, 0), Vec2(10, 10));
  closed.add(lgsst::world::Box{Vec2(6, 6), Vec2(9, 6.5)});
  closed.add(lgsst::world::Box{Vec2(6, 8.5), Vec2(9, 9)});
  closed.add(lgsst::world::Box{Vec2(6, 6), Vec2(6.5, 9)});
  closed.add(lgsst::world::Box{Vec2(8.5, 6), Vec2(9, 9)});
  o.iterations = 500;
  REQUIRE_FALSE(lgsst::geometric::rrt_star(closed, Vec2(1, 1), Vec2(7.5, 7.5), o, rng));
}

TEST_CASE("rrt_star: deterministic for a seed", "[geometric]") {
  Workspace ws(Vec2(0, 0), Vec2(12, 8));
  ws.add(lgsst::world::Box{Vec2(2.1, 0.5), Vec2(2.5, 2.5)});
  RrtStarOptions o;
  Rng a(11), b(11);
  const auto p = lgsst::geometric::rrt_star(ws, Vec2(0.5, 1), Vec2(3.5, 1.5), o, a);
  const auto q = lgsst::geometric::rrt_star(ws, Vec2(0.5, 1), Vec2(3.5, 1.5), o, b);
  REQUIRE(p);
  REQUIRE(q);
  REQUIRE(*p == *q);
}

// ----------------------------------------------------------------------------------------- lead path

namespace {

/// The paper's experiment 3 crossover as straight sub-paths: start -> A -> B -> C -> D -> E -> F.
LeadPath exp3_straight() {
  const std::vector<Vec2> w{Vec2(0.1, 4), Vec2(0.5, 4),    Vec2(5, 4), Vec2(4, 1),
                            Vec2(1, 1),   Vec2(1.25, 3.5), Vec2(4, 6)};
  std::vector<std::vector<Vec2>> sub;
  std::vector<Region> regions;
  for (std::size_t i = 1; i < w.size(); ++i) {
    sub.push_back({w[i - 1], w[i]});
    regions.push_back(Region::circle(w[i], 0.3));
  }
  return LeadPath(std::move(sub), std::move(regions));
}

/// Independent reference of Alg. 6 using the core geometry functions.
std::pair<int, double> reference(const LeadPath& lp, const Vec2& p) {
  double best = lgsst::kInf, best_seg = lgsst::kInf;
  int layer = 0;
  const auto& sub = lp.subpaths();
  for (std::size_t i = 0; i < sub.size(); ++i) {
    double d = lgsst::kInf;
    if (sub[i].size() == 1) d = (p - sub[i][0]).norm();
    for (std::size_t k = 1; k < sub[i].size(); ++k)
      d = std::min(d, lgsst::point_segment_distance(p, sub[i][k - 1], sub[i][k]));
    best_seg = std::min(best_seg, d);
    if (d < best) {
      best = d;
      layer = static_cast<int>(2 * i);
    }
    if (i + 1 < sub.size()) {
      const double g = lp.goal_regions()[i].distance(p);
      if (g < best) {
        best = g;
        layer = static_cast<int>(2 * i + 1);
      }
    }
  }
  return {layer, best_seg};
}

}  // namespace

TEST_CASE("lead path: layers, lengths, arrival times", "[geometric]") {
  const LeadPath lp = exp3_straight();
  REQUIRE(lp.num_layers() == 11);  // 2n - 1 with n = 6
  const double ab = 4.5, bc = std::sqrt(10.0), cd = 3.0, de = std::hypot(0.25, 2.5),
               ef = std::hypot(2.75, 2.5);
  REQUIRE(lp.length() == Approx(0.4 + ab + bc + cd + de + ef));
  const auto t = lp.arrival_times(2.0);
  REQUIRE(t.size() == 6);
  REQUIRE(t[0] == Approx(0.2));
  REQUIRE(t[1] == Approx((0.4 + ab) / 2));
  REQUIRE(t[5] == Approx(lp.length() / 2));
  REQUIRE(lp.polyline().size() == 7);
  // One goal: a single layer, the sub-path.
  const LeadPath one({{Vec2(0, 0), Vec2(1, 0)}}, {Region::circle(Vec2(1, 0), 0.3)});
  REQUIRE(one.num_layers() == 1);
  REQUIRE(one.assign_layer(Vec2(1, 0.1)) == 0);
  REQUIRE_THROWS_AS(LeadPath({}, {}), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(LeadPath({{Vec2(0, 0)}}, {}), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(LeadPath({{}}, {Region::circle(Vec2(1, 0), 0.3)}), lgsst::InvalidArgument);
}

TEST_CASE("lead path: the experiment 3 crossover keeps its layers apart", "[geometric]") {
  const LeadPath lp = exp3_straight();
  // Sub-path 1 (A -> B, layer 2) is crossed by sub-path 5 (E -> F, layer 10) at (1.8, 4).
  const Vec2 cross(1.8, 4.0);
  REQUIRE(lp.distance(cross) == Approx(0).margin(1e-12));
  REQUIRE(lp.assign_layer(cross) == 2);  // a tie, lower layer
  // Near each sub-path but away from the crossing: that sub-path's layer.
  for (double x : {1.0, 2.6, 3.0, 3.5, 4.0}) {
    REQUIRE(lp.assign_layer(Vec2(x, 4.08)) == 2);
    REQUIRE(lp.assign_layer(Vec2(x, 3.92)) == 2);
  }
  for (double s : {0.05, 0.35, 0.5, 0.7, 0.95}) {
    const Vec2 e(1.25, 3.5), f(4, 6);
    const Vec2 on = e + s * (f - e);
    const Vec2 n = Vec2(-(f - e).y(), (f - e).x()).normalized();
    if ((on - cross).norm() < 0.3) continue;
    const Vec2 off = on + 0.06 * n;
    if ((off - Vec2(4, 6)).norm() < 0.3 || (off - Vec2(1.25, 3.5)).norm() < 0.3) continue;
    REQUIRE(lp.assign_layer(off) == 10);
    REQUIRE(lp.assign_layer(on - 0.06 * n) == 10);
  }
  // Goal regions are their own layers; the final goal F belongs to the last sub-path.
  REQUIRE(lp.assign_layer(Vec2(5.1, 4.15)) == 3);   // inside B's disc, off the polyline
  REQUIRE(lp.assign_layer(Vec2(4.1, 1.1)) == 5);    // C
  REQUIRE(lp.assign_layer(Vec2(1.1, 0.9)) == 7);    // D
  REQUIRE(lp.assign_layer(Vec2(1.35, 3.35)) == 9);  // E
  REQUIRE(lp.assign_layer(Vec2(4.1, 6.1)) == 10);   // F: last sub-path's layer
  REQUIRE(lp.assign_layer(Vec2(5, 4)) == 2);        // B's centre is on sub-paths 1 and 2 and in B: lowest
  REQUIRE(lp.assign_layer(Vec2(4.5, 2.5)) == 4);    // on B -> C
  REQUIRE(lp.assign_layer(Vec2(2.5, 0.9)) == 6);    // near C -> D
  REQUIRE(lp.assign_layer(Vec2(0.15, 4.05)) == 0);  // start -> A is sub-path 0, outside A
  REQUIRE(lp.assign_layer(Vec2(0.5, 4.2)) == 1);    // off the polyline inside A: A's layer
}

TEST_CASE("lead path: grid queries equal the exhaustive loop and an independent reference", "[geometric]") {
  Rng rng(99);
  std::vector<LeadPath> paths{exp3_straight()};
  for (int t = 0; t < 12; ++t) {
    const int n = static_cast<int>(rng.uniform_int(1, 5));
    std::vector<std::vector<Vec2>> sub;
    std::vector<Region> regions;
    Vec2 at(rng.uniform(0, 10), rng.uniform(0, 10));
    for (int i = 0; i < n; ++i) {
      std::vector<Vec2> sp{at};
      const int k = static_cast<int>(rng.uniform_int(0, 4));
      for (int j = 0; j < k; ++j) sp.push_back(Vec2(rng.uniform(0, 10), rng.uniform(0, 10)));
      const Vec2 goal(rng.uniform(0, 10), rng.uniform(0, 10));
      sp.push_back(goal);
      if (t == 3 && i == 0) sp = {at};  // a single-point sub-path
      sub.push_back(sp);
      regions.push_back(rng.bernoulli(0.5)
                            ? Region::circle(sp.back(), rng.uniform(0.1, 1.0))
                            : Region::box(sp.back() - Vec2(0.4, 0.2), sp.back() + Vec2(0.3, 0.5)));
      at = sp.back();
    }
    paths.emplace_back(std::move(sub), std::move(regions));
  }
  std::size_t mismatch_layer = 0;
  for (const auto& lp : paths) {
    for (int q = 0; q < 20000; ++q) {
      const Vec2 p(rng.uniform(-6, 16), rng.uniform(-6, 16));
      const auto fast = lp.assign_layer_and_distance(p);
      const auto slow = lp.assign_layer_and_distance_exhaustive(p);
      REQUIRE(fast.first == slow.first);
      REQUIRE(fast.second == slow.second);  // bit-identical: same primitives, same function
      REQUIRE(lp.distance(p) == slow.second);
      REQUIRE(lp.assign_layer(p) == slow.first);
      const auto ref = reference(lp, p);
      REQUIRE(fast.second == Approx(ref.second).margin(1e-12));
      if (fast.first != ref.first) {
        // Only a floating-point near tie may differ.
        ++mismatch_layer;
        REQUIRE(std::abs(lp.layer_distance(p, fast.first) - lp.layer_distance(p, ref.first)) < 1e-12);
      }
    }
  }
  REQUIRE(mismatch_layer < 5);
}

namespace {

/// Two-sample chi-square homogeneity statistic over cells of size h on [lo, hi]; returns (stat, dof).
std::pair<double, int> chi_square(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const Vec2& lo,
                                  const Vec2& hi, double h) {
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / h)),
            ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / h));
  std::vector<double> ca(static_cast<std::size_t>(nx * ny), 0), cb(ca.size(), 0);
  auto cell = [&](const Vec2& p) {
    const int ix = std::clamp(static_cast<int>((p.x() - lo.x()) / h), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((p.y() - lo.y()) / h), 0, ny - 1);
    return static_cast<std::size_t>(iy * nx + ix);
  };
  for (const auto& p : a) ca[cell(p)] += 1;
  for (const auto& p : b) cb[cell(p)] += 1;
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  double stat = 0;
  int dof = -1;
  for (std::size_t i = 0; i < ca.size(); ++i) {
    const double tot = ca[i] + cb[i];
    if (tot < 20) continue;
    const double ea = tot * na / (na + nb), eb = tot * nb / (na + nb);
    stat += (ca[i] - ea) * (ca[i] - ea) / ea + (cb[i] - eb) * (cb[i] - eb) / eb;
    ++dof;
  }
  return {stat, dof};
}

}  // namespace

TEST_CASE("lead path: Alg. 5 sampler is uniform by area and stays within s_r", "[geometric]") {
  // A sharp zig-zag (capsules overlap a lot), then a box goal and a disc goal, then a crossing.
  std::vector<std::vector<Vec2>> sub{{Vec2(0, 0), Vec2(3, 0), Vec2(0, 0.4), Vec2(2, 1.2)},
                                     {Vec2(2, 1.2), Vec2(4, 3)},
                                     {Vec2(4, 3), Vec2(4, 0), Vec2(2.5, 2.5)}};
  std::vector<Region> regions{Region::box(Vec2(1.8, 1.0), Vec2(2.6, 1.5)), Region::circle(Vec2(4, 3), 0.3),
                              Region::circle(Vec2(2.5, 2.5), 0.3)};
  const LeadPath lp(sub, regions);
  REQUIRE(lp.num_layers() == 5);
  const double sr = 0.4;
  Rng rng(5);
  std::vector<int> layer_count(5, 0);
  std::vector<std::vector<Vec2>> by_layer(5);
  const int N = 150000;
  for (int i = 0; i < N; ++i) {
    Vec2 p;
    const int L = lp.sample(rng, sr, p);
    REQUIRE(L >= 0);
    REQUIRE(L < 5);
    ++layer_count[static_cast<std::size_t>(L)];
    REQUIRE(lp.layer_distance(p, L) <= sr + 1e-12);
    by_layer[static_cast<std::size_t>(L)].push_back(p);
  }
  // Layer uniform: chi-square with 4 dof, 99.9% quantile 18.47.
  double chi = 0;
  for (int c : layer_count) chi += (c - N / 5.0) * (c - N / 5.0) / (N / 5.0);
  REQUIRE(chi < 18.47);
  // Within each layer: same distribution as exact rejection sampling from the bounding box.
  for (int L = 0; L < 5; ++L) {
    const auto& got = by_layer[static_cast<std::size_t>(L)];
    Vec2 lo = got[0], hi = got[0];
    for (const auto& p : got) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo.array() -= 0.01;
    hi.array() += 0.01;
    std::vector<Vec2> ref;
    while (ref.size() < got.size()) {
      const Vec2 p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      if (lp.layer_distance(p, L) <= sr) ref.push_back(p);
    }
    const auto [stat, dof] = chi_square(got, ref, lo, hi, 0.15);
    INFO("layer " << L << ": chi2 = " << stat << " with " << dof << " dof");
    REQUIRE(dof > 10);
    // Normal approximation of the chi-square 99.99% quantile: dof + 3.72 sqrt(2 dof) (+ a little).
    REQUIRE(stat < dof + 3.9 * std::sqrt(2.0 * dof));
  }
  // s_r = 0: on the geometry.
  for (int i = 0; i < 2000; ++i) {
    Vec2 p;
    const int L = lp.sample(rng, 0.0, p);
    REQUIRE(lp.layer_distance(p, L) <= 1e-12);
  }
}

TEST_CASE("lead path: plan() on the paper's experiment 2 workspace", "[geometric]") {
  Workspace ws(Vec2(0, 0), Vec2(12, 8));
  ws.add(lgsst::world::Box{Vec2(2.1, 0.5), Vec2(2.5, 2.5)});
  std::vector<TimedGoal> goals(4);
  const Vec2 c[4] = {Vec2(0.5, 4), Vec2(5, 4), Vec2(10, 4), Vec2(10, 1)};
  for (int i = 0; i < 4; ++i) goals[static_cast<std::size_t>(i)].region = Region::circle(c[i], 0.3);
  const std::vector<int> order{0, 1, 2, 3};
  RrtStarOptions o;
  Rng rng(1);
  const LeadPath lp = LeadPath::plan(ws, Vec2(0.5, 1.0), goals, order, o, rng);
  REQUIRE(lp.num_layers() == 7);
  REQUIRE(lp.subpaths().size() == 4);
  REQUIRE(lp.subpaths()[0].front() == Vec2(0.5, 1.0));
  for (std::size_t i = 0; i < 4; ++i) {
    REQUIRE(lp.subpaths()[i].back() == c[i]);
    if (i > 0) REQUIRE(lp.subpaths()[i].front() == c[i - 1]);
  }
  // Start -> (0.5,4) is a straight line (the box is to the right); total close to the sum of straight lines.
  REQUIRE(lp.subpaths()[0].size() == 2);
  REQUIRE(lp.length() == Approx(3 + 4.5 + 5 + 3).epsilon(1e-9));
  const auto t = lp.arrival_times(1.5);
  REQUIRE(std::is_sorted(t.begin(), t.end()));
  REQUIRE(dense_min_clearance(ws, lp.polyline()) >= o.margin - 1e-9);

  // A goal centre inside an obstacle: an Error naming the goal.
  goals[2].region = Region::circle(Vec2(2.3, 1.5), 0.3);
  rng.reseed(1);
  REQUIRE_THROWS_WITH(LeadPath::plan(ws, Vec2(0.5, 1.0), goals, order, o, rng), Catch::Contains("goal 2"));
  // An unreachable goal: an Error naming it.
  Workspace walled(Vec2(0, 0), Vec2(12, 8));
  walled.add(lgsst::world::Box{Vec2(7, 0), Vec2(7.5, 8)});
  goals[2].region = Region::circle(Vec2(10, 4), 0.3);
  o.iterations = 300;
  REQUIRE_THROWS_WITH(LeadPath::plan(walled, Vec2(0.5, 1.0), goals, order, o, rng),
                      Catch::Contains("to goal 2"));
  const std::vector<int> bad_order{0, 0};
  REQUIRE_THROWS_AS(LeadPath::plan(ws, Vec2(0.5, 1.0), goals, bad_order, o, rng), lgsst::InvalidArgument);
}

// ------------------------------------------------------------------------------------------ schedule

namespace {

/// A random lead path of `n` goals in a 10 x 10 room (straight-line sub-paths of 2-4 vertices).
LeadPath random_lead(Rng& rng, std::size_t n, std::vector<TimedGoal>& goals) {
  std::vector<std::vector<Vec2>> subs;
  std::vector<Region> regions;
  Vec2 from(rng.uniform(0, 10), rng.uniform(0, 10));
  goals.clear();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Vec2> sub{from};
    const auto inner = rng.uniform_int(0, 2);
    for (std::int64_t k = 0; k < inner; ++k) sub.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10));
    const Vec2 to(rng.uniform(0, 10), rng.uniform(0, 10));
    sub.push_back(to);
    subs.push_back(sub);
    regions.push_back(Region::circle(to, 0.5));
    TimedGoal g;
    g.region = regions.back();
    g.a = rng.uniform(0, 20);
    g.b = rng.bernoulli(0.3) ? lgsst::kInf : g.a + rng.uniform(0.5, 30);
    goals.push_back(g);
    from = to;
  }
  return LeadPath(subs, regions);
}

}  // namespace

TEST_CASE("schedule: without waits or dwell, the linear time of the paper's sub-paths",
          "[geometric][schedule]") {
  // Reference: depart_i + (s / L_i) (arrive_i - depart_i), arrive_i = the nominal arrival clamped into
  // the goal's window less its margin, desired speed = remaining length / time left (inf when late).
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<TimedGoal> goals;
    const LeadPath lead = random_lead(rng, static_cast<std::size_t>(rng.uniform_int(1, 4)), goals);
    const double v = rng.uniform(0.3, 2.0);
    const lgsst::geometric::TimedLead sched(lead, goals, v);
    REQUIRE_FALSE(sched.waits());
    double t = 0;
    for (std::size_t i = 0; i < lead.subpaths().size(); ++i) {
      const double L = path_length(lead.subpaths()[i]);
      const TimedGoal& g = goals[i];
      const double width = g.bounded() ? g.b - g.a : 4.0;
      const double m = std::min(1.0, 0.25 * width);
      const double arrive =
          std::clamp(t + L / v, g.a + m, std::max(g.a + m, g.bounded() ? g.b - m : lgsst::kInf));
      REQUIRE(sched.departures()[i] == Approx(t));
      REQUIRE(sched.arrivals()[i] == Approx(arrive));
      for (int k = 0; k < 10; ++k) {
        const Vec2 p(rng.uniform(0, 10), rng.uniform(0, 10));
        const double s = sched.arc_length(i, p);
        const int layer = 2 * static_cast<int>(i);
        CHECK(sched.time_at(layer, p) == Approx(t + (L > 0 ? s / L : 1.0) * (arrive - t)));
        const double now = rng.uniform(0, 40);
        const double left = arrive - now;
        const double want = left <= 1e-9 ? (L - s > 1e-9 ? lgsst::kInf : 0.0) : std::max(0.0, L - s) / left;
        CHECK(sched.desired_speed(layer, p, now) == Approx(want));
      }
      t = arrive;
    }
  }
}

TEST_CASE("schedule: a time-varying keep-out is entered only after it ends, a goal left after its dwell",
          "[geometric][schedule]") {
  // Straight sub-path (0,5) -> (10,5) through a keep-out box [4,6] x [3,7] active during [0, 15].
  const LeadPath lead({{Vec2(0, 5), Vec2(10, 5)}, {Vec2(10, 5), Vec2(10, 0)}},
                      {Region::circle(Vec2(10, 5), 0.5), Region::circle(Vec2(10, 0), 0.5)});
  std::vector<TimedGoal> goals(2);
  goals[0].region = lead.goal_regions()[0];
  goals[0].a = 0;
  goals[0].b = 60;
  goals[1].region = lead.goal_regions()[1];
  goals[1].a = 0;
  goals[1].b = 90;
  const Region box = Region::box(Vec2(4, 3), Vec2(6, 7));
  const double v = 1.0;
  const std::vector<double> dwell{3.0, 0.0};
  for (const auto& [a, b, must_wait] :
       std::vector<std::tuple<double, double, bool>>{{0.0, 15.0, true},
                                                     {2.0, 30.0, true},
                                                     {0.0, 3.0, false},
                                                     {7.0, 9.0, false},
                                                     {0.0, lgsst::kInf, false}}) {
    INFO("keep-out during [" << a << ", " << b << "]");
    const std::vector<lgsst::TimedRegion> keep{{box, a, b}};
    const lgsst::geometric::TimedLead sched(lead, goals, v, dwell, keep);
    CHECK(sched.waits() == must_wait);
    const auto& ks = sched.knot_lengths(0);
    const auto& kt = sched.knot_times(0);
    REQUIRE(ks.size() == kt.size());
    for (std::size_t k = 1; k < ks.size(); ++k) {
      CHECK(ks[k] >= ks[k - 1]);
      CHECK(kt[k] >= kt[k - 1]);
    }
    // Walk the sub-path: wherever it is inside the box, the scheduled time is outside [a, b]; a state on
    // schedule drives at the nominal speed up to the wait, and on the wait's stretch (the metre before
    // the box) slowly enough not to enter the box before it ends.
    for (int i = 0; i <= 1000; ++i) {
      const double x = 0.01 * i;
      const Vec2 p(x, 5);
      const double t = sched.time_at(0, p);
      if (box.contains(p) && std::isfinite(b)) CHECK((t >= b || t <= a));
      const double speed = sched.desired_speed(0, p, t);
      if (i < 999 && (i < 299 || i > 401 || !must_wait)) {
        CHECK(speed == Approx(v));
      } else if (i > 301 && i < 399) {
        CHECK(t + (4 - x) / std::max(speed, 1e-12) == Approx(b + lgsst::geometric::TimedLead::kWaitMargin));
      }
    }
    if (must_wait) {
      // Early at the wait: slow; the wait ends at the keep-out's end plus the margin.
      CHECK(sched.desired_speed(0, Vec2(3.5, 5), 5.0) < 0.1);
      CHECK(kt[kt.size() - 2] == Approx(b + lgsst::geometric::TimedLead::kWaitMargin));
      CHECK(sched.arrivals()[0] == Approx(b + lgsst::geometric::TimedLead::kWaitMargin + 6.0));
    } else {
      CHECK(sched.arrivals()[0] == Approx(10.0));
    }
    // The dwell: the next sub-path leaves 3 s after the arrival; in the goal the desired speed is 0 until
    // then.
    CHECK(sched.departures()[1] == Approx(sched.arrivals()[0] + 3.0));
    CHECK(sched.dwells()[0] == 3.0);
    CHECK(sched.time_at(1, Vec2(10, 5)) == Approx(sched.arrivals()[0] + 1.5));
    CHECK(sched.desired_speed(1, Vec2(10, 5), sched.arrivals()[0] + 2.9) == 0.0);
    CHECK(sched.desired_speed(1, Vec2(10, 5), sched.arrivals()[0] + 3.1) > 0.0);
  }
}

TEST_CASE("TimedLead: the slack of an early schedule never pushes a crossing into a keep-out's interval",
          "[geometric]") {
  // One straight sub-path (0,5) -> (10,5), its goal's window opening late (the schedule is early), a
  // keep-out box across it at a random place for a random interval. Without spend_slack the slower pace
  // of the whole sub-path would cross the box during its interval (the stay-within case of issue 10).
  const LeadPath lead({{Vec2(0, 5), Vec2(10, 5)}}, {Region::circle(Vec2(10, 5), 0.5)});
  Rng rng(7);
  int crossed_first = 0, waited = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = rng.uniform(1.5, 8.0), width = rng.uniform(0.2, 1.5);
    const Region box = Region::box(Vec2(x0, 3), Vec2(std::min(x0 + width, 9.0), 7));
    const double a = rng.uniform(0.0, 25.0), b = a + rng.uniform(0.5, 15.0);
    std::vector<TimedGoal> goals(1);
    goals[0].region = lead.goal_regions()[0];
    goals[0].a = rng.uniform(10.0, 45.0);
    goals[0].b = goals[0].a + rng.uniform(2.0, 20.0);
    const std::vector<lgsst::TimedRegion> keep{{box, a, b}};
    const lgsst::geometric::TimedLead sched(lead, goals, 1.0, {}, keep);
    INFO("trial " << trial << ": box from x = " << x0 << ", during [" << a << ", " << b << "], goal window ["
                  << goals[0].a << ", " << goals[0].b << "]");
    const auto& ks = sched.knot_lengths(0);
    const auto& kt = sched.knot_times(0);
    for (std::size_t k = 1; k < ks.size(); ++k) {
      REQUIRE(ks[k] >= ks[k - 1]);
      REQUIRE(kt[k] >= kt[k - 1]);
    }
    // Never early for the goal, never inside the box while it holds (2 cm walk; the walk's points on the
    // box's edges may be at the interval's ends).
    CHECK(sched.arrivals()[0] >= goals[0].a);
    for (int i = 0; i <= 500; ++i) {
      const Vec2 p(0.02 * i, 5);
      if (!box.contains(p)) continue;
      const double t = sched.time_at(0, p);
      CHECK((t <= a + 1e-9 || t >= b - 1e-9));
    }
    if (ks.size() > 2) (kt[2] - kt[1] > 1.001 * (ks[2] - ks[1]) ? waited : crossed_first) += 1;
  }
  // Both ways of spending the slack occur among the trials.
  CHECK(crossed_first > 10);
  CHECK(waited > 10);
}
