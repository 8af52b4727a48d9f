// Guidance never hurts (issue 10): LG-SST-STL is a portfolio of the guided orders and plain SST-STL's
// own tree, and it says which conjuncts its task layer left unguided.

#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/planner.hpp>
#include <string>
#include <vector>

#include "catch.hpp"

namespace {

std::string problem_path(const std::string& name) {
  return std::string(LGSST_SOURCE_DIR) + "/examples/problems/" + name + ".json";
}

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
  // The second example: a reach of A | B (not a template of the paper's fragment) before
  // the goal C. The guided order's lead path goes to C alone; the portfolio's unguided job is the
  // very tree plain SST-STL grows, so with one order (weight 1) it has solved by 3 N + one slice
  // iterations if SST-STL solves in N.
  auto problem = lgsst::io::load_problem(problem_path("issue-disjunction"));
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
      INFO("seed " << seed << ", SST-STL iterations " << plain.iterations);
      CHECK(plain.unguided_conjuncts.size() == 1);
      if (!plain.satisfied) continue;  // the claim is about the problems SST-STL solves
      ++solved;
      o.algorithm = lgsst::Algorithm::LgSstStl;
      o.max_iterations = 3 * plain.iterations + lgsst::detail::kSlice + 64;
      const auto lg = lgsst::plan(robot, problem.workspace, start, formula, o);
      INFO("LG-SST-STL iterations " << lg.iterations << ", notes " << lg.notes);
      REQUIRE(lg.satisfied);
      REQUIRE(lg.candidates == 1);
      REQUIRE(lg.unguided_conjuncts ==
              std::vector<std::string>{formula.to_string(formula.child(formula.root(), 0))});
      if (lg.chosen.empty()) {
        // The unguided job won: it is plain SST-STL's tree, so the same trajectory.
        CHECK(lg.controls == plain.controls);
        CHECK(lg.durations == plain.durations);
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

TEST_CASE("the unguided job leaves the paper's experiments alone when their guidance solves early",
          "[portfolio][planner]") {
  // Every conjunct of experiment 2 is guided: the unguided job has the weight of one order and runs
  // last in each round, so a first solution within the first slice is the same with or without it.
  auto problem = lgsst::io::load_problem(problem_path("paper-exp2"));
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
      INFO("seed " << seed << ": " << without.iterations << " vs " << with.iterations);
      REQUIRE(without.satisfied);
      REQUIRE(with.satisfied);
      CHECK(with.unguided_conjuncts.empty());
      const auto doc = lgsst::io::result_json(robot, with, problem.name, seed);
      CHECK(!doc.contains("unguided_conjuncts"));
      if (without.iterations <= lgsst::detail::kSlice) {
        CHECK(with.iterations == without.iterations);
        CHECK(with.controls == without.controls);
      }
    }
  });
}
