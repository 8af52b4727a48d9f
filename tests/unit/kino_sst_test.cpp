// Structural invariants of the SST tree (Li et al. 2016) and of the paper's modifications (Alg. 4),
// checked on real runs, plus the monitor record of every node against the offline evaluator.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <lgsst/dynamics/ackermann.hpp>
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/kinodynamic/layered_sst.hpp>
#include <lgsst/stl/stl.hpp>
#include <lgsst/task/candidate_plans.hpp>
#include <lgsst/world/workspace.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "catch.hpp"

namespace {

using lgsst::Vec2;
using Car = lgsst::dynamics::Ackermann;
using Sst = lgsst::kinodynamic::LayeredSst<Car>;

const char* kSpec =
    "F[0,3](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3) & "
    "F[20,40](dist((x,y),(10,4)) <= 0.3) & F[35,65](dist((x,y),(10,1)) <= 0.3)";

struct World {
  lgsst::world::Workspace ws{Vec2(0, 0), Vec2(12, 8)};
  Car car{0.4, {0.0, 1.5}, {-0.5, 0.5}};
  lgsst::stl::Formula formula;
  std::vector<lgsst::TimedGoal> goals;
  World() {
    ws.add(lgsst::world::Box{Vec2(2.1, 0.5), Vec2(2.5, 2.5)});
    formula = lgsst::stl::parse(kSpec, {"x", "y", "theta"});
    goals = lgsst::stl::extract_fragment(formula, 0, 1).goals;
  }
};

/// The lead path of the best order (seed 3) and its schedule (which points to the lead: not movable).
struct Guide {
  std::vector<int> order;
  lgsst::geometric::LeadPath lead;
  lgsst::geometric::TimedLead schedule;
  explicit Guide(const World& w)
      : order(best_order(w)), lead(plan_lead(w, order)), schedule(lead, in_order(w, order), 0.9) {}
  Guide(const Guide&) = delete;
  Guide& operator=(const Guide&) = delete;

  static std::vector<int> best_order(const World& w) {
    const auto plans = lgsst::task::candidate_plans(w.goals, Vec2(0.5, 1.0), w.car.max_speed());
    REQUIRE(!plans.orders.empty());
    return plans.orders[0].order;
  }
  static lgsst::geometric::LeadPath plan_lead(const World& w, const std::vector<int>& order) {
    lgsst::Rng rng(3);
    return lgsst::geometric::LeadPath::plan(w.ws, Vec2(0.5, 1.0), w.goals, order, {}, rng);
  }
  static std::vector<lgsst::TimedGoal> in_order(const World& w, const std::vector<int>& order) {
    std::vector<lgsst::TimedGoal> out;
    for (int g : order) out.push_back(w.goals[static_cast<std::size_t>(g)]);
    return out;
  }
};

std::vector<double> flatten(const std::vector<Car::State>& xs) {
  std::vector<double> f;
  for (const auto& x : xs) f.insert(f.end(), x.data(), x.data() + 3);
  return f;
}

/// Alg. 6 among the layers a node may join, by brute force over every layer: adjacent to its parent's
/// and, after the first k goals of the lead's order, 2k-1 .. 2k+1 (the last goal lies in layer L-1);
/// the nearest of all layers when it is one of them, else the nearest of them (within r_prop).
int expected_layer(const lgsst::geometric::LeadPath& lead, const Vec2& p, int parent_layer,
                   std::uint32_t progress, const lgsst::kinodynamic::SstOptions& o) {
  const int last = lead.num_layers() - 1;
  int k = 0;
  while (k < static_cast<int>(lead.order().size()) &&
         (progress >> lead.order()[static_cast<std::size_t>(k)]) & 1u)
    ++k;
  int lo = std::max(parent_layer - 1, 0), hi = std::min(parent_layer + 1, last);
  const int plo = std::min(k > 0 ? 2 * k - 1 : 0, last), phi = std::min(2 * k + 1, last);
  if (!lead.order().empty() && std::max(lo, plo) <= std::min(hi, phi)) {
    lo = std::max(lo, plo);
    hi = std::min(hi, phi);
  }
  std::vector<double> d(static_cast<std::size_t>(last + 1));
  for (int l = 0; l <= last; ++l) d[static_cast<std::size_t>(l)] = lead.layer_distance(p, l);
  const auto nearest = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
  if (nearest >= lo && nearest <= hi) return nearest;
  const auto among = static_cast<int>(std::min_element(d.begin() + lo, d.begin() + hi + 1) - d.begin());
  REQUIRE(d[static_cast<std::size_t>(among)] <= o.propagation_radius + 1e-9);
  return among;
}

void check_tree(const Sst& sst, const World& w, const lgsst::kinodynamic::SstOptions& o,
                const lgsst::geometric::LeadPath* lead, bool expect_pruning) {
  struct N {
    int parent;
    double time, cost;
    int layer;
    std::uint32_t progress;
    bool active, alive, doomed;
    Vec2 p;
  };
  std::vector<N> nodes;
  sst.for_each_node([&](const Sst::NodeView& n) {
    nodes.push_back({n.parent, n.time, n.cost, n.layer, n.progress, n.active, n.alive, n.doomed,
                     w.car.position(n.state)});
  });
  const auto st = sst.stats();
  std::size_t alive = 0, active = 0, dead = 0;
  std::vector<int> children(nodes.size(), 0);
  for (const auto& n : nodes)
    if (n.alive && n.parent >= 0) ++children[static_cast<std::size_t>(n.parent)];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto& n = nodes[i];
    alive += n.alive;
    active += n.active;
    dead += !n.alive;
    if (n.active) REQUIRE(n.alive);
    if (i == 0) continue;
    const auto& par = nodes[static_cast<std::size_t>(n.parent)];
    if (n.alive) REQUIRE(par.alive);  // deletion only ever removes leaves
    REQUIRE(n.time > par.time);
    REQUIRE(n.time <= o.horizon + 1e-9);
    REQUIRE(n.cost >= par.cost);                           // the paper's cost only grows along a path
    REQUIRE((n.progress & par.progress) == par.progress);  // goals once met stay met
    REQUIRE(w.ws.valid(n.p));
    if (lead != nullptr) {
      REQUIRE(std::abs(n.layer - par.layer) <= 1);                               // Alg. 4 line 11
      REQUIRE(lead->distance(n.p) <= o.propagation_radius + 1e-9);               // Alg. 4 line 9
      REQUIRE(n.layer == expected_layer(*lead, n.p, par.layer, n.progress, o));  // Alg. 6
    }
    if (expect_pruning && n.alive && !n.active) REQUIRE(children[i] > 0);  // inactive leaves are deleted
  }
  REQUIRE(alive == st.tree_states);
  REQUIRE(active == st.active);
  // Witnesses (Li et al.): each has one representative, active and of the witness's own class
  // (layer and task progress), within the pruning radius of it; every active node represents one.
  std::vector<int> represented(nodes.size(), 0);
  sst.for_each_witness([&](const Sst::WitnessView& wv) {
    const auto r = static_cast<std::size_t>(wv.representative);
    REQUIRE(r < nodes.size());
    REQUIRE(nodes[r].active);
    REQUIRE(nodes[r].layer == wv.layer);
    REQUIRE(nodes[r].progress == wv.progress);
    const auto p = sst.witness_metric_point(wv.representative);
    double d2 = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) d2 += (p[k] - wv.point[k]) * (p[k] - wv.point[k]);
    REQUIRE(std::sqrt(d2) <= o.pruning_radius + 1e-12);
    ++represented[r];
  });
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (expect_pruning) REQUIRE(represented[i] == (nodes[i].active ? 1 : 0));  // active <=> represents
  if (expect_pruning) REQUIRE(st.witnesses == st.active);
  if (expect_pruning) {
    REQUIRE(dead > 0);
    REQUIRE(active < alive);
  } else {
    REQUIRE(dead == 0);
    REQUIRE(active == nodes.size());
  }
  // Monitor record and task progress of sampled nodes against brute force on the re-integrated path.
  lgsst::Rng pick(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int id = static_cast<int>(pick.uniform_int(0, static_cast<std::int64_t>(nodes.size()) - 1));
    const auto seq = sst.path_to(id);
    std::vector<double> t;
    std::vector<Car::State> xs;
    lgsst::kinodynamic::simulate(w.car, o.integration, o.step, Car::State(0.5, 1.0, M_PI / 2),
                                 std::span<const Car::Control>(seq.controls),
                                 std::span<const int>(seq.durations), t, xs);
    REQUIRE(t.back() == Approx(nodes[static_cast<std::size_t>(id)].time).margin(1e-9));
    REQUIRE((w.car.position(xs.back()) - nodes[static_cast<std::size_t>(id)].p).norm() < 1e-12);
    const auto f = flatten(xs);
    const double offline = lgsst::stl::robustness(w.formula, lgsst::stl::SignalView{t, f, 3});
    const auto v = sst.verdict(id);
    REQUIRE(v.exact);
    REQUIRE(v.value == offline);
    REQUIRE(nodes[static_cast<std::size_t>(id)].doomed == v.hopeless());  // the kind stored at creation
    std::uint32_t met = 0;
    for (std::size_t g = 0; g < w.goals.size(); ++g)
      for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= w.goals[g].a && t[k] <= w.goals[g].b && w.goals[g].region.contains(w.car.position(xs[k])))
          met |= 1u << g;
    REQUIRE(met == nodes[static_cast<std::size_t>(id)].progress);
  }
}

}  // namespace

TEST_CASE("SST tree invariants with pruning, guided (LG-SST-STL)", "[kino]") {
  World w;
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 70;
  o.max_iterations = 20000;
  const Guide guide(w);
  const lgsst::stl::Monitor mon(w.formula);
  Sst sst(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, &guide.lead, o, 11, &guide.schedule);
  // run_time is the time inside run(), summed over the calls (the last returns at once: the budget is
  // spent), within the wall time around them.
  const auto t0 = std::chrono::steady_clock::now();
  sst.run(t0 + std::chrono::hours(1), nullptr, {}, 0.05, 12000);
  const double first = sst.stats().run_time;
  sst.run(t0 + std::chrono::hours(1));
  const double second = sst.stats().run_time;
  sst.run(t0 + std::chrono::hours(1));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(sst.stats().iterations == 20000);
  REQUIRE(first > 0);
  REQUIRE(second > first);
  REQUIRE(sst.stats().run_time >= second);
  REQUIRE(sst.stats().run_time <= wall);
  check_tree(sst, w, o, &guide.lead, true);
}

TEST_CASE("SST tree invariants without pruning (OMPL's behaviour), unguided (SST-STL)", "[kino]") {
  World w;
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 70;
  o.max_iterations = 8000;
  o.prune = false;
  const lgsst::stl::Monitor mon(w.formula);
  Sst sst(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
  sst.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
  check_tree(sst, w, o, nullptr, false);
}

/// Runs the SST with the grid indexes and with the k-d trees side by side and requires the same
/// decision at every iteration: two independent index implementations, one tree.
template <class Make>
void require_same_trees(Make&& make, int iterations) {
  auto grid = make(lgsst::spatial::UseGrid{});
  auto kd = make(lgsst::spatial::UseKdTree{});
  for (int it = 0; it < iterations; ++it) {
    grid->iterate();
    kd->iterate();
    const auto a = grid->stats();
    const auto b = kd->stats();
    INFO("iteration " << it);
    REQUIRE(a.created == b.created);
    REQUIRE(a.tree_states == b.tree_states);
    REQUIRE(a.active == b.active);
    REQUIRE(a.witnesses == b.witnesses);
  }
  std::vector<double> ga, kb;
  grid->for_each_node([&](const auto& n) {
    ga.insert(ga.end(),
              {n.time, n.cost, n.state[0], n.state[1], n.state[2], double(n.parent), double(n.active)});
  });
  kd->for_each_node([&](const auto& n) {
    kb.insert(kb.end(),
              {n.time, n.cost, n.state[0], n.state[1], n.state[2], double(n.parent), double(n.active)});
  });
  REQUIRE(ga == kb);
  REQUIRE(grid->stats().created > 500);
}

TEST_CASE("grid and k-d tree indexes make the same SST, decision by decision", "[kino]") {
  World w;
  const lgsst::stl::Monitor mon(w.formula);
  const Guide guide(w);
  for (const bool guided : {true, false}) {
    for (const bool prune : {true, false}) {
      lgsst::kinodynamic::SstOptions o;
      o.horizon = 70;
      o.prune = prune;
      INFO("guided " << guided << " prune " << prune);
      require_same_trees(
          [&](auto indexes) {
            using Tree = lgsst::kinodynamic::LayeredSst<Car, decltype(indexes)>;
            return std::make_unique<Tree>(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals,
                                          guided ? &guide.lead : nullptr, o, 17,
                                          guided ? &guide.schedule : nullptr);
          },
          guided ? 15000 : 6000);
    }
  }
}

/// Best-near by brute force over the active nodes: within delta_BN the lowest cost among the nodes that
/// can still satisfy (ties to the nearer, then the lower id); if only doomed nodes lie within delta_BN,
/// the nearest node that can satisfy; with nothing within delta_BN, the nearest node of either kind;
/// and the nearest doomed node when none can satisfy. Counts which case decided in `cases`.
template <class Tree>
int brute_best_near(const Tree& sst, const typename Tree::SelectionPoint& q, std::array<int, 4>& cases) {
  const double r = sst.stats().selection_radius;
  struct Best {
    int id = -1;
    double cost = 0, d2 = 0;
  };
  Best within, nearest_viable, nearest_any;
  bool doomed_within = false;
  sst.for_each_node([&](const typename Tree::NodeView& n) {
    if (!n.active) return;
    const auto p = sst.selection_metric_point(n.state, n.time);
    double d2 = 0;
    for (std::size_t k = 0; k < p.size(); ++k) d2 += (p[k] - q[k]) * (p[k] - q[k]);
    auto closer = [&](const Best& b) { return b.id < 0 || d2 < b.d2 || (d2 == b.d2 && n.id < b.id); };
    if (closer(nearest_any)) nearest_any = {n.id, n.cost, d2};
    if (n.doomed) {
      doomed_within = doomed_within || std::sqrt(d2) <= r;
      return;
    }
    if (closer(nearest_viable)) nearest_viable = {n.id, n.cost, d2};
    if (d2 <= r * r && (within.id < 0 || n.cost < within.cost || (n.cost == within.cost && closer(within))))
      within = {n.id, n.cost, d2};
  });
  if (within.id >= 0) return ++cases[0], within.id;
  if (doomed_within && nearest_viable.id >= 0) return ++cases[1], nearest_viable.id;
  if (nearest_viable.id >= 0) return ++cases[2], nearest_any.id;
  return ++cases[3], nearest_any.id;
}

TEST_CASE("best-near prefers the nodes that can still satisfy, against brute force, both indexes", "[kino]") {
  // kSpec's first goal is 3 m away and closes at 3 s: most branches are doomed early, so every case
  // of the rule is met. Checked on the trees after a few hundred and a few thousand iterations.
  World w;
  const lgsst::stl::Monitor mon(w.formula);
  const Guide guide(w);
  auto check = [&](auto indexes, bool guided) {
    using Tree = lgsst::kinodynamic::LayeredSst<Car, decltype(indexes)>;
    lgsst::kinodynamic::SstOptions o;
    o.horizon = 70;
    Tree sst(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, guided ? &guide.lead : nullptr, o, 23,
             guided ? &guide.schedule : nullptr);
    std::array<int, 4> cases{};
    lgsst::Rng rng(5);
    for (const int iterations : {300, 3000}) {
      while (sst.stats().iterations < static_cast<std::uint64_t>(iterations)) sst.iterate();
      std::vector<std::pair<Car::State, double>> near;  // active nodes, to sample next to
      sst.for_each_node([&](const typename Tree::NodeView& n) {
        if (n.active) near.emplace_back(n.state, n.time);
      });
      for (int trial = 0; trial < 600; ++trial) {
        // Half anywhere, half next to an active node (where delta_BN holds nodes of one kind or both).
        Car::State x(rng.uniform(0, 12), rng.uniform(0, 8), rng.uniform(-M_PI, M_PI));
        double t = rng.uniform(0, 70);
        if (trial % 2 == 1) {
          const auto& [s, ts] =
              near[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(near.size()) - 1))];
          x = s + Car::State(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
          t = ts + rng.uniform(-1, 1);
        }
        INFO("iterations " << iterations << " trial " << trial);
        REQUIRE(sst.select_parent(x, t) == brute_best_near(sst, sst.selection_metric_point(x, t), cases));
      }
    }
    INFO("guided " << guided);
    CHECK(cases[0] > 0);  // a node that can satisfy within delta_BN
    CHECK(cases[1] > 0);  // only doomed nodes within delta_BN
    CHECK(cases[2] > 0);  // none within delta_BN
  };
  for (const bool guided : {true, false}) {
    check(lgsst::spatial::UseGrid{}, guided);
    check(lgsst::spatial::UseKdTree{}, guided);
  }
}

TEST_CASE("when no trajectory can satisfy, the tree still grows from doomed nodes", "[kino]") {
  // G[0,70](x >= 20) is false at the start: the root and every node after it are doomed, and
  // best-near falls back to SST's choice among them instead of stalling at the root.
  World w;
  w.formula = lgsst::stl::parse(std::string(kSpec) + " & G[0,70](x >= 20)", {"x", "y", "theta"});
  w.goals = lgsst::stl::extract_fragment(w.formula, 0, 1).goals;
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 70;
  o.max_iterations = 4000;
  const lgsst::stl::Monitor mon(w.formula);
  Sst sst(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
  sst.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
  REQUIRE(sst.verdict(0).hopeless());
  REQUIRE(!sst.solved());
  int deep = 0, doomed = 0, alive = 0;
  sst.for_each_node([&](const Sst::NodeView& n) {
    if (!n.alive) return;
    ++alive;
    doomed += n.doomed;
    if (n.parent > 0) ++deep;  // grown from a node other than the root
  });
  REQUIRE(doomed == alive);
  REQUIRE(deep > 100);
  check_tree(sst, w, o, nullptr, true);
}

TEST_CASE("SST* shrinks both radii on Li et al.'s schedule and keeps the tree invariants", "[kino]") {
  World w;
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 70;
  o.sst_star = true;
  o.sst_star_iterations = 1000;
  o.sst_star_factor = 0.9;
  const lgsst::stl::Monitor mon(w.formula);
  // Phase ends for d + l + 1 = 6: K = 1000, then (1 + ln j) 0.9^-6j K more: 1000, 2881, 8875, 22856.
  auto phase_after = [&](std::uint64_t n) {
    o.max_iterations = n;
    Sst s(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
    s.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
    return s.stats();
  };
  CHECK(phase_after(1000).sst_star_phase == 0);
  CHECK(phase_after(1001).sst_star_phase == 1);
  CHECK(phase_after(2881).sst_star_phase == 1);
  CHECK(phase_after(2882).sst_star_phase == 2);
  const auto st = phase_after(9000);
  CHECK(st.sst_star_phase == 3);
  CHECK(st.selection_radius == 0.5 * 0.9 * 0.9 * 0.9);
  CHECK(st.pruning_radius == 0.3 * 0.9 * 0.9 * 0.9);
  o.max_iterations = 9000;
  Sst star(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
  star.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
  check_tree(star, w, o, nullptr, true);
  // Smaller radii keep more witnesses than plain SST on the same seed.
  o.sst_star = false;
  Sst plain(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
  plain.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
  CHECK(star.stats().witnesses > plain.stats().witnesses);
  o.sst_star = true;
  o.sst_star_factor = 1.0;
  REQUIRE_THROWS_WITH(Sst(w.car, w.ws, Car::State(0.5, 1, 0), mon, w.goals, nullptr, o, 1),
                      Catch::Matchers::Contains("sst_star_factor"));
}

TEST_CASE("time limit is respected", "[kino]") {
  World w;
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 70;
  const lgsst::stl::Monitor mon(w.formula);
  Sst sst(w.car, w.ws, Car::State(0.5, 1.0, M_PI / 2), mon, w.goals, nullptr, o, 5);
  const auto t0 = std::chrono::steady_clock::now();
  sst.run(t0 + std::chrono::milliseconds(300));
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(el >= 0.3);
  REQUIRE(el < 0.3 * 1.05 + 0.05);
}

TEST_CASE("bad SST options are rejected with the value named", "[kino]") {
  World w;
  const lgsst::stl::Monitor mon(w.formula);
  lgsst::kinodynamic::SstOptions o;
  o.step = -0.1;
  REQUIRE_THROWS_WITH(Sst(w.car, w.ws, Car::State(0.5, 1, 0), mon, w.goals, nullptr, o, 1),
                      Catch::Matchers::Contains("step must be > 0"));
  o = {};
  o.min_steps = 5;
  o.max_steps = 2;
  REQUIRE_THROWS_WITH(Sst(w.car, w.ws, Car::State(0.5, 1, 0), mon, w.goals, nullptr, o, 1),
                      Catch::Matchers::Contains("min_steps"));
  o = {};
  REQUIRE_THROWS_AS(Sst(w.car, w.ws, Car::State(2.3, 1.5, 0), mon, w.goals, nullptr, o, 1),
                    lgsst::InvalidArgument);
}

TEST_CASE("a lead path that runs back over itself: the tree follows it back (goals on both sides)",
          "[kino]") {
  // Two goals on opposite sides of the start, wide windows: every lead path drives out to one goal
  // and back over its own first sub-path to the other, so layers 0 and 2 lie on top of each other.
  // With Alg. 6's nearest layer alone, a node driving back was labelled 0 or 2 by a hair and
  // rejected wherever it flipped 0 -> 2 (not adjacent): 0 of 5 seeds solved in 5 s (1.7M
  // iterations) before the fix; now the layer is chosen among those the node may join. Measured with
  // this lead: seeds 1-10 all solve within 2M iterations (8.6k to 790k; 7 of 10 under 120k); the
  // test runs three of them with a 200k budget.
  lgsst::world::Workspace ws{Vec2(0, 0), Vec2(20, 20)};
  const Car car{0.4, {0.0, 1.5}, {-0.5, 0.5}};
  const auto f = lgsst::stl::parse("F[0,36](dist((x,y),(17,10)) <= 0.5) & F[0,36](dist((x,y),(3,10)) <= 0.5)",
                                   {"x", "y", "theta"});
  const auto goals = lgsst::stl::extract_fragment(f, 0, 1).goals;
  const lgsst::stl::Monitor mon(f);
  const std::vector<int> order{0, 1};
  lgsst::Rng rng(1);
  const auto lead = lgsst::geometric::LeadPath::plan(ws, Vec2(10, 10), goals, order, {}, rng);
  REQUIRE(lead.order() == order);
  const lgsst::geometric::TimedLead schedule(lead, goals, 0.9 * car.max_speed());
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 36;
  o.max_iterations = 200000;
  o.stop_at_first = true;
  int solved = 0;
  for (const std::uint64_t seed : {1u, 3u, 5u}) {
    Sst sst(car, ws, Car::State(10, 10, 0), mon, goals, &lead, o, seed, &schedule);
    sst.run(std::chrono::steady_clock::now() + std::chrono::hours(1));
    INFO("seed " << seed << " iterations " << sst.stats().iterations);
    solved += sst.solved() ? 1 : 0;
    // Every node's layer is the one expected (brute force over the layers).
    std::vector<int> layer;
    std::size_t checked = 0;
    sst.for_each_node([&](const Sst::NodeView& n) {
      layer.push_back(n.layer);
      if (n.parent < 0 || !n.alive) return;
      REQUIRE(n.layer == expected_layer(lead, car.position(n.state),
                                        layer[static_cast<std::size_t>(n.parent)], n.progress, o));
      ++checked;
    });
    CHECK(checked > 100);
  }
  CHECK(solved == 3);
}
