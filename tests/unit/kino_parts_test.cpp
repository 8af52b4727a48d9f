// The parts of LayeredSst on their own: the node store (deletion of inactive leaves, bytes per node),
// the guidance (propagation culling and its rejection reasons, samples inside the workspace) and the
// witness set (nearest within the radius, per class).

#include <array>
#include <lgsst/dynamics/ackermann.hpp>
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/kinodynamic/guidance.hpp>
#include <lgsst/kinodynamic/node_store.hpp>
#include <lgsst/kinodynamic/witness_set.hpp>
#include <lgsst/spatial/tagged_index.hpp>
#include <lgsst/world/workspace.hpp>
#include <vector>

#include "catch.hpp"

namespace {

using lgsst::Vec2;
using Car = lgsst::dynamics::Ackermann;
using lgsst::kinodynamic::NodeId;
using lgsst::kinodynamic::Rejection;

const Car kCar(0.4, {0.0, 1.5}, {-0.5, 0.5});

lgsst::kinodynamic::NodeData<Car> node(NodeId parent, double x, bool doomed = false) {
  return {Eigen::Vector3d(x, 1, 0), 0, parent, Eigen::Vector2d::Zero(), 1, 0.0, 0, 0, doomed};
}

}  // namespace

TEST_CASE("NodeStore: inactive leaves are deleted up the tree, never the root", "[kino]") {
  lgsst::kinodynamic::NodeStore<Car> store(2);
  const double rec[2] = {1.5, -2.5};
  const NodeId root = store.add(node(lgsst::kinodynamic::kNoNode, 0), rec);
  const NodeId a = store.add(node(root, 1), rec);
  const NodeId b = store.add(node(a, 2), rec);
  const NodeId c = store.add(node(a, 3, true), rec);
  REQUIRE(store.size() == 4);
  REQUIRE(store.doomed(c));
  REQUIRE_FALSE(store.doomed(b));
  REQUIRE(store.record(c)[1] == -2.5);
  REQUIRE(store.parent(b) == a);
  // a is inactive but has children: nothing goes.
  REQUIRE(store.deactivate(a));
  REQUIRE_FALSE(store.deactivate(a));  // already inactive
  REQUIRE(store.delete_inactive_leaves(a) == 0);
  // b inactive: b goes, a still has c.
  store.deactivate(b);
  REQUIRE(store.delete_inactive_leaves(b) == 1);
  REQUIRE_FALSE(store.alive(b));
  REQUIRE(store.alive(a));
  // c inactive: c and then a go, the root stays (even when inactive).
  store.deactivate(c);
  store.deactivate(root);
  REQUIRE(store.delete_inactive_leaves(c) == 2);
  REQUIRE_FALSE(store.alive(a));
  REQUIRE(store.alive(root));
  REQUIRE(store.size() == 4);  // ids are never reused
}

TEST_CASE("NodeStore: bytes_per_node counts every array", "[kino]") {
  const lgsst::kinodynamic::NodeStore<Car> store(7);
  const std::size_t expected = sizeof(Car::State) + sizeof(std::int64_t) + sizeof(NodeId) +
                               sizeof(Car::Control) + sizeof(int) + sizeof(double) + sizeof(int) +
                               sizeof(std::uint32_t) + sizeof(int) + 3 * sizeof(std::uint8_t) +
                               7 * sizeof(double);
  REQUIRE(store.bytes_per_node() == expected);
}

TEST_CASE("Guidance: propagation is cut at the horizon and rejected with its reason", "[kino]") {
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  ws.add(lgsst::world::Box{Vec2(3, 0), Vec2(4, 8)});  // a wall across the room at x in [3, 4]
  lgsst::kinodynamic::SstOptions o;
  o.horizon = 1.0;  // 20 steps of 0.05 s
  const lgsst::geometric::LeadPath lead({{Vec2(0.5, 1), Vec2(2.5, 1)}},
                                        {lgsst::Region::circle(Vec2(2.5, 1), 0.3)});
  const std::vector<lgsst::TimedGoal> goals;
  const lgsst::kinodynamic::Guidance<Car> guide(kCar, ws, Eigen::Vector3d(0.5, 1, 0), goals, &lead, nullptr,
                                                o);
  std::vector<Car::State> out(60);
  const Eigen::Vector3d x0(0.5, 1, 0);
  const Eigen::Vector2d straight(1.0, 0.0);

  // From step index 10, 30 steps are cut to the 10 left before the horizon.
  auto p = guide.propagate(x0, 10, straight, 30, out);
  REQUIRE(p.rejected == Rejection::None);
  REQUIRE(p.steps == 10);
  REQUIRE(out[9][0] == Approx(0.5 + 10 * 0.05).margin(1e-12));
  REQUIRE(guide.propagate(x0, 20, straight, 5, out).rejected == Rejection::Horizon);

  // Straight on at 1.5 m/s for 2 s: the wall at x = 3 comes before x = 3.3, where the edge would be
  // farther than r_prop = 0.8 from the lead path's end (2.5, 1).
  o.horizon = 60;
  const lgsst::kinodynamic::Guidance<Car> far(kCar, ws, Eigen::Vector3d(0.5, 1, 0), goals, &lead, nullptr, o);
  REQUIRE(far.propagate(x0, 0, Eigen::Vector2d(1.5, 0), 40, out).rejected == Rejection::Collision);
  // Upwards (theta = pi/2) from (0.5, 1): farther than 0.8 from the lead path before any obstacle.
  REQUIRE(far.propagate(Eigen::Vector3d(0.5, 1, M_PI / 2), 0, straight, 40, out).rejected ==
          Rejection::Propagation);
  // Without the propagation check the same edge passes.
  o.propagation_check = false;
  const lgsst::kinodynamic::Guidance<Car> unchecked(kCar, ws, Eigen::Vector3d(0.5, 1, 0), goals, &lead,
                                                    nullptr, o);
  REQUIRE(unchecked.propagate(Eigen::Vector3d(0.5, 1, M_PI / 2), 0, straight, 40, out).rejected ==
          Rejection::None);
}

TEST_CASE("Guidance: a car that starts facing away from its lead path has room to turn onto it", "[kino]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const lgsst::kinodynamic::SstOptions o;  // r_prop = 0.8
  REQUIRE(o.propagation_radius == 0.8);
  const lgsst::geometric::LeadPath lead({{Vec2(4, 4), Vec2(10, 4)}},
                                        {lgsst::Region::circle(Vec2(10, 4), 0.3)});
  const std::vector<lgsst::TimedGoal> goals;
  const double R = 0.4 / std::tan(0.5);  // the car's tightest circle; its diameter 1.46 m > r_prop
  const Eigen::Vector3d facing_away(4, 4, M_PI), along(4, 4, 0);
  const lgsst::kinodynamic::Guidance<Car> away(kCar, ws, facing_away, goals, &lead, nullptr, o);
  const lgsst::kinodynamic::Guidance<Car> aligned(kCar, ws, along, goals, &lead, nullptr, o);
  REQUIRE(away.start_room() == Approx(std::sqrt(2.0) * 2 * R));  // sqrt(2) times the U-turn's 2 R
  REQUIRE(aligned.start_room() == 0.0);                          // the paper's test
  // The U-turn on the tightest left circle (pi / (1.5 tan(0.5) / 0.4) = 1.53 s: 31 steps) ends 2 R
  // = 1.46 m off the lead path, beyond r_prop: kept with the room, rejected by the paper's test.
  std::vector<Car::State> out(60);
  const Eigen::Vector2d u_turn(1.5, 0.5);
  const auto kept = away.propagate(facing_away, 0, u_turn, 31, out);
  REQUIRE(kept.rejected == Rejection::None);
  REQUIRE(kept.steps == 31);
  CHECK(std::abs(lgsst::wrap_angle(out[30][2])) < 0.05);  // heading along the lead path
  CHECK((out[30].head<2>() - Vec2(4, 4)).norm() > 1.4);   // and off it by about 2 R
  CHECK(aligned.propagate(facing_away, 0, u_turn, 31, out).rejected == Rejection::Propagation);
  // The room is a disc of r_prop + 2 sqrt(2) R = 2.87 m around the start, not a licence to drive
  // away: straight on, 1.5 m away is kept, 3 m away is not.
  CHECK(away.propagate(facing_away, 0, Eigen::Vector2d(1.5, 0.0), 20, out).rejected == Rejection::None);
  CHECK(away.propagate(facing_away, 0, Eigen::Vector2d(1.5, 0.0), 40, out).rejected ==
        Rejection::Propagation);
  // Half of the samples (the lead path's only layer) fall in the room, most of them off the band
  // of s_r = 0.5 m where Alg. 5 alone draws; the aligned start draws none there.
  lgsst::Rng rng(3);
  int in_room = 0, aligned_off = 0, outside = 0;
  const auto off_lead = [&](const Vec2& p) { return lead.distance(p) > o.sampler_radius + 0.3 + 1e-9; };
  for (int i = 0; i < 20000; ++i) {
    const Vec2 p = away.sample(rng).state.head<2>();
    if (off_lead(p)) ++((p - Vec2(4, 4)).norm() <= away.rooms()[0].radius + 1e-9 ? in_room : outside);
    if (off_lead(aligned.sample(rng).state.head<2>())) ++aligned_off;
  }
  CHECK(outside == 0);
  CHECK(aligned_off == 0);
  CHECK(in_room > 20000 / 2 * 0.5);
}

TEST_CASE("Guidance: a car that must double back at a goal has room to turn there", "[kino]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(16, 10));
  const lgsst::kinodynamic::SstOptions o;        // r_prop = 0.8
  const Car wide(0.8, {0.0, 1.5}, {-0.5, 0.5});  // tightest circle R = 0.8 / tan(0.5) = 1.46 m > r_prop
  const double R = 0.8 / std::tan(0.5);
  const std::vector<lgsst::TimedGoal> goals;
  const auto disc = [](Vec2 c) { return lgsst::Region::circle(c, 0.3); };
  // Start (2, 5) heading east, to goal A (12, 5), then back west to goal B (4, 5): a U-turn at A.
  const lgsst::geometric::LeadPath back({{Vec2(2, 5), Vec2(12, 5)}, {Vec2(12, 5), Vec2(4, 5)}},
                                        {disc(Vec2(12, 5)), disc(Vec2(4, 5))});
  // The same goals for a car that turns tightly (R = 0.73 m < r_prop): it swings out within the band.
  const lgsst::kinodynamic::Guidance<Car> tight(kCar, ws, Eigen::Vector3d(2, 5, 0), goals, &back, nullptr, o);
  CHECK(tight.rooms().empty());
  const lgsst::kinodynamic::Guidance<Car> guide(wide, ws, Eigen::Vector3d(2, 5, 0), goals, &back, nullptr, o);
  REQUIRE(guide.start_room() == 0.0);  // the start heads along its lead path
  REQUIRE(guide.rooms().size() == 1);
  CHECK(guide.rooms()[0].centre.isApprox(Vec2(12, 5)));
  CHECK(guide.rooms()[0].radius == Approx(0.8 + std::sqrt(2.0) * 2 * R));  // the U-turn's chord is 2 R
  // The U-turn on the tightest left circle from A (pi R / 1.5 m/s = 3.06 s: 61 steps) reaches 2 R =
  // 2.92 m off the lead path: kept with the room, rejected by the paper's test.
  const lgsst::geometric::LeadPath one_way({{Vec2(2, 5), Vec2(12, 5)}}, {disc(Vec2(12, 5))});
  const lgsst::kinodynamic::Guidance<Car> no_turn(wide, ws, Eigen::Vector3d(2, 5, 0), goals, &one_way,
                                                  nullptr, o);
  CHECK(no_turn.rooms().empty());  // no goal to turn at
  std::vector<Car::State> out(80);
  const Eigen::Vector3d at_a(12, 5, 0);
  const Eigen::Vector2d u_turn(1.5, 0.5);
  const auto kept = guide.propagate(at_a, 0, u_turn, 61, out);
  REQUIRE(kept.rejected == Rejection::None);
  CHECK(std::abs(lgsst::wrap_angle(out[60][2] - M_PI)) < 0.05);  // heading back west
  CHECK(out[60][1] - 5 > 2.8);                                   // 2 R to the north of the lead path
  CHECK(no_turn.propagate(at_a, 0, u_turn, 61, out).rejected == Rejection::Propagation);
  // The samples reach the room: Alg. 5 draws within s_r = 0.5 m of the lead path, and half of the
  // samples of A's layer (a third of all) fall in the room instead; the tight car draws none there.
  lgsst::Rng rng(11);
  int in_room = 0, in_tight = 0, outside = 0;
  const auto off_lead = [&](const Vec2& p) { return back.distance(p) > o.sampler_radius + 0.3 + 1e-9; };
  for (int i = 0; i < 30000; ++i) {
    const Vec2 p = guide.sample(rng).state.head<2>();
    if (off_lead(p)) ++((p - Vec2(12, 5)).norm() <= guide.rooms()[0].radius + 1e-9 ? in_room : outside);
    if (off_lead(tight.sample(rng).state.head<2>())) ++in_tight;
  }
  CHECK(outside == 0);
  CHECK(in_tight == 0);
  CHECK(in_room > 30000 / 6 * 0.6);  // a third of them in a disc of r = 4.93 m, most of it off the band
  // A quarter turn at a goal fits the band (it cuts the corner by R (1 - cos 45 deg) = 0.43 m): no room.
  const lgsst::geometric::LeadPath corner({{Vec2(2, 5), Vec2(12, 5)}, {Vec2(12, 5), Vec2(12, 1)}},
                                          {disc(Vec2(12, 5)), disc(Vec2(12, 1))});
  const lgsst::kinodynamic::Guidance<Car> quarter(wide, ws, Eigen::Vector3d(2, 5, 0), goals, &corner, nullptr,
                                                  o);
  CHECK(quarter.rooms().empty());
  // Directly: arriving at (12, 5) from the west and leaving back west is the U-turn above.
  CHECK(lgsst::kinodynamic::Guidance<Car>::goal_turn_room(wide, Vec2(11, 5), Vec2(12, 5), Vec2(11, 5), 0.8) ==
        Approx(std::sqrt(2.0) * 2 * R));
  // Leaving at 120 degrees cuts the corner by (c / 2) tan(30 deg) = R (1 - cos 60 deg) = 0.73 m: it fits.
  CHECK(lgsst::kinodynamic::Guidance<Car>::goal_turn_room(wide, Vec2(11, 5), Vec2(12, 5),
                                                          Vec2(12 - 0.5, 5 + std::sqrt(0.75)), 0.8) == 0.0);
}

TEST_CASE("Guidance: a car that backs slowly gets a room to turn round, unless its allowed speeds say back",
          "[kino]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(16, 10));
  const std::vector<lgsst::TimedGoal> goals;
  const lgsst::geometric::LeadPath lead({{Vec2(8, 5), Vec2(2, 5)}}, {lgsst::Region::circle(Vec2(2, 5), 0.3)});
  const Eigen::Vector3d facing_away(8, 5, 0);  // heading east, the lead path goes west
  const double R = 0.8 / std::tan(0.5);        // 1.46 m > r_prop
  lgsst::kinodynamic::SstOptions o;
  // Backing at a quarter of the forward speed: it turns round (a U-turn, chord 2 R), as the unguided
  // tree does, instead of backing the whole way.
  const Car slow_back(0.8, {-0.5, 2.0}, {-0.5, 0.5});
  const lgsst::kinodynamic::Guidance<Car> turn(slow_back, ws, facing_away, goals, &lead, nullptr, o);
  CHECK(turn.start_room() == Approx(std::sqrt(2.0) * 2 * R));
  REQUIRE(turn.rooms().size() == 1);
  CHECK(turn.rooms()[0].centre.isApprox(Vec2(8, 5)));
  // A cap of 0.9 m/s on forwards (the specification's G(v <= 0.9)): backing at 0.5 m/s is more than
  // half of that, needs no turn, and so no room.
  o.allowed_speed = {-lgsst::kInf, 0.9};
  const lgsst::kinodynamic::Guidance<Car> back(slow_back, ws, facing_away, goals, &lead, nullptr, o);
  CHECK(back.start_room() == 0.0);
  CHECK(back.rooms().empty());
  // A car that backs at half its forward speed backs, whatever is allowed forwards.
  o.allowed_speed = {-lgsst::kInf, lgsst::kInf};
  const Car half_back(0.8, {-1.0, 2.0}, {-0.5, 0.5});
  CHECK(lgsst::kinodynamic::Guidance<Car>(half_back, ws, facing_away, goals, &lead, nullptr, o)
            .rooms()
            .empty());
  // Bad allowed speeds are refused, naming the option.
  o.allowed_speed = {1.0, 0.5};
  CHECK_THROWS_WITH(lgsst::kinodynamic::validate(o, true),
                    Catch::Contains("allowed_speed must be an interval [lo, hi], got [1, 0.5]"));
  o.allowed_speed = {std::nan(""), 1.0};
  CHECK_THROWS_AS(lgsst::kinodynamic::validate(o, true), lgsst::InvalidArgument);
}

TEST_CASE("Guidance: uniform samples lie in the workspace, goal-biased ones in a goal", "[kino]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  lgsst::kinodynamic::SstOptions o;
  o.goal_bias = 1.0;
  std::vector<lgsst::TimedGoal> goals(1);
  goals[0].region = lgsst::Region::circle(Vec2(5, 4), 0.3);
  const lgsst::kinodynamic::Guidance<Car> biased(kCar, ws, Eigen::Vector3d(5, 4, 0), goals, nullptr, nullptr,
                                                 o);
  o.goal_bias = 0.0;
  const lgsst::kinodynamic::Guidance<Car> uniform(kCar, ws, Eigen::Vector3d(5, 4, 0), goals, nullptr, nullptr,
                                                  o);
  lgsst::Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    const auto s = biased.sample(rng);
    REQUIRE((s.state.head<2>() - Vec2(5, 4)).norm() <= 0.3 + 1e-12);
    REQUIRE(s.layer == -1);
    REQUIRE(s.time == 0.0);
    const auto u = uniform.sample(rng);
    REQUIRE(ws.in_bounds(u.state.head<2>()));
    REQUIRE(std::abs(u.state[2]) <= M_PI);
  }
}

TEST_CASE("WitnessSet: nearest witness of the class within the radius", "[kino]") {
  lgsst::kinodynamic::WitnessSet<lgsst::spatial::GridIndex<3>, 3> w(0.5, std::array<int, 3>{0, 1, 2});
  const auto tag0 = lgsst::kinodynamic::witness_tag(0, 0), tag1 = lgsst::kinodynamic::witness_tag(1, 0);
  w.add({0, 0, 0}, tag0, NodeId{7});
  w.add({0.25, 0, 0}, tag0, NodeId{8});
  w.add({0.05, 0, 0}, tag1, NodeId{9});
  REQUIRE(w.nearest({0.15, 0, 0}, tag0, 0.3) == 1);
  REQUIRE(w.nearest({0.1, 0, 0}, tag0, 0.3) == 0);
  REQUIRE(w.nearest({0.0, 0, 0}, tag1, 0.3) == 2);
  REQUIRE(w.nearest({1.0, 0, 0}, tag0, 0.3) == -1);
  REQUIRE(w.nearest({0.5, 0, 0}, tag0, 0.25) == 1);  // exactly at the radius counts
  REQUIRE(w.representative(1) == NodeId{8});
  w.represent(1, NodeId{11});
  REQUIRE(w.representative(1) == NodeId{11});
  REQUIRE(lgsst::kinodynamic::witness_tag(3, 5) == ((std::uint64_t{5} << 32) | 3));
}

TEST_CASE("WitnessSet: the grid and the k-d tree give every answer alike", "[kino]") {
  // Five coordinates as LayeredSst's witnesses (x, y, the heading's chords, time), gridded along x, y
  // and time. Once its cells are dense the grid answers with its lowest-key query (every witness key
  // 0), reading cells outward along the first chord and skipping the cells farther than the best;
  // before, and the k-d tree always, visit the whole ball: the same witness (ties to the lower index)
  // or none. The first set stays thin, the other two grow dense early.
  using Grid = lgsst::kinodynamic::WitnessSet<lgsst::spatial::GridIndex<5>, 5>;
  using Tree = lgsst::kinodynamic::WitnessSet<lgsst::spatial::TaggedKdTree<5>, 5>;
  static_assert(Grid::kKeyable && !Tree::kKeyable);
  for (const auto& [radius, extent] : {std::pair{0.05, 3.0}, {0.1, 1.0}, {0.3, 3.0}}) {
    Grid g(2 * radius, std::array<int, 3>{0, 1, 4});
    Grid g4(4 * radius, std::array<int, 3>{0, 1, 4});  // the planner's witness cells
    Tree t(2 * radius, std::array<int, 3>{0, 1, 4});
    lgsst::Rng rng(4400 + static_cast<std::uint64_t>(radius * 100));
    auto point = [&] {
      const double th = rng.uniform(-M_PI, M_PI);
      std::array<double, 5> p{rng.uniform(0, extent), rng.uniform(0, extent), 0.3 * std::cos(th),
                              0.3 * std::sin(th), rng.uniform(0, 1)};
      if (rng.bernoulli(0.1)) p[2] = 0.3 * std::round(p[2] / 0.3);  // equal chords: at 0 and +-0.3
      if (rng.bernoulli(0.05)) p = {std::round(p[0]), std::round(p[1]), p[2], p[3], 0.5};  // on cell edges
      return p;
    };
    const int n = 24000;
    int hits = 0, ties = 0;
    for (int i = 0; i < n; ++i) {
      const auto p = point();
      const auto tag = lgsst::kinodynamic::witness_tag(static_cast<int>(rng.uniform_int(0, 1)), 0);
      REQUIRE(g.add(p, tag, NodeId{i}) == t.add(p, tag, NodeId{i}));
      REQUIRE(g4.add(p, tag, NodeId{i}) == g.size() - 1);
      if (rng.bernoulli(0.02)) {  // an exact duplicate: the lower index must win
        REQUIRE(g.add(p, tag, NodeId{i}) == t.add(p, tag, NodeId{i}));
        REQUIRE(g4.add(p, tag, NodeId{i}) == g.size() - 1);
        ++ties;
      }
      if (i % 8 != 0 && i < n - 2000) continue;  // every query near the end, an eighth before
      auto q = rng.bernoulli(0.3) ? p : point();
      if (rng.bernoulli(0.2))
        q[2] += rng.bernoulli(0.5) ? radius : -radius;  // at the ball's edge along the chord
      const auto qtag = lgsst::kinodynamic::witness_tag(static_cast<int>(rng.uniform_int(0, 2)), 0);
      const int a = g.nearest(q, qtag, radius);
      REQUIRE(a == t.nearest(q, qtag, radius));
      REQUIRE(a == g4.nearest(q, qtag, radius));
      hits += a >= 0 ? 1 : 0;
    }
    CHECK(hits > 300);  // the balls are not all empty
    CHECK(ties > 300);
    const bool dense = g.index().size() > Grid::kDenseCell * g.index().occupied_cells();
    REQUIRE(dense == (radius > 0.07));
  }
}
