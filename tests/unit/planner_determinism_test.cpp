// Determinism across refactors: for the paper's three experiments and seeds 1-5 with a fixed
// iteration budget (one thread, so the result does not depend on the clock), a hash of the returned
// trajectory (every control, duration, sample time and sample state, bit for bit) must equal the
// constants recorded from commit 33dc2ee (the base of the restructuring of issue 11), re-recorded
// once for an intended change (see the table).
//
// Tagged [determinism] and not [e2e]: 15 runs of 200,000 iterations take about a minute, too slow
// under valgrind (CI runs [e2e] there). Set LGSST_PRINT_HASHES=1 to print the hashes (to re-record
// them after an intended change of behaviour; say which commit they come from).

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/planner.hpp>
#include <string>

#include "catch.hpp"

namespace {

// FNV-1a, 64 bits, over raw bytes.
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 0x100000001b3ULL;
    }
  }
  void number(double v) { bytes(&v, sizeof v); }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
};

std::uint64_t trajectory_hash(const std::string& name, std::uint64_t seed) {
  auto problem =
      lgsst::io::load_problem(std::string(LGSST_SOURCE_DIR) + "/examples/problems/" + name + ".json");
  problem.planner.seed = seed;
  problem.planner.max_iterations = 200000;
  problem.planner.time_limit = 1e6;
  problem.planner.threads = 1;
  const lgsst::dynamics::Ackermann car(problem.robot.wheelbase, problem.robot.speed, problem.robot.steering);
  const auto r = lgsst::plan(car, problem.workspace, lgsst::io::start_state(car, problem),
                             lgsst::io::parse_spec(car, problem), problem.planner);
  Fnv1a f;
  f.integer(static_cast<std::int64_t>(r.trajectory.controls.size()));
  for (const auto& u : r.trajectory.controls)
    for (int i = 0; i < u.size(); ++i) f.number(u[i]);
  for (int d : r.trajectory.durations) f.integer(d);
  f.integer(static_cast<std::int64_t>(r.trajectory.states.size()));
  for (double t : r.trajectory.times) f.number(t);
  for (const auto& x : r.trajectory.states)
    for (int i = 0; i < x.size(); ++i) f.number(x[i]);
  return f.h;
}

}  // namespace

TEST_CASE("the paper's experiments give bit-identical trajectories (recorded hashes)", "[determinism]") {
  struct Row {
    const char* name;
    std::uint64_t seed;
    std::uint64_t hash;
  };
  // Recorded at commit 33dc2ee (before issue 11's restructuring), Release build, g++ 12, x86-64;
  // re-recorded when LG-SST-STL's layer choice changed on purpose (issue 12: a node joins the nearest
  // layer it may join, kinodynamic/layered_sst.hpp child_layer(); unchanged otherwise since 33dc2ee).
  // Experiment 2's re-recorded once more when SST's witness test changed on purpose (a node that can
  // no longer satisfy never displaces one that can, LayeredSst::locally_best; twenty-third session):
  // over 200,000 iterations seeds 1-5 keep satisfied plans of the same cost 2.7, with robustness
  // 0.049, 0.042, 0.068, 0.076, 0.022 (before: 0.049, 0.154, 0.118, 0.063, 0.026). Experiments 2 and
  // 3 re-recorded when SST's best-near changed on purpose (nodes that can no longer satisfy come after
  // those that can, LayeredSst::best_near; twenty-fourth session): experiment 2's seeds 1-5 keep cost
  // 2.7, robustness 0.049, 0.164, 0.015, 0.083, 0.033; experiment 3's keep cost 0.1, and seeds 1-5
  // robustness 0.052, 0.184, 0.103, 0.045, 0.144 (before: 0.052, 0.184, 0.103, 0.105, 0.144; seeds 2
  // and 3 keep their hashes). Experiment 1 is unchanged.
  const Row rows[] = {
      {"paper-exp1", 1, 0x777168904a526c6aULL}, {"paper-exp1", 2, 0x89bf3705ab783c3aULL},
      {"paper-exp1", 3, 0x12a6a0176f26ba2fULL}, {"paper-exp1", 4, 0xcc29b74794952685ULL},
      {"paper-exp1", 5, 0x26731103f5f7ebdfULL}, {"paper-exp2", 1, 0x6ce478f4440c10c4ULL},
      {"paper-exp2", 2, 0x33110a867d25a9ccULL}, {"paper-exp2", 3, 0x7d035ece8ad4a33cULL},
      {"paper-exp2", 4, 0x88f74e700993f36ULL},  {"paper-exp2", 5, 0xd8144b4e5101823dULL},
      {"paper-exp3", 1, 0x4db3b7fa2e7a6318ULL}, {"paper-exp3", 2, 0x2051e7c8d34572ebULL},
      {"paper-exp3", 3, 0x9d0bba31135f344dULL}, {"paper-exp3", 4, 0x38ac46a6482fd362ULL},
      {"paper-exp3", 5, 0x33a251632a8dfd1fULL},
  };

  const bool print = std::getenv("LGSST_PRINT_HASHES") != nullptr;
  for (const Row& row : rows) {
    const std::uint64_t h = trajectory_hash(row.name, row.seed);
    if (print)
      std::cout << "{\"" << row.name << "\", " << row.seed << ", 0x" << std::hex << h << std::dec
                << "ULL},\n";
    INFO(row.name << " seed " << row.seed);
    CHECK(h == row.hash);
  }
}
