#pragma once
/// \file The loop of Algorithm 1 over the candidate orders: one job per order, each with its lead
/// path (Alg. 3, planned lazily when the job first runs) and its LG-SST-STL tree (Alg. 4). Beyond the
/// paper, jobs are interleaved in deterministic iteration slices that double each round (an unlucky
/// order cannot eat the whole budget), several may run in parallel threads, and the first job to
/// satisfy the specification keeps improving alone until the deadline unless `stop_at_first`.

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
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/kinodynamic/layered_sst.hpp"
#include "lgsst/planner/geo_planner.hpp"
#include "lgsst/planner/options.hpp"
#include "lgsst/planner/result.hpp"
#include "lgsst/planner/task_world.hpp"
#include "lgsst/task/candidate_plans.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst::detail {

inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// What a job's tree offers when no job satisfied the specification.
struct PartialCandidate {
  bool started = false;  ///< the job has a tree
  int goals_met = 0;
  double robustness = -kInf;
};

/// The job whose best trajectory is returned when none satisfied: most goals met, then highest
/// robustness, then the lowest index; -1 if no job has a tree.
inline int best_partial(std::span<const PartialCandidate> jobs) {
  int chosen = -1, best_met = -1;
  double best_rho = -kInf;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const PartialCandidate& c = jobs[i];
    if (!c.started) continue;
    if (chosen < 0 || c.goals_met > best_met || (c.goals_met == best_met && c.robustness > best_rho)) {
      chosen = static_cast<int>(i);
      best_met = c.goals_met;
      best_rho = c.robustness;
    }
  }
  return chosen;
}

/// Iterations of one slice of the deterministic interleaving of jobs (doubling each round).
inline constexpr std::uint64_t kSlice = 20000;

/// Weights of jobs are counted in eighths of a slice.
inline constexpr std::uint64_t kWeightUnit = 8;

/// The unguided job's largest weight (eight slices): with more orders one big slice at the end of a
/// round would leave it waiting for all of them; the share below keeps it at half instead.
inline constexpr std::uint64_t kMaxUnguidedWeight = 64;

/// The least share of all iterations the unguided job gets, as 1 / unguided_share(): a quarter when
/// every top-level conjunct is guided, half when one is not (unguided_weight).
inline constexpr std::uint64_t unguided_share(bool some_conjunct_unguided) {
  return some_conjunct_unguided ? 2 : 4;
}

/// Budget of a job's run in round `round`: `weight` eighths of kSlice iterations, doubling each round
/// (0 = no slice, a single job runs until it stops), capped by what is left of max_iterations (`left`,
/// 0 = no cap).
inline std::uint64_t slice_budget(std::size_t jobs, int round, std::uint64_t left,
                                  std::uint64_t weight = kWeightUnit) {
  std::uint64_t budget = jobs == 1 ? 0 : (kSlice << std::min(round, 20)) * weight / kWeightUnit;
  if (left != 0) budget = budget == 0 ? left : std::min(budget, left);
  return budget;
}

/// The weight (eighths of a slice) of the guided job of the order ranked `rank` (0 = best): about
/// 1 / (rank + 1) slices, at least an eighth (beyond the paper). The best-ranked orders get most of
/// the iterations, yet every order runs in the first round: the order ranked k gets at least
/// 1 / ((k + 1) H_n) of the guided iterations (H_n the harmonic number of the n orders, 2.7 for 8),
/// instead of 1 / n. issue-recurrence (8 orders; the first two, the shortest, win most seeds): a
/// best order that needs a second slice no longer waits for seven slices of the others.
inline std::uint64_t guided_weight(std::size_t rank) {
  const auto w = static_cast<std::uint64_t>(
      std::lround(static_cast<double>(kWeightUnit) / static_cast<double>(rank + 1)));
  return std::max<std::uint64_t>(w, 1);
}

/// Whether the unguided job runs out of turn (OrderSearch::next): when after its next slice it would
/// still have run less than 1 / share of all iterations.
inline constexpr bool unguided_out_of_turn(std::uint64_t share, std::uint64_t ran_unguided,
                                           std::uint64_t ran_total, std::uint64_t next_slice) {
  return share * (ran_unguided + next_slice) < ran_total;
}

/// Guidance never hurts (beyond the paper): LG-SST-STL is a portfolio. Besides one job per candidate
/// order it runs one unguided SST-STL job, the very tree plain SST-STL grows for the same seed, last in
/// every round of the interleaving. Its weight is the best order's (one slice) when every top-level
/// conjunct is guided, and the guided orders' sum (half of all iterations), at most kMaxUnguidedWeight,
/// when some conjunct is not: then every lead path ignores that conjunct and may contradict it. So, per
/// iteration budget, LG-SST-STL finds what SST-STL finds with at most (W + w) / w times its
/// iterations, W the guided weights' sum (about H_n slices for n orders, an eighth of a slice per order
/// beyond the 16th) and w the unguided one: for 8 orders of guided conjuncts, 3.75 times (it was 9
/// with equal weights). Beyond that the unguided job also runs out of turn whenever its share would
/// fall below 1 / unguided_share() (OrderSearch::next), which keeps that share, up to one slice, for
/// any number of orders: as its slices double it has run U = (2^k - 1) slices when it first reaches N
/// iterations, so U < 2 N + 1 slice (3 N where N is just over one slice), and LG-SST-STL solves
/// within about 4 U < 8 N + 4 slices (half that with an unguided conjunct). With up to 10
/// orders of guided conjuncts (50 with an unguided one) the rule never fires, so the round-robin above
/// is the whole schedule.
inline std::uint64_t unguided_weight(std::size_t guided_orders, bool some_conjunct_unguided) {
  if (!some_conjunct_unguided) return kWeightUnit;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < guided_orders; ++i) sum += guided_weight(i);
  return std::clamp(sum, kWeightUnit, kMaxUnguidedWeight);
}

/// The time weight (m/s) of the metrics of a tree whose schedule waits (OrderSearch::job_options).
inline constexpr double kWaitTimeWeight = 0.3;

/// What the search over orders needs from plan(): the problem, compiled.
template <Dynamics D>
struct SearchInputs {
  const D& dynamics;
  const world::Workspace& workspace;  ///< where the tree grows
  const typename D::State& start;     ///< normalised
  const stl::Monitor& monitor;
  const stl::Formula& spec;  ///< what the monitor was compiled from (offline goal test when it is not exact)
  std::span<const task::CandidateOrder> orders;  ///< empty = one unguided job (SST-STL)
  const PlannerOptions& options;
  kinodynamic::SstOptions sst;
  std::chrono::steady_clock::time_point t0;  ///< when plan() started
  const PlanHooks& hooks;
  bool some_unguided = false;  ///< a top-level conjunct has no task template (TaskWorld::unguided)
  const TaskWorld&
      task;  ///< the goals' world for lead paths: lead world, doors, dwell, time-varying keep-outs
};

/// The scheduler over orders. run() grows the trees; then winner(), the jobs and the exact counters
/// say what was found. Threads only ever share the queue, the flags and the published counters.
template <Dynamics D, class Indexes>
class OrderSearch {
 public:
  using Clock = std::chrono::steady_clock;
  using Planner = kinodynamic::LayeredSst<D, Indexes>;

  /// One candidate order (or the single SST-STL job, order -1). Planners are created lazily and
  /// kept, so that later rounds resume their trees.
  struct Job {
    int order = -1;
    std::unique_ptr<geometric::LeadPath> lead;
    std::unique_ptr<geometric::TimedLead> schedule;
    std::vector<TimedGoal>
        goals;  ///< the goals of its alternative (TaskWorld::goals_of), set with the planner
    std::unique_ptr<Planner> planner;
    bool failed = false;  ///< the lead path could not be planned
    std::string failure;
    double started_at = -1;              ///< seconds since plan() started, when its tree first grew
    std::uint64_t weight = kWeightUnit;  ///< eighths of a slice per round (guided_weight, unguided_weight)
  };

  explicit OrderSearch(const SearchInputs<D>& in)
      : in_(in),
        jobs_(in.orders.empty() ? 1 : in.orders.size() + (in.options.unguided_job ? 1 : 0)),
        published_(jobs_.size()),
        deadline_(in.t0 + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(in.options.time_limit))),
        nthreads_(std::max(1, std::min<int>(in.options.threads, static_cast<int>(jobs_.size())))),
        progress_period_(in.hooks.progress_period > 0 ? in.hooks.progress_period : 0.05) {
    // Guided: one job per order, then (unless disabled) the unguided SST-STL job of the portfolio.
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      jobs_[i].order = i < in.orders.size() ? static_cast<int>(i) : -1;
      if (i < in.orders.size()) jobs_[i].weight = guided_weight(i);
      queue_.emplace_back(i, 0);
    }
    if (!in.orders.empty() && in.options.unguided_job) {
      jobs_.back().weight = unguided_weight(in.orders.size(), in.some_unguided);
      portfolio_ = true;
      share_ = unguided_share(in.some_unguided);
      // The unguided job waits outside the queue, behind the guided entries now in it (next()).
      queue_.pop_back();
      unguided_waiting_ = true;
      guided_ahead_ = queue_.size();
    }
  }

  /// Runs the jobs in `options.threads` threads (at most one per job) until one satisfies (and then,
  /// unless stop_at_first, that one alone until the deadline), the deadline, the iteration budget or
  /// the cancellation flag. An exception in a worker stops the others and is rethrown here.
  void run() {
    if (nthreads_ == 1) return worker();
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto guarded = [&]() {
      try {
        worker();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        solved_flag_.store(true);  // stops the others at their next check
      }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < nthreads_; ++i) pool.emplace_back(guarded);
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }

  /// The job whose trajectory is returned: the first to satisfy, else best_partial(); -1 if none ran.
  int chosen() const {
    if (winner_.load() >= 0) return winner_.load();
    std::vector<PartialCandidate> c(jobs_.size());
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      if (!jobs_[i].planner) continue;
      const auto b = jobs_[i].planner->best();
      c[i] = {true, b.goals_met, b.robustness};
    }
    return best_partial(c);
  }

  const std::vector<Job>& jobs() const noexcept { return jobs_; }
  /// Whether a job satisfied the specification (by the incremental monitor).
  bool solved() const noexcept { return winner_.load() >= 0; }
  /// Seconds from plan()'s start to the first satisfying trajectory, -1 if none.
  double first_solution_time() const noexcept { return first_time_.load(); }
  /// The progress samples taken while running.
  std::vector<ProgressSample>& progress() noexcept { return progress_; }

  /// Exact counters: only when no planner runs concurrently (one thread, or after run()).
  ProgressSample final_sample() const { return aggregate(exact_stats()); }

 private:
  static constexpr std::uint64_t kExhausted = std::uint64_t{1} << 63;

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - in_.t0).count(); }
  bool stopped() const {
    return Clock::now() >= deadline_ ||
           (in_.options.cancel != nullptr && in_.options.cancel->load(std::memory_order_relaxed));
  }

  ProgressSample aggregate(const std::vector<kinodynamic::SstStats>& all) const {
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
  }

  std::vector<kinodynamic::SstStats> exact_stats() const {
    std::vector<kinodynamic::SstStats> all(jobs_.size());
    for (std::size_t i = 0; i < jobs_.size(); ++i)
      if (jobs_[i].planner) all[i] = jobs_[i].planner->stats();
    return all;
  }

  /// A running planner publishes its counters through this callback (under the mutex), so other
  /// threads never read a live tree; a progress sample is taken every progress period.
  std::function<void(const kinodynamic::SstStats&)> progress_of(std::size_t ji) {
    return [this, ji](const kinodynamic::SstStats& st) {
      std::lock_guard<std::mutex> lock(mutex_);
      published_[ji] = st;
      const double now = elapsed();
      if (now + 1e-12 < next_progress_) return;
      next_progress_ = now + progress_period_;
      ProgressSample s = aggregate(published_);
      progress_.push_back(s);
      if (in_.hooks.on_progress) in_.hooks.on_progress(s);
    };
  }

  /// Iterations still allowed by options.max_iterations (only meaningful with one thread): 0 =
  /// unlimited, kExhausted = none left.
  std::uint64_t iterations_left() {
    const std::uint64_t max = in_.options.max_iterations;
    if (max == 0) return 0;
    std::uint64_t done = 0;
    if (nthreads_ == 1) {
      for (const auto& st : exact_stats()) done += st.iterations;
    } else {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& st : published_) done += st.iterations;
    }
    return done >= max ? kExhausted : max - done;
  }

  /// Lead path of a guided job (Alg. 3), seeded by the order; false (and the job marked failed) when
  /// the lead cannot be planned.
  bool plan_lead(Job& job) {
    const PlannerOptions& o = in_.options;
    const auto& candidate = in_.orders[static_cast<std::size_t>(job.order)];
    const auto& order = candidate.order;
    // The conjunction the alternative belongs to (a branch of a task-level disjunction, or the task).
    const auto [branch, local] = in_.task.branch_of(static_cast<std::size_t>(candidate.alternative));
    job.goals = branch->goals_of(local);
    Rng lead_rng(mix_seed(o.seed, 1000 + static_cast<std::uint64_t>(job.order)));
    geometric::RrtStarOptions ropt;
    ropt.iterations = o.lead_iterations;
    ropt.margin = o.lead_margin;
    ropt.cancel = o.cancel;
    try {
      job.lead = std::make_unique<geometric::LeadPath>(
          plan_lead_path(*branch, job.goals, in_.dynamics.position(in_.start), order, ropt, lead_rng));
    } catch (const Error& e) {
      job.failed = true;
      job.failure =
          o.cancel != nullptr && o.cancel->load() ? "cancelled while planning the lead path" : e.what();
      return false;
    }
    if (o.timed_lead) {
      job.schedule = std::make_unique<geometric::TimedLead>(schedule_lead_path(
          *branch, job.goals, *job.lead, order, o.nominal_speed * in_.dynamics.max_speed()));
    }
    return true;
  }

  /// The tree's options of a job. A schedule that waits (before a time-varying keep-out) needs states
  /// that differ only in time: with the default time weight (0.1 m/s) a state that waited less than
  /// pruning_radius / 0.1 = 3 s in place shares the witness of the one it waited from, at the same
  /// (flat) cost, and is pruned; the tree then cannot wait on the schedule's clock (combo-timed-corridor:
  /// 1 of 5 seeds solved in 5 s at 0.1, 5 of 5 at kWaitTimeWeight).
  kinodynamic::SstOptions job_options(const Job& job) const {
    kinodynamic::SstOptions s = in_.sst;
    if (job.schedule && job.schedule->waits()) s.time_weight = std::max(s.time_weight, kWaitTimeWeight);
    return s;
  }

  /// The job's planner, created at its first run (after its lead path, if guided).
  bool ensure_planner(Job& job) {
    if (job.planner) return true;
    if (job.failed) return false;
    if (job.order >= 0 && !plan_lead(job)) return false;
    if (job.order < 0) job.goals = in_.task.unguided_goals();
    job.planner = std::make_unique<Planner>(
        in_.dynamics, in_.workspace, in_.start, in_.monitor, job.goals, job.lead.get(), job_options(job),
        mix_seed(in_.options.seed, static_cast<std::uint64_t>(job.order + 1)), job.schedule.get(), &in_.spec);
    return true;
  }

  /// Takes the next (job, round) off the queue; false when no job waits or a job has solved.
  /// The portfolio's unguided job waits beside the queue with the number of guided entries ahead of
  /// it, so that finding it costs nothing however many orders there are; in turn it runs when none is
  /// left ahead. It is taken out of turn when, after its next slice, it would still have run less
  /// than 1 / unguided_share() of all iterations: with many orders a round is long, and the job last
  /// in it would wait for all of them. The round-robin gives it that share at every point while
  /// W <= (share - 1) w (unguided_weight), so the rule then never fires and the schedule is the
  /// round-robin's.
  bool next(std::size_t& ji, int& round) {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (solved_flag_.load()) return false;
    if (unguided_waiting_) {
      const std::size_t u = jobs_.size() - 1;
      bool take = guided_ahead_ == 0;
      if (!take) {
        const std::uint64_t slice = slice_budget(jobs_.size(), unguided_round_, 0, jobs_[u].weight);
        take = unguided_out_of_turn(share_, ran_unguided_, ran_total_, slice);
      }
      if (take) {
        ji = u;
        round = unguided_round_;
        unguided_waiting_ = false;
        return true;
      }
    }
    if (queue_.empty()) return false;
    ji = queue_.front().first;
    round = queue_.front().second;
    queue_.pop_front();
    if (unguided_waiting_) --guided_ahead_;  // > 0 here, else the unguided job was taken above
    return true;
  }

  /// The first job to solve becomes the winner and, unless stop_at_first, runs on alone.
  void on_solved(std::size_t ji, const std::function<void(const kinodynamic::SstStats&)>& progress) {
    Job& job = jobs_[ji];
    int expected = -1;
    if (!winner_.compare_exchange_strong(expected, static_cast<int>(ji))) return;
    // The planner timed its first solution in wall time from its first run(); add when that was.
    first_time_.store(job.started_at + job.planner->stats().first_solution_time);
    solved_flag_.store(true);
    if (in_.options.stop_at_first) return;
    const std::uint64_t rest = iterations_left();
    if (rest == kExhausted) return;
    job.planner->run(deadline_, nullptr, progress, progress_period_, rest);
  }

  void worker() {
    std::size_t ji = 0;
    int round = 0;
    while (next(ji, round)) {
      if (stopped()) return;
      Job& job = jobs_[ji];
      if (!ensure_planner(job)) continue;  // a job is owned by one worker at a time
      const std::uint64_t left = iterations_left();
      if (left == kExhausted) return;
      // A planner returns at the end of its slice, at the deadline, when another job has solved
      // (solved_flag), or - with stop_at_first - at its own first solution.
      const auto progress = progress_of(ji);
      if (job.started_at < 0) job.started_at = elapsed();
      const std::uint64_t before = job.planner->stats().iterations;
      job.planner->run(deadline_, &solved_flag_, progress, progress_period_,
                       slice_budget(jobs_.size(), round, left, job.weight));
      if (job.planner->solved()) return on_solved(ji, progress);
      if (stopped()) return;
      std::lock_guard<std::mutex> lock(queue_mutex_);
      const std::uint64_t ran = job.planner->stats().iterations - before;
      ran_total_ += ran;
      if (job.order < 0) ran_unguided_ += ran;
      if (portfolio_ && ji + 1 == jobs_.size()) {
        unguided_waiting_ = true;  // behind every guided entry now queued
        unguided_round_ = round + 1;
        guided_ahead_ = queue_.size();
      } else {
        queue_.emplace_back(ji, round + 1);
      }
    }
  }

  const SearchInputs<D>& in_;
  std::vector<Job> jobs_;
  std::vector<kinodynamic::SstStats> published_;  // guarded by mutex_
  std::vector<ProgressSample> progress_;          // guarded by mutex_
  Clock::time_point deadline_;
  int nthreads_;
  double progress_period_;
  double next_progress_ = 0.0;  // guarded by mutex_
  std::mutex mutex_;
  std::deque<std::pair<std::size_t, int>> queue_;  // (job, round), guarded by queue_mutex_
  std::mutex queue_mutex_;
  bool portfolio_ = false;          // guided jobs and, last, the unguided one
  std::uint64_t share_ = 4;         // unguided_share()
  std::uint64_t ran_total_ = 0;     // iterations of the slices run, guarded by queue_mutex_
  std::uint64_t ran_unguided_ = 0;  // of them the unguided job's, guarded by queue_mutex_
  // The portfolio's unguided job, when it waits for a slice: its round and how many queue entries
  // are ahead of it (next()); guarded by queue_mutex_.
  bool unguided_waiting_ = false;
  int unguided_round_ = 0;
  std::size_t guided_ahead_ = 0;
  std::atomic<bool> solved_flag_{false};
  std::atomic<int> winner_{-1};
  std::atomic<double> first_time_{-1.0};
};

}  // namespace lgsst::detail
