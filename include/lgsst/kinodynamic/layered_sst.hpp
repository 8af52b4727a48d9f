#pragma once
/// \file Algorithm 4 of the paper (LG-SST-STL) on top of Stable Sparse RRT (Li, Littlefield and
/// Bekris, "Asymptotically optimal sampling-based kinodynamic planning", IJRR 2016).
///
/// Without a lead path the same class is the paper's baseline SST-STL (uniform sampling, no
/// propagation radius, no layers). Each modification of Alg. 4 (green in the paper) has its own
/// switch in SstOptions so that its effect can be measured.
///
/// SST as defined by Li et al.: best-near selection (lowest cost active node within the selection
/// radius, else the nearest active node), Monte-Carlo propagation with a random control held for a
/// random whole number of integration steps, a witness set with the pruning radius, and real pruning:
/// a dominated representative becomes inactive at once (it leaves the selection index) and inactive
/// leaves are deleted, recursively up the tree. `prune = false` keeps dominated nodes active and
/// never deletes, as OMPL's SST does.
///
/// Pruning only compares interchangeable nodes: the witness metric holds the state and the time (time
/// windows make the same place at another time a different state), and witnesses are tagged with the
/// layer and the task progress (which goals are already met), so nodes that differ in them never
/// share a witness.
///
/// Both neighbour queries are bounded by radii fixed for the run, so the indexes are hash grids
/// over position and time (spatial/grid_index.hpp); `LayeredSst<D, spatial::UseKdTree>` runs the
/// same algorithm on nanoflann k-d trees and makes the same decisions (tests/unit/kino_sst_test.cpp).

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/kinodynamic/pacing.hpp"
#include "lgsst/kinodynamic/state_metric.hpp"
#include "lgsst/kinodynamic/stl_cost.hpp"
#include "lgsst/spatial/tagged_index.hpp"
#include "lgsst/stl/monitor.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst::kino {

/// Parameters of one SST run (the high-level planner fills them from PlannerOptions).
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
  /// keeps the parent on schedule, instead of uniformly (a double integrator: the acceleration towards
  /// the scheduled velocity, kinodynamic/pacing.hpp).
  double speed_bias = 0.5;
  /// Edges tried per iteration, the one ending nearest to the sample kept (1 = the paper's SST).
  int blossom = 1;
  /// SST* (Li et al. 2016, Alg. SST*): after phase j (N_j iterations) both radii are multiplied by
  /// xi = sst_star_factor, and N_{j+1} = (1 + log(j + 1)) xi^-((d + l + 1)(j + 1)) K with
  /// K = sst_star_iterations, d and l the state and control dimensions.
  bool sst_star = false;
  std::uint64_t sst_star_iterations = 100000;
  double sst_star_factor = 0.8;
  /// Polled with the clock; true = return from run() as at the deadline (PlannerOptions::cancel).
  const std::atomic<bool>* cancel = nullptr;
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
  std::uint64_t rejected_collision = 0, rejected_propagation = 0, rejected_layer = 0, rejected_horizon = 0,
                rejected_dominated = 0;
  int sst_star_phase = 0;         ///< SST* phases completed (radii shrunk this many times)
  double selection_radius = 0.0;  ///< current best-near radius (shrinks with SST*)
  double pruning_radius = 0.0;    ///< current witness radius (shrinks with SST*)
};

/// A trajectory as the tree holds it: piecewise-constant controls, each for a whole number of steps.
template <Dynamics D>
struct ControlSequence {
  std::vector<typename D::Control> controls;
  std::vector<int> durations;  ///< steps of each control
  double cost = kInf;
  double robustness = -kInf;  ///< the monitor's value at the last node
  int goals_met = 0;          ///< goals of the fragment visited inside their windows
  int layer = 0;
  int node = -1;
};

/// Integrates a control sequence from `start` with the planner's integrator: the state after every
/// step, starting with `start` at t = 0 (the very signal whose robustness is reported).
template <Dynamics D>
void simulate(const D& dynamics, IntegrationMethod method, double step, const typename D::State& start,
              std::span<const typename D::Control> controls, std::span<const int> durations,
              std::vector<double>& times, std::vector<typename D::State>& states) {
  times.clear();
  states.clear();
  times.push_back(0.0);
  states.push_back(start);
  typename D::State x = start;
  std::int64_t k = 0;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    EdgeIntegrator<D> edge(dynamics, method, x, controls[i], step);  // as the tree integrated it
    for (int s = 0; s < durations[i]; ++s) {
      x = edge.next();
      ++k;
      times.push_back(static_cast<double>(k) * step);  // t_k = k h exactly, as in the tree
      states.push_back(x);
    }
  }
}

/// Algorithm 4: LG-SST-STL (with a lead path) or SST-STL (without). `Indexes` picks the neighbour
/// indexes (spatial::UseGrid or spatial::UseKdTree).
template <Dynamics D, class Indexes = spatial::UseGrid>
class LayeredSst {
 public:
  using State = typename D::State;
  using Control = typename D::Control;
  using Clock = std::chrono::steady_clock;
  using Metric = StateMetric<D>;
  static constexpr int kSelDim = Metric::kDim + 1;  // + time (weighted 0 without a schedule)
  static constexpr int kWitDim = Metric::kDim + 1;  // + time; layer and progress are the tag
  using SelectionIndex = typename Indexes::template type<kSelDim>;
  using WitnessIndex = typename Indexes::template type<kWitDim>;
  static_assert(spatial::TaggedIndex<SelectionIndex> && spatial::TaggedIndex<WitnessIndex>);

  /// `lead` may be null (SST-STL); `schedule` (a time parametrisation of `lead`) may be null too.
  /// Dynamics, workspace, monitor, lead and schedule must outlive the planner.
  LayeredSst(const D& dynamics, const world::Workspace& workspace, const State& start,
             const stl::Monitor& monitor, std::span<const TimedGoal> goals, const geometric::LeadPath* lead,
             const SstOptions& options, std::uint64_t seed, const geometric::TimedLead* schedule = nullptr)
      : dyn_(dynamics),
        ws_(workspace),
        mon_(monitor),
        goals_(goals.begin(), goals.end()),
        lead_(lead),
        schedule_(lead != nullptr ? schedule : nullptr),
        opt_(options),
        metric_(dynamics, options.angle_weight),
        rng_(seed),
        rec_size_(monitor.record_size()),
        selection_(kCellPerRadius * options.selection_radius, {0, 1, kSelDim - 1}),
        witnesses_(kCellPerRadius * options.pruning_radius, {0, 1, kWitDim - 1}),
        selection_radius_(options.selection_radius),
        pruning_radius_(options.pruning_radius) {
    validate_options();
    if (goals_.size() > 32)
      throw InvalidArgument("at most 32 goals are supported, got " + std::to_string(goals_.size()));
    State s = start;
    dyn_.normalize(s);
    if (!ws_.valid(dyn_.position(s)))
      throw InvalidArgument("start state is not valid (out of bounds or in collision)");
    edge_.resize(static_cast<std::size_t>(opt_.max_steps));
    candidate_.resize(static_cast<std::size_t>(opt_.max_steps));
    scratch_.resize(rec_size_);
    add_root(s);
  }

  LayeredSst(const LayeredSst&) = delete;
  LayeredSst& operator=(const LayeredSst&) = delete;

  /// Runs iterations until `deadline`, `*stop` becomes true, max_iterations, or (with stop_at_first)
  /// the first satisfying trajectory. Can be called again to continue (anytime).
  /// `progress` (optional) is called about every `progress_period` seconds.
  /// `iteration_budget` (0 = none) caps the iterations of this call, so that a caller can interleave
  /// several planners deterministically.
  void run(Clock::time_point deadline, const std::atomic<bool>* stop = nullptr,
           const std::function<void(const SstStats&)>& progress = {}, double progress_period = 0.05,
           std::uint64_t iteration_budget = 0) {
    const auto started = Clock::now();
    const std::uint64_t budget_end = iteration_budget == 0 ? std::numeric_limits<std::uint64_t>::max()
                                                           : stats_.iterations + iteration_budget;
    if (run_started_ == Clock::time_point{}) run_started_ = started;
    auto next_progress = started;
    // The clock is read once every kCheck iterations (steady_clock is a vDSO call, not a syscall, but
    // an iteration costs only a few microseconds).
    constexpr std::uint64_t kCheck = 32;
    for (;;) {
      for (std::uint64_t i = 0; i < kCheck; ++i) {
        if (opt_.max_iterations != 0 && stats_.iterations >= opt_.max_iterations) return finish(progress);
        if (stats_.iterations >= budget_end) return finish(progress);
        iterate();
        if (stats_.solved && opt_.stop_at_first) return finish(progress);
      }
      const auto now = Clock::now();
      if (progress && now >= next_progress) {
        progress(stats());
        next_progress =
            now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_period));
      }
      if (now >= deadline) return finish(progress);
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return finish(progress);
      if (opt_.cancel != nullptr && opt_.cancel->load(std::memory_order_relaxed)) return finish(progress);
    }
  }

  /// One iteration of Alg. 4 (lines 3-20).
  void iterate() {
    if (opt_.sst_star && stats_.iterations >= phase_end_) next_sst_star_phase();
    ++stats_.iterations;
    // Line 3: sample (Alg. 5 with a lead path, uniform otherwise).
    int sample_layer = -1;
    sample_state(sample_, sample_layer);
    // Line 4: SST best-near selection among active nodes.
    const int parent = best_near(sample_);
    // Lines 5-9: random control held for a random whole number of steps, propagated and tested.
    // With blossom = k > 1 (beyond the paper, DIRT-style), k such edges are tried and the valid one
    // ending nearest to the sample is kept.
    const std::int64_t k0 = step_index_[parent];
    const bool guided = lead_ != nullptr;
    Control u = Control::Zero();
    int steps = 0, layer = 0;
    double best_d2 = kInf;
    for (int b = 0; b < std::max(1, opt_.blossom); ++b) {
      const Control ub = random_control(parent);
      int sb = static_cast<int>(rng_.uniform_int(opt_.min_steps, opt_.max_steps));
      if (!propagate(parent, ub, sb, candidate_)) continue;
      // Lines 10-11: layer of the new node, adjacent to the parent's layer.
      int lb = 0;
      if (guided) {
        lb = lead_->assign_layer(dyn_.position(candidate_[static_cast<std::size_t>(sb - 1)]));
        if (opt_.layer_check && std::abs(lb - layer_[parent]) > 1) {
          ++stats_.rejected_layer;
          continue;
        }
      }
      if (opt_.blossom > 1) {
        selection_point(candidate_[static_cast<std::size_t>(sb - 1)],
                        static_cast<double>(k0 + sb) * opt_.step, cq_);
        double d2 = 0;
        for (int i = 0; i < kSelDim; ++i) d2 += (cq_[i] - sq_[i]) * (cq_[i] - sq_[i]);
        if (!(d2 < best_d2)) continue;
        best_d2 = d2;
      }
      u = ub;
      steps = sb;
      layer = lb;
      std::swap(candidate_, edge_);
      if (opt_.blossom <= 1) break;
    }
    if (steps == 0) return;
    const State x = edge_[static_cast<std::size_t>(steps - 1)];
    // Line 12: incremental STL monitor over every sample of the edge, and the task progress.
    std::copy_n(record(parent), rec_size_, scratch_.data());
    std::uint32_t progress = progress_[parent];
    for (int s = 0; s < steps; ++s) {
      const double t = static_cast<double>(k0 + s + 1) * opt_.step;
      const State& xs = edge_[static_cast<std::size_t>(s)];
      mon_.step(scratch_.data(), t, xs.data());
      if (progress != all_goals_) progress |= goals_met(t, dyn_.position(xs), progress);
    }
    const stl::Verdict verdict = mon_.verdict(scratch_.data());
    const double cost = node_cost(opt_.cost, cost_[parent], verdict.star);
    // Lines 13-16 with SST's witness test (IsNodeLocallyBest): keep only locally best nodes.
    const double t_end = static_cast<double>(k0 + steps) * opt_.step;
    witness_point(x, t_end, wq_);
    const std::uint64_t tag = witness_tag(layer, progress);
    const int witness = nearest_witness(tag);
    if (witness >= 0) {
      const int rep = rep_[static_cast<std::size_t>(witness)];
      if (rep >= 0 && !(cost < cost_[rep])) {
        ++stats_.rejected_dominated;
        return;
      }
    }
    const int id = add_node(x, k0 + steps, parent, u, steps, cost, layer, progress, scratch_.data());
    if (witness < 0) {
      add_witness(id, tag);
      return consider(id, verdict);
    }
    // SST PruneDominatedNodes: the old representative leaves the active set; inactive leaves go.
    const int old = rep_[static_cast<std::size_t>(witness)];
    rep_[static_cast<std::size_t>(witness)] = id;
    if (old >= 0 && opt_.prune) {
      deactivate(old);
      delete_inactive_leaves(old);
    }
    // Lines 17-18: goal test on the root-to-node trajectory.
    consider(id, verdict);
  }

  /// Counters and best values so far.
  SstStats stats() const {
    SstStats s = stats_;
    s.selection_radius = selection_radius_;
    s.pruning_radius = pruning_radius_;
    s.active = selection_.size();
    s.witnesses = rep_.size();
    s.created = parent_.size();
    return s;
  }

  bool solved() const noexcept { return stats_.solved; }

  /// The best satisfying trajectory if any, else the best unsatisfying one (highest robustness).
  ControlSequence<D> best() const { return extract(stats_.solved ? best_solution_ : best_partial_); }

  /// The edges of every live node as chains of segments (for pictures): each edge re-integrated,
  /// keeping every `stride`-th step and the end.
  void edges(std::vector<std::pair<Vec2, Vec2>>& out, int stride = 3,
             std::size_t max_segments = 200000) const {
    out.clear();
    for (std::size_t i = 1; i < parent_.size() && out.size() < max_segments; ++i) {
      if (!alive_[i]) continue;
      const State& x0 = state_[static_cast<std::size_t>(parent_[i])];
      Vec2 a = dyn_.position(x0);
      EdgeIntegrator<D> edge(dyn_, opt_.integration, x0, control_[i], opt_.step);
      for (int s = 0; s < steps_[i]; ++s) {
        const State x = edge.next();
        if ((s + 1) % std::max(stride, 1) != 0 && s + 1 != steps_[i]) continue;
        const Vec2 b = dyn_.position(x);
        out.emplace_back(a, b);
        a = b;
      }
    }
  }

  /// The monitor's verdict on the root-to-node trajectory of node `id`.
  stl::Verdict verdict(int id) const { return mon_.verdict(record(id)); }
  /// The control sequence from the root to node `id` (any node ever created).
  ControlSequence<D> path_to(int id) const { return extract(id); }

  /// Node as seen by for_each_node().
  struct NodeView {
    int id, parent;
    const State& state;
    double time, cost;
    int layer;
    std::uint32_t progress;
    bool active, alive;
  };
  /// Calls f(NodeView) for every node ever created (dead ones too, with alive = false).
  template <class F>
  void for_each_node(F&& f) const {
    for (std::size_t i = 0; i < parent_.size(); ++i)
      f(NodeView{static_cast<int>(i), parent_[i], state_[i], static_cast<double>(step_index_[i]) * opt_.step,
                 cost_[i], layer_[i], progress_[i], active_[i] != 0, alive_[i] != 0});
  }

  /// Witness as seen by for_each_witness(): its point (state embedding, weighted time), class and
  /// representative node.
  struct WitnessView {
    int id, representative;
    const std::array<double, kWitDim>& point;
    int layer;
    std::uint32_t progress;
  };
  /// Calls f(WitnessView) for every witness.
  template <class F>
  void for_each_witness(F&& f) const {
    for (std::size_t i = 0; i < rep_.size(); ++i)
      f(WitnessView{static_cast<int>(i), rep_[i], witness_at_[i],
                    static_cast<int>(witness_tag_[i] & 0xFFFFFFFFu),
                    static_cast<std::uint32_t>(witness_tag_[i] >> 32)});
  }
  /// The point node `id` has in the witness metric (to compare with WitnessView::point).
  std::array<double, kWitDim> witness_metric_point(int id) const {
    std::array<double, kWitDim> p{};
    const auto i = static_cast<std::size_t>(id);
    witness_point(state_[i], static_cast<double>(step_index_[i]) * opt_.step, p);
    return p;
  }

  const SstOptions& options() const noexcept { return opt_; }
  const geometric::LeadPath* lead_path() const noexcept { return lead_; }
  /// Bytes held per created node by the tree's arrays (excluding the k-d trees).
  std::size_t bytes_per_node() const noexcept {
    return sizeof(State) + sizeof(Control) + sizeof(std::int64_t) + 3 * sizeof(int) + sizeof(double) +
           sizeof(int) + sizeof(std::uint32_t) + 2 * sizeof(std::uint8_t) + sizeof(int) +
           rec_size_ * sizeof(double);
  }

 private:
  /// Alg. 4 lines 7-9: integrates `steps` steps of `u` from `parent` into `out` (the count may be cut
  /// at the horizon), testing every step for validity and for the distance to the lead path. Both
  /// tests are distances (clearance, distance to GP) and the position moves at most h * max_speed per
  /// step, so after one exact test the next floor(slack / (h v)) steps are known to pass and are not
  /// tested again: the same answers as testing every step, for less work.
  bool propagate(int parent, const Control& u, int& steps, std::vector<State>& out) {
    const std::int64_t k0 = step_index_[static_cast<std::size_t>(parent)];
    const auto max_k = static_cast<std::int64_t>(std::floor(opt_.horizon / opt_.step + 1e-9));
    if (k0 + steps > max_k) {
      steps = static_cast<int>(max_k - k0);
      if (steps < 1) {
        ++stats_.rejected_horizon;
        return false;
      }
    }
    const bool check_prop = lead_ != nullptr && opt_.propagation_check;
    const double reach = opt_.step * dyn_.max_speed() * (1.0 + 1e-9);
    int free_steps = 0, near_steps = 0;
    EdgeIntegrator<D> edge(dyn_, opt_.integration, state_[static_cast<std::size_t>(parent)], u, opt_.step);
    for (int s = 0; s < steps; ++s) {
      const State x = edge.next();
      const bool test_free = free_steps == 0;
      const bool test_near = check_prop && near_steps == 0;
      if (!test_free) --free_steps;
      if (check_prop && !test_near) --near_steps;
      if (test_free || test_near) {
        const Vec2 p = dyn_.position(x);
        if (test_free) {
          const double c = ws_.clearance(p);
          if (!(c > 0) || !ws_.valid(p)) {
            ++stats_.rejected_collision;
            return false;
          }
          free_steps = safe_steps(c, reach);
        }
        if (test_near) {
          const double slack = opt_.propagation_radius - lead_->distance(p);
          if (slack < 0) {
            ++stats_.rejected_propagation;  // Alg. 4 line 9: reject states farther than r_prop from GP
            return false;
          }
          near_steps = safe_steps(slack, reach);
        }
      }
      out[static_cast<std::size_t>(s)] = x;
    }
    return true;
  }

  /// Steps after a test at distance `slack` that cannot cross the boundary (moving at most `reach` per step).
  static int safe_steps(double slack, double reach) noexcept {
    if (!(reach > 0)) return std::numeric_limits<int>::max();
    const double n = std::floor(slack / reach);
    return n >= 1e6 ? 1000000 : static_cast<int>(n);
  }

  /// SST*: the phase that has just ended shrinks both radii; the next one is longer.
  void next_sst_star_phase() {
    if (stats_.iterations > 0) {
      ++stats_.sst_star_phase;
      selection_radius_ *= opt_.sst_star_factor;
      pruning_radius_ *= opt_.sst_star_factor;
    }
    const double j = stats_.sst_star_phase;
    const double length = (1.0 + std::log(std::max(j, 1.0))) *
                          std::pow(opt_.sst_star_factor, -(D::kStateDim + D::kControlDim + 1) * j) *
                          static_cast<double>(opt_.sst_star_iterations);
    // Past 2^62 iterations the phase never ends (and the sum stays exact).
    phase_end_ = length >= 0x1p62 ? std::numeric_limits<std::uint64_t>::max()
                                  : stats_.iterations + static_cast<std::uint64_t>(std::max(length, 1.0));
  }

  void validate_options() const {
    auto positive = [](double v, const char* name) {
      if (!(v > 0) || !std::isfinite(v))
        throw InvalidArgument(std::string(name) + " must be > 0, got " + format_number(v));
    };
    positive(opt_.step, "step");
    positive(opt_.selection_radius, "selection_radius");
    positive(opt_.pruning_radius, "pruning_radius");
    positive(opt_.horizon, "horizon");
    if (opt_.min_steps < 1 || opt_.max_steps < opt_.min_steps)
      throw InvalidArgument("need 1 <= min_steps <= max_steps, got " + std::to_string(opt_.min_steps) +
                            " and " + std::to_string(opt_.max_steps));
    if (lead_ != nullptr) {
      positive(opt_.sampler_radius, "sampler_radius");
      positive(opt_.propagation_radius, "propagation_radius");
    }
    if (!(opt_.goal_bias >= 0 && opt_.goal_bias <= 1)) throw InvalidArgument("goal_bias must be in [0, 1]");
    if (opt_.sst_star) {
      if (opt_.sst_star_iterations == 0) throw InvalidArgument("sst_star_iterations must be >= 1, got 0");
      if (!(opt_.sst_star_factor > 0 && opt_.sst_star_factor < 1))
        throw InvalidArgument("sst_star_factor must be in (0, 1), got " +
                              format_number(opt_.sst_star_factor));
    }
  }

  double* record(int id) noexcept { return records_.data() + static_cast<std::size_t>(id) * rec_size_; }
  const double* record(int id) const noexcept {
    return records_.data() + static_cast<std::size_t>(id) * rec_size_;
  }

  void add_root(const State& s) {
    all_goals_ = goals_.size() == 32 ? 0xFFFFFFFFu : ((1u << goals_.size()) - 1u);
    scratch_.assign(rec_size_, 0.0);
    mon_.reset(scratch_.data());
    mon_.step(scratch_.data(), 0.0, s.data());  // the start state is the sample at t = 0
    const std::uint32_t progress = goals_met(0.0, dyn_.position(s), 0);
    const stl::Verdict v = mon_.verdict(scratch_.data());
    const int layer = lead_ != nullptr ? lead_->assign_layer(dyn_.position(s)) : 0;
    const double cost = node_cost(opt_.cost, 0.0, v.star);
    const int id = add_node(s, 0, -1, Control::Zero(), 0, cost, layer, progress, scratch_.data());
    witness_point(s, 0.0, wq_);
    add_witness(id, witness_tag(layer, progress));
    consider(id, v);
  }

  int add_node(const State& x, std::int64_t k, int parent, const Control& u, int steps, double cost,
               int layer, std::uint32_t progress, const double* rec) {
    const int id = static_cast<int>(parent_.size());
    state_.push_back(x);
    step_index_.push_back(k);
    parent_.push_back(parent);
    control_.push_back(u);
    steps_.push_back(steps);
    cost_.push_back(cost);
    layer_.push_back(layer);
    progress_.push_back(progress);
    children_.push_back(0);
    active_.push_back(1);
    alive_.push_back(1);
    records_.insert(records_.end(), rec, rec + rec_size_);
    if (parent >= 0) ++children_[static_cast<std::size_t>(parent)];
    selection_point(x, static_cast<double>(k) * opt_.step, sq_);
    selection_.insert(static_cast<std::size_t>(id), sq_);
    ++stats_.tree_states;
    return id;
  }

  void deactivate(int id) {
    if (!active_[static_cast<std::size_t>(id)]) return;
    active_[static_cast<std::size_t>(id)] = 0;
    selection_.remove(static_cast<std::size_t>(id));
  }

  /// Deletes `id` if it is an inactive leaf, then its parent if that became one, and so on.
  void delete_inactive_leaves(int id) {
    while (id > 0 && alive_[static_cast<std::size_t>(id)] && !active_[static_cast<std::size_t>(id)] &&
           children_[static_cast<std::size_t>(id)] == 0) {
      alive_[static_cast<std::size_t>(id)] = 0;
      --stats_.tree_states;
      const int p = parent_[static_cast<std::size_t>(id)];
      --children_[static_cast<std::size_t>(p)];
      id = p;
    }
  }

  std::uint32_t goals_met(double t, const Vec2& p, std::uint32_t have) const noexcept {
    std::uint32_t met = 0;
    for (std::size_t i = 0; i < goals_.size(); ++i) {
      const std::uint32_t bit = 1u << i;
      if ((have & bit) != 0) continue;
      const TimedGoal& g = goals_[i];
      if (t >= g.a && t <= g.b && g.region.contains(p)) met |= bit;
    }
    return met;
  }

  void selection_point(const State& x, double t, std::array<double, kSelDim>& out) const noexcept {
    metric_.embed(x, out);
    out[kSelDim - 1] = schedule_ != nullptr ? opt_.time_weight * t : 0.0;
  }

  void witness_point(const State& x, double t, std::array<double, kWitDim>& out) const noexcept {
    metric_.embed(x, out);
    out[kWitDim - 1] = opt_.time_weight * t;
  }

  /// A new witness at wq_, represented by node `rep`.
  void add_witness(int rep, std::uint64_t tag) {
    witnesses_.insert(rep_.size(), wq_, tag);
    rep_.push_back(rep);
    witness_tag_.push_back(tag);
    witness_at_.push_back(wq_);
  }

  /// The witness class: nodes of different layers or task progress are never compared.
  static std::uint64_t witness_tag(int layer, std::uint32_t progress) noexcept {
    return (static_cast<std::uint64_t>(progress) << 32) | static_cast<std::uint32_t>(layer);
  }

  /// The witness of the class `tag` nearest to wq_ if it is within the pruning radius, else -1
  /// (ties to the lower id). The radius test is on the distance, as in Li et al.
  int nearest_witness(std::uint64_t tag) const {
    const double r = pruning_radius_;
    int best = -1;
    double best_d2 = kInf;
    // Candidates are gathered slightly beyond r so that the test below, on sqrt(d2), decides.
    witnesses_.visit_within(
        wq_, r * (1.0 + 1e-12),
        [&](std::size_t id, double d2) {
          if (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(id) < best)) {
            best = static_cast<int>(id);
            best_d2 = d2;
          }
        },
        tag);
    return best >= 0 && std::sqrt(best_d2) <= r ? best : -1;
  }

  void sample_state(State& out, int& layer) {
    Vec2 p;
    layer = -1;
    if (lead_ != nullptr && opt_.spatial_bias) {
      layer = lead_->sample(rng_, opt_.sampler_radius, p);  // Alg. 5: layer first, then a point near it
    } else {
      p = Vec2(rng_.uniform(ws_.lo().x(), ws_.hi().x()), rng_.uniform(ws_.lo().y(), ws_.hi().y()));
    }
    if (!goals_.empty() && opt_.goal_bias > 0 && rng_.bernoulli(opt_.goal_bias)) {
      if (lead_ != nullptr) {
        // The goal this layer leads to (sub-path 2i and goal layer 2i+1 both belong to goal i).
        if (layer < 0) layer = static_cast<int>(rng_.uniform_int(0, lead_->num_layers() - 1));
        const auto& regions = lead_->goal_regions();
        const auto gi = std::min<std::size_t>(static_cast<std::size_t>(layer / 2), regions.size() - 1);
        p = sample_in_region(regions[gi]);
        layer = std::min(2 * static_cast<int>(gi) + 1, lead_->num_layers() - 1);
      } else {
        const auto g =
            static_cast<std::size_t>(rng_.uniform_int(0, static_cast<std::int64_t>(goals_.size()) - 1));
        p = sample_in_region(goals_[g].region);
      }
    }
    sample_time_ = 0.0;
    if (schedule_ != nullptr && layer < 0) layer = lead_->assign_layer(p);
    if (schedule_ != nullptr)
      sample_time_ = schedule_->time_at(layer, p) + rng_.uniform(-opt_.time_spread, opt_.time_spread);
    out.setZero();
    out[0] = p.x();
    out[1] = p.y();
    for (int i = 2; i < D::kStateDim; ++i)
      if (dyn_.is_angle(i)) out[i] = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    if constexpr (requires {
                    { dyn_.state_lower() } -> std::convertible_to<State>;
                    { dyn_.state_upper() } -> std::convertible_to<State>;
                  }) {
      // Bounded components (a second-order car's speed and steering) are sampled over their range,
      // as SST samples the whole state space; without bounds they stay 0.
      const State lo = dyn_.state_lower(), hi = dyn_.state_upper();
      for (int i = 2; i < D::kStateDim; ++i)
        if (!dyn_.is_angle(i) && std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] < hi[i])
          out[i] = rng_.uniform(lo[i], hi[i]);
    }
  }

  Vec2 sample_in_region(const Region& r) {
    if (r.kind == Region::Kind::Box)
      return Vec2(rng_.uniform(r.min.x(), r.max.x()), rng_.uniform(r.min.y(), r.max.y()));
    const double rad = r.radius * std::sqrt(rng_.uniform01());
    const double ang = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    return r.center + rad * Vec2(std::cos(ang), std::sin(ang));
  }

  Control random_control(int parent) {
    Control u;
    const Control lo = dyn_.control_lower();
    const Control hi = dyn_.control_upper();
    for (int i = 0; i < D::kControlDim; ++i) u[i] = rng_.uniform(lo[i], hi[i]);
    if constexpr (requires { D::kSpeedControl; }) {
      if (schedule_ != nullptr && opt_.speed_bias > 0 && rng_.bernoulli(opt_.speed_bias)) {
        // Pace along the lead path: a speed around the one that keeps the parent on schedule.
        constexpr int k = D::kSpeedControl;
        const auto pi = static_cast<std::size_t>(parent);
        const double v = schedule_->desired_speed(layer_[pi], dyn_.position(state_[pi]),
                                                  static_cast<double>(step_index_[pi]) * opt_.step);
        const double vlo = std::isinf(v) ? 0.8 * hi[k] : std::max(lo[k], 0.5 * v);
        const double vhi = std::isinf(v) ? hi[k] : std::min(hi[k], 1.5 * v);
        if (vlo < vhi)
          u[k] = rng_.uniform(vlo, vhi);
        else
          u[k] = std::clamp(v, lo[k], hi[k]);
      }
    } else if constexpr (VelocityPaced<D>) {
      // No speed control (a double integrator): accelerate towards the scheduled velocity (pacing.hpp).
      if (schedule_ != nullptr && opt_.speed_bias > 0 && rng_.bernoulli(opt_.speed_bias)) {
        const auto pi = static_cast<std::size_t>(parent);
        pace_acceleration(dyn_, *schedule_, layer_[pi], state_[pi],
                          static_cast<double>(step_index_[pi]) * opt_.step, opt_.propagation_radius, rng_, u);
      }
    }
    return u;
  }

  /// SST BestNear: the lowest-cost active node within delta_BN of the sample, else the nearest one.
  int best_near(const State& sample) {
    selection_point(sample, sample_time_, sq_);
    int best = -1;
    double best_cost = kInf, best_d2 = kInf;
    selection_.visit_within(sq_, selection_radius_, [&](std::size_t id, double d2) {
      const double c = cost_[id];
      // Lowest cost; ties (common: the paper's cost is flat between windows) go to the nearest node,
      // then to the lower id, so the choice does not depend on the k-d tree's visiting order.
      if (c < best_cost ||
          (c == best_cost && (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(id) < best)))) {
        best = static_cast<int>(id);
        best_cost = c;
        best_d2 = d2;
      }
    });
    if (best >= 0) return best;
    // Never empty: a node is deactivated only when its replacement is inserted.
    const auto n = selection_.nearest(sq_);
    return n ? static_cast<int>(n->id) : 0;
  }

  /// Lines 17-18: record satisfying trajectories and the best partial one.
  void consider(int id, const stl::Verdict& v) {
    bool satisfied;
    double rho = v.value;
    if (v.exact) {
      satisfied = v.value >= 0;
    } else {
      satisfied = v.lo >= 0;  // sound: lo bounds the prefix itself
      rho = satisfied ? v.lo : v.star;
    }
    if (satisfied) {
      const bool better =
          !stats_.solved ||
          (opt_.cost == CostMode::Paper
               ? (cost_[id] < stats_.best_cost || (cost_[id] == stats_.best_cost && rho > solution_rho_))
               : rho > solution_rho_);
      if (better) {
        if (!stats_.solved)
          stats_.first_solution_time =
              run_started_ == Clock::time_point{}
                  ? 0.0
                  : std::chrono::duration<double>(Clock::now() - run_started_).count();
        stats_.solved = true;
        best_solution_ = id;
        solution_rho_ = rho;
        stats_.best_cost = cost_[id];
        stats_.best_robustness = rho;
      }
      return;
    }
    if (stats_.solved) return;
    // Partial: more goals met first, then higher robustness, then higher star robustness.
    const int met = std::popcount(progress_[id]);
    const double star = std::isnan(v.star) ? -kInf : v.star;
    const bool better =
        best_partial_ < 0 || met > partial_met_ ||
        (met == partial_met_ && (rho > partial_rho_ || (rho == partial_rho_ && star > partial_star_)));
    if (better) {
      best_partial_ = id;
      partial_met_ = met;
      partial_rho_ = rho;
      partial_star_ = star;
      stats_.best_robustness = std::max(stats_.best_robustness, rho);
    }
  }

  ControlSequence<D> extract(int id) const {
    ControlSequence<D> out;
    if (id < 0) return out;
    out.node = id;
    out.cost = cost_[static_cast<std::size_t>(id)];
    out.layer = layer_[static_cast<std::size_t>(id)];
    out.goals_met = std::popcount(progress_[static_cast<std::size_t>(id)]);
    const stl::Verdict v = mon_.verdict(record(id));
    out.robustness = v.exact ? v.value : v.lo;
    for (int n = id; n > 0; n = parent_[static_cast<std::size_t>(n)]) {
      out.controls.push_back(control_[static_cast<std::size_t>(n)]);
      out.durations.push_back(steps_[static_cast<std::size_t>(n)]);
    }
    std::reverse(out.controls.begin(), out.controls.end());
    std::reverse(out.durations.begin(), out.durations.end());
    return out;
  }

  void finish(const std::function<void(const SstStats&)>& progress) {
    if (progress) progress(stats());
  }

  const D& dyn_;
  const world::Workspace& ws_;
  const stl::Monitor& mon_;
  std::vector<TimedGoal> goals_;
  const geometric::LeadPath* lead_;
  const geometric::TimedLead* schedule_;
  SstOptions opt_;
  Metric metric_;
  Rng rng_;
  std::size_t rec_size_;
  std::uint32_t all_goals_ = 0;

  // Nodes, structure of arrays; ids are indices, handed out once and never reused.
  std::vector<State> state_;
  std::vector<std::int64_t> step_index_;  // node time = step_index * step, exactly reproducible
  std::vector<int> parent_;
  std::vector<Control> control_;
  std::vector<int> steps_;
  std::vector<double> cost_;
  std::vector<int> layer_;
  std::vector<std::uint32_t> progress_;
  std::vector<int> children_;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint8_t> alive_;
  std::vector<double> records_;  // rec_size_ doubles per node: the STL monitor state

  // Cells twice the query radius: every ball meets 2 cells per gridded coordinate (measured best,
  // docs/benchmarks.md).
  static constexpr double kCellPerRadius = 2.0;
  SelectionIndex selection_;                             // active nodes
  WitnessIndex witnesses_;                               // ids are indices of rep_
  std::vector<int> rep_;                                 // representative node of each witness
  std::vector<std::uint64_t> witness_tag_;               // class of each witness
  std::vector<std::array<double, kWitDim>> witness_at_;  // point of each witness

  // Scratch, reused every iteration (no allocation once warm).
  std::vector<State> edge_, candidate_;  // accepted edge and the one being tried (swapped)
  std::array<double, kSelDim> cq_{};
  std::vector<double> scratch_;
  std::array<double, kSelDim> sq_{};
  std::array<double, kWitDim> wq_{};
  State sample_ = State::Zero();
  double sample_time_ = 0.0;

  SstStats stats_;
  double selection_radius_;      // delta_BN now (SST* shrinks it)
  double pruning_radius_;        // delta_s now (SST* shrinks it)
  std::uint64_t phase_end_ = 0;  // SST*: iteration at which the current phase ends
  Clock::time_point run_started_{};
  int best_solution_ = -1;
  double solution_rho_ = -kInf;
  int best_partial_ = -1;
  int partial_met_ = -1;
  double partial_rho_ = -kInf;
  double partial_star_ = -kInf;
};

}  // namespace lgsst::kino
