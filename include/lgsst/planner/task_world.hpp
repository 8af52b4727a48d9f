#pragma once
/// \file The first steps of Algorithm 1: the task compiled from the specification (the fragment's
/// goals, the keep-out regions and the world the lead path avoids), the candidate orders (Alg. 2)
/// and the planning horizon.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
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
/// specification's own time extent, stl::time_extent), which a trajectory needs to decide it, and never
/// longer than kMaxHorizon (windows summed past the doubles' range, `G[1e308,1e308] G[1e308,1e308] R`,
/// give an infinite extent, which no trajectory decides).
inline constexpr double kMaxHorizon = 1e9;

inline double planning_horizon(std::span<const TimedGoal> goals, std::span<const task::CandidateOrder> orders,
                               double max_speed, double spec_extent = 0.0) {
  spec_extent = std::min(spec_extent, kMaxHorizon);
  if (goals.empty()) return std::max(30.0, spec_extent);
  double latest = 0;
  for (const auto& g : goals)
    if (g.bounded()) latest = std::max(latest, g.b);
  const double travel = orders.empty() ? 0.0 : orders.front().lower_bound / std::max(max_speed, 1e-9);
  return std::min(std::max({latest, 3.0 * travel + 10.0, spec_extent}), kMaxHorizon);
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
  if (r.kind == Region::Kind::Circle) return (nearest - r.center).norm() <= r.radius;
  const bool boxes_meet = (r.min.array() <= hi.array()).all() && (r.max.array() >= lo.array()).all();
  if (!boxes_meet || r.kind == Region::Kind::Box) return boxes_meet;
  // Convex polygon and box: separated iff an edge of the polygon has the whole box outside it (the
  // box's own axes are the bounding-box test above).
  const auto v = r.polygon_vertices();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    if (cross(a, b, lo) < 0 && cross(a, b, hi) < 0 && cross(a, b, Vec2(lo.x(), hi.y())) < 0 &&
        cross(a, b, Vec2(hi.x(), lo.y())) < 0)
      return false;
  }
  return true;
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
    else if (r.kind == Region::Kind::Polygon)
      ws.add(world::Polygon{std::vector<Vec2>(r.polygon_vertices().begin(), r.polygon_vertices().end())});
    else
      ws.add(world::Box{r.min, r.max});
  } catch (const InvalidArgument&) {
  }
}

/// The box a stay-within's lead target is chosen in: R (a box) shrunk by 0.5 m, or to its middle line
/// where R is narrower than 1 m.
struct StayInside {
  Vec2 lo, hi;
  bool contains(const Vec2& p) const noexcept {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  Vec2 nearest(const Vec2& p) const noexcept { return p.cwiseMax(lo).cwiseMin(hi); }
};
inline StayInside stay_inside(const Region& r) noexcept {
  const Vec2 mid = 0.5 * (r.min + r.max);
  return {(r.min.array() + 0.5).min(mid.array()), (r.max.array() - 0.5).max(mid.array())};
}

/// The lead target of a stay-within's goal (be in R when the stay begins) between the lead's point
/// before it (`from`) and the target after it (`next`, null when it is the last): the point of R's
/// inside (stay_inside) on the shortest way from one to the other, where that way leaves R (the lead
/// then waits where it will leave, and enters R once: no detour into R's far side and back, no
/// U-turn for a car). When the segment from -> next misses the inside, the inside's point with the
/// least from -> p -> next (found on its boundary, 1 cm apart); without `next`, the inside's point
/// nearest `from`. At least 0.1 m from `from` (no sub-path of length 0) when the inside allows.
inline Vec2 stay_target(const Region& r, const Vec2& from, const Vec2* next) {
  const StayInside in = stay_inside(r);
  if (next == nullptr) {
    if (!in.contains(from)) return in.nearest(from);
    // Already inside: 0.1 m towards the inside's middle (or along x from the middle itself).
    const Vec2 mid = 0.5 * (in.lo + in.hi);
    const Vec2 d = (mid - from).norm() > 1e-9 ? Vec2((mid - from).normalized()) : Vec2(1, 0);
    return in.nearest(from + 0.1 * d);
  }
  // Clip the segment from + t (next - from), t in [0, 1], to the inside (slab test).
  const Vec2 d = *next - from;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 2 && t0 <= t1; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (from[k] < in.lo[k] || from[k] > in.hi[k]) t1 = -1.0;
      continue;
    }
    const double ta = (in.lo[k] - from[k]) / d[k], tb = (in.hi[k] - from[k]) / d[k];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  const double len = d.norm();
  if (t0 <= t1) {
    // Where the way leaves the inside; the middle of the chord when `next` is inside too.
    double t = t1 < 1.0 ? t1 : 0.5 * (t0 + t1);
    if (len > 0 && t * len < 0.1) t = std::min(t1, 0.1 / len);
    return from + t * d;
  }
  Vec2 best = in.nearest(from);
  double best_cost = (best - from).norm() + (*next - best).norm();
  const Vec2 corners[4] = {in.lo, Vec2(in.hi.x(), in.lo.y()), in.hi, Vec2(in.lo.x(), in.hi.y())};
  for (int e = 0; e < 4; ++e) {
    const Vec2 a = corners[e], b = corners[(e + 1) % 4];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
    for (int k = 0; k <= steps; ++k) {
      const Vec2 p = a + (static_cast<double>(k) / steps) * (b - a);
      const double c = (p - from).norm() + (*next - p).norm();
      if (c < best_cost) {
        best_cost = c;
        best = p;
      }
    }
  }
  return best;
}

/// Seconds before a stay-within `G[a,b] R` (a > 0) in which its goal "be in R" has its window.
inline constexpr double kStayArrival = 2.0;

/// How far the lead path keeps from the specification's keep-out regions beyond lead_margin (m).
inline constexpr double kKeepOutMargin = 0.3;

/// The task as the planner sees it: the goals of the templates (the paper's fragment and beyond,
/// task/templates.hpp), the keep-out regions, the conjuncts left unguided, and the world the lead path
/// is planned in.
struct TaskWorld {
  std::vector<TimedGoal> goals;
  /// One per goal, what it is for pictures: "G<i> [a,b]", with " stay <tau> s" (reach-and-stay),
  /// " key" (the goal of an until: precedence), " visit" (one visit of a bounded recurrence), " then"
  /// (a step of a sequence) or " at the end" (the goal a patrol to the end ends the trajectory in).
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
  /// (i, j): goals i and j are consecutive steps of one sequence (`F[a,b](R1 & F[c,d] R2)`, also
  /// after an until's key), i the earlier: CandidatePlans visits i before j (step_precedences).
  std::vector<std::pair<std::size_t, std::size_t>> step_order;
  /// Stay-withins `G[a,b] R` (R of bounds on x and y), R clipped to the workspace, for pictures. The lead
  /// path keeps inside R (grown inwards by kKeepOutMargin): R's outside, cut into boxes
  /// (outside_boxes), is an obstacle of lead_world when [a,b] covers the lead path from t = 0, the last
  /// `outside_pieces` of timed_keep_out otherwise; when a > 0, R is also a goal with window
  /// [a - kStayArrival, a] (be in R when the stay begins).
  std::vector<TimedRegion> stay_within;
  std::size_t outside_pieces = 0;
  /// How many goals the stay-withins added (they come last in `goals`): one per stay-within with a > 0.
  std::size_t stay_goals() const noexcept {
    return static_cast<std::size_t>(
        std::count_if(stay_within.begin(), stay_within.end(), [](const TimedRegion& w) { return w.a > 0; }));
  }

  /// A task-level disjunction (`phi1 | phi2` of conjunctions, also inside a conjunction:
  /// `(phi1 | phi2) & psi` is `(phi1 & psi) | (phi2 & psi)`): one task per conjunction, its *branches*.
  /// Then the alternatives of the task are those of every branch, branch by branch; `goals` holds every
  /// branch's goals (for the horizon), `unguided` the original top-level conjuncts some branch leaves
  /// unguided, and the other members are empty (see branch_of).
  std::vector<TaskWorld> branches;
  /// With branches: the goals of the unguided SST-STL tree, those of the original formula compiled as
  /// one conjunction (the fragment goals outside the disjunction, which plain SST-STL always had).
  std::vector<TimedGoal> common_goals;

  /// How many alternatives there are (1 without choices and branches).
  std::size_t alternatives() const noexcept {
    std::size_t n = branches.empty() ? 1 : 0;
    for (const auto& b : branches) n += b.alternatives();
    for (const auto& c : choices) n *= c.alternatives.size();
    return n;
  }
  /// The task alternative `alt` (< alternatives()) belongs to and its alternative there: its branch,
  /// or this task itself without branches.
  std::pair<const TaskWorld*, std::size_t> branch_of(std::size_t alt) const noexcept {
    for (const auto& b : branches) {
      const std::size_t n = b.alternatives();
      if (alt < n) return {&b, alt};
      alt -= n;
    }
    return {this, alt};
  }
  /// The goals of the unguided SST-STL tree (plain SST-STL, and the portfolio's unguided job): `goals`
  /// without the either-or goals, whose regions it could only bias towards one alternative (it met no
  /// goal for such a conjunct before either-or goals were templates, and so still does).
  std::vector<TimedGoal> unguided_goals() const {
    std::vector<TimedGoal> out;
    if (!branches.empty()) return common_goals;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      bool choice = false;
      for (const auto& c : choices) choice = choice || c.goal == i;
      if (!choice) out.push_back(goals[i]);
    }
    return out;
  }
  /// The goals of alternative `alt` (< alternatives()): `goals` with each choice's pick.
  std::vector<TimedGoal> goals_of(std::size_t alt) const {
    if (const auto [b, local] = branch_of(alt); b != this) return b->goals_of(local);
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
/// <tau> s" (" stay to the end" without a dwell), " key", " visit", " then" (a step of a sequence),
/// " either" or " at the end" for template goals. `extra` are the template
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
      if (t.kind == task::Template::ReachAndStay)
        label +=
            t.dwell > 0 ? " stay " + format_significant(t.dwell, 4) + " s" : std::string(" stay to the end");
      if (t.kind == task::Template::Precedence) label += " key";
      if (t.kind == task::Template::Recurrence) label += " visit";
      if (t.kind == task::Template::Sequence) label += " then";
      if (t.kind == task::Template::Choice) label += " either";
      if (t.kind == task::Template::End) label += " at the end";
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
  if (const auto [branch, local] = task.branch_of(alt); branch != &task) {
    // A task-level disjunction: the branch's goals, then every other branch's, labelled "or".
    auto out = picture_goals(*branch, local);
    for (std::size_t k = 0; k < task.branches.size(); ++k) {
      const TaskWorld& other = task.branches[k];
      if (&other == branch) continue;
      const auto goals = other.goals_of(0);
      for (std::size_t i = 0; i < goals.size(); ++i) {
        out.first.push_back(goals[i]);
        out.second.push_back("branch " + std::to_string(k) + ": " + window_label(i, goals[i]) + " or");
      }
    }
    return out;
  }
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
  // The outsides of stay-withins are drawn as their regions (picture_stay_within), not as keep-outs.
  for (std::size_t i = 0; i + task.outside_pieces < task.timed_keep_out.size(); ++i) {
    const TimedRegion& k = task.timed_keep_out[i];
    out.first.push_back(k.region);
    out.second.push_back("during [" + format_significant(k.a, 4) + "," + format_significant(k.b, 4) + "]");
  }
  for (const auto& d : task.doors) {
    out.first.push_back(d.region);
    out.second.push_back("door until G" + std::to_string(d.key));
  }
  return out;
}

/// The outside of the box [lo, hi] (sides may be +-inf) within the workspace bounds [wlo, whi], cut into
/// at most four boxes: the strips left and right of it (full height), then those below and above it
/// (its width). Empty pieces are left out.
inline std::vector<Region> outside_boxes(const Vec2& lo, const Vec2& hi, const Vec2& wlo, const Vec2& whi) {
  std::vector<Region> out;
  auto add = [&](double x0, double y0, double x1, double y1) {
    if (x0 < x1 && y0 < y1) out.push_back(Region::box(Vec2(x0, y0), Vec2(x1, y1)));
  };
  const double xl = std::clamp(lo.x(), wlo.x(), whi.x()), xr = std::clamp(hi.x(), wlo.x(), whi.x());
  add(wlo.x(), wlo.y(), xl, whi.y());
  add(xr, wlo.y(), whi.x(), whi.y());
  add(xl, wlo.y(), xr, std::clamp(lo.y(), wlo.y(), whi.y()));
  add(xl, std::clamp(hi.y(), wlo.y(), whi.y()), xr, whi.y());
  return out;
}

/// The stay-within regions and when each holds, for pictures: "stay in [a,b]".
inline std::pair<std::vector<Region>, std::vector<std::string>> picture_stay_within(const TaskWorld& task) {
  std::pair<std::vector<Region>, std::vector<std::string>> out;
  for (const auto& w : task.stay_within) {
    out.first.push_back(w.region);
    out.second.push_back("stay in [" + format_significant(w.a, 4) + "," + format_significant(w.b, 4) +
                         (std::isfinite(w.b) ? "]" : ")"));
  }
  return out;
}

namespace detail {

/// One conjunction of a task-level disjunction (TaskWorld::branches): its text (the parser's syntax)
/// and, for the top-level conjuncts it took from inside a disjunction, which original top-level
/// conjunct each came from (both as the parser prints them).
struct BranchText {
  std::string text;
  std::vector<std::pair<std::string, std::string>> origin;
};

/// The conjunctions of the task-level disjunction of `f`: each top-level conjunct that is a disjunction
/// (`phi1 | phi2 | ...`, flattened) and not an either-or goal (task::either_or) is expanded, and the
/// branches are every choice of one disjunct per expanded conjunct, with the other conjuncts (in
/// source order). Empty when no conjunct is such a disjunction, or when there would be more than
/// task::kMaxAlternatives branches (they then stay unguided).
inline std::vector<BranchText> task_branches(const stl::Formula& f, std::size_t xi, std::size_t yi) {
  using stl::Kind;
  auto flatten = [&](int id, Kind junction) {
    std::vector<int> out;
    stl::for_each_postorder(
        f, id,
        [&](int v) {
          if (f.node(v).kind != junction) out.push_back(v);
        },
        [&](int v) { return f.node(v).kind == junction; });
    return out;
  };
  const std::vector<int> conjuncts = flatten(f.root(), Kind::And);
  std::vector<std::vector<int>> options;
  std::vector<bool> expanded;
  std::size_t count = 1;
  for (int c : conjuncts) {
    const bool split = f.node(c).kind == Kind::Or && task::either_or(f, c, xi, yi).size() < 2;
    options.push_back(split ? flatten(c, Kind::Or) : std::vector<int>{c});
    expanded.push_back(split);
    count *= options.back().size();
    if (count > task::kMaxAlternatives) return {};
  }
  if (count < 2) return {};
  std::vector<BranchText> out;
  for (std::size_t k = 0; k < count; ++k) {
    BranchText b;
    std::size_t rest = k;
    for (std::size_t c = 0; c < conjuncts.size(); ++c) {
      const int o = options[c][rest % options[c].size()];
      rest /= options[c].size();
      b.text += (b.text.empty() ? "(" : " & (") + f.to_string(o) + ")";
      if (expanded[c])
        for (int q : flatten(o, Kind::And)) b.origin.emplace_back(f.to_string(q), f.to_string(conjuncts[c]));
    }
    out.push_back(std::move(b));
  }
  return out;
}

/// Lists a conjunct as unguided (`TaskWorld::unguided`) unless it is listed already.
inline void note_unguided(std::vector<std::string>& unguided, std::string text) {
  if (std::find(unguided.begin(), unguided.end(), text) == unguided.end())
    unguided.push_back(std::move(text));
}

/// false_at_start below `id`, which has no F, G or U (nor has any part of it, then).
inline bool false_at_start_atemporal(const stl::Formula& f, int id, std::size_t xi, std::size_t yi,
                                     const stl::Clip& within, const Vec2& p0) {
  using stl::Kind;
  const stl::Node& n = f.node(id);
  if (n.kind == Kind::False) return true;
  if (const auto r = stl::detail::region_of(f, id, xi, yi, false, within)) return r->distance(p0) > 1e-9;
  const auto kids = f.children(id);
  auto dead = [&](int c) { return false_at_start_atemporal(f, c, xi, yi, within, p0); };
  if (n.kind == Kind::And) return std::any_of(kids.begin(), kids.end(), dead);
  if (n.kind == Kind::Or) return std::all_of(kids.begin(), kids.end(), dead);
  return false;
}

/// Whether `id`, a part of a conjunction read at t = 0 only (no F, G or U below it), is false for every
/// trajectory from `p0`: `false`, a region (cut to `within`) that p0 lies outside, a conjunction with
/// such a part, or a disjunction of such parts. Anything else (other signals, say) may hold.
inline bool false_at_start(const stl::Formula& f, int id, std::size_t xi, std::size_t yi,
                           const stl::Clip& within, const Vec2& p0) {
  return !f.has_temporal(id) && false_at_start_atemporal(f, id, xi, yi, within, p0);
}

}  // namespace detail

template <Dynamics D>
TaskWorld compile_conjunction(const D& dynamics, const world::Workspace& workspace, const stl::Formula& spec,
                              const Vec2& p0);

/// Compiles the task of `spec` for a model whose position is (x, y); without such signals the task
/// has no goals (the planner then runs without a lead path). A task-level disjunction
/// (detail::task_branches) gives one branch per conjunction, each compiled on its own (a branch whose
/// goals miss the workspace can never be met and is dropped; a branch without goals has nothing for a
/// lead path and leaves its disjunction unguided). Throws InvalidArgument (field "spec") when a goal
/// lies outside the workspace (in every branch).
template <Dynamics D>
TaskWorld compile_task(const D& dynamics, const world::Workspace& workspace, const stl::Formula& spec,
                       const Vec2& p0) {
  const int xi = detail::signal_index(dynamics, "x");
  const int yi = detail::signal_index(dynamics, "y");
  if (xi < 0 || yi < 0 || spec.empty() || spec.root() < 0)
    return compile_conjunction(dynamics, workspace, spec, p0);
  auto texts = detail::task_branches(spec, static_cast<std::size_t>(xi), static_cast<std::size_t>(yi));
  if (texts.empty()) return compile_conjunction(dynamics, workspace, spec, p0);
  std::vector<std::string> names;
  for (const auto& n : dynamics.state_names()) names.emplace_back(n);
  // Each branch parsed once. A branch with a part read at t = 0 only that the start already breaks
  // (`x <= 1 & F R` from x = 8) can never be met: it is not planned, unless every branch is such
  // (then the search and the result's robustness say so). It would cost the portfolio slices for
  // nothing.
  struct Parsed {
    const detail::BranchText* text = nullptr;
    std::optional<stl::Formula> formula;
    std::exception_ptr error;  // the parse's (reported below, as the first error of all branches)
    bool dead = false;
  };
  const stl::Clip within{workspace.lo(), workspace.hi()};
  std::vector<Parsed> parsed;
  for (const auto& b : texts) {
    Parsed p;
    p.text = &b;
    try {
      p.formula = stl::parse(b.text, names);
    } catch (const InvalidArgument&) {
      p.error = std::current_exception();
    }
    if (p.formula)
      for (int c : stl::and_operands(*p.formula, p.formula->root()))
        p.dead = p.dead || detail::false_at_start(*p.formula, c, static_cast<std::size_t>(xi),
                                                  static_cast<std::size_t>(yi), within, p0);
    parsed.push_back(std::move(p));
  }
  const bool any_live = std::any_of(parsed.begin(), parsed.end(), [](const Parsed& p) { return !p.dead; });
  TaskWorld task{{}, {}, {}, {}, workspace, {}, {}, {}, {}, {}, {}, 0, {}, {}};
  std::exception_ptr first_error;
  for (const auto& p : parsed) {
    if (p.dead && any_live) continue;
    const detail::BranchText& b = *p.text;
    std::optional<TaskWorld> w;
    try {
      if (p.error) std::rethrow_exception(p.error);
      w = compile_task(dynamics, workspace, *p.formula, p0);
    } catch (const InvalidArgument&) {
      if (!first_error) first_error = std::current_exception();
      continue;
    }
    // The branch's unguided conjuncts, named as the original top-level conjuncts they come from.
    auto original = [&](const std::string& text) {
      for (const auto& [sub, from] : b.origin)
        if (sub == text) return from;
      return text;
    };
    // Its goals' formula nodes are those of the branch's own formula: not to be read in `spec`.
    auto forget = [](TaskWorld& t) {
      for (auto& g : t.goals) g.formula_node = -1;
      for (auto& c : t.choices)
        for (auto& g : c.alternatives) g.formula_node = -1;
    };
    forget(*w);
    for (auto& sub : w->branches) forget(sub);
    for (const auto& u : w->unguided) detail::note_unguided(task.unguided, original(u));
    if (w->goals.empty())
      for (const auto& [sub, from] : b.origin) detail::note_unguided(task.unguided, from);
    if (w->branches.empty()) {
      task.branches.push_back(std::move(*w));
    } else {
      for (auto& sub : w->branches) task.branches.push_back(std::move(sub));
    }
  }
  if (task.branches.empty()) std::rethrow_exception(first_error);
  if (task.branches.size() == 1) {  // the others can never be met: the task is the one left
    TaskWorld only = std::move(task.branches.front());
    only.unguided = std::move(task.unguided);
    return only;
  }
  for (const auto& b : task.branches) task.goals.insert(task.goals.end(), b.goals.begin(), b.goals.end());
  try {  // the unguided tree's goals, as without branches
    task.common_goals = compile_conjunction(dynamics, workspace, spec, p0).unguided_goals();
  } catch (const InvalidArgument&) {
  }
  return task;
}

/// Compiles one conjunction (compile_task without task-level disjunctions).
template <Dynamics D>
TaskWorld compile_conjunction(const D& dynamics, const world::Workspace& workspace, const stl::Formula& spec,
                              const Vec2& p0) {
  TaskWorld task{{}, {}, {}, {}, workspace, {}, {}, {}, {}, {}, {}, 0, {}, {}};
  const int xi = detail::signal_index(dynamics, "x");
  const int yi = detail::signal_index(dynamics, "y");
  if (xi >= 0 && yi >= 0) {
    const auto x = static_cast<std::size_t>(xi), y = static_cast<std::size_t>(yi);
    // Goals, keep-outs and the unguided rest, from the normalised formula (stl/normalize.hpp).
    // Goals are cut to the workspace: a half-plane or a strip is a goal too (stl::Clip).
    const task::Tasks tasks = task::compile(spec, x, y, stl::Clip{workspace.lo(), workspace.hi()});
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
    // Whether the robot at p touches region r, as the lead world's Workspace::valid sees an obstacle
    // (distance <= robot radius is a collision): a region that merely lies within the robot's radius
    // of the start makes the start invalid for every lead path, as one that holds it does (1e-9 m
    // absorbs the rounding between Region::distance and the obstacle shapes' own).
    const double reach = workspace.robot_radius() + 1e-9;
    auto touches = [reach](const Region& r, const Vec2& p) { return r.distance(p) <= reach; };
    auto blocks_task = [&](const Region& r) {  // the start or a goal touched: leave it to the cost
      bool blocks = touches(r, p0);
      for (const auto& g : fragment.goals) blocks = blocks || touches(r, g.region.center);
      for (const auto& t : tasks.extra)
        for (const auto& a : t.alternatives) blocks = blocks || touches(r, a.region.center);
      return blocks;
    };
    // The region as the lead path avoids it: grown, else bare, else (it touches the start or a goal)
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
        detail::note_unguided(task.unguided, spec.to_string(k.origin));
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
      // A sequence's steps follow one another in `extra`, each after the one before it.
      if (j > 0 && t.kind == task::Template::Sequence &&
          tasks.extra[j - 1].goal.formula_node == t.goal.formula_node)
        task.step_order.emplace_back(first_extra + j - 1, first_extra + j);
    }
    // Stay-withins: R's outside is kept out of during [a,b]; a > 0 adds the goal "in R by a".
    const std::size_t template_goals_end = task.goals.size();
    for (const auto& w : tasks.guidance.stay_within) {
      const Vec2 lo = w.lo.cwiseMax(workspace.lo()), hi = w.hi.cwiseMin(workspace.hi());
      const bool later = w.interval.a > 0;
      if (!(lo.array() < hi.array()).all() || (later && !std::isfinite(w.interval.b)) ||
          (later && task.goals.size() + 1 > task::kMaxTemplateGoals)) {
        // R misses the workspace (unsatisfiable), `G[a,inf] R` (every later goal would have to be in
        // R: not a lead path's constraint), or no goal is left.
        task.unguided.push_back(spec.to_string(w.origin));
        continue;
      }
      task.stay_within.push_back(TimedRegion{Region::box(lo, hi), w.interval.a, w.interval.b});
      if (later) {
        // The lead goes to the point of R nearest the start (kept 0.5 m inside), not R's middle: R
        // may be a whole room.
        // (plan_lead_path moves it, per order, onto the way from the goal before to the goal after.)
        TimedGoal g;
        g.region = Region::box(lo, hi);
        g.region.center = stay_inside(g.region).nearest(p0);
        // Arrive shortly before the stay begins, so that CandidatePlans puts the goals whose windows
        // close before it first (arriving earlier and leaving again would be outside R at a).
        g.a = std::max(0.0, w.interval.a - kStayArrival);
        g.b = w.interval.a;
        g.formula_node = w.origin;
        task.goals.push_back(g);
        task.dwell.push_back(0.0);
      }
      const bool always = stl::covers_lead(w.interval, task.goals);
      for (const Region& piece : outside_boxes(w.lo, w.hi, workspace.lo(), workspace.hi())) {
        // Goals may lie outside R (visited before a or after b), and so may the start when a > 0 (R is
        // reached by the goal above): only a start outside R at a = 0 decides here.
        const Region wide = grown(piece, kKeepOutMargin);
        const Region& r = !later && touches(wide, p0) ? piece : wide;
        if (!later && touches(r, p0)) continue;  // outside R (or at its edge) when it must be in: the cost
        if (always) {
          // For the whole lead path, an obstacle: the bare piece when the grown one touches a goal's
          // centre (a goal that overlaps R from outside it), none when the bare one does (the cost).
          if (const auto avoid = avoided(piece)) add_obstacle(task.lead_world, *avoid);
        } else {
          task.timed_keep_out.push_back(TimedRegion{r, w.interval.a, w.interval.b});
          ++task.outside_pieces;
        }
      }
    }
    for (std::size_t k = 0; k < task.keep_out.size(); ++k) {
      if (const auto avoid = avoided(task.keep_out[k])) {
        add_obstacle(task.lead_world, *avoid);
      } else {  // it touches the start or a goal: left to the cost, as a time-varying one is above
        detail::note_unguided(task.unguided, spec.to_string(tasks.guidance.lead_obstacle_origins[k]));
      }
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
    // The windows of the kept first alternatives; then the stay-withins' goals.
    task.goal_labels =
        goal_labels(std::span<const TimedGoal>(task.goals).first(template_goals_end), tasks.extra);
    for (std::size_t i = 0; i < template_goals_end; ++i) {  // a choice left with one region is a plain goal
      const bool choice = std::any_of(task.choices.begin(), task.choices.end(),
                                      [&](const TaskWorld::Choice& c) { return c.goal == i; });
      if (!choice && task.goal_labels[i].ends_with(" either"))
        task.goal_labels[i].resize(task.goal_labels[i].size() - 7);
    }
    for (std::size_t i = template_goals_end; i < task.goals.size(); ++i)
      task.goal_labels.push_back(window_label(i, task.goals[i]) + " in (stay-within)");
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

/// The precedences of a task's stay-within goals (beyond the paper): the goal S of `G[a,b] R`, a > 0
/// ("in R when the stay begins", window [a - kStayArrival, a]) comes after every other goal whose
/// window closes by a. This drops orders, never a trajectory: one that satisfies the task visits such
/// a goal g at t_g <= a and is in R at a, inside S's window, so it meets the order with g before S.
/// (An order with S before g would lead to R, away to g and back; spec-stay-within-4 never solved with
/// it.) `goals` are those of one of the task's alternatives (TaskWorld::goals_of): its stay goals last.
inline std::vector<task::KnownPrecedence> stay_precedences(const TaskWorld& task,
                                                           std::span<const TimedGoal> goals) {
  std::vector<task::KnownPrecedence> out;
  const std::size_t n = goals.size(), k = std::min(task.stay_goals(), goals.size());
  for (std::size_t s = n - k; s < n; ++s)
    for (std::size_t g = 0; g < n; ++g)
      if (g != s && goals[g].b <= goals[s].b)
        out.push_back({static_cast<int>(g), static_cast<int>(s),
                       "its window closes by the time the stay-within begins"});
  return out;
}

/// The precedences of a task's sequence steps (beyond the paper): step i of a sequence before step
/// i + 1 (TaskWorld::step_order). This drops orders, never a trajectory: one that satisfies
/// `F[a,b](R1 & F[c,d] R2)` is in R1 at some t1 in [a,b] and in R2 at some t2 in [t1+c, t1+d], inside
/// both goals' windows, with t1 <= t2 (c >= 0). Without it, where the windows overlap, the shortest
/// order could lead to the later step first (a visit that meets nothing), and an until's three-step
/// goal `!R2 U (R1 & F(R2 & F R3))` was led to R3 first.
inline std::vector<task::KnownPrecedence> step_precedences(const TaskWorld& task) {
  std::vector<task::KnownPrecedence> out;
  for (const auto& [i, j] : task.step_order)
    out.push_back({static_cast<int>(i), static_cast<int>(j), "the next step of its sequence"});
  return out;
}

/// The precedences of the goals the trajectory ends in (TimedGoal::last, a patrol to the end `G F R`;
/// beyond the paper): every other goal of `goals` before each of them. This drops orders, never a
/// trajectory: one that satisfies the task is in R at its last sample, after every other goal's visit.
inline std::vector<task::KnownPrecedence> last_precedences(std::span<const TimedGoal> goals) {
  std::vector<task::KnownPrecedence> out;
  for (std::size_t e = 0; e < goals.size(); ++e)
    for (std::size_t g = 0; g < goals.size() && goals[e].last; ++g)
      if (!goals[g].last)
        out.push_back({static_cast<int>(g), static_cast<int>(e),
                       "the trajectory ends in the region of the goal after"});
  return out;
}

/// Every precedence the task layer knows for `goals` (one of the task's alternatives): the sequence
/// steps', the stay-withins' and the last goals'.
inline std::vector<task::KnownPrecedence> known_precedences(const TaskWorld& task,
                                                            std::span<const TimedGoal> goals) {
  std::vector<task::KnownPrecedence> out = step_precedences(task);
  for (auto& p : stay_precedences(task, goals)) out.push_back(std::move(p));
  for (auto& p : last_precedences(goals)) out.push_back(std::move(p));
  return out;
}

/// The candidate orders of `goals`. The search ends at `deadline` (very many unconstrained goals have
/// more orders than any budget can enumerate; the best ones found are kept). When no order can meet
/// the deadlines even in straight lines at top speed, the precedence-respecting orders are planned
/// anyway: the user gets the best trajectory and satisfied = false. `known`: precedences of the task
/// layer (known_precedences).
inline OrderChoice candidate_orders(std::span<const TimedGoal> goals, const Vec2& p0, double max_speed,
                                    std::chrono::steady_clock::time_point deadline,
                                    std::vector<task::KnownPrecedence> known = {}) {
  OrderChoice c;
  if (goals.empty()) return c;
  task::CandidateOptions copt;
  copt.deadline = deadline;
  copt.known = std::move(known);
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
  if (n <= 1)
    return candidate_orders(std::span<const TimedGoal>(task.goals), p0, max_speed, deadline,
                            known_precedences(task, task.goals));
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
    OrderChoice c = candidate_orders(std::span<const TimedGoal>(goals), p0, max_speed, deadline,
                                     known_precedences(*task.branch_of(alt).first, goals));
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
