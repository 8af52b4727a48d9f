#pragma once
// Command-line helpers shared by the programs in examples/ (not part of the library).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/io/problem.hpp"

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
  return lgsst::format_significant(v, digits);
}

/// The value of --time-limit: the same range as the problem file's planner.time_limit.
inline double parse_time_limit(const std::string& flag, const std::string& text) {
  const double t = parse_number<double>(flag, text);
  if (!(t > 0) || !(t <= lgsst::io::kMaxTimeLimit))
    throw UsageError{flag + " must be a number in (0, " +
                     std::to_string(static_cast<long long>(lgsst::io::kMaxTimeLimit)) + "] (seconds), got " +
                     text};
  return t;
}

/// The command-line loop of the programs: one PROBLEM.json argument and options. `option(a, arg,
/// value)` handles the program's options and returns false for an unknown one (`value()` takes the
/// option's value, or throws when there is none); --help prints `usage` and exits 0. Args needs a
/// `problem` string.
template <class Args, class Option>
Args parse_problem_args(int argc, char** argv, const char* usage, Option&& option) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError{arg + " needs a value"};
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << usage;
      std::exit(0);
    } else if (!arg.empty() && arg[0] == '-') {
      if (!option(a, arg, value)) throw UsageError{"unknown option " + arg};
    } else if (a.problem.empty()) {
      a.problem = arg;
    } else {
      throw UsageError{"more than one problem file: " + a.problem + " and " + arg};
    }
  }
  if (a.problem.empty()) throw UsageError{"missing PROBLEM.json"};
  return a;
}

/// The command line of the benchmark programs (lgsst-bench, ompl-sst-stl): parse_problem_args with
/// --runs N, --time-limit S (as lgsst-plan) and --log FILE; `extra(a, arg, value)` handles the
/// program's own options. Args needs `problem`, `runs`, `time_limit` (std::optional<double>) and
/// `log` (std::optional<std::string>).
template <class Args, class Extra>
Args parse_bench_args(int argc, char** argv, const char* usage, Extra&& extra) {
  return parse_problem_args<Args>(argc, argv, usage, [&](Args& a, const std::string& arg, auto&& value) {
    if (arg == "--runs") {
      a.runs = parse_number<int>(arg, value());
      if (a.runs < 1) throw UsageError{"--runs must be >= 1, got " + std::to_string(a.runs)};
    } else if (arg == "--time-limit") {
      a.time_limit = parse_time_limit(arg, value());
    } else if (arg == "--log") {
      a.log = value();
      if (a.log->empty()) throw UsageError{"--log needs a file name"};
    } else {
      return extra(a, arg, value);
    }
    return true;
  });
}

/// The common main() of the programs: `parse()` returns the arguments (with a `problem` member) or
/// throws UsageError; `run(args)` does the work and returns the exit status. Bad input of any kind
/// (UsageError, lgsst::Error) and any other exception end with a message and exit status 2.
template <class Parse, class Run>
int guarded_main(const char* program, const char* usage, Parse&& parse, Run&& run) {
  decltype(parse()) args;
  try {
    args = parse();
  } catch (const UsageError& e) {  // it quotes arguments: control characters escaped (printable())
    std::fprintf(stderr, "%s: %s\n%s", program, lgsst::printable(e.message).c_str(), usage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  }
  const std::string problem = lgsst::printable(args.problem);
  try {
    return run(args);
  } catch (const lgsst::Error& e) {
    std::fprintf(stderr, "%s: %s: %s\n", program, problem.c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s: internal error: %s\n", program, problem.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: %s: internal error\n", program, problem.c_str());
  }
  return 2;
}

/// guarded_main() of the programs that plan a problem file: `parse(argc, argv)` gives the arguments,
/// then `args.problem` is loaded and `run(model, problem, args)` called with the problem's concrete
/// robot model.
template <class Parse, class Run>
int problem_main(const char* program, const char* usage, int argc, char** argv, Parse&& parse, Run&& run) {
  return guarded_main(
      program, usage, [&] { return parse(argc, argv); },
      [&](const auto& args) {
        const io::Problem problem = io::load_problem(args.problem);
        return io::visit_model(problem.robot, [&](const auto& model) { return run(model, problem, args); });
      });
}

}  // namespace lgsst::cli
