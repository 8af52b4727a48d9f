#pragma once
/// \file Algorithm 1 of the paper: the high-level planner. CandidatePlans (Alg. 2) gives the visiting
/// orders, GeoPlanner (Alg. 3) a lead path for each, LG-SST-STL (Alg. 4) a trajectory; the first
/// satisfying order wins. Each step is a function of its own: the task (planner/task_world.hpp),
/// the search over orders (planner/order_search.hpp: deterministic slices, threads, anytime), the
/// re-check of the returned trajectory (below).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"
#include "lgsst/kinodynamic/layered_sst.hpp"
#include "lgsst/planner/options.hpp"
#include "lgsst/planner/order_search.hpp"
#include "lgsst/planner/result.hpp"
#include "lgsst/planner/task_world.hpp"
#include "lgsst/stl/stl.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst {

namespace detail {

/// The options of one tree: the planner's SST options (the base of PlannerOptions) with the run's
/// horizon; the high-level planner enforces max_iterations over all trees itself.
inline kinodynamic::SstOptions sst_options(const PlannerOptions& o, double horizon) {
  kinodynamic::SstOptions s = o;  // the base part, on purpose
  s.horizon = horizon;
  s.max_iterations = 0;
  return s;
}

/// Fills `result` from the chosen job and the search's counters (no trajectory yet: see recheck()).
template <Dynamics D, class Indexes>
void report(const OrderSearch<D, Indexes>& search, int chosen, std::span<const task::CandidateOrder> orders,
            const PlanHooks& hooks, PlanResult<D>& result) {
  PlanStatistics& stats = result.statistics;
  for (const auto& j : search.jobs()) {
    if (j.failed) result.notes += "order " + std::to_string(j.order) + ": " + j.failure + ". ";
    if (!j.planner) continue;
    if (j.order >= 0) ++stats.tried;
    const auto st = j.planner->stats();
    stats.iterations += st.iterations;
    stats.tree_states += st.tree_states;
    stats.tree_time += st.run_time;
  }
  if (chosen < 0) return;
  const auto& job = search.jobs()[static_cast<std::size_t>(chosen)];
  const auto seq = job.planner->best();
  result.trajectory.controls = seq.controls;
  result.trajectory.durations = seq.durations;
  result.cost = seq.cost;
  result.monitor_robustness = seq.robustness;
  if (job.order >= 0) result.chosen = orders[static_cast<std::size_t>(job.order)].order;
  if (!orders.empty() && job.order < 0 && search.solved())
    result.notes += "found by the portfolio's unguided SST-STL job. ";
  stats.bytes_per_node = job.planner->bytes_per_node();
  stats.time_to_first_solution = search.first_solution_time();
  if (!result.diagnostics) return;
  if (job.lead) result.diagnostics->lead = *job.lead;
  if (hooks.collect_tree) job.planner->edges(result.diagnostics->tree_edges);
}

/// Index of the job whose best trajectory has the highest offline robustness (re-integrated from its
/// controls), -1 if no job has a planner. For formulas the incremental monitor decides only at the
/// end (nested temporal operators: reach-and-stay, recurrence), so a satisfying trajectory in any
/// job is found, whichever job's tree holds it.
template <Dynamics D, class Indexes>
int best_offline(const D& dynamics, const PlannerOptions& options, const typename D::State& x0,
                 const stl::Formula& spec, const OrderSearch<D, Indexes>& search) {
  int chosen = -1;
  double best = -kInf;
  kinodynamic::Resimulation<D> buf;
  const auto& jobs = search.jobs();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!jobs[i].planner) continue;
    const auto seq = jobs[i].planner->best();
    const double rho = kinodynamic::resimulated_robustness(dynamics, options.integration, options.step, x0,
                                                           std::span<const typename D::Control>(seq.controls),
                                                           std::span<const int>(seq.durations), spec, buf);
    if (chosen < 0 || rho > best) {
      chosen = static_cast<int>(i);
      best = rho;
    }
  }
  return chosen;
}

/// The reported trajectory is re-integrated from the controls (none: the start alone) and its
/// robustness recomputed offline: the result never relies on the tree's bookkeeping.
template <Dynamics D>
void recheck(const D& dynamics, const stl::Formula& spec, const PlannerOptions& options,
             const typename D::State& x0, PlanResult<D>& result) {
  Trajectory<D>& tr = result.trajectory;
  kinodynamic::Resimulation<D> buf;
  result.robustness = kinodynamic::resimulated_robustness(dynamics, options.integration, options.step, x0,
                                                          std::span<const typename D::Control>(tr.controls),
                                                          std::span<const int>(tr.durations), spec, buf);
  tr.times = std::move(buf.times);
  tr.states = std::move(buf.states);
  result.satisfied = result.robustness >= 0;
}

}  // namespace detail

namespace detail {

/// The result before planning: what was asked for (algorithm, integration, step).
template <Dynamics D>
PlanResult<D> empty_result(const D& dynamics, const PlannerOptions& options) {
  PlanResult<D> result;
  result.algorithm = options.algorithm;
  result.trajectory.integration =
      integration_method_for(dynamics, options.integration);  // "exact" for some models
  result.trajectory.step = options.step;
  return result;
}

/// What pictures show of the task for alternative `alt` (TaskWorld::goals_of): its goals, the other
/// regions of either-or goals and the other branches' goals ("or"), and its branch's keep-outs,
/// keep-outs for a while and stay-within regions.
inline void draw_task(const TaskWorld& task, std::size_t alt, PlanDiagnostics& d) {
  const TaskWorld& branch = *task.branch_of(alt).first;
  auto drawn = picture_goals(task, alt);
  d.goals = std::move(drawn.first);
  d.goal_labels = std::move(drawn.second);
  d.keep_out = branch.keep_out;
  auto timed = picture_timed_keep_outs(branch);
  d.timed_keep_out = std::move(timed.first);
  d.timed_labels = std::move(timed.second);
  auto stay = picture_stay_within(branch);
  d.stay_within = std::move(stay.first);
  d.stay_labels = std::move(stay.second);
}

/// Alg. 2 as plan() uses it: the candidate orders (their search gets a tenth of the time limit),
/// whether they guide the trees (LG-SST-STL with at least one order), and the planning horizon.
struct OrderPlan {
  OrderChoice choice;
  double horizon = 0;
  bool guided = false;
  /// The orders the trees follow; empty = one unguided job (SST-STL).
  std::span<const task::CandidateOrder> orders() const {
    return guided ? std::span<const task::CandidateOrder>(choice.orders)
                  : std::span<const task::CandidateOrder>();
  }
};

template <Dynamics D>
OrderPlan order_plan(const D& dynamics, const TaskWorld& task, const Vec2& p0, const stl::Formula& spec,
                     const PlannerOptions& options, std::chrono::steady_clock::time_point t0,
                     std::string& notes) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(0.1 * options.time_limit));
  OrderPlan p;
  p.choice = candidate_orders(task, p0, dynamics.max_speed(), deadline);
  notes += p.choice.notes;
  p.horizon = options.horizon > 0 ? options.horizon
                                  : planning_horizon(task.goals, p.choice.orders, dynamics.max_speed(),
                                                     stl::time_extent(spec));
  p.guided = options.algorithm == Algorithm::LgSstStl && !p.choice.orders.empty();
  if (options.algorithm == Algorithm::LgSstStl && task.goals.empty())
    notes += "the specification has no goals of the paper's fragment: planning without a lead path. ";
  return p;
}

}  // namespace detail

/// Algorithm 1. Plans a trajectory of `dynamics` from `start` in `workspace` satisfying `spec`.
/// Throws lgsst::Error on bad input (invalid start, bad options); a specification that cannot be
/// satisfied is not an error: the result says `satisfied = false` and holds the best trajectory.
/// `Indexes` picks the SST trees' neighbour indexes (spatial::UseGrid, or spatial::UseKdTree: the
/// same decisions, slower; for benchmarks).
template <Dynamics D, class Indexes = spatial::UseGrid>
PlanResult<D> plan(const D& dynamics, const world::Workspace& workspace, const typename D::State& start,
                   const stl::Formula& spec, const PlannerOptions& options, const PlanHooks& hooks = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  options.validate();
  const typename D::State x0 = detail::checked_start(dynamics, workspace, start);
  const Vec2 p0 = dynamics.position(x0);
  PlanResult<D> result = detail::empty_result(dynamics, options);
  const stl::Monitor monitor(spec);

  // The task: goals of the fragment, keep-out regions, the lead path's world.
  const TaskWorld task = compile_task(dynamics, workspace, spec, p0);
  result.unguided_conjuncts = task.unguided;
  if (hooks.diagnostics || hooks.collect_tree) {
    result.diagnostics = PlanDiagnostics{};
    detail::draw_task(task, 0, *result.diagnostics);
  }
  // Alg. 2: candidate orders, and the horizon of every tree.
  const detail::OrderPlan op = detail::order_plan(dynamics, task, p0, spec, options, t0, result.notes);
  const auto orders = op.orders();
  result.statistics.candidates = orders.size();

  // Alg. 1 lines 2-8: per order a lead path (Alg. 3, lazily) and a tree (Alg. 4), scheduled in slices.
  kinodynamic::SstOptions sst = detail::sst_options(options, op.horizon);
  // Beyond the paper: a speed state `v` capped by the specification (`G(v <= 0.9)`) decides with the
  // model's bounds which way a car turns round (Guidance's rooms to turn); so do the caller's
  // allowed_speed, if set.
  if (const int vi = detail::signal_index(dynamics, "v"); vi >= 0) {
    const auto caps = stl::allowed_speed(spec, static_cast<std::size_t>(vi), task.goals);
    sst.allowed_speed = {std::max(sst.allowed_speed[0], caps[0]), std::min(sst.allowed_speed[1], caps[1])};
  }
  const detail::SearchInputs<D> inputs{
      dynamics, workspace, x0, monitor, spec, orders, options, sst, t0, hooks, !task.unguided.empty(), task};
  detail::OrderSearch<D, Indexes> search(inputs);
  search.run();

  // The winner (or the best partial trajectory), re-simulated and re-evaluated offline.
  const int chosen =
      !search.solved() && !monitor.exact()
          ? detail::best_offline(dynamics, options, x0, spec, search)  // decided only at the end
          : search.chosen();
  detail::report(search, chosen, orders, hooks, result);
  if (chosen >= 0 && task.alternatives() > 1) {
    // Which region of each either-or goal (which branch of a disjunction) the winning tree's lead went to.
    const int order = search.jobs()[static_cast<std::size_t>(chosen)].order;
    if (order >= 0) {
      const auto alt = static_cast<std::size_t>(orders[static_cast<std::size_t>(order)].alternative);
      result.notes +=
          (task.branches.empty() ? "either-or goals: alternative " : "task-level disjunction: alternative ") +
          std::to_string(alt) + " of " + std::to_string(task.alternatives()) + ". ";
      if (result.diagnostics) detail::draw_task(task, alt, *result.diagnostics);
    }
  }
  if (chosen >= 0 && result.diagnostics && result.diagnostics->lead)
    mark_lead_targets(*result.diagnostics->lead, result.diagnostics->goals);
  detail::recheck(dynamics, spec, options, x0, result);
  result.statistics.planning_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A trajectory no tree counted as a solution can still satisfy the specification offline: the
  // trees plan to the horizon that decides every window, while the offline value (FORMATS.md 2) cuts
  // the windows that run past the last sample, so the best partial trajectory of a nested formula
  // (`G[0,30] F[0,30] A`, the start inside A) may satisfy it as it is. Then the first satisfying
  // trajectory was known at the end: time_to_first_solution is never missing for a satisfied result.
  if (result.satisfied && result.statistics.time_to_first_solution < 0)
    result.statistics.time_to_first_solution = result.statistics.planning_time;
  if (chosen < 0) return result;  // no tree could even start (every lead path failed)
  const ProgressSample final_sample = search.final_sample();
  if (result.diagnostics) {
    result.diagnostics->progress = std::move(search.progress());
    result.diagnostics->progress.push_back(final_sample);
  }
  if (hooks.on_progress) hooks.on_progress(final_sample);
  return result;
}

/// Convenience: parses `spec_text` against the model's state names, then plans.
template <Dynamics D, class Indexes = spatial::UseGrid>
PlanResult<D> plan(const D& dynamics, const world::Workspace& workspace, const typename D::State& start,
                   std::string_view spec_text, const PlannerOptions& options, const PlanHooks& hooks = {}) {
  std::vector<std::string> names;
  for (const auto& n : dynamics.state_names()) names.emplace_back(n);
  const stl::Formula f = stl::parse(spec_text, names);
  return plan<D, Indexes>(dynamics, workspace, start, f, options, hooks);
}

}  // namespace lgsst
