#pragma once
/// \file The one rule both cell indexes of world/ (ObstacleGrid, OccupancyGrid) use to turn a
/// coordinate in cell units into a cell number.

#include <algorithm>
#include <cmath>

namespace lgsst::world::detail {

/// floor(v) clamped to [0, n - 1]. Clamped in floating point first, so that far-away (or huge)
/// coordinates never overflow the int cast; a NaN gives 0 (callers reject NaN before, and a cast of
/// NaN to int would be undefined).
inline int clamp_cell(double v, int n) noexcept {
  if (std::isnan(v)) return 0;
  return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1)));
}

}  // namespace lgsst::world::detail
