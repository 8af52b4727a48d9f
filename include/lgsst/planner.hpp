#pragma once
/// \file The high-level planner (Alg. 1): options, result, plan().

#include "lgsst/planner/high_level.hpp"
#include "lgsst/planner/options.hpp"
#include "lgsst/planner/result.hpp"
