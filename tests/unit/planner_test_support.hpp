#pragma once
// Shared helpers of the planner and model tests, written independently of the library: where the
// example problems are, the goals of the paper's experiments with a hand-written evaluator of the
// paper's fragment, and the closed form of one saturated double-integrator axis.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace plantest {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Path of examples/problems/NAME.json in the source tree.
inline std::string problem_path(const std::string& name) {
  return std::string(LGSST_SOURCE_DIR) + "/examples/problems/" + name + ".json";
}

/// A goal F[a,b](dist((x,y),(cx,cy)) <= r).
struct DiscGoal {
  double cx, cy, r, a, b;
};

/// The goals of the paper's experiment `name` ("paper-exp1", "paper-exp2", "paper-exp3"; a "-di"
/// suffix, the double-integrator variants, has the same goals).
inline std::vector<DiscGoal> paper_goals(std::string name) {
  if (name.size() > 3 && name.compare(name.size() - 3, 3, "-di") == 0) name.resize(name.size() - 3);
  if (name == "paper-exp1") return {{5, 4, 0.3, 0, kInf}, {10, 4, 0.3, 0, kInf}};
  if (name == "paper-exp2")
    return {{0.5, 4, 0.3, 0, 3}, {5, 4, 0.3, 6, 20}, {10, 4, 0.3, 20, 40}, {10, 1, 0.3, 35, 65}};
  return {{0.5, 4, 0.3, 0, 2}, {5, 4, 0.3, 6, 20},        {4, 1, 0.3, 20, 30},
          {1, 1, 0.3, 25, 90}, {1.25, 3.5, 0.3, 30, 120}, {4, 6, 0.3, 35, 150}};
}

/// The paper's fragment evaluated by hand: min over goals of max over in-window samples of
/// r - |p - c|; `x[k][0], x[k][1]` is the position at t[k].
template <class States>
double fragment_robustness(const std::vector<DiscGoal>& goals, const std::vector<double>& t,
                           const States& x) {
  double rho = kInf;
  for (const auto& g : goals) {
    double best = -kInf;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= g.a && t[k] <= g.b) best = std::max(best, g.r - std::hypot(x[k][0] - g.cx, x[k][1] - g.cy));
    rho = std::min(rho, best);
  }
  return rho;
}

/// Closed form of one saturated axis after T seconds from (p0, v0) under a constant a, v in [lo, hi]
/// (docs/formats.md section 3): v(t) = v0 + a t until the bound a pushes towards is reached at
/// t* = (bound - v0) / a (0 if v0 is already there), then v = bound. Returns {p, v}.
inline std::array<double, 2> saturated_axis(double p0, double v0, double a, double T, double lo, double hi) {
  if (a == 0.0) return {p0 + v0 * T, v0};
  const double bound = a > 0 ? hi : lo;
  const double ts = std::max(0.0, (bound - v0) / a);
  if (T <= ts) return {p0 + v0 * T + 0.5 * a * T * T, v0 + a * T};
  return {p0 + v0 * ts + 0.5 * a * ts * ts + bound * (T - ts), bound};
}

}  // namespace plantest
