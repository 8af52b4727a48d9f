// lgsst-bench-monitor [--problem PROBLEM.json] [--spec TEXT] [--samples N] [--chunk K] [--step DT]
// lgsst-bench-monitor --conjuncts [--samples N] [--chunk K]
//
// Cost per sample of the incremental STL monitor (stl/monitor.hpp) as the planner uses it: one
// record per tree node in a flat arena, a child = copy of its parent's record + step() for each
// sample of the edge (K samples per edge). Measured on a long random-ish car trajectory for path
// lengths 1k, 10k and 100k samples, next to the offline evaluator (stl/robustness.hpp), which the
// planner would otherwise re-run on the whole path at every node.
// Default spec: the paper's experiment 3 (six timed F goals, problems/paper-exp3.json).
// Columns: step ns/sample = copy + step() per sample over the whole path; last-1k = the same for the
// last 1000 samples only (flat = independent of the path length); verdict per edge record; offline
// ns/s = robustness() of the whole path divided by its length; call/step = one offline evaluation
// of the path (what a node at that depth would cost without the monitor) in monitor steps.
// --conjuncts: the cost per sample against the size of the specification, 1..64 timed reach goals
// (discs on a ring, staggered windows over [0, 150] s, every window active along the whole path).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <lgsst/core/format.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/io/file.hpp>
#include <lgsst/stl/monitor.hpp>
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

namespace {

const char* const kExp3 =
    "F[0,2](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3) & F[20,30](dist((x,y),(4,1)) <= "
    "0.3) & "
    "F[25,90](dist((x,y),(1,1)) <= 0.3) & F[30,120](dist((x,y),(1.25,3.5)) <= 0.3) & "
    "F[35,150](dist((x,y),(4,6)) <= 0.3)";

using Clock = std::chrono::steady_clock;

/// A car-like random walk in the exp3 workspace [0,6] x [0,7], state (x, y, theta), step dt.
void make_trajectory(std::size_t n, double dt, std::vector<double>& t, std::vector<double>& s) {
  lgsst::Rng rng(1);
  t.resize(n);
  s.resize(3 * n);
  double x = 0.1, y = 4.0, th = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * dt;
    s[3 * k] = x;
    s[3 * k + 1] = y;
    s[3 * k + 2] = th;
    th += rng.uniform(-0.3, 0.3);
    x += 1.0 * dt * std::cos(th);
    y += 1.0 * dt * std::sin(th);
    if (x < 0 || x > 6) {
      x = std::clamp(x, 0.0, 6.0);
      th = 3.141592653589793 - th;
    }
    if (y < 0 || y > 7) {
      y = std::clamp(y, 0.0, 7.0);
      th = -th;
    }
  }
}

struct Result {
  double ns_per_sample;   // step() incl. record copies, whole path
  double ns_last_window;  // step() for the last 1000 samples of the path
  double ns_verdict;      // one verdict() per edge
  double value;           // final verdict value (checked against offline)
};

volatile double g_sink = 0;

/// Grow a path of n samples in edges of `chunk` samples, one arena record per edge.
Result run_monitor(const lgsst::stl::Monitor& mon, const std::vector<double>& t, const std::vector<double>& s,
                   std::size_t n, std::size_t chunk, int reps) {
  const std::size_t rs = mon.record_size();
  const std::size_t edges = (n - 1 + chunk - 1) / chunk;
  std::vector<double> arena((edges + 1) * rs);
  Result best{1e300, 1e300, 1e300, 0};
  for (int r = 0; r < reps; ++r) {
    double last_window = 0.0;
    std::size_t timed_samples = 0;
    const auto t0 = Clock::now();
    mon.reset(arena.data());
    mon.step(arena.data(), t[0], s.data());
    std::size_t k = 1;
    for (std::size_t e = 0; e < edges; ++e) {
      const double* parent = arena.data() + e * rs;
      double* rec = arena.data() + (e + 1) * rs;
      std::copy_n(parent, rs, rec);
      const std::size_t end = std::min(n, k + chunk);
      const bool timed = end + 1000 > n;  // the last ~1000 samples, timed separately
      const auto w0 = timed ? Clock::now() : Clock::time_point{};
      if (timed) timed_samples += end - k;
      for (; k < end; ++k) mon.step(rec, t[k], &s[3 * k]);
      if (timed) last_window += std::chrono::duration<double, std::nano>(Clock::now() - w0).count();
    }
    const double total = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    const auto v0 = Clock::now();
    double acc = 0;
    for (std::size_t e = 0; e <= edges; ++e) {
      const auto v = mon.verdict(arena.data() + e * rs);
      acc += v.star == v.star ? v.star : 0.0;
    }
    const double vt = std::chrono::duration<double, std::nano>(Clock::now() - v0).count();
    g_sink = acc;
    best.ns_per_sample = std::min(best.ns_per_sample, total / static_cast<double>(n));
    best.ns_last_window = std::min(best.ns_last_window, last_window / static_cast<double>(timed_samples));
    best.ns_verdict = std::min(best.ns_verdict, vt / static_cast<double>(edges + 1));
    best.value = mon.verdict(arena.data() + edges * rs).value;
  }
  return best;
}

void bench(const std::string& label, const std::string& spec, std::size_t max_n, std::size_t chunk,
           double dt) {
  const std::vector<std::string> names = {"x", "y", "theta"};
  const auto f = lgsst::stl::parse(spec, names);
  const lgsst::stl::Monitor mon(f);
  std::vector<double> t, s;
  make_trajectory(max_n, dt, t, s);
  std::printf("\n%s  (dt = %g s, %zu samples per edge, record %zu doubles, exact %s)\n", label.c_str(), dt,
              chunk, mon.record_size(), mon.exact() ? "yes" : "no");
  std::printf("  %9s %12s %16s %14s %16s %14s %9s\n", "samples", "path (s)", "step ns/sample", "last-1k ns/s",
              "verdict ns/edge", "offline ns/s", "call/step");
  for (std::size_t n = 1000; n <= max_n; n *= 10) {
    const int reps = n <= 1000 ? 200 : n <= 10000 ? 20 : 3;
    const Result r = run_monitor(mon, t, s, n, chunk, reps);
    // Offline robustness of the whole path: what re-evaluation at a node of depth n costs.
    const lgsst::stl::SignalView view{std::span<const double>(t.data(), n),
                                      std::span<const double>(s.data(), 3 * n), 3};
    double off_best = 1e300, off_value = 0;
    for (int rep = 0; rep < std::max(3, reps / 4); ++rep) {
      const auto o0 = Clock::now();
      off_value = lgsst::stl::robustness(f, view);
      off_best = std::min(off_best, std::chrono::duration<double, std::nano>(Clock::now() - o0).count());
    }
    const bool match = !mon.exact() || r.value == off_value;
    std::printf("  %9zu %12.1f %16.1f %14.1f %16.1f %14.1f %9.0f%s\n", n, t[n - 1], r.ns_per_sample,
                r.ns_last_window, r.ns_verdict, off_best / static_cast<double>(n), off_best / r.ns_per_sample,
                match ? "" : "  MISMATCH with offline");
    if (!match) std::printf("    monitor %.17g, offline %.17g\n", r.value, off_value);
  }
}

/// c timed reach goals F[a,b](dist((x,y),(cx,cy)) <= 0.3): discs on a ring in the [0,6] x [0,7]
/// workspace, windows of 20 s staggered over [0, 150] s.
std::string ring_spec(int c) {
  std::string spec;
  for (int i = 0; i < c; ++i) {
    const double angle = 2.0 * 3.141592653589793 * i / c;
    const double a = 130.0 * i / c;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%sF[%.6g,%.6g](dist((x,y),(%.6g,%.6g)) <= 0.3)", i == 0 ? "" : " & ", a,
                  a + 20.0, 3.0 + 2.5 * std::cos(angle), 3.5 + 3.0 * std::sin(angle));
    spec += buf;
  }
  return spec;
}

void sweep_conjuncts(std::size_t n, std::size_t chunk) {
  const std::vector<std::string> names = {"x", "y", "theta"};
  const double dt = 150.0 / static_cast<double>(n);  // the path spans every window
  std::vector<double> t, s;
  make_trajectory(n, dt, t, s);
  std::printf("monitor cost against the number of conjuncts (%zu samples over 150 s, %zu per edge)\n", n,
              chunk);
  std::printf("  %9s %14s %16s %20s %16s %14s\n", "conjuncts", "record (dbl)", "step ns/sample",
              "ns/sample/conjunct", "verdict ns/edge", "offline ns/s");
  for (int c : {1, 2, 4, 8, 16, 32, 64}) {
    const auto f = lgsst::stl::parse(ring_spec(c), names);
    const lgsst::stl::Monitor mon(f);
    const Result r = run_monitor(mon, t, s, n, chunk, 5);
    const lgsst::stl::SignalView view{t, s, 3};
    double off_best = 1e300, off_value = 0;
    for (int rep = 0; rep < 3; ++rep) {
      const auto o0 = Clock::now();
      off_value = lgsst::stl::robustness(f, view);
      off_best = std::min(off_best, std::chrono::duration<double, std::nano>(Clock::now() - o0).count());
    }
    std::printf("  %9d %14zu %16.1f %20.2f %16.1f %14.1f%s\n", c, mon.record_size(), r.ns_per_sample,
                r.ns_per_sample / c, r.ns_verdict, off_best / static_cast<double>(n),
                r.value == off_value ? "" : "  MISMATCH with offline");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string spec = kExp3, label = "paper experiment 3 (six timed F goals)";
  std::size_t samples = 100000, chunk = 10;
  double dt = 0.05;
  bool conjuncts = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--problem") {
        const std::string path = next();
        const lgsst::io::FileText in = lgsst::io::read_file(path);
        if (!in.error.empty())
          throw std::runtime_error("cannot read '" + lgsst::printable(path) + "': " + in.error);
        spec = nlohmann::json::parse(in.text).at("spec").get<std::string>();
        label = path;
      } else if (a == "--spec") {
        spec = next();
        label = spec;
      } else if (a == "--samples") {
        samples = std::stoul(next());
      } else if (a == "--chunk") {
        chunk = std::max<std::size_t>(1, std::stoul(next()));
      } else if (a == "--conjuncts") {
        conjuncts = true;
      } else if (a == "--step") {
        dt = std::stod(next());
      } else {
        throw std::runtime_error("unknown option '" + a + "'");
      }
    }
    if (samples < 1000) throw std::runtime_error("--samples must be at least 1000");
    if (conjuncts) {
      sweep_conjuncts(samples, chunk);
      return 0;
    }
    bench(label, spec, samples, chunk, dt);
    if (argc == 1) {  // default run: also the same spec with every window active, and other shapes
      bench("experiment 3, dense samples (all windows active over the whole path)", kExp3, samples, chunk,
            150.0 / 100000);
      bench("paper experiment 1 (two unbounded F goals: never decided)",
            "F(dist((x,y),(5,4)) <= 0.3) & F(dist((x,y),(10,4)) <= 0.3)", samples, chunk, dt);
      bench("goals + safety G(!box)",
            "G(!(x >= 2.1 & x <= 2.5 & y >= 0.5 & y <= 2.5)) & F[6,20](dist((x,y),(5,4)) <= 0.3) & "
            "F[20,30](dist((x,y),(4,1)) <= 0.3)",
            samples, chunk, dt);
      bench("U[a,b] operator", "(x >= 0.2 U[5,40] dist((x,y),(5,4)) <= 0.3) & F[0,2](x >= 0)", samples, chunk,
            dt);
    }
  } catch (const std::exception& e) {
    std::cerr << "lgsst-bench-monitor: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
