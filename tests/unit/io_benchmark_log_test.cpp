// OMPL benchmark log writer (lgsst/io/benchmark_log.hpp). The end-to-end check against OMPL's own reader
// is scripts/check-ompl-log.py (ctest "bench:ompl-log" where ompl-demos is installed).
#include <lgsst/core/error.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/io/benchmark_log.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "catch.hpp"

using lgsst::io::BenchmarkLog;
using lgsst::io::LogPlanner;
using lgsst::io::LogType;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

BenchmarkLog small_log() {
  BenchmarkLog log;
  log.experiment = "exp";
  log.hostname = "host";
  log.date = "2025-01-02 03:04:05";
  log.setup = "line one\nline two";
  log.seed = 7;
  log.time_limit = 2.5;
  log.run_count = 2;
  log.total_time = 5.25;
  log.properties.push_back({"problem file", "TEXT", "a.json"});
  log.enums.push_back(lgsst::io::ompl_status_enum());
  LogPlanner p;
  p.name = "lg-sst-stl";
  p.common = {{"step", "0.05"}, {"seeds", "1..2"}};
  p.run_properties = {{"time", LogType::Real},
                      {"solved", LogType::Boolean},
                      {"status", LogType::Enum},
                      {"graph states", LogType::Integer}};
  p.runs = {{1.5, 1, 6, 100}, {2.5, 0, 5, 200}};
  p.progress_properties = {{"time", LogType::Real}, {"best cost", LogType::Real}};
  p.progress = {{{0.05, kInf}, {0.1, 3.0}}, {{0.05, kInf}}};
  log.planners.push_back(p);
  return log;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("benchmark log: the text follows OMPL's grammar line by line", "[bench-log]") {
  const auto lines = lines_of(lgsst::io::benchmark_log_text(small_log()));
  const std::vector<std::string> expected{"lgsst version 0.1.0",
                                          "Experiment exp",
                                          "1 experiment properties",
                                          "problem file TEXT = a.json",
                                          "Running on host",
                                          "Starting at 2025-01-02 03:04:05",
                                          "<<<|",
                                          "line one",
                                          "line two",
                                          "|>>>",
                                          "<<<|",
                                          "|>>>",
                                          "7 is the random seed",
                                          "2.5 seconds per run",
                                          "0 MB per run",
                                          "2 runs per planner",
                                          "5.25 seconds spent to collect the data",
                                          "1 enum type",
                                          "status|Unknown status|Invalid start|Invalid goal|Unrecognized "
                                          "goal type|Timeout|Approximate solution|Exact "
                                          "solution|Crash|Abort",
                                          "1 planners",  // sic: OMPL's reader looks for the word "planners"
                                          "lg-sst-stl",
                                          "2 common properties",
                                          "step = 0.05",
                                          "seeds = 1..2",
                                          "4 properties for each run",
                                          "time REAL",
                                          "solved BOOLEAN",
                                          "status ENUM",
                                          "graph states INTEGER",
                                          "2 runs",
                                          "1.5; 1; 6; 100; ",
                                          "2.5; 0; 5; 200; ",
                                          "2 progress properties for each run",
                                          "time REAL",
                                          "best cost REAL",
                                          "2 runs",
                                          "0.05,inf,;0.1,3,;",
                                          "0.05,inf,;",
                                          "."};
  CHECK(lines == expected);
}

TEST_CASE("benchmark log: REAL values read back exactly, non-finite ones as the reader's NULL tokens",
          "[bench-log]") {
  lgsst::Rng rng(11);
  BenchmarkLog log = small_log();
  auto& p = log.planners[0];
  p.run_properties = {{"value", LogType::Real}};
  p.progress_properties.clear();
  p.progress.clear();
  p.runs.clear();
  std::vector<double> values{kInf, -kInf,    kNaN, 0.0, -0.0, 1e-300, 5e-324, 1.7976931348623157e308,
                             0.1,  1.0 / 3.0};
  for (int i = 0; i < 2000; ++i)
    values.push_back(std::ldexp(rng.uniform(-1, 1), static_cast<int>(rng.uniform_int(-60, 60))));
  for (double v : values) p.runs.push_back({v});
  const auto lines = lines_of(lgsst::io::benchmark_log_text(log));
  std::size_t first = 0;
  while (lines[first] != std::to_string(values.size()) + " runs") ++first;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& line = lines[first + 1 + i];
    REQUIRE(line.size() > 2);
    REQUIRE(line.substr(line.size() - 2) == "; ");
    const std::string token = line.substr(0, line.size() - 2);
    const double v = values[i];
    if (std::isnan(v) || v == -kInf) {
      CHECK(token == "nan");  // "-inf" would be stored as text in a REAL column
    } else if (v == kInf) {
      CHECK(token == "inf");
    } else {
      CHECK(token.size() <= 24);
      CHECK(std::strtod(token.c_str(), nullptr) == v);
      CHECK(std::signbit(std::strtod(token.c_str(), nullptr)) == std::signbit(v));
    }
  }
}

TEST_CASE("benchmark log: numbers are the shortest exact text (format_number)", "[bench-log]") {
  CHECK(lgsst::format_number(0.05) == "0.05");
  CHECK(lgsst::format_number(0.1 + 0.2) == "0.30000000000000004");
  CHECK(lgsst::format_number(1e21) == "1e+21");
  CHECK(lgsst::format_number(-kInf) == "-inf");
  CHECK(lgsst::format_number(kNaN) == "nan");
}

TEST_CASE("benchmark log: anything OMPL's reader would misread is rejected", "[bench-log]") {
  auto rejects = [](auto&& edit, const std::string& fragment) {
    BenchmarkLog log = small_log();
    edit(log);
    try {
      (void)lgsst::io::benchmark_log_text(log);
      FAIL("accepted a log that should be rejected (" << fragment << ")");
    } catch (const lgsst::InvalidArgument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  CHECK_NOTHROW(lgsst::io::benchmark_log_text(small_log()));
  rejects([](BenchmarkLog& l) { l.experiment = "two words"; }, "experiment name");
  rejects([](BenchmarkLog& l) { l.experiment.clear(); }, "experiment name");
  rejects([](BenchmarkLog& l) { l.hostname = "a b"; }, "host name");
  rejects([](BenchmarkLog& l) { l.version = "1 2"; }, "version");
  rejects([](BenchmarkLog& l) { l.properties.push_back({"time limit", "REAL", "1"}); }, "timelimit");
  rejects([](BenchmarkLog& l) { l.properties.push_back({"problemfile", "TEXT", "b"}); }, "twice");
  rejects([](BenchmarkLog& l) { l.properties.push_back({"x", "RE AL", "1"}); }, "SQL type");
  rejects([](BenchmarkLog& l) { l.properties.push_back({"x", "TEXT", "a = b"}); }, " = ");
  rejects([](BenchmarkLog& l) { l.setup = "ok\n|>>> early end\n"; }, "|>>>");
  rejects([](BenchmarkLog& l) { l.enums[0].values.push_back("a|b"); }, "'|'");
  rejects([](BenchmarkLog& l) { l.planners[0].name = "a\nb"; }, "planner name");
  rejects([](BenchmarkLog& l) { l.planners[0].run_properties[3].name = "graph-states"; }, "may only hold");
  rejects([](BenchmarkLog& l) { l.planners[0].run_properties[3].name = "graph  states"; }, "two spaces");
  rejects([](BenchmarkLog& l) { l.planners[0].run_properties[3].name = "plannerid"; }, "reserved");
  rejects([](BenchmarkLog& l) { l.planners[0].run_properties[3].name = "Time"; }, "duplicate");
  rejects([](BenchmarkLog& l) { l.planners[0].run_properties[2].name = "state"; }, "no enum");
  rejects([](BenchmarkLog& l) { l.planners[0].runs[0][1] = 2; }, "BOOLEAN");
  rejects([](BenchmarkLog& l) { l.planners[0].runs[0][2] = 9; }, "ENUM");
  rejects([](BenchmarkLog& l) { l.planners[0].runs[0][3] = 1.5; }, "whole number");
  rejects([](BenchmarkLog& l) { l.planners[0].runs[0][1] = kInf; }, "finite");
  rejects([](BenchmarkLog& l) { l.planners[0].runs[1].pop_back(); }, "3 values for 4 properties");
  rejects([](BenchmarkLog& l) { l.planners[0].progress.pop_back(); }, "progress data for 1 runs");
  rejects([](BenchmarkLog& l) { l.planners[0].progress[0][1][0] = 0.05; }, "increasing");
  rejects([](BenchmarkLog& l) { l.planners[0].progress_properties[0].name = "t"; }, "\"time\" REAL");
  rejects([](BenchmarkLog& l) { l.planners[0].progress[1][0].push_back(1.0); }, "3 values for 2");
  rejects(
      [](BenchmarkLog& l) {
        l.planners.push_back(l.planners[0]);
        l.planners[1].name = "other";
        l.planners[1].run_properties[3].type = LogType::Real;
      },
      "earlier planner");
  // Missing values: NaN in INTEGER/BOOLEAN/ENUM columns is written as NULL, not rejected.
  BenchmarkLog ok = small_log();
  ok.planners[0].runs[0] = {kNaN, kNaN, kNaN, kNaN};
  CHECK(lgsst::io::benchmark_log_text(ok).find("\nnan; nan; nan; nan; \n") != std::string::npos);
}

TEST_CASE("benchmark log: progress resampled onto a fixed grid", "[bench-log]") {
  // samples: (time, value); initial value before the first sample; the last row is the final sample.
  const std::vector<std::vector<double>> samples{{0.02, 1}, {0.07, 2}, {0.08, 3}, {0.31, 4}, {0.33, 5}};
  const auto rows = lgsst::io::resample_progress(samples, {0}, 0.05, 7);
  REQUIRE(rows.size() == 7);
  const std::vector<double> times{0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35};
  const std::vector<double> values{1, 3, 3, 3, 3, 3, 5};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(rows[k][0] == times[k]);  // 0.15, not 0.15000000000000002
    CHECK(rows[k][1] == values[k]);
  }
  const auto early = lgsst::io::resample_progress({{0.3, 9}}, {-1}, 0.1, 4);
  CHECK(early[0][1] == -1);
  CHECK(early[1][1] == -1);
  CHECK(early[2][1] == 9);  // 0.3 <= 0.3
  CHECK(early[3][1] == 9);
  CHECK(lgsst::io::resample_progress({}, {4}, 0.1, 2)[1][1] == 4);
  CHECK_THROWS_AS(lgsst::io::resample_progress(samples, {0, 0}, 0.05, 3), lgsst::InvalidArgument);
  CHECK_THROWS_AS(lgsst::io::resample_progress(samples, {0}, 0.0, 3), lgsst::InvalidArgument);
}
