#pragma once
/// \file Options of the high-level planner (Alg. 1) and of the SST planners it runs (Alg. 4).
/// Every field has a problem-file key of the same name under "planner" (FORMATS.md section 3).

#include <atomic>
#include <cstdint>
#include <string>

#include "lgsst/dynamics/integration_method.hpp"  // IntegrationMethod, to_string(IntegrationMethod)
#include "lgsst/kinodynamic/stl_cost.hpp"

namespace lgsst {

/// Which tree planner runs: the paper's LG-SST-STL, or its baseline SST-STL (uniform sampling, no lead path).
enum class Algorithm { LgSstStl, SstStl };

inline const char* to_string(Algorithm a) {
  return a == Algorithm::LgSstStl ? "lg-sst-stl" : "sst-stl";
}

/// All planner parameters; defaults are the ones the benchmarks in docs/benchmarks.md use.
struct PlannerOptions {
  Algorithm algorithm = Algorithm::LgSstStl;  ///< key "algorithm": "lg-sst-stl" | "sst-stl"
  double time_limit = 10.0;                   ///< key "time_limit": wall-clock seconds for the whole plan
  std::uint64_t seed = 1;                     ///< key "seed"
  double step = 0.05;                         ///< key "step": integration step (s)
  int min_steps = 2;                          ///< key "min_steps": shortest control duration, in steps
  int max_steps = 60;                         ///< key "max_steps": longest control duration, in steps
  double selection_radius = 0.5;    ///< key "selection_radius": SST best-near radius (delta_BN in Li et al.)
  double pruning_radius = 0.3;      ///< key "pruning_radius": SST witness radius (delta_s in Li et al.)
  double sampler_radius = 0.5;      ///< key "sampler_radius": s_r of Alg. 5
  double propagation_radius = 0.8;  ///< key "propagation_radius": r_prop of Alg. 4 line 9
  double goal_bias = 0.05;          ///< key "goal_bias": probability of sampling inside a goal
  int threads = 1;                  ///< key "threads": candidate orders planned in parallel
  bool stop_at_first = false;       ///< key "stop_at_first": return the first satisfying plan
  /// key "unguided_job" (LG only, beyond the paper): besides the orders, run plain SST-STL's tree as one
  /// more job, so that guidance never does worse than none (planner/high_level.hpp, unguided_weight).
  bool unguided_job = true;

  // Beyond the paper (optional keys; the defaults reproduce the paper's method).
  CostMode cost = CostMode::Paper;  ///< key "cost": "paper" | "robustness"
  bool prune = true;                ///< key "prune": false = OMPL's SST (no deactivation)
  double time_weight = 0.1;         ///< key "time_weight": metres per second in the SST metric
  double angle_weight = 0.3;        ///< key "angle_weight": metres per radian in the SST metric
  bool spatial_bias = true;         ///< key "spatial_bias": Alg. 5 sampler (LG only)
  bool propagation_check = true;    ///< key "propagation_check": r_prop test (LG only)
  bool layer_check = true;          ///< key "layer_check": |L(parent)-L(child)| <= 1 (LG only)
  IntegrationMethod integration = IntegrationMethod::Rk4;  ///< key "integration": "rk4" | "euler"
  std::uint64_t max_iterations = 0;                        ///< key "max_iterations": 0 = until time_limit
  int lead_iterations = 3000;  ///< key "lead_iterations": RRT* iterations per sub-path
  double lead_margin = 0.1;    ///< key "lead_margin": clearance of the lead path (m)
  double horizon = 0.0;  ///< key "horizon": longest trajectory (s); 0 = from the windows and the lead path
  // Time parametrisation of the lead path (beyond the paper, LG only; see geometric/timed_lead.hpp).
  bool timed_lead = true;      ///< key "timed_lead": sample times from the schedule, pace the speed
  double nominal_speed = 0.6;  ///< key "nominal_speed": schedule speed as a fraction of the top speed
  double time_spread = 2.0;    ///< key "time_spread": noise (s) around the scheduled time of a sample
  double speed_bias = 0.5;     ///< key "speed_bias": probability of pacing the speed control
  int blossom = 1;  ///< key "blossom": edges tried per iteration, nearest to the sample kept (1 = SST)
  // SST* (Li et al. 2016): both SST radii shrink by sst_star_factor after phases of growing length.
  bool sst_star = false;                       ///< key "sst_star"
  std::uint64_t sst_star_iterations = 100000;  ///< key "sst_star_iterations": K, the first phase
  double sst_star_factor = 0.8;                ///< key "sst_star_factor": xi in (0, 1)

  /// Cancellation hook (no problem-file key): while planning, `*cancel` is polled about every 32
  /// iterations; once it is true, plan() stops as at the time limit and returns the best trajectory
  /// found so far. Setting it from a signal handler is safe (a lock-free atomic). nullptr = none.
  const std::atomic<bool>* cancel = nullptr;
};

}  // namespace lgsst
