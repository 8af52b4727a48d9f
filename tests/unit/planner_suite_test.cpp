// The whole problem suite (every examples/problems/*.json: the paper's experiments, the issue and
// template problems, the combined ones, the maps), planned with a fixed seed and an iteration budget
// (one thread: the same result on every machine), and every result re-checked independently of the
// planner's bookkeeping: the controls re-integrated here (RK4 by hand for the car, exact arcs for
// the unicycle, the closed form for the double integrator), every sample tested against the
// workspace, and the robustness of the whole original specification recomputed by the offline
// evaluator on those samples.
//
// Tagged [suite], not [e2e]: CI runs [e2e] under valgrind, and this is about 30 plans.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/planner.hpp>
#include <string>
#include <vector>

#include "catch.hpp"
#include "planner_test_support.hpp"

namespace {

using lgsst::Vec2;

std::vector<std::string> suite_problems() {
  std::vector<std::string> names;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(LGSST_SOURCE_DIR) + "/examples/problems"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The samples of the result's controls by an integrator of this file (per model), as rows of
/// (x, y, other state components...).
template <class Result>
std::vector<Eigen::VectorXd> independent_samples(const lgsst::io::Problem& problem,
                                                 const Eigen::VectorXd& start, const Result& r) {
  const auto& c = r.trajectory.controls;
  const auto& d = r.trajectory.durations;
  const double h = problem.planner.step;
  std::vector<Eigen::VectorXd> out;
  if (problem.robot.model == "ackermann" || problem.robot.model == "unicycle") {
    std::vector<Eigen::Vector2d> u;
    for (const auto& x : c) u.emplace_back(x[0], x[1]);
    const Eigen::Vector3d s(start[0], start[1], start[2]);
    const auto xs = problem.robot.model == "ackermann"
                        ? plantest::reintegrate(s, u, d, h, problem.robot.wheelbase)
                        : plantest::unicycle_arcs(s, u, d, h);
    for (const auto& x : xs) out.emplace_back(x);
  } else if (problem.robot.model == "double-integrator") {
    std::vector<Eigen::Vector2d> u;
    for (const auto& x : c) u.emplace_back(x[0], x[1]);
    const Eigen::Vector4d s(start[0], start[1], start[2], start[3]);
    for (const auto& x : plantest::closed_form(s, u, d, h, problem.robot.velocity)) out.emplace_back(x);
  }
  return out;
}

}  // namespace

TEST_CASE("the problem suite: every problem solved, re-integrated and re-evaluated independently",
          "[suite][planner]") {
  const auto names = suite_problems();
  REQUIRE(names.size() >= 33);
  for (const auto& name : names) {
    auto problem = lgsst::io::load_problem(plantest::problem_path(name));
    problem.planner.seed = 1;
    problem.planner.threads = 1;
    problem.planner.stop_at_first = true;
    problem.planner.max_iterations = 2000000;
    problem.planner.time_limit = 600;  // the iteration budget decides, not the clock
    lgsst::io::visit_model(problem.robot, [&](const auto& model) {
      const auto start = lgsst::io::start_state(model, problem);
      const auto formula = lgsst::io::parse_spec(model, problem);
      const auto r = lgsst::plan(model, problem.workspace, start, formula, problem.planner);
      INFO(name << ": " << problem.robot.model << ", robustness " << r.robustness << ", "
                << r.statistics.iterations << " iterations; notes: " << r.notes);
      CHECK(r.satisfied);
      REQUIRE(r.trajectory.states.size() == r.trajectory.times.size());
      const int n = static_cast<int>(start.size());
      Eigen::VectorXd s(n);
      for (int i = 0; i < n; ++i) s[i] = start[i];
      const auto xs = independent_samples(problem, s, r);
      REQUIRE(xs.size() == r.trajectory.states.size());
      // The unicycle's exact arcs and the library's integration agree to 1e-4 m; the others exactly.
      const double tol = problem.robot.model == "unicycle" ? 1e-4 : 1e-9;
      std::vector<double> t(xs.size()), flat;
      for (std::size_t k = 0; k < xs.size(); ++k) {
        t[k] = static_cast<double>(k) * problem.planner.step;
        REQUIRE(r.trajectory.times[k] == Approx(t[k]).margin(1e-12));
        const Vec2 p(xs[k][0], xs[k][1]);
        REQUIRE((p - Vec2(r.trajectory.states[k][0], r.trajectory.states[k][1])).norm() < tol);
        REQUIRE(problem.workspace.in_bounds(p));
        REQUIRE(problem.workspace.valid(p));
        for (int i = 0; i < n; ++i) flat.push_back(i < 2 ? xs[k][i] : r.trajectory.states[k][i]);
      }
      const double offline =
          lgsst::stl::robustness(formula, lgsst::stl::SignalView{t, flat, static_cast<std::size_t>(n)});
      REQUIRE(r.robustness == Approx(offline).margin(tol));
      REQUIRE(r.satisfied == (r.robustness >= 0));
    });
  }
}
