// lgsst-lead PROBLEM.json [--svg OUT.svg] [--seed N] [--order K] [--bench]
//
// The first two parts of the paper's method on a problem file, without the kinodynamic planner:
// CandidatePlans (Alg. 2) lists the visiting orders that survive the precedence and deadline tests, and
// GeoPlanner (Alg. 3) plans the lead path of the best one (or of --order K) with its 2n-1 layers. The SVG
// shows the layers, the sampler band (s_r) and the propagation band (r_prop) of the problem's planner
// options.
// --bench times the per-iteration queries the planner makes (distance, layer assignment, sampling).
//
// Exit status: 0 ok, 1 no order meets the deadlines or no lead path was found, 2 bad input.

#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/svg.hpp>
#include <lgsst/planner/geo_planner.hpp>
#include <lgsst/planner/task_world.hpp>
#include <lgsst/stl/stl.hpp>
#include <lgsst/task/candidate_plans.hpp>
#include <lgsst/task/templates.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

constexpr const char* kUsage =
    "usage: lgsst-lead PROBLEM.json [--svg OUT.svg] [--seed N] [--order K] [--bench]\n"
    "  prints the candidate visiting orders (Alg. 2) and plans the lead path (Alg. 3) of the best one\n";

struct Args {
  std::string problem;
  std::optional<std::string> svg;
  std::optional<std::uint64_t> seed;
  std::size_t order = 0;
  bool bench = false;
};

using lgsst::cli::UsageError;

Args parse_args(int argc, char** argv) {
  return lgsst::cli::parse_problem_args<Args>(
      argc, argv, kUsage, [](Args& a, const std::string& arg, auto&& value) {
        auto number = [&](const std::string& v) -> std::uint64_t {
          char* end = nullptr;
          errno = 0;
          const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
          if (v.empty() || *end != '\0' || errno != 0 || v[0] == '-')
            throw UsageError{arg + ": not a non-negative integer: " + v};
          return n;
        };
        if (arg == "--svg") {
          a.svg = value();
        } else if (arg == "--seed") {
          a.seed = number(value());
        } else if (arg == "--order") {
          a.order = static_cast<std::size_t>(number(value()));
        } else if (arg == "--bench") {
          a.bench = true;
        } else {
          return false;
        }
        return true;
      });
}

/// The lead-path seed lgsst::plan derives for order k (planner/high_level.hpp), so pictures match.
std::uint64_t lead_seed(std::uint64_t seed, std::uint64_t order) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (1000 + order + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::string order_text(const std::vector<int>& order) {
  std::string s;
  for (int g : order) s += (s.empty() ? "G" : " -> G") + std::to_string(g);
  return s;
}

std::string point_text(const lgsst::Vec2& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
  return buf;
}

/// "disc centre (x, y) radius r", "box [x0, x1] x [y0, y1]" or "polygon (x, y) (x, y) ...".
std::string region_text(const lgsst::Region& r) {
  char buf[160];
  if (r.kind == lgsst::Region::Kind::Circle) {
    std::snprintf(buf, sizeof buf, "disc centre (%g, %g) radius %g", r.center.x(), r.center.y(), r.radius);
    return buf;
  }
  if (r.kind == lgsst::Region::Kind::Box) {
    std::snprintf(buf, sizeof buf, "box [%g, %g] x [%g, %g]", r.min.x(), r.max.x(), r.min.y(), r.max.y());
    return buf;
  }
  std::string out = "polygon";
  for (const auto& v : r.polygon_vertices()) {
    std::snprintf(buf, sizeof buf, " (%g, %g)", v.x(), v.y());
    out += buf;
  }
  return out;
}

std::string window(const lgsst::TimedGoal& g) {
  char buf[64];
  if (g.bounded())
    std::snprintf(buf, sizeof buf, "[%g, %g]", g.a, g.b);
  else
    std::snprintf(buf, sizeof buf, "[%g, inf)", g.a);
  return buf;
}

/// ns per call of f over `n` calls, the best of 25 repetitions (the machine may be shared); f returns
/// something to keep the optimiser honest.
template <class F>
double time_ns(std::size_t n, F&& f) {
  double best = 1e300;
  double sink = 0;
  for (int rep = 0; rep < 25; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) sink += f(i);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n));
  }
  if (sink == 12345.678) std::puts("");  // never true in practice
  return best;
}

void bench(const lgsst::geometric::LeadPath& lead, const lgsst::world::Workspace& ws, double s_r,
           double r_prop) {
  using lgsst::Vec2;
  constexpr std::size_t kN = 1 << 16;
  lgsst::Rng rng(12345);
  std::vector<Vec2> anywhere(kN), near(kN);
  for (auto& p : anywhere)
    p = Vec2(rng.uniform(ws.lo().x(), ws.hi().x()), rng.uniform(ws.lo().y(), ws.hi().y()));
  // Points the planner actually asks about: samples of the sampler, spread to r_prop.
  for (auto& p : near) {
    lead.sample(rng, r_prop, p);
  }
  const auto [gx, gy] = lead.grid_size();
  std::printf(
      "\nbenchmark (best of 25 runs of %zu queries each; grid %d x %d cells, %.2f primitives per cell on "
      "average):\n",
      kN, gx, gy, lead.mean_candidates());
  for (int pass = 0; pass < 2; ++pass) {
    const auto& pts = pass == 0 ? near : anywhere;
    const char* where = pass == 0 ? "within r_prop of the path" : "uniform in the workspace ";
    const double d = time_ns(kN, [&](std::size_t i) { return lead.distance(pts[i]); });
    const double l =
        time_ns(kN, [&](std::size_t i) { return static_cast<double>(lead.assign_layer(pts[i])); });
    const double b = time_ns(kN, [&](std::size_t i) {
      const auto r = lead.assign_layer_and_distance(pts[i]);
      return r.second + r.first;
    });
    const double e = time_ns(kN, [&](std::size_t i) {
      const auto r = lead.assign_layer_and_distance_exhaustive(pts[i]);
      return r.second + r.first;
    });
    std::printf("  %s: distance %.1f ns, assign_layer %.1f ns, both %.1f ns (exhaustive loop %.1f ns)\n",
                where, d, l, b, e);
  }
  Vec2 out;
  const double s =
      time_ns(kN, [&](std::size_t) { return static_cast<double>(lead.sample(rng, s_r, out)) + out.x(); });
  std::printf("  sample (Alg. 5, s_r = %g m): %.1f ns\n", s_r, s);
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kBuilds = 20;
  for (int i = 0; i < kBuilds; ++i) {
    lgsst::geometric::LeadPath copy(lead.subpaths(), lead.goal_regions());
    if (copy.num_layers() != lead.num_layers()) std::puts("?");
  }
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / kBuilds;
  std::printf("  construction (primitives + grid): %.2f ms\n", build_ms);
}

template <class Model>
int run(const Model& model, const lgsst::io::Problem& problem, const Args& args) {
  using lgsst::Vec2;
  const auto formula = lgsst::io::parse_spec(model, problem);
  int xi = -1, yi = -1;
  const auto names = model.state_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "x") xi = static_cast<int>(i);
    if (names[i] == "y") yi = static_cast<int>(i);
  }
  // The compiled tasks (task/templates.hpp): the fragment's goals, then the templates' goals.
  lgsst::task::Tasks tasks;
  if (xi >= 0 && yi >= 0)
    tasks = lgsst::task::compile(formula, static_cast<std::size_t>(xi), static_cast<std::size_t>(yi),
                                 lgsst::stl::Clip{problem.workspace.lo(), problem.workspace.hi()});
  const Vec2 start(problem.start[0], problem.start[1]);
  // The task exactly as the planner compiles it (planner/task_world.hpp): the goals (either-or goals
  // without their alternatives outside the workspace), the lead world, doors, waits.
  const lgsst::TaskWorld task = lgsst::compile_task(model, problem.workspace, formula, start);
  const std::vector<lgsst::TimedGoal>& goals = task.goals;
  const std::size_t first_stay = goals.size() - task.stay_goals();
  const std::size_t first_template = first_stay - std::min(first_stay, tasks.extra.size());
  const std::vector<std::string>& labels = task.goal_labels;  // as lgsst-plan draws them
  const double heading =
      problem.start.size() > 2 && model.is_angle(2) ? problem.start[2] : 0.0;  // 0: no heading
  const auto& popt = problem.planner;
  const std::uint64_t seed = args.seed ? *args.seed : popt.seed;

  std::printf("%s: %zu goal%s (compiled tasks), max speed %g m/s\n", lgsst::printable(problem.name).c_str(),
              goals.size(), goals.size() == 1 ? "" : "s", model.max_speed());
  for (std::size_t k = 0; k < task.branches.size(); ++k) {
    // A task-level disjunction: each branch (one conjunction) with its own goals and keep-outs.
    const lgsst::TaskWorld& b = task.branches[k];
    std::printf("  branch %zu (%zu alternative%s):\n", k, b.alternatives(), b.alternatives() == 1 ? "" : "s");
    for (std::size_t i = 0; i < b.goals.size(); ++i) {
      const auto& r = b.goals[i].region;
      std::printf("    %s: %s\n", b.goal_labels[i].c_str(), region_text(r).c_str());
    }
    for (const auto& c : b.choices)
      std::printf("    G%zu: either of %zu regions\n", c.goal, c.alternatives.size());
    std::printf("    %zu keep-out%s, %zu door%s, %zu keep-out piece%s for a while, %zu stay-within%s\n",
                b.keep_out.size(), b.keep_out.size() == 1 ? "" : "s", b.doors.size(),
                b.doors.size() == 1 ? "" : "s", b.timed_keep_out.size(),
                b.timed_keep_out.size() == 1 ? "" : "s", b.stay_within.size(),
                b.stay_within.size() == 1 ? "" : "s");
  }
  for (std::size_t i = 0; task.branches.empty() && i < goals.size(); ++i) {
    const auto& r = goals[i].region;
    std::string what = "reach";
    if (i >= first_stay) {
      what = "stay-within: be in it when the stay begins";
    } else if (i >= first_template) {
      const auto& t = tasks.extra[i - first_template];
      what = lgsst::task::to_string(t.kind);
      if (t.dwell > 0) what += ", dwell " + lgsst::cli::fmt(t.dwell) + " s";
      for (const auto& c : task.choices)
        if (c.goal == i) what += ", " + std::to_string(c.alternatives.size()) + " regions (below)";
    }
    std::printf("  G%zu: %s, window %s (%s)\n", i, region_text(r).c_str(), window(goals[i]).c_str(),
                what.c_str());
    std::vector<lgsst::TimedGoal> alternatives;  // as the planner keeps them (inside the workspace)
    for (const auto& c : task.choices)
      if (c.goal == i) alternatives = c.alternatives;
    for (std::size_t a = 1; a < alternatives.size(); ++a) {
      std::printf("    or %s, window %s\n", region_text(alternatives[a].region).c_str(),
                  window(alternatives[a]).c_str());
    }
  }
  for (const auto& k :
       task.branches.empty() ? tasks.guidance.keep_outs : std::vector<lgsst::stl::KeepOut>{}) {
    const auto& r = k.region;
    std::printf("  keep-out during [%g, %s]: %s\n", k.interval.a,
                std::isinf(k.interval.b) ? "inf" : lgsst::cli::fmt(k.interval.b).c_str(),
                region_text(r).c_str());
  }
  for (const auto& d : task.doors) {
    const auto& r = d.region;
    std::printf("  door of G%zu (shut for the sub-paths before it, grown by %g m): %s\n", d.key,
                lgsst::kKeepOutMargin, region_text(r).c_str());
  }
  for (std::size_t i = 0; i + task.outside_pieces < task.timed_keep_out.size(); ++i)
    std::printf("  time-varying keep-out during [%g, %g]: the schedule waits before it\n",
                task.timed_keep_out[i].a, task.timed_keep_out[i].b);
  for (const auto& w : task.stay_within) {
    const auto& r = w.region;
    std::printf("  stay within box [%g, %g] x [%g, %g] during [%g, %s]: %s\n", r.min.x(), r.max.x(),
                r.min.y(), r.max.y(), w.a, std::isinf(w.b) ? "inf" : lgsst::cli::fmt(w.b).c_str(),
                w.a == 0 && std::isinf(w.b) ? "its outside is an obstacle of the lead path"
                                            : "the schedule waits before leaving it (or its outside is an "
                                              "obstacle when the interval covers every goal)");
  }
  for (const auto& u : task.unguided) std::printf("  unguided: %s\n", u.c_str());

  lgsst::io::SvgScene scene(problem.workspace);
  scene.add_workspace(problem.workspace);
  // The keep-outs of the task (of the branch of alternative `alt` of a task-level disjunction).
  auto draw_world = [&](std::size_t alt) {
    const lgsst::TaskWorld& w = *task.branch_of(alt).first;
    const auto timed = lgsst::picture_timed_keep_outs(w);
    scene.add_keep_out(w.keep_out);
    scene.add_timed_keep_out(timed.first, timed.second);
    const auto stay = lgsst::picture_stay_within(w);
    scene.add_stay_within(stay.first, stay.second);
  };
  scene.add_start(start, heading);
  int status = 0;
  if (goals.empty()) {
    std::printf("the specification has no F[a,b](region) conjuncts: no lead path\n");
    scene.set_title(problem.name + ": no goals of the fragment");
    draw_world(0);
  } else {
    const auto e0 = std::chrono::steady_clock::now();
    // As the planner enumerates them (every alternative of the either-or goals, ranked together), with
    // no time budget.
    const auto choice =
        lgsst::candidate_orders(task, start, model.max_speed(), e0 + std::chrono::hours(24 * 365));
    const auto& plans = choice.plans;
    const double enumeration_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - e0).count();
    std::printf("\ncandidate orders (Alg. 2 + straight-line deadline test, enumerated in %.1f ms):\n%s\n",
                enumeration_ms, plans.explanation.c_str());
    if (task.alternatives() > 1) std::printf("%s\n", choice.notes.c_str());
    for (std::size_t k = 0; k < plans.orders.size() && k < 20; ++k) {
      const auto& o = plans.orders[k];
      std::string alt;
      if (task.alternatives() > 1) alt = "alternative " + std::to_string(o.alternative) + ": ";
      std::printf("  #%zu %s%-40s length >= %7.3f m, last goal at t >= %7.3f s\n", k, alt.c_str(),
                  order_text(o.order).c_str(), o.lower_bound, o.earliest_finish);
    }
    if (plans.orders.size() > 20) std::printf("  ... %zu more\n", plans.orders.size() - 20);

    if (plans.orders.empty()) {
      scene.set_title(problem.name + ": no visiting order meets the deadlines");
      draw_world(0);
      scene.add_goals(goals, labels);
      status = 1;
    } else if (args.order >= plans.orders.size()) {
      throw lgsst::InvalidArgument("--order " + std::to_string(args.order) + ": there are only " +
                                   std::to_string(plans.orders.size()) + " candidate orders");
    } else {
      const auto& chosen = plans.orders[args.order];
      const std::vector<lgsst::TimedGoal> chosen_goals =
          task.goals_of(static_cast<std::size_t>(chosen.alternative));
      lgsst::geometric::RrtStarOptions ropt;
      ropt.iterations = popt.lead_iterations;
      ropt.margin = popt.lead_margin;
      lgsst::Rng rng(lead_seed(seed, args.order));
      try {
        const auto t0 = std::chrono::steady_clock::now();
        const lgsst::TaskWorld& branch = *task.branch_of(static_cast<std::size_t>(chosen.alternative)).first;
        const auto lead = lgsst::plan_lead_path(branch, chosen_goals, start, chosen.order, ropt, rng);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf(
            "\nlead path for order #%zu (%s): %d layers, length %.3f m (straight-line bound %.3f m), planned "
            "in "
            "%.1f ms (%d RRT* iterations per sub-path)\n",
            args.order, order_text(chosen.order).c_str(), lead.num_layers(), lead.length(),
            chosen.lower_bound, ms, ropt.iterations);
        const auto times = lead.arrival_times(model.max_speed());
        for (std::size_t i = 0; i < lead.subpaths().size(); ++i) {
          const int g = chosen.order[i];
          // A stay-within's goal is targeted per order (plan_lead_path): say where.
          std::string target;
          if (static_cast<std::size_t>(g) >=
              chosen_goals.size() - std::min(branch.stay_goals(), chosen_goals.size()))
            target = " (target " + point_text(lead.subpaths()[i].back()) + ")";
          std::printf(
              "  layer %2zu: sub-path to G%d%s, %zu vertices; at top speed G%d is reached at t = %.2f s "
              "(window %s)\n",
              2 * i, g, target.c_str(), lead.subpaths()[i].size(), g, times[i],
              window(chosen_goals[static_cast<std::size_t>(g)]).c_str());
          if (i + 1 < lead.subpaths().size()) std::printf("  layer %2zu: region of G%d\n", 2 * i + 1, g);
        }
        if (popt.timed_lead) {
          // The schedule the sampler draws times from (geometric/timed_lead.hpp), as the planner builds it.
          const auto schedule = lgsst::schedule_lead_path(branch, chosen_goals, lead, chosen.order,
                                                          popt.nominal_speed * model.max_speed());
          std::printf("schedule at %g m/s (nominal_speed %g of the top speed):\n",
                      popt.nominal_speed * model.max_speed(), popt.nominal_speed);
          for (std::size_t i = 0; i < lead.subpaths().size(); ++i) {
            const auto& ks = schedule.knot_lengths(i);
            const auto& kt = schedule.knot_times(i);
            std::printf("  sub-path %zu: leave at t = %.2f s", i, schedule.departures()[i]);
            const double v = popt.nominal_speed * model.max_speed();
            for (std::size_t k = 1; k + 1 < ks.size(); k += 2)
              std::printf(", %s %.2f-%.2f m along it from t = %.2f to %.2f s",
                          kt[k + 1] - kt[k] > 1.001 * (ks[k + 1] - ks[k]) / v ? "wait" : "cross", ks[k],
                          ks[k + 1], kt[k], kt[k + 1]);
            std::printf(", arrive at G%d at t = %.2f s", chosen.order[i], schedule.arrivals()[i]);
            if (schedule.dwells()[i] > 0) std::printf(", stay %.2f s", schedule.dwells()[i]);
            std::printf("\n");
          }
        }
        std::string arrows = order_text(chosen.order);
        for (std::size_t k = 0; (k = arrows.find("->", k)) != std::string::npos;)
          arrows.replace(k, 2, "\u2192");
        scene.set_title(problem.name + ": lead path for order " + arrows + " (" +
                        std::to_string(lead.num_layers()) + " layers)");
        scene.add_lead_path(lead, popt.sampler_radius, popt.propagation_radius);
        draw_world(static_cast<std::size_t>(chosen.alternative));
        auto drawn = lgsst::picture_goals(task, static_cast<std::size_t>(chosen.alternative));
        lgsst::mark_lead_targets(lead, drawn.first);
        scene.add_goals(drawn.first, drawn.second);
        scene.add_note("candidate orders: " + std::to_string(plans.orders.size()) + " of " +
                       std::to_string(plans.permutations) + " permutations");
        scene.add_note("lead path length " + std::to_string(lead.length()).substr(0, 6) + " m");
        if (args.bench) bench(lead, problem.workspace, popt.sampler_radius, popt.propagation_radius);
      } catch (const lgsst::ProblemError&) {
        throw;
      } catch (const lgsst::Error& e) {
        std::printf("\nno lead path: %s\n", e.what());
        scene.set_title(problem.name + ": no lead path found");
        draw_world(static_cast<std::size_t>(chosen.alternative));
        scene.add_goals(goals, labels);
        status = 1;
      }
    }
  }
  if (args.svg) {
    scene.write(*args.svg);
    std::printf("\nwrote %s\n", args.svg->c_str());
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return lgsst::cli::problem_main("lgsst-lead", kUsage, argc, argv, parse_args,
                                  [](const auto&... a) { return run(a...); });
}
