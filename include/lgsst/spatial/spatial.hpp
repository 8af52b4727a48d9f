#pragma once
/// \file Umbrella header of the spatial layer: the dynamic kd-tree, the fixed-radius grid index, the
/// tagged-index concept of the SST tree and the state embedding they search in.

#include <lgsst/spatial/grid_index.hpp>
#include <lgsst/spatial/kdtree.hpp>
#include <lgsst/spatial/tagged_index.hpp>
