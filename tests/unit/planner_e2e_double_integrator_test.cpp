// End-to-end: the paper's three experiments with the double integrator (examples/problems/
// paper-exp{1,2,3}-di.json, starting at rest). Every returned trajectory is re-integrated here with the
// closed-form solution of each edge (not the library's step-by-step integrator), checked sample by sample
// for bounds and collisions, and its robustness recomputed offline and by a hand-written evaluator.

#include <algorithm>
#include <array>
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
using lgsst::dynamics::DoubleIntegrator;
using State = DoubleIntegrator::State;

using plantest::closed_form;

}  // namespace

TEST_CASE(
    "LG-SST-STL plans the paper's experiments with the double integrator, re-checked by the closed form",
    "[e2e][planner][double-integrator]") {
  for (const std::string name : {"paper-exp1-di", "paper-exp2-di", "paper-exp3-di"}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      auto problem = lgsst::io::load_problem(plantest::problem_path(name));
      REQUIRE(problem.robot.model == "double-integrator");
      REQUIRE(problem.planner.integration == lgsst::IntegrationMethod::Exact);
      problem.planner.seed = seed;
      problem.planner.stop_at_first = true;
      problem.planner.time_limit = 60;  // first solutions take < 0.5 s; generous for valgrind and ASan
      const DoubleIntegrator di(problem.robot.velocity, problem.robot.acceleration);
      const auto start = lgsst::io::start_state(di, problem);
      REQUIRE(start[2] == 0.0);  // starts at rest
      REQUIRE(start[3] == 0.0);
      const auto formula = lgsst::io::parse_spec(di, problem);
      const auto r = lgsst::plan(di, problem.workspace, start, formula, problem.planner);
      INFO(name << " seed " << seed << " robustness " << r.robustness);
      CHECK(r.satisfied);
      REQUIRE(r.trajectory.integration == lgsst::IntegrationMethod::Exact);
      for (const auto& u : r.trajectory.controls)
        for (int i = 0; i < 2; ++i) {
          REQUIRE(u[i] >= problem.robot.acceleration[0]);
          REQUIRE(u[i] <= problem.robot.acceleration[1]);
        }
      for (int d : r.trajectory.durations) {
        REQUIRE(d >= problem.planner.min_steps);
        REQUIRE(d <= problem.planner.max_steps);
      }
      const auto xs = closed_form(start, r.trajectory.controls, r.trajectory.durations, problem.planner.step,
                                  problem.robot.velocity);
      REQUIRE(xs.size() == r.trajectory.states.size());
      std::vector<double> t(xs.size());
      for (std::size_t k = 0; k < xs.size(); ++k) {
        t[k] = static_cast<double>(k) * problem.planner.step;
        REQUIRE(r.trajectory.times[k] == Approx(t[k]).margin(1e-12));
        REQUIRE((xs[k] - r.trajectory.states[k]).cwiseAbs().maxCoeff() < 1e-9);
        REQUIRE(xs[k][2] >= problem.robot.velocity[0]);
        REQUIRE(xs[k][3] <= problem.robot.velocity[1]);
        const Vec2 p(xs[k][0], xs[k][1]);
        REQUIRE(problem.workspace.in_bounds(p));
        REQUIRE(problem.workspace.valid(p));
      }
      std::vector<double> flat;
      for (const auto& x : xs) flat.insert(flat.end(), x.data(), x.data() + 4);
      const double offline = lgsst::stl::robustness(formula, lgsst::stl::SignalView{t, flat, 4});
      REQUIRE(offline ==
              Approx(plantest::fragment_robustness(plantest::paper_goals(name), t, xs)).margin(1e-9));
      REQUIRE(r.robustness == Approx(offline).margin(1e-9));
      REQUIRE(r.monitor_robustness == Approx(offline).margin(1e-9));
      REQUIRE(r.satisfied == (r.robustness >= 0));
      // The result file names the exact integration and the state names.
      const auto doc = lgsst::io::result_json(di, r, problem.name, seed);
      REQUIRE(doc["integration"]["method"] == "exact");
      REQUIRE(doc["trajectory"]["names"] == nlohmann::json::array({"t", "x", "y", "vx", "vy"}));
      REQUIRE(doc["control_names"] == nlohmann::json::array({"ax", "ay"}));
    }
  }
}

TEST_CASE("a NaN predicate gives a defined robustness in the result file", "[e2e][planner][nan]") {
  // sqrt(x - 5) is NaN left of x = 5, where the robot starts: the predicate is -inf there, never NaN.
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8));
  const DoubleIntegrator di({-1.5, 1.5}, {-1.0, 1.0});
  lgsst::PlannerOptions o;
  o.max_iterations = 3000;
  o.time_limit = 60;
  const auto r = lgsst::plan(di, ws, State(0.5, 4, 0, 0), "G[0,1](sqrt(x - 5) >= 0) | F[0,10](x >= 3)", o);
  REQUIRE_FALSE(std::isnan(r.robustness));
  REQUIRE_FALSE(std::isnan(r.monitor_robustness));
  const auto doc = lgsst::io::result_json(di, r, "nan", 1);
  REQUIRE(doc["robustness"].is_number());
  const auto g = lgsst::plan(di, ws, State(0.5, 4, 0, 0), "G[0,1](sqrt(x - 5) >= 0)", o);
  REQUIRE(g.robustness == -lgsst::kInf);
  REQUIRE(lgsst::io::result_json(di, g, "nan", 1)["robustness"] == "-inf");
}
