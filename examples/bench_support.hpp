#pragma once
// Helpers shared by the benchmark programs (lgsst-bench, ompl/ompl-sst-stl); not part of the library.

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "lgsst/core/format.hpp"

namespace lgsst::bench {

/// One word: whitespace replaced by '_' (OMPL's reader keeps only the last token of these lines).
inline std::string one_word(std::string s, const std::string& fallback) {
  for (char& c : s)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return s.empty() ? fallback : s;
}

/// The machine's host name as one word, "unknown" if it has none.
inline std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return one_word(buf, "unknown");
}

/// Local time as "YYYY-MM-DD HH:MM:SS" (the log's "Starting at" line).
inline std::string now_text() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

/// Heap bytes in use (glibc mallinfo2: small chunks in every arena plus mmapped blocks).
inline double heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
}

/// The peak of heap_in_use() over a run, sampled at most every `period` seconds and never for more than
/// about 0.5% of the run: mallinfo2 walks the allocator's bins, and with the millions of small arrays of
/// a 10^6-node tree one call took milliseconds (perf: 13.5% of lgsst-bench's time past 10^6 nodes when
/// taken every 0.05 s, which the per-iteration curve then counted as the tree's cost).
class HeapPeak {
 public:
  explicit HeapPeak(double period) : period_(period), start_(heap_in_use()), peak_(start_) {}
  /// Samples when `now` (seconds since the run started) has reached the next sampling time.
  void maybe_sample(double now) {
    if (now < next_) return;
    const auto t0 = std::chrono::steady_clock::now();
    peak_ = std::max(peak_, heap_in_use());
    const double cost = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    next_ = now + std::max(period_, 200.0 * cost);
  }
  /// Samples now, whatever the time (the end of a run).
  void sample() { peak_ = std::max(peak_, heap_in_use()); }
  /// Peak growth over the heap at construction, MiB.
  double growth_mib() const { return (peak_ - start_) / (1024.0 * 1024.0); }

 private:
  double period_, start_, peak_, next_ = 0.0;
};

/// Median, min and max of a metric over runs (NaN when no run has a value).
struct Stats {
  double median = std::nan(""), min = std::nan(""), max = std::nan("");
};

/// Stats of the non-NaN values of v.
inline Stats stats_of(std::vector<double> v) {
  Stats s;
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  if (std::isnan(s.median)) s.median = v[n / 2];  // -inf + inf
  return s;
}

/// One planner's line in the programs' summary table.
struct Summary {
  std::string name;
  int runs = 0;  ///< finished runs (fewer than asked for when stopped by a signal)
  int solved = 0;
  std::vector<double> first, rho, states, rate;  ///< per run (NaN: no value)
};

/// "median [min, max]" with `digits` significant digits ("-" for NaN).
inline std::string summary_cell(const Stats& s, int digits) {
  auto f = [&](double v) { return std::isnan(v) ? std::string("-") : lgsst::format_significant(v, digits); };
  return f(s.median) + " [" + f(s.min) + ", " + f(s.max) + "]";
}

/// Prints the summary table of lgsst-bench and ompl-sst-stl: solved runs, then median [min, max] of the
/// first-solution time, robustness, graph states and iterations per second.
inline void print_summary(const std::vector<Summary>& rows) {
  int width = 12;  // the planner column fits the longest name (lg-sst-stl-kdtree)
  for (const auto& s : rows) width = std::max(width, static_cast<int>(s.name.size()));
  std::printf("%-*s %7s  %-30s %-30s %-30s %-30s\n", width, "planner", "solved", "first solution (s)",
              "robustness", "graph states", "iterations/s");
  std::printf("%-*s %7s  %-30s %-30s %-30s %-30s\n", width, "", "", "median [min, max]", "median [min, max]",
              "median [min, max]", "median [min, max]");
  for (const auto& s : rows) {
    const std::string solved = std::to_string(s.solved) + "/" + std::to_string(s.runs);
    std::printf("%-*s %7s  %-30s %-30s %-30s %-30s\n", width, s.name.c_str(), solved.c_str(),
                summary_cell(stats_of(s.first), 3).c_str(), summary_cell(stats_of(s.rho), 3).c_str(),
                summary_cell(stats_of(s.states), 3).c_str(), summary_cell(stats_of(s.rate), 3).c_str());
  }
}

}  // namespace lgsst::bench
