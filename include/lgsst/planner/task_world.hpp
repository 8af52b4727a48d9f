#pragma once
/// \file The first steps of Algorithm 1: the task compiled from the specification (the fragment's
/// goals, the keep-out regions and the world the lead path avoids), the candidate orders (Alg. 2)
/// and the planning horizon.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/stl/stl.hpp"
#include "lgsst/task/candidate_plans.hpp"
#include "lgsst/task/templates.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst {

/// The default horizon (latest time of any tree node) when PlannerOptions::horizon is 0: the latest
/// finite window end, or three times the straight-line travel time of the best order plus 10 s if
/// that is later (unbounded goals), 30 s without goals; never shorter than `spec_extent` (the
/// specification's own time extent, stl::time_extent), which a trajectory needs to decide it.
inline double planning_horizon(std::span<const TimedGoal> goals, std::span<const task::CandidateOrder> orders,
                               double max_speed, double spec_extent = 0.0) {
  if (goals.empty()) return std::max(30.0, spec_extent);
  double latest = 0;
  for (const auto& g : goals)
    if (g.bounded()) latest = std::max(latest, g.b);
  const double travel = orders.empty() ? 0.0 : orders.front().lower_bound / std::max(max_speed, 1e-9);
  return std::max({latest, 3.0 * travel + 10.0, spec_extent});
}

namespace detail {

/// Index of a state signal by name, -1 if the model has none.
template <Dynamics D>
int signal_index(const D& d, std::string_view name) {
  const auto names = d.state_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

/// Whether region `r` has a point inside the workspace bounds.
inline bool meets_workspace(const Region& r, const world::Workspace& workspace) {
  const Vec2 lo = workspace.lo(), hi = workspace.hi();
  const Vec2 nearest = r.center.cwiseMax(lo).cwiseMin(hi);
  return r.kind == Region::Kind::Circle
             ? (nearest - r.center).norm() <= r.radius
             : (r.min.array() <= hi.array()).all() && (r.max.array() >= lo.array()).all();
}

/// A goal region that does not meet the workspace can never be visited: bad input, not a planning
/// failure. Throws InvalidArgument (field "spec") naming the goal.
inline void check_goals_meet_workspace(std::span<const TimedGoal> goals, const stl::Formula& spec,
                                       const world::Workspace& workspace) {
  const Vec2 lo = workspace.lo(), hi = workspace.hi();
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (!meets_workspace(goals[i].region, workspace))
      throw InvalidArgument("goal " + std::to_string(i) + " (" + spec.to_string(goals[i].formula_node) +
                                ") lies outside the workspace [" + format_number(lo.x()) + ", " +
                                format_number(hi.x()) + "] x [" + format_number(lo.y()) + ", " +
                                format_number(hi.y()) + "]",
                            "spec");
  }
}

/// The normalised start, or InvalidArgument (field "start") if it is out of bounds or in collision.
template <Dynamics D>
typename D::State checked_start(const D& dynamics, const world::Workspace& workspace,
                                const typename D::State& start) {
  typename D::State x0 = start;
  dynamics.normalize(x0);
  const Vec2 p0 = dynamics.position(x0);
  const std::string at = "start (" + format_number(p0.x()) + ", " + format_number(p0.y()) + ")";
  if (!workspace.in_bounds(p0)) throw InvalidArgument(at + " is out of bounds", "start");
  if (!workspace.valid(p0)) throw InvalidArgument(at + " is in collision", "start");
  return x0;
}

}  // namespace detail

/// Adds region `r` to `ws` as an obstacle (a degenerate region, zero radius or an empty box, blocks
/// nothing and is not added).
inline void add_obstacle(world::Workspace& ws, const Region& r) {
  try {
    if (r.kind == Region::Kind::Circle)
      ws.add(world::Circle{r.center, r.radius});
    else
      ws.add(world::Box{r.min, r.max});
  } catch (const InvalidArgument&) {
  }
}

/// How far the lead path keeps from the specification's keep-out regions beyond lead_margin (m).
inline constexpr double kKeepOutMargin = 0.3;

/// The task as the planner sees it: the goals of the templates (the paper's fragment and beyond,
/// task/templates.hpp), the keep-out regions, the conjuncts left unguided, and the world the lead path
/// is planned in.
struct TaskWorld {
  std::vector<TimedGoal> goals;
  /// One per goal, what it is for pictures: "G<i> [a,b]", with " stay <tau> s" (reach-and-stay),
  /// " key" (the goal of an until: precedence), " visit" (one visit of a bounded recurrence) or " then"
  /// (a step of a sequence).
  std::vector<std::string> goal_labels;
  std::vector<Region> keep_out;
  std::vector<std::string> unguided;  ///< top-level conjuncts no template covers (as the parser prints them)
  world::Workspace lead_world;        ///< the workspace plus the keep-out regions that do not block the task
  /// Time-varying keep-outs `G[a,b] !R` (b finite, not covering every goal window), grown by
  /// kKeepOutMargin: the lead path may cross them, its schedule waits until they end (TimedLead).
  std::vector<TimedRegion> timed_keep_out;
  std::vector<double> dwell;  ///< per goal: seconds to stay (reach-and-stay), 0 otherwise
  /// A precedence's door `!D U K` (grown by kKeepOutMargin): an obstacle for the lead path's sub-paths
  /// until goal `key` has been visited.
  struct Door {
    Region region;
    std::size_t key = 0;
  };
  std::vector<Door> doors;
  /// Either-or goals (`F[a,b](R1 | R2 | ...)`, `F[a,b] R1 | F[c,d] R2`): goal `goal` may be met as any
  /// of `alternatives` (goals[goal] is the first). An *alternative* of the task picks one per choice
  /// (mixed radix, the first choice fastest); alternative 0 is `goals` itself.
  struct Choice {
    std::size_t goal = 0;
    std::vector<TimedGoal> alternatives;  ///< each a region and its window
  };
  std::vector<Choice> choices;

  /// How many alternatives there are (1 without choices).
  std::size_t alternatives() const noexcept {
    std::size_t n = 1;
    for (const auto& c : choices) n *= c.alternatives.size();
    return n;
  }
  /// The goals of the unguided SST-STL tree (plain SST-STL, and the portfolio's unguided job): `goals`
  /// without the either-or goals, whose regions it could only bias towards one alternative (it met no
  /// goal for such a conjunct before either-or goals were templates, and so still does).
  std::vector<TimedGoal> unguided_goals() const {
    std::vector<TimedGoal> out;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      bool choice = false;
      for (const auto& c : choices) choice = choice || c.goal == i;
      if (!choice) out.push_back(goals[i]);
    }
    return out;
  }
  /// The goals of alternative `alt` (< alternatives()): `goals` with each choice's pick.
  std::vector<TimedGoal> goals_of(std::size_t alt) const {
    std::vector<TimedGoal> out = goals;
    for (const auto& c : choices) {
      out[c.goal] = c.alternatives[alt % c.alternatives.size()];
      alt /= c.alternatives.size();
    }
    return out;
  }
};

/// "G<i> [a,b]" (b = inf: "[a,inf)"), the start of every goal label.
inline std::string window_label(std::size_t i, const TimedGoal& g) {
  return "G" + std::to_string(i) + " [" + format_significant(g.a, 4) + "," + format_significant(g.b, 4) +
         (g.bounded() ? "]" : ")");
}

/// What each goal is, for pictures and programs (TaskWorld::goal_labels): "G<i> [a,b]", plus " stay
/// <tau> s", " key", " visit" or " then" (a step of a sequence) for template goals. `extra` are the template
/// goals, which come last in `goals` (task::compile).
inline std::vector<std::string> goal_labels(std::span<const TimedGoal> goals,
                                            std::span<const task::TemplateGoal> extra) {
  std::vector<std::string> out;
  const std::size_t first_extra = goals.size() - std::min(goals.size(), extra.size());
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const TimedGoal& g = goals[i];
    std::string label = window_label(i, g);
    if (i >= first_extra) {
      const task::TemplateGoal& t = extra[i - first_extra];
      if (t.kind == task::Template::ReachAndStay) label += " stay " + format_significant(t.dwell, 4) + " s";
      if (t.kind == task::Template::Precedence) label += " key";
      if (t.kind == task::Template::Recurrence) label += " visit";
      if (t.kind == task::Template::Sequence) label += " then";
      if (t.kind == task::Template::Choice) label += " either";
    }
    out.push_back(std::move(label));
  }
  return out;
}

/// The goals to draw for alternative `alt` and their labels: the alternative's goals
/// (TaskWorld::goals_of, labelled as TaskWorld::goal_labels), then every other region of each either-or
/// goal, labelled like its goal with " or" for " either".
inline std::pair<std::vector<TimedGoal>, std::vector<std::string>> picture_goals(const TaskWorld& task,
                                                                                 std::size_t alt) {
  std::pair<std::vector<TimedGoal>, std::vector<std::string>> out{task.goals_of(alt), task.goal_labels};
  std::size_t rest = alt;
  for (const auto& c : task.choices) {
    const std::size_t picked = rest % c.alternatives.size();
    rest /= c.alternatives.size();
    for (std::size_t k = 0; k < c.alternatives.size(); ++k) {
      if (k == picked) continue;
      const TimedGoal& g = c.alternatives[k];
      out.first.push_back(g);
      out.second.push_back(window_label(c.goal, g) + " or");
    }
  }
  return out;
}

/// The keep-outs that hold for a while only (time-varying keep-outs, precedence doors) and what each is,
/// for pictures: "during [a,b]" and "door until G<k>".
inline std::pair<std::vector<Region>, std::vector<std::string>> picture_timed_keep_outs(
    const TaskWorld& task) {
  std::pair<std::vector<Region>, std::vector<std::string>> out;
  for (const auto& k : task.timed_keep_out) {
    out.first.push_back(k.region);
    out.second.push_back("during [" + format_significant(k.a, 4) + "," + format_significant(k.b, 4) + "]");
  }
  for (const auto& d : task.doors) {
    out.first.push_back(d.region);
    out.second.push_back("door until G" + std::to_string(d.key));
  }
  return out;
}

/// Compiles the task of `spec` for a model whose position is (x, y); without such signals the task
/// has no goals (the planner then runs without a lead path). Throws InvalidArgument (field "spec")
/// when a goal lies outside the workspace.
template <Dynamics D>
TaskWorld compile_task(const D& dynamics, const world::Workspace& workspace, const stl::Formula& spec,
                       const Vec2& p0) {
  TaskWorld task{{}, {}, {}, {}, workspace, {}, {}, {}, {}};
  const int xi = detail::signal_index(dynamics, "x");
  const int yi = detail::signal_index(dynamics, "y");
  if (xi >= 0 && yi >= 0) {
    const auto x = static_cast<std::size_t>(xi), y = static_cast<std::size_t>(yi);
    // Goals, keep-outs and the unguided rest, from the normalised formula (stl/normalize.hpp).
    const task::Tasks tasks = task::compile(spec, x, y);
    const stl::Fragment& fragment = tasks.guidance.fragment;
    task.goals = fragment.goals;
    task.goal_labels = goal_labels(fragment.goals, tasks.extra);
    task.keep_out = tasks.guidance.lead_obstacles;
    task.unguided = tasks.guidance.unguided;
    // The lead path avoids, besides the obstacles, the regions of safety conjuncts G(!region)
    // (beyond the paper): a lead through a forbidden region would guide the tree into it. Each is
    // grown by kKeepOutMargin: the tree strays up to the propagation radius from its lead, and a lead
    // that grazes a keep-out's corner confines it to a band where most trajectories clip the corner
    // (spec-keepout-2: 13/20 seeds solved with the bare regions).
    auto blocks_task = [&](const Region& r) {  // the start or a goal inside: leave it to the cost
      bool blocks = r.contains(p0);
      for (const auto& g : fragment.goals) blocks = blocks || r.contains(g.region.center);
      for (const auto& t : tasks.extra)
        for (const auto& a : t.alternatives) blocks = blocks || r.contains(a.region.center);
      return blocks;
    };
    // The region as the lead path avoids it: grown, else bare, else (it holds the start or a goal)
    // not at all.
    auto avoided = [&](const Region& bare) -> std::optional<Region> {
      const Region r = grown(bare, kKeepOutMargin);
      if (!blocks_task(r)) return r;
      if (!blocks_task(bare)) return bare;
      return std::nullopt;
    };
    for (const auto& k : tasks.guidance.timed_obstacles) {
      if (const auto r = avoided(k.region)) {
        task.timed_keep_out.push_back(TimedRegion{*r, k.interval.a, k.interval.b});
      } else {
        const std::string text = spec.to_string(k.origin);
        if (std::find(task.unguided.begin(), task.unguided.end(), text) == task.unguided.end())
          task.unguided.push_back(text);
      }
    }
    task.dwell.assign(task.goals.size(), 0.0);
    const std::size_t first_extra = task.goals.size() - tasks.extra.size();
    for (std::size_t j = 0; j < tasks.extra.size(); ++j) {
      const task::TemplateGoal& t = tasks.extra[j];
      if (t.kind == task::Template::ReachAndStay) task.dwell[first_extra + j] = t.dwell;
      if (t.door)
        if (const auto r = avoided(*t.door)) task.doors.push_back(TaskWorld::Door{*r, first_extra + j});
      if (t.kind == task::Template::Choice)
        task.choices.push_back(TaskWorld::Choice{first_extra + j, t.alternatives});
    }
    for (const Region& bare : task.keep_out) {
      const auto avoid = avoided(bare);
      if (!avoid) continue;
      add_obstacle(task.lead_world, *avoid);
    }
    // An either-or goal needs one alternative in the workspace: the others can never be met and are
    // dropped (a choice left with one is a plain goal).
    for (auto& c : task.choices) {
      std::vector<TimedGoal> kept;
      for (const auto& a : c.alternatives)
        if (detail::meets_workspace(a.region, workspace)) kept.push_back(a);
      if (!kept.empty()) {
        c.alternatives = std::move(kept);
        task.goals[c.goal] = c.alternatives.front();
      }
    }
    std::erase_if(task.choices, [](const TaskWorld::Choice& c) { return c.alternatives.size() < 2; });
    task.goal_labels = goal_labels(task.goals, tasks.extra);  // the windows of the kept first alternatives
  } else {
    task.unguided = stl::top_level_conjuncts(spec);
  }
  detail::check_goals_meet_workspace(task.goals, spec, workspace);
  return task;
}

/// Alg. 2's answer as the planner uses it: the orders to plan and why some were dropped.
struct OrderChoice {
  task::CandidatePlans plans;                ///< the task layer's answer
  std::vector<task::CandidateOrder> orders;  ///< the orders to plan (relaxed when none meets the deadlines)
  std::string notes;
};

/// The candidate (alternative, order) pairs of `task` (planner/task_world.hpp): candidate_orders() of
/// every alternative's goals, ranked together (shorter length bound first, then the lower
/// alternative, then the order) and cut to the best CandidateOptions::max_orders. The search ends at
/// `deadline` for all alternatives together; the notes say which ones were not enumerated.
inline OrderChoice candidate_orders(const TaskWorld& task, const Vec2& p0, double max_speed,
                                    std::chrono::steady_clock::time_point deadline);

/// The candidate orders of `goals`. The search ends at `deadline` (very many unconstrained goals have
/// more orders than any budget can enumerate; the best ones found are kept). When no order can meet
/// the deadlines even in straight lines at top speed, the precedence-respecting orders are planned
/// anyway: the user gets the best trajectory and satisfied = false.
inline OrderChoice candidate_orders(std::span<const TimedGoal> goals, const Vec2& p0, double max_speed,
                                    std::chrono::steady_clock::time_point deadline) {
  OrderChoice c;
  if (goals.empty()) return c;
  task::CandidateOptions copt;
  copt.deadline = deadline;
  c.plans = task::candidate_plans(goals, p0, max_speed, copt);
  c.orders = c.plans.orders;
  if (!c.plans.complete) c.notes += "candidate orders: " + c.plans.explanation + ". ";
  if (c.orders.empty()) {
    c.notes += "no order meets the deadlines (" + c.plans.explanation +
               "); planning the precedence-respecting orders anyway. ";
    task::CandidateOptions relaxed = copt;
    relaxed.prune_deadlines = false;
    c.orders = task::candidate_plans(goals, p0, max_speed, relaxed).orders;
  }
  return c;
}

inline OrderChoice candidate_orders(const TaskWorld& task, const Vec2& p0, double max_speed,
                                    std::chrono::steady_clock::time_point deadline) {
  const std::size_t n = task.alternatives();
  if (n <= 1) return candidate_orders(std::span<const TimedGoal>(task.goals), p0, max_speed, deadline);
  OrderChoice all;
  const std::size_t max_orders = task::CandidateOptions{}.max_orders;
  bool any_feasible = false;
  std::size_t skipped = 0;
  for (std::size_t alt = 0; alt < n; ++alt) {
    if (alt > 0 && std::chrono::steady_clock::now() >= deadline) {
      ++skipped;
      continue;
    }
    const std::vector<TimedGoal> goals = task.goals_of(alt);
    OrderChoice c = candidate_orders(std::span<const TimedGoal>(goals), p0, max_speed, deadline);
    const bool feasible = !c.plans.orders.empty();
    // Alternatives whose orders all miss a deadline count only when no alternative has a feasible one.
    if (feasible && !any_feasible) all.orders.clear();
    if (!feasible && any_feasible) continue;
    any_feasible = any_feasible || feasible;
    if (alt == 0) all.plans = c.plans;
    all.plans.complete = all.plans.complete && c.plans.complete;
    for (auto& o : c.orders) {
      o.alternative = static_cast<int>(alt);
      all.orders.push_back(std::move(o));
    }
  }
  std::stable_sort(all.orders.begin(), all.orders.end(),
                   [](const task::CandidateOrder& x, const task::CandidateOrder& y) {
                     if (x.lower_bound != y.lower_bound) return x.lower_bound < y.lower_bound;
                     if (x.alternative != y.alternative) return x.alternative < y.alternative;
                     return x.order < y.order;
                   });
  if (all.orders.size() > max_orders) all.orders.resize(max_orders);
  all.plans.orders = any_feasible ? all.orders : std::vector<task::CandidateOrder>{};
  all.notes = std::to_string(n) + " alternatives of the either-or goals, " +
              std::to_string(all.orders.size()) + " (alternative, order) pairs kept";
  if (!any_feasible) all.notes += " (none meets the deadlines: the precedence-respecting orders are planned)";
  if (skipped > 0)
    all.notes += "; " + std::to_string(skipped) + " alternatives not enumerated within the time budget";
  all.notes += ". ";
  return all;
}

}  // namespace lgsst
