#pragma once
/// \file OMPL's benchmark log (OMPL `doc/markdown/benchmark.md`, "The benchmark logfile format"), written
/// so that OMPL's own reader, `ompl_benchmark_statistics.py`, turns it into its SQLite database (and
/// Planner Arena into plots). Plain data in, text out: nothing here knows the planner, so lgsst-bench and
/// the OMPL side-by-side program (examples/ompl/) share it.
///
/// What the reader (OMPL 1.5.2, `readBenchmarkLog`) needs, and what this writer therefore guarantees or
/// rejects with lgsst::InvalidArgument naming the offending value:
/// - The experiment name, host name, library name and version are taken as ONE whitespace-separated
///   token (the reader keeps the last or first token): no whitespace in them.
/// - Experiment property lines are `name TYPE = value`; the column is the name with its spaces removed
///   and '-' turned into '_'; value must not contain " = " or a line break.
/// - Run and progress property lines are `name TYPE`; the column is the words of the name joined by '_'
///   and goes verbatim into `ALTER TABLE ... ADD`: names are letters, digits, '_' and single spaces,
///   starting with a letter, and must not collide with the reader's own columns.
/// - Run values are each followed by "; ", progress values by ",", progress samples by ";". The reader
///   stores "", "nan" and "inf" as NULL and everything else as text that SQLite converts by the column
///   type: a "-inf" would stay text in a REAL column, so -inf and NaN are both written "nan" (NULL) and
///   +inf "inf" (NULL too). Readers of the log text (scripts/plot-benchmark.py) can still tell +inf apart.
/// - REAL values are written with the fewest of 15-17 significant digits that read back exactly, INTEGER and
/// ENUM values
///   must be whole numbers (ENUM: an index into the enum of the same name), BOOLEAN values 0 or 1.
/// - Progress samples start with the `time REAL` column (the progress table's key with the run id), at
///   strictly increasing times (the reader drops duplicates).
/// - Multi-line texts (setup, cpu info) end with a line break and no line starts with "|>>>".
/// - The counts lines follow OMPL's spelling ("1 planners" included: the reader looks for "planners").

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"

namespace lgsst::io {

/// SQLite column type of a run or progress property (the last word of its line in the log).
enum class LogType { Real, Integer, Boolean, Enum };

/// The word OMPL's log uses for a LogType.
inline const char* to_string(LogType t) noexcept {
  switch (t) {
    case LogType::Real:
      return "REAL";
    case LogType::Integer:
      return "INTEGER";
    case LogType::Boolean:
      return "BOOLEAN";
    case LogType::Enum:
      return "ENUM";
  }
  return "REAL";
}

/// A named, typed column of the runs or progress table, e.g. {"graph states", LogType::Integer}.
struct LogProperty {
  std::string name;
  LogType type = LogType::Real;
};

/// An enumerated type: `name|value0|value1|...`; an ENUM property of the same name stores the index.
struct LogEnum {
  std::string name;
  std::vector<std::string> values;
};

/// One experiment property line: `name type = value` (type is an SQL type word, e.g. REAL, TEXT).
struct LogExperimentProperty {
  std::string name;
  std::string type;
  std::string value;
};

/// One planner's section: its settings, one row per run and optionally progress samples per run.
struct LogPlanner {
  std::string name;                                         ///< planner configuration name (one line)
  std::vector<std::pair<std::string, std::string>> common;  ///< parameters: `name = value` lines
  std::vector<LogProperty> run_properties;                  ///< columns of every run row
  std::vector<std::vector<double>> runs;         ///< per run, one value per run property (NaN / -inf = NULL)
  std::vector<LogProperty> progress_properties;  ///< empty = no progress data; else the first is "time" REAL
  /// Per run (as many as `runs`), its samples; a sample holds one value per progress property.
  std::vector<std::vector<std::vector<double>>> progress;
};

/// A whole benchmark log: the preamble of an experiment and its planners.
struct BenchmarkLog {
  std::string library =
      "lgsst";  ///< first word of the version line (Planner Arena shows "<library> <version>")
  std::string version = "0.1.0";
  std::string experiment;  ///< experiment name (one token)
  std::vector<LogExperimentProperty> properties;
  std::string hostname = "unknown";
  std::string date;     ///< "Starting at <date>"
  std::string setup;    ///< multi-line description of the problem
  std::string cpuinfo;  ///< multi-line, may be empty
  std::uint64_t seed = 0;
  double time_limit = 0;        ///< seconds per run
  double memory_limit = 0;      ///< MB per run (0 = none)
  std::int64_t run_count = -1;  ///< "runs per planner" line; < 0 leaves it out (it is optional)
  double total_time = 0;        ///< seconds spent to collect the data
  std::vector<LogEnum> enums;
  std::vector<LogPlanner> planners;
};

/// Status values of OMPL's ompl::base::PlannerStatus (1.5), in order; the run property "status" indexes it.
enum class LogStatus : int {
  Unknown = 0,
  InvalidStart,
  InvalidGoal,
  UnrecognizedGoalType,
  Timeout,
  ApproximateSolution,
  ExactSolution,
  Crash,
  Abort
};

/// The "status" enum of OMPL's Benchmark (PlannerStatus::asString() of every StatusType, in order), with
/// "Abort" for ABORT, where OMPL 1.5.2's asString() has no case and returns "Unknown status".
inline LogEnum ompl_status_enum() {
  return {"status",
          {"Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
           "Approximate solution", "Exact solution", "Crash", "Abort"}};
}

/// Columns of the run rows that lgsst-bench and examples/ompl/ompl-sst-stl write, in this order
/// (docs/benchmarks.md says what each holds); indexes into bench_run_properties().
enum class BenchColumn : std::size_t {
  Time,         ///< "time" REAL: planning time (s)
  Solved,       ///< "solved" BOOLEAN: the returned trajectory satisfies the specification
  Status,       ///< "status" ENUM: LogStatus
  GraphStates,  ///< "graph states" INTEGER: tree nodes at the end
  Iterations,   ///< "iterations" INTEGER
  BestCost,     ///< "best cost" REAL: the paper's cost J of the returned satisfying trajectory (inf if none)
  Robustness,   ///< "robustness" REAL: offline robustness of the returned trajectory
  FirstSolution,   ///< "time to first solution" REAL (s; NaN if none)
  Length,          ///< "solution length" REAL: length of the trajectory in the plane (m)
  Memory,          ///< "memory" REAL: peak growth of the heap in use during the run (MiB)
  Seed,            ///< "seed" INTEGER
  Rate,            ///< "iterations per second" REAL
  TrajectoryCost,  ///< "trajectory cost" REAL: the planner's cost of the returned trajectory, satisfying or
                   ///< not
  Duration,        ///< "solution duration" REAL: time of the last sample (s)
  Segments,        ///< "solution segments" INTEGER: number of controls
  Candidates,      ///< "candidate orders" INTEGER (Alg. 2; 0 without a task layer)
  Tried,           ///< "orders tried" INTEGER
  Count            ///< number of columns
};

/// The run properties of BenchColumn, in its order.
inline std::vector<LogProperty> bench_run_properties() {
  return {{"time", LogType::Real},
          {"solved", LogType::Boolean},
          {"status", LogType::Enum},
          {"graph states", LogType::Integer},
          {"iterations", LogType::Integer},
          {"best cost", LogType::Real},
          {"robustness", LogType::Real},
          {"time to first solution", LogType::Real},
          {"solution length", LogType::Real},
          {"memory", LogType::Real},
          {"seed", LogType::Integer},
          {"iterations per second", LogType::Real},
          {"trajectory cost", LogType::Real},
          {"solution duration", LogType::Real},
          {"solution segments", LogType::Integer},
          {"candidate orders", LogType::Integer},
          {"orders tried", LogType::Integer}};
}

/// Progress properties of lgsst-bench and ompl-sst-stl: time, best cost (inf until a satisfying
/// trajectory), robustness (of the best trajectory so far), graph states, iterations.
inline std::vector<LogProperty> bench_progress_properties() {
  return {{"time", LogType::Real},
          {"best cost", LogType::Real},
          {"robustness", LogType::Real},
          {"graph states", LogType::Integer},
          {"iterations", LogType::Integer}};
}

/// An empty run row (every value NaN, i.e. NULL) of BenchColumn::Count values.
inline std::vector<double> bench_run_row() {
  return std::vector<double>(static_cast<std::size_t>(BenchColumn::Count),
                             std::numeric_limits<double>::quiet_NaN());
}

/// row[c] for a BenchColumn c.
inline double& at(std::vector<double>& row, BenchColumn c) {
  return row.at(static_cast<std::size_t>(c));
}

namespace detail {

[[noreturn]] inline void log_error(const std::string& what) {
  throw InvalidArgument("benchmark log: " + what);
}

inline bool has_space(std::string_view s) noexcept {
  for (char c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') return true;
  return false;
}

inline bool has_newline(std::string_view s) noexcept {
  return s.find_first_of("\r\n") != std::string_view::npos;
}

inline bool is_alpha(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}
inline bool is_digit(char c) noexcept {
  return c >= '0' && c <= '9';
}

/// Lower-case copy (column names are case-insensitive in SQLite).
inline std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

/// The column the reader makes of a run/progress property name: its words joined by '_'. Throws unless
/// the name is letters, digits, '_' and single spaces, starting with a letter.
inline std::string run_column(const std::string& name, const std::string& where) {
  if (name.empty() || !is_alpha(name.front()) || name.back() == ' ')
    log_error(where + ": property name \"" + name + "\" must start with a letter and not end with a space");
  std::string col;
  char prev = 0;
  for (char c : name) {
    if (c == ' ') {
      if (prev == ' ') log_error(where + ": property name \"" + name + "\" has two spaces in a row");
      col += '_';
    } else if (is_alpha(c) || is_digit(c) || c == '_') {
      col += c;
    } else {
      log_error(where + ": property name \"" + name + "\" may only hold letters, digits, '_' and spaces");
    }
    prev = c;
  }
  return lower(col);
}

/// The column the reader makes of an experiment property name: spaces removed, '-' -> '_'.
inline std::string experiment_column(const std::string& name) {
  if (name.empty() || !is_alpha(name.front()))
    log_error("experiment property name \"" + name + "\" must start with a letter");
  std::string col;
  for (char c : name) {
    if (c == ' ') continue;
    if (c == '-') {
      col += '_';
    } else if (is_alpha(c) || is_digit(c) || c == '_') {
      col += c;
    } else {
      log_error("experiment property name \"" + name +
                "\" may only hold letters, digits, '_', '-' and spaces");
    }
  }
  return lower(col);
}

/// An SQL type word such as REAL, INTEGER, TEXT or VARCHAR(512).
inline void check_sql_type(const std::string& type, const std::string& where) {
  std::size_t i = 0;
  while (i < type.size() && is_alpha(type[i])) ++i;
  bool ok = i > 0;
  if (ok && i < type.size()) {
    ok = type[i] == '(' && type.back() == ')' && type.size() > i + 2;
    for (std::size_t j = i + 1; ok && j + 1 < type.size(); ++j) ok = is_digit(type[j]);
  }
  if (!ok)
    log_error(where + ": type \"" + type +
              "\" is not an SQL type word (e.g. REAL, INTEGER, TEXT, VARCHAR(64))");
}

/// A multi-line block: `<<<|`, the text (ending with a line break), `|>>>`.
inline void multiline(std::string& out, const std::string& text, const char* what) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.compare(pos, 4, "|>>>") == 0) log_error(std::string(what) + ": a line starts with \"|>>>\"");
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  out += "<<<|\n";
  out += text;
  if (!text.empty() && text.back() != '\n') out += '\n';
  out += "|>>>\n";
}

inline std::string real(double v) {
  if (std::isnan(v) || v == -std::numeric_limits<double>::infinity()) return "nan";
  return format_number(v);  // the shortest text that reads back to v
}

/// A value of a column of type `t`; `where` names it in error messages.
inline std::string value(double v, LogType t, std::size_t enum_size, const std::string& where) {
  if (t == LogType::Real || std::isnan(v)) return real(v);
  if (std::isinf(v)) {
    if (t == LogType::Integer) return real(v);  // NULL either way
    log_error(where + ": " + to_string(t) + " value must be finite, got " + real(v));
  }
  if (v != std::floor(v) || std::abs(v) > 9007199254740992.0)
    log_error(where + ": " + to_string(t) + " value must be a whole number, got " + real(v));
  if (t == LogType::Boolean && v != 0 && v != 1)
    log_error(where + ": BOOLEAN value must be 0 or 1, got " + real(v));
  if (t == LogType::Enum && (v < 0 || v >= static_cast<double>(enum_size)))
    log_error(where + ": ENUM value " + real(v) + " is not an index of its enum (" +
              std::to_string(enum_size) + " values)");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
  return buf;
}

inline void token(const std::string& s, const char* what) {
  if (s.empty() || has_space(s))
    log_error(std::string(what) + " \"" + s + "\" must be one word (no whitespace)");
}

/// Writes a BenchmarkLog section by section in OMPL's order, checking each part as it goes.
class LogWriter {
 public:
  explicit LogWriter(const BenchmarkLog& log) : log_(log) { out_.reserve(4096); }

  std::string text() && {
    header();
    experiment_properties();
    run_facts();
    enums();
    out_ += std::to_string(log_.planners.size()) + " planners\n";
    for (const auto& pl : log_.planners) planner(pl);
    return std::move(out_);
  }

 private:
  using Types = std::vector<std::pair<std::string, LogType>>;

  void header() {
    token(log_.library, "library name");
    token(log_.version, "version");
    token(log_.experiment, "experiment name");
    token(log_.hostname, "host name");
    if (has_newline(log_.date)) log_error("date has a line break");
    out_ += log_.library + " version " + log_.version + "\n";
    out_ += "Experiment " + log_.experiment + "\n";
  }

  // Experiment properties become columns of the experiments table: no collision with its own columns.
  void experiment_properties() {
    const std::set<std::string> experiment_columns{"id",          "name",     "totaltime", "timelimit",
                                                   "memorylimit", "runcount", "version",   "hostname",
                                                   "cpuinfo",     "date",     "seed",      "setup"};
    std::set<std::string> seen;
    out_ += std::to_string(log_.properties.size()) + " experiment properties\n";
    for (const auto& p : log_.properties) {
      const std::string col = experiment_column(p.name);
      if (experiment_columns.count(col) != 0)
        log_error("experiment property \"" + p.name + "\" would be column \"" + col +
                  "\", which the reader already has");
      if (!seen.insert(col).second)
        log_error("experiment property \"" + p.name + "\" given twice (column \"" + col + "\")");
      check_sql_type(p.type, "experiment property \"" + p.name + "\"");
      if (has_newline(p.value) || p.value.find(" = ") != std::string::npos)
        log_error("experiment property \"" + p.name + "\": value must not hold a line break or \" = \"");
      out_ += p.name + " " + p.type + " = " + p.value + "\n";
    }
  }

  void run_facts() {
    out_ += "Running on " + log_.hostname + "\n";
    out_ += "Starting at " + log_.date + "\n";
    multiline(out_, log_.setup, "setup");
    multiline(out_, log_.cpuinfo, "cpu info");
    out_ += std::to_string(log_.seed) + " is the random seed\n";
    if (!std::isfinite(log_.time_limit) || !std::isfinite(log_.memory_limit) ||
        !std::isfinite(log_.total_time))
      log_error("time limit, memory limit and total time must be finite");
    out_ += real(log_.time_limit) + " seconds per run\n";
    out_ += real(log_.memory_limit) + " MB per run\n";
    if (log_.run_count >= 0) out_ += std::to_string(log_.run_count) + " runs per planner\n";
    out_ += real(log_.total_time) + " seconds spent to collect the data\n";
  }

  void enums() {
    std::set<std::string> enum_names;
    out_ += std::to_string(log_.enums.size()) + (log_.enums.size() == 1 ? " enum type\n" : " enum types\n");
    for (const auto& e : log_.enums) {
      if (e.name.empty() || e.name.find('|') != std::string::npos || has_space(e.name))
        log_error("enum name \"" + e.name + "\" must be one word without '|'");
      if (!enum_names.insert(e.name).second) log_error("enum \"" + e.name + "\" given twice");
      if (e.values.empty()) log_error("enum \"" + e.name + "\" has no values");
      out_ += e.name;
      for (const auto& v : e.values) {
        if (v.find('|') != std::string::npos || has_newline(v))
          log_error("enum \"" + e.name + "\": value \"" + v + "\" must not hold '|' or a line break");
        out_ += "|" + v;
      }
      out_ += "\n";
    }
  }

  std::size_t enum_size(const std::string& name) const {
    for (const auto& e : log_.enums)
      if (e.name == name) return e.values.size();
    return 0;
  }

  // A column's type is fixed by the first planner that adds it (ALTER TABLE is skipped afterwards).
  static void check_type(Types& types, const std::string& col, LogType t, const std::string& where) {
    for (const auto& [c, ct] : types) {
      if (c == col) {
        if (ct != t)
          log_error(where + ": column \"" + col + "\" has type " + to_string(ct) + " in an earlier planner");
        return;
      }
    }
    types.emplace_back(col, t);
  }

  void planner(const LogPlanner& pl) {
    const std::string where = "planner \"" + pl.name + "\"";
    if (pl.name.empty() || has_newline(pl.name)) log_error("planner name must be one non-empty line");
    out_ += pl.name + "\n";
    out_ += std::to_string(pl.common.size()) + " common properties\n";
    for (const auto& [k, v] : pl.common) {
      if (k.empty() || has_newline(k) || has_newline(v))
        log_error(where + ": common property \"" + k +
                  "\" must be a non-empty name and value without line breaks");
      out_ += k + " = " + v + "\n";
    }
    runs(pl, where);
    if (!pl.progress_properties.empty()) {
      progress(pl, where);
    } else if (!pl.progress.empty()) {
      log_error(where + ": progress data without progress properties");
    }
    out_ += ".\n";
  }

  /// The run or progress properties `props` (`what`: "run" or "progress") as columns: none twice or
  /// reserved (`cols`), every ENUM with its enum, every type as an earlier planner gave it.
  void check_columns(const std::vector<LogProperty>& props, std::set<std::string> cols, std::string_view what,
                     Types& types, const std::string& where) {
    const std::string enum_what = what == "run" ? "ENUM property" : "ENUM " + std::string(what) + " property";
    for (const auto& p : props) {
      const std::string col = run_column(p.name, where);
      if (!cols.insert(col).second)
        log_error(where + ": " + std::string(what) + " property \"" + p.name +
                  "\" is a duplicate or reserved column");
      if (p.type == LogType::Enum && enum_size(p.name) == 0)
        log_error(where + ": " + enum_what + " \"" + p.name + "\" has no enum of that name");
      check_type(types, col, p.type, where);
    }
  }

  void runs(const LogPlanner& pl, const std::string& where) {
    check_columns(pl.run_properties, {"id", "experimentid", "plannerid"}, "run", run_types_, where);
    out_ += std::to_string(pl.run_properties.size()) + " properties for each run\n";
    for (const auto& p : pl.run_properties) out_ += p.name + " " + to_string(p.type) + "\n";
    out_ += std::to_string(pl.runs.size()) + " runs\n";
    for (std::size_t r = 0; r < pl.runs.size(); ++r) {
      const auto& row = pl.runs[r];
      if (row.size() != pl.run_properties.size())
        log_error(where + ": run " + std::to_string(r) + " has " + std::to_string(row.size()) +
                  " values for " + std::to_string(pl.run_properties.size()) + " properties");
      for (std::size_t i = 0; i < row.size(); ++i) {
        const auto& p = pl.run_properties[i];
        out_ += value(row[i], p.type, enum_size(p.name),
                      where + " run " + std::to_string(r) + " \"" + p.name + "\"");
        out_ += "; ";
      }
      out_ += "\n";
    }
  }

  void progress(const LogPlanner& pl, const std::string& where) {
    if (pl.progress_properties.front().name != "time" || pl.progress_properties.front().type != LogType::Real)
      log_error(where + ": the first progress property must be \"time\" REAL");
    check_columns(pl.progress_properties, {"runid"}, "progress", progress_types_, where);
    if (pl.progress.size() != pl.runs.size())
      log_error(where + ": progress data for " + std::to_string(pl.progress.size()) + " runs, but " +
                std::to_string(pl.runs.size()) + " runs");
    out_ += std::to_string(pl.progress_properties.size()) + " progress properties for each run\n";
    for (const auto& p : pl.progress_properties) out_ += p.name + " " + to_string(p.type) + "\n";
    out_ += std::to_string(pl.progress.size()) + " runs\n";
    for (std::size_t r = 0; r < pl.progress.size(); ++r) progress_run(pl, r, where);
  }

  void progress_run(const LogPlanner& pl, std::size_t r, const std::string& where) {
    double last_time = -std::numeric_limits<double>::infinity();
    for (const auto& sample : pl.progress[r]) {
      if (sample.size() != pl.progress_properties.size())
        log_error(where + ": a progress sample of run " + std::to_string(r) + " has " +
                  std::to_string(sample.size()) + " values for " +
                  std::to_string(pl.progress_properties.size()) + " properties");
      if (!std::isfinite(sample[0]) || !(sample[0] > last_time))
        log_error(where + ": progress times of run " + std::to_string(r) +
                  " must be finite and increasing, got " + real(sample[0]) + " after " + real(last_time));
      last_time = sample[0];
      for (std::size_t i = 0; i < sample.size(); ++i) {
        const auto& p = pl.progress_properties[i];
        out_ += value(sample[i], p.type, enum_size(p.name),
                      where + " progress of run " + std::to_string(r) + " \"" + p.name + "\"");
        out_ += ",";
      }
      out_ += ";";
    }
    out_ += "\n";
  }

  const BenchmarkLog& log_;
  std::string out_;
  Types run_types_, progress_types_;
};

}  // namespace detail

/// The log text of `log` in OMPL's format; throws InvalidArgument for anything OMPL's reader would misread.
inline std::string benchmark_log_text(const BenchmarkLog& log) {
  return detail::LogWriter(log).text();
}

/// Resamples a run's progress, given as rows (time first, then values) at increasing times, onto the grid
/// t_k = k period, k = 1..count: row k holds the values of the last sample at or before t_k (`initial`
/// before the first one), and the last row those of the final sample (the run's result, even when the
/// run overran its limit by a little). The same grid for every run lets OMPL's and Planner Arena's
/// progress plots aggregate runs sample by sample.
inline std::vector<std::vector<double>> resample_progress(const std::vector<std::vector<double>>& samples,
                                                          const std::vector<double>& initial, double period,
                                                          std::size_t count) {
  if (!(period > 0) || !std::isfinite(period))
    throw InvalidArgument("resample_progress: period must be > 0, got " + std::to_string(period));
  for (const auto& s : samples)
    if (s.size() != initial.size() + 1)
      throw InvalidArgument("resample_progress: a sample has " + std::to_string(s.size()) +
                            " values, expected time + " + std::to_string(initial.size()));
  std::vector<std::vector<double>> out;
  out.reserve(count);
  std::size_t next = 0;  // first sample later than the current grid time
  for (std::size_t k = 1; k <= count; ++k) {
    // k * period rounded to 1e-9 s, so that the grid reads 0.15 rather than 0.15000000000000002.
    const double t = std::round(static_cast<double>(k) * period * 1e9) / 1e9;
    while (next < samples.size() && samples[next][0] <= t + 1e-9) ++next;
    const bool final_row = k == count && !samples.empty();
    std::vector<double> row;
    row.reserve(initial.size() + 1);
    row.push_back(t);
    if (final_row) {
      row.insert(row.end(), samples.back().begin() + 1, samples.back().end());
    } else if (next == 0) {
      row.insert(row.end(), initial.begin(), initial.end());
    } else {
      row.insert(row.end(), samples[next - 1].begin() + 1, samples[next - 1].end());
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace lgsst::io
