// lgsst-plan: plans a problem file (docs/formats.md sections 3-5).
//   lgsst-plan PROBLEM.json [--out RESULT.json] [--svg PICTURE.svg] [--seed N] [--time-limit S]
//              [--algorithm A] [--threads N] [--svg-tree-edges N|all|none] [--quiet]
// Exit status: 0 satisfied, 1 not satisfied within the limit (result still written), 2 bad input.
// SIGINT or SIGTERM stops planning: the best result so far is written as at the time limit and the
// status is as above; a second signal quits at once with status 128 + signal (stop_signal.hpp).

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <lgsst/io/plan_problem.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/io/svg.hpp>
#include <lgsst/planner.hpp>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "cli.hpp"
#include "stop_signal.hpp"

namespace {

constexpr const char* kUsage =
    "usage: lgsst-plan PROBLEM.json [--out RESULT.json] [--svg PICTURE.svg] [--seed N] [--time-limit S]\n"
    "                  [--algorithm lg-sst-stl|sst-stl] [--threads N] [--svg-tree-edges N|all|none] "
    "[--quiet]\n"
    "  --svg-tree-edges  tree edges drawn in the picture, evenly chosen (default 800; all; none); the\n"
    "                    trajectory, goals and obstacles are always drawn in full\n"
    "  SIGINT/SIGTERM    stop planning and write the best result so far (a second signal quits at once)\n";

struct Args {
  std::string problem;
  std::optional<std::string> out, svg;
  std::optional<std::uint64_t> seed;
  std::optional<double> time_limit;
  std::optional<std::string> algorithm;
  std::optional<int> threads;
  std::size_t svg_tree_edges = lgsst::io::SvgScene::kDefaultTreeEdges;
  bool quiet = false;
};

using lgsst::cli::UsageError;

using lgsst::cli::parse_number;

Args parse_args(int argc, char** argv) {
  Args parsed = lgsst::cli::parse_problem_args<Args>(
      argc, argv, kUsage, [](Args& a, const std::string& arg, auto&& value) {
        if (arg == "--out") {
          a.out = value();
        } else if (arg == "--svg") {
          a.svg = value();
        } else if (arg == "--seed") {
          a.seed = parse_number<std::uint64_t>(arg, value());
        } else if (arg == "--time-limit") {
          a.time_limit = lgsst::cli::parse_time_limit(arg, value());
        } else if (arg == "--algorithm") {
          a.algorithm = value();
          if (*a.algorithm != "lg-sst-stl" && *a.algorithm != "sst-stl")
            throw UsageError{"--algorithm must be lg-sst-stl or sst-stl, got \"" + *a.algorithm + "\""};
        } else if (arg == "--threads") {
          const std::string text = value();
          a.threads = parse_number<int>(arg, text);
          if (*a.threads < 1 || *a.threads > 1024)
            throw UsageError{"--threads must be in [1, 1024], got " + text};
        } else if (arg == "--svg-tree-edges") {
          const std::string text = value();
          if (text == "all")
            a.svg_tree_edges = lgsst::io::SvgScene::kAllTreeEdges;
          else if (text == "none")
            a.svg_tree_edges = 0;
          else
            a.svg_tree_edges = parse_number<std::size_t>(arg, text);
        } else if (arg == "--quiet") {
          a.quiet = true;
        } else {
          return false;
        }
        return true;
      });
  if (parsed.out && parsed.svg && *parsed.out == *parsed.svg)
    throw UsageError{"--out and --svg name the same file " + *parsed.out};
  return parsed;
}

/// Fails early (before planning for seconds) when an output file cannot be written: its directory
/// is missing or not writable, or the path is a directory. Leaves nothing behind.
void check_writable(const std::string& flag, const std::string& path) {
  std::error_code ec;
  if (path.empty()) throw lgsst::Error(flag + ": empty file name");
  const std::string named = flag + ": cannot write " + lgsst::printable(path) + ": ";
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) throw lgsst::Error(named + std::strerror(EISDIR));
  // /dev/null, a FIFO, ...: written in place (write_file_atomic); opening a FIFO here would block.
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) return;
  const std::string probe = path + ".tmp";  // the name write_file_atomic / SvgScene::write use
  const bool existed = std::filesystem::exists(probe, ec);
  errno = 0;
  {
    std::ofstream f(probe, std::ios::binary | std::ios::app);
    if (!f) throw lgsst::Error(named + std::strerror(errno != 0 ? errno : EACCES));
  }
  if (!existed) std::remove(probe.c_str());
}

std::string format_order(const std::vector<int>& order) {
  std::string s = "[";
  for (std::size_t i = 0; i < order.size(); ++i) s += (i ? " " : "") + std::to_string(order[i]);
  return s + "]";
}

using lgsst::cli::fmt;

/// Reports a result planned by lgsst::io::plan_problem: writes --out and --svg, prints the summary line.
template <lgsst::Dynamics D>
int report(const D& dynamics, const typename D::State& start, const lgsst::PlanResult<D>& result,
           const lgsst::io::Problem& problem, const Args& args, bool progress) {
  const lgsst::PlannerOptions& options = problem.planner;
  if (progress) std::fputc('\n', stderr);

  if (args.out) {
    lgsst::io::write_file_atomic(*args.out, lgsst::io::result_text(lgsst::io::result_json(
                                                dynamics, result, problem.name, options.seed)));
  }
  if (args.svg) {
    lgsst::io::SvgScene scene(problem.workspace.lo(), problem.workspace.hi());
    scene.set_title(problem.name + " - " + lgsst::to_string(result.algorithm) + ", seed " +
                    std::to_string(options.seed) + (result.satisfied ? ", satisfied" : ", NOT satisfied") +
                    ", robustness " + fmt(result.robustness));
    scene.add_workspace(problem.workspace);
    if (result.diagnostics->lead)
      scene.add_lead_path(*result.diagnostics->lead, options.sampler_radius, options.propagation_radius);
    scene.set_tree_label("tree (" + std::to_string(result.statistics.tree_states) + " states)");
    scene.add_tree(result.diagnostics->tree_edges, args.svg_tree_edges);
    scene.add_keep_out(result.diagnostics->keep_out);
    scene.add_timed_keep_out(result.diagnostics->timed_keep_out, result.diagnostics->timed_labels);
    scene.add_stay_within(result.diagnostics->stay_within, result.diagnostics->stay_labels);
    scene.add_goals(result.diagnostics->goals, result.diagnostics->goal_labels);
    std::vector<lgsst::Vec2> points;
    for (const auto& s : result.trajectory.states) points.push_back(dynamics.position(s));
    scene.add_trajectory(points, result.trajectory.times);
    scene.add_start(dynamics.position(start), start.size() > 2 && dynamics.is_angle(2) ? start[2] : 0.0);
    try {
      scene.write(*args.svg);
    } catch (...) {
      if (args.out) std::remove(args.out->c_str());  // exit 2 leaves no output behind
      throw;
    }
  }
  std::printf(
      "%s %s seed %llu: %s, robustness %s, cost %s, first solution %s s, %.3f s, %llu iterations, "
      "%zu states, order %s of %zu candidates (%zu tried)\n",
      lgsst::printable(problem.name).c_str(), lgsst::to_string(result.algorithm),
      static_cast<unsigned long long>(options.seed), result.satisfied ? "satisfied" : "NOT satisfied",
      fmt(result.robustness, 6).c_str(), fmt(result.cost, 6).c_str(),
      result.statistics.time_to_first_solution >= 0 ? fmt(result.statistics.time_to_first_solution, 3).c_str()
                                                    : "-",
      result.statistics.planning_time, static_cast<unsigned long long>(result.statistics.iterations),
      result.statistics.tree_states, format_order(result.chosen).c_str(), result.statistics.candidates,
      result.statistics.tried);
  if (!result.unguided_conjuncts.empty() && !args.quiet) {
    std::string line = "unguided conjuncts (no task template; planned by the cost and the unguided job):";
    for (std::size_t i = 0; i < result.unguided_conjuncts.size(); ++i)
      line += (i ? " ; " : " ") + result.unguided_conjuncts[i];
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  if (!result.notes.empty() && !args.quiet) std::fprintf(stderr, "note: %s\n", result.notes.c_str());
  if (const char* sig = lgsst::cli::stop_signal_name(); sig != nullptr && !args.quiet)
    std::fprintf(stderr, "stopped by %s after %.3f s: the best trajectory so far was written\n", sig,
                 result.statistics.planning_time);
  if (!args.quiet) {
    if (args.out) std::fprintf(stderr, "wrote result %s\n", args.out->c_str());
    if (args.svg) std::fprintf(stderr, "wrote picture %s\n", args.svg->c_str());
  }
  return result.satisfied ? 0 : 1;
}

int run(lgsst::io::Problem problem, const Args& args) {
  problem.planner.cancel = lgsst::cli::install_stop_handlers();  // SIGINT/SIGTERM: stop as at the time limit
  lgsst::PlanHooks hooks;
  hooks.diagnostics = args.svg.has_value();  // the picture needs the lead path, goals and regions
  hooks.collect_tree = args.svg.has_value() && args.svg_tree_edges > 0;
  const bool progress = !args.quiet && isatty(STDERR_FILENO) != 0;
  double next_line = 0.0;
  if (progress) {
    hooks.on_progress = [&](const lgsst::ProgressSample& s) {
      if (s.time < next_line) return;
      next_line = s.time + 0.25;
      std::fprintf(stderr, "\r%6.2f s  %10llu iterations  %8zu states  best robustness %-10s %s", s.time,
                   static_cast<unsigned long long>(s.iterations), s.tree_states,
                   fmt(s.best_robustness).c_str(), s.solved ? "satisfied" : "");
      std::fflush(stderr);
    };
  }
  return lgsst::io::plan_problem(problem, hooks,
                                 [&](const auto& dynamics, const auto& start, const auto& result) {
                                   return report(dynamics, start, result, problem, args, progress);
                                 });
}

}  // namespace

int main(int argc, char** argv) {
  return lgsst::cli::guarded_main(
      "lgsst-plan", kUsage, [&] { return parse_args(argc, argv); },
      [&](const Args& args) {
        lgsst::io::Problem problem = lgsst::io::load_problem(args.problem);
        if (args.seed) problem.planner.seed = *args.seed;
        if (args.time_limit) problem.planner.time_limit = *args.time_limit;
        if (args.algorithm)
          problem.planner.algorithm =
              *args.algorithm == "sst-stl" ? lgsst::Algorithm::SstStl : lgsst::Algorithm::LgSstStl;
        if (args.threads) problem.planner.threads = *args.threads;
        if (args.out) check_writable("--out", *args.out);
        if (args.svg) check_writable("--svg", *args.svg);
        return run(problem, args);
      });
}
