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
#include "lgsst/dynamics/integration_method.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/planner/options.hpp"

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

/// The returned trajectory: piecewise-constant controls and every integration sample re-integrated
/// from them (the very signal whose robustness PlanResult reports).
template <Dynamics D>
struct Trajectory {
  IntegrationMethod integration = IntegrationMethod::Rk4;
  double step = 0.05;
  std::vector<typename D::Control> controls;
  std::vector<int> durations;             ///< steps of each control
  std::vector<double> times;              ///< t of every sample (t_k = k step)
  std::vector<typename D::State> states;  ///< state after every integration step, starting with the start
};

/// How the trajectory was found.
struct PlanStatistics {
  double time_to_first_solution = -1;  ///< seconds, -1 if none
  double planning_time = 0;            ///< seconds
  std::uint64_t iterations = 0;        ///< over every order tried
  /// Seconds spent growing trees (SstStats::run_time summed over every job; CPU-seconds with threads):
  /// planning_time less the lead paths, CandidatePlans and the final checks. iterations / tree_time is
  /// the trees' own iteration rate (docs/algorithm.md, "What one iteration is").
  double tree_time = 0;
  std::size_t tree_states = 0;     ///< nodes in the trees at the end, over every order tried
  std::size_t candidates = 0;      ///< candidate orders (after pruning)
  std::size_t tried = 0;           ///< orders whose tree was grown
  std::size_t bytes_per_node = 0;  ///< of the winning tree's node arrays
};

/// Data for pictures and benchmark logs, filled only when PlanHooks::diagnostics is set.
struct PlanDiagnostics {
  std::vector<TimedGoal> goals;          ///< the fragment's goals
  std::vector<std::string> goal_labels;  ///< what each goal is (TaskWorld::goal_labels)
  std::vector<Region> keep_out;          ///< regions of the spec's G(!region) conjuncts
  /// Keep-outs for a while only, as the lead path sees them: time-varying keep-outs ("during [a,b]")
  /// and precedence doors ("door until G<k>"), with what each is (timed_labels, same order).
  std::vector<Region> timed_keep_out;
  std::vector<std::string> timed_labels;
  /// Stay-within regions `G[a,b] R` (clipped to the workspace), with when each holds ("stay in [a,b]").
  std::vector<Region> stay_within;
  std::vector<std::string> stay_labels;
  std::optional<geometric::LeadPath> lead;        ///< the chosen order's lead path
  std::vector<std::pair<Vec2, Vec2>> tree_edges;  ///< the winning tree's edges, when PlanHooks::collect_tree
  std::vector<ProgressSample> progress;  ///< every PlanHooks::progress_period seconds, and at the end
};

/// What plan() returns (split as ruckig does): the verdict, the trajectory (always, satisfying or
/// the best found), the statistics, and the diagnostics only when asked for.
template <Dynamics D>
struct PlanResult {
  bool satisfied = false;             ///< robustness >= 0
  double robustness = -kInf;          ///< offline robustness (docs/formats.md section 2) of the trajectory
  double monitor_robustness = -kInf;  ///< what the planner's incremental monitor said (equal when exact)
  double cost = kInf;                 ///< the planner's cost of the returned trajectory
  Algorithm algorithm = Algorithm::LgSstStl;
  std::vector<int> chosen;  ///< goal indices of the winning order (empty: sst-stl, or the unguided job won)
  std::string notes;        ///< why orders were pruned, fallbacks taken
  std::vector<std::string> unguided_conjuncts;  ///< top-level conjuncts the task layer could not guide
  Trajectory<D> trajectory;
  PlanStatistics statistics;
  std::optional<PlanDiagnostics> diagnostics;  ///< only with PlanHooks::diagnostics
};

/// Optional observers of plan().
struct PlanHooks {
  std::function<void(const ProgressSample&)> on_progress;  ///< called about every progress_period
  double progress_period = 0.05;
  bool diagnostics = false;   ///< fill PlanResult::diagnostics (goals, keep-out regions, lead, progress)
  bool collect_tree = false;  ///< also fill PlanDiagnostics::tree_edges (implies diagnostics)
};

}  // namespace lgsst
