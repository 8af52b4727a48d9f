#pragma once
/// \file Parameters of one SST run (SstOptions, filled by the high-level planner from PlannerOptions),
/// their validation, and the run's counters (SstStats).

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/dynamics/integration_method.hpp"
#include "lgsst/kinodynamic/stl_cost.hpp"

namespace lgsst::kinodynamic {

/// Parameters of one SST run; also the base of lgsst::PlannerOptions, which adds the high-level
/// planner's own (the problem-file keys, ranges and units of all: planner_options()).
struct SstOptions {
  double step = 0.05;             ///< integration step (s)
  int min_steps = 2;              ///< shortest control duration (steps)
  int max_steps = 60;             ///< longest control duration (steps)
  double selection_radius = 0.5;  ///< delta_BN of Li et al.: best-near selection radius
  double pruning_radius = 0.3;    ///< delta_s of Li et al.: witness (pruning) radius
  double goal_bias = 0.05;        ///< probability of sampling inside a goal region
  double horizon = 60.0;          ///< no node later than this (s)
  CostMode cost = CostMode::Paper;
  bool prune = true;
  double time_weight = 0.1;   ///< metres per second in the witness metric
  double angle_weight = 0.3;  ///< metres per radian in both metrics
  IntegrationMethod integration = IntegrationMethod::Rk4;
  bool stop_at_first = false;
  std::uint64_t max_iterations = 0;  ///< 0 = no limit
  // Guidance by a lead path (ignored without one).
  bool spatial_bias = true;         ///< Alg. 4 line 3 / Alg. 5
  bool propagation_check = true;    ///< Alg. 4 line 9, on every sample of the edge
  bool layer_check = true;          ///< Alg. 4 line 11
  double sampler_radius = 0.5;      ///< s_r
  double propagation_radius = 0.8;  ///< r_prop
  // Beyond the paper: sample a time with each state from the lead path's schedule (TimedLead), so
  // that best-near selection prefers nodes that are on time for the windows.
  double time_spread = 2.0;  ///< half-width (s) of the uniform noise around the scheduled time
  /// Probability of drawing the speed control (models with D::kSpeedControl) around the speed that
  /// keeps the parent on schedule, instead of uniformly.
  double speed_bias = 0.5;
  /// Edges tried per iteration, the one ending nearest to the sample kept (1 = the paper's SST).
  int blossom = 1;
  /// SST* (Li et al. 2016, Alg. SST*): after phase j (N_j iterations) both radii are multiplied by
  /// xi = sst_star_factor, and N_{j+1} = (1 + log(j + 1)) xi^-((d + l + 1)(j + 1)) K with
  /// K = sst_star_iterations, d and l the state and control dimensions.
  bool sst_star = false;
  std::uint64_t sst_star_iterations = 100000;
  double sst_star_factor = 0.8;
  /// Cancellation hook (no problem-file key): polled with the clock, about every 32 iterations (the
  /// lead planner: every 64 samples); once it is true, run() and plan() stop as at the deadline and
  /// keep the best trajectory found so far. Setting it from a signal handler is safe (a lock-free
  /// atomic). nullptr = none.
  const std::atomic<bool>* cancel = nullptr;
  /// The speeds the specification allows (no problem-file key): plan() narrows the caller's (every
  /// speed by default) by the caps of its specification's top-level `G(v <= c)`, `G(v >= c)` and
  /// `G(abs(v) <= c)` on a speed state v (stl::allowed_speed()). Beyond the paper, only the rooms to
  /// turn use them (Guidance: which way a car turns round, forwards or backing); every edge is still
  /// sampled over the model's bounds.
  std::array<double, 2> allowed_speed{-kInf, kInf};
};

/// Counters of a run, for progress lines and benchmark logs.
struct SstStats {
  std::uint64_t iterations = 0;
  std::size_t tree_states = 0;  ///< nodes in the tree (active and inactive, not deleted)
  std::size_t active = 0;       ///< nodes in the selection index
  std::size_t witnesses = 0;
  std::size_t created = 0;  ///< nodes ever added (ids handed out)
  bool solved = false;
  double best_cost = kInf;         ///< cost of the best satisfying trajectory (inf if none)
  double best_robustness = -kInf;  ///< robustness of the best trajectory so far (satisfying or not)
  double first_solution_time =
      -1;  ///< seconds from the start of run() to the first satisfying node, -1 if none
  /// Seconds spent inside run(), over every call: the tree's own time (a lead path planned between two
  /// slices of the order search is not in it), so iterations / run_time is the tree's iteration rate.
  double run_time = 0;
  std::uint64_t rejected_collision = 0, rejected_propagation = 0, rejected_layer = 0, rejected_horizon = 0,
                rejected_dominated = 0;
  std::uint64_t offline_checks = 0;  ///< candidates decided by offline robustness (monitor not exact)
  int sst_star_phase = 0;            ///< SST* phases completed (radii shrunk this many times)
  double selection_radius = 0.0;     ///< current best-near radius (shrinks with SST*)
  double pruning_radius = 0.0;       ///< current witness radius (shrinks with SST*)
};

/// Why `allowed` is no interval [lo, hi] of speeds (lo > hi, or a NaN), or nothing when it is one.
/// Shared by validate() below and PlannerOptions::validate(), which adds its "planner" prefix.
inline std::optional<std::string> allowed_speed_error(const std::array<double, 2>& allowed) {
  if (allowed[0] <= allowed[1]) return std::nullopt;
  return "allowed_speed must be an interval [lo, hi], got [" + format_number(allowed[0]) + ", " +
         format_number(allowed[1]) + "]";
}

/// Throws InvalidArgument naming the first bad option; `guided` = a lead path is given (its radii count).
inline void validate(const SstOptions& o, bool guided) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw InvalidArgument(std::string(name) + " must be > 0, got " + format_number(v));
  };
  positive(o.step, "step");
  positive(o.selection_radius, "selection_radius");
  positive(o.pruning_radius, "pruning_radius");
  positive(o.horizon, "horizon");
  if (o.min_steps < 1 || o.max_steps < o.min_steps)
    throw InvalidArgument("need 1 <= min_steps <= max_steps, got " + std::to_string(o.min_steps) + " and " +
                          std::to_string(o.max_steps));
  if (guided) {
    positive(o.sampler_radius, "sampler_radius");
    positive(o.propagation_radius, "propagation_radius");
  }
  if (!(o.goal_bias >= 0 && o.goal_bias <= 1)) throw InvalidArgument("goal_bias must be in [0, 1]");
  if (auto e = allowed_speed_error(o.allowed_speed)) throw InvalidArgument(*e);
  if (o.sst_star) {
    if (o.sst_star_iterations == 0) throw InvalidArgument("sst_star_iterations must be >= 1, got 0");
    if (!(o.sst_star_factor > 0 && o.sst_star_factor < 1))
      throw InvalidArgument("sst_star_factor must be in (0, 1), got " + format_number(o.sst_star_factor));
  }
}

}  // namespace lgsst::kinodynamic

namespace lgsst {
/// The namespace's former name (before it followed its folder), kept so that code written against it
/// still compiles.
namespace kino = kinodynamic;
}  // namespace lgsst
