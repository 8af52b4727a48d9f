#pragma once
// Shared helpers of the [stl] tests: random formula text, random signals, and a brute-force
// robustness oracle written straight from docs/formats.md section 2 (independent of robustness.hpp).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <lgsst/core/random.hpp>
#include <lgsst/stl/ast.hpp>

namespace stltest {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline int pick(lgsst::Rng& rng, int n) {
  return static_cast<int>(rng.uniform_int(0, n - 1));
}
template <class T, std::size_t N>
const T& one_of(lgsst::Rng& rng, const T (&xs)[N]) {
  return xs[static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(N) - 1))];
}

/// Random arithmetic expression over x and y.
inline std::string gen_expr(lgsst::Rng& rng, int depth) {
  static const char* const atoms[] = {"x", "y", "x", "y", "0", "1", "2", "0.5", "1e-1", "3"};
  if (depth <= 0 || rng.bernoulli(0.3)) return one_of(rng, atoms);
  const std::string a = gen_expr(rng, depth - 1);
  switch (pick(rng, 11)) {
    case 0:
      return a + " + " + gen_expr(rng, depth - 1);
    case 1:
      return "(" + a + ") - (" + gen_expr(rng, depth - 1) + ")";
    case 2:
      return "(" + a + ")*" + gen_expr(rng, 0);
    case 3:
      return "(" + a + ") / " + std::string(rng.bernoulli(0.5) ? "2" : "0.25");
    case 4:
      return "-(" + a + ")";
    case 5:
      return "abs(" + a + ")";
    case 6:
      return "sqrt(abs(" + a + "))";
    case 7:
      return "min(" + a + ", " + gen_expr(rng, depth - 1) + ")";
    case 8:
      return "max(" + a + "," + gen_expr(rng, depth - 1) + ")";
    case 9:
      return "dist((" + a + ", y), (1, " + gen_expr(rng, 0) + "))";
    default:
      return "(" + a + ")";
  }
}

inline std::string gen_interval(lgsst::Rng& rng) {
  static const char* const bounds[] = {"0", "0.5", "1", "1.5", "2", "3", "0.25"};
  const int kind = pick(rng, 6);
  if (kind == 0) return "";
  const char* sep = rng.bernoulli(0.5) ? "," : ":";
  std::string a = one_of(rng, bounds), b = one_of(rng, bounds);
  if (std::stod(a) > std::stod(b)) std::swap(a, b);
  if (kind == 1) b = "inf";
  if (kind == 2) b = a;  // [a,a]
  return "[" + a + sep + b + "]";
}

/// An expression that is NaN on part of the plane (sqrt of a negative, 0/0, inf - inf).
inline std::string gen_nan_expr(lgsst::Rng& rng) {
  static const char* const nans[] = {"sqrt(x - 1)", "sqrt(y)",       "x / 0",         "(x - y) / (x - y)",
                                     "y / x",       "x / 0 - y / 0", "sqrt(-abs(x))", "0 * (1 / y)"};
  return one_of(rng, nans);
}

/// A random predicate; with `nan`, half of them compare an expression that is NaN somewhere.
inline std::string gen_pred(lgsst::Rng& rng, bool nan = false) {
  static const char* const cmps[] = {" >= ", " > ", " <= ", " < "};
  if (nan && rng.bernoulli(0.5))
    return rng.bernoulli(0.5) ? gen_nan_expr(rng) + one_of(rng, cmps) + gen_expr(rng, 0)
                              : gen_expr(rng, 1) + one_of(rng, cmps) + gen_nan_expr(rng);
  return gen_expr(rng, 2) + one_of(rng, cmps) + gen_expr(rng, 1);
}

/// Random formula of depth <= depth; temporal operands are non-temporal when `fragment`; with `nan`
/// many predicates are NaN on part of the plane.
inline std::string gen_formula(lgsst::Rng& rng, int depth, bool fragment = false, bool temporal_ok = true,
                               bool nan = false) {
  if (depth <= 0 || rng.bernoulli(0.15)) {
    const int k = pick(rng, 12);
    if (k == 0) return "true";
    if (k == 1) return "false";
    return "(" + gen_pred(rng, nan) + ")";
  }
  static const char* const nots[] = {"!", "not "};
  static const char* const ands[] = {" & ", " && ", " and "};
  static const char* const ors[] = {" | ", " || ", " or "};
  static const char* const imps[] = {" -> ", " implies "};
  static const char* const evs[] = {"F", "eventually"};
  static const char* const als[] = {"G", "always"};
  static const char* const uns[] = {" U", " until"};
  const int k = pick(rng, temporal_ok ? 7 : 4);
  const bool inner_temporal = temporal_ok && !fragment;
  switch (k) {
    case 0:
      return std::string(one_of(rng, nots)) + "(" + gen_formula(rng, depth - 1, fragment, temporal_ok, nan) +
             ")";
    case 1:
      return "(" + gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + one_of(rng, ands) +
             gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + ")";
    case 2:
      return "(" + gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + one_of(rng, ors) +
             gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + ")";
    case 3:
      return "(" + gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + one_of(rng, imps) +
             gen_formula(rng, depth - 1, fragment, temporal_ok, nan) + ")";
    case 4:
      return std::string(one_of(rng, evs)) + gen_interval(rng) + "(" +
             gen_formula(rng, depth - 1, fragment, inner_temporal, nan) + ")";
    case 5:
      return std::string(one_of(rng, als)) + gen_interval(rng) + "(" +
             gen_formula(rng, depth - 1, fragment, inner_temporal, nan) + ")";
    default:
      return "(" + gen_formula(rng, depth - 1, fragment, inner_temporal, nan) + ")" + one_of(rng, uns) +
             gen_interval(rng) + " (" + gen_formula(rng, depth - 1, fragment, inner_temporal, nan) + ")";
  }
}

/// A random signal over (x, y): t_0 = 0, increasing, often on a 0.25 grid (exact window bounds), values
/// often from a small set (ties).
struct Signal {
  std::vector<double> t;
  std::vector<double> v;  // row-major, dim 2
};
inline Signal gen_signal(lgsst::Rng& rng, std::size_t n) {
  Signal s;
  const bool grid = rng.bernoulli(0.6);
  const bool ties = rng.bernoulli(0.5);
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    s.t.push_back(t);
    t += grid ? 0.25 * static_cast<double>(rng.uniform_int(1, 4)) : rng.uniform(0.01, 1.2);
    for (int i = 0; i < 2; ++i)
      s.v.push_back(ties ? static_cast<double>(rng.uniform_int(-1, 2))
                         : std::round(rng.uniform(-3, 3) * 64) / 64);
  }
  return s;
}

/// Brute-force rho(node, k) for all k, straight from docs/formats.md section 2 (O(n^2) F/G, O(n^3) U).
inline std::vector<double> brute(const lgsst::stl::Formula& f, int id, const std::vector<double>& t,
                                 const std::vector<double>& v, std::size_t dim) {
  using lgsst::stl::Kind;
  const auto& n = f.node(id);
  const std::size_t len = t.size();
  std::vector<std::vector<double>> c;
  for (int ch : f.children(id)) c.push_back(brute(f, ch, t, v, dim));
  std::vector<double> out(len);
  for (std::size_t k = 0; k < len; ++k) {
    double r = 0;
    switch (n.kind) {
      case Kind::Number:
        r = n.number;
        break;
      case Kind::Signal:
        r = v[k * dim + n.signal];
        break;
      case Kind::Neg:
        r = -c[0][k];
        break;
      case Kind::Add:
        r = c[0][k] + c[1][k];
        break;
      case Kind::Sub:
        r = c[0][k] - c[1][k];
        break;
      case Kind::Mul:
        r = c[0][k] * c[1][k];
        break;
      case Kind::Div:
        r = c[0][k] / c[1][k];
        break;
      case Kind::Abs:
        r = std::fabs(c[0][k]);
        break;
      case Kind::Sqrt:
        r = std::sqrt(c[0][k]);
        break;
      case Kind::Min:
        r = std::min(c[0][k], c[1][k]);
        break;
      case Kind::Max:
        r = std::max(c[0][k], c[1][k]);
        break;
      case Kind::Dist: {
        const std::size_t m = c.size() / 2;
        double s = 0.0;
        for (std::size_t d = 0; d < m; ++d) s += (c[d][k] - c[m + d][k]) * (c[d][k] - c[m + d][k]);
        r = std::sqrt(s);
        break;
      }
      case Kind::True:
        r = kInf;
        break;
      case Kind::False:
        r = -kInf;
        break;
      case Kind::Ge:
      case Kind::Gt:
        r = c[0][k] - c[1][k];
        if (std::isnan(r)) r = -kInf;  // docs/formats.md section 2: a NaN predicate is -inf
        break;
      case Kind::Le:
      case Kind::Lt:
        r = c[1][k] - c[0][k];
        if (std::isnan(r)) r = -kInf;
        break;
      case Kind::Not:
        r = -c[0][k];
        break;
      case Kind::And:
        r = std::min(c[0][k], c[1][k]);
        break;
      case Kind::Or:
        r = std::max(c[0][k], c[1][k]);
        break;
      case Kind::Implies:
        r = std::max(-c[0][k], c[1][k]);
        break;
      case Kind::Eventually:
      case Kind::Always: {
        const bool ev = n.kind == Kind::Eventually;
        r = ev ? -kInf : kInf;
        for (std::size_t j = k; j < len; ++j) {
          const double d = t[j] - t[k];
          if (d >= n.interval.a && d <= n.interval.b) r = ev ? std::max(r, c[0][j]) : std::min(r, c[0][j]);
        }
        break;
      }
      case Kind::Until: {
        r = -kInf;
        for (std::size_t j = k; j < len; ++j) {
          const double d = t[j] - t[k];
          if (!(d >= n.interval.a && d <= n.interval.b)) continue;
          double m = c[1][j];
          for (std::size_t i = k; i < j; ++i) m = std::min(m, c[0][i]);
          r = std::max(r, m);
        }
        break;
      }
    }
    out[k] = r;
  }
  return out;
}

}  // namespace stltest
