#pragma once
// Shared helpers of the planner and model tests, written independently of the library: where the
// example problems are, the goals of the paper's experiments with a hand-written evaluator of the
// paper's fragment, independent integrators of the Ackermann car (RK4) and the unicycle (exact arcs),
// and the closed form of one saturated double-integrator axis.

#include <Eigen/Core>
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

// Independent Ackermann RK4 (not the library's integrator).
inline Eigen::Vector3d car_derivative(const Eigen::Vector3d& x, const Eigen::Vector2d& u, double wheelbase) {
  return Eigen::Vector3d(u[0] * std::cos(x[2]), u[0] * std::sin(x[2]), u[0] * std::tan(u[1]) / wheelbase);
}

inline std::vector<Eigen::Vector3d> reintegrate(const Eigen::Vector3d& start,
                                                const std::vector<Eigen::Vector2d>& controls,
                                                const std::vector<int>& steps, double h, double wheelbase) {
  std::vector<Eigen::Vector3d> out{start};
  Eigen::Vector3d x = start;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    for (int s = 0; s < steps[i]; ++s) {
      const auto& u = controls[i];
      const Eigen::Vector3d k1 = car_derivative(x, u, wheelbase);
      const Eigen::Vector3d k2 = car_derivative(x + 0.5 * h * k1, u, wheelbase);
      const Eigen::Vector3d k3 = car_derivative(x + 0.5 * h * k2, u, wheelbase);
      const Eigen::Vector3d k4 = car_derivative(x + h * k3, u, wheelbase);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      x[2] = std::remainder(x[2], 2 * M_PI);
      out.push_back(x);
    }
  }
  return out;
}

// Independent unicycle: each step an exact circular arc (a straight line when the turn rate is 0).
inline std::vector<Eigen::Vector3d> unicycle_arcs(const Eigen::Vector3d& start,
                                                  const std::vector<Eigen::Vector2d>& u,
                                                  const std::vector<int>& steps, double h) {
  std::vector<Eigen::Vector3d> out{start};
  Eigen::Vector3d x = start;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (int s = 0; s < steps[i]; ++s) {
      const double v = u[i][0], w = u[i][1];
      if (std::abs(w) < 1e-9) {
        x[0] += v * h * std::cos(x[2]);
        x[1] += v * h * std::sin(x[2]);
      } else {
        x[0] += v / w * (std::sin(x[2] + w * h) - std::sin(x[2]));
        x[1] -= v / w * (std::cos(x[2] + w * h) - std::cos(x[2]));
        x[2] = std::remainder(x[2] + w * h, 2 * M_PI);
      }
      out.push_back(x);
    }
  return out;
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

/// The double integrator's samples of a control sequence by the closed form of every edge (saturated_axis),
/// evaluated at each step's time.
template <class State, class Control>
std::vector<State> closed_form(const State& start, const std::vector<Control>& controls,
                               const std::vector<int>& steps, double h, std::array<double, 2> v) {
  std::vector<State> out{start};
  State x0 = start;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    for (int s = 1; s <= steps[i]; ++s) {
      const double T = s * h;
      const auto ax = plantest::saturated_axis(x0[0], x0[2], controls[i][0], T, v[0], v[1]);
      const auto ay = plantest::saturated_axis(x0[1], x0[3], controls[i][1], T, v[0], v[1]);
      out.emplace_back(ax[0], ay[0], ax[1], ay[1]);
    }
    x0 = out.back();
  }
  return out;
}

}  // namespace plantest
