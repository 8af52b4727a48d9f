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
///
/// The parts live in their own headers: options and counters (sst_options.hpp), the nodes
/// (node_store.hpp), the sampling and propagation that the lead path guides (guidance.hpp), the
/// witnesses (witness_set.hpp). This class is the algorithm that ties them together.

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/core/random.hpp"
#include "lgsst/dynamics/concepts.hpp"
#include "lgsst/dynamics/integrators.hpp"
#include "lgsst/geometric/lead_path.hpp"
#include "lgsst/geometric/timed_lead.hpp"
#include "lgsst/kinodynamic/guidance.hpp"
#include "lgsst/kinodynamic/node_store.hpp"
#include "lgsst/kinodynamic/simulate.hpp"
#include "lgsst/kinodynamic/sst_options.hpp"
#include "lgsst/kinodynamic/state_metric.hpp"
#include "lgsst/kinodynamic/stl_cost.hpp"
#include "lgsst/kinodynamic/witness_set.hpp"
#include "lgsst/spatial/tagged_index.hpp"
#include "lgsst/stl/monitor.hpp"
#include "lgsst/world/workspace.hpp"

namespace lgsst::kinodynamic {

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
  using SelectionPoint = std::array<double, kSelDim>;
  using WitnessPoint = std::array<double, kWitDim>;

  /// `lead` may be null (SST-STL); `schedule` (a time parametrisation of `lead`) may be null too.
  /// `spec` (optional) is the formula the monitor was compiled from: when the monitor is not exact
  /// (nested temporal operators), candidate nodes are decided by its offline robustness (see
  /// check_candidate()). Dynamics, workspace, monitor, lead, schedule and spec must outlive the planner.
  LayeredSst(const D& dynamics, const world::Workspace& workspace, const State& start,
             const stl::Monitor& monitor, std::span<const TimedGoal> goals, const geometric::LeadPath* lead,
             const SstOptions& options, std::uint64_t seed, const geometric::TimedLead* schedule = nullptr,
             const stl::Formula* spec = nullptr)
      : dyn_(dynamics),
        mon_(monitor),
        offline_(monitor.exact() ? nullptr : spec),
        opt_(checked(options, lead != nullptr)),
        guide_(dynamics, workspace, start, goals, lead, schedule, options),
        metric_(dynamics, options.angle_weight),
        rng_(seed),
        nodes_(monitor.record_size()),
        selection_(kSelectionCellPerRadius * options.selection_radius, {0, 1, kSelDim - 1},
                   kSelectionFinestCellPerRadius * options.selection_radius),
        witnesses_(kWitnessCellPerRadius * options.pruning_radius, std::array<int, 3>{0, 1, kWitDim - 1}),
        radii_{options.selection_radius, options.pruning_radius, 0} {
    if (goals.size() > 32)
      throw InvalidArgument("at most 32 goals are supported, got " + std::to_string(goals.size()));
    State s = start;
    dyn_.normalize(s);
    if (!workspace.valid(dyn_.position(s)))
      throw InvalidArgument("start state is not valid (out of bounds or in collision)");
    if (lead != nullptr)
      for (int g : lead->order()) {
        if (g < 0 || static_cast<std::size_t>(g) >= goals.size()) {
          order_bits_.clear();  // a lead for other goals: its layers are not tied to the progress
          break;
        }
        order_bits_.push_back(1u << g);
      }
    edge_.resize(static_cast<std::size_t>(opt_.max_steps));
    candidate_.resize(static_cast<std::size_t>(opt_.max_steps));
    record_.resize(nodes_.record_size());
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
        if (opt_.max_iterations != 0 && stats_.iterations >= opt_.max_iterations)
          return finish(progress, started);
        if (stats_.iterations >= budget_end) return finish(progress, started);
        iterate();
        if (stats_.solved && opt_.stop_at_first) return finish(progress, started);
      }
      const auto now = Clock::now();
      if (progress && now >= next_progress) {
        progress(stats());
        next_progress =
            now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_period));
      }
      if (offline_ != nullptr && pending_ != kNoNode &&
          (stats_.iterations / kCheck) % kChecksPerCandidate == 0) {
        if (pending_fresh_ != pending_ && pending_fresh_ != kNoNode) check_candidate(pending_fresh_);
        check_candidate(pending_);
        pending_ = pending_fresh_ = kNoNode;
        if (stats_.solved && opt_.stop_at_first) return finish(progress, started);
      }
      if (now >= deadline) return finish(progress, started);
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) return finish(progress, started);
      if (opt_.cancel != nullptr && opt_.cancel->load(std::memory_order_relaxed))
        return finish(progress, started);
    }
  }

  /// One iteration of Alg. 4 (lines 3-20).
  void iterate() {
    if (opt_.sst_star && stats_.iterations >= radii_.phase_end) next_sst_star_phase();
    ++stats_.iterations;
    // Line 3: sample (Alg. 5 with a lead path, uniform otherwise), with a scheduled time.
    const auto sample = guide_.sample(rng_);
    const SelectionPoint sq = selection_point(sample.state, sample.time);
    // Line 4: SST best-near selection among active nodes.
    const NodeId parent = best_near(sq);
    // Lines 5-11: the new edge (random control and duration, propagated, tested, task progress and
    // layer assigned).
    const Edge e = extend(parent, sq);
    if (e.steps == 0) return;
    // Line 12: incremental STL monitor over every sample of the edge.
    const std::int64_t k0 = nodes_.step_index(parent);
    std::copy_n(nodes_.record(parent), nodes_.record_size(), record_.data());
    for (int s = 0; s < e.steps; ++s) {
      const double t = static_cast<double>(k0 + s + 1) * opt_.step;
      mon_.step(record_.data(), t, edge_[static_cast<std::size_t>(s)].data());
    }
    const std::uint32_t progress = e.progress;
    const stl::Verdict verdict = mon_.verdict(record_.data());
    const double cost = node_cost(opt_.cost, nodes_.cost(parent), verdict.star);
    // Lines 13-16 with SST's witness test (IsNodeLocallyBest): keep only locally best nodes.
    const State x = edge_[static_cast<std::size_t>(e.steps - 1)];
    const WitnessPoint wq = witness_point(x, static_cast<double>(k0 + e.steps) * opt_.step);
    const std::uint64_t tag = witness_tag(e.layer, progress);
    const int witness = witnesses_.nearest(wq, tag, radii_.pruning);
    const NodeId old = witness >= 0 ? witnesses_.representative(static_cast<std::size_t>(witness)) : kNoNode;
    if (old != kNoNode && !locally_best(cost, verdict, old)) {
      ++stats_.rejected_dominated;
      return;
    }
    const NodeId id =
        add_node({x, k0 + e.steps, parent, e.control, e.steps, cost, e.layer, progress, verdict.hopeless()});
    if (witness < 0) {
      witnesses_.add(wq, tag, id);
    } else {
      // SST PruneDominatedNodes: the old representative leaves the active set; inactive leaves go.
      witnesses_.represent(static_cast<std::size_t>(witness), id);
      if (old != kNoNode && opt_.prune) prune(old);
    }
    // Lines 17-18: goal test on the root-to-node trajectory.
    consider(id, verdict);
  }

  /// Counters and best values so far.
  SstStats stats() const {
    SstStats s = stats_;
    s.selection_radius = radii_.selection;
    s.pruning_radius = radii_.pruning;
    s.active = selection_.size();
    s.witnesses = witnesses_.size();
    s.created = nodes_.size();
    return s;
  }

  bool solved() const noexcept { return stats_.solved; }

  /// The best satisfying trajectory if any, else the best unsatisfying one (highest robustness).
  ControlSequence<D> best() const {
    if (!stats_.solved) return extract(best_.partial);
    ControlSequence<D> out = extract(best_.solution);
    out.robustness = best_.solution_rho;  // the offline value when check_candidate() decided it
    return out;
  }

  /// The edges of every live node as chains of segments (for pictures): each edge re-integrated,
  /// keeping every `stride`-th step and the end.
  void edges(std::vector<std::pair<Vec2, Vec2>>& out, int stride = 3,
             std::size_t max_segments = 200000) const {
    out.clear();
    for (std::size_t i = 1; i < nodes_.size() && out.size() < max_segments; ++i) {
      const auto n = static_cast<NodeId>(i);
      if (!nodes_.alive(n)) continue;
      const State& x0 = nodes_.state(nodes_.parent(n));
      Vec2 a = dyn_.position(x0);
      EdgeIntegrator<D> edge(dyn_, opt_.integration, x0, nodes_.control(n), opt_.step);
      const int steps = nodes_.steps(n);
      for (int s = 0; s < steps; ++s) {
        const State x = edge.next();
        if ((s + 1) % std::max(stride, 1) != 0 && s + 1 != steps) continue;
        const Vec2 b = dyn_.position(x);
        out.emplace_back(a, b);
        a = b;
      }
    }
  }

  /// The monitor's verdict on the root-to-node trajectory of node `id`.
  stl::Verdict verdict(int id) const { return mon_.verdict(nodes_.record(static_cast<NodeId>(id))); }
  /// The control sequence from the root to node `id` (any node ever created).
  ControlSequence<D> path_to(int id) const { return extract(static_cast<NodeId>(id)); }

  /// Node as seen by for_each_node().
  struct NodeView {
    int id, parent;
    const State& state;
    double time, cost;
    int layer;
    std::uint32_t progress;
    bool active, alive;
    bool doomed;  ///< no extension can satisfy (stl::Verdict::hopeless when it was created)
  };
  /// Calls f(NodeView) for every node ever created (dead ones too, with alive = false).
  template <class F>
  void for_each_node(F&& f) const {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const auto n = static_cast<NodeId>(i);
      f(NodeView{to_int(n), to_int(nodes_.parent(n)), nodes_.state(n), time_of(n), nodes_.cost(n),
                 nodes_.layer(n), nodes_.progress(n), nodes_.active(n), nodes_.alive(n), nodes_.doomed(n)});
    }
  }

  /// Witness as seen by for_each_witness(): its point (state embedding, weighted time), class and
  /// representative node.
  struct WitnessView {
    int id, representative;
    const WitnessPoint& point;
    int layer;
    std::uint32_t progress;
  };
  /// Calls f(WitnessView) for every witness.
  template <class F>
  void for_each_witness(F&& f) const {
    for (std::size_t i = 0; i < witnesses_.size(); ++i) {
      const std::uint64_t tag = witnesses_.tag(i);
      f(WitnessView{static_cast<int>(i), to_int(witnesses_.representative(i)), witnesses_.point(i),
                    static_cast<int>(tag & 0xFFFFFFFFu), static_cast<std::uint32_t>(tag >> 32)});
    }
  }
  /// The point node `id` has in the witness metric (to compare with WitnessView::point).
  WitnessPoint witness_metric_point(int id) const {
    const auto n = static_cast<NodeId>(id);
    return witness_point(nodes_.state(n), time_of(n));
  }
  /// The point a state at time `t` has in the selection metric, where best-near measures distances.
  SelectionPoint selection_metric_point(const State& x, double t) const { return selection_point(x, t); }
  /// The node that best-near (Alg. 4 line 4) would extend towards a sample `x` at time `t`.
  int select_parent(const State& x, double t) const { return to_int(best_near(selection_point(x, t))); }

  const SstOptions& options() const noexcept { return opt_; }
  /// Bytes held per created node by the tree's arrays (excluding the indexes).
  std::size_t bytes_per_node() const noexcept { return nodes_.bytes_per_node(); }

 private:
  /// An accepted edge of Alg. 4 lines 5-11 (steps = 0: none).
  struct Edge {
    Control control;
    int steps;
    int layer;
    std::uint32_t progress;  ///< goals met by the end of the edge
  };

  static const SstOptions& checked(const SstOptions& o, bool guided) {
    validate(o, guided);
    return o;
  }

  double time_of(NodeId n) const noexcept { return static_cast<double>(nodes_.step_index(n)) * opt_.step; }

  /// Lines 5-11: a random control held for a random whole number of steps (line 5-6), propagated
  /// and tested (lines 7-9, into edge_), its layer adjacent to the parent's (lines 10-11). With
  /// blossom = k > 1 (beyond the paper, DIRT-style), k such edges are tried and the valid one ending
  /// nearest to the sample point `sq` is kept.
  Edge extend(NodeId parent, const SelectionPoint& sq) {
    const std::int64_t k0 = nodes_.step_index(parent);
    const int parent_layer = nodes_.layer(parent);
    const State& parent_state = nodes_.state(parent);
    Edge best{Control::Zero(), 0, 0, 0};
    double best_d2 = kInf;
    for (int b = 0; b < std::max(1, opt_.blossom); ++b) {
      const Control u = guide_.control(rng_, parent_layer, parent_state, time_of(parent));
      const int wanted = static_cast<int>(rng_.uniform_int(opt_.min_steps, opt_.max_steps));
      const auto prop = guide_.propagate(nodes_.state(parent), k0, u, wanted, candidate_);
      if (prop.rejected != Rejection::None) {
        count(prop.rejected);
        continue;
      }
      const State& end = candidate_[static_cast<std::size_t>(prop.steps - 1)];
      std::uint32_t progress = nodes_.progress(parent);
      for (int s = 0; s < prop.steps && progress != all_goals_; ++s) {
        const double t = static_cast<double>(k0 + s + 1) * opt_.step;
        progress |= goals_met(t, dyn_.position(candidate_[static_cast<std::size_t>(s)]), progress);
      }
      int layer = 0;
      if (guide_.lead() != nullptr && !child_layer(dyn_.position(end), parent_layer, progress, layer)) {
        ++stats_.rejected_layer;
        continue;
      }
      if (opt_.blossom > 1) {
        const SelectionPoint cq = selection_point(end, static_cast<double>(k0 + prop.steps) * opt_.step);
        double d2 = 0;
        for (int i = 0; i < kSelDim; ++i) d2 += (cq[i] - sq[i]) * (cq[i] - sq[i]);
        if (!(d2 < best_d2)) continue;
        best_d2 = d2;
      }
      best = {u, prop.steps, layer, progress};
      std::swap(candidate_, edge_);
      if (opt_.blossom <= 1) break;
    }
    return best;
  }

  /// Alg. 4 lines 10-11: the layer of a new node at `p` whose parent is in `parent_layer`; false when
  /// it may not join the tree. The paper takes the nearest layer (Alg. 6) and rejects it unless it is
  /// the parent's or adjacent. Where the lead path runs back over itself (goals on both sides of the
  /// start), two layers that are not adjacent lie on top of each other, Alg. 6 picks either, and a
  /// tree coming back from a goal is rejected wherever it picks the earlier one. So the choice is made
  /// among the layers the node may join: adjacent to the parent's and consistent with the goals met in
  /// the lead's order (after k of them, layers 2k-1 .. 2k+1: still in the last goal, on the way to
  /// the next, or in it). Where the nearest layer is one of those, the answer is the paper's; else the
  /// nearest allowed layer is taken if the point is within r_prop of it.
  bool child_layer(const Vec2& p, int parent_layer, std::uint32_t progress, int& layer) const noexcept {
    const geometric::LeadPath& lead = *guide_.lead();
    const int nearest = lead.assign_layer(p);
    layer = nearest;
    if (!opt_.layer_check) return true;
    int lo = parent_layer - 1, hi = parent_layer + 1;
    if (!order_bits_.empty()) {
      int k = 0;
      while (k < static_cast<int>(order_bits_.size()) &&
             (progress & order_bits_[static_cast<std::size_t>(k)]) != 0)
        ++k;
      // The last goal has no layer of its own: it lies in the last sub-path's layer L - 1.
      const int last = lead.num_layers() - 1;
      const int plo = std::min(k > 0 ? 2 * k - 1 : 0, last), phi = std::min(2 * k + 1, last);
      // An edge that meets two goals at once can leave the range empty: then adjacency alone decides.
      if (std::max(lo, plo) <= std::min(hi, phi)) {
        lo = std::max(lo, plo);
        hi = std::min(hi, phi);
      }
    }
    if (nearest >= lo && nearest <= hi) return true;
    const auto [l, d] = lead.nearest_layer_among(p, lo, hi);
    layer = l;
    return d <= opt_.propagation_radius;
  }

  void count(Rejection r) noexcept {
    if (r == Rejection::Horizon) ++stats_.rejected_horizon;
    if (r == Rejection::Collision) ++stats_.rejected_collision;
    if (r == Rejection::Propagation) ++stats_.rejected_propagation;
  }

  /// SST BestNear (Alg. 4 line 4): the lowest-cost active node within delta_BN of the sample, else
  /// the nearest one. Ties of cost (common: the paper's cost is flat between windows) go to the
  /// nearest node, then to the lower id, so the choice does not depend on the index's visiting order.
  /// Beyond the paper, nodes that can no longer satisfy (doomed, see locally_best) are indexed apart
  /// and come after every node that can, as in the witness test: within delta_BN a node that can
  /// satisfy is chosen whatever its cost. Where only doomed nodes lie within delta_BN, the sample is
  /// in a region that only branches which cannot satisfy have reached, and it goes to the nearest node
  /// that can, which grows the tree into that region from its viable side. A sample with no node
  /// within delta_BN goes to the nearest node of either kind, as in SST, so the tree's spread is
  /// SST's (docs/benchmarks.md, "Doomed nodes are not extended"). Without doomed nodes this is SST's
  /// choice, query for query; when no node can satisfy any more, doomed nodes are chosen as in SST.
  NodeId best_near(const SelectionPoint& sq) const {
    if (const auto hit = lowest_within(sq, kViable)) return *hit;
    const auto viable = selection_.nearest(sq, kViable);
    if (doomed_active_ == 0) return viable ? static_cast<NodeId>(viable->id) : kRoot;
    const auto doomed = selection_.nearest(sq, kDoomed);
    // Never both empty: a node is deactivated only when its replacement is inserted.
    if (!viable) return doomed ? static_cast<NodeId>(doomed->id) : kRoot;
    if (doomed && doomed->distance <= radii_.selection) return static_cast<NodeId>(viable->id);
    const bool nearer = doomed && (doomed->distance < viable->distance ||
                                   (doomed->distance == viable->distance && doomed->id < viable->id));
    return static_cast<NodeId>(nearer ? doomed->id : viable->id);
  }

  /// The selection index's tags: nodes that can still satisfy, and doomed ones.
  static constexpr std::uint64_t kViable = 0, kDoomed = 1;
  static constexpr std::uint64_t selection_tag(bool doomed) noexcept { return doomed ? kDoomed : kViable; }

  /// The lowest-cost active node with `tag` within delta_BN of `sq` (ties as in best_near), if any.
  /// A keyed index (the grid) holds each node's cost next to its point and answers the query itself.
  std::optional<NodeId> lowest_within(const SelectionPoint& sq, std::uint64_t tag) const {
    if constexpr (spatial::KeyedIndex<SelectionIndex>) {
      if (const auto hit = selection_.lowest_within(sq, radii_.selection, tag))
        return static_cast<NodeId>(hit->id);
    } else {
      int best = -1;
      double best_cost = kInf, best_d2 = kInf;
      selection_.visit_within(
          sq, radii_.selection,
          [&](std::size_t id, double d2) {
            const double c = nodes_.cost(static_cast<NodeId>(id));
            if (c < best_cost ||
                (c == best_cost && (d2 < best_d2 || (d2 == best_d2 && static_cast<int>(id) < best)))) {
              best = static_cast<int>(id);
              best_cost = c;
              best_d2 = d2;
            }
          },
          tag);
      if (best >= 0) return static_cast<NodeId>(best);
    }
    return std::nullopt;
  }

  /// SST*: the phase that has just ended shrinks both radii; the next one is longer.
  void next_sst_star_phase() {
    if (stats_.iterations > 0) {
      ++stats_.sst_star_phase;
      radii_.selection *= opt_.sst_star_factor;
      radii_.pruning *= opt_.sst_star_factor;
    }
    const double j = stats_.sst_star_phase;
    const double length = (1.0 + std::log(std::max(j, 1.0))) *
                          std::pow(opt_.sst_star_factor, -(D::kStateDim + D::kControlDim + 1) * j) *
                          static_cast<double>(opt_.sst_star_iterations);
    // Past 2^62 iterations the phase never ends (and the sum stays exact).
    radii_.phase_end = length >= 0x1p62
                           ? std::numeric_limits<std::uint64_t>::max()
                           : stats_.iterations + static_cast<std::uint64_t>(std::max(length, 1.0));
  }

  void add_root(const State& s) {
    const std::size_t n = guide_.goals().size();
    all_goals_ = n == 32 ? 0xFFFFFFFFu : ((1u << n) - 1u);
    last_goals_ = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (guide_.goals()[i].last) last_goals_ |= 1u << i;
    record_.assign(nodes_.record_size(), 0.0);
    mon_.reset(record_.data());
    mon_.step(record_.data(), 0.0, s.data());  // the start state is the sample at t = 0
    const std::uint32_t progress = goals_met(0.0, dyn_.position(s), 0);
    const stl::Verdict v = mon_.verdict(record_.data());
    const int layer = guide_.lead() != nullptr ? guide_.lead()->assign_layer(dyn_.position(s)) : 0;
    const double cost = node_cost(opt_.cost, 0.0, v.star);
    const NodeId id = add_node({s, 0, kNoNode, Control::Zero(), 0, cost, layer, progress, v.hopeless()});
    witnesses_.add(witness_point(s, 0.0), witness_tag(layer, progress), id);
    consider(id, v);
  }

  /// A new node with the monitor record in record_, active (in the selection index).
  NodeId add_node(const NodeData<D>& n) {
    const NodeId id = nodes_.add(n, record_.data());
    const SelectionPoint p = selection_point(n.state, static_cast<double>(n.step_index) * opt_.step);
    if constexpr (spatial::KeyedIndex<SelectionIndex>)
      selection_.insert(index(id), p, selection_tag(n.doomed), n.cost);  // the cost is fixed from now on
    else
      selection_.insert(index(id), p, selection_tag(n.doomed));
    if (n.doomed) ++doomed_active_;
    ++stats_.tree_states;
    return id;
  }

  /// `id` leaves the selection index; it and its inactive ancestors are deleted while they are leaves.
  void prune(NodeId id) {
    if (nodes_.deactivate(id)) {
      selection_.remove(index(id));
      if (nodes_.doomed(id)) --doomed_active_;
    }
    stats_.tree_states -= nodes_.delete_inactive_leaves(id);
  }

  std::uint32_t goals_met(double t, const Vec2& p, std::uint32_t have) const noexcept {
    const auto& goals = guide_.goals();
    std::uint32_t met = 0, last = 0;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const std::uint32_t bit = 1u << i;
      if ((have & bit) != 0) continue;
      const TimedGoal& g = goals[i];
      if (t >= g.a && t <= g.b && g.region.contains(p)) (g.last ? last : met) |= bit;
    }
    // A goal the trajectory ends in counts only once every other goal is met: a visit on the way
    // (passing R early) would leave its nodes' candidates, which end elsewhere, to the offline check.
    if (last != 0 && ((have | met) | last_goals_) == all_goals_) met |= last;
    return met;
  }

  SelectionPoint selection_point(const State& x, double t) const noexcept {
    SelectionPoint out;
    metric_.embed(x, out);
    out[kSelDim - 1] = guide_.schedule() != nullptr ? opt_.time_weight * t : 0.0;
    return out;
  }

  WitnessPoint witness_point(const State& x, double t) const noexcept {
    WitnessPoint out;
    metric_.embed(x, out);
    out[kWitDim - 1] = opt_.time_weight * t;
    return out;
  }

  /// The best satisfying node and the best partial one (Alg. 4 lines 17-18).
  struct Incumbents {
    NodeId solution = kNoNode;
    double solution_rho = -kInf;
    NodeId partial = kNoNode;
    int partial_met = -1;
    double partial_rho = -kInf;
    double partial_star = -kInf;
  };

  /// SST's IsNodeLocallyBest for a new node of cost `cost` and verdict `v` against its witness's
  /// representative `old`: the lower cost wins. Beyond the paper, a node that can no longer satisfy
  /// (doomed: the monitor's sound bound on every extension is below 0, stl::Verdict::hopeless) never
  /// displaces one that still can, and always yields to it. The paper's cost is blind there: rho-bar
  /// is the min over the conjuncts, so far from a goal its running robustness hides a keep-out already
  /// entered, and a branch that stays clear could lose to a cheaper one through the keep-out and be
  /// pruned (docs/benchmarks.md, "Doomed nodes"). In every contest that this rule decides otherwise
  /// than SST's, the node that loses is one that cannot satisfy. Each node's kind is stored when it is
  /// created.
  bool locally_best(double cost, const stl::Verdict& v, NodeId old) const {
    const bool doomed = v.hopeless();
    if (doomed != nodes_.doomed(old)) return !doomed;
    return cost < nodes_.cost(old);
  }

  /// Lines 17-18: record satisfying trajectories and the best partial one.
  void consider(NodeId id, const stl::Verdict& v) {
    // Satisfied when the exact value is >= 0, or soundly when the lower bound of the prefix is.
    const bool satisfied = v.exact ? v.value >= 0 : v.lo >= 0;
    const double rho = v.exact ? v.value : (satisfied ? v.lo : v.star);
    const double cost = nodes_.cost(id);
    if (satisfied) {
      const bool better =
          !stats_.solved ||
          (opt_.cost == CostMode::Paper
               ? (cost < stats_.best_cost || (cost == stats_.best_cost && rho > best_.solution_rho))
               : rho > best_.solution_rho);
      if (!better) return;
      if (!stats_.solved)
        stats_.first_solution_time = run_started_ == Clock::time_point{}
                                         ? 0.0
                                         : std::chrono::duration<double>(Clock::now() - run_started_).count();
      stats_.solved = true;
      best_.solution = id;
      best_.solution_rho = rho;
      stats_.best_cost = cost;
      stats_.best_robustness = rho;
      return;
    }
    // A formula the monitor cannot decide (nested temporal operators): nodes that have met every
    // goal of the task (or any node, without goals) are candidates for the offline check; the latest
    // one is checked at the next check point, see run(), and so is the latest that met the last goal
    // with its own edge (its parent had not). That one is in the last goal's region, which a goal the
    // trajectory must end in needs (`G F R`); the latest node is often a descendant that has left it.
    // Only candidates are added: the tree grows as before, and a solution is found no later.
    if (offline_ != nullptr && nodes_.progress(id) == all_goals_ &&
        (!stats_.solved || cost < stats_.best_cost)) {
      pending_ = id;
      const NodeId parent = nodes_.parent(id);
      if (parent != kNoNode && nodes_.progress(parent) != all_goals_) pending_fresh_ = id;
    }
    if (stats_.solved) return;
    // Partial: more goals met first, then higher robustness, then higher star robustness.
    const int met = std::popcount(nodes_.progress(id));
    const double star = std::isnan(v.star) ? -kInf : v.star;
    const bool better =
        best_.partial == kNoNode || met > best_.partial_met ||
        (met == best_.partial_met &&
         (rho > best_.partial_rho || (rho == best_.partial_rho && star > best_.partial_star)));
    if (!better) return;
    best_.partial = id;
    best_.partial_met = met;
    best_.partial_rho = rho;
    best_.partial_star = star;
    stats_.best_robustness = std::max(stats_.best_robustness, rho);
  }

  /// The offline goal test of a candidate node (formulas outside the monitor's exact fragment): the
  /// root-to-node trajectory re-integrated exactly as the tree integrated it and its robustness
  /// computed by stl::robustness, the ground truth of docs/formats.md section 2. Satisfying nodes
  /// become the solution as in consider(). This allocates (the evaluator's windows), which is why it
  /// runs once per kChecksPerCandidate * kCheck iterations at most, not per node.
  void check_candidate(NodeId id) {
    if (!nodes_.alive(id)) return;
    ++stats_.offline_checks;
    path(id, check_.controls, check_.durations);
    const double rho = resimulated_robustness(
        dyn_, opt_.integration, opt_.step, nodes_.state(NodeId{0}), std::span<const Control>(check_.controls),
        std::span<const int>(check_.durations), *offline_, check_.signal);
    if (!(rho >= 0)) return;
    const double cost = nodes_.cost(id);
    if (stats_.solved && !(cost < stats_.best_cost || (cost == stats_.best_cost && rho > best_.solution_rho)))
      return;
    if (!stats_.solved)
      stats_.first_solution_time = std::chrono::duration<double>(Clock::now() - run_started_).count();
    stats_.solved = true;
    best_.solution = id;
    best_.solution_rho = rho;
    stats_.best_cost = cost;
    stats_.best_robustness = rho;
  }

  ControlSequence<D> extract(NodeId id) const {
    ControlSequence<D> out;
    if (id == kNoNode) return out;
    out.node = to_int(id);
    out.cost = nodes_.cost(id);
    out.layer = nodes_.layer(id);
    out.goals_met = std::popcount(nodes_.progress(id));
    const stl::Verdict v = mon_.verdict(nodes_.record(id));
    out.robustness = v.exact ? v.value : v.lo;
    path(id, out.controls, out.durations);
    return out;
  }

  /// The controls and durations of the edges from the root to node `id`, in order.
  void path(NodeId id, std::vector<Control>& controls, std::vector<int>& durations) const {
    controls.clear();
    durations.clear();
    for (NodeId n = id; to_int(n) > 0; n = nodes_.parent(n)) {
      controls.push_back(nodes_.control(n));
      durations.push_back(nodes_.steps(n));
    }
    std::reverse(controls.begin(), controls.end());
    std::reverse(durations.begin(), durations.end());
  }

  /// End of a run(): its time joins the tree's own (SstStats::run_time), then the last progress report.
  void finish(const std::function<void(const SstStats&)>& progress, Clock::time_point started) {
    stats_.run_time += std::chrono::duration<double>(Clock::now() - started).count();
    if (progress) progress(stats());
  }

  /// SST's radii now (SST* shrinks them after each phase) and the end of the current phase.
  struct Radii {
    double selection;         // delta_BN
    double pruning;           // delta_s
    std::uint64_t phase_end;  // SST*: iteration at which the current phase ends
  };

  // The active nodes' cells are twice the selection radius: every ball meets 2 cells per gridded
  // coordinate (measured best, docs/benchmarks.md).
  static constexpr double kSelectionCellPerRadius = 2.0;
  // ... and down to one radius for the active nodes once they grow dense (GridIndex halves its cells
  // then): 1.29x on experiment 3's plain SST-STL (docs/benchmarks.md, "Cells that follow the density").
  static constexpr double kSelectionFinestCellPerRadius = 1.0;
  // The witnesses' cells are four pruning radii wide, not two: at 10^6 nodes the witness query (every
  // key 0: the nearest within delta_s) was 40% of an iteration, and its cost was the cells it looks up
  // (5.5 per query, each a table slot, a record and three arrays from memory), not the points it
  // reads (reading 50 of the 170 instead changed nothing). A ball meets 1.5 cells of 4 radii per
  // gridded coordinate on average, 2 of 2 radii; their 8x the points are searched outward along one
  // coordinate once a cell's run is long. 8 radii lost 20%-30%, 3 were level with 4 (docs/benchmarks.md,
  // "The witnesses' cells").
  static constexpr double kWitnessCellPerRadius = 4.0;
  // Offline candidate checks (check_candidate) at most once per this many clock checks (256
  // iterations): one check re-integrates and evaluates a whole trajectory, some hundred iterations' work.
  static constexpr std::uint64_t kChecksPerCandidate = 8;

  const D& dyn_;
  const stl::Monitor& mon_;
  const stl::Formula* offline_;  // null when the monitor is exact (it decides every node itself)
  SstOptions opt_;
  Guidance<D> guide_;
  Metric metric_;
  Rng rng_;
  std::uint32_t all_goals_ = 0;
  std::uint32_t last_goals_ = 0;           ///< bits of the goals the trajectory ends in (TimedGoal::last)
  std::vector<std::uint32_t> order_bits_;  ///< progress bit of the lead's i-th goal (empty: unknown)
  NodeStore<D> nodes_;
  SelectionIndex selection_;       // active nodes, tagged kViable or kDoomed
  std::size_t doomed_active_ = 0;  // active doomed nodes
  WitnessSet<WitnessIndex, kWitDim> witnesses_;
  // Buffers reused every iteration (no allocation once warm): the accepted edge and the one being
  // tried (swapped), and the monitor record of the node being built.
  std::vector<State> edge_, candidate_;
  std::vector<double> record_;
  SstStats stats_;
  Radii radii_;
  Clock::time_point run_started_{};
  Incumbents best_;
  NodeId pending_ = kNoNode;        // the latest candidate for check_candidate()
  NodeId pending_fresh_ = kNoNode;  // the latest candidate whose own edge met the last goal
  struct CandidateCheck {           // buffers of check_candidate(), reused
    std::vector<Control> controls;
    std::vector<int> durations;
    Resimulation<D> signal;
  } check_;
};

}  // namespace lgsst::kinodynamic
