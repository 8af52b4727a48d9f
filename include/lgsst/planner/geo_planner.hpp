#pragma once
/// \file Algorithm 3 (GeoPlanner) as the high-level planner runs it for one visiting order: the lead
/// path through the goals in the task's lead world (geometric/lead_path.hpp), and its schedule
/// (geometric/timed_lead.hpp). Beyond the paper, the task layer's extra knowledge enters here:
/// a precedence's door `!D U K` is an obstacle for the sub-paths before K is visited and free after;
/// the schedule stays in a reach-and-stay goal for its dwell time and waits before a time-varying
/// keep-out until it ends. lgsst-lead prints and draws exactly what this returns.

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/rrt_star.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/planner/task_world.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst {

/// Which doors (TaskWorld::doors) are still shut before each sub-path of `order`: door d is shut before
/// sub-path i when its key is not among order[0..i-1]. Entry [i][d].
inline std::vector<std::vector<bool>> shut_doors(const TaskWorld& task, std::span<const int> order) {
  std::vector<std::vector<bool>> out;
  std::vector<bool> shut(task.doors.size(), true);
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0)
      for (std::size_t d = 0; d < task.doors.size(); ++d)
        if (task.doors[d].key == static_cast<std::size_t>(order[i - 1])) shut[d] = false;
    out.push_back(shut);
  }
  return out;
}

/// Box goals wider than this (metres, on some side) are targeted on the way (plan_lead_path), not at
/// their centre.
inline constexpr double kWideGoal = 2.0;

/// Alg. 3 for `order`: the lead path from p0 through `goals` (task.goals, or one alternative's:
/// TaskWorld::goals_of) in that order, each sub-path planned in task.lead_world plus the doors still
/// shut before it. Throws lgsst::Error when a sub-path cannot be planned (an order that would pass a
/// door before its key usually cannot).
///
/// Beyond the paper: the target of a stay-within's goal (its region's centre, which the sub-path leads
/// to) is chosen for the order, on the way from the goal before to the goal after (stay_target), and
/// so is a wide box goal's (wider than kWideGoal on a side: a half-plane or strip cut to the
/// workspace, a room), whose centre can lie metres off the way.
inline geometric::LeadPath plan_lead_path(const TaskWorld& task, std::span<const TimedGoal> goals0,
                                          const Vec2& p0, std::span<const int> order,
                                          const geometric::RrtStarOptions& options, Rng& rng) {
  std::vector<TimedGoal> moved;
  std::span<const TimedGoal> goals = goals0;
  const std::size_t first_stay = goals0.size() - std::min(task.stay_goals(), goals0.size());
  auto wide = [](const Region& r) {
    return r.kind == Region::Kind::Box && (r.max - r.min).maxCoeff() > kWideGoal;
  };
  if (first_stay < goals0.size() ||
      std::any_of(goals0.begin(), goals0.end(), [&](const TimedGoal& g) { return wide(g.region); })) {
    moved.assign(goals0.begin(), goals0.end());
    Vec2 from = p0;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const auto g = static_cast<std::size_t>(order[i]);
      if (g >= moved.size()) break;  // LeadPath::plan names the bad order
      if (g >= first_stay || wide(moved[g].region)) {
        const Vec2* next = nullptr;
        if (i + 1 < order.size() && static_cast<std::size_t>(order[i + 1]) < moved.size())
          next = &moved[static_cast<std::size_t>(order[i + 1])].region.center;
        const Vec2 p = stay_target(moved[g].region, from, next);
        if (task.lead_world.valid(p)) moved[g].region.center = p;
      }
      from = moved[g].region.center;
    }
    goals = moved;
  }
  if (task.doors.empty()) return geometric::LeadPath::plan(task.lead_world, p0, goals, order, options, rng);
  // One world per run of sub-paths with the same doors shut.
  const auto shut = shut_doors(task, order);
  std::vector<world::Workspace> worlds;
  std::vector<std::size_t> world_of;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (worlds.empty() || shut[i] != shut[i - 1]) {
      worlds.push_back(task.lead_world);
      for (std::size_t d = 0; d < task.doors.size(); ++d)
        if (shut[i][d]) add_obstacle(worlds.back(), task.doors[d].region);
    }
    world_of.push_back(worlds.size() - 1);
  }
  return geometric::LeadPath::plan_per_subpath(
      [&](std::size_t i) -> const world::Workspace& { return worlds[world_of[i]]; }, p0, goals, order,
      options, rng);
}

/// Sets each goal's centre (`goals` in the planner's numbering, possibly followed by other regions
/// for pictures) to where `lead` went to it: a stay-within's goal is targeted per order (above), so
/// that pictures mark where the sub-paths end.
inline void mark_lead_targets(const geometric::LeadPath& lead, std::vector<TimedGoal>& goals) {
  const auto& regions = lead.goal_regions();
  const auto& order = lead.order();
  for (std::size_t i = 0; i < order.size() && i < regions.size(); ++i) {
    const auto g = static_cast<std::size_t>(order[i]);
    if (g < goals.size()) goals[g].region.center = regions[i].center;
  }
}

/// The schedule of `lead` (planned for `order` through `goals`) at nominal speed `speed`: the goals' windows
/// and dwell times in that order, and the time-varying keep-outs to wait for.
inline geometric::TimedLead schedule_lead_path(const TaskWorld& task, std::span<const TimedGoal> goals,
                                               const geometric::LeadPath& lead, std::span<const int> order,
                                               double speed) {
  std::vector<TimedGoal> in_order;
  std::vector<double> dwell;
  for (int g : order) {
    const auto gi = static_cast<std::size_t>(g);
    in_order.push_back(goals[gi]);
    dwell.push_back(gi < task.dwell.size() ? task.dwell[gi] : 0.0);
  }
  return geometric::TimedLead(lead, in_order, speed, dwell, task.timed_keep_out);
}

}  // namespace lgsst
