// Guidance never hurts (issue 10): LG-SST-STL is a portfolio of the guided orders and plain SST-STL's
// own tree, and it says which conjuncts its task layer left unguided.

#include <cmath>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/planner.hpp>
#include <string>
#include <vector>

#include "catch.hpp"
#include "planner_test_support.hpp"

namespace {

using lgsst::Vec2;

}  // namespace

TEST_CASE("unguided conjuncts: every top-level conjunct that is neither a goal nor a keep-out",
          "[portfolio][stl]") {
  const auto f = lgsst::stl::parse(
      "F[0,10](dist((x,y),(5,5)) <= 0.5) & G(!(x >= 1 & x <= 2 & y >= 1 & y <= 2)) & G[0,10](theta <= 1) & "
      "(x >= 0 | y >= 0)",
      {"x", "y", "theta"});
  const auto unguided = lgsst::stl::guidance(f, 0, 1).unguided;
  REQUIRE(unguided.size() == 2);
  // As the parser prints them, and re-parseable to the same text.
  CHECK(unguided[0] == "G[0,10](theta <= 1)");
  CHECK(unguided[1] == "x >= 0 | y >= 0");
  for (const auto& u : unguided) CHECK(lgsst::stl::parse(u, {"x", "y", "theta"}).to_string() == u);
  CHECK(lgsst::stl::top_level_conjuncts(f).size() == 4);
}

TEST_CASE("time extent of a specification sizes the horizon", "[portfolio][stl]") {
  const std::vector<std::string> names{"x", "y"};
  auto extent = [&](const char* s) { return lgsst::stl::time_extent(lgsst::stl::parse(s, names)); };
  CHECK(extent("x >= 1") == 0.0);
  CHECK(extent("F[0,3](x >= 1) & F[6,20](y >= 2)") == 20.0);
  CHECK(extent("G[0,30](F[0,20](x >= 1)) & G[0,30](F[0,20](y >= 1))") == 50.0);
  CHECK(extent("F[5,25](G[0,3](x >= 1))") == 28.0);
  CHECK(extent("(x >= 1) U[0,40] (y >= 1) & F[0,60](x >= 2)") == 60.0);
  CHECK(extent("F(x >= 1) & G[4,inf](y >= 1)") == 4.0);
  const std::span<const lgsst::TimedGoal> none;
  CHECK(lgsst::planning_horizon(none, {}, 1.0, 50.0) == 50.0);
  CHECK(lgsst::planning_horizon(none, {}, 1.0, 0.0) == 30.0);
}

TEST_CASE("LG-SST-STL finds what SST-STL finds, within a bounded multiple of its iterations",
          "[portfolio][planner]") {
  // The second example, with B written so that no template covers the disjunction (B's box
  // also bounds theta, so it is no region): a reach of A | B before the goal C. The guided order's
  // lead path goes to C alone; the portfolio's unguided job is the very tree plain SST-STL grows, so
  // with one order (weight 1) it has solved by 3 N + one slice iterations if SST-STL solves in N.
  auto problem = lgsst::io::load_problem(plantest::problem_path("issue-disjunction"));
  problem.spec =
      "F[0,20]((x >= 2 & x <= 3 & y >= 7 & y <= 8) | (x >= 7 & x <= 8 & y >= 1 & y <= 2 & theta <= 3)) & "
      "F[15,45](dist((x,y),(8,8)) <= 0.5)";
  REQUIRE(problem.robot.model == "unicycle");
  lgsst::io::visit_model(problem.robot, [&](const auto& robot) {
    const auto start = lgsst::io::start_state(robot, problem);
    const auto formula = lgsst::io::parse_spec(robot, problem);
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      lgsst::PlannerOptions o = problem.planner;
      o.seed = seed;
      o.stop_at_first = true;
      o.time_limit = 120;
      o.max_iterations = 300000;
      o.algorithm = lgsst::Algorithm::SstStl;
      const auto plain = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("seed " << seed << ", SST-STL iterations " << plain.statistics.iterations);
      CHECK(plain.unguided_conjuncts.size() == 1);
      if (!plain.satisfied) continue;  // the claim is about the problems SST-STL solves
      ++solved;
      o.algorithm = lgsst::Algorithm::LgSstStl;
      o.max_iterations = 3 * plain.statistics.iterations + lgsst::detail::kSlice + 64;
      const auto lg = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("LG-SST-STL iterations " << lg.statistics.iterations << ", notes " << lg.notes);
      REQUIRE(lg.satisfied);
      REQUIRE(lg.statistics.candidates == 1);
      REQUIRE(lg.unguided_conjuncts ==
              std::vector<std::string>{formula.to_string(formula.child(formula.root(), 0))});
      if (lg.chosen.empty()) {
        // The unguided job won: it is plain SST-STL's tree, so the same trajectory.
        CHECK(lg.trajectory.controls == plain.trajectory.controls);
        CHECK(lg.trajectory.durations == plain.trajectory.durations);
        CHECK(lg.robustness == plain.robustness);
      }
      // The result file lists the unguided conjunct (FORMATS.md section 4).
      const auto doc = lgsst::io::result_json(robot, lg, problem.name, seed);
      REQUIRE(doc.contains("unguided_conjuncts"));
      CHECK(doc["unguided_conjuncts"].size() == 1);
    }
    REQUIRE(solved >= 2);
  });
}

TEST_CASE("with many orders the unguided job still gets a quarter of the iterations",
          "[portfolio][planner]") {
  // A generated problem (a random sweep's, tests/data): three either-or goals and a box, 117
  // (alternative, order) pairs, while plain SST-STL solves in some 10^5 iterations. Its guided trees
  // solve within 10^4 since they have room to turn at the start (guidance.hpp), so here they are kept
  // from solving on purpose: r_prop = 5 cm, in which no car follows a lead path's corners. The
  // unguided job, last in each round with one slice, used to wait for all 117 slices: 18 times
  // SST-STL's iterations. It now runs out of turn whenever its share after its next slice would stay
  // below a quarter, so LG-SST-STL solves within about 4 U iterations, where U = (2^k - 1) slices is
  // what the unguided job has run when it first reaches N: U < 2 N + 1 slice, so 4 U < 8 N + 4
  // slices (seed 4's N = 21,161, just over one slice, needs U = 3 slices).
  auto problem =
      lgsst::io::load_problem(std::string(LGSST_SOURCE_DIR) + "/tests/data/portfolio-many-orders.json");
  lgsst::io::visit_model(problem.robot, [&](const auto& robot) {
    const auto start = lgsst::io::start_state(robot, problem);
    const auto formula = lgsst::io::parse_spec(robot, problem);
    int solved = 0;
    for (std::uint64_t seed = 3; seed <= 4; ++seed) {
      lgsst::PlannerOptions o = problem.planner;
      o.seed = seed;
      o.time_limit = 600;
      o.max_iterations = 400000;
      o.algorithm = lgsst::Algorithm::SstStl;
      const auto plain = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("seed " << seed << ", SST-STL iterations " << plain.statistics.iterations);
      if (!plain.satisfied) continue;  // the claim is about the problems SST-STL solves
      ++solved;
      o.algorithm = lgsst::Algorithm::LgSstStl;
      o.max_iterations = 8 * plain.statistics.iterations + 4 * lgsst::detail::kSlice;
      o.propagation_radius = 0.05;
      const auto lg = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("LG-SST-STL iterations " << lg.statistics.iterations << ", notes " << lg.notes);
      CHECK(lg.statistics.candidates > 100);
      CHECK(lg.unguided_conjuncts.empty());
      REQUIRE(lg.satisfied);
      CHECK(lg.chosen.empty());  // the unguided job's trajectory
    }
    REQUIRE(solved == 2);
  });
}

TEST_CASE("either-or goals are guided: a job per alternative and order, the winner named",
          "[portfolio][planner]") {
  // The second example as written: F[0,20](A | B) is an either-or goal (task/templates.hpp),
  // so nothing is left unguided and a guided job (one of A or B, then C) solves it.
  auto problem = lgsst::io::load_problem(plantest::problem_path("issue-disjunction"));
  lgsst::io::visit_model(problem.robot, [&](const auto& robot) {
    const auto start = lgsst::io::start_state(robot, problem);
    const auto formula = lgsst::io::parse_spec(robot, problem);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      lgsst::PlannerOptions o = problem.planner;
      o.seed = seed;
      o.stop_at_first = true;
      o.time_limit = 120;
      o.max_iterations = 1000000;
      const auto lg = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("seed " << seed << ", notes " << lg.notes);
      CHECK(lg.unguided_conjuncts.empty());
      CHECK(lg.statistics.candidates >= 2);  // both alternatives have a feasible order
      REQUIRE(lg.satisfied);
      CHECK(lg.chosen.size() == 2);
      CHECK(lg.notes.find("either-or goals: alternative") != std::string::npos);
    }
  });
}

TEST_CASE("the unguided job leaves the paper's experiments alone when their guidance solves early",
          "[portfolio][planner]") {
  // Every conjunct of experiment 2 is guided: the unguided job has the weight of one order and runs
  // last in each round, so a first solution within the first slice is the same with or without it.
  auto problem = lgsst::io::load_problem(plantest::problem_path("paper-exp2"));
  lgsst::io::visit_model(problem.robot, [&](const auto& robot) {
    const auto start = lgsst::io::start_state(robot, problem);
    const auto formula = lgsst::io::parse_spec(robot, problem);
    lgsst::PlannerOptions o = problem.planner;
    o.stop_at_first = true;
    o.time_limit = 120;
    o.max_iterations = 400000;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      o.seed = seed;
      o.unguided_job = false;
      const auto without = lgsst::plan(robot, problem.workspace, start, formula, o);
      o.unguided_job = true;
      const auto with = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("seed " << seed << ": " << without.statistics.iterations << " vs " << with.statistics.iterations);
      REQUIRE(without.satisfied);
      REQUIRE(with.satisfied);
      CHECK(with.unguided_conjuncts.empty());
      const auto doc = lgsst::io::result_json(robot, with, problem.name, seed);
      CHECK(!doc.contains("unguided_conjuncts"));
      if (without.statistics.iterations <= lgsst::detail::kSlice) {
        CHECK(with.statistics.iterations == without.statistics.iterations);
        CHECK(with.trajectory.controls == without.trajectory.controls);
      }
    }
  });
}

namespace {

// Independent unicycle integration: the exact arc of a constant (v, w) control (not the library's RK4).
using plantest::unicycle_arcs;

bool in_box(const Eigen::Vector3d& p, double x0, double x1, double y0, double y1) {
  return p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1;
}

}  // namespace

TEST_CASE("templates end to end: keep-out and key-door problems re-integrate and re-evaluate",
          "[portfolio][planner][e2e]") {
  // Short budgets, stop at the first solution; each trajectory is re-integrated independently and
  // checked by hand against its specification, and its offline robustness recomputed.
  for (const char* name : {"issue-keepout", "issue-key-door"}) {
    auto problem = lgsst::io::load_problem(plantest::problem_path(name));
    const lgsst::dynamics::Unicycle robot(problem.robot.speed, problem.robot.turn_rate);
    const auto start = lgsst::io::start_state(robot, problem);
    const auto formula = lgsst::io::parse_spec(robot, problem);
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      lgsst::PlannerOptions o = problem.planner;
      o.seed = seed;
      o.stop_at_first = true;
      o.time_limit = 60;
      o.max_iterations = 400000;
      const auto r = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO(name << " seed " << seed << ": " << r.notes);
      CHECK(r.unguided_conjuncts.empty());
      if (!r.satisfied) continue;
      ++solved;
      std::vector<Eigen::Vector2d> u;
      for (const auto& c : r.trajectory.controls) u.emplace_back(c[0], c[1]);
      const auto x = unicycle_arcs(start, u, r.trajectory.durations, o.step);
      REQUIRE(x.size() == r.trajectory.states.size());
      for (std::size_t k = 0; k < x.size(); ++k) {
        REQUIRE((x[k].head<2>() - r.trajectory.states[k].head<2>()).norm() < 1e-4);
        REQUIRE(problem.workspace.valid(Vec2(x[k][0], x[k][1])));
      }
      std::vector<double> flat;
      for (const auto& s : r.trajectory.states) flat.insert(flat.end(), s.data(), s.data() + 3);
      REQUIRE(r.robustness ==
              lgsst::stl::robustness(formula, lgsst::stl::SignalView{r.trajectory.times, flat, 3}));
      // By hand, on the independent samples.
      bool goal = false, door_before_key = false, key = false;
      for (std::size_t k = 0; k < x.size(); ++k) {
        const double t = r.trajectory.times[k];
        if (std::string(name) == "issue-keepout") {
          if (t <= 12) REQUIRE(!in_box(x[k], 4 - 1e-3, 6 + 1e-3, 3 - 1e-3, 7 + 1e-3));
          goal = goal || (t <= 12 && in_box(x[k], 8 + 1e-3, 9 - 1e-3, 4.5 + 1e-3, 5.5 - 1e-3));
        } else {
          key = key || (t <= 40 && std::hypot(x[k][0] - 2, x[k][1] - 8.5) < 0.5 - 1e-3);
          if (!key) door_before_key = door_before_key || in_box(x[k], 4.8, 5.2, 4, 6);
          goal = goal || (t <= 60 && std::hypot(x[k][0] - 8.5, x[k][1] - 5) < 0.5 - 1e-3);
        }
      }
      CHECK(goal);
      if (std::string(name) == "issue-key-door") {
        CHECK(key);
        CHECK(!door_before_key);
      }
    }
    INFO(name);
    CHECK(solved >= 3);
  }
}

namespace {

// Reach-and-stay (F G) and bounded recurrence (G F) are outside the monitor's exact fragment: the
// tree cannot decide them incrementally. Candidate nodes (every goal of the templates met) are
// decided by the offline robustness while planning, so stop_at_first stops at a first solution, whose
// time is reported, instead of running to the limit; the monitor's value of the winner is then the
// offline value of its re-integrated trajectory, bit for bit. Checked by hand on the samples. Bounded
// by iterations, not by the clock, so the verdicts do not depend on the machine.
void check_nested_decided_online(const char* name, bool unicycle) {
  auto problem = lgsst::io::load_problem(plantest::problem_path(name));
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    lgsst::PlannerOptions o = problem.planner;
    o.seed = seed;
    o.stop_at_first = true;
    o.time_limit = 600;
    o.max_iterations = 2000000;
    auto run = [&](const auto& robot) {
      const auto start = lgsst::io::start_state(robot, problem);
      const auto formula = lgsst::io::parse_spec(robot, problem);
      return lgsst::plan(robot, problem.workspace, start, formula, o);
    };
    auto check = [&](const auto& r) {
      INFO(name << " seed " << seed << ": " << r.notes);
      if (!r.satisfied) return;
      ++solved;
      REQUIRE(r.statistics.time_to_first_solution >= 0);
      REQUIRE(r.statistics.iterations < o.max_iterations);  // stopped at the first solution
      REQUIRE(r.monitor_robustness == r.robustness);
      const auto& t = r.trajectory.times;
      const auto& x = r.trajectory.states;
      if (std::string(name) == "issue-reach-stay") {
        // F[5,25](G[0,3](box [6,8]^2)): some sample time s in [5,25] whose next 3 s stay in the box.
        bool found = false;
        for (std::size_t j = 0; j < t.size() && !found; ++j) {
          if (t[j] < 5 || t[j] > 25) continue;
          bool stays = true;
          for (std::size_t k = j; k < t.size() && t[k] - t[j] <= 3; ++k)
            stays = stays && x[k][0] >= 6 && x[k][0] <= 8 && x[k][1] >= 6 && x[k][1] <= 8;
          found = stays;
        }
        CHECK(found);
      } else {
        // G[0,30](F[0,20](disc)) for both discs: every sample time s in [0,30] sees a visit in [s, s+20].
        for (const auto& [cx, cy] : {std::pair{3.0, 7.0}, std::pair{7.0, 3.0}}) {
          for (std::size_t j = 0; j < t.size() && t[j] <= 30; ++j) {
            bool visit = false;
            for (std::size_t k = j; k < t.size() && t[k] - t[j] <= 20; ++k)
              visit = visit || std::hypot(x[k][0] - cx, x[k][1] - cy) <= 0.6;
            CHECK(visit);
          }
        }
      }
    };
    if (unicycle)
      check(run(lgsst::dynamics::Unicycle(problem.robot.speed, problem.robot.turn_rate)));
    else
      check(run(
          lgsst::dynamics::Ackermann(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering)));
  }
  INFO(name);
  CHECK(solved == 3);
}

}  // namespace

TEST_CASE("reach-and-stay is decided online by the offline check of candidate nodes",
          "[portfolio][planner][e2e]") {
  check_nested_decided_online("issue-reach-stay", false);
}

// Some hundred thousand iterations per seed: not run under valgrind (.ci/run skips [slow]).
TEST_CASE("bounded recurrence is decided online by the offline check of candidate nodes",
          "[portfolio][planner][e2e][slow]") {
  check_nested_decided_online("issue-recurrence", true);
}
