#pragma once
/// \file Umbrella header: the whole lgsst core, layer by layer (docs/architecture.md), without io/.
/// JSON problem/result files, SVG and benchmark logs live in <lgsst/io/...> and need nlohmann_json.
/// Each folder with an umbrella of its own is included through it, so a new header there is picked up.

// Layer 0: errors, random numbers, small geometry.
#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>

// Layer 1: STL (AST, parser, robustness, monitor, fragment), robot models, workspace and collisions.
#include <lgsst/dynamics/dynamics.hpp>
#include <lgsst/stl/stl.hpp>
#include <lgsst/world/world.hpp>

// Layer 2: nearest neighbours (the only door to nanoflann) and the visiting orders (Alg. 2).
#include <lgsst/spatial/spatial.hpp>
#include <lgsst/task/candidate_plans.hpp>

// Layer 3: geometric lead path, layers and bias sampler (Alg. 3, 5, 6); SST with the STL cost (Alg. 4).
#include <lgsst/geometric/lead_path.hpp>
#include <lgsst/geometric/rrt_star.hpp>
#include <lgsst/geometric/timed_lead.hpp>
#include <lgsst/kinodynamic/guidance.hpp>
#include <lgsst/kinodynamic/layered_sst.hpp>
#include <lgsst/kinodynamic/node_store.hpp>
#include <lgsst/kinodynamic/simulate.hpp>
#include <lgsst/kinodynamic/sst_options.hpp>
#include <lgsst/kinodynamic/state_metric.hpp>
#include <lgsst/kinodynamic/stl_cost.hpp>
#include <lgsst/kinodynamic/witness_set.hpp>

// Layer 4: the high-level planner (Alg. 1) and its options.
#include <lgsst/planner.hpp>
#include <lgsst/planner/options.hpp>
#include <lgsst/planner/order_search.hpp>
#include <lgsst/planner/result.hpp>
#include <lgsst/planner/task_world.hpp>
