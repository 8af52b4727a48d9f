#pragma once
/// \file Argument checks shared by the model constructors: each failure names the parameter and value.

#include <array>
#include <cmath>
#include <string>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"

namespace lgsst::dynamics::detail {

/// Throws unless v is finite and > 0.
inline void check_positive(const char* model, const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw InvalidArgument(std::string(model) + ": " + name + " must be finite and > 0, got " +
                          format_number(v));
}

/// Throws unless both bounds are finite and lo <= hi.
inline void check_interval(const char* model, const char* name, const std::array<double, 2>& b) {
  if (!std::isfinite(b[0]) || !std::isfinite(b[1]))
    throw InvalidArgument(std::string(model) + ": " + name + " bounds must be finite, got [" +
                          format_number(b[0]) + ", " + format_number(b[1]) + "]");
  if (!(b[0] <= b[1]))
    throw InvalidArgument(std::string(model) + ": " + name + " bounds must satisfy lo <= hi, got [" +
                          format_number(b[0]) + ", " + format_number(b[1]) + "]");
}

/// Throws unless the steering interval lies strictly inside (-pi/2, pi/2) (tan(steer) finite).
inline void check_steering(const char* model, const char* name, const std::array<double, 2>& b) {
  check_interval(model, name, b);
  constexpr double half_pi = 1.5707963267948966;
  for (double s : b)
    if (!(std::abs(s) < half_pi))
      throw InvalidArgument(std::string(model) + ": " + name + " bounds must lie in (-pi/2, pi/2), got " +
                            format_number(s));
}

}  // namespace lgsst::dynamics::detail
