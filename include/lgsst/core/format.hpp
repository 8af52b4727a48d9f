#pragma once
/// \file Numbers in messages and files, the library's two formatters: format_number (the shortest
/// text that reads back to the same double: messages, problem and result files, benchmark logs) and
/// format_significant (a few significant digits, for people: explanations, picture labels, progress
/// lines).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace lgsst {

/// Shortest text that reads back to the same double ("0.1", "1e+300"); "inf", "-inf", "nan".
inline std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// `digits` significant digits ("6", "1.25", "13.6"); "inf", "-inf", "nan".
inline std::string format_significant(double v, int digits = 4) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace lgsst
