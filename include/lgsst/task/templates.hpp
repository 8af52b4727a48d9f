#pragma once
/// \file Task templates beyond the paper's fragment (issue 10): top-level conjuncts that become timed
/// goals of the lead path, besides the paper's reach `F[a,b] R`:
///
/// - reach-and-stay `F[a,b] G[c,d] R`: a goal R with window [a+c, b+c] (the stay must start then) and
///   a dwell of d - c (the schedule holds the robot there that long: geometric/timed_lead.hpp);
///   `F[a,b] G[c,inf] R` (stay to the end) the same goal without a dwell; `F[a,inf] G R` (settle in R
///   at any time after a) is R's value at the last sample: a goal like the patrol to the end's below;
/// - precedence `phi U[a,b] K`: K is a goal with window [a,b] (until needs K then); when phi keeps out
///   of a region D (`!D`, or D's outside written out), D is K's *door*: an obstacle for the lead
///   path's sub-paths before K (planner/geo_planner.hpp), free after; any other phi is left to the cost;
///   `phi U[a,b] (K & F[c,d] R)` (K, then R) adds R as a sequence step in [a+c, b+d], and a longer
///   `K & F[c,d](R2 & F[e,f] R3)` its steps the same way as a sequence does; `phi U[a,b] F[c,d] K`
///   is K in [a+c, b+d] with the same door (kept until K: stronger than until the until's instant);
/// - bounded recurrence `G[a,b] F[0,c] R`: unrolled into the fewest visits of R with fixed windows
///   such that every t in [a,b] has a visit in [t, t+c] (a sufficient condition, so fully guided);
///   `G[a,b] F[c,d] R` is `G[a+c,b+c] F[0,d-c] R` shifted (every t in [a,b] needs a visit in
///   [t+c, t+d]), and `G[a,b] F[c,inf] R` needs one visit from b + c on;
/// - patrol to the end `G F R` (`G[a,inf] F[0,inf] R`): on samples (FORMATS.md 2) every F window reaches
///   the last sample, so its value is R's at the last sample (or +inf before a): a goal R with window
///   [0, inf] that the trajectory ends in, visited after every other goal (TimedGoal::last); so are
///   `G F phi` and `F[a,inf] G phi` (window [a, inf]) with phi a chain of F and G over R whose windows
///   open at 0 (`G F G R`, `F G F R`: last_sample_body);
/// - bounded patrol to the end `G[a,inf] F[0,c] R`: the bounded recurrence's visits over [a, T], T the
///   latest window opening of the other goals, the last visit a goal the trajectory ends in
///   (task::compile, which knows every other goal);
/// - chains of G are read folded (`G[a,b] G[c,d]` is `G[a+c, b+d]`, stl::fold_chain) in recurrences,
///   reach-and-stays and the patrol to the end;
/// - nested reach `F[a,b] F[c,d] R` (any depth): R with window [a+c, b+d]; an `F` chain before a
///   sequence, a reach-and-stay or an either-or is folded the same way;
/// - sequence `F[a,b](R1 & F[c,d] R2)`, nested to any depth (`F[a,b](R1 & F[c,d](R2 & F[e,f] R3))`):
///   goal R1 in [a,b], R2 in [a+c, b+d], R3 in [a+c+e, b+d+f], ... (where each can be, given when
///   the one before can be; the delay between consecutive visits is left to the offline check:
///   partly guided).
///
/// - either-or `F[a,b](R1 | R2 | ...)` (every disjunct a region) and `F[a,b] R1 | F[c,d] R2 | ...`
///   (every disjunct a reach, or an either-or itself): one goal with alternatives, each a region and
///   its window; the high-level planner plans each combination of alternatives times each visiting
///   order, ranked together (planner/task_world.hpp). At most kMaxAlternatives combinations: a choice
///   that would exceed it stays unguided.
///
/// Stay-withins `G[a,b] R` and task-level disjunctions `phi1 | phi2` need the workspace or the model's
/// signal names: planner/task_world.hpp compiles them.
///
/// Goals only guide: the formula planned and checked stays the original one.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lgsst/core/geometry.hpp"
#include "lgsst/stl/fragment.hpp"

namespace lgsst::task {

/// Which template a goal comes from.
enum class Template { Reach, ReachAndStay, Precedence, Recurrence, Sequence, Choice, End };

inline const char* to_string(Template t) {
  switch (t) {
    case Template::Reach:
      return "reach";
    case Template::ReachAndStay:
      return "reach-and-stay";
    case Template::Precedence:
      return "precedence";
    case Template::Sequence:
      return "sequence";
    case Template::Choice:
      return "either-or";
    case Template::End:
      return "patrol to the end";
    default:
      return "recurrence";
  }
}

/// A goal compiled from one template.
struct TemplateGoal {
  TimedGoal goal;  ///< goal.formula_node: the original top-level conjunct
  Template kind = Template::Reach;
  double dwell = 0.0;          ///< reach-and-stay: seconds to stay in the region
  std::optional<Region> door;  ///< precedence `!D U K`: the region D kept out of until K
  std::vector<TimedGoal>
      alternatives;  ///< either-or: every (region, window) that meets it (goal is the first)
};

/// Most combinations of either-or alternatives the planner enumerates (each times the visiting orders).
inline constexpr std::size_t kMaxAlternatives = 64;

/// The planner's trees track at most 32 goals (kinodynamic::LayeredSst): templates that would exceed it stay
/// unguided.
inline constexpr std::size_t kMaxTemplateGoals = 32;

/// Visit windows of bounded recurrence `G[a,b] F[0,c] R`: m = floor((b - a) / c) + 1 visits (the
/// fewest with room to spare; one more when that leaves windows narrower than c / 2), visit k
/// (0-based) in [L_k, L_k + w] with w = c - (b - a) / m,
/// L_k = a + c - w + k (c - w). Consecutive visits are at most c apart, the first by a + c, the last
/// from b on, so every t in [a, b] sees a visit within [t, t + c]. c = inf (`G[a,b] F R`): one visit
/// in [b, inf). Empty when c <= 0 or more than `max_visits` would be needed.
inline std::vector<std::pair<double, double>> recurrence_windows(double a, double b, double c,
                                                                 std::size_t max_visits = kMaxTemplateGoals) {
  std::vector<std::pair<double, double>> out;
  if (!(c > 0) || !std::isfinite(b) || !(b >= a)) return out;
  if (std::isinf(c)) {  // (b - a) / c = 0 below would give w = inf and windows of inf - inf = NaN
    out.emplace_back(b, c);
    return out;
  }
  if ((b - a) / c >= static_cast<double>(max_visits)) return out;
  auto m = static_cast<std::size_t>(std::floor((b - a) / c)) + 1;
  // Windows narrower than c / 2 are hard to meet, above all for two recurrences at once (both
  // regions in the same narrow windows): one more visit widens them.
  if (c - (b - a) / static_cast<double>(m) < 0.5 * c) ++m;
  const double w = c - (b - a) / static_cast<double>(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double lo = a + c - w + static_cast<double>(k) * (c - w);
    out.emplace_back(lo, lo + w);
  }
  return out;
}

/// The alternatives of an either-or conjunct `id`: `F[a,b](R1 | R2 | ...)` gives (R_k, [a,b]) for every
/// region R_k of the (flattened) disjunction; a disjunction of such and of reaches `F[c,d] R` gives all
/// of theirs. Empty when any disjunct is something else.
inline std::vector<TimedGoal> either_or(const stl::Formula& f, int id, std::size_t xi, std::size_t yi,
                                        const stl::Clip& within = {}) {
  using stl::Kind;
  std::vector<TimedGoal> out;
  bool all = true;
  // The regions of the disjunction under F node `ev` (one region, or a disjunction of regions), an F
  // chain below it folded.
  auto regions_under = [&](int ev) {
    const auto chain = stl::fold_chain(f, ev, Kind::Eventually);
    stl::for_each_postorder(
        f, chain.body,
        [&](int v) {
          if (!all || f.node(v).kind == Kind::Or) return;
          if (const auto r = stl::detail::region_of(f, v, xi, yi, false, within)) {
            TimedGoal g;
            g.region = *r;
            g.a = chain.interval.a;
            g.b = chain.interval.b;
            out.push_back(g);
          } else {
            all = false;
          }
        },
        [&](int v) { return all && f.node(v).kind == Kind::Or; });
  };
  const stl::Node& n = f.node(id);
  if (n.kind == Kind::Eventually && f.node(stl::fold_chain(f, id, Kind::Eventually).body).kind == Kind::Or) {
    regions_under(id);
  } else if (n.kind == Kind::Or) {
    stl::for_each_postorder(
        f, id,
        [&](int v) {
          if (!all || f.node(v).kind == Kind::Or) return;
          if (f.node(v).kind == Kind::Eventually)
            regions_under(v);
          else
            all = false;
        },
        [&](int v) { return all && f.node(v).kind == Kind::Or; });
  } else {
    return {};
  }
  if (!all) return {};
  return out;
}

/// One step of a sequence: a region and the window it can be visited in.
struct SequenceStep {
  Region region;
  double a = 0.0, b = 0.0;
};

/// The steps of a sequence body `body` whose first step has window [a,b]: `R1 & F[c,d](R2 & ...)`,
/// each step a region and the next F (either order; the next F's own F chain folded), the last a
/// region. Step k+1's window is step k's shifted by the F's bounds (where it can be, given when the
/// one before can be). Empty when `body` is not such a chain; one step when it is a region. (A box is
/// itself a conjunction: every body is tried as a region first.)
inline std::vector<SequenceStep> sequence_steps(const stl::Formula& f, int body, double a, double b,
                                                std::size_t xi, std::size_t yi,
                                                const stl::Clip& within = {}) {
  using stl::Kind;
  std::vector<SequenceStep> out;
  for (;;) {
    if (const auto r = stl::detail::region_of(f, body, xi, yi, false, within)) {
      out.push_back({*r, a, b});
      return out;
    }
    const auto kids = f.children(body);
    if (f.node(body).kind != Kind::And || kids.size() != 2) return {};
    const bool first_is_next = f.node(kids[0]).kind == Kind::Eventually;
    const int next = first_is_next ? kids[0] : kids[1];
    const auto r = stl::detail::region_of(f, first_is_next ? kids[1] : kids[0], xi, yi, false, within);
    if (f.node(next).kind != Kind::Eventually || !r) return {};
    out.push_back({*r, a, b});
    const auto chain = stl::fold_chain(f, next, Kind::Eventually);
    a += chain.interval.a;
    b += chain.interval.b;
    body = chain.body;
  }
}

/// The node whose value a chain of F and G, every window opening at 0, takes at the last sample: on
/// samples (FORMATS.md 2) each window is cut to the last sample alone there. -1 when a window opens
/// later (then it is empty at the last sample).
inline int last_sample_body(const stl::Formula& f, int id) {
  for (;; id = f.child(id, 0)) {
    const stl::Node& n = f.node(id);
    if (n.kind != stl::Kind::Eventually && n.kind != stl::Kind::Always) return id;
    if (n.interval.a != 0.0) return -1;
  }
}

/// The goals of top-level conjunct `id` of `f` (one of the templates above), empty if it is none.
inline std::vector<TemplateGoal> template_goals(const stl::Formula& f, int id, std::size_t xi, std::size_t yi,
                                                const stl::Clip& within = {}) {
  using stl::Kind;
  std::vector<TemplateGoal> out;
  const stl::Node& n = f.node(id);
  auto add = [&](const Region& r, double a, double b, Template kind, double dwell,
                 std::optional<Region> door = std::nullopt) {
    TemplateGoal g;
    g.goal.region = r;
    g.goal.a = a;
    g.goal.b = b;
    g.goal.formula_node = id;
    g.goal.last = kind == Template::End;
    g.kind = kind;
    g.dwell = dwell;
    g.door = door;
    out.push_back(g);
  };
  // F[a,b] F[c,d] phi is F[a+c, b+d] phi: the chain folded (fbody is `id` itself when it is no F).
  const stl::Chain fchain = stl::fold_chain(f, id, Kind::Eventually);
  const double fa = fchain.interval.a, fb = fchain.interval.b;
  const int fbody = fchain.body;
  const bool folded = fchain.depth >= 2;
  if (n.kind == Kind::Eventually && f.node(fbody).kind == Kind::Always) {
    // F[a,b] G[c,d] G[e,f] R is F[a,b] G[c+e, d+f] R (a G chain folded: stl::Chain).
    const stl::Chain stay = stl::fold_chain(f, fbody, Kind::Always);
    const stl::Interval m = stay.interval;
    if (std::isinf(fb) && m.is_default()) {
      // F[a,inf] G[0,inf] phi: G phi at t is phi's least value from t to the last sample, so the
      // latest t, the last sample, gives the largest, phi's value there (the trajectory lasting
      // until a). With phi = R, or a chain of F and G over R (last_sample_body), a goal from a on
      // that the trajectory ends in, after every other goal: the patrol to the end's (below).
      const int body = last_sample_body(f, stay.body);
      if (body < 0) return out;
      if (const auto r = stl::detail::region_of(f, body, xi, yi, false, within)) {
        add(*r, fa, kInf, body == stay.body ? Template::ReachAndStay : Template::End, 0.0);
        out.back().goal.last = true;
      }
      return out;
    }
    // G[c,inf] (and G): stay from the visit to the end. The windows are cut at the last sample
    // (FORMATS.md 2), so a trajectory that ends at the visit, or stays on from it, meets it: a
    // goal with no dwell, the trajectory's last (an order that leaves R afterwards fails the check).
    const double dwell = std::isfinite(m.b) ? m.b - m.a : 0.0;
    if (const auto r = stl::detail::region_of(f, stay.body, xi, yi, false, within))
      add(*r, fa + m.a, fb + m.a, Template::ReachAndStay, dwell);
    return out;
  }
  if (n.kind == Kind::Eventually && (folded || f.node(fbody).kind == Kind::And) &&
      f.node(fbody).kind != Kind::Or) {  // F F (R1 | R2): an either-or below
    const auto steps = sequence_steps(f, fbody, fa, fb, xi, yi, within);
    if (steps.empty() || (steps.size() == 1 && !folded)) return {};  // F[a,b](R): the paper's reach
    for (const auto& s : steps)
      add(s.region, s.a, s.b, steps.size() == 1 ? Template::Reach : Template::Sequence, 0.0);
    return out;
  }
  if (auto choice = either_or(f, id, xi, yi, within); choice.size() >= 2) {
    add(choice.front().region, choice.front().a, choice.front().b, Template::Choice, 0.0);
    for (auto& g : choice) g.formula_node = id;
    out.back().alternatives = std::move(choice);
    return out;
  }
  if (n.kind == Kind::Until) {
    const int phi = f.child(id, 0), psi = f.child(id, 1);
    const auto door = f.node(phi).kind == Kind::Not
                          ? stl::detail::region_of(f, f.child(phi, 0), xi, yi, false, within)
                          : stl::detail::region_of(f, phi, xi, yi, /*complement=*/true);
    // phi U[a,b] F[c,d] K: K from some t' in [a,b] on, within [t'+c, t'+d], so in [a+c, b+d]; phi
    // kept until K's visit is a stronger condition (t' <= the visit), and the precedence's own.
    const auto chain = stl::fold_chain(f, psi, Kind::Eventually);
    const double ua = n.interval.a + chain.interval.a, ub = n.interval.b + chain.interval.b;
    const int goal = chain.body;
    if (const auto key = stl::detail::region_of(f, goal, xi, yi, false, within)) {
      add(*key, ua, ub, Template::Precedence, 0.0, door);
    } else if (const auto steps = sequence_steps(f, goal, ua, ub, xi, yi, within); steps.size() >= 2) {
      // psi = K & F[c,d](...): K with the door, then the rest as sequence steps.
      add(steps.front().region, steps.front().a, steps.front().b, Template::Precedence, 0.0, door);
      for (std::size_t k = 1; k < steps.size(); ++k)
        add(steps[k].region, steps[k].a, steps[k].b, Template::Sequence, 0.0);
    }
  } else if (const stl::Chain every = stl::fold_chain(f, id, Kind::Always);
             every.depth > 0 && std::isinf(every.interval.b)) {
    // G[a,inf] F[0,inf] phi: phi at the last sample (the file comment), which for R, or a chain of F
    // and G over R (G F G R), is R's value there: a visit as the trajectory's end.
    const stl::Chain visit = stl::fold_chain(f, every.body, Kind::Eventually);
    const int body = visit.depth > 0 && visit.interval.is_default() ? last_sample_body(f, visit.body) : -1;
    if (body >= 0)
      if (const auto r = stl::detail::region_of(f, body, xi, yi, false, within))
        add(*r, 0.0, kInf, Template::End, 0.0);
  } else if (every.depth > 0) {
    // G and F chains folded (stl::Chain): G[a,b] G[c,d] F[e,f] F[g,h] R is read G[a+c, b+d] F[e+g, f+h] R.
    const stl::Chain visit = stl::fold_chain(f, every.body, Kind::Eventually);
    if (visit.depth == 0) return out;
    const stl::Interval g = every.interval, m = visit.interval;
    // G[a,b] F[c,d]: every t in [a,b] needs a visit in [t+c, t+d], i.e. every s = t + c in
    // [a+c, b+c] one in [s, s + (d-c)]: the recurrence with F[0, d-c], shifted by c.
    if (const auto r = stl::detail::region_of(f, visit.body, xi, yi, false, within))
      for (const auto& [lo, hi] : recurrence_windows(g.a + m.a, g.b + m.a, m.b - m.a))
        add(*r, lo, hi, Template::Recurrence, 0.0);
  }
  return out;
}

/// A bounded patrol to the end `G[a,inf] F[0,c] R` (chains folded, c finite): on samples every t >= a
/// up to the end needs a visit within [t, t + c], the windows cut at the last sample, so also a visit
/// at the end. Its region, a and c; nullopt for anything else.
struct PatrolToEnd {
  Region region;
  double a = 0.0, c = 0.0;
};

inline std::optional<PatrolToEnd> patrol_to_end(const stl::Formula& f, int id, std::size_t xi, std::size_t yi,
                                                const stl::Clip& within = {}) {
  const stl::Chain every = stl::fold_chain(f, id, stl::Kind::Always);
  if (every.depth == 0 || std::isfinite(every.interval.b) || !std::isfinite(every.interval.a))
    return std::nullopt;
  const stl::Chain visit = stl::fold_chain(f, every.body, stl::Kind::Eventually);
  if (visit.depth == 0 || visit.interval.a != 0.0 || !std::isfinite(visit.interval.b) ||
      !(visit.interval.b > 0))
    return std::nullopt;
  const auto r = stl::detail::region_of(f, visit.body, xi, yi, false, within);
  if (!r) return std::nullopt;
  return PatrolToEnd{*r, every.interval.a, visit.interval.b};
}

/// What the task layer compiles a specification into: the guidance of stl::guidance plus the goals of
/// the templates, appended to the fragment's goals (in conjunct order).
struct Tasks {
  stl::Guidance guidance;           ///< guidance.fragment.goals: every goal, the templates' included
  std::vector<TemplateGoal> extra;  ///< the goals the templates added (for pictures and lgsst-lead)
};

/// Compiles `f` over signals xi, yi; a conjunct turned into template goals leaves the unguided list.
inline Tasks compile(const stl::Formula& f, std::size_t xi, std::size_t yi, const stl::Clip& within = {}) {
  Tasks t;
  t.guidance = stl::guidance(f, xi, yi, within);
  if (f.empty() || f.root() < 0) return t;
  std::vector<std::string> still;
  std::vector<std::string> guided_text;
  std::size_t combinations = 1;  // of the either-or alternatives so far
  // Bounded patrols to the end (conjunct, patrol): unrolled once every other goal is known.
  std::vector<std::pair<int, PatrolToEnd>> patrols;
  for (int id : t.guidance.fragment.other_conjuncts) {
    auto goals = template_goals(f, id, xi, yi, within);
    if (goals.empty())
      if (auto p = patrol_to_end(f, id, xi, yi, within)) patrols.emplace_back(id, *p);
    if (goals.empty() || t.guidance.fragment.goals.size() + goals.size() > kMaxTemplateGoals) continue;
    // Windows summed past the doubles' range (F[1e308,1e308] F[1e308,1e308] R opens at inf): no goal.
    if (std::any_of(goals.begin(), goals.end(),
                    [](const TemplateGoal& g) { return !std::isfinite(g.goal.a); }))
      continue;
    if (goals.front().kind == Template::Choice) {
      if (combinations * goals.front().alternatives.size() > kMaxAlternatives) continue;
      combinations *= goals.front().alternatives.size();
    }
    guided_text.push_back(f.to_string(id));
    for (auto& g : goals) {
      t.guidance.fragment.goals.push_back(g.goal);
      t.extra.push_back(std::move(g));
    }
  }
  // G[a,inf] F[0,c] R: when the trajectory ends is the planner's choice, and it may end as soon as the
  // other goals are met. The visits are those of the bounded recurrence over [a, T], T the latest
  // window opening of the other goals (the earliest the last of them can be met), and the last visit
  // is a goal the trajectory ends in (TimedGoal::last, after every other goal): visits at most c apart
  // from a on and the end in R, a sufficient condition. (T the latest window end instead, every goal
  // bounded: 117 against 118 of 180 runs, 2 lost; docs/benchmarks.md.)
  double latest = 0.0;
  for (const auto& g : t.guidance.fragment.goals) latest = std::max(latest, g.a);
  for (const auto& [id, p] : patrols) {
    const auto windows = recurrence_windows(p.a, std::max(latest, p.a), p.c);
    if (windows.empty() || t.guidance.fragment.goals.size() + windows.size() > kMaxTemplateGoals) continue;
    guided_text.push_back(f.to_string(id));
    for (std::size_t k = 0; k < windows.size(); ++k) {
      TemplateGoal g;
      g.goal.region = p.region;
      g.goal.a = windows[k].first;
      g.goal.b = windows[k].second;
      g.goal.formula_node = id;
      g.goal.last = k + 1 == windows.size();
      g.kind = g.goal.last ? Template::End : Template::Recurrence;
      t.guidance.fragment.goals.push_back(g.goal);
      t.extra.push_back(std::move(g));
    }
  }
  for (auto& u : t.guidance.unguided)
    if (std::find(guided_text.begin(), guided_text.end(), u) == guided_text.end())
      still.push_back(std::move(u));
  t.guidance.unguided = std::move(still);
  return t;
}

}  // namespace lgsst::task
