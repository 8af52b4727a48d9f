#pragma once
/// \file Umbrella header of the spatial layer: the dynamic kd-tree and the state embedding it searches in.

#include <lgsst/spatial/embedding.hpp>
#include <lgsst/spatial/kdtree.hpp>
