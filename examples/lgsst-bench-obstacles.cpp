// Per-iteration cost against the number of obstacles (issue 12): a 40 x 40 m map with N random boxes of
// 0.2 m (fixed seed; none within 1.5 m of the start or a goal), the Ackermann car, two goals. Writes each
// problem as obstacles-N.json (so lgsst-plan can replay it) and plans it with LG-SST-STL and SST-STL for
// a fixed number of iterations, printing iterations per second relative to the empty map.
// With --map CELLS the same boxes are also rasterised into a CELLS x CELLS occupancy grid (a binary PGM
// with its map_server YAML, obstacles-N-map.*) and that problem (workspace.map, no shapes) is planned too.
// Usage: lgsst-bench-obstacles [--iterations K] [--counts N1,N2,...] [--runs R] [--dir DIR] [--map CELLS]
//   defaults: 200000 iterations, counts 0,100,1000,5000,10000, 1 run (seeds 1..R), DIR = ., no map

#include <lgsst/core/random.hpp>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/planner.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_support.hpp"

namespace {

constexpr double kSide = 40.0;
constexpr double kBox = 0.2;

/// The benchmark problem with `n` boxes as problem-file JSON text (17 significant digits); with
/// map_cells > 0 the boxes go into an occupancy grid of map_cells^2 cells written next to `json_path`
/// (a box covers every cell it overlaps) and the workspace is that map.
std::string problem_text(int n, std::uint64_t iterations, int map_cells = 0,
                         const std::string& json_path = "") {
  const double start[2] = {2.0, 2.0};
  const double goals[2][2] = {{20.0, 20.0}, {36.0, 36.0}};
  lgsst::Rng rng(12345);
  std::ostringstream os;
  os.precision(17);
  std::vector<std::uint8_t> pixels;  // rows top to bottom, 254 free, 0 occupied
  const double res = map_cells > 0 ? kSide / map_cells : 0.0;
  if (map_cells > 0)
    pixels.assign(static_cast<std::size_t>(map_cells) * static_cast<std::size_t>(map_cells), 254);
  os << "{\n  \"name\": \"obstacles-" << n << (map_cells > 0 ? "-map" : "") << "\",\n  \"workspace\": {";
  if (map_cells > 0) {
    const std::string stem = json_path.substr(0, json_path.size() - 5);  // without ".json"
    const std::string base = stem.substr(stem.find_last_of('/') + 1);
    os << "\"map\": \"" << base << ".yaml\"";
    std::ofstream(stem + ".yaml")
        << "image: " << base << ".pgm\nresolution: " << res
        << "\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  } else {
    os << "\"x\": [0, " << kSide << "], \"y\": [0, " << kSide << "], \"obstacles\": [";
  }
  int placed = 0;
  while (placed < n) {
    const double x = rng.uniform(0.0, kSide - kBox);
    const double y = rng.uniform(0.0, kSide - kBox);
    auto near = [&](const double* c) {
      return std::hypot(x + 0.5 * kBox - c[0], y + 0.5 * kBox - c[1]) < 1.5;
    };
    if (near(start) || near(goals[0]) || near(goals[1])) continue;
    if (map_cells > 0) {
      const int c0 = static_cast<int>(std::floor(x / res)),
                c1 = static_cast<int>(std::ceil((x + kBox) / res));
      const int j0 = static_cast<int>(std::floor(y / res)),
                j1 = static_cast<int>(std::ceil((y + kBox) / res));
      for (int j = j0; j < std::min(j1, map_cells); ++j)
        for (int c = c0; c < std::min(c1, map_cells); ++c)
          pixels[static_cast<std::size_t>(map_cells - 1 - j) * static_cast<std::size_t>(map_cells) +
                 static_cast<std::size_t>(c)] = 0;
    } else {
      os << (placed == 0 ? "\n    " : ",\n    ") << "{\"type\": \"box\", \"min\": [" << x << ", " << y
         << "], \"max\": [" << x + kBox << ", " << y + kBox << "]}";
    }
    ++placed;
  }
  if (map_cells > 0) {
    const std::string stem = json_path.substr(0, json_path.size() - 5);
    std::ofstream img(stem + ".pgm", std::ios::binary);
    img << "P5\n" << map_cells << " " << map_cells << "\n255\n";
    img.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
    os << "},\n";
  } else {
    os << "]},\n";
  }
  os << "  \"robot\": {\"model\": \"ackermann\", \"wheelbase\": 0.4, \"speed\": [0.0, 2.0], "
        "\"steering\": [-0.5, 0.5]},\n"
     << "  \"start\": [" << start[0] << ", " << start[1] << ", 0.78539816339744828],\n"
     << "  \"spec\": \"F[0,60](dist((x,y),(" << goals[0][0] << "," << goals[0][1]
     << ")) <= 0.5) & F[0,120](dist((x,y),(" << goals[1][0] << "," << goals[1][1] << ")) <= 0.5)\",\n"
     << "  \"planner\": {\"time_limit\": 600, \"lead_iterations\": 30000, \"lead_margin\": 0.02, "
        "\"max_iterations\": "
     << iterations << "}\n}\n";
  return os.str();
}

struct Figure {
  double rate = 0;   // tree iterations per second (median over runs): iterations / tree_time
  double total = 0;  // iterations / planning time (median), everything included
  double first = 0;  // time to first solution (median; -1 none)
};

Figure run(const lgsst::io::Problem& problem, lgsst::Algorithm algorithm, int runs) {
  std::vector<double> rates, totals, firsts;
  for (int seed = 1; seed <= runs; ++seed) {
    lgsst::io::visit_model(problem.robot, [&](const auto& dynamics) {
      auto options = problem.planner;
      options.algorithm = algorithm;
      options.seed = static_cast<std::uint64_t>(seed);
      lgsst::PlanHooks hooks;
      const auto r = lgsst::plan(dynamics, problem.workspace, lgsst::io::start_state(dynamics, problem),
                                 lgsst::io::parse_spec(dynamics, problem), options, hooks);
      // The tree's own rate: iterations over the time spent inside the trees' runs (tree_time), so that
      // neither RRT* nor CandidatePlans count, nor the lead path of an order tried in a later slice.
      rates.push_back(r.statistics.tree_time > 0
                          ? static_cast<double>(r.statistics.iterations) / r.statistics.tree_time
                          : 0.0);
      totals.push_back(static_cast<double>(r.statistics.iterations) / r.statistics.planning_time);
      firsts.push_back(r.statistics.time_to_first_solution);
      return 0;
    });
  }
  return {lgsst::bench::stats_of(rates).median, lgsst::bench::stats_of(totals).median,
          lgsst::bench::stats_of(firsts).median};
}

std::vector<int> parse_counts(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t iterations = 200000;
  std::vector<int> counts = {0, 100, 1000, 5000, 10000};
  int runs = 1;
  std::string dir = ".";
  int map_cells = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      const std::string v = argv[++i];
      if (a == "--iterations")
        iterations = std::stoull(v);
      else if (a == "--counts")
        counts = parse_counts(v);
      else if (a == "--runs")
        runs = std::max(1, std::stoi(v));
      else if (a == "--dir")
        dir = v;
      else if (a == "--map")
        map_cells = std::max(0, std::stoi(v));
      else
        throw std::invalid_argument("unknown option " + a);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "lgsst-bench-obstacles: %s\nusage: lgsst-bench-obstacles [--iterations K] "
                 "[--counts N1,N2,...] [--runs R] [--dir DIR] [--map CELLS]\n",
                 e.what());
    return 2;
  }
  std::printf("%9s %12s %6s %12s %9s %12s %6s %12s %9s\n", "boxes", "LG tree/s", "rel", "LG total/s",
              "LG first", "SST tree/s", "rel", "SST total/s", "SST first");
  double base_lg = 0, base_sst = 0;
  for (const int n : counts) {
    const std::string text = problem_text(n, iterations);
    const std::string path = dir + "/obstacles-" + std::to_string(n) + ".json";
    std::ofstream(path) << text;
    const auto problem = lgsst::io::parse_problem_text(text);
    const Figure lg = run(problem, lgsst::Algorithm::LgSstStl, runs);
    const Figure sst = run(problem, lgsst::Algorithm::SstStl, runs);
    if (base_lg == 0) {
      base_lg = lg.rate;
      base_sst = sst.rate;
    }
    std::printf("%9d %12.0f %5.0f%% %12.0f %9.3f %12.0f %5.0f%% %12.0f %9.3f\n", n, lg.rate,
                100 * lg.rate / base_lg, lg.total, lg.first, sst.rate, 100 * sst.rate / base_sst, sst.total,
                sst.first);
    std::fflush(stdout);
    if (map_cells > 0) {
      const std::string mpath = dir + "/obstacles-" + std::to_string(n) + "-map.json";
      std::ofstream(mpath) << problem_text(n, iterations, map_cells, mpath);
      const auto mproblem = lgsst::io::load_problem(mpath);
      const Figure mlg = run(mproblem, lgsst::Algorithm::LgSstStl, runs);
      const Figure msst = run(mproblem, lgsst::Algorithm::SstStl, runs);
      std::printf("%5d map %12.0f %5.0f%% %12.0f %9.3f %12.0f %5.0f%% %12.0f %9.3f  (%d x %d cells)\n", n,
                  mlg.rate, 100 * mlg.rate / base_lg, mlg.total, mlg.first, msst.rate,
                  100 * msst.rate / base_sst, msst.total, msst.first, map_cells, map_cells);
      std::fflush(stdout);
    }
  }
  return 0;
}
