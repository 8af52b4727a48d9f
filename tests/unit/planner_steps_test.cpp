// The named steps of Algorithm 1 (planner/task_world.hpp, planner/order_search.hpp), each on its own.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <lgsst/dynamics/dynamics.hpp>
#include <lgsst/planner.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "catch.hpp"

namespace {

using lgsst::Vec2;

const lgsst::dynamics::Ackermann kCar(0.4, {0.0, 1.5}, {-0.5, 0.5});

lgsst::stl::Formula parse(const std::string& text) {
  return lgsst::stl::parse(text, {"x", "y", "theta"});
}

auto far_deadline() {
  return std::chrono::steady_clock::now() + std::chrono::hours(1);
}

}  // namespace

TEST_CASE("checked_start normalises the start and names bad ones", "[planner]") {
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  ws.add(lgsst::world::Box{{2, 2}, {3, 3}});
  const auto x = lgsst::detail::checked_start(kCar, ws, Eigen::Vector3d(1, 1, 7.0));
  REQUIRE(x[2] == Approx(7.0 - 2 * M_PI));
  REQUIRE_THROWS_WITH(lgsst::detail::checked_start(kCar, ws, Eigen::Vector3d(13, 1, 0)),
                      Catch::Contains("start (13, 1) is out of bounds"));
  REQUIRE_THROWS_WITH(lgsst::detail::checked_start(kCar, ws, Eigen::Vector3d(2.5, 2.5, 0)),
                      Catch::Contains("start (2.5, 2.5) is in collision"));
}

TEST_CASE("compile_task labels each goal with the template it comes from", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const auto spec = parse(
      "F[0,20](dist((x,y),(5,4)) <= 0.3) & F[5,25](G[0,3](dist((x,y),(9,2)) <= 0.5)) & "
      "(!(x >= 7 & x <= 8 & y >= 3 & y <= 5)) U[0,40] (dist((x,y),(2,6)) <= 0.5) & "
      "G[0,30](F[0,20](dist((x,y),(10,6)) <= 0.5))");
  const auto task = lgsst::compile_task(kCar, ws, spec, Vec2(0.5, 4));
  REQUIRE(task.goal_labels.size() == task.goals.size());
  // The paper's reach goal first, then the templates' goals in the order of the conjuncts.
  const auto visits = lgsst::task::recurrence_windows(0, 30, 20);
  REQUIRE(visits.size() == 3);  // windows of 10 s (two visits would leave 5 s: one more is added)
  REQUIRE(task.goals.size() == 3 + visits.size());  // reach, stay, key, and the visits
  CHECK(task.goal_labels[0] == "G0 [0,20]");
  CHECK(task.goal_labels[1] == "G1 [5,25] stay 3 s");  // the stay starts within [5, 25]
  CHECK(task.goal_labels[2] == "G2 [0,40] key");
  for (std::size_t k = 0; k < visits.size(); ++k) {
    CHECK(task.goals[3 + k].a == visits[k].first);
    CHECK(task.goal_labels[3 + k] == "G" + std::to_string(3 + k) + " [" +
                                         lgsst::format_significant(visits[k].first, 4) + "," +
                                         lgsst::format_significant(visits[k].second, 4) + "] visit");
  }
}

TEST_CASE("compile_task labels a stay to the end and the nested templates' goals", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const auto spec = parse(
      "F[0,5] F[1,15](dist((x,y),(5,4)) <= 0.3) & F[20,30](G(dist((x,y),(9,2)) <= 0.5)) & "
      "G[0,10](F[2,inf](dist((x,y),(2,6)) <= 0.5))");
  const auto task = lgsst::compile_task(kCar, ws, spec, Vec2(0.5, 4));
  REQUIRE(task.goals.size() == 3);
  CHECK(task.goal_labels[0] == "G0 [1,20]");
  CHECK(task.goal_labels[1] == "G1 [20,30] stay to the end");
  CHECK(task.goal_labels[2] == "G2 [12,inf) visit");  // an unbounded window is written [a,inf)
  CHECK(task.dwell == std::vector<double>{0.0, 0.0, 0.0});
  CHECK(task.unguided.empty());
}

TEST_CASE("compile_task makes the same task of any spelling of the discs and boxes", "[planner]") {
  // A user writes the distance as a square root, a squared distance or with the points swapped, and a
  // box with abs() and min(): the same goals, templates and keep-outs as with dist() and bounds.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const auto plain = lgsst::compile_task(
      kCar, ws,
      parse("F[0,20](dist((x,y),(5,4)) <= 0.3) & F[5,25](G[0,3](dist((x,y),(9,2)) <= 0.5)) & "
            "(!(x >= 7 & x <= 8 & y >= 3 & y <= 5)) U[0,40] (dist((x,y),(2,6)) <= 0.5) & "
            "G[0,30](F[0,20](dist((x,y),(10,6)) <= 0.5)) & G(!(dist((x,y),(3,2)) <= 0.5))"),
      Vec2(0.5, 4));
  const auto spelled = lgsst::compile_task(
      kCar, ws,
      parse("F[0,20](sqrt((x - 5)*(x - 5) + (y - 4)*(y - 4)) <= 0.3) & "
            "F[5,25](G[0,3]((9 - x)*(9 - x) + (2 - y)*(2 - y) <= 0.25)) & "
            "(!(abs(x - 7.5) <= 0.5 & min(y - 3, 5 - y) >= 0)) U[0,40] (dist((2,6),(x,y)) <= 0.5) & "
            "G[0,30](F[0,20](dist((y,x),(6,10)) < 0.5)) & G((x - 3)*(x - 3) + (y - 2)*(y - 2) > 0.25)"),
      Vec2(0.5, 4));
  CHECK(plain.unguided.empty());
  CHECK(spelled.unguided.empty());
  REQUIRE(spelled.goal_labels == plain.goal_labels);
  REQUIRE(spelled.goals.size() == plain.goals.size());
  for (std::size_t i = 0; i < plain.goals.size(); ++i) {
    INFO("goal " << i);
    CHECK(spelled.goals[i].region.kind == plain.goals[i].region.kind);
    CHECK(spelled.goals[i].region.center.isApprox(plain.goals[i].region.center, 1e-12));
    CHECK(spelled.goals[i].region.radius == Approx(plain.goals[i].region.radius));
    CHECK(spelled.goals[i].a == plain.goals[i].a);
    CHECK(spelled.goals[i].b == plain.goals[i].b);
  }
  REQUIRE(spelled.keep_out.size() == plain.keep_out.size());
  REQUIRE(spelled.doors.size() == plain.doors.size());
  for (std::size_t d = 0; d < plain.doors.size(); ++d) {
    CHECK(spelled.doors[d].region.min.isApprox(plain.doors[d].region.min));
    CHECK(spelled.doors[d].region.max.isApprox(plain.doors[d].region.max));
  }
}

TEST_CASE("compile_task: goals, keep-out regions, and a lead world without the ones that block the task",
          "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  // Three keep-out boxes: one free (added to the lead world), one around the goal, one around the start.
  const auto spec = parse(
      "F[0,20](dist((x,y),(5,4)) <= 0.3) & G(!(x >= 7 & x <= 8 & y >= 3 & y <= 5)) & "
      "G(!(x >= 4.5 & x <= 5.5 & y >= 3.5 & y <= 4.5)) & G(!(x >= 0 & x <= 1 & y >= 3 & y <= 5))");
  const auto task = lgsst::compile_task(kCar, ws, spec, Vec2(0.5, 4));
  REQUIRE(task.goals.size() == 1);
  REQUIRE(task.goals[0].region.center.isApprox(Vec2(5, 4)));
  REQUIRE(task.keep_out.size() == 3);
  REQUIRE_FALSE(task.lead_world.valid(Vec2(7.5, 4)));  // the free box blocks the lead path
  REQUIRE(task.lead_world.valid(Vec2(5.2, 4)));        // the goal's box does not
  REQUIRE(task.lead_world.valid(Vec2(0.7, 4)));        // nor the start's
  REQUIRE(ws.valid(Vec2(7.5, 4)));                     // the tree's workspace is unchanged
  REQUIRE_THROWS_WITH(lgsst::compile_task(kCar, ws, parse("F(dist((x,y),(20,4)) <= 0.3)"), Vec2(0.5, 4)),
                      Catch::Contains("lies outside the workspace"));
  // An either-or goal needs one alternative inside: the others are dropped; none inside is bad input.
  const auto one = lgsst::compile_task(
      kCar, ws, parse("F[0,20](dist((x,y),(50,50)) <= 0.5 | dist((x,y),(5,4)) <= 0.5)"), Vec2(0.5, 4));
  REQUIRE(one.goals.size() == 1);
  CHECK(one.goals[0].region.center == Vec2(5, 4));
  CHECK(one.choices.empty());
  CHECK(one.alternatives() == 1);
  CHECK(one.goal_labels[0] == "G0 [0,20]");  // a plain goal now, no " either"
  REQUIRE_THROWS_WITH(
      lgsst::compile_task(kCar, ws, parse("F[0,20](dist((x,y),(50,50)) <= 0.5 | dist((x,y),(-9,4)) <= 0.5)"),
                          Vec2(0.5, 4)),
      Catch::Contains("lies outside the workspace"));
}

TEST_CASE("compile_task: a region within the robot's radius of the start or a goal does not block it",
          "[planner]") {
  // The lead world sees a region as an obstacle of a robot disc: the start 0.1 m outside a keep-out,
  // with a 0.25 m robot, is in collision there, as much as a start inside it. Before, only a region
  // holding the start (or a goal's centre) was left out or used bare, and such a start failed every
  // lead path (sweep-10257, -10382, -10702, -10764, -10936, -10990 and -9434: 7 of 1,000 generated
  // problems, planned by the unguided job alone).
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8), 0.25);
  const Vec2 start(2.9, 4);
  const std::string goal = "F[0,20](dist((x,y),(9,4)) <= 0.4)";
  // A keep-out 0.1 m east of the start: its grown box holds the start, its bare box touches the robot.
  const auto touched =
      lgsst::compile_task(kCar, ws, parse(goal + " & G(!(x >= 3 & x <= 4 & y >= 3 & y <= 5))"), start);
  CHECK(touched.lead_world.valid(start));
  CHECK(touched.lead_world.valid(Vec2(3.5, 4)));  // left to the cost, as one that holds the start
  // 0.4 m east: the grown box touches the robot, the bare one does not: the bare one is avoided.
  const auto bare =
      lgsst::compile_task(kCar, ws, parse(goal + " & G(!(x >= 3.3 & x <= 4 & y >= 3 & y <= 5))"), start);
  CHECK(bare.lead_world.valid(start));
  CHECK_FALSE(bare.lead_world.valid(Vec2(3.5, 4)));
  CHECK(bare.lead_world.valid(Vec2(3.0, 6)));  // the grown margin is not there
  // 0.8 m east: neither touches: the grown box is avoided.
  const auto grown =
      lgsst::compile_task(kCar, ws, parse(goal + " & G(!(x >= 3.7 & x <= 4 & y >= 3 & y <= 5))"), start);
  CHECK(grown.lead_world.valid(start));
  CHECK_FALSE(grown.lead_world.valid(Vec2(3.5, 4)));  // 0.2 m from the bare box: inside the grown one
  // A goal's centre 0.1 m from a keep-out disc: the same rule.
  const auto at_goal =
      lgsst::compile_task(kCar, ws, parse(goal + " & G(!(dist((x,y),(9,4.9)) <= 0.8))"), start);
  CHECK(at_goal.lead_world.valid(Vec2(9, 4)));
  // A stay-within whose edge is 0.35 m from the start (sweep-10257's G(x >= 0.1 & ...)): its grown
  // outside touches the robot, the bare one is avoided; 0.2 m: the bare one touches, left to the cost.
  const auto edge = lgsst::compile_task(kCar, ws, parse(goal + " & G(x >= 2.55)"), start);
  CHECK(edge.lead_world.valid(start));
  CHECK_FALSE(edge.lead_world.valid(Vec2(2.4, 4)));
  const auto at_edge = lgsst::compile_task(kCar, ws, parse(goal + " & G(x >= 2.7)"), start);
  CHECK(at_edge.lead_world.valid(start));
  CHECK(at_edge.lead_world.valid(Vec2(2.4, 4)));
  lgsst::Rng rng(3);
  const std::vector<int> order{0};
  for (const auto* t : {&touched, &bare, &grown, &at_goal, &edge, &at_edge})
    CHECK(lgsst::plan_lead_path(*t, t->goals, start, order, lgsst::geometric::RrtStarOptions{}, rng)
              .num_layers() == 1);
}

TEST_CASE("compile_task: doors of precedences, time-varying keep-outs, dwell times", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 10));
  // A door written as !(box) and one as the box's outside; a keep-out during [0,15]; a stay of 3 s.
  const auto spec = parse(
      "(!(x >= 3.8 & x <= 4.2 & y >= 4 & y <= 6)) U[0,40] (dist((x,y),(2,8.5)) <= 0.5) & "
      "(x <= 7.8 | x >= 8.2 | y <= 4 | y >= 6) U[0,60] (dist((x,y),(6,1.5)) <= 0.5) & "
      "G[0,15](!(dist((x,y),(10,2)) <= 0.5)) & F[0,90](G[0,3](dist((x,y),(10.5,5)) <= 0.5))");
  const auto task = lgsst::compile_task(kCar, ws, spec, Vec2(1, 1));
  REQUIRE(task.goals.size() == 3);
  CHECK(task.unguided.empty());
  REQUIRE(task.doors.size() == 2);
  CHECK(task.goals[task.doors[0].key].region.center == Vec2(2, 8.5));
  CHECK(task.goals[task.doors[1].key].region.center == Vec2(6, 1.5));
  // Grown by the keep-out margin; not obstacles of the lead world (they open).
  CHECK(task.doors[0].region.min.x() == Approx(3.8 - lgsst::kKeepOutMargin));
  CHECK(task.doors[1].region.contains(Vec2(8, 5)));
  CHECK(task.lead_world.valid(Vec2(4, 5)));
  REQUIRE(task.timed_keep_out.size() == 1);
  CHECK(task.timed_keep_out[0].b == 15.0);
  CHECK(task.timed_keep_out[0].region.radius == Approx(0.5 + lgsst::kKeepOutMargin));
  CHECK(task.lead_world.valid(Vec2(10, 2)));
  REQUIRE(task.dwell.size() == 3);
  for (std::size_t i = 0; i < 3; ++i)
    CHECK(task.dwell[i] == (task.goals[i].region.center == Vec2(10.5, 5) ? 3.0 : 0.0));
}

TEST_CASE("plan_lead_path: a door is shut for the sub-paths before its key, open after", "[planner]") {
  // Two walls with a gap each (x = 4 and x = 8, gaps y in [4, 6]); the doors fill the gaps until their
  // keys are visited: key 1 at (2, 8.5) left of the first wall, key 2 at (6, 1.5) between the walls.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 10));
  for (double x : {3.8, 7.8}) {
    ws.add(lgsst::world::Box{Vec2(x, 0), Vec2(x + 0.4, 4)});
    ws.add(lgsst::world::Box{Vec2(x, 6), Vec2(x + 0.4, 10)});
  }
  const auto spec = parse(
      "(!(x >= 3.8 & x <= 4.2 & y >= 4 & y <= 6)) U[0,40] (dist((x,y),(2,8.5)) <= 0.5) & "
      "(!(x >= 7.8 & x <= 8.2 & y >= 4 & y <= 6)) U[0,60] (dist((x,y),(6,1.5)) <= 0.5) & "
      "F[0,90](dist((x,y),(10.5,5)) <= 0.5)");
  const Vec2 p0(1, 1);
  const auto task = lgsst::compile_task(kCar, ws, spec, p0);
  REQUIRE(task.goals.size() == 3);
  REQUIRE(task.doors.size() == 2);
  const int exit = 0, key1 = static_cast<int>(task.doors[0].key), key2 = static_cast<int>(task.doors[1].key);
  lgsst::geometric::RrtStarOptions ropt;
  ropt.iterations = 3000;
  const auto shut = lgsst::shut_doors(task, std::vector<int>{key1, key2, exit});
  CHECK(shut == std::vector<std::vector<bool>>{{true, true}, {false, true}, {false, false}});
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    lgsst::Rng rng(seed);
    // The right order: every sub-path keeps out of the doors still shut.
    const std::vector<int> good{key1, key2, exit};
    const auto lead = lgsst::plan_lead_path(task, task.goals, p0, good, ropt, rng);
    for (std::size_t i = 0; i < good.size(); ++i)
      for (const Vec2& q : lead.subpaths()[i])
        for (std::size_t d = 0; d < task.doors.size(); ++d)
          if (shut[i][d]) CHECK_FALSE(task.doors[d].region.contains(q));
    // The first sub-path stays left of the first wall, the second between the walls' far sides.
    for (const Vec2& q : lead.subpaths()[0]) CHECK(q.x() < 3.8);
    for (const Vec2& q : lead.subpaths()[1]) CHECK(q.x() < 7.8);
    // Orders that need a door before its key: no lead path (the door closes the only way).
    for (const std::vector<int>& bad :
         {std::vector<int>{key2, key1, exit}, std::vector<int>{exit, key1, key2},
          std::vector<int>{key1, exit, key2}}) {
      lgsst::Rng r2(seed);
      CHECK_THROWS_AS(lgsst::plan_lead_path(task, task.goals, p0, bad, ropt, r2), lgsst::Error);
    }
    // Without the doors (the paper's lead path) the same bad order has a lead path through the gap.
    lgsst::TaskWorld open = task;
    open.doors.clear();
    lgsst::Rng r3(seed);
    CHECK_NOTHROW(lgsst::plan_lead_path(open, open.goals, p0, std::vector<int>{key2, key1, exit}, ropt, r3));
  }
}

TEST_CASE("candidate_orders: every alternative of the either-or goals times its orders, ranked together",
          "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  // Three groups of two (8 alternatives), the third group's window opening at 20 s; the second
  // group's second region too far for its window at top speed (1.5 m/s: 11.5 m in 6 s is not possible).
  const auto spec = parse(
      "F[0,25]((dist((x,y),(2,8)) <= 0.5) | (dist((x,y),(8,2)) <= 0.5)) & "
      "F[0,6]((dist((x,y),(5,5)) <= 0.5) | (dist((x,y),(9.5,9.5)) <= 0.5)) & "
      "F[20,70]((x >= 0.5 & x <= 1.5 & y >= 8.5 & y <= 9.5) | (x >= 8.5 & x <= 9.5 & y >= 0.5 & y <= 1.5))");
  const Vec2 p0(1, 1);
  const auto task = lgsst::compile_task(kCar, ws, spec, p0);
  REQUIRE(task.goals.size() == 3);
  REQUIRE(task.choices.size() == 3);
  REQUIRE(task.alternatives() == 8);
  CHECK(task.unguided.empty());
  // goals_of: every combination exactly once (mixed radix).
  std::set<std::vector<double>> seen;
  for (std::size_t alt = 0; alt < 8; ++alt) {
    const auto g = task.goals_of(alt);
    std::vector<double> key;
    for (const auto& x : g) key.insert(key.end(), {x.region.center.x(), x.region.center.y()});
    seen.insert(key);
    for (const auto& c : task.choices) {
      bool one_of = false;
      for (const auto& a : c.alternatives) one_of = one_of || a.region.center == g[c.goal].region.center;
      CHECK(one_of);
    }
  }
  CHECK(seen.size() == 8);
  const auto c = lgsst::candidate_orders(task, p0, 1.5, far_deadline());
  // Brute force: each alternative's own candidate orders, merged and ranked by length bound.
  std::vector<std::tuple<double, int, std::vector<int>>> want;
  for (std::size_t alt = 0; alt < 8; ++alt) {
    const auto g = task.goals_of(alt);
    for (const auto& o : lgsst::task::candidate_plans(g, p0, 1.5).orders)
      want.emplace_back(o.lower_bound, static_cast<int>(alt), o.order);
  }
  std::sort(want.begin(), want.end());
  REQUIRE(c.orders.size() == want.size());
  REQUIRE(!want.empty());
  for (std::size_t k = 0; k < want.size(); ++k) {
    CHECK(c.orders[k].lower_bound == std::get<0>(want[k]));
    CHECK(c.orders[k].alternative == std::get<1>(want[k]));
    CHECK(c.orders[k].order == std::get<2>(want[k]));
  }
  // The far region of the second group (alternative bit 1) meets no deadline: none of its orders is kept.
  for (const auto& o : c.orders)
    CHECK(task.goals_of(static_cast<std::size_t>(o.alternative))[1].region.center == Vec2(5, 5));
  CHECK(c.notes.find("8 alternatives") != std::string::npos);
}

TEST_CASE("compile_task: a task-level disjunction becomes one branch per conjunction", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(1, 1);
  // phi1 | phi2 of conjunctions, the second with a keep-out of its own.
  const auto spec = parse(
      "(F[0,20](dist((x,y),(8,8)) <= 0.5) & F[20,40](dist((x,y),(1,8)) <= 0.5)) | "
      "(F[0,15](x >= 8 & x <= 9 & y >= 1 & y <= 2) & G(!(x >= 4 & x <= 6 & y >= 0 & y <= 4)))");
  const auto task = lgsst::compile_task(kCar, ws, spec, p0);
  REQUIRE(task.branches.size() == 2);
  REQUIRE(task.alternatives() == 2);
  CHECK(task.unguided.empty());
  CHECK(task.unguided_goals().empty());  // the formula alone has no fragment goal
  CHECK(task.goals.size() == 3);         // every branch's, for the horizon
  CHECK(task.goals_of(0).size() == 2);
  CHECK(task.goals_of(0)[1].region.center == Vec2(1, 8));
  CHECK(task.goals_of(1).size() == 1);
  CHECK(task.goals_of(1)[0].region.center == Vec2(8.5, 1.5));
  CHECK(task.branch_of(1).first == &task.branches[1]);
  CHECK(task.branches[0].keep_out.empty());
  CHECK(task.branches[1].keep_out.size() == 1);
  CHECK(!task.branches[1].lead_world.valid(Vec2(5, 2)));  // the keep-out is the second branch's only
  CHECK(task.branches[0].lead_world.valid(Vec2(5, 2)));
  for (const auto& g : task.goals) CHECK(g.formula_node == -1);  // the branch's formula, not spec's
  // Ranked together; each order is one of its branch's.
  const auto c = lgsst::candidate_orders(task, p0, 1.5, far_deadline());
  REQUIRE(c.orders.size() == 2);
  CHECK(c.orders[0].alternative == 1);  // 7 m to the box before 15.4 m through both discs
  CHECK(c.orders[1].alternative == 0);
  CHECK(c.orders[1].order == std::vector<int>{0, 1});
  const auto drawn = lgsst::picture_goals(task, 1);
  REQUIRE(drawn.first.size() == 3);
  CHECK(drawn.second[1] == "branch 0: G0 [0,20] or");

  // Inside a conjunction: (phi1 | phi2) & psi is (phi1 & psi) | (phi2 & psi); either-or goals stay
  // choices (not branches), and an unguided piece names the original conjunct it comes from.
  const auto inner = parse(
      "((F[0,30](dist((x,y),(8,8)) <= 0.5) & G(x * y <= 90)) | F[5,25](dist((x,y),(8,2)) <= 0.5)) & "
      "F[0,60]((dist((x,y),(5,9)) <= 0.5) | (dist((x,y),(9,5)) <= 0.5))");
  const auto t2 = lgsst::compile_task(kCar, ws, inner, p0);
  REQUIRE(t2.branches.size() == 2);
  CHECK(t2.alternatives() == 4);  // two branches times the either-or goal's two regions
  for (const auto& b : t2.branches) {
    CHECK(b.choices.size() == 1);
    CHECK(b.goals.size() == 2);
  }
  // The unguided tree keeps the goals plain SST-STL always had: none of the either-or conjunct.
  CHECK(t2.unguided_goals().empty());
  REQUIRE(t2.unguided.size() == 1);
  CHECK(t2.unguided[0] == inner.to_string(inner.child(inner.root(), 0)));

  // A fragment goal outside the disjunction stays a goal of the unguided tree.
  const auto t4 = lgsst::compile_task(
      kCar, ws, parse("(F[0,30](dist((x,y),(8,8)) <= 0.5) | G(x <= 9)) & F[0,60](dist((x,y),(5,9)) <= 0.5)"),
      p0);
  REQUIRE(t4.branches.size() == 2);
  REQUIRE(t4.unguided_goals().size() == 1);
  CHECK(t4.unguided_goals()[0].region.center == Vec2(5, 9));

  // A branch that can never be met (its goal outside the workspace) is dropped; the one left is the task.
  const auto one = lgsst::compile_task(
      kCar, ws,
      parse("(F[0,20](dist((x,y),(50,50)) <= 0.5) & F[0,30](dist((x,y),(2,2)) <= 0.5)) | "
            "(F[0,30](dist((x,y),(8,8)) <= 0.5) & G(!(x >= 4 & x <= 6 & y >= 4 & y <= 6)))"),
      p0);
  CHECK(one.branches.empty());
  REQUIRE(one.goals.size() == 1);
  CHECK(one.goals[0].region.center == Vec2(8, 8));
  CHECK(one.keep_out.size() == 1);
  REQUIRE_THROWS_WITH(lgsst::compile_task(kCar, ws,
                                          parse("(F[0,20](dist((x,y),(50,50)) <= 0.5) & G(x <= 9)) | "
                                                "(F[0,30](dist((x,y),(-8,8)) <= 0.5) & G(y <= 9))"),
                                          p0),
                      Catch::Contains("lies outside the workspace"));
  // A branch without goals leaves its disjunction unguided (the portfolio's SST-STL job is its planner).
  const auto bare = parse("(F[0,20](dist((x,y),(8,8)) <= 0.5) & G(y <= 9)) | G[0,20](x <= 3)");
  const auto t3 = lgsst::compile_task(kCar, ws, bare, p0);
  REQUIRE(t3.branches.size() == 2);
  REQUIRE(t3.unguided.size() == 1);
  CHECK(t3.unguided[0] == bare.to_string(bare.root()));
}

TEST_CASE("compile_task: polygon goals and keep-outs", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const auto task = lgsst::compile_task(kCar, ws,
                                        parse("G(!(y - x >= -1 & y - x <= 1 & x + y >= 6 & x + y <= 12)) & "
                                              "F[0,25](x >= 7 & y >= 7 & x + y <= 15.5)"),
                                        Vec2(1, 1));
  REQUIRE(task.goals.size() == 1);
  CHECK(task.goals[0].region.kind == lgsst::Region::Kind::Polygon);
  REQUIRE(task.keep_out.size() == 1);
  CHECK(!task.lead_world.valid(Vec2(4.5, 4.5)));  // inside the slanted wall
  CHECK(!task.lead_world.valid(Vec2(3.4, 4.6)));  // within the margin (0.14 m from its edge)
  CHECK(task.lead_world.valid(Vec2(3, 5)));       // 0.71 m from it
  CHECK(task.lead_world.valid(Vec2(2, 2)));
  // Meets the workspace: its bounding box does, but the triangle itself lies beyond the corner.
  REQUIRE_THROWS_WITH(lgsst::compile_task(kCar, lgsst::world::Workspace(Vec2(0, 0), Vec2(10, 10)),
                                          parse("F[0,25](x <= 11 & y <= 11 & x + y >= 20.5)"), Vec2(1, 1)),
                      Catch::Contains("lies outside the workspace"));
  CHECK_NOTHROW(
      lgsst::compile_task(kCar, ws, parse("F[0,25](x <= 11 & y <= 11 & x + y >= 19.5)"), Vec2(1, 1)));
}

TEST_CASE("compile_task: stay-withins keep the lead path inside their region", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  // For the whole lead path: R's outside is an obstacle of the lead world.
  const auto always = lgsst::compile_task(
      kCar, ws, parse("G(x >= 0.5 & x <= 9.5 & y <= 6) & F[0,30](dist((x,y),(8,3)) <= 0.5)"), Vec2(1, 1));
  CHECK(always.unguided.empty());
  REQUIRE(always.stay_within.size() == 1);
  CHECK(always.stay_within[0].region.max == Vec2(9.5, 6));
  CHECK(always.timed_keep_out.empty());
  CHECK(always.lead_world.valid(Vec2(5, 5.5)));
  CHECK(!always.lead_world.valid(Vec2(5, 6.1)));  // outside, and within the margin
  CHECK(!always.lead_world.valid(Vec2(5, 5.8)));
  CHECK(!always.lead_world.valid(Vec2(0.2, 3)));
  CHECK(always.goals.size() == 1);
  // A goal overlapping R from outside (its centre beyond R's edge): that piece is no obstacle.
  const auto overlap = lgsst::compile_task(
      kCar, ws, parse("G(y <= 6 & x >= 0.5) & F[0,30](dist((x,y),(5,6.2)) <= 0.5)"), Vec2(1, 1));
  CHECK(overlap.lead_world.valid(Vec2(5, 6.2)));
  CHECK(!overlap.lead_world.valid(Vec2(0.4, 3)));  // the other piece still is
  // For a while from t = 0: the outside pieces are keep-outs for a while (the schedule waits before
  // leaving R); a half-plane has one piece.
  const auto early = lgsst::compile_task(
      kCar, ws,
      parse("G[0,12](y <= 3) & F[0,12](dist((x,y),(8,1.5)) <= 0.5) & F[12,40](dist((x,y),(5,8)) <= 0.5)"),
      Vec2(1, 1));
  CHECK(early.unguided.empty());
  REQUIRE(early.timed_keep_out.size() == 1);
  CHECK(early.outside_pieces == 1);
  CHECK(early.timed_keep_out[0].region.min.y() == Approx(3 - lgsst::kKeepOutMargin));
  CHECK(early.timed_keep_out[0].b == 12);
  CHECK(lgsst::picture_timed_keep_outs(early).first.empty());  // drawn as the stay-within instead
  CHECK(lgsst::picture_stay_within(early).second == std::vector<std::string>{"stay in [0,12]"});
  // Later: a goal "in R shortly before a" too, whose lead target is R's point nearest the start.
  const auto later = lgsst::compile_task(kCar, ws,
                                         parse("F[0,15](dist((x,y),(5,8)) <= 0.5) & G[20,30](x >= 7 & y <= "
                                               "3) & F[30,60](dist((x,y),(2,8)) <= 0.5)"),
                                         Vec2(1, 1.5));
  CHECK(later.unguided.empty());
  REQUIRE(later.goals.size() == 3);
  CHECK(later.stay_goals() == 1);
  const auto& g = later.goals[2];
  CHECK(g.a == 20 - lgsst::kStayArrival);
  CHECK(g.b == 20);
  CHECK(g.region.min == Vec2(7, 0));
  CHECK(g.region.max == Vec2(10, 3));
  CHECK(g.region.center == Vec2(7.5, 1.5));
  CHECK(later.goal_labels[2] == "G2 [18,20] in (stay-within)");
  CHECK(later.outside_pieces == 2);  // left of x = 7, above y = 3
  // CandidatePlans: the goal before it first, the one after it last.
  const auto c = lgsst::candidate_orders(later, Vec2(1, 1.5), 1.5, far_deadline());
  REQUIRE(!c.orders.empty());
  CHECK(c.orders[0].order == std::vector<int>{0, 2, 1});
  // Not boxes: unguided.
  const auto disc = lgsst::compile_task(
      kCar, ws, parse("G[0,10](dist((x,y),(1,1)) <= 3) & F[0,30](dist((x,y),(8,3)) <= 0.5)"), Vec2(1, 1));
  CHECK(disc.stay_within.empty());
  CHECK(disc.unguided.size() == 1);
  // Unbounded and later: every later goal would have to lie in R; unguided.
  const auto forever = lgsst::compile_task(
      kCar, ws, parse("G[5,inf](y <= 5) & F[0,30](dist((x,y),(8,3)) <= 0.5)"), Vec2(1, 1));
  CHECK(forever.stay_within.empty());
  CHECK(forever.unguided.size() == 1);
}

TEST_CASE("stay-within goals: after the goals due by the stay, lead target on the way out", "[planner]") {
  // spec-stay-within-4's shape: G0 is due by the stay's start and lies in R; G1 comes after the stay.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(1, 1.5);
  const auto task =
      lgsst::compile_task(kCar, ws,
                          parse("F[0,25](dist((x,y),(8,8)) <= 0.5) & G[25,35](x >= 6 & y >= 6) & "
                                "F[35,60](dist((x,y),(2,8)) <= 0.5)"),
                          p0);
  REQUIRE(task.goals.size() == 3);
  REQUIRE(task.stay_goals() == 1);
  const auto pre = lgsst::stay_precedences(task, task.goals);
  REQUIRE(pre.size() == 1);  // G0 closes at 25 = a; G1 closes later
  CHECK(pre[0].before == 0);
  CHECK(pre[0].after == 2);
  const auto c = lgsst::candidate_orders(task, p0, 1.5, far_deadline());
  REQUIRE(c.orders.size() == 1);  // without the rule, G2 -> G0 -> G1 too (ranked first, never solved)
  CHECK(c.orders[0].order == std::vector<int>{0, 2, 1});
  CHECK(c.plans.explanation.find("closes by the time the stay-within begins") != std::string::npos);
  // The lead goes from G0 towards G1 and targets R's inside where that way leaves it: (6.5, 8).
  lgsst::geometric::RrtStarOptions ropt;
  ropt.iterations = 2000;
  lgsst::Rng rng(3);
  const auto lead = lgsst::plan_lead_path(task, task.goals, p0, c.orders[0].order, ropt, rng);
  CHECK((lead.subpaths()[1].back() - Vec2(6.5, 8)).norm() < 1e-9);
  CHECK((lead.subpaths()[2].front() - Vec2(6.5, 8)).norm() < 1e-9);
  // Two stays with the same start: one order between their goals, not a cycle.
  const auto two = lgsst::compile_task(kCar, ws,
                                       parse("G[20,30](x >= 6) & G[20,30](y >= 6) & "
                                             "F[0,20](dist((x,y),(8,8)) <= 0.5)"),
                                       p0);
  REQUIRE(two.stay_goals() == 2);
  const auto c2 = lgsst::candidate_orders(two, p0, 1.5, far_deadline());
  REQUIRE(!c2.orders.empty());
  for (const auto& o : c2.orders) CHECK(o.order.front() == 0);  // the reach, due by 20, first
}

TEST_CASE("sequence steps: each visited after the step before it", "[planner]") {
  // until-seq3-9903's shape (tests/tools/variants.py): the windows all open at 0, and the shortest
  // order, G2 -> G0 -> G1, led to the last step first.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(4, 2);
  const auto task = lgsst::compile_task(
      kCar, ws,
      parse("(!(dist((x,y),(1,4.5)) <= 0.6)) U[0,16] (dist((x,y),(2,5)) <= 0.7 & "
            "F[0,18](dist((x,y),(1,4.5)) <= 0.6 & F[0,10](x >= 3.6 & x <= 4.7 & y >= 3.3 & y <= 4.3)))"),
      p0);
  REQUIRE(task.goals.size() == 3);
  CHECK(task.step_order == std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}, {1, 2}});
  const auto c = lgsst::candidate_orders(task, p0, 1.0, far_deadline());
  REQUIRE(c.orders.size() == 1);
  CHECK(c.orders[0].order == std::vector<int>{0, 1, 2});
  CHECK(c.plans.explanation.find("the next step of its sequence") != std::string::npos);
  // A sequence beside a reach: only the steps are ordered, the reach goes anywhere.
  const auto two =
      lgsst::compile_task(kCar, ws,
                          parse("F[0,30](dist((x,y),(8,8)) <= 0.5 & F[0,20](dist((x,y),(2,8)) <= 0.5)) & "
                                "F[0,40](dist((x,y),(5,5)) <= 0.5)"),
                          p0);
  REQUIRE(two.goals.size() == 3);
  REQUIRE(two.step_order.size() == 1);
  const auto c2 = lgsst::candidate_orders(two, p0, 1.0, far_deadline());
  CHECK(c2.orders.size() == 3);
  for (const auto& o : c2.orders) {
    const auto at = [&](int g) { return std::find(o.order.begin(), o.order.end(), g) - o.order.begin(); };
    CHECK(at(static_cast<int>(two.step_order[0].first)) < at(static_cast<int>(two.step_order[0].second)));
  }
}

TEST_CASE("a patrol to the end G F R: its goal after every other one", "[planner]") {
  // R is next to the start, so the shortest order would visit it first and end elsewhere.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(2, 2);
  // The patrol beside the same two reaches (their windows open at 0).
  auto compile = [&](const std::string& patrol) {
    return lgsst::compile_task(
        kCar, ws, parse(patrol + " & F[0,25](dist((x,y),(8,8)) <= 0.5) & F[0,40](dist((x,y),(2,8)) <= 0.5)"),
        p0);
  };
  const auto task = compile("G F(dist((x,y),(3,3)) <= 0.6)");
  REQUIRE(task.goals.size() == 3);
  CHECK(task.unguided.empty());
  CHECK(task.goals[2].last);  // the template goal, after the two reaches
  CHECK(!task.goals[0].last);
  CHECK(!task.goals[1].last);
  CHECK(task.goals[2].a == 0.0);
  CHECK(std::isinf(task.goals[2].b));
  CHECK(task.goal_labels[2].find("at the end") != std::string::npos);
  const auto c = lgsst::candidate_orders(task, p0, 1.5, far_deadline());
  REQUIRE(c.orders.size() == 2);
  for (const auto& o : c.orders) CHECK(o.order.back() == 2);
  CHECK(c.plans.explanation.find("the trajectory ends in the region of the goal after") != std::string::npos);
  // A bounded F inside, G F[0,5] R beside the same goals: one visit of R, within 5 s and the
  // trajectory's last, again after both.
  const auto bounded = compile("G F[0,5](dist((x,y),(3,3)) <= 0.6)");
  REQUIRE(bounded.goals.size() == 3);
  CHECK(bounded.unguided.empty());
  CHECK(bounded.goals[2].last);
  CHECK(bounded.goals[2].b == 5.0);
}

TEST_CASE("a half-plane goal: cut to the workspace, targeted on the way in", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(1, 5);
  const auto task =
      lgsst::compile_task(kCar, ws, parse("F[0,30](x >= 8) & F[0,40](dist((x,y),(9,9)) <= 0.5)"), p0);
  REQUIRE(task.goals.size() == 2);
  CHECK(task.goals[0].region.kind == lgsst::Region::Kind::Box);
  CHECK(task.goals[0].region.min == Vec2(8, 0));
  CHECK(task.goals[0].region.max == Vec2(10, 10));
  CHECK(task.unguided.empty());
  lgsst::geometric::RrtStarOptions ropt;
  ropt.iterations = 2000;
  lgsst::Rng rng(3);
  const std::vector<int> order{0, 1};
  const auto lead = lgsst::plan_lead_path(task, task.goals, p0, order, ropt, rng);
  // On the way to the next goal, inside the band's inside (0.5 m in), not at the band's centre (9, 5).
  const Vec2 end = lead.subpaths()[0].back();
  CHECK(end.x() >= 8.5 - 1e-9);
  CHECK(end.y() > 8.0);
  CHECK(lead.length() < 10.0);  // through the centre: 8 + 4
}

TEST_CASE("a response's trigger: a keep-out of the lead path, unguided when it holds the start",
          "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const std::string reach = " & F[0,40](dist((x,y),(9,9)) <= 0.5)";
  const auto away = lgsst::compile_task(
      kCar, ws, parse("G(dist((x,y),(5,5)) <= 1 -> F[0,3](dist((x,y),(9,1)) <= 0.5))" + reach), Vec2(1, 1));
  CHECK(away.unguided.empty());
  CHECK(!away.lead_world.valid(Vec2(5, 5)));  // the trigger, grown, is an obstacle of the lead path
  CHECK(away.lead_world.valid(Vec2(1, 1)));
  // Around the start: it cannot be kept out of, so it is left to the cost and listed (FORMATS.md 4),
  // as a keep-out that holds the start is.
  for (const char* text :
       {"G(dist((x,y),(1,1)) <= 1 -> F[0,3](dist((x,y),(9,1)) <= 0.5))", "G(!(dist((x,y),(1,1)) <= 1))"}) {
    INFO(text);
    const auto start_in = lgsst::compile_task(kCar, ws, parse(text + reach), Vec2(1, 1));
    REQUIRE(start_in.unguided.size() == 1);
    CHECK(start_in.lead_world.valid(Vec2(1.5, 1)));
  }
}

TEST_CASE("task-level branches that the start already breaks are not planned", "[planner]") {
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const Vec2 p0(8, 1);
  // nested-399's shape: the first branch's `x <= 1.44` is read at t = 0 only, and the start breaks it.
  const auto one = lgsst::compile_task(
      kCar, ws,
      parse("F[0,30](dist((x,y),(2,8)) <= 0.5) & ((x <= 1.44 & F[0,20](dist((x,y),(8,8)) <= 0.5)) | "
            "F[0,40](dist((x,y),(5,5)) <= 0.5))"),
      p0);
  CHECK(one.branches.empty());  // one branch left: the task is that branch
  REQUIRE(one.goals.size() == 2);
  CHECK(one.goals[1].region.center == Vec2(5, 5));
  // A disjunction of regions at t = 0, or `false`: the same; one the start meets stays.
  const auto kept = lgsst::compile_task(
      kCar, ws,
      parse("(((dist((x,y),(1,1)) <= 0.5 | y >= 9) & F[0,20](dist((x,y),(8,8)) <= 0.5)) | "
            "(false & F[0,20](dist((x,y),(2,2)) <= 0.5)) | (x >= 7 & F[0,40](dist((x,y),(5,5)) <= 0.5)) | "
            "(theta <= 9 & F[0,40](dist((x,y),(1,9)) <= 0.5)))"),
      p0);
  REQUIRE(kept.branches.size() == 2);
  CHECK(kept.branches[0].goals[0].region.center == Vec2(5, 5));
  CHECK(kept.branches[1].goals[0].region.center == Vec2(1, 9));  // theta: not decided here
  // Every branch broken: all are kept (the result's robustness tells).
  const auto all = lgsst::compile_task(
      kCar, ws,
      parse("(x <= 1 & F[0,20](dist((x,y),(8,8)) <= 0.5)) | (y >= 9 & F[0,40](dist((x,y),(5,5)) <= 0.5))"),
      p0);
  CHECK(all.branches.size() == 2);
}

TEST_CASE("stay_target: inside R, on the shortest way from the goal before to the goal after", "[planner]") {
  lgsst::Rng rng(11);
  int crossing = 0, missing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 lo(rng.uniform(0, 8), rng.uniform(0, 8));
    const Vec2 hi = lo + Vec2(rng.uniform(0.4, 4), rng.uniform(0.4, 4));
    const lgsst::Region r = lgsst::Region::box(lo, hi);
    const auto in = lgsst::stay_inside(r);
    const Vec2 from(rng.uniform(0, 12), rng.uniform(0, 12)), next(rng.uniform(0, 12), rng.uniform(0, 12));
    const bool last = rng.bernoulli(0.2);
    const Vec2 p = lgsst::stay_target(r, from, last ? nullptr : &next);
    REQUIRE((p - in.nearest(p)).norm() <= 1e-9);
    if (!in.contains(from)) REQUIRE((p - from).norm() >= 1e-12);  // never the point before it
    // Brute force over a 1 cm grid of the inside: no point is on a shorter way (the target's own
    // boundary search is 1 cm apart too).
    auto cost = [&](const Vec2& q) { return (q - from).norm() + (last ? 0.0 : (next - q).norm()); };
    double best = lgsst::kInf;
    for (double x = in.lo.x(); x <= in.hi.x() + 1e-12; x += 0.01)
      for (double y = in.lo.y(); y <= in.hi.y() + 1e-12; y += 0.01) best = std::min(best, cost(Vec2(x, y)));
    best = std::min(best, cost(in.hi));
    // 0.1 m allowed for the "not within 0.1 m of where the lead comes from" rule.
    REQUIRE(cost(p) <= best + (in.contains(from) ? 0.2 + 1e-9 : 0.02));
    if (!last && !in.contains(from)) {
      const double on_way = (p - from).norm() + (next - p).norm() - (next - from).norm();
      if (on_way < 1e-9)
        ++crossing;
      else
        ++missing;
    }
  }
  CHECK(crossing > 20);
  CHECK(missing > 20);
}

TEST_CASE("candidate_orders: an impossible deadline falls back to the precedence-respecting orders",
          "[planner]") {
  const auto possible = lgsst::compile_task(
      kCar, lgsst::world::Workspace(Vec2(0, 0), Vec2(12, 8)),
      parse("F[0,15](dist((x,y),(5,4)) <= 0.3) & F[20,40](dist((x,y),(10,4)) <= 0.3)"), Vec2(0.5, 4));
  const auto a = lgsst::candidate_orders(possible.goals, Vec2(0.5, 4), 1.5, far_deadline());
  REQUIRE(a.orders.size() == 1);
  REQUIRE(a.orders[0].order == std::vector<int>{0, 1});
  REQUIRE(a.notes.empty());

  const auto impossible = lgsst::compile_task(kCar, lgsst::world::Workspace(Vec2(0, 0), Vec2(12, 8)),
                                              parse("F[0,2](dist((x,y),(10,4)) <= 0.3)"), Vec2(0.5, 4));
  const auto b = lgsst::candidate_orders(impossible.goals, Vec2(0.5, 4), 1.5, far_deadline());
  REQUIRE(b.plans.orders.empty());
  REQUIRE(b.orders.size() == 1);  // planned anyway
  REQUIRE(b.notes.find("no order meets the deadlines") != std::string::npos);

  REQUIRE(lgsst::candidate_orders({}, Vec2(0, 0), 1.5, far_deadline()).orders.empty());
}

TEST_CASE("best_partial: most goals met, then robustness, then the lowest index", "[planner]") {
  using C = lgsst::detail::PartialCandidate;
  REQUIRE(lgsst::detail::best_partial(std::vector<C>{}) == -1);
  REQUIRE(lgsst::detail::best_partial(std::vector<C>{{false, 3, 1.0}}) == -1);
  REQUIRE(lgsst::detail::best_partial(std::vector<C>{{true, 1, -5.0}, {true, 2, -9.0}, {false, 3, 0}}) == 1);
  REQUIRE(lgsst::detail::best_partial(std::vector<C>{{true, 1, -5.0}, {true, 1, -2.0}, {true, 1, -2.0}}) ==
          1);
  REQUIRE(lgsst::detail::best_partial(std::vector<C>{{true, 0, -lgsst::kInf}, {true, 0, -lgsst::kInf}}) == 0);
}

TEST_CASE("slice_budget: doubling slices, none for a single job, capped by max_iterations", "[planner]") {
  using lgsst::detail::slice_budget;
  REQUIRE(slice_budget(1, 0, 0) == 0);
  REQUIRE(slice_budget(1, 5, 123) == 123);
  REQUIRE(slice_budget(3, 0, 0) == 20000);
  REQUIRE(slice_budget(3, 2, 0) == 80000);
  REQUIRE(slice_budget(3, 2, 50000) == 50000);
  REQUIRE(slice_budget(3, 40, 0) == (std::uint64_t{20000} << 20));  // the doubling stops at round 20
  // Weights in eighths of a slice: the guided orders' about 1 / (rank + 1), at least an eighth.
  using lgsst::detail::guided_weight;
  REQUIRE(slice_budget(3, 0, 0, 4) == 10000);
  REQUIRE(slice_budget(3, 1, 0, 1) == 5000);
  const std::vector<std::uint64_t> w{guided_weight(0), guided_weight(1),  guided_weight(2),
                                     guided_weight(3), guided_weight(4),  guided_weight(5),
                                     guided_weight(7), guided_weight(100)};
  REQUIRE(w == std::vector<std::uint64_t>{8, 4, 3, 2, 2, 1, 1, 1});
  // The unguided job: one slice when every conjunct is guided, the guided weights' sum (at most
  // eight slices) otherwise.
  REQUIRE(lgsst::detail::unguided_weight(8, false) == 8);
  REQUIRE(lgsst::detail::unguided_weight(117, false) == 8);
  REQUIRE(lgsst::detail::unguided_weight(50, true) == 64);  // 19 + 45
  REQUIRE(lgsst::detail::unguided_weight(51, true) == 64);
  REQUIRE(lgsst::detail::unguided_weight(49, true) == 63);
  REQUIRE(lgsst::detail::unguided_weight(8, true) == 22);
  REQUIRE(lgsst::detail::unguided_weight(1, true) == 8);
  REQUIRE(lgsst::detail::unguided_weight(0, true) == 8);
}

TEST_CASE("the portfolio's schedule: round-robin for few orders, a floor on the unguided share for many",
          "[planner]") {
  // A model of OrderSearch::next over full slices: the queue of (job, round), the unguided job last,
  // taken out of turn by unguided_out_of_turn. The claims of unguided_weight's comment: with W <=
  // (share - 1) w the rule never fires (the schedule is the plain round-robin: up to 10 orders of
  // guided conjuncts, 50 with an unguided one), and with any number of orders the unguided job is never
  // more than one guided slice behind its share.
  using lgsst::detail::guided_weight;
  using lgsst::detail::slice_budget;
  for (const bool some_unguided : {false, true}) {
    for (const std::size_t n : {1, 2, 5, 8, 10, 11, 13, 40, 50, 51, 117, 2000}) {
      const std::uint64_t share = lgsst::detail::unguided_share(some_unguided);
      std::vector<std::uint64_t> weight;
      std::uint64_t w_sum = 0;
      for (std::size_t i = 0; i < n; ++i) w_sum += weight.emplace_back(guided_weight(i));
      const std::uint64_t wu = weight.emplace_back(lgsst::detail::unguided_weight(n, some_unguided));
      const std::size_t u = n, jobs = n + 1;
      std::deque<std::pair<std::size_t, int>> queue;
      for (std::size_t i = 0; i < jobs; ++i) queue.emplace_back(i, 0);
      std::uint64_t ran_total = 0, ran_unguided = 0;
      bool fired = false;
      INFO(n << " orders, unguided conjunct " << some_unguided << ", W " << w_sum << ", w " << wu);
      for (int step = 0; step < 6 * static_cast<int>(jobs); ++step) {
        auto it = std::find_if(queue.begin(), queue.end(), [u](const auto& e) { return e.first == u; });
        const std::uint64_t next_u = slice_budget(jobs, it->second, 0, wu);
        std::pair<std::size_t, int> job = queue.front();
        if (it != queue.begin() &&
            lgsst::detail::unguided_out_of_turn(share, ran_unguided, ran_total, next_u)) {
          job = *it;
          queue.erase(it);
          fired = true;
        } else {
          queue.pop_front();
        }
        const std::uint64_t ran = slice_budget(jobs, job.second, 0, weight[job.first]);
        ran_total += ran;
        if (job.first == u) ran_unguided += ran;
        queue.emplace_back(job.first, job.second + 1);
        // Checked before every guided slice: behind its share by at most that slice.
        const auto at = std::find_if(queue.begin(), queue.end(), [u](const auto& e) { return e.first == u; });
        const std::uint64_t largest_guided = slice_budget(jobs, job.second, 0, guided_weight(0));
        REQUIRE(ran_total <= share * (ran_unguided + slice_budget(jobs, at->second, 0, wu)) + largest_guided);
      }
      if (w_sum <= (share - 1) * wu) CHECK_FALSE(fired);  // the round-robin gives the share by itself
      if (w_sum >= share * wu) CHECK(fired);              // it does not: the floor is needed
    }
  }
}
