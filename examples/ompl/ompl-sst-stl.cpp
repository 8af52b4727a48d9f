// ompl-sst-stl: the paper's baseline "SST with STL cost" in OMPL itself, on lgsst problem files, writing
// the same benchmark log as lgsst-bench (planner name "ompl-sst-stl"), so that one plot compares
// lgsst's SST-STL, lgsst's LG-SST-STL and OMPL's SST-STL. Optional: built only when libompl-dev is found;
// the lgsst library never depends on OMPL.
//   ompl-sst-stl PROBLEM.json [--runs N] [--time-limit S] [--log FILE.log]
// Exit status: 0 ok, 2 bad input (or the log cannot be written).
//
// What OMPL 1.5.2's control::SST does (src/ompl/control/planners/sst/src/SST.cpp, read for this program),
// and what follows for an STL cost:
// - Edge cost: `incCost = opt_->motionCost(nmotion->state_, rstate)`, then
//   `cost = opt_->combineCosts(nmotion->accCost_, incCost)`. motionCost sees only the two END states of
//   the edge, never the integration steps in between (1.5.2 has no controlMotionCost). So the STL monitor
//   record lives IN the state (a RealVectorStateSpace subspace of weight 0): the StatePropagator steps
//   the monitor at every integration step, the end state's record then holds the whole root-to-node
//   prefix, and motionCost(s1, s2) = J(s2) with additive combineCosts is the paper's
//   cost(child) = cost(parent) + J(child), J = -min(rho_bar, 0).
// - The root gets accCost_ = identityCost() = 0, where lgsst gives it J(root); every path contains the
//   root, so planning is unchanged, and the costs this program reports add J(root) to compare equal.
// - Selection (selectNode): lowest accCost_ among the non-inactive nodes within selectionRadius of the
//   sample (nn_->nearestR), else the nearest non-inactive node (nearestK with growing k).
// - Witnesses (findClosestWitness): the nearest witness, or a new one when it is farther than
//   pruningRadius; the new node is kept if its witness is new or its cost is strictly better than the
//   representative's (isCostBetterThan).
// - It never prunes: after linking a new representative it runs
//   `while (oldRep->inactive_ && oldRep->numChildren_ == 0) { ... delete ... }`, but nothing ever sets
//   inactive_ = true, so dominated representatives stay selectable and no node is deleted: the tree only
//   grows (lgsst's `prune: false` imitates this). "graph states" below is therefore every node added.
// - 1.5.2's SST does not call ProblemDefinition's intermediate-solution callback; its progress property
//   "best cost REAL" prints prevSolutionCost_ with std::to_string (6 decimals) from another thread. This
//   program tracks the best solution itself, exactly (see StlObjective::motionCost and StlGoal).
// - Goal: isSatisfied(motion->state_, &dist) on every new node; an exact solution replaces the previous
//   one only when its cost is better (prevSolutionCost_), the approximate one is the smallest dist while
//   there is none; the search goes on until the termination condition (anytime) unless
//   opt_->isSatisfied(cost), which the cost threshold -inf disables. Goal bias samples the goal when it is
//   a GoalSampleableRegion (here: a point of a random goal region of the fragment, like lgsst's goal_bias).
// - Extension: a uniform control (controlSampler_->sample) for uniformInt(min, max) steps through
//   propagateWhileValid; an invalid step anywhere discards the whole edge (lgsst does the same; lgsst cuts
//   edges at its horizon, here the horizon is a validity bound, so such edges are discarded).
// - One metric (si->distance) serves both nn_ and the witnesses; this program's SST subclass gives nn_
//   the (x, y, theta) distance and leaves the time in the witness distance only, like lgsst's metrics:
//   selection |dp| + angle_weight |dtheta| (OMPL's SE2 sum, where lgsst uses the Euclidean norm of
//   (p, angle_weight cos theta, angle_weight sin theta)), witnesses the same plus time_weight |dt|.
//   lgsst's witnesses also separate nodes by the goals already met; OMPL's SST has no such key.
// Same as lgsst: dynamics (lgsst's Ackermann/unicycle with lgsst::integrate_step, RK4 or Euler), step,
// min/max steps, selection/pruning radius, goal bias, horizon, validity (lgsst::world::Workspace::valid),
// the monitor, seeds 1..N (each run seeds its own RNGs), one thread, time limit per run, log format.
//
// Build notes: `pkg-config --cflags ompl` adds -std=c++14, and its --libs (like OMPL_LIBRARIES) name
// boost .so files Debian does not install; CMakeLists.txt therefore takes only the include directories
// from pkg-config and links libompl.so itself.

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <climits>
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
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/config.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace oc = ompl::control;

#include "../bench_support.hpp"
#include "../cli.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ompl-sst-stl PROBLEM.json [--runs N] [--time-limit S] [--log FILE.log]\n"
    "  OMPL's control::SST with the paper's STL cost on an lgsst problem file (seeds 1..N, one thread).\n"
    "  --runs N        runs, seeds 1..N (default 10)\n"
    "  --time-limit S  seconds per run (default: the problem's planner.time_limit)\n"
    "  --log FILE.log  OMPL benchmark log to write (default: <problem name>-ompl.log)\n";

constexpr double kProgressPeriod = 0.05;  // the log's progress grid (s)
constexpr double kSamplePeriod = 0.005;   // how often the progress thread samples (s)
constexpr const char* kPlannerName = "ompl-sst-stl";

struct Args {
  std::string problem;
  int runs = 10;
  std::optional<double> time_limit;
  std::optional<std::string> log;
};

using lgsst::cli::UsageError;

Args parse_args(int argc, char** argv) {
  return lgsst::cli::parse_bench_args<Args>(argc, argv, kUsage,
                                            [](Args&, const std::string&, auto&&) { return false; });
}

using namespace lgsst::bench;  // NOLINT(google-build-using-namespace): this program's own helpers
using lgsst::cli::fmt;

/// A 32-bit seed for each RNG of run `seed` (splitmix64 finalizer; OMPL's RNG takes 32-bit seeds).
std::uint_fast32_t seed32(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return static_cast<std::uint_fast32_t>((z ^ (z >> 31)) & 0xFFFFFFFFu);
}

// ---- the state: compound (SE2, time, monitor record)
// -------------------------------------------------------

struct Layout {
  static const ob::SE2StateSpace::StateType* se2(const ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
  }
  static ob::SE2StateSpace::StateType* se2(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(0);
  }
  static double time(const ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1)->values[0];
  }
  static double& time(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1)->values[0];
  }
  static const double* record(const ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(2)->values;
  }
  static double* record(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(2)->values;
  }
  /// Index (in the record subspace) of the node's accumulated OMPL cost, after the monitor record.
  static inline std::size_t acc_slot = 0;
};

/// The monitor record as a subspace: not a coordinate, so no bounds (it holds +-inf, e.g. the running max
/// of a window not yet reached) and no distance (weight 0 alone would give 0 * inf = NaN).
class RecordSpace : public ob::RealVectorStateSpace {
 public:
  explicit RecordSpace(unsigned int dim) : ob::RealVectorStateSpace(dim) { setBounds(-1.0, 1.0); }
  bool satisfiesBounds(const ob::State*) const override { return true; }
  void enforceBounds(ob::State*) const override {}
  double distance(const ob::State*, const ob::State*) const override { return 0.0; }
  double getMaximumExtent() const override { return 1.0; }  // > 0 for OMPL's setup; weight 0 anyway
  double getMeasure() const override { return 1.0; }
};

/// Everything one run shares with its OMPL callbacks (read by the progress thread: atomics only).
struct Shared {
  const lgsst::stl::Monitor* monitor = nullptr;
  std::atomic<std::uint64_t> iterations{0};
  std::atomic<std::uint64_t> nodes{1};  // the root
  std::atomic<double> best_cost{lgsst::kInf};
  std::atomic<double> best_robustness{-lgsst::kInf};
  std::atomic<double> first_solution{-1.0};
  std::atomic<bool> solved{false};
  double root_cost = 0;  // J(root): lgsst's root cost, 0 in OMPL
  std::chrono::steady_clock::time_point started;
};

/// The paper's J of a state from its monitor record: J = -min(rho_bar, 0), star = 0.
double node_j(const lgsst::stl::Monitor& m, const ob::State* s) {
  return lgsst::kinodynamic::paper_node_cost(m.verdict(Layout::record(s)).star);
}

/// Satisfaction as lgsst's planner decides it (LayeredSst::consider): exact value >= 0, else lo >= 0.
bool satisfied(const lgsst::stl::Verdict& v, double& rho) {
  const bool sat = v.exact ? v.value >= 0 : v.lo >= 0;
  rho = v.exact ? v.value : (sat ? v.lo : v.star);
  return sat;
}

template <lgsst::Dynamics D>
class Propagator : public oc::StatePropagator {
 public:
  Propagator(const oc::SpaceInformationPtr& si, const D& d, const lgsst::stl::Monitor& m,
             lgsst::IntegrationMethod method, double step)
      : oc::StatePropagator(si), d_(d), mon_(m), method_(method), step_(step) {}

  // propagateWhileValid calls this once per integration step (duration = the propagation step size).
  void propagate(const ob::State* from, const oc::Control* control, double duration,
                 ob::State* result) const override {
    if (result != from) si_->copyState(result, from);  // the record goes along, then is stepped in place
    const double* uv = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    typename D::Control u;
    for (int i = 0; i < D::kControlDim; ++i) u[i] = uv[i];
    auto* se2 = Layout::se2(result);
    typename D::State x;
    x[0] = se2->getX();
    x[1] = se2->getY();
    x[2] = se2->getYaw();
    const long long steps = std::max(1LL, std::llround(duration / step_));
    double& t = Layout::time(result);
    double* rec = Layout::record(result);
    for (long long s = 0; s < steps; ++s) {
      x = lgsst::integrate_step(d_, method_, x, u, step_);
      // t_k = k step exactly, as in lgsst's tree (no drift from adding steps).
      t = static_cast<double>(std::llround(t / step_) + 1) * step_;
      mon_.step(rec, t, x.data());
    }
    se2->setXY(x[0], x[1]);
    se2->setYaw(x[2]);
  }
  bool canPropagateBackward() const override { return false; }

 private:
  const D& d_;
  const lgsst::stl::Monitor& mon_;
  lgsst::IntegrationMethod method_;
  double step_;
};

/// Uniform (x, y) in the workspace, theta in [-pi, pi), time in [0, horizon] (used by no metric but the
/// witnesses'), record untouched; seeded per run.
class UniformSampler : public ob::StateSampler {
 public:
  UniformSampler(const ob::StateSpace* space, lgsst::Vec2 lo, lgsst::Vec2 hi, double horizon,
                 std::uint_fast32_t seed)
      : ob::StateSampler(space), lo_(lo), hi_(hi), horizon_(horizon) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    auto* se2 = Layout::se2(s);
    se2->setXY(rng_.uniformReal(lo_.x(), hi_.x()), rng_.uniformReal(lo_.y(), hi_.y()));
    se2->setYaw(rng_.uniformReal(-std::numbers::pi, std::numbers::pi));
    Layout::time(s) = rng_.uniformReal(0.0, horizon_);
  }
  void sampleUniformNear(ob::State* s, const ob::State*, double) override { sampleUniform(s); }
  void sampleGaussian(ob::State* s, const ob::State*, double) override { sampleUniform(s); }

 private:
  lgsst::Vec2 lo_, hi_;
  double horizon_;
};

/// Uniform controls in the control bounds; counts SST iterations (one control per iteration).
class CountingControlSampler : public oc::ControlSampler {
 public:
  CountingControlSampler(const oc::ControlSpace* space, std::uint_fast32_t seed,
                         std::atomic<std::uint64_t>& count)
      : oc::ControlSampler(space), count_(count) {
    rng_.setLocalSeed(seed);
  }
  void sample(oc::Control* control) override {
    count_.fetch_add(1, std::memory_order_relaxed);
    const auto& b = space_->as<oc::RealVectorControlSpace>()->getBounds();
    double* v = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    for (std::size_t i = 0; i < b.low.size(); ++i) v[i] = rng_.uniformReal(b.low[i], b.high[i]);
  }

 private:
  std::atomic<std::uint64_t>& count_;
};

/// The paper's cost: motionCost(s1, s2) = J(s2) (s2's record holds the whole prefix), added up.
class StlObjective : public ob::OptimizationObjective {
 public:
  StlObjective(const ob::SpaceInformationPtr& si, const lgsst::stl::Monitor& m)
      : ob::OptimizationObjective(si), mon_(m) {
    description_ = "paper STL cost: sum of J = -min(rho_bar, 0) over the nodes";
    setCostThreshold(ob::Cost(-std::numeric_limits<double>::infinity()));  // anytime: never "good enough"
  }
  ob::Cost stateCost(const ob::State* s) const override { return ob::Cost(node_j(mon_, s)); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const double j = node_j(mon_, s2);
    // SST calls motionCost(parent, new state) just before it copies the new state into its tree node.
    // Keeping the node's accumulated cost in the state (the slot after the record; the same additions as
    // SST's combineCosts, so bit-identical to its accCost_) lets the goal test below track the best
    // solution as SST does: OMPL 1.5.2's SST never calls the intermediate-solution callback. The state
    // is SST's own non-const buffer (rmotion->state_), so the const_cast write is well-defined.
    Layout::record(const_cast<ob::State*>(s2))[Layout::acc_slot] = Layout::record(s1)[Layout::acc_slot] + j;
    return ob::Cost(j);
  }

 private:
  const lgsst::stl::Monitor& mon_;
};

/// Goal: the monitor says the prefix satisfies the specification; samples a point of a goal region of the
/// fragment (goal bias); records progress counters (isSatisfied is called once per new SST node).
class StlGoal : public ob::GoalSampleableRegion {
 public:
  StlGoal(const ob::SpaceInformationPtr& si, Shared& shared, std::vector<lgsst::TimedGoal> goals,
          double horizon, std::uint_fast32_t seed)
      : ob::GoalSampleableRegion(si),
        shared_(shared),
        goals_(std::move(goals)),
        horizon_(horizon),
        rng_(seed) {
    setThreshold(0.0);
  }
  bool isSatisfied(const ob::State* st, double* distance) const override {
    double rho;
    const bool sat = satisfied(shared_.monitor->verdict(Layout::record(st)), rho);
    shared_.nodes.fetch_add(1, std::memory_order_relaxed);
    // SST's own rule (called once per new node): an exact solution replaces the previous one when its
    // accumulated cost is strictly better.
    const double acc = Layout::record(st)[Layout::acc_slot];
    if (sat && acc < best_acc_) {
      best_acc_ = acc;
      if (shared_.first_solution.load() < 0)
        shared_.first_solution.store(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - shared_.started).count());
      shared_.best_cost.store(acc + shared_.root_cost);
      shared_.best_robustness.store(rho);
      shared_.solved.store(true);
    } else if (!shared_.solved.load(std::memory_order_relaxed) &&
               rho > shared_.best_robustness.load(std::memory_order_relaxed)) {
      shared_.best_robustness.store(rho, std::memory_order_relaxed);
    }
    if (distance != nullptr) *distance = sat ? 0.0 : (std::isfinite(rho) ? std::max(0.0, -rho) : 1e300);
    return sat;
  }
  bool isSatisfied(const ob::State* st) const override { return isSatisfied(st, nullptr); }
  double distanceGoal(const ob::State* st) const override {
    double rho;
    if (satisfied(shared_.monitor->verdict(Layout::record(st)), rho)) return 0.0;
    return std::isfinite(rho) ? std::max(0.0, -rho) : 1e300;
  }
  void sampleGoal(ob::State* s) const override {
    const auto& g = goals_[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(goals_.size()) - 1))];
    lgsst::Vec2 p;
    if (g.region.kind == lgsst::Region::Kind::Box) {
      p = lgsst::Vec2(rng_.uniformReal(g.region.min.x(), g.region.max.x()),
                      rng_.uniformReal(g.region.min.y(), g.region.max.y()));
    } else {
      const double r = g.region.radius * std::sqrt(rng_.uniform01());
      const double a = rng_.uniformReal(-std::numbers::pi, std::numbers::pi);
      p = g.region.center + r * lgsst::Vec2(std::cos(a), std::sin(a));
    }
    auto* se2 = Layout::se2(s);
    se2->setXY(p.x(), p.y());
    se2->setYaw(rng_.uniformReal(-std::numbers::pi, std::numbers::pi));
    Layout::time(s) = rng_.uniformReal(0.0, horizon_);
  }
  unsigned int maxSampleCount() const override { return goals_.empty() ? 0u : UINT_MAX; }

 private:
  Shared& shared_;
  std::vector<lgsst::TimedGoal> goals_;
  double horizon_;
  mutable ompl::RNG rng_;
  mutable double best_acc_ = std::numeric_limits<double>::infinity();  // planner thread only
};

/// OMPL's SST, unchanged, with its own seed and lgsst's two metrics (see the top of this file).
class SeededSst : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, ob::StateSpacePtr se2, std::uint_fast32_t seed)
      : oc::SST(si), se2_(std::move(se2)) {
    rng_.setLocalSeed(seed);
  }
  void setup() override {
    oc::SST::setup();
    // Selection without the time (the SE2 part of the compound); the witnesses keep si_->distance, which
    // findClosestWitness also uses for its radius test.
    const ob::StateSpace* se2 = se2_.get();
    nn_->setDistanceFunction([se2](const Motion* a, const Motion* b) {
      return se2->distance(Layout::se2(a->state_), Layout::se2(b->state_));
    });
  }
  /// Nodes in the tree (OMPL's SST never removes one).
  std::size_t tree_size() const { return nn_ ? nn_->size() : 0; }

 private:
  ob::StateSpacePtr se2_;
};

/// lgsst's horizon rule (lgsst::plan, planner/high_level.hpp): options.horizon, else the latest window
/// end or 3 x the straight-line length of the best order at top speed + 10 s, whichever is larger.
template <lgsst::Dynamics D>
double planning_horizon(const D& d, const lgsst::PlannerOptions& o,
                        const std::vector<lgsst::TimedGoal>& goals, const lgsst::Vec2& p0) {
  if (o.horizon > 0) return o.horizon;
  auto orders = lgsst::task::candidate_plans(goals, p0, d.max_speed()).orders;
  if (orders.empty()) {
    lgsst::task::CandidateOptions relaxed;
    relaxed.prune_deadlines = false;
    orders = lgsst::task::candidate_plans(goals, p0, d.max_speed(), relaxed).orders;
  }
  return lgsst::planning_horizon(goals, orders, d.max_speed());
}

struct RunOutput {
  std::vector<double> row;
  std::vector<std::vector<double>> progress;
  bool satisfied = false;
  double robustness = -lgsst::kInf, first = -1, time = 0, rate = 0;
  std::size_t states = 0;
};

template <lgsst::Dynamics D>
RunOutput run_once(const D& d, const lgsst::io::Problem& problem, const lgsst::PlannerOptions& o,
                   const lgsst::stl::Formula& f, const lgsst::stl::Monitor& mon,
                   const std::vector<lgsst::TimedGoal>& goals, double horizon, const typename D::State& x0,
                   std::uint64_t seed, std::size_t grid) {
  using Clock = std::chrono::steady_clock;
  const lgsst::world::Workspace& ws = problem.workspace;
  const std::size_t rec_size = mon.record_size();

  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, ws.lo().x());
  bounds.setHigh(0, ws.hi().x());
  bounds.setLow(1, ws.lo().y());
  bounds.setHigh(1, ws.hi().y());
  se2->setBounds(bounds);
  se2->setSubspaceWeight(1, o.angle_weight);  // SO2 part
  auto time_space = std::make_shared<ob::RealVectorStateSpace>(1);
  time_space->setBounds(0.0, horizon);
  auto rec_space =
      std::make_shared<RecordSpace>(static_cast<unsigned int>(rec_size + 1));  // + accumulated cost
  Layout::acc_slot = rec_size;
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(time_space, o.time_weight);
  space->addSubspace(rec_space, 0.0);
  space->setStateSamplerAllocator(
      [lo = ws.lo(), hi = ws.hi(), horizon, s = seed32(seed, 2)](const ob::StateSpace* sp) {
        return std::make_shared<UniformSampler>(sp, lo, hi, horizon, s);
      });

  Shared shared;
  shared.monitor = &mon;
  auto cspace =
      std::make_shared<oc::RealVectorControlSpace>(space, static_cast<unsigned int>(D::kControlDim));
  ob::RealVectorBounds cb(static_cast<unsigned int>(D::kControlDim));
  for (int i = 0; i < D::kControlDim; ++i) {
    cb.setLow(static_cast<unsigned int>(i), d.control_lower()[i]);
    cb.setHigh(static_cast<unsigned int>(i), d.control_upper()[i]);
  }
  cspace->setBounds(cb);
  cspace->setControlSamplerAllocator([&shared, s = seed32(seed, 3)](const oc::ControlSpace* cs) {
    return std::make_shared<CountingControlSampler>(cs, s, shared.iterations);
  });

  auto si = std::make_shared<oc::SpaceInformation>(space, cspace);
  si->setStateValidityChecker([&ws, horizon](const ob::State* s) {
    const auto* p = Layout::se2(s);
    return Layout::time(s) <= horizon + 1e-9 && ws.valid(lgsst::Vec2(p->getX(), p->getY()));
  });
  si->setStatePropagator(std::make_shared<Propagator<D>>(si, d, mon, o.integration, o.step));
  si->setPropagationStepSize(o.step);
  si->setMinMaxControlDuration(static_cast<unsigned int>(o.min_steps),
                               static_cast<unsigned int>(o.max_steps));
  si->setup();

  ob::ScopedState<> start(space);
  Layout::se2(start.get())->setXY(x0[0], x0[1]);
  Layout::se2(start.get())->setYaw(x0[2]);
  Layout::time(start.get()) = 0.0;
  mon.reset(Layout::record(start.get()));
  mon.step(Layout::record(start.get()), 0.0, x0.data());  // the start state is the sample at t = 0
  Layout::record(start.get())[Layout::acc_slot] = 0.0;    // SST's identityCost() of the root
  shared.root_cost = node_j(mon, start.get());

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<StlGoal>(si, shared, goals, horizon, seed32(seed, 4)));
  pdef->setOptimizationObjective(std::make_shared<StlObjective>(si, mon));
  auto planner = std::make_shared<SeededSst>(si, se2, seed32(seed, 1));
  planner->setSelectionRadius(o.selection_radius);
  planner->setPruningRadius(o.pruning_radius);
  planner->setGoalBias(goals.empty() ? 0.0 : o.goal_bias);
  planner->setProblemDefinition(pdef);
  planner->setup();

  // Progress: a sampler thread, as OMPL's Benchmark does (it reads only atomics).
  HeapPeak heap(kProgressPeriod);  // the sampler thread's alone until it is joined
  std::vector<std::vector<double>> samples;
  std::atomic<bool> done{false};
  shared.started = Clock::now();
  std::thread sampler([&] {
    // 10x finer than the log's grid (resample_progress then takes the last sample before each grid time);
    // the heap about every kProgressPeriod, less often when a sample costs more than 0.5% of that
    // (HeapPeak: mallinfo2 walks the allocator's bins, and this thread shares the planner's core when
    // the run is pinned to one).
    for (std::size_t k = 1; !done.load(); ++k) {
      std::this_thread::sleep_until(
          shared.started + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(static_cast<double>(k) * kSamplePeriod)));
      if (done.load()) break;
      heap.maybe_sample(std::chrono::duration<double>(Clock::now() - shared.started).count());
      samples.push_back({std::chrono::duration<double>(Clock::now() - shared.started).count(),
                         shared.best_cost.load(), shared.best_robustness.load(),
                         static_cast<double>(shared.nodes.load()),
                         static_cast<double>(shared.iterations.load())});
    }
  });
  const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(o.time_limit));
  const double planning_time = std::chrono::duration<double>(Clock::now() - shared.started).count();
  done.store(true);
  sampler.join();
  heap.sample();
  const std::size_t tree = planner->tree_size();
  samples.push_back({planning_time, shared.best_cost.load(), shared.best_robustness.load(),
                     static_cast<double>(tree), static_cast<double>(shared.iterations.load())});

  // The returned path, re-integrated from its controls with lgsst's integrator and evaluated offline.
  std::vector<typename D::Control> controls;
  std::vector<int> durations;
  double path_cost = shared.root_cost;
  bool end_mismatch = false;
  if (pdef->hasSolution()) {
    auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
    for (std::size_t i = 0; i < path->getControlCount(); ++i) {
      const double* uv = path->getControls()[i]->as<oc::RealVectorControlSpace::ControlType>()->values;
      typename D::Control u;
      for (int k = 0; k < D::kControlDim; ++k) u[k] = uv[k];
      controls.push_back(u);
      durations.push_back(static_cast<int>(std::llround(path->getControlDurations()[i] / o.step)));
    }
    for (std::size_t i = 1; i < path->getStateCount(); ++i) path_cost += node_j(mon, path->getStates()[i]);
    std::vector<double> times;
    std::vector<typename D::State> states;
    lgsst::kinodynamic::simulate(d, o.integration, o.step, x0, std::span<const typename D::Control>(controls),
                                 std::span<const int>(durations), times, states);
    const auto* last = Layout::se2(path->getStates().back());
    end_mismatch =
        std::abs(states.back()[0] - last->getX()) > 1e-9 || std::abs(states.back()[1] - last->getY()) > 1e-9;
  }
  std::vector<double> times;
  std::vector<typename D::State> states;
  lgsst::kinodynamic::simulate(d, o.integration, o.step, x0, std::span<const typename D::Control>(controls),
                               std::span<const int>(durations), times, states);
  std::vector<double> flat;
  for (const auto& s : states) flat.insert(flat.end(), s.data(), s.data() + D::kStateDim);
  const double rho = lgsst::stl::robustness(f, lgsst::stl::SignalView{times, flat, D::kStateDim});
  const bool sat = rho >= 0;
  double length = 0;
  for (std::size_t k = 1; k < states.size(); ++k)
    length += (d.position(states[k]) - d.position(states[k - 1])).norm();
  if (end_mismatch)
    std::fprintf(stderr, "  warning: re-integrated path does not end where OMPL's path ends\n");
  if (sat != pdef->hasExactSolution())
    std::fprintf(stderr, "  warning: OMPL %s an exact solution, the re-integrated path has robustness %s\n",
                 pdef->hasExactSolution() ? "reports" : "does not report", lgsst::format_number(rho).c_str());

  RunOutput out;
  using C = lgsst::io::BenchColumn;
  using lgsst::io::at;
  out.row = lgsst::io::bench_run_row();
  const lgsst::io::LogStatus st =
      sat                   ? lgsst::io::LogStatus::ExactSolution
      : pdef->hasSolution() ? lgsst::io::LogStatus::ApproximateSolution
      : status == ob::PlannerStatus::TIMEOUT
          ? lgsst::io::LogStatus::Timeout
          : static_cast<lgsst::io::LogStatus>(static_cast<int>(ob::PlannerStatus::StatusType(status)));
  const double first = shared.first_solution.load();
  out.rate = planning_time > 0 ? static_cast<double>(shared.iterations.load()) / planning_time : std::nan("");
  at(out.row, C::Time) = planning_time;
  at(out.row, C::Solved) = sat ? 1 : 0;
  at(out.row, C::Status) = static_cast<double>(static_cast<int>(st));
  at(out.row, C::GraphStates) = static_cast<double>(tree);
  at(out.row, C::Iterations) = static_cast<double>(shared.iterations.load());
  at(out.row, C::BestCost) = sat ? path_cost : lgsst::kInf;
  at(out.row, C::Robustness) = rho;
  at(out.row, C::FirstSolution) = first >= 0 ? first : std::nan("");
  at(out.row, C::Length) = length;
  at(out.row, C::Memory) = heap.growth_mib();
  at(out.row, C::Seed) = static_cast<double>(seed);
  at(out.row, C::Rate) = out.rate;
  at(out.row, C::TrajectoryCost) = pdef->hasSolution() ? path_cost : std::nan("");
  at(out.row, C::Duration) = times.back();
  at(out.row, C::Segments) = static_cast<double>(controls.size());
  at(out.row, C::Candidates) = 0;
  at(out.row, C::Tried) = 0;
  out.progress =
      lgsst::io::resample_progress(samples, {lgsst::kInf, -lgsst::kInf, 1.0, 0.0}, kProgressPeriod, grid);
  out.satisfied = sat;
  out.robustness = rho;
  out.first = first;
  out.time = planning_time;
  out.states = tree;
  return out;
}

template <lgsst::Dynamics D>
int run(const D& d, const lgsst::io::Problem& problem, const Args& args) {
  if constexpr (D::kStateDim != 3) {
    throw lgsst::ProblemError("/robot/model",
                              "ompl-sst-stl supports the models with state (x, y, theta) only, got \"" +
                                  problem.robot.model + "\"");
  } else {
    using Clock = std::chrono::steady_clock;
    if (!d.is_angle(2))
      throw lgsst::ProblemError("/robot/model", "ompl-sst-stl needs theta as the third state");
    const auto x0 = lgsst::io::start_state(d, problem);
    const auto formula = lgsst::io::parse_spec(d, problem);
    lgsst::PlannerOptions o = problem.planner;
    if (args.time_limit) o.time_limit = *args.time_limit;
    o.threads = 1;
    o.algorithm = lgsst::Algorithm::SstStl;
    if (o.cost != lgsst::CostMode::Paper)
      throw lgsst::ProblemError("/planner/cost", "ompl-sst-stl implements the paper's cost only, got \"" +
                                                     std::string(lgsst::to_string(o.cost)) + "\"");
    if (!problem.workspace.valid(d.position(x0)))
      throw lgsst::ProblemError("/start", "the start is not valid");
    const lgsst::stl::Monitor monitor(formula);
    const auto goals = lgsst::stl::extract_fragment(formula, 0, 1).goals;
    const double horizon = planning_horizon(d, o, goals, d.position(x0));
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // Before any OMPL RNG exists: the RNGs this program does not seed itself (the nearest-neighbour
    // structures' pivot choice) then draw from a fixed sequence, so that a run of N seeds repeats.
    ompl::RNG::setSeed(1);

    lgsst::io::BenchmarkLog log;
    log.library = "OMPL";
    log.version = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                  std::to_string(OMPL_PATCH_VERSION);
    log.experiment = one_word(problem.name, std::filesystem::path(args.problem).stem().string());
    log.hostname = host_name();
    log.date = now_text();
    log.seed = 1;
    log.time_limit = o.time_limit;
    log.run_count = args.runs;
    // The same status enum as lgsst-bench: OMPL's own Benchmark writes PlannerStatus::asString(), which in
    // 1.5.2 returns "Unknown status" for ABORT (a missing case); the reader keeps the first enum it reads,
    // so both programs write the correct one.
    log.enums.push_back(lgsst::io::ompl_status_enum());
    {
      std::ostringstream setup;
      setup << "problem file: " << args.problem << "\nname: " << problem.name << "\nspec: " << problem.spec
            << "\nOMPL control::SST with the paper's STL cost (examples/ompl/ompl-sst-stl.cpp)\n"
            << "state space: SE2 (weight 1, SO2 weight " << o.angle_weight << ") + time (weight "
            << o.time_weight << ", [0, " << horizon << "]) + monitor record (" << monitor.record_size()
            << " doubles, weight 0)\n"
            << "seeds 1.." << args.runs << ", one thread per run, progress every " << kProgressPeriod
            << " s\n";
      log.setup = setup.str();
    }
    log.properties.push_back({"problem_file", "TEXT", args.problem});
    log.properties.push_back({"robot_model", "TEXT", problem.robot.model});
    log.properties.push_back({"obstacles", "INTEGER", std::to_string(problem.workspace.obstacles().size())});
    if (problem.spec.find(" = ") == std::string::npos &&
        problem.spec.find_first_of("\r\n") == std::string::npos)
      log.properties.push_back({"spec", "TEXT", problem.spec});

    lgsst::io::LogPlanner planner;
    planner.name = kPlannerName;
    auto num = [](double v) { return lgsst::format_number(v); };
    planner.common = {{"algorithm", "ompl-sst-stl (OMPL control::SST, paper STL cost)"},
                      {"time_limit", num(o.time_limit)},
                      {"seeds", "1.." + std::to_string(args.runs)},
                      {"threads", "1"},
                      {"step", num(o.step)},
                      {"min_steps", std::to_string(o.min_steps)},
                      {"max_steps", std::to_string(o.max_steps)},
                      {"selection_radius", num(o.selection_radius)},
                      {"pruning_radius", num(o.pruning_radius)},
                      {"goal_bias", num(goals.empty() ? 0.0 : o.goal_bias)},
                      {"cost", "paper"},
                      {"prune", "false (OMPL 1.5.2's SST never prunes)"},
                      {"time_weight", num(o.time_weight)},
                      {"angle_weight", num(o.angle_weight)},
                      {"integration", lgsst::to_string(o.integration)},
                      {"horizon", num(horizon)},
                      {"nearest_neighbors", "OMPL default (GNAT)"},
                      {"progress_period", num(kProgressPeriod)}};
    planner.run_properties = lgsst::io::bench_run_properties();
    planner.progress_properties = lgsst::io::bench_progress_properties();
    const auto grid = static_cast<std::size_t>(std::max(1.0, std::round(o.time_limit / kProgressPeriod)));
    Summary summary;
    summary.name = kPlannerName;
    const auto t_all = Clock::now();
    for (int i = 1; i <= args.runs; ++i) {
      RunOutput r =
          run_once(d, problem, o, formula, monitor, goals, horizon, x0, static_cast<std::uint64_t>(i), grid);
      std::fprintf(
          stderr, "[%s %d/%d] seed %d: %s, robustness %s, first solution %s s, %zu states, %s it/s, %.2f s\n",
          kPlannerName, i, args.runs, i, r.satisfied ? "satisfied" : "NOT satisfied",
          fmt(r.robustness).c_str(), r.first >= 0 ? fmt(r.first, 3).c_str() : "-", r.states,
          fmt(r.rate, 3).c_str(), r.time);
      ++summary.runs;
      if (r.satisfied) ++summary.solved;
      summary.first.push_back(r.first >= 0 ? r.first : std::nan(""));
      summary.rho.push_back(r.robustness);
      summary.states.push_back(static_cast<double>(r.states));
      summary.rate.push_back(r.rate);
      planner.runs.push_back(std::move(r.row));
      planner.progress.push_back(std::move(r.progress));
    }
    log.total_time = std::chrono::duration<double>(Clock::now() - t_all).count();
    log.planners.push_back(std::move(planner));
    const std::string log_path = args.log ? *args.log : log.experiment + "-ompl.log";
    lgsst::io::write_file_atomic(log_path, lgsst::io::benchmark_log_text(log));

    std::printf("%s: %d runs, %.3g s each, log %s\n", log.experiment.c_str(), args.runs, o.time_limit,
                log_path.c_str());
    print_summary({summary});
    return 0;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return lgsst::cli::problem_main("ompl-sst-stl", kUsage, argc, argv, parse_args,
                                  [](const auto&... a) { return run(a...); });
}
