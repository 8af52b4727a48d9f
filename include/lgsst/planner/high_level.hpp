#pragma once
/// \file Algorithm 1 of the paper: the high-level planner. CandidatePlans (Alg. 2) gives the visiting
/// orders, GeoPlanner (Alg. 3) a lead path for each, LG-SST-STL (Alg. 4) a trajectory; the first
/// satisfying order wins. Beyond the paper: orders are ranked and interleaved in deterministic
/// iteration slices (so an unlucky order cannot eat the whole budget), can run in parallel threads,
/// and the search keeps improving after the first satisfying trajectory (anytime) unless
/// `stop_at_first`.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/kinodynamic/layered_sst.hpp"
#include "lgsst/planner/options.hpp"
#include "lgsst/stl/stl.hpp"
#include "lgsst/task/candidate_plans.hpp"
#include "lgsst/task/templates.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst {

/// One point of the planner's progress over time (benchmark logs sample it every 0.05 s).
struct ProgressSample {
  double time = 0;  ///< seconds since the start of plan()
  double best_cost = kInf;
  double best_robustness = -kInf;
  std::size_t tree_states = 0;
  std::uint64_t iterations = 0;
  bool solved = false;
};

/// What plan() returns: the trajectory (always, satisfying or the best found) and how it was found.
template <Dynamics D>
struct PlanResult {
  using State = typename D::State;
  using Control = typename D::Control;

  bool satisfied = false;              ///< robustness >= 0
  double robustness = -kInf;           ///< offline robustness (FORMATS.md section 2) of `states`
  double monitor_robustness = -kInf;   ///< what the planner's incremental monitor said (equal when exact)
  double cost = kInf;                  ///< the planner's cost of the returned trajectory
  double time_to_first_solution = -1;  ///< seconds, -1 if none
  double planning_time = 0;            ///< seconds
  std::uint64_t iterations = 0;        ///< over every order tried
  std::size_t tree_states = 0;         ///< nodes in the trees at the end, over every order tried
  std::size_t candidates = 0;          ///< candidate orders (after pruning)
  std::size_t tried = 0;               ///< orders whose tree was grown
  std::vector<int> chosen;             ///< goal indices of the winning order (empty: an unguided job won)
  Algorithm algorithm = Algorithm::LgSstStl;
  IntegrationMethod integration = IntegrationMethod::Rk4;
  double step = 0.05;
  std::vector<Control> controls;
  std::vector<int> durations;    ///< steps of each control
  std::vector<double> times;     ///< t of every sample (t_k = k step)
  std::vector<State> states;     ///< state after every integration step, starting with the start
  std::vector<TimedGoal> goals;  ///< the fragment's goals (for pictures)
  std::vector<Region> keep_out;  ///< regions of the spec's G(!region) conjuncts (for pictures)
  std::vector<std::string> unguided_conjuncts;    ///< top-level conjuncts the task layer could not guide
  std::optional<geometric::LeadPath> lead;        ///< the chosen order's lead path
  std::vector<std::pair<Vec2, Vec2>> tree_edges;  ///< filled when PlanHooks::collect_tree
  std::vector<ProgressSample> progress;           ///< every PlanHooks::progress_period seconds
  std::string notes;                              ///< why orders were pruned, fallbacks taken
  task::CandidatePlans plans;                     ///< the task layer's answer
  std::size_t bytes_per_node = 0;
};

/// Optional observers of plan().
struct PlanHooks {
  std::function<void(const ProgressSample&)> on_progress;  ///< called about every progress_period
  double progress_period = 0.05;
  bool collect_tree = false;  ///< fill PlanResult::tree_edges (for pictures)
};

namespace detail {

inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

inline kino::SstOptions sst_options(const PlannerOptions& o, double horizon) {
  kino::SstOptions s;
  s.step = o.step;
  s.min_steps = o.min_steps;
  s.max_steps = o.max_steps;
  s.selection_radius = o.selection_radius;
  s.pruning_radius = o.pruning_radius;
  s.goal_bias = o.goal_bias;
  s.horizon = horizon;
  s.cost = o.cost;
  s.prune = o.prune;
  s.time_weight = o.time_weight;
  s.angle_weight = o.angle_weight;
  s.integration = o.integration;
  s.stop_at_first = o.stop_at_first;
  s.max_iterations = 0;  // the high-level planner enforces the total
  s.spatial_bias = o.spatial_bias;
  s.propagation_check = o.propagation_check;
  s.layer_check = o.layer_check;
  s.sampler_radius = o.sampler_radius;
  s.propagation_radius = o.propagation_radius;
  s.time_spread = o.time_spread;
  s.speed_bias = o.speed_bias;
  s.blossom = o.blossom;
  s.sst_star = o.sst_star;
  s.sst_star_iterations = o.sst_star_iterations;
  s.sst_star_factor = o.sst_star_factor;
  s.cancel = o.cancel;
  return s;
}

inline void validate(const PlannerOptions& o) {
  auto bad = [](const std::string& what) { throw InvalidArgument(what, "planner"); };
  // 1e9 s (32 years) keeps the deadline representable in steady_clock's nanoseconds.
  if (!(o.time_limit > 0) || !(o.time_limit <= 1e9))
    bad("time_limit must be a number in (0, 1e9] s, got " + format_number(o.time_limit));
  if (!(o.step > 0) || !std::isfinite(o.step)) bad("step must be > 0, got " + format_number(o.step));
  if (o.min_steps < 1 || o.max_steps < o.min_steps)
    bad("need 1 <= min_steps <= max_steps, got " + std::to_string(o.min_steps) + ", " +
        std::to_string(o.max_steps));
  if (o.threads < 1) bad("threads must be >= 1, got " + std::to_string(o.threads));
  if (o.blossom < 1) bad("blossom must be >= 1, got " + std::to_string(o.blossom));
  if (o.sst_star && o.sst_star_iterations == 0) bad("sst_star_iterations must be >= 1, got 0");
  if (o.sst_star && !(o.sst_star_factor > 0 && o.sst_star_factor < 1))
    bad("sst_star_factor must be in (0, 1), got " + format_number(o.sst_star_factor));
  if (!(o.horizon >= 0) || !std::isfinite(o.horizon))
    bad("horizon must be >= 0, got " + format_number(o.horizon));
}

/// Index of a state signal by name, -1 if the model has none.
template <Dynamics D>
int signal_index(const D& d, std::string_view name) {
  const auto names = d.state_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

/// A goal region that does not meet the workspace can never be visited: bad input, not a planning
/// failure. Throws InvalidArgument (field "spec") naming the goal.
inline void check_goals_meet_workspace(std::span<const TimedGoal> goals, const stl::Formula& spec,
                                       const world::Workspace& workspace) {
  const Vec2 lo = workspace.lo(), hi = workspace.hi();
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const Region& r = goals[i].region;
    const Vec2 nearest = r.center.cwiseMax(lo).cwiseMin(hi);
    const bool meets = r.kind == Region::Kind::Circle
                           ? (nearest - r.center).norm() <= r.radius
                           : (r.min.array() <= hi.array()).all() && (r.max.array() >= lo.array()).all();
    if (!meets)
      throw InvalidArgument("goal " + std::to_string(i) + " (" + spec.to_string(goals[i].formula_node) +
                                ") lies outside the workspace [" + format_number(lo.x()) + ", " +
                                format_number(hi.x()) + "] x [" + format_number(lo.y()) + ", " +
                                format_number(hi.y()) + "]",
                            "spec");
  }
}

/// Iterations of one slice of the deterministic interleaving of jobs (doubling each round).
inline constexpr std::uint64_t kSlice = 20000;

/// Guidance never hurts (beyond the paper): LG-SST-STL is a portfolio. Besides one job per candidate
/// order it runs one unguided SST-STL job, the very tree plain SST-STL grows for the same seed, last in
/// every round of the interleaving. Its weight (slices per round) is one order's when every top-level
/// conjunct is guided, and the guided orders' sum (half of all iterations) when some conjunct is not:
/// then every lead path ignores that conjunct and may contradict it. So, per iteration budget,
/// LG-SST-STL finds what SST-STL finds with at most (orders + 1) / weight times its iterations.
inline std::uint64_t unguided_weight(std::size_t guided_orders, bool some_conjunct_unguided) {
  return some_conjunct_unguided ? std::max<std::uint64_t>(guided_orders, 1) : 1;
}

/// Iterations of a job's slice in `round` (0 = no cap: a job that runs alone).
inline std::uint64_t slice_budget(std::size_t jobs, std::uint64_t weight, int round) {
  return jobs == 1 ? 0 : (kSlice << std::min(round, 20)) * weight;
}

/// Index of the job whose best trajectory has the highest offline robustness (re-integrated from its
/// controls), -1 if no job has a planner. For formulas the incremental monitor decides only at the
/// end, so a satisfying trajectory in any job is found (whichever job's tree holds it).
template <Dynamics D, class Jobs>
int best_offline(const D& dynamics, const PlannerOptions& options, const typename D::State& x0,
                 const stl::Formula& spec, const Jobs& jobs) {
  int chosen = -1;
  double best = -kInf;
  std::vector<double> times, flat;
  std::vector<typename D::State> states;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!jobs[i].planner) continue;
    const auto seq = jobs[i].planner->best();
    kino::simulate(dynamics, options.integration, options.step, x0,
                   std::span<const typename D::Control>(seq.controls), std::span<const int>(seq.durations),
                   times, states);
    flat.clear();
    for (const auto& s : states) flat.insert(flat.end(), s.data(), s.data() + D::kStateDim);
    const double rho = stl::robustness(spec, stl::SignalView{times, flat, D::kStateDim});
    if (chosen < 0 || rho > best) {
      chosen = static_cast<int>(i);
      best = rho;
    }
  }
  return chosen;
}

}  // namespace detail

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

/// Algorithm 1. Plans a trajectory of `dynamics` from `start` in `workspace` satisfying `spec`.
/// Throws lgsst::Error on bad input (invalid start, bad options); a specification that cannot be
/// satisfied is not an error: the result says `satisfied = false` and holds the best trajectory.
/// `Indexes` picks the SST trees' neighbour indexes (spatial::UseGrid, or spatial::UseKdTree: the
/// same decisions, slower; for benchmarks).
template <Dynamics D, class Indexes = spatial::UseGrid>
PlanResult<D> plan(const D& dynamics, const world::Workspace& workspace, const typename D::State& start,
                   const stl::Formula& spec, const PlannerOptions& options, const PlanHooks& hooks = {}) {
  using Clock = std::chrono::steady_clock;
  using Planner = kino::LayeredSst<D, Indexes>;
  const auto t0 = Clock::now();
  detail::validate(options);
  const auto deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_limit));
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto cancelled = [&] {
    return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
  };

  typename D::State x0 = start;
  dynamics.normalize(x0);
  const Vec2 p0 = dynamics.position(x0);
  if (!workspace.in_bounds(p0))
    throw InvalidArgument(
        "start (" + format_number(p0.x()) + ", " + format_number(p0.y()) + ") is out of bounds", "start");
  if (!workspace.valid(p0))
    throw InvalidArgument(
        "start (" + format_number(p0.x()) + ", " + format_number(p0.y()) + ") is in collision", "start");

  PlanResult<D> result;
  result.algorithm = options.algorithm;
  result.integration = options.integration;
  result.step = options.step;

  const stl::Monitor monitor(spec);
  const int xi = detail::signal_index(dynamics, "x");
  const int yi = detail::signal_index(dynamics, "y");
  // The lead path avoids, besides the obstacles, the regions of safety conjuncts G(!region)
  // (beyond the paper): a lead through a forbidden region would guide the tree into it.
  world::Workspace lead_world = workspace;
  if (xi >= 0 && yi >= 0) {
    // Goals, keep-outs and the unguided rest (normalised: stl/normalize.hpp; issue 10).
    const auto tasks = task::compile(spec, static_cast<std::size_t>(xi), static_cast<std::size_t>(yi));
    const stl::Guidance& task = tasks.guidance;
    const stl::Fragment& fragment = task.fragment;
    result.goals = fragment.goals;
    result.unguided_conjuncts = task.unguided;
    result.keep_out = task.lead_obstacles;
    for (const Region& r : result.keep_out) {
      bool blocks_task = r.contains(p0);  // the start or a goal inside: leave it to the cost
      for (const auto& g : fragment.goals) blocks_task = blocks_task || r.contains(g.region.center);
      if (blocks_task) continue;
      try {
        if (r.kind == Region::Kind::Circle)
          lead_world.add(world::Circle{r.center, r.radius});
        else
          lead_world.add(world::Box{r.min, r.max});
      } catch (const InvalidArgument&) {
        // a degenerate region (zero radius, empty box) blocks nothing
      }
    }
  } else {
    result.unguided_conjuncts = stl::top_level_conjuncts(spec);
  }
  const std::vector<TimedGoal>& goals = result.goals;
  detail::check_goals_meet_workspace(goals, spec, workspace);

  // Task layer (Alg. 2) - also used to size the horizon of the baseline.
  std::vector<task::CandidateOrder> orders;
  if (!goals.empty()) {
    task::CandidateOptions copt;
    // Very many unconstrained goals have more orders than any budget can enumerate: the search gets
    // a tenth of the time limit and the planner keeps the best orders it found.
    copt.deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(0.1 * options.time_limit));
    result.plans = task::candidate_plans(goals, p0, dynamics.max_speed(), copt);
    orders = result.plans.orders;
    if (!result.plans.complete) result.notes += "candidate orders: " + result.plans.explanation + ". ";
    if (orders.empty()) {
      // No order can meet the deadlines even in straight lines at top speed: still plan (the user
      // gets the best trajectory and satisfied = false), with the precedence-respecting orders.
      result.notes += "no order meets the deadlines (" + result.plans.explanation +
                      "); planning the precedence-respecting orders anyway. ";
      task::CandidateOptions relaxed = copt;
      relaxed.prune_deadlines = false;
      orders = task::candidate_plans(goals, p0, dynamics.max_speed(), relaxed).orders;
    }
  }
  const double horizon = options.horizon > 0
                             ? options.horizon
                             : planning_horizon(goals, orders, dynamics.max_speed(), stl::time_extent(spec));
  const kino::SstOptions sopt = detail::sst_options(options, horizon);

  std::mutex mutex;  // guards published counters, progress samples and hooks when threads > 1

  // One job per order (or a single job for SST-STL). Planners are created lazily and kept, so that
  // later rounds resume their trees.
  struct Job {
    int order = -1;  // index into `orders`, -1 = SST-STL
    std::unique_ptr<geometric::LeadPath> lead;
    std::unique_ptr<geometric::TimedLead> schedule;
    std::unique_ptr<Planner> planner;
    bool failed = false;  // lead path could not be planned
    std::string failure;
    double started_at = -1;    // seconds since plan() started, when its tree first grew
    std::uint64_t weight = 1;  // slices per round
  };
  const bool guided = options.algorithm == Algorithm::LgSstStl && !orders.empty();
  if (options.algorithm == Algorithm::LgSstStl && goals.empty())
    result.notes += "the specification has no goals of the paper's fragment: planning without a lead path. ";
  // Guided: one job per order, then (unless disabled) the unguided SST-STL job of the portfolio.
  std::vector<Job> jobs(guided ? orders.size() + (options.unguided_job ? 1 : 0) : 1);
  for (std::size_t i = 0; i < jobs.size(); ++i)
    jobs[i].order = guided && i < orders.size() ? static_cast<int>(i) : -1;
  if (guided && options.unguided_job)
    jobs.back().weight = detail::unguided_weight(orders.size(), !result.unguided_conjuncts.empty());
  result.candidates = guided ? orders.size() : 0;

  // Aggregate statistics over all jobs, for progress. A running planner publishes its counters
  // through its progress callback (under `mutex`), so other threads never read a live tree.
  std::vector<kino::SstStats> published(jobs.size());
  const int nthreads = std::max(1, std::min<int>(options.threads, static_cast<int>(jobs.size())));
  auto aggregate = [&](const std::vector<kino::SstStats>& all) {
    ProgressSample s;
    s.time = elapsed();
    for (const auto& st : all) {
      s.iterations += st.iterations;
      s.tree_states += st.tree_states;
      s.best_robustness = std::max(s.best_robustness, st.best_robustness);
      if (st.solved) {
        s.solved = true;
        s.best_cost = std::min(s.best_cost, st.best_cost);
      }
    }
    return s;
  };
  // Exact counters: only when no planner runs concurrently (one thread, or after the join).
  auto exact_stats = [&]() {
    std::vector<kino::SstStats> all(jobs.size());
    for (std::size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i].planner) all[i] = jobs[i].planner->stats();
    return all;
  };

  std::atomic<bool> solved_flag{false};
  std::atomic<int> winner{-1};
  std::atomic<double> first_time{-1.0};
  std::deque<std::pair<std::size_t, int>> queue;  // (job, round)
  for (std::size_t i = 0; i < jobs.size(); ++i) queue.emplace_back(i, 0);
  std::mutex queue_mutex;
  // Deterministic interleaving: a job runs for a number of iterations, not seconds, doubling each round
  // (detail::slice_budget).
  const double progress_period = hooks.progress_period > 0 ? hooks.progress_period : 0.05;
  double next_progress = 0.0;  // guarded by `mutex`
  auto make_progress = [&](std::size_t ji) {
    return [&, ji](const kino::SstStats& st) {
      std::lock_guard<std::mutex> lock(mutex);
      published[ji] = st;
      const double now = elapsed();
      if (now + 1e-12 < next_progress) return;
      next_progress = now + progress_period;
      ProgressSample s = aggregate(published);
      result.progress.push_back(s);
      if (hooks.on_progress) hooks.on_progress(s);
    };
  };
  // Iterations still allowed by options.max_iterations (only meaningful with one thread).
  auto iterations_left = [&]() -> std::uint64_t {
    if (options.max_iterations == 0) return 0;  // 0 = unlimited
    std::uint64_t done = 0;
    if (nthreads == 1) {
      for (const auto& st : exact_stats()) done += st.iterations;
    } else {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& st : published) done += st.iterations;
    }
    return done >= options.max_iterations ? std::uint64_t{1} << 63 : options.max_iterations - done;
  };
  constexpr std::uint64_t kExhausted = std::uint64_t{1} << 63;

  auto ensure_planner = [&](Job& job) -> bool {
    if (job.planner) return true;
    if (job.failed) return false;
    const geometric::LeadPath* lead = nullptr;
    if (job.order >= 0) {
      Rng lead_rng(detail::mix_seed(options.seed, 1000 + static_cast<std::uint64_t>(job.order)));
      geometric::RrtStarOptions ropt;
      ropt.iterations = options.lead_iterations;
      ropt.margin = options.lead_margin;
      try {
        job.lead = std::make_unique<geometric::LeadPath>(geometric::LeadPath::plan(
            lead_world, p0, goals, orders[static_cast<std::size_t>(job.order)].order, ropt, lead_rng));
      } catch (const Error& e) {
        job.failed = true;
        job.failure = e.what();
        return false;
      }
      lead = job.lead.get();
      if (options.timed_lead) {
        std::vector<TimedGoal> in_order;
        for (int g : orders[static_cast<std::size_t>(job.order)].order)
          in_order.push_back(goals[static_cast<std::size_t>(g)]);
        job.schedule = std::make_unique<geometric::TimedLead>(*lead, in_order,
                                                              options.nominal_speed * dynamics.max_speed());
      }
    }
    job.planner = std::make_unique<Planner>(
        dynamics, workspace, x0, monitor, goals, lead, sopt,
        detail::mix_seed(options.seed, static_cast<std::uint64_t>(job.order + 1)), job.schedule.get());
    return true;
  };

  auto worker = [&]() {
    for (;;) {
      std::size_t ji;
      int round;
      {
        std::lock_guard<std::mutex> lock(queue_mutex);
        if (queue.empty() || solved_flag.load()) return;
        ji = queue.front().first;
        round = queue.front().second;
        queue.pop_front();
      }
      if (Clock::now() >= deadline || cancelled()) return;
      Job& job = jobs[ji];
      if (!ensure_planner(job)) continue;  // a job is owned by one worker at a time
      std::uint64_t budget = detail::slice_budget(jobs.size(), job.weight, round);
      if (const std::uint64_t left = iterations_left(); left != 0) {
        if (left == kExhausted) return;
        budget = budget == 0 ? left : std::min(budget, left);
      }
      // A planner returns at the end of its slice, at the deadline, when another job has solved
      // (solved_flag), or - with stop_at_first - at its own first solution. A solved job then runs
      // alone until the deadline (anytime) unless stop_at_first.
      const auto progress = make_progress(ji);
      if (job.started_at < 0) job.started_at = elapsed();
      job.planner->run(deadline, &solved_flag, progress, progress_period, budget);
      if (job.planner->solved()) {
        int expected = -1;
        if (winner.compare_exchange_strong(expected, static_cast<int>(ji))) {
          // The planner timed its first solution in wall time from its first run(); add when that was.
          first_time.store(job.started_at + job.planner->stats().first_solution_time);
          solved_flag.store(true);
          if (!options.stop_at_first) {
            const std::uint64_t rest = iterations_left();
            if (rest == kExhausted) return;
            job.planner->run(deadline, nullptr, progress, progress_period, rest);
          }
        }
        return;
      }
      if (Clock::now() >= deadline || cancelled()) return;
      std::lock_guard<std::mutex> lock(queue_mutex);
      queue.emplace_back(ji, round + 1);
    }
  };

  if (nthreads == 1) {
    worker();
  } else {
    // An exception in a worker (e.g. bad_alloc) must not terminate the program: the first one stops
    // the other workers and is rethrown here after the join.
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto guarded = [&]() {
      try {
        worker();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        solved_flag.store(true);  // stops the others at their next check
      }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < nthreads; ++i) pool.emplace_back(guarded);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }

  // Choose the trajectory: the winner's, else the best partial one over all jobs.
  int chosen = winner.load();
  if (chosen < 0 && !monitor.exact()) {
    // The monitor cannot recognise a solution of this formula (nested temporal operators, e.g.
    // reach-and-stay or recurrence): rank the jobs' best trajectories by their offline robustness.
    chosen = detail::best_offline(dynamics, options, x0, spec, jobs);
  }
  if (chosen < 0) {
    int best_met = -1;
    double best_rho = -kInf;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (!jobs[i].planner) continue;
      const auto b = jobs[i].planner->best();
      if (chosen < 0 || b.goals_met > best_met || (b.goals_met == best_met && b.robustness > best_rho)) {
        chosen = static_cast<int>(i);
        best_met = b.goals_met;
        best_rho = b.robustness;
      }
    }
  }
  for (const auto& j : jobs) {
    if (j.failed) result.notes += "order " + std::to_string(j.order) + ": " + j.failure + ". ";
    if (!j.planner) continue;
    if (j.order >= 0) ++result.tried;
    const auto st = j.planner->stats();
    result.iterations += st.iterations;
    result.tree_states += st.tree_states;
  }
  if (chosen < 0) {
    // No planner could even start (every lead path failed): return the start alone.
    result.times = {0.0};
    result.states = {x0};
    result.robustness = stl::robustness(
        spec, stl::SignalView{result.times, std::span<const double>(x0.data(), D::kStateDim), D::kStateDim});
    result.satisfied = result.robustness >= 0;
    result.planning_time = elapsed();
    return result;
  }
  Job& best_job = jobs[static_cast<std::size_t>(chosen)];
  const auto seq = best_job.planner->best();
  result.controls = seq.controls;
  result.durations = seq.durations;
  result.cost = seq.cost;
  result.monitor_robustness = seq.robustness;
  if (best_job.order >= 0) result.chosen = orders[static_cast<std::size_t>(best_job.order)].order;
  if (guided && best_job.order < 0 && winner.load() >= 0)
    result.notes += "found by the portfolio's unguided SST-STL job. ";
  if (best_job.lead) result.lead = *best_job.lead;
  result.bytes_per_node = best_job.planner->bytes_per_node();
  if (hooks.collect_tree) best_job.planner->edges(result.tree_edges);

  // The reported trajectory is re-integrated from the controls and its robustness recomputed offline:
  // the result never relies on the tree's bookkeeping.
  kino::simulate(dynamics, options.integration, options.step, x0,
                 std::span<const typename D::Control>(result.controls),
                 std::span<const int>(result.durations), result.times, result.states);
  std::vector<double> flat;
  flat.reserve(result.states.size() * D::kStateDim);
  for (const auto& s : result.states) flat.insert(flat.end(), s.data(), s.data() + D::kStateDim);
  result.robustness = stl::robustness(spec, stl::SignalView{result.times, flat, D::kStateDim});
  result.satisfied = result.robustness >= 0;
  result.time_to_first_solution = first_time.load();
  result.planning_time = elapsed();
  ProgressSample final_sample = aggregate(exact_stats());
  result.progress.push_back(final_sample);
  if (hooks.on_progress) hooks.on_progress(final_sample);
  return result;
}

/// Convenience: parses `spec_text` against the model's state names, then plans.
template <Dynamics D, class Indexes = spatial::UseGrid>
PlanResult<D> plan(const D& dynamics, const world::Workspace& workspace, const typename D::State& start,
                   std::string_view spec_text, const PlannerOptions& options, const PlanHooks& hooks = {}) {
  std::vector<std::string> names;
  for (const auto& n : dynamics.state_names()) names.emplace_back(n);
  const stl::Formula f = stl::parse(spec_text, names);
  return plan<D, Indexes>(dynamics, workspace, start, f, options, hooks);
}

}  // namespace lgsst
