#pragma once
// Command-line helpers shared by the programs in examples/ (not part of the library).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <system_error>

#include "lgsst/core/error.hpp"

namespace lgsst::cli {

/// A bad command line: the program prints the message and its usage, and exits with status 2.
struct UsageError {
  std::string message;
};

/// The whole of `text` as a number of type T, or a UsageError naming `flag` and the text.
template <class T>
T parse_number(const std::string& flag, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) throw UsageError{flag + ": not a valid number: \"" + text + "\""};
  return value;
}

/// A number for humans: `digits` significant digits, "inf"/"-inf", "-" for NaN.
inline std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// The common main() of the programs: `parse()` returns the arguments (with a `problem` member) or
/// throws UsageError; `run(args)` does the work and returns the exit status. Bad input of any kind
/// (UsageError, lgsst::Error) and any other exception end with a message and exit status 2.
template <class Parse, class Run>
int guarded_main(const char* program, const char* usage, Parse&& parse, Run&& run) {
  decltype(parse()) args;
  try {
    args = parse();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n%s", program, e.message.c_str(), usage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
  try {
    return run(args);
  } catch (const lgsst::Error& e) {
    std::fprintf(stderr, "%s: %s: %s\n", program, args.problem.c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s: internal error: %s\n", program, args.problem.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: %s: internal error\n", program, args.problem.c_str());
  }
  return 2;
}

}  // namespace lgsst::cli
