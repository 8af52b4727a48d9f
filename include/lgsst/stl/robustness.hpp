#pragma once
/// \file Offline robustness of a sampled signal, exactly per docs/formats.md section 2.
///
/// Each node is evaluated at every sample in one postorder sweep (one buffer per live subtree, no
/// recursion). Costs per operator, n samples: predicates and Boolean operators O(n); F and G O(n)
/// with a monotone deque over the time window; U[0,inf] O(n) by the backward recursion
/// rho(k) = max(psi_k, min(phi_k, rho(k+1))); any other U[a,b] O(n log n) with a segment tree
/// over (min phi, until-value) pairs, see detail::until_window.

#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/stl/ast.hpp"

namespace lgsst::stl {

/// A sampled signal: times[k] (t_0 = 0, strictly increasing) and values[k * dim + i] = signal i at sample k.
struct SignalView {
  std::span<const double> times;
  std::span<const double> values;
  std::size_t dim = 0;
  /// Number of samples.
  std::size_t size() const noexcept { return times.size(); }
};

namespace detail {

inline constexpr double kPosInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Scalar semantics shared by the offline evaluator and the monitor, so that both give the same bits.
/// min that returns one of its arguments (the first on ties).
inline double dmin(double a, double b) noexcept {
  return b < a ? b : a;
}
/// max that returns one of its arguments (the first on ties).
inline double dmax(double a, double b) noexcept {
  return b > a ? b : a;
}
/// The robustness of a predicate whose comparison gave `r`: r itself, or -inf for NaN (FORMATS.md
/// section 2 as docs/formats.md defines it: a predicate whose value is undefined, e.g. sqrt(x - 5) >= 0
/// left of x = 5 or x/0 >= 1 at x = 0, is violated as badly as possible, so its negation holds as well
/// as possible). Above the predicates no NaN remains, so min/max never see one and the result does not
/// depend on the order of evaluation.
inline double predicate_value(double r) noexcept {
  return r == r ? r : -kPosInf;
}
/// One term of dist(): s + (a - c)^2, summed from s = 0 over the coordinates in order.
inline double dist_term(double s, double a, double c) noexcept {
  const double d = a - c;
  return s + d * d;
}
/// Unary arithmetic and negation.
inline double apply_unary(Kind k, double a) noexcept {
  switch (k) {
    case Kind::Neg:
    case Kind::Not:
      return -a;
    case Kind::Abs:
      return std::fabs(a);
    case Kind::Sqrt:
      return std::sqrt(a);
    default:
      return kNaN;
  }
}
/// Binary arithmetic, comparisons (as robustness) and Boolean operators.
inline double apply_binary(Kind k, double a, double b) noexcept {
  switch (k) {
    case Kind::Add:
      return a + b;
    case Kind::Sub:
      return a - b;
    case Kind::Mul:
      return a * b;
    case Kind::Div:
      return a / b;
    case Kind::Min:
    case Kind::And:
      return dmin(a, b);
    case Kind::Max:
    case Kind::Or:
      return dmax(a, b);
    case Kind::Ge:
    case Kind::Gt:
      return predicate_value(a - b);
    case Kind::Le:
    case Kind::Lt:
      return predicate_value(b - a);
    case Kind::Implies:
      return dmax(-a, b);
    default:
      return kNaN;
  }
}

/// Throws InvalidArgument unless `s` is a well-formed signal for `f`.
inline void validate(const Formula& f, const SignalView& s) {
  if (f.empty() || f.root() < 0) throw InvalidArgument("robustness: the formula is empty");
  const std::size_t n = s.times.size();
  if (n == 0) throw InvalidArgument("robustness: the signal has no samples");
  if (s.dim < f.signal_names().size())
    throw InvalidArgument("robustness: the signal has " + std::to_string(s.dim) +
                          " values per sample but the formula is bound to " +
                          std::to_string(f.signal_names().size()) + " signals");
  if (s.values.size() != n * s.dim)
    throw InvalidArgument("robustness: values has " + std::to_string(s.values.size()) +
                          " entries, expected samples * dim = " + std::to_string(n) + " * " +
                          std::to_string(s.dim));
  if (s.times[0] != 0.0)
    throw InvalidArgument("robustness: the first sample time must be 0, got " + format_number(s.times[0]));
  for (std::size_t k = 1; k < n; ++k) {
    if (!(s.times[k] > s.times[k - 1]) || !std::isfinite(s.times[k]))
      throw InvalidArgument("robustness: sample times must be finite and strictly increasing: t[" +
                            std::to_string(k) + "] = " + format_number(s.times[k]) + " after t[" +
                            std::to_string(k - 1) + "] = " + format_number(s.times[k - 1]));
  }
}

/// out[k] = max (Max) or min of in[j] over j with t_j - t_k in [a, b]; -inf / +inf when empty.
/// Both window ends move right as k grows, so a monotone deque gives O(n).
template <bool Max>
void window_extreme(std::span<const double> t, std::span<const double> in, double a, double b,
                    std::span<double> out) {
  const std::size_t n = t.size();
  std::vector<std::size_t> dq(n);  // indices, values monotone (decreasing for max) from head to tail
  std::size_t head = 0, tail = 0, lo = 0, hi = 0;
  const double empty = Max ? -kPosInf : kPosInf;
  for (std::size_t k = 0; k < n; ++k) {
    while (lo < n && t[lo] - t[k] < a) ++lo;
    while (hi < n && t[hi] - t[k] <= b) {
      const double v = in[hi];
      if constexpr (Max) {
        while (tail > head && !(in[dq[tail - 1]] > v)) --tail;
      } else {
        while (tail > head && !(in[dq[tail - 1]] < v)) --tail;
      }
      dq[tail++] = hi++;
    }
    while (head < tail && dq[head] < lo) ++head;
    out[k] = head < tail ? in[dq[head]] : empty;
  }
}

/// phi U[0,inf] psi by the backward recursion rho(k) = max(psi_k, min(phi_k, rho(k+1))).
inline void until_unbounded(std::span<const double> phi, std::span<const double> psi, std::span<double> out) {
  double next = -kPosInf;
  for (std::size_t k = phi.size(); k-- > 0;) {
    next = dmax(psi[k], dmin(phi[k], next));
    out[k] = next;
  }
}

/// phi U[a,b] psi for any interval.
///
/// rho(k) = max_{j in W(k)} min(psi_j, min_{k<=i<j} phi_i), W(k) = {j : t_j - t_k in [a,b]} = [lo, hi].
/// Splitting the prefix at lo: rho(k) = min( min_{k<=i<lo} phi_i , V(lo, hi) ) with
/// V(l, h) = max_{l<=j<=h} min(psi_j, min_{l<=i<j} phi_i). Segments carry (P = min phi, V) and
/// combine associatively (not commutatively): (P1,V1)+(P2,V2) = (min(P1,P2), max(V1, min(P1,V2))),
/// identity (+inf, -inf), leaf j = (phi_j, psi_j). A segment tree answers both range queries in O(log n).
inline void until_window(std::span<const double> t, std::span<const double> phi, std::span<const double> psi,
                         double a, double b, std::span<double> out) {
  struct PV {
    double p, v;
  };
  auto combine = [](const PV& l, const PV& r) { return PV{dmin(l.p, r.p), dmax(l.v, dmin(l.p, r.v))}; };
  const PV id{kPosInf, -kPosInf};
  const std::size_t n = t.size();
  const std::size_t size = std::bit_ceil(n);
  std::vector<PV> tree(2 * size, id);
  for (std::size_t j = 0; j < n; ++j) tree[size + j] = PV{phi[j], psi[j]};
  for (std::size_t i = size; i-- > 1;) tree[i] = combine(tree[2 * i], tree[2 * i + 1]);
  auto query = [&](std::size_t l, std::size_t r) {  // [l, r)
    PV left = id, right = id;
    for (l += size, r += size; l < r; l >>= 1, r >>= 1) {
      if (l & 1) left = combine(left, tree[l++]);
      if (r & 1) right = combine(tree[--r], right);
    }
    return combine(left, right);
  };
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  for (std::size_t k = 0; k < n; ++k) {
    while (lo < n && t[lo] - t[k] < a) ++lo;
    if (hi < lo) hi = lo;
    while (hi < n && t[hi] - t[k] <= b) ++hi;
    if (lo >= hi) {
      out[k] = -kPosInf;
      continue;
    }
    const double pre = lo > k ? query(k, lo).p : kPosInf;
    out[k] = dmin(pre, query(lo, hi).v);
  }
}

/// rho(node, k) for every sample k (validated signal).
inline std::vector<double> trace_unchecked(const Formula& f, const SignalView& s, int node) {
  const std::size_t n = s.times.size();
  std::vector<std::vector<double>> stack;  // results of finished subtrees, in postorder
  std::vector<std::vector<double>> pool;   // released buffers, reused
  auto fresh = [&] {
    if (pool.empty()) return std::vector<double>(n);
    std::vector<double> v = std::move(pool.back());
    pool.pop_back();
    return v;
  };
  for_each_postorder(
      f, node,
      [&](int id) {
        const Node& nd = f.node(id);
        const std::size_t c = nd.child_count;
        std::vector<double> out = fresh();
        const std::size_t base = stack.size() - c;
        auto arg = [&](std::size_t i) -> const std::vector<double>& { return stack[base + i]; };
        switch (nd.kind) {
          case Kind::Number:
            for (auto& x : out) x = nd.number;
            break;
          case Kind::Signal:
            for (std::size_t k = 0; k < n; ++k) out[k] = s.values[k * s.dim + nd.signal];
            break;
          case Kind::True:
          case Kind::False:
            for (auto& x : out) x = nd.kind == Kind::True ? kPosInf : -kPosInf;
            break;
          case Kind::Neg:
          case Kind::Abs:
          case Kind::Sqrt:
          case Kind::Not:
            for (std::size_t k = 0; k < n; ++k) out[k] = apply_unary(nd.kind, arg(0)[k]);
            break;
          case Kind::Dist: {
            const std::size_t m = c / 2;
            for (std::size_t k = 0; k < n; ++k) {
              double acc = 0.0;
              for (std::size_t d = 0; d < m; ++d) acc = dist_term(acc, arg(d)[k], arg(m + d)[k]);
              out[k] = std::sqrt(acc);
            }
            break;
          }
          case Kind::Eventually:
            window_extreme<true>(s.times, arg(0), nd.interval.a, nd.interval.b, out);
            break;
          case Kind::Always:
            window_extreme<false>(s.times, arg(0), nd.interval.a, nd.interval.b, out);
            break;
          case Kind::Until:
            if (nd.interval.is_default()) {
              until_unbounded(arg(0), arg(1), out);
            } else {
              until_window(s.times, arg(0), arg(1), nd.interval.a, nd.interval.b, out);
            }
            break;
          default:  // binary arithmetic, comparisons, & | ->
            for (std::size_t k = 0; k < n; ++k) out[k] = apply_binary(nd.kind, arg(0)[k], arg(1)[k]);
            break;
        }
        for (std::size_t i = 0; i < c; ++i) pool.push_back(std::move(stack[base + i]));
        stack.resize(base);
        stack.push_back(std::move(out));
      },
      [](int) { return true; });
  return std::move(stack.back());
}

}  // namespace detail

/// rho(node, k) at every sample k (node = any node id; an expression node gives its values).
inline std::vector<double> robustness_trace(const Formula& f, const SignalView& s, int node) {
  detail::validate(f, s);
  (void)f.node(node);  // throws for a bad id
  return detail::trace_unchecked(f, s, node);
}

/// rho(phi, k) at every sample k (docs/formats.md section 2); throws InvalidArgument for a bad signal.
inline std::vector<double> robustness_trace(const Formula& f, const SignalView& s) {
  detail::validate(f, s);
  return detail::trace_unchecked(f, s, f.root());
}

/// rho(phi, 0): the robustness of the signal; satisfied iff >= 0.
inline double robustness(const Formula& f, const SignalView& s) {
  return robustness_trace(f, s).front();
}

}  // namespace lgsst::stl
