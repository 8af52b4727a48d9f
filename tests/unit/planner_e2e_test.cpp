// End-to-end checks of the planner: every returned trajectory is re-integrated here with an
// independent RK4, checked sample by sample for bounds and collisions, and its robustness is
// recomputed both by the offline evaluator and by a hand-written evaluator of the paper's fragment.

#include <atomic>
#include <chrono>
#include <cmath>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/planner.hpp>
#include <string>
#include <thread>
#include <vector>

#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#endif

#include "catch.hpp"
#include "planner_test_support.hpp"

namespace {

using lgsst::Vec2;

// Clock budgets are scaled where the code runs slower: ASan + UBSan builds several times, valgrind
// (which .ci/run uses on the Release binary) tens of times.
double slowdown() {
#if defined(__SANITIZE_ADDRESS__)
  return 6.0;
#elif __has_include(<valgrind/valgrind.h>)
  return RUNNING_ON_VALGRIND ? 20.0 : 1.0;
#else
  return 1.0;
#endif
}
const double kSlowdown = slowdown();

using plantest::reintegrate;

struct Checked {
  bool satisfied;
  double robustness;
};

// Plans `name` and checks everything the result claims; returns the verdict.
Checked plan_and_check(const std::string& name, std::uint64_t seed, lgsst::Algorithm algorithm,
                       double time_limit, int threads = 1, lgsst::CostMode cost = lgsst::CostMode::Paper) {
  auto problem = lgsst::io::load_problem(plantest::problem_path(name));
  problem.planner.seed = seed;
  problem.planner.algorithm = algorithm;
  problem.planner.time_limit = time_limit * kSlowdown;
  problem.planner.stop_at_first = true;
  problem.planner.threads = threads;
  problem.planner.cost = cost;
  const lgsst::dynamics::Ackermann car(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering);
  const auto start = lgsst::io::start_state(car, problem);
  const auto formula = lgsst::io::parse_spec(car, problem);
  const auto r = lgsst::plan(car, problem.workspace, start, formula, problem.planner);

  INFO(name << " seed " << seed << " " << lgsst::to_string(algorithm) << " robustness " << r.robustness);
  REQUIRE(r.trajectory.controls.size() == r.trajectory.durations.size());
  REQUIRE(r.trajectory.states.size() == r.trajectory.times.size());
  std::vector<Eigen::Vector2d> controls;
  for (const auto& u : r.trajectory.controls) {
    REQUIRE(u[0] >= problem.robot.speed[0]);
    REQUIRE(u[0] <= problem.robot.speed[1]);
    REQUIRE(u[1] >= problem.robot.steering[0]);
    REQUIRE(u[1] <= problem.robot.steering[1]);
    controls.emplace_back(u[0], u[1]);
  }
  for (int d : r.trajectory.durations) {
    REQUIRE(d >= problem.planner.min_steps);
    REQUIRE(d <= problem.planner.max_steps);
  }
  const auto xs =
      reintegrate(start, controls, r.trajectory.durations, problem.planner.step, problem.robot.wheelbase);
  REQUIRE(xs.size() == r.trajectory.states.size());
  std::vector<double> t(xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    t[k] = static_cast<double>(k) * problem.planner.step;
    REQUIRE(r.trajectory.times[k] == Approx(t[k]).margin(1e-12));
    REQUIRE((xs[k].head<2>() - r.trajectory.states[k].head<2>()).norm() < 1e-9);
    REQUIRE(std::abs(std::remainder(xs[k][2] - r.trajectory.states[k][2], 2 * M_PI)) < 1e-9);
    const Vec2 p(xs[k][0], xs[k][1]);
    REQUIRE(problem.workspace.in_bounds(p));
    REQUIRE(problem.workspace.valid(p));
  }
  // Robustness: the offline evaluator on our samples, a hand-written evaluator, and the monitor.
  std::vector<double> flat;
  for (const auto& x : xs) flat.insert(flat.end(), x.data(), x.data() + 3);
  const double offline = lgsst::stl::robustness(formula, lgsst::stl::SignalView{t, flat, 3});
  const double by_hand = plantest::fragment_robustness(plantest::paper_goals(name), t, xs);
  REQUIRE(offline == Approx(by_hand).margin(1e-9));
  REQUIRE(r.robustness == Approx(offline).margin(1e-9));
  REQUIRE(r.monitor_robustness == Approx(offline).margin(1e-9));
  REQUIRE(r.satisfied == (r.robustness >= 0));
  return {r.satisfied, r.robustness};
}

// A car's plan checked here, apart from the planner's bookkeeping: re-integrated from its controls
// onto its own samples, every sample valid in `ws`, the robustness recomputed offline, >= 0 and the
// one reported.
void require_satisfying_car_plan(const auto& r, const Eigen::Vector3d& start,
                                 const lgsst::world::Workspace& ws, const auto& formula, double step,
                                 double wheelbase) {
  std::vector<Eigen::Vector2d> controls;
  for (const auto& u : r.trajectory.controls) controls.emplace_back(u[0], u[1]);
  const auto xs = reintegrate(start, controls, r.trajectory.durations, step, wheelbase);
  REQUIRE(xs.size() == r.trajectory.states.size());
  std::vector<double> t, flat;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    REQUIRE((xs[k].template head<2>() - r.trajectory.states[k].template head<2>()).norm() < 1e-9);
    REQUIRE(ws.valid(xs[k].template head<2>()));
    t.push_back(static_cast<double>(k) * step);
    flat.insert(flat.end(), xs[k].data(), xs[k].data() + 3);
  }
  const double offline = lgsst::stl::robustness(formula, lgsst::stl::SignalView{t, flat, 3});
  REQUIRE(offline >= 0);
  REQUIRE(r.robustness == Approx(offline).margin(1e-9));
}

// The guided trees alone (the portfolio's unguided job off) solve a car problem on seeds 1-3 within
// `iterations`, the trajectory is the guided tree `chosen`'s, and every plan re-checks offline.
void require_guided_car_plans(const lgsst::dynamics::Ackermann& car, const lgsst::world::Workspace& ws,
                              const Eigen::Vector3d& start, const std::string& spec, std::uint64_t iterations,
                              const std::vector<int>& chosen) {
  const auto formula = lgsst::stl::parse(spec, {"x", "y", "theta"});
  lgsst::PlannerOptions o;
  o.unguided_job = false;
  o.max_iterations = iterations;
  o.time_limit = 60 * kSlowdown;
  o.stop_at_first = true;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    o.seed = seed;
    const auto r = lgsst::plan(car, ws, start, formula, o);
    INFO("seed " << seed << ": robustness " << r.robustness << ", " << r.statistics.iterations
                 << " iterations, " << r.statistics.tree_states << " states, notes " << r.notes);
    REQUIRE(r.satisfied);
    REQUIRE(r.chosen == chosen);
    require_satisfying_car_plan(r, start, ws, formula, o.step, car.wheelbase());
  }
}

}  // namespace

TEST_CASE("LG-SST-STL solves the paper's experiments and every trajectory re-checks", "[e2e][planner]") {
  for (const std::string name : {"paper-exp1", "paper-exp2", "paper-exp3"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto c = plan_and_check(name, seed, lgsst::Algorithm::LgSstStl, 10.0);
      CHECK(c.satisfied);
    }
  }
}

TEST_CASE("SST-STL baseline returns valid trajectories with honest robustness", "[e2e][planner]") {
  for (const std::string name : {"paper-exp1", "paper-exp2"}) {
    plan_and_check(name, 1, lgsst::Algorithm::SstStl, 1.0);
  }
}

TEST_CASE("same seed, same trajectory (one thread, iteration budget)", "[e2e][planner]") {
  auto problem = lgsst::io::load_problem(plantest::problem_path("paper-exp2"));
  problem.planner.max_iterations = 30000;
  problem.planner.time_limit = 100;
  const lgsst::dynamics::Ackermann car(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering);
  const auto start = lgsst::io::start_state(car, problem);
  const auto formula = lgsst::io::parse_spec(car, problem);
  const auto a = lgsst::plan(car, problem.workspace, start, formula, problem.planner);
  const auto b = lgsst::plan(car, problem.workspace, start, formula, problem.planner);
  REQUIRE(a.statistics.iterations == b.statistics.iterations);
  REQUIRE(a.statistics.iterations == 30000);
  REQUIRE(a.statistics.tree_states == b.statistics.tree_states);
  REQUIRE(a.trajectory.durations == b.trajectory.durations);
  REQUIRE(a.trajectory.controls.size() == b.trajectory.controls.size());
  for (std::size_t i = 0; i < a.trajectory.controls.size(); ++i)
    REQUIRE(a.trajectory.controls[i] == b.trajectory.controls[i]);
  REQUIRE(a.robustness == b.robustness);
  problem.planner.seed = 2;
  const auto c = lgsst::plan(car, problem.workspace, start, formula, problem.planner);
  REQUIRE((c.trajectory.durations != a.trajectory.durations ||
           c.statistics.tree_states != a.statistics.tree_states));
}

TEST_CASE("an impossible deadline ends at the time limit with the best trajectory", "[e2e][planner]") {
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  lgsst::PlannerOptions o;
  o.time_limit = 0.5 * kSlowdown;
  const auto r = lgsst::plan(car, ws, Eigen::Vector3d(0.5, 4, 0), "F[0,2](dist((x,y),(10,4)) <= 0.3)", o);
  REQUIRE_FALSE(r.satisfied);
  REQUIRE(r.robustness < 0);
  REQUIRE(r.statistics.planning_time < o.time_limit * 1.5 + 0.5);
  // The trees grew until the deadline: their own time is most of the planning time, and never more
  // (a slice counted twice, or the lead path counted in, would exceed it; not counted would be 0).
  REQUIRE(r.statistics.tree_time > 0.2 * r.statistics.planning_time);
  REQUIRE(r.statistics.tree_time <= r.statistics.planning_time);
  REQUIRE(!r.trajectory.states.empty());
  REQUIRE(r.notes.find("deadline") != std::string::npos);
}

TEST_CASE("windows near the doubles' range: the tree still grows, nothing is refused", "[e2e][planner]") {
  // A goal's window ending at 1e308 s gave the trees a horizon whose step count overflowed the cast to
  // an integer: no edge was ever accepted (2 states after 20,000 iterations), so nothing was satisfied.
  // A caller's horizon of 1e308 did the same; windows summed past the range (an infinite extent, an
  // F chain opening at inf) were refused as bad input ("horizon must be > 0, got inf").
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  const Eigen::Vector3d start(2, 5, 0);
  lgsst::PlannerOptions o;
  o.max_iterations = 20000;
  o.time_limit = 60 * kSlowdown;
  auto planned = [&](const std::string& spec, const lgsst::PlannerOptions& opt) {
    INFO(spec);
    const auto formula = lgsst::stl::parse(spec, {"x", "y", "theta"});
    const auto r = lgsst::plan(car, ws, start, formula, opt);
    CHECK(r.statistics.tree_states > 100);
    if (r.satisfied) require_satisfying_car_plan(r, start, ws, formula, opt.step, car.wheelbase());
    return r.satisfied;
  };
  CHECK(planned("F[0,1e308](x >= 8 & y >= 8)", o));
  CHECK(planned("G[1e308,1e308] G[1e308,1e308] F(x >= 8 & y >= 8)", o));  // no sample that late: +inf
  CHECK(planned("G[0,1e308] G[0,1e308] !(x >= 4 & x <= 5 & y >= 4 & y <= 6) & F[0,20](x >= 8 & y >= 8)", o));
  CHECK_FALSE(planned("F[1e308,1e308] F[1e308,1e308](x >= 8 & y >= 8)", o));  // a visit at t = inf
  lgsst::PlannerOptions far = o;
  far.horizon = 1e308;
  CHECK(planned("F[0,20](x >= 8 & y >= 8)", far));
  CHECK(lgsst::planning_horizon({}, {}, 1.0, lgsst::kInf) == lgsst::kMaxHorizon);
}

TEST_CASE("a result that satisfies only offline still has its first-solution time", "[e2e][planner]") {
  // The start lies in A: with the windows cut at the last sample (FORMATS.md 2) the start alone
  // satisfies G[0,30] F[0,30] A, while the trees plan on to the horizon that decides every window and,
  // within 10 iterations, count nothing as a solution.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  lgsst::PlannerOptions o;
  o.max_iterations = 10;
  o.time_limit = 60;
  const auto r = lgsst::plan(car, ws, Eigen::Vector3d(5, 5, 0), "G[0,30] F[0,30](dist((x,y),(5,5)) <= 1)", o);
  REQUIRE(r.satisfied);
  REQUIRE(r.robustness >= 0);
  REQUIRE(r.statistics.time_to_first_solution >= 0);
  REQUIRE(r.statistics.time_to_first_solution <= r.statistics.planning_time);
  const auto doc = lgsst::io::result_json(car, r, "offline", 1);
  REQUIRE(doc["time_to_first_solution"].is_number());
}

TEST_CASE("an infinite cost is written as null, the robustness as a number", "[e2e][planner]") {
  // `false | F[5,20] A` is F[5,20] A, but the paper's cost sees the `false`: every node's star
  // robustness is -inf, so J = -min(rho_bar, 0) = inf along every path. FORMATS.md's checker takes a
  // finite number or null for `cost` ("inf" is for robustness only).
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  lgsst::PlannerOptions o;
  o.max_iterations = 20000;
  o.time_limit = 60;
  o.stop_at_first = true;
  const auto r =
      lgsst::plan(car, ws, Eigen::Vector3d(2, 2, 0), "false | F[5,20](dist((x,y),(9,5)) <= 0.5)", o);
  REQUIRE(r.satisfied);
  REQUIRE(std::isinf(r.cost));
  const auto doc = lgsst::io::result_json(car, r, "false-operand", 1);
  REQUIRE(doc["cost"].is_null());
  REQUIRE(doc["robustness"].is_number());
  REQUIRE(doc["robustness"].get<double>() == r.robustness);
}

TEST_CASE("a guided tree turns onto its lead path when the car starts facing away from it",
          "[e2e][planner]") {
  // The generated problem sweep-5100 (docs/benchmarks.md, "Room to turn at the start"): a 25 x 9 m
  // hall, a car whose tightest circle has a radius of 1.17 m (its diameter 2.34 m > r_prop = 0.8 m)
  // starting northwards, its goal 17.5 m to the west. With the paper's r_prop test alone the guided
  // tree stays at about 9 states whatever the budget, and without the portfolio's unguided job
  // nothing else could solve it.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(24.8, 8.78));
  ws.add(lgsst::world::Box{Vec2(12.62, 4.84), Vec2(13.36, 5.48)});
  const lgsst::dynamics::Ackermann car(0.8, {0.0, 1.5}, {-0.3, 0.6});
  // Re-integrated, every sample in the hall and clear of the box, and satisfying offline.
  require_guided_car_plans(car, ws, Eigen::Vector3d(19.03, 5.92, 1.764),
                           "F[2.75,35.8](dist((x,y),(1.49,7.36)) <= 0.358)", 20000, {0});
}

TEST_CASE("a patrol to the end G F R (or G F[0,c] R): the guided tree ends in R after the other goal",
          "[e2e][planner]") {
  // R lies beside the start: without its goal (TimedGoal::last) the guided tree went to A and ended
  // there, outside R (G F R is R's value at the last sample); it solved seed 1 only, in 59,136
  // iterations. Now 41,728, 14,336 and 256 on seeds 1-3.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  require_guided_car_plans(car, ws, Eigen::Vector3d(2, 2, 0),
                           "G F(dist((x,y),(3,3)) <= 0.6) & F[0,25](dist((x,y),(8,8)) <= 0.5)", 60000,
                           {0, 1});
  // With a bound, G F[0,20] R: A's window opens at 0, so one visit of R, within 20 s and last. Before it
  // was unguided: 59,136 and 69,120 iterations on seeds 1 and 2, seed 3 unsolved in 100,000.
  require_guided_car_plans(car, ws, Eigen::Vector3d(2, 2, 0),
                           "G F[0,20](dist((x,y),(3,3)) <= 0.6) & F[0,30](dist((x,y),(8,8)) <= 0.5)", 60000,
                           {0, 1});
}

TEST_CASE("settle and patrol to the end, F G R and G F R: one task, decided by the monitor",
          "[e2e][planner]") {
  // On samples both are R's value at the last sample: the same goal (the trajectory ends in R, after
  // A) and the same exact monitor leaf, so the same trees. Exact: the tree's own verdict is the
  // offline robustness, bit for bit, with no offline check of candidates. G F G R is R's value there
  // too: the same goal, but the monitor is not exact for it (the offline check decides). A response
  // before the end, G(T -> F R) with T on the way to A, is exact as well (a guarded leaf).
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(10, 10));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  const Eigen::Vector3d start(2, 2, 0);
  const std::string r = "(dist((x,y),(3,3)) <= 0.6)", a = " & F[0,25](dist((x,y),(8,8)) <= 0.5)";
  lgsst::PlannerOptions o;
  o.max_iterations = 60000;
  o.time_limit = 60 * kSlowdown;
  o.stop_at_first = true;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    o.seed = seed;
    std::vector<lgsst::PlanResult<lgsst::dynamics::Ackermann>> runs;
    for (const std::string& spec :
         {"G F" + r + a, "F G" + r + a, "G F G" + r + a, "G(dist((x,y),(5,5)) <= 0.8 -> F" + r + ")" + a}) {
      const auto formula = lgsst::stl::parse(spec, {"x", "y", "theta"});
      const bool exact = runs.size() != 2;
      REQUIRE(lgsst::stl::Monitor(formula).exact() == exact);
      runs.push_back(lgsst::plan(car, ws, start, formula, o));
      const auto& res = runs.back();
      INFO(spec << " seed " << seed << ": " << res.statistics.iterations << " iterations, " << res.notes);
      REQUIRE(res.satisfied);
      REQUIRE(res.monitor_robustness == res.robustness);
      require_satisfying_car_plan(res, start, ws, formula, o.step, car.wheelbase());
      if (runs.size() > 2) continue;
      REQUIRE(res.statistics.iterations == runs.front().statistics.iterations);
      REQUIRE(res.trajectory.times == runs.front().trajectory.times);
    }
  }
}

TEST_CASE("a guided tree turns round at its start when its car backs slowly", "[e2e][planner]") {
  // sweep-7071 without its obstacles: a car that backs at a quarter of its forward speed ([-0.5, 2]
  // m/s), facing away from a goal 14.5 m behind it. Counting backing in turn_room gave no room: the
  // guided tree backed the whole way, in 6,000-27,000 iterations on seeds 1-3 (docs/benchmarks.md,
  // "Backing slowly"); turning round needs 700-3,000.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(14, 22));
  const lgsst::dynamics::Ackermann car(0.8, {-0.5, 2.0}, {-0.3, 0.6});
  require_guided_car_plans(car, ws, Eigen::Vector3d(7.1, 15.7, 1.31),
                           "F[1.93,30.2](dist((x,y),(8.15,1.22)) <= 0.608)", 6000, {0});
}

TEST_CASE("a guided tree turns the short way round, past a keep-out beside its start", "[e2e][planner]") {
  // sweep-10990 as a first-order car without its obstacles: steering [-0.3, 0.6] turns right on a
  // 1.29 m circle and left on a 0.58 m one. Heading south, 0.016 m west of a keep-out, it must turn
  // right by 109 degrees onto its lead path (docs/benchmarks.md, "Both ways round", "Doomed nodes").
  // - A robot of radius 0.25 m: the start's room was the smaller of the short way (a chord of 2.1 m)
  //   and the long way round to the left (1.16 m), the loop through the keep-out, and the guided tree
  //   ended at robustness -1.0 to -1.2 after 20,000 iterations. The short way's room holds both.
  // - Radius 0: with that room, seed 1's branch through the keep-out still won the witness contests,
  //   since the paper's rho-bar (the min over the conjuncts) is the goal's -12 on both branches; it
  //   ended at -1.18. A node whose monitor bound hi is below 0 now yields its witness to one that
  //   can still satisfy (LayeredSst::locally_best).
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.3, 0.6});
  for (const double radius : {0.25, 0.0}) {
    INFO("robot radius " << radius);
    const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(26.21, 7.72), radius);
    require_guided_car_plans(car, ws, Eigen::Vector3d(23.484, 2.0497, -1.5467),
                             "G(!((x >= 23.5 & x <= 26.2 & y >= 0.841 & y <= 3.51))) & "
                             "F[0,42.8](max(abs(x - 10.5), abs(y - 6.11)) <= 0.385)",
                             20000, {0});
  }
}

TEST_CASE("a speed cap of the specification decides which way a car turns round", "[e2e][planner]") {
  // A second-order car that backs at 0.5 m/s, facing away from its goal. G(v <= 0.88) caps its
  // forward speed: backing is more than half as fast, needs no turn and so no room (Guidance);
  // without the cap it turns round. The same cap written as G(!(v > 0.88)), which allowed_speed
  // does not read, has the same robustness: that plan differs, and equals the capped one exactly
  // when the caller passes the cap as PlannerOptions::allowed_speed. So plan() reads the
  // specification's caps, and the caller's.
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(14, 22));
  const lgsst::dynamics::SecondOrderCar car(0.3, {-0.5, 2.0}, {-0.5, 0.5}, {-1.0, 1.0}, {-1.0, 1.0});
  const std::vector<std::string> names{"x", "y", "theta", "v", "steer"};
  const std::string goal = "F[0,40](dist((x,y),(7,10)) <= 0.6)";
  const auto read = lgsst::stl::parse(goal + " & G(v <= 0.88)", names);
  const auto unread = lgsst::stl::parse(goal + " & G(!(v > 0.88))", names);
  lgsst::dynamics::SecondOrderCar::State start;
  start << 7.0, 15.0, 1.5707963, 0.0, 0.0;  // facing north, the goal 5 m south
  lgsst::PlannerOptions o;
  o.unguided_job = false;
  o.max_iterations = 3000;
  o.time_limit = 60 * kSlowdown;
  const auto capped = lgsst::plan(car, ws, start, read, o);
  const auto plain = lgsst::plan(car, ws, start, unread, o);
  o.allowed_speed = {-lgsst::kInf, 0.88};
  const auto passed = lgsst::plan(car, ws, start, unread, o);
  INFO("capped " << capped.robustness << ", plain " << plain.robustness << ", passed " << passed.robustness);
  REQUIRE(capped.trajectory.controls.size() > 1);
  CHECK(passed.trajectory.controls == capped.trajectory.controls);
  CHECK(passed.trajectory.durations == capped.trajectory.durations);
  CHECK(passed.robustness == capped.robustness);
  CHECK_FALSE((plain.trajectory.controls == capped.trajectory.controls &&
               plain.trajectory.durations == capped.trajectory.durations));
  // A bad allowed_speed is refused before planning, naming the option.
  o.allowed_speed = {1.0, -1.0};
  REQUIRE_THROWS_WITH(lgsst::plan(car, ws, start, read, o),
                      Catch::Contains("allowed_speed must be an interval [lo, hi], got [1, -1]"));
}

TEST_CASE("a guided tree turns back at a goal when its car cannot turn inside the band", "[e2e][planner]") {
  // A car whose tightest circle has a radius of 1.46 m (> r_prop = 0.8 m) must drive 11 m east to A
  // and come back west to B, whose window opens after A's closes: its lead path doubles back at A.
  // The paper's band holds no U-turn there; without the room at A (Guidance::goal_turn_room) and
  // the samples drawn in it, 5 seeds x 100,000 iterations never left A (docs/benchmarks.md, "Room
  // to turn at a goal").
  const lgsst::world::Workspace ws(Vec2(0, 0), Vec2(16, 8));
  const lgsst::dynamics::Ackermann car(0.8, {0.0, 1.5}, {-0.5, 0.5});
  // The trajectory is the guided tree of the only order (A then B).
  require_guided_car_plans(car, ws, Eigen::Vector3d(2, 2, 0),
                           "F[0,15](dist((x,y),(13,2)) <= 0.4) & F[18,50](dist((x,y),(3,4)) <= 0.4)", 30000,
                           {0, 1});
}

TEST_CASE("the cancellation hook stops planning early and keeps the best trajectory", "[e2e][planner]") {
  // Experiment 2 with a 60 s limit. The flag is raised from the progress hook, i.e. at a known
  // iteration, so the check is exact and does not depend on how threads are scheduled (valgrind runs
  // one thread at a time): the planner polls the flag every 32 iterations, so it must stop within one
  // poll period of the iteration at which the flag was raised, with a trajectory as complete as at a
  // time limit.
  auto problem = lgsst::io::load_problem(plantest::problem_path("paper-exp2"));
  const lgsst::dynamics::Ackermann car(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering);
  const auto start = lgsst::io::start_state(car, problem);
  const auto formula = lgsst::io::parse_spec(car, problem);
  std::atomic<bool> cancel{false};
  problem.planner.time_limit = 60;
  problem.planner.cancel = &cancel;
  lgsst::PlanHooks hooks;
  hooks.progress_period = 0.01;
  std::uint64_t raised_at = 0;
  hooks.on_progress = [&](const lgsst::ProgressSample& s) {
    if (raised_at == 0 && s.iterations >= 2000) {
      raised_at = s.iterations;
      cancel.store(true);
    }
  };
  const auto r = lgsst::plan(car, problem.workspace, start, formula, problem.planner, hooks);
  REQUIRE(raised_at > 0);
  REQUIRE(r.statistics.iterations >= raised_at);
  REQUIRE(r.statistics.iterations <= raised_at + 32);
  REQUIRE(r.statistics.planning_time < 30);  // not the 60 s limit
  REQUIRE(!r.trajectory.states.empty());
  REQUIRE(r.trajectory.states.size() == r.trajectory.times.size());
  // Raised from another thread, as a library user (or a signal handler) would: plan() returns long
  // before its limit. The bound is loose on purpose: under valgrind the raising thread may wait seconds
  // for its turn.
  cancel.store(false);
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancel.store(true);
  });
  const auto threaded = lgsst::plan(car, problem.workspace, start, formula, problem.planner);
  canceller.join();
  REQUIRE(threaded.statistics.planning_time >= 0.25);
  REQUIRE(threaded.statistics.planning_time < 30);
  REQUIRE(!threaded.trajectory.states.empty());
  // Raised before planning starts: no iteration at all, the start alone is returned.
  const auto early = lgsst::plan(car, problem.workspace, start, formula, problem.planner);
  REQUIRE(early.statistics.iterations == 0);
  REQUIRE(!early.trajectory.states.empty());
  REQUIRE_FALSE(early.satisfied);
}

TEST_CASE("safety conjuncts outside the fragment are honoured", "[e2e][planner]") {
  // Goal behind a forbidden disc: the returned trajectory must satisfy G(!disc) too.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(8, 6));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  lgsst::PlannerOptions o;
  o.time_limit = 10 * kSlowdown;
  o.stop_at_first = true;
  const std::string spec = "F[0,30](dist((x,y),(6,3)) <= 0.3) & G(!(dist((x,y),(3.5,3)) <= 0.6))";
  lgsst::PlanHooks hooks;
  hooks.diagnostics = true;
  const auto r = lgsst::plan(car, ws, Eigen::Vector3d(1, 3, 0), spec, o, hooks);
  REQUIRE(r.satisfied);
  REQUIRE(r.diagnostics->goals.size() == 1);
  REQUIRE(r.diagnostics->keep_out.size() == 1);
  REQUIRE(r.diagnostics->tree_edges.empty());  // only with collect_tree
  REQUIRE(!r.diagnostics->progress.empty());
  // Without the flag a library caller gets no diagnostics (and pays nothing for them).
  REQUIRE_FALSE(lgsst::plan(car, ws, Eigen::Vector3d(1, 3, 0), spec, o).diagnostics.has_value());
  for (const auto& s : r.trajectory.states) REQUIRE(std::hypot(s[0] - 3.5, s[1] - 3) > 0.6);
  // The lead path itself goes around the forbidden disc (it is an obstacle for GeoPlanner).
  REQUIRE(r.diagnostics->lead.has_value());
  for (const auto& sub : r.diagnostics->lead->subpaths())
    for (std::size_t k = 1; k < sub.size(); ++k)
      REQUIRE(lgsst::point_segment_distance(Vec2(3.5, 3), sub[k - 1], sub[k]) > 0.6);
}

TEST_CASE("parallel orders and the robustness cost also give checked, satisfying trajectories",
          "[e2e][planner]") {
  CHECK(plan_and_check("paper-exp3", 4, lgsst::Algorithm::LgSstStl, 10.0, 2).satisfied);
  CHECK(plan_and_check("paper-exp2", 4, lgsst::Algorithm::LgSstStl, 10.0, 1, lgsst::CostMode::Robustness)
            .satisfied);
}

TEST_CASE("anytime: after the first solution the robustness cost keeps improving the margin",
          "[e2e][planner]") {
  auto problem = lgsst::io::load_problem(plantest::problem_path("paper-exp2"));
  problem.planner.cost = lgsst::CostMode::Robustness;
  problem.planner.max_iterations = 150000;
  problem.planner.time_limit = 60 * kSlowdown;
  const lgsst::dynamics::Ackermann car(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering);
  const auto start = lgsst::io::start_state(car, problem);
  const auto formula = lgsst::io::parse_spec(car, problem);
  lgsst::PlanHooks hooks;
  hooks.diagnostics = true;
  const auto r = lgsst::plan(car, problem.workspace, start, formula, problem.planner, hooks);
  REQUIRE(r.satisfied);
  double first = -lgsst::kInf;
  for (const auto& p : r.diagnostics->progress)
    if (p.solved) {
      first = p.best_robustness;
      break;
    }
  INFO("first " << first << " final " << r.robustness);
  REQUIRE(r.robustness >= first);
  REQUIRE(r.robustness > 0.05);
}

TEST_CASE("the second-order car plans experiment 1 with checked, satisfying trajectories", "[e2e][planner]") {
  // Speed and steering are states here (the sampler draws them over their bounds); no model-specific
  // stepper, so the library's per-step RK4 must reproduce the samples to the bit.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const lgsst::dynamics::SecondOrderCar car(0.4, {0.0, 1.5}, {-0.5, 0.5}, {-1.0, 1.0}, {-1.0, 1.0});
  const std::string spec = "F(dist((x,y),(5,4)) <= 0.3) & F(dist((x,y),(10,4)) <= 0.3)";
  const auto formula = lgsst::stl::parse(spec, {"x", "y", "theta", "v", "steer"});
  for (std::uint64_t seed : {1, 2, 3}) {
    lgsst::PlannerOptions o;
    o.seed = seed;
    // Bounded by iterations, not by the clock, so that the verdict does not depend on the machine
    // (this test also runs under valgrind, tens of times slower).
    o.time_limit = 600;
    o.max_iterations = 200000;
    o.stop_at_first = true;
    lgsst::dynamics::SecondOrderCar::State start;
    start << 0.5, 4.0, 0.0, 0.0, 0.0;
    const auto r = lgsst::plan(car, ws, start, formula, o);
    INFO("seed " << seed << ": " << r.notes);
    REQUIRE(r.satisfied);
    auto x = start;
    std::size_t k = 0;
    REQUIRE(r.trajectory.states[0] == start);
    for (std::size_t i = 0; i < r.trajectory.controls.size(); ++i)
      for (int s = 0; s < r.trajectory.durations[i]; ++s) {
        x = lgsst::integrate_step(car, lgsst::IntegrationMethod::Rk4, x, r.trajectory.controls[i], o.step);
        REQUIRE(r.trajectory.states[++k] == x);
        REQUIRE(ws.valid(car.position(x)));
        REQUIRE(x[3] >= 0.0);
        REQUIRE(x[3] <= 1.5);
      }
    REQUIRE(k + 1 == r.trajectory.states.size());
    std::vector<double> flat;
    for (const auto& s : r.trajectory.states) flat.insert(flat.end(), s.data(), s.data() + 5);
    REQUIRE(r.robustness ==
            lgsst::stl::robustness(formula, lgsst::stl::SignalView{r.trajectory.times, flat, 5}));
    REQUIRE(r.robustness >= 0);
  }
}

TEST_CASE("very many unconstrained goals: the order search honours the time limit", "[e2e][planner]") {
  // 14 goals that may be visited in any order: 14! orders, far more than a 1 s budget can enumerate.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(16, 4));
  const lgsst::dynamics::Ackermann car(0.4, {0.0, 1.5}, {-0.5, 0.5});
  std::string spec;
  for (int i = 0; i < 14; ++i)
    spec += std::string(i ? " & " : "") + "F(dist((x,y),(" + std::to_string(i + 1) + ",2)) <= 0.3)";
  lgsst::PlannerOptions o;
  o.time_limit = 1.0 * kSlowdown;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = lgsst::plan(car, ws, Eigen::Vector3d(0.3, 2, 0), spec, o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.notes);
  REQUIRE(took < o.time_limit * 1.05 + 0.2);
  REQUIRE(r.notes.find("stopped at the time limit") != std::string::npos);
}
