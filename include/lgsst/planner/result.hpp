#pragma once
/// \file What plan() returns (PlanResult), its progress samples and its optional observers (PlanHooks).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/planner/options.hpp"
#include "lgsst/task/candidate_plans.hpp"

namespace lgsst {

/// One point of the planner's progress over time (benchmark logs sample it every 0.05 s).
struct ProgressSample {
  double time = 0;  ///< seconds since the start of plan()
  double best_cost = kInf;
  double best_robustness = -kInf;
  std::size_t tree_states = 0;
  std::uint64_t iterations = 0;
  bool solved = false;
};

/// What plan() returns: the trajectory (always, satisfying or the best found) and how it was found.
template <Dynamics D>
struct PlanResult {
  using State = typename D::State;
  using Control = typename D::Control;

  bool satisfied = false;              ///< robustness >= 0
  double robustness = -kInf;           ///< offline robustness (FORMATS.md section 2) of `states`
  double monitor_robustness = -kInf;   ///< what the planner's incremental monitor said (equal when exact)
  double cost = kInf;                  ///< the planner's cost of the returned trajectory
  double time_to_first_solution = -1;  ///< seconds, -1 if none
  double planning_time = 0;            ///< seconds
  std::uint64_t iterations = 0;        ///< over every order tried
  std::size_t tree_states = 0;         ///< nodes in the trees at the end, over every order tried
  std::size_t candidates = 0;          ///< candidate orders (after pruning)
  std::size_t tried = 0;               ///< orders whose tree was grown
  std::vector<int> chosen;             ///< goal indices of the winning order (empty for sst-stl)
  Algorithm algorithm = Algorithm::LgSstStl;
  IntegrationMethod integration = IntegrationMethod::Rk4;
  double step = 0.05;
  std::vector<Control> controls;
  std::vector<int> durations;               ///< steps of each control
  std::vector<double> times;                ///< t of every sample (t_k = k step)
  std::vector<State> states;                ///< state after every integration step, starting with the start
  std::vector<TimedGoal> goals;             ///< the fragment's goals (for pictures)
  std::vector<Region> keep_out;             ///< regions of the spec's G(!region) conjuncts (for pictures)
  std::optional<geometric::LeadPath> lead;  ///< the chosen order's lead path
  std::vector<std::pair<Vec2, Vec2>> tree_edges;  ///< filled when PlanHooks::collect_tree
  std::vector<ProgressSample> progress;           ///< every PlanHooks::progress_period seconds
  std::string notes;                              ///< why orders were pruned, fallbacks taken
  task::CandidatePlans plans;                     ///< the task layer's answer
  std::size_t bytes_per_node = 0;
};

/// Optional observers of plan().
struct PlanHooks {
  std::function<void(const ProgressSample&)> on_progress;  ///< called about every progress_period
  double progress_period = 0.05;
  bool collect_tree = false;  ///< fill PlanResult::tree_edges (for pictures)
};

}  // namespace lgsst
