#pragma once
/// \file Umbrella header of the world layer: obstacle shapes and the workspace with its collision checks.

#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>
