#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/dynamics/ackermann.hpp>
#include <lgsst/kinodynamic/state_metric.hpp>
#include <lgsst/spatial/spatial.hpp>
#include <lgsst/spatial/tagged_index.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "catch.hpp"

using lgsst::Rng;
using lgsst::spatial::GridIndex;
using lgsst::spatial::KdTree;
using lgsst::spatial::TaggedKdTree;

namespace {

/// Brute-force oracle: the same id -> point map, searched linearly.
template <int Dim>
struct Brute {
  using Point = std::array<double, Dim>;
  std::map<std::size_t, Point> pts;

  static double dist(const Point& a, const Point& b) {
    double s = 0.0;
    for (int d = 0; d < Dim; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
    return std::sqrt(s);
  }
  std::vector<double> sorted_distances(const Point& q) const {
    std::vector<double> out;
    for (const auto& [id, p] : pts) out.push_back(dist(q, p));
    std::sort(out.begin(), out.end());
    return out;
  }
  std::set<std::size_t> within(const Point& q, double r) const {
    std::set<std::size_t> out;
    for (const auto& [id, p] : pts)
      if (dist(q, p) <= r) out.insert(id);
    return out;
  }
};

template <int Dim>
typename KdTree<Dim>::Point random_point(Rng& rng, double lo = 0.0, double hi = 10.0) {
  typename KdTree<Dim>::Point p;
  for (auto& c : p) c = rng.uniform(lo, hi);
  return p;
}

/// Every query of tree against the oracle at q: nearest, k-nearest for a few k, within for a few r.
template <int Dim>
void check_queries(const KdTree<Dim>& tree, const Brute<Dim>& brute, const typename KdTree<Dim>::Point& q,
                   Rng& rng) {
  using Hit = typename KdTree<Dim>::Hit;
  REQUIRE(tree.size() == brute.pts.size());
  const auto ref = brute.sorted_distances(q);
  const auto nn = tree.nearest(q);
  if (ref.empty()) {
    REQUIRE(!nn);
  } else {
    REQUIRE(nn);
    REQUIRE(nn->distance == Approx(ref[0]).epsilon(1e-12).margin(1e-12));
    REQUIRE(brute.pts.count(nn->id) == 1);
    REQUIRE(Brute<Dim>::dist(q, brute.pts.at(nn->id)) == Approx(nn->distance).epsilon(1e-12).margin(1e-12));
  }
  std::vector<Hit> out;
  for (std::size_t k : {std::size_t{1}, std::size_t{3}, std::size_t{10}, ref.size() + 5}) {
    tree.k_nearest(q, k, out);
    REQUIRE(out.size() == std::min(k, ref.size()));
    std::set<std::size_t> ids;
    for (std::size_t i = 0; i < out.size(); ++i) {
      REQUIRE(out[i].distance == Approx(ref[i]).epsilon(1e-12).margin(1e-12));  // distances, not ids (ties)
      if (i > 0) REQUIRE(out[i - 1].distance <= out[i].distance);
      REQUIRE(brute.pts.count(out[i].id) == 1);  // never a removed id
      ids.insert(out[i].id);
    }
    REQUIRE(ids.size() == out.size());
  }
  for (int j = 0; j < 3; ++j) {
    const double r = rng.uniform(0.0, 3.0);
    tree.within(q, r, out);
    const auto expect = brute.within(q, r);
    std::set<std::size_t> got;
    for (std::size_t i = 0; i < out.size(); ++i) {
      REQUIRE(out[i].distance <= r);
      if (i > 0) REQUIRE(out[i - 1].distance <= out[i].distance);
      got.insert(out[i].id);
    }
    REQUIRE(got.size() == out.size());
    REQUIRE(got == expect);
  }
}

}  // namespace

TEST_CASE("empty kd-tree answers nothing and rejects bad ids", "[spatial]") {
  KdTree<3> tree;
  std::vector<KdTree<3>::Hit> out{{1, 2.0}};
  CHECK(tree.size() == 0);
  CHECK(tree.empty());
  CHECK(!tree.nearest({0, 0, 0}));
  tree.k_nearest({0, 0, 0}, 5, out);
  CHECK(out.empty());
  out.push_back({1, 2.0});
  tree.within({0, 0, 0}, 100.0, out);
  CHECK(out.empty());
  CHECK(!tree.contains(0));
  CHECK_THROWS_AS(tree.point(0), lgsst::InvalidArgument);
  CHECK_THROWS_AS(tree.remove(0), lgsst::InvalidArgument);
}

TEST_CASE("kd-tree insert and remove validate ids and points", "[spatial]") {
  KdTree<2> tree;
  tree.insert(7, {1.0, 2.0});
  CHECK(tree.contains(7));
  CHECK(tree.point(7) == std::array<double, 2>{1.0, 2.0});
  CHECK_THROWS_WITH(tree.insert(7, {3.0, 4.0}), Catch::Contains("7") && Catch::Contains("already"));
  tree.remove(7);
  CHECK(!tree.contains(7));
  CHECK_THROWS_WITH(tree.insert(7, {3.0, 4.0}), Catch::Contains("reused"));
  CHECK_THROWS_AS(tree.remove(7), lgsst::InvalidArgument);
  CHECK_THROWS_AS(tree.insert(8, {std::numeric_limits<double>::quiet_NaN(), 0.0}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(tree.insert(9, {lgsst::kInf, 0.0}), lgsst::InvalidArgument);
  CHECK(!tree.contains(8));
  tree.insert(8, {0.0, 0.0});  // the failed insert did not burn the id
  CHECK(tree.size() == 1);
  CHECK(tree.nearest({5.0, 5.0})->id == 8);
  // clear() forgets the history: ids may be used again.
  tree.clear();
  CHECK(tree.size() == 0);
  CHECK(!tree.nearest({0.0, 0.0}));
  tree.insert(7, {1.0, 1.0});
  CHECK(tree.nearest({0.0, 0.0})->distance == Approx(std::sqrt(2.0)));
}

TEST_CASE("within includes points exactly at the radius and returns every duplicate", "[spatial]") {
  KdTree<2> tree;
  std::size_t id = 100;
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y) tree.insert(id++, {static_cast<double>(x), static_cast<double>(y)});
  tree.insert(id++, {0.0, 0.0});  // duplicate of the centre
  std::vector<KdTree<2>::Hit> out;
  tree.within({0.0, 0.0}, 1.0, out);
  REQUIRE(out.size() == 6);  // 2 x centre + 4 at distance exactly 1
  CHECK(out[0].distance == 0.0);
  CHECK(out[1].distance == 0.0);
  CHECK(out[0].id < out[1].id);  // ties ordered by id
  for (std::size_t i = 2; i < 6; ++i) CHECK(out[i].distance == 1.0);
  tree.within({0.0, 0.0}, 0.0, out);
  CHECK(out.size() == 2);
  tree.within({0.0, 0.0}, -1.0, out);
  CHECK(out.empty());
  tree.within({0.0, 0.0}, lgsst::kInf, out);
  CHECK(out.size() == 50);
  tree.k_nearest({0.0, 0.0}, 1000, out);
  CHECK(out.size() == 50);
}

TEMPLATE_TEST_CASE_SIG("kd-tree matches brute force on random data", "[spatial]", ((int D), D), 1, 2, 3, 5) {
  Rng rng(100 + D);
  KdTree<D> tree;
  Brute<D> brute;
  // Sparse, large ids.
  std::set<std::size_t> used;
  auto fresh_id = [&] {
    std::size_t id = 0;
    do id = static_cast<std::size_t>(rng.next());
    while (!used.insert(id).second);
    return id;
  };
  for (int i = 0; i < 700; ++i) {
    const std::size_t id = fresh_id();
    const auto p = random_point<D>(rng);
    tree.insert(id, p);
    brute.pts[id] = p;
  }
  for (int k = 0; k < 40; ++k) check_queries(tree, brute, random_point<D>(rng, -2.0, 12.0), rng);
  // Remove a random 60% (beyond the compaction threshold) and check again.
  std::vector<std::size_t> ids;
  for (const auto& [id, p] : brute.pts) ids.push_back(id);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (rng.uniform01() < 0.6) {
      tree.remove(ids[i]);
      brute.pts.erase(ids[i]);
    }
  }
  for (int k = 0; k < 40; ++k) check_queries(tree, brute, random_point<D>(rng, -2.0, 12.0), rng);
  for (const auto& [id, p] : brute.pts) {
    REQUIRE(tree.contains(id));
    REQUIRE(tree.point(id) == p);
  }
}

TEST_CASE("kd-tree interleaved insert / remove / query against brute force", "[spatial]") {
  Rng rng(4242);
  KdTree<4> tree;
  Brute<4> brute;
  std::vector<std::size_t> live;
  std::size_t next_id = 1u << 20;
  for (int step = 0; step < 5000; ++step) {
    const double u = rng.uniform01();
    if (u < 0.57 || live.empty()) {
      const std::size_t id = next_id;
      next_id += static_cast<std::size_t>(rng.uniform_int(1, 1000));
      // Clustered points make many equal splits and near-ties.
      auto p = random_point<4>(rng);
      if (rng.bernoulli(0.3)) p = {5.0, 5.0, std::round(p[2]), 1.0};
      tree.insert(id, p);
      brute.pts[id] = p;
      live.push_back(id);
    } else if (u < 0.97) {
      const auto j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1));
      tree.remove(live[j]);
      brute.pts.erase(live[j]);
      live[j] = live.back();
      live.pop_back();
    } else {
      check_queries(tree, brute, random_point<4>(rng), rng);
    }
  }
  // Removing everything leaves an empty but usable tree.
  for (std::size_t id : live) tree.remove(id);
  brute.pts.clear();
  CHECK(tree.size() == 0);
  check_queries(tree, brute, random_point<4>(rng), rng);
  tree.insert(next_id, {1, 2, 3, 4});
  CHECK(tree.nearest({1, 2, 3, 4})->distance == 0.0);
}

TEST_CASE("kd-tree can be moved", "[spatial]") {
  KdTree<2> a;
  a.insert(1, {0, 0});
  a.insert(2, {3, 4});
  KdTree<2> b(std::move(a));
  CHECK(b.size() == 2);
  CHECK(b.nearest({3, 3})->id == 2);
  KdTree<2> c;
  c = std::move(b);
  CHECK(c.nearest({0.1, 0})->id == 1);
  CHECK(c.nearest({0.1, 0})->distance == Approx(0.1));
  b.clear();  // moved-from trees can be reset and reused
  b.insert(5, {1, 1});
  CHECK(b.size() == 1);
}

namespace {

// The metric StateMetric's points stand for, written independently: weighted differences, an angle
// difference counted as its chord 2 w sin(|d| / 2).
double chordal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double angle_weight) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  const double chord = 2.0 * angle_weight * std::sin(std::abs(a[2] - b[2]) / 2.0);
  return std::sqrt(dx * dx + dy * dy + chord * chord);
}

double point_distance(const std::array<double, 4>& p, const std::array<double, 4>& q) {
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += (p[k] - q[k]) * (p[k] - q[k]);
  return std::sqrt(s);
}

}  // namespace

TEST_CASE("StateMetric maps angles to chords and applies weights", "[spatial]") {
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  const lgsst::kinodynamic::StateMetric<lgsst::dynamics::Ackermann> m(car, 0.5);
  static_assert(decltype(m)::kDim == 4);
  const Eigen::Vector3d x(1.0, 2.0, 0.3);
  const auto p = m.embed(x);
  CHECK(p[0] == 1.0);
  CHECK(p[1] == 2.0);
  CHECK(p[2] == Approx(0.5 * std::cos(0.3)));
  CHECK(p[3] == Approx(0.5 * std::sin(0.3)));
  // Angles that differ by a full turn embed to the same point.
  const Eigen::Vector3d y(1.0, 2.0, 0.3 + 2 * std::numbers::pi);
  CHECK(point_distance(p, m.embed(y)) == Approx(0.0).margin(1e-12));
  // Across the wrap: 3.1 and -3.1 are 2 pi - 6.2 = 0.083 apart.
  const Eigen::Vector3d a(0.0, 0.0, 3.1), b(0.0, 0.0, -3.1);
  const double dtheta = 2 * std::numbers::pi - 6.2;
  CHECK(point_distance(m.embed(a), m.embed(b)) == Approx(2 * 0.5 * std::sin(dtheta / 2)));
  CHECK(point_distance(m.embed(a), m.embed(b)) == Approx(0.5 * dtheta).epsilon(1e-3));  // chord ~ arc
  // Distances between embedded points are the chordal metric.
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d u(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-10, 10));
    const Eigen::Vector3d v(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-10, 10));
    REQUIRE(point_distance(m.embed(u), m.embed(v)) == Approx(chordal_distance(u, v, 0.5)).margin(1e-12));
  }
}

TEST_CASE("kd-tree over StateMetric points finds the nearest state across the angle wrap", "[spatial]") {
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  const lgsst::kinodynamic::StateMetric<lgsst::dynamics::Ackermann> m(car, 0.3);
  KdTree<4> tree;
  Rng rng(9);
  std::vector<Eigen::Vector3d> states;
  for (std::size_t i = 0; i < 2000; ++i) {
    states.emplace_back(rng.uniform(0, 10), rng.uniform(0, 10),
                        rng.uniform(-std::numbers::pi, std::numbers::pi));
    tree.insert(i, m.embed(states.back()));
  }
  std::vector<KdTree<4>::Hit> out;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q(rng.uniform(0, 10), rng.uniform(0, 10),
                            rng.uniform(-20, 20));  // unwrapped angles
    double best = lgsst::kInf;
    for (const auto& s : states) best = std::min(best, chordal_distance(q, s, 0.3));
    REQUIRE(tree.nearest(m.embed(q))->distance == Approx(best).margin(1e-12));
    tree.within(m.embed(q), 0.8, out);
    std::size_t count = 0;
    for (const auto& s : states) count += chordal_distance(q, s, 0.3) <= 0.8 - 1e-9;
    std::size_t count_hi = 0;
    for (const auto& s : states) count_hi += chordal_distance(q, s, 0.3) <= 0.8 + 1e-9;
    REQUIRE(out.size() >= count);
    REQUIRE(out.size() <= count_hi);
  }
}

// ---- The SST tree's tagged neighbour indexes (GridIndex, TaggedKdTree) against brute force ----

namespace {

/// Brute-force oracle of a tagged index: the same squared distance, summed in coordinate order.
template <int Dim>
struct TaggedBrute {
  using Point = std::array<double, Dim>;
  std::map<std::size_t, std::pair<Point, std::uint64_t>> pts;
  static double d2(const Point& a, const Point& b) {
    double s = 0.0;
    for (int d = 0; d < Dim; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
    return s;
  }
  std::map<std::size_t, double> within(const Point& q, double r, std::uint64_t tag) const {
    std::map<std::size_t, double> out;
    for (const auto& [id, pt] : pts)
      if (pt.second == tag && d2(q, pt.first) <= r * r) out[id] = d2(q, pt.first);
    return out;
  }
  /// Nearest of the tag: (id, squared distance), ties to the lower id; id = SIZE_MAX when none.
  std::pair<std::size_t, double> nearest(const Point& q, std::uint64_t tag) const {
    std::pair<std::size_t, double> best{SIZE_MAX, lgsst::kInf};
    for (const auto& [id, pt] : pts)  // ascending ids: the first of equal distances wins
      if (pt.second == tag && (best.first == SIZE_MAX || d2(q, pt.first) < best.second))
        best = {id, d2(q, pt.first)};
    return best;
  }
};

/// Inserts p under id into the index and its brute-force twin, and remembers id as live.
template <class Index, int Dim>
void add_live(Index& index, TaggedBrute<Dim>& brute, std::vector<std::size_t>& live, std::size_t id,
              const std::array<double, static_cast<std::size_t>(Dim)>& p, std::uint64_t tag) {
  index.insert(id, p, tag);
  brute.pts[id] = {p, tag};
  live.push_back(id);
}

/// Removes a live id drawn by rng from the index and its twin.
template <class Index, int Dim>
void remove_random_live(Index& index, TaggedBrute<Dim>& brute, std::vector<std::size_t>& live, Rng& rng) {
  const auto j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1));
  index.remove(live[j]);
  brute.pts.erase(live[j]);
  live[j] = live.back();
  live.pop_back();
}

template <class Index, std::size_t Dim>
void check_tagged(const Index& index, const TaggedBrute<static_cast<int>(Dim)>& brute,
                  const std::array<double, Dim>& q, std::uint64_t tag, double r, bool exact_ties) {
  REQUIRE(index.size() == brute.pts.size());
  std::map<std::size_t, double> got;
  index.visit_within(
      q, r,
      [&](std::size_t id, double d2) {
        REQUIRE(got.count(id) == 0);  // each point once
        got[id] = d2;
      },
      tag);
  REQUIRE(got == brute.within(q, r, tag));  // ids and bit-identical squared distances
  const auto nn = index.nearest(q, tag);
  const auto ref = brute.nearest(q, tag);
  if (ref.first == SIZE_MAX) {
    REQUIRE(!nn);
  } else {
    REQUIRE(nn);
    REQUIRE(nn->distance == std::sqrt(ref.second));
    if (exact_ties) REQUIRE(nn->id == ref.first);
  }
}

template <class Index>
Index make_index(double cell, double finest) {
  if constexpr (std::is_same_v<Index, GridIndex<4>>)
    return Index(cell, {0, 1, 3}, finest);
  else
    return Index(cell, {0, 1, 3});
}

}  // namespace

TEMPLATE_TEST_CASE("tagged indexes match brute force under inserts, removals and tags", "[spatial]",
                   (GridIndex<4>), (TaggedKdTree<4>)) {
  constexpr bool kGrid = std::is_same_v<TestType, GridIndex<4>>;
  // The last pair lets the grid halve its cells as the points grow dense (kd trees ignore it).
  int refined = 0;  // configurations whose cells were halved
  for (const auto& [cell, finest] : {std::pair{0.25, 0.25}, {1.0, 1.0}, {7.0, 7.0}, {7.0, 0.4}}) {
    Rng rng(9000 + static_cast<std::uint64_t>(cell * 100 + 1 / finest));
    TestType index = make_index<TestType>(cell, finest);
    TaggedBrute<4> brute;
    std::vector<std::size_t> live;
    std::size_t next_id = 0;
    // Where the cells may halve, 3000 insertions first so that the points grow dense enough.
    const int preload = kGrid && finest < cell ? 3000 : 0;
    for (int step = -preload; step < 4000; ++step) {
      const double u = step < 0 ? 0.0 : rng.uniform01();
      if (u < 0.55 || live.empty()) {
        std::array<double, 4> p{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1),
                                rng.uniform(0, 3)};
        // Clusters (equal coordinates, points on cell boundaries, exact duplicates) and far points.
        if (rng.bernoulli(0.2)) p = {std::round(p[0]), 0.5 * std::round(2 * p[1]), 0.0, cell};
        if (rng.bernoulli(0.01)) p[0] = 1e150;
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 3)) << 32;
        add_live(index, brute, live, next_id, p, tag);
        next_id += static_cast<std::size_t>(rng.uniform_int(1, 3));
      } else if (u < 0.9) {
        remove_random_live(index, brute, live, rng);
      } else {
        std::array<double, 4> q{rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-1, 1),
                                rng.uniform(0, 3)};
        if (rng.bernoulli(0.2)) q = {std::round(q[0]), 0.5, 0.0, cell};
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 4)) << 32;  // tag 4: never used
        for (const double r : {0.0, 0.5 * cell, cell, 3.0, 40.0, lgsst::kInf})
          check_tagged(index, brute, q, tag, r, kGrid);
      }
    }
    if constexpr (kGrid) refined += index.cell_size() < cell ? 1 : 0;
    for (std::size_t id : live) index.remove(id);
    REQUIRE(index.size() == 0);
    REQUIRE(!index.nearest({0, 0, 0, 0}, 0));
  }
  if constexpr (kGrid) CHECK(refined == 1);  // the last grid halved its cells, and only it
}

TEST_CASE("grid index validates its input and answers NaN queries with nothing", "[spatial]") {
  CHECK_THROWS_WITH(GridIndex<3>(0.0, {0, 1, 2}), Catch::Contains("cell size"));
  CHECK_THROWS_WITH(GridIndex<3>(-1.0, {0, 1, 2}), Catch::Contains("-1"));
  CHECK_THROWS_WITH(GridIndex<3>(1.0, {0, 1, 3}), Catch::Contains("coordinate 3"));
  CHECK_THROWS_WITH(GridIndex<3>(1.0, {0, 1, 1}), Catch::Contains("twice"));
  GridIndex<3> g(1.0, {0, 1, 2});
  CHECK(!g.nearest({0, 0, 0}));
  g.insert(4, {1, 2, 3});
  CHECK_THROWS_WITH(g.insert(4, {0, 0, 0}), Catch::Contains("4") && Catch::Contains("already"));
  CHECK_THROWS_AS(g.insert(5, {std::numeric_limits<double>::quiet_NaN(), 0, 0}), lgsst::InvalidArgument);
  CHECK_THROWS_AS(g.insert(5, {0, lgsst::kInf, 0}), lgsst::InvalidArgument);
  CHECK(!g.contains(5));
  CHECK_THROWS_AS(g.remove(5), lgsst::InvalidArgument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int visits = 0;
  g.visit_within({nan, 0, 0}, 10.0, [&](std::size_t, double) { ++visits; });
  g.visit_within({1, 2, 3}, nan, [&](std::size_t, double) { ++visits; });
  CHECK(visits == 0);
  CHECK(!g.nearest({nan, 2, 3}));
  CHECK(g.nearest({1, 2, 3}, 7) == std::nullopt);  // no point with tag 7
  g.remove(4);
  g.insert(4, {0, 0, 0});  // ids may come back after removal
  CHECK(g.nearest({1, 0, 0})->id == 4);
  // Ties go to the lower id, whatever the insertion order.
  g.insert(2, {0, 0, 0});
  g.insert(9, {0, 0, 0});
  CHECK(g.nearest({0.5, 0, 0})->id == 2);
  CHECK(g.nearest({50, 0, 0})->id == 2);  // beyond one cell: the linear scan, same rule
  g.clear();
  CHECK(g.size() == 0);
  CHECK(!g.nearest({0, 0, 0}));
}

TEST_CASE("grid nearest: a gridded coordinate every point shares, and queries far from every point",
          "[spatial]") {
  // SST-STL's selection index grids the time coordinate, which is 0 for every node of an unscheduled
  // tree and lies on a cell boundary; the shell search must still stop early, and must stay exact
  // when it grows many shells (sparse points, far queries) or falls back to the scan of every cell.
  int refined = 0;
  for (const auto& [cell, finest] : {std::pair{0.1, 0.1}, {0.5, 0.5}, {3.0, 3.0}, {3.0, 0.3}}) {
    Rng rng(7100 + static_cast<std::uint64_t>(cell * 10 + 1 / finest));
    GridIndex<4> index(cell, {0, 1, 3}, finest);
    TaggedBrute<4> brute;
    std::vector<std::size_t> live;
    const int preload = finest < cell ? 3000 : 0;  // dense enough to halve the cells
    for (int step = -preload; step < 3000; ++step) {
      const double u = step < 0 ? 0.0 : rng.uniform01();
      if (u < 0.5 || live.empty()) {
        const std::array<double, 4> p{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1), 0.0};
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 1));
        const std::size_t id = static_cast<std::size_t>(step + preload);
        add_live(index, brute, live, id, p, tag);
      } else if (u < 0.8) {
        remove_random_live(index, brute, live, rng);
      } else {
        const double spread = rng.bernoulli(0.5) ? 6.0 : 40.0;
        const std::array<double, 4> q{rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                                      rng.uniform(-1, 1), rng.bernoulli(0.8) ? 0.0 : rng.uniform(-2, 2)};
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 2));  // tag 2: never used
        check_tagged(index, brute, q, tag, cell, true);
      }
    }
    refined += index.cell_size() < cell ? 1 : 0;
  }
  CHECK(refined == 1);  // the last grid halved its cells as the points grew dense, and only it
}

TEST_CASE("grid nearest on a thin index: a few points per block, by brute force", "[spatial]") {
  // With few blocks and few points per block, nearest() goes from the query's own cell straight to the
  // pass over the blocks (no shell of neighbours): that pass must find the nearest point alone, in
  // the query's block or any other, near or far, among clusters and lone points.
  for (const auto& [cap, spread] : {std::pair{3, 2.0}, {12, 2.0}, {12, 20.0}, {25, 6.0}, {25, 60.0}}) {
    Rng rng(7300 + static_cast<std::uint64_t>(cap * 100 + spread));
    GridIndex<4> index(0.5, {0, 1, 3}, 0.5);
    TaggedBrute<4> brute;
    std::vector<std::size_t> live;
    for (int step = 0; step < 2500; ++step) {
      const double u = rng.uniform01();
      if ((u < 0.45 && live.size() < static_cast<std::size_t>(cap)) || live.empty()) {
        std::array<double, 4> p{rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                                rng.uniform(-1, 1), rng.uniform(0, 2)};
        if (rng.bernoulli(0.3) && !live.empty()) {  // a cluster: next to a live point
          p = brute.pts
                  .at(live[static_cast<std::size_t>(
                      rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1))])
                  .first;
          p[0] += rng.uniform(-0.3, 0.3);
        }
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 1));
        const auto id = static_cast<std::size_t>(step);
        add_live(index, brute, live, id, p, tag);
      } else if (u < 0.6) {
        remove_random_live(index, brute, live, rng);
      } else {
        const double far = rng.bernoulli(0.5) ? spread : 4 * spread;
        const std::array<double, 4> q{rng.uniform(-far, far), rng.uniform(-far, far), rng.uniform(-1, 1),
                                      rng.uniform(-1, 3)};
        check_tagged(index, brute, q, static_cast<std::uint64_t>(rng.uniform_int(0, 2)), 0.5, true);
      }
    }
  }
}

TEST_CASE("grid lowest_within is the least (key, distance, id) within the radius, by brute force",
          "[spatial]") {
  // Keys as SST's costs: many exact ties (the paper's cost is flat between windows), infinities and
  // a few NaN (never chosen); points in clusters and exact duplicates; inserts and removals mixed.
  struct Entry {
    std::array<double, 4> p;
    std::uint64_t tag;
    double key;
  };
  std::size_t checks = 0, ties_decided_by_distance = 0;
  int refined = 0;
  for (const auto& [cell, finest] : {std::pair{0.25, 0.25}, {1.0, 1.0}, {7.0, 7.0}, {7.0, 0.2}}) {
    Rng rng(4242 + static_cast<std::uint64_t>(cell * 100 + 1 / finest));
    GridIndex<4> index(cell, {0, 1, 3}, finest);
    std::map<std::size_t, Entry> brute;
    std::vector<std::size_t> live;
    std::size_t next_id = 0;
    const int preload = finest < cell ? 3000 : 0;  // dense enough to halve the cells
    for (int step = -preload; step < 5000; ++step) {
      const double u = step < 0 ? 0.0 : rng.uniform01();
      if (u < 0.55 || live.empty()) {
        std::array<double, 4> p{rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-1, 1),
                                rng.uniform(0, 3)};
        if (rng.bernoulli(0.2)) p = {std::round(p[0]), 0.5 * std::round(2 * p[1]), 0.0, cell};
        double key = static_cast<double>(rng.uniform_int(0, 3)) * 0.5;  // ties
        if (rng.bernoulli(0.3)) key = rng.uniform(0, 2);
        if (rng.bernoulli(0.03)) key = lgsst::kInf;
        if (rng.bernoulli(0.03)) key = std::numeric_limits<double>::quiet_NaN();
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 2));
        index.insert(next_id, p, tag, key);
        brute[next_id] = {p, tag, key};
        live.push_back(next_id);
        next_id += static_cast<std::size_t>(rng.uniform_int(1, 3));
      } else if (u < 0.85) {
        const auto j =
            static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1));
        index.remove(live[j]);
        brute.erase(live[j]);
        live[j] = live.back();
        live.pop_back();
      } else {
        std::array<double, 4> q{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1),
                                rng.uniform(0, 3)};
        const auto tag = static_cast<std::uint64_t>(rng.uniform_int(0, 3));  // tag 3: never used
        for (const double r : {0.0, 0.3 * cell, cell, 2.5, lgsst::kInf}) {
          // Brute force: every point of the tag within r (squared distance summed in order).
          bool found = false;
          std::size_t best = 0;
          double best_key = 0, best_d2 = 0;
          int at_best_key = 0;
          for (const auto& [id, e] : brute) {
            if (e.tag != tag || std::isnan(e.key)) continue;
            double d2 = 0;
            for (int d = 0; d < 4; ++d) d2 += (q[d] - e.p[d]) * (q[d] - e.p[d]);
            if (!(d2 <= r * r)) continue;
            if (!found || e.key < best_key ||
                (e.key == best_key && (d2 < best_d2 || (d2 == best_d2 && id < best)))) {
              at_best_key = found && e.key == best_key ? at_best_key + 1 : 1;
              found = true;
              best = id;
              best_key = e.key;
              best_d2 = d2;
            } else if (e.key == best_key) {
              ++at_best_key;
            }
          }
          const auto hit = index.lowest_within(q, r, tag);
          REQUIRE(hit.has_value() == found);
          ++checks;
          if (!found) continue;
          REQUIRE(hit->id == best);
          REQUIRE(hit->key == best_key);
          REQUIRE(hit->distance2 == best_d2);
          if (at_best_key > 1) ++ties_decided_by_distance;
        }
      }
    }
    refined += index.cell_size() < cell ? 1 : 0;
    for (std::size_t id : live) index.remove(id);
    REQUIRE(index.size() == 0);
    REQUIRE(!index.lowest_within({0, 0, 0, 0}, lgsst::kInf, 0));
  }
  // The instances exercise what matters: many answers among equal keys, and cells halved while the
  // points grew dense (re-bucketed cells must stay sorted by key, or the early stop goes wrong).
  CHECK(checks > 10000);
  CHECK(ties_decided_by_distance > 1000);
  CHECK(refined == 1);
}

TEST_CASE("grid lowest_within over long runs of equal keys, by brute force", "[spatial]") {
  // Dense cells where most keys tie (runs of hundreds: the outward search along the first coordinate
  // the cells do not cut, here 2), with equal and duplicated values of that coordinate, exact
  // duplicates of points, and removals that cut runs anywhere.
  Rng rng(5151);
  GridIndex<4> index(2.0, {0, 1, 3});
  std::map<std::size_t, std::pair<std::array<double, 4>, double>> brute;
  std::vector<std::size_t> live;
  std::size_t checks = 0, far_winners = 0, lone_winners = 0;
  for (std::size_t id = 0; id < 12000; ++id) {
    std::array<double, 4> p{rng.uniform(0, 4), rng.uniform(0, 4), rng.uniform(-1, 1), rng.uniform(0, 2)};
    if (rng.bernoulli(0.15)) p[2] = 0.25 * std::round(4 * p[2]);             // equal sort coordinates
    if (rng.bernoulli(0.05) && !live.empty()) p = brute[live.back()].first;  // an exact duplicate
    // Long runs of every key, and of NaN keys after them (never chosen; a run's end must not be
    // sought by key < x, which is false for NaN).
    const double u = rng.uniform(0, 1);
    const double key = u < 0.6 ? 0.0 : u < 0.7 ? 1.0 : u < 0.8 ? 2.0 : std::nan("");
    index.insert(id, p, 0, key);
    brute[id] = {p, key};
    live.push_back(id);
    if (rng.bernoulli(0.2)) {
      const auto j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1));
      index.remove(live[j]);
      brute.erase(live[j]);
      live[j] = live.back();
      live.pop_back();
    }
    if (id % 10 != 0) continue;
    std::array<double, 4> q{rng.uniform(-0.5, 4.5), rng.uniform(-0.5, 4.5), rng.uniform(-1.2, 1.2),
                            rng.uniform(0, 2)};
    if (rng.bernoulli(0.2))
      q = brute[live[static_cast<std::size_t>(
                    rng.uniform_int(0, static_cast<std::int64_t>(live.size()) - 1))]]
              .first;
    for (const double r : {0.05, 0.3, 1.0, 3.0}) {
      bool found = false;
      std::size_t best = 0;
      double best_key = 0, best_d2 = 0;
      for (const auto& [i, e] : brute) {
        double d2 = 0;
        for (int d = 0; d < 4; ++d) d2 += (q[d] - e.first[d]) * (q[d] - e.first[d]);
        if (!(d2 <= r * r) || std::isnan(e.second)) continue;
        if (!found || e.second < best_key ||
            (e.second == best_key && (d2 < best_d2 || (d2 == best_d2 && i < best)))) {
          found = true;
          best = i;
          best_key = e.second;
          best_d2 = d2;
        }
      }
      const auto hit = index.lowest_within(q, r);
      REQUIRE(hit.has_value() == found);
      ++checks;
      if (!found) continue;
      REQUIRE(hit->id == best);
      REQUIRE(hit->distance2 == best_d2);
      const auto& w = brute[best].first;
      far_winners += std::abs(w[2] - q[2]) > 0.05 ? 1 : 0;  // the search had to go some way along it
      lone_winners += best_key == 2.0 ? 1 : 0;
    }
  }
  // Four cells of about 2,400 points: runs of each key above kLongRun, of key 0 above kSeekRun.
  CHECK(index.size() > 9000);
  CHECK(checks > 4000);
  CHECK(far_winners > 500);
  CHECK(lone_winners > 50);  // a winner past the runs of lower keys (the run's end matters there)
}

TEST_CASE("grid lowest_within searches a long run whatever the scale of its coordinate", "[spatial]") {
  // One cell, one key: the run's start is sought by interpolating the coordinate it is sorted by
  // (then bisected); with values from 1e-300 to 1e307 the interpolation's differences overflow.
  Rng rng(77);
  auto value = [&] {
    const double u = rng.uniform(-1, 1);
    switch (rng.uniform_int(0, 2)) {
      case 0:
        return u;
      case 1:
        return 1e307 * u;
      default:
        return 1e-300 * u;
    }
  };
  GridIndex<4> index(100.0, {0, 1, 3});
  std::vector<std::array<double, 4>> pts;
  for (std::size_t id = 0; id < 3000; ++id) {  // a run longer than kSeekRun
    pts.push_back({rng.uniform(0, 1), rng.uniform(0, 1), value(), 0.5});
    index.insert(id, pts.back(), 0, 0.0);
  }
  std::size_t within = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::array<double, 4> q{rng.uniform(0, 1), rng.uniform(0, 1), value(), 0.5};
    for (const double r : {1e-3, 0.5, 1e306}) {
      bool found = false;
      std::size_t best = 0;
      double best_d2 = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        double d2 = 0;
        for (int d = 0; d < 4; ++d) d2 += (q[d] - pts[i][d]) * (q[d] - pts[i][d]);
        if (d2 <= r * r && (!found || d2 < best_d2)) {
          found = true;
          best = i;
          best_d2 = d2;
        }
      }
      const auto hit = index.lowest_within(q, r);
      REQUIRE(hit.has_value() == found);
      if (!found) continue;
      ++within;
      REQUIRE(hit->id == best);
    }
  }
  CHECK(within > 1000);
  // Evenly spaced values, the other coordinates equal: interpolation probes land on the answer
  // itself, and a start one place off reads nothing within a radius below the spacing.
  GridIndex<4> even(100.0, {0, 1, 3});
  for (std::size_t id = 0; id < 3000; ++id) even.insert(id, {0.5, 0.5, static_cast<double>(id), 0.5}, 0, 0.0);
  for (int k = -2; k < 3002; ++k)
    for (const double dx : {-0.25, 0.0, 0.25}) {
      const double x = k + dx;
      const auto hit = even.lowest_within({0.5, 0.5, x, 0.5}, 0.3);
      REQUIRE(hit.has_value() == (k >= 0 && k < 3000));
      if (hit) CHECK(hit->id == static_cast<std::size_t>(k));
    }
}

TEST_CASE("grid cells halve while the points are dense, never below the finest size", "[spatial]") {
  CHECK_THROWS_WITH(GridIndex<3>(1.0, {0, 1, 2}, 2.0), Catch::Contains("finest") && Catch::Contains("2"));
  CHECK_THROWS_WITH(GridIndex<3>(1.0, {0, 1, 2}, -0.5), Catch::Contains("-0.5"));
  // Points on one spot: no halving spreads them, so the cells halve down to the finest size and stop.
  GridIndex<3> spot(8.0, {0, 1, 2}, 1.0);
  for (std::size_t i = 0; i < 1000; ++i) spot.insert(i, {0.5, 0.5, 0.5}, 0, static_cast<double>(i % 7));
  CHECK(spot.cell_size() == 1.0);
  const auto hit = spot.lowest_within({0.6, 0.5, 0.5}, 0.2);
  REQUIRE(hit);
  CHECK(hit->id == 0);  // key 0, all at the same distance: the lowest id
  spot.clear();
  CHECK(spot.cell_size() == 8.0);  // a cleared index starts over with the constructor's cells
  // A sparse spread keeps the coarse cells: 600 points over 100 x 100 cells of 1 are ~1 per cell.
  GridIndex<3> sparse(1.0, {0, 1, 2}, 0.25);
  Rng rng(31);
  for (std::size_t i = 0; i < 600; ++i) sparse.insert(i, {rng.uniform(0, 100), rng.uniform(0, 100), 0.0});
  CHECK(sparse.cell_size() == 1.0);
  // 64 points in one cell, then one more: halved once (the 65 spread over four finer cells).
  GridIndex<3> grid(2.0, {0, 1, 2}, 0.5);
  for (std::size_t i = 0; i < 64; ++i)
    grid.insert(i, {0.5 + static_cast<double>(i % 2), 0.5 + static_cast<double>(i / 2 % 2), 0.0});
  CHECK(grid.cell_size() == 2.0);
  grid.insert(64, {0.5, 0.5, 0.0});
  CHECK(grid.cell_size() == 1.0);
  CHECK(grid.size() == 65);
  CHECK(grid.nearest({1.4, 1.4, 0.0})->distance == Approx(std::sqrt(0.02)));  // (1.5, 1.5)
}
