#pragma once
/// \file Umbrella header of the world layer: obstacle shapes, occupancy grids and the workspace with its
/// collision checks.

#include <lgsst/world/occupancy_grid.hpp>
#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>
