// lgsst-bench: runs planners on a problem file N times and writes an OMPL benchmark log (docs/formats.md
// section 5).
//   lgsst-bench PROBLEM.json [--runs N] [--time-limit S] [--algorithms A,B] [--log FILE.log]
// Runs every chosen algorithm with seeds 1..N, one thread each, the time limit per run; writes the log
// that OMPL's ompl_benchmark_statistics.py turns into its SQLite database (and Planner Arena into plots),
// prints a summary table to stdout and one progress line per run to stderr.
// Exit status: 0 ok, 2 bad input (or the log cannot be written).
// SIGINT or SIGTERM stops the run in progress (the planner's cancellation hook) and writes the log of
// the runs that had finished: the interrupted run is left out (it did not get the time limit the log
// states, so its numbers would not compare with the others), planners without a finished run are left
// out, and the exit status is 0. A second signal quits at once with status 128 + signal.
//
// Log contents (see docs/benchmarks.md):
//   run properties: time REAL (planning time, s), solved BOOLEAN (the returned trajectory satisfies the
//   specification), status ENUM (OMPL's PlannerStatus: Exact solution / Approximate solution / Timeout),
//   graph states INTEGER (tree nodes at the end, over every order tried), iterations INTEGER,
//   best cost REAL (the paper's cost J of the returned satisfying trajectory; inf = NULL if none),
//   robustness REAL (offline robustness of the returned trajectory; -inf = NULL), time to first solution
//   REAL (NULL if none), solution length REAL (length of the trajectory in the plane, m), memory REAL
//   (peak growth of the heap in use during the run, glibc mallinfo2, MiB: unlike the process RSS it can
//   be attributed to one run inside one process), plus seed, iterations per second, trajectory cost,
//   solution duration, solution segments, candidate orders and orders tried (io::BenchColumn).
//   progress properties (every 0.05 s on a fixed grid, see io::resample_progress): time, best cost,
//   robustness (of the best trajectory so far), graph states, iterations.

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <lgsst/io/benchmark_log.hpp>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/planner.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "cli.hpp"
#include "stop_signal.hpp"

namespace {

constexpr const char* kUsage =
    "usage: lgsst-bench PROBLEM.json [--runs N] [--time-limit S] [--algorithms A,B] [--log FILE.log]\n"
    "  --runs N          runs per algorithm, seeds 1..N (default 10)\n"
    "  --time-limit S    seconds per run (default: the problem's planner.time_limit)\n"
    "  --algorithms A,B  comma-separated, from lg-sst-stl, sst-stl (default lg-sst-stl,sst-stl); a\n"
    "                    -kdtree suffix (lg-sst-stl-kdtree) runs the same planner on nanoflann k-d trees\n"
    "                    instead of the grid indexes: the same decisions, to compare their speed\n"
    "  --log FILE.log    OMPL benchmark log to write (default: <problem name>.log in the current folder)\n";

constexpr double kProgressPeriod = 0.05;  // the log's progress grid (s)
constexpr double kSamplePeriod = 0.005;   // how often the planner reports progress (s)

/// One planner of the benchmark: an algorithm and the SST trees' neighbour indexes.
struct BenchPlanner {
  lgsst::Algorithm algorithm;
  bool kdtree = false;
  std::string name() const { return lgsst::to_string(algorithm) + std::string(kdtree ? "-kdtree" : ""); }
  bool operator==(const BenchPlanner&) const = default;
};

struct Args {
  std::string problem;
  int runs = 10;
  std::optional<double> time_limit;
  std::vector<BenchPlanner> algorithms{{lgsst::Algorithm::LgSstStl}, {lgsst::Algorithm::SstStl}};
  std::optional<std::string> log;
};

using lgsst::cli::UsageError;

std::vector<BenchPlanner> parse_algorithms(const std::string& text) {
  std::vector<BenchPlanner> out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t comma = text.find(',', pos);
    const std::string name = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    BenchPlanner a{lgsst::Algorithm::LgSstStl};
    std::string base = name;
    if (constexpr std::string_view kSuffix = "-kdtree";
        base.size() > kSuffix.size() && base.ends_with(kSuffix)) {
      a.kdtree = true;
      base.resize(base.size() - kSuffix.size());
    }
    if (base == "lg-sst-stl")
      a.algorithm = lgsst::Algorithm::LgSstStl;
    else if (base == "sst-stl")
      a.algorithm = lgsst::Algorithm::SstStl;
    else
      throw UsageError{"--algorithms: unknown algorithm \"" + name +
                       "\" (expected lg-sst-stl, sst-stl, lg-sst-stl-kdtree or sst-stl-kdtree)"};
    if (std::find(out.begin(), out.end(), a) != out.end())
      throw UsageError{"--algorithms: \"" + name + "\" given twice"};
    out.push_back(a);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

Args parse_args(int argc, char** argv) {
  return lgsst::cli::parse_bench_args<Args>(argc, argv, kUsage,
                                            [](Args& a, const std::string& arg, auto&& value) {
                                              if (arg != "--algorithms") return false;
                                              a.algorithms = parse_algorithms(value());
                                              return true;
                                            });
}

using namespace lgsst::bench;  // NOLINT(google-build-using-namespace): this program's own helpers
using lgsst::cli::fmt;

std::string num17(double v) {
  return lgsst::format_number(v);  // the shortest text that reads back to v (OMPL's reader parses it)
}

std::string cpu_info() {
  std::ifstream f("/proc/cpuinfo");
  std::string line, model;
  int cpus = 0;
  while (std::getline(f, line)) {
    if (line.rfind("model name", 0) == 0) {
      ++cpus;
      if (model.empty()) {
        const auto colon = line.find(':');
        if (colon != std::string::npos) model = line.substr(colon + 1);
        while (!model.empty() && model.front() == ' ') model.erase(model.begin());
      }
    }
  }
  std::string out;
  if (!model.empty()) out += "model name: " + model + "\n";
  out +=
      "logical cpus: " + std::to_string(cpus > 0 ? cpus : static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN))) +
      "\n";
  return out;
}

/// Every planner option under its problem-file key (docs/formats.md section 3.5; the seed as the
/// range of seeds run), and how the benchmark ran: neighbour index and progress period.
std::vector<std::pair<std::string, std::string>> common_properties(const lgsst::PlannerOptions& o, int runs,
                                                                   bool kdtree) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const lgsst::OptionSpec& s : lgsst::planner_options())
    out.emplace_back(s.name == "seed" ? "seeds" : std::string(s.name),
                     s.name == "seed" ? "1.." + std::to_string(runs) : lgsst::option_text(s, o));
  out.emplace_back("neighbour_index", kdtree ? "kdtree" : "grid");
  out.emplace_back("progress_period", num17(kProgressPeriod));
  return out;
}

template <lgsst::Dynamics D>
int run(const D& dynamics, const lgsst::io::Problem& problem, const Args& args) {
  using Clock = std::chrono::steady_clock;
  const auto start = lgsst::io::start_state(dynamics, problem);
  const auto formula = lgsst::io::parse_spec(dynamics, problem);
  lgsst::PlannerOptions base = problem.planner;
  if (args.time_limit) base.time_limit = *args.time_limit;
  base.threads = 1;
  base.cancel = lgsst::cli::install_stop_handlers();  // SIGINT/SIGTERM: stop, log the finished runs
  const auto stopped = [&] { return base.cancel->load(); };

  lgsst::io::BenchmarkLog log;
  log.experiment = one_word(problem.name, std::filesystem::path(args.problem).stem().string());
  log.hostname = host_name();
  log.date = now_text();
  log.cpuinfo = cpu_info();
  log.seed = 1;
  log.time_limit = base.time_limit;
  log.memory_limit = 0;
  log.run_count = args.runs;
  log.enums.push_back(lgsst::io::ompl_status_enum());
  {
    std::ostringstream setup;
    setup << "problem file: " << args.problem << "\n"
          << "name: " << problem.name << "\n"
          << "spec: " << problem.spec << "\n"
          << "workspace: x [" << problem.workspace.lo().x() << ", " << problem.workspace.hi().x() << "], y ["
          << problem.workspace.lo().y() << ", " << problem.workspace.hi().y() << "], "
          << problem.workspace.obstacles().size() << " obstacles, robot radius " << problem.robot.radius
          << "\n"
          << "robot: " << problem.robot.model << ", wheelbase " << problem.robot.wheelbase << ", speed ["
          << problem.robot.speed[0] << ", " << problem.robot.speed[1] << "], steering ["
          << problem.robot.steering[0] << ", " << problem.robot.steering[1] << "]\n"
          << "start:";
    for (double v : problem.start) setup << " " << num17(v);
    setup << "\nseeds 1.." << args.runs << ", one thread per run, progress every " << kProgressPeriod
          << " s\n";
    log.setup = setup.str();
  }
  log.properties.push_back({"problem_file", "TEXT", args.problem});
  log.properties.push_back({"robot_model", "TEXT", problem.robot.model});
  log.properties.push_back({"obstacles", "INTEGER", std::to_string(problem.workspace.obstacles().size())});
  if (problem.spec.find(" = ") == std::string::npos &&
      problem.spec.find_first_of("\r\n") == std::string::npos)
    log.properties.push_back({"spec", "TEXT", problem.spec});

  const std::string log_path = args.log ? *args.log : log.experiment + ".log";
  const auto count = static_cast<std::size_t>(std::max(1.0, std::round(base.time_limit / kProgressPeriod)));
  const auto t_all = Clock::now();

  std::vector<Summary> summaries;

  for (const BenchPlanner& bench_planner : args.algorithms) {
    lgsst::PlannerOptions options = base;
    options.algorithm = bench_planner.algorithm;
    lgsst::io::LogPlanner planner;
    planner.name = bench_planner.name();
    planner.common = common_properties(options, args.runs, bench_planner.kdtree);
    planner.run_properties = lgsst::io::bench_run_properties();
    planner.progress_properties = lgsst::io::bench_progress_properties();
    Summary summary;
    summary.name = planner.name;
    for (int i = 1; i <= args.runs; ++i) {
      options.seed = static_cast<std::uint64_t>(i);
      // Progress is taken 10x finer than the log's grid, so that the first sample reporting a solution
      // bounds the time to first solution within a few milliseconds (see `first` below).
      lgsst::PlanHooks hooks;
      hooks.progress_period = kSamplePeriod;
      hooks.diagnostics = true;  // the progress samples
      // Memory: the peak growth of the heap in use, sampled from the progress hook (the planner thread
      // calls it, the last time before the trees are freed) about every kProgressPeriod, less often
      // when a sample costs more than 0.5% of that (HeapPeak).
      HeapPeak heap(kProgressPeriod);
      hooks.on_progress = [&](const lgsst::ProgressSample& s) { heap.maybe_sample(s.time); };
      lgsst::PlanResult<D> r;
      try {
        r = bench_planner.kdtree ? lgsst::plan<D, lgsst::spatial::UseKdTree>(dynamics, problem.workspace,
                                                                             start, formula, options, hooks)
                                 : lgsst::plan(dynamics, problem.workspace, start, formula, options, hooks);
      } catch (const lgsst::InvalidArgument& e) {
        throw lgsst::ProblemError("/" + (e.field().empty() ? std::string("planner") : e.field()), e.what());
      }
      if (stopped()) {
        std::fprintf(stderr, "[%s %d/%d] seed %d: stopped by %s after %.2f s, not logged\n",
                     planner.name.c_str(), i, args.runs, i, lgsst::cli::stop_signal_name(),
                     r.statistics.planning_time);
        break;
      }
      double length = 0;
      for (std::size_t k = 1; k < r.trajectory.states.size(); ++k)
        length += (dynamics.position(r.trajectory.states[k]) - dynamics.position(r.trajectory.states[k - 1]))
                      .norm();
      const double rate = r.statistics.planning_time > 0
                              ? static_cast<double>(r.statistics.iterations) / r.statistics.planning_time
                              : std::nan("");
      // Time to first solution, as the planner measured it when the satisfying node was found.
      const double first =
          r.statistics.time_to_first_solution >= 0 ? r.statistics.time_to_first_solution : lgsst::kInf;
      const lgsst::io::LogStatus status = r.satisfied ? lgsst::io::LogStatus::ExactSolution
                                          : r.trajectory.states.size() > 1
                                              ? lgsst::io::LogStatus::ApproximateSolution
                                              : lgsst::io::LogStatus::Timeout;
      using C = lgsst::io::BenchColumn;
      using lgsst::io::at;
      std::vector<double> row = lgsst::io::bench_run_row();
      at(row, C::Time) = r.statistics.planning_time;
      at(row, C::Solved) = r.satisfied ? 1 : 0;
      at(row, C::Status) = static_cast<double>(static_cast<int>(status));
      at(row, C::GraphStates) = static_cast<double>(r.statistics.tree_states);
      at(row, C::Iterations) = static_cast<double>(r.statistics.iterations);
      at(row, C::BestCost) = r.satisfied ? r.cost : lgsst::kInf;
      at(row, C::Robustness) = r.robustness;
      at(row, C::FirstSolution) = std::isfinite(first) ? first : std::nan("");
      at(row, C::Length) = length;
      at(row, C::Memory) = heap.growth_mib();
      at(row, C::Seed) = static_cast<double>(i);
      at(row, C::Rate) = rate;
      at(row, C::TrajectoryCost) = r.cost;
      at(row, C::Duration) = r.trajectory.times.empty() ? 0.0 : r.trajectory.times.back();
      at(row, C::Segments) = static_cast<double>(r.trajectory.controls.size());
      at(row, C::Candidates) = static_cast<double>(r.statistics.candidates);
      at(row, C::Tried) = static_cast<double>(r.statistics.tried);
      planner.runs.push_back(std::move(row));

      std::vector<std::vector<double>> samples;
      samples.reserve(r.diagnostics->progress.size());
      for (const auto& s : r.diagnostics->progress) {
        if (!samples.empty() && !(s.time > samples.back()[0])) continue;
        samples.push_back({s.time, s.solved ? s.best_cost : lgsst::kInf, s.best_robustness,
                           static_cast<double>(s.tree_states), static_cast<double>(s.iterations)});
      }
      planner.progress.push_back(lgsst::io::resample_progress(samples, {lgsst::kInf, -lgsst::kInf, 1.0, 0.0},
                                                              kProgressPeriod, count));

      if (r.satisfied) ++summary.solved;
      summary.first.push_back(std::isfinite(first) ? first : std::nan(""));
      summary.rho.push_back(r.robustness);
      summary.states.push_back(static_cast<double>(r.statistics.tree_states));
      summary.rate.push_back(rate);

      std::fprintf(
          stderr, "[%s %d/%d] seed %d: %s, robustness %s, first solution %s s, %zu states, %s it/s, %.2f s\n",
          planner.name.c_str(), i, args.runs, i, r.satisfied ? "satisfied" : "NOT satisfied",
          fmt(r.robustness).c_str(), std::isfinite(first) ? fmt(first, 3).c_str() : "-",
          r.statistics.tree_states, fmt(rate, 3).c_str(), r.statistics.planning_time);
      if (std::isfinite(first) != r.satisfied)
        std::fprintf(
            stderr,
            "  warning: the planner %s a solution but the returned trajectory is %s (robustness %s)\n",
            std::isfinite(first) ? "reported" : "did not report",
            r.satisfied ? "satisfying" : "not satisfying", num17(r.robustness).c_str());
    }
    if (!planner.runs.empty()) {
      summary.runs = static_cast<int>(planner.runs.size());
      log.planners.push_back(std::move(planner));
      summaries.push_back(std::move(summary));
    }
    if (stopped()) break;
  }
  if (stopped()) {
    // Planners may have finished different numbers of runs: the optional "runs per planner" line
    // then says nothing rather than something wrong (each planner still states its own count).
    bool same = true;
    for (const auto& pl : log.planners) same = same && pl.runs.size() == log.planners.front().runs.size();
    log.run_count = log.planners.empty() ? 0
                    : same               ? static_cast<std::int64_t>(log.planners.front().runs.size())
                                         : -1;
    std::fprintf(
        stderr, "stopped by %s: logging the %zu finished run%s\n", lgsst::cli::stop_signal_name(),
        [&] {
          std::size_t n = 0;
          for (const auto& pl : log.planners) n += pl.runs.size();
          return n;
        }(),
        log.planners.size() == 1 && log.planners.front().runs.size() == 1 ? "" : "s");
  }
  log.total_time = std::chrono::duration<double>(Clock::now() - t_all).count();
  lgsst::io::write_file_atomic(log_path, lgsst::io::benchmark_log_text(log));

  std::printf("%s: %d runs per planner, %.3g s each, log %s\n", log.experiment.c_str(), args.runs,
              base.time_limit, log_path.c_str());
  print_summary(summaries);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return lgsst::cli::problem_main("lgsst-bench", kUsage, argc, argv, parse_args,
                                  [](const auto&... a) { return run(a...); });
}
