#pragma once
/// \file Incremental STL monitor for tree search: the paper's rho-bar (Sec. "Satisfy the Temporal
/// constraints"), made exact on the fragment the planner uses, sound everywhere.
///
/// Design
/// ------
/// * The planner keeps one fixed-size record (record_size() doubles) per tree node in a flat arena.
///   A child's record is a copy of its parent's, then step() once per new sample of the edge, so
///   the cost per sample does not depend on the path length. Layout: [0] number of samples,
///   [1] time of the last sample, then one or two slots per "leaf" (below).
/// * The formula is split at its top: the Boolean skeleton (! & | -> true false) above the first
///   temporal operator or predicate. Each skeleton leaf is
///     - a predicate: rho at sample 0, computed by the first step() and stored (1 slot);
///     - F[a,b] phi / G[a,b] phi with phi free of temporal operators ("exact leaf"): only rho at
///       sample 0 matters, i.e. the running max (min) of phi over the samples with t in [a,b] (1 slot);
///     - phi U[a,b] psi with phi, psi free of temporal operators (exact leaf): running
///       V = max over j with t_j in [a,b] of min(psi_j, P_j), P_j = min_{i<j} phi_i (2 slots: V, P);
///     - F[a,b] G phi and G[a,b] F phi, the inner window [0, inf] and phi free of temporal operators
///       ("to the end" leaf: settle in R, patrol to the end): G phi at t_i is phi's min over the
///       samples from t_i to the last, so a new sample at t lowers every candidate's G to at most
///       phi(t), and is itself the candidate with exactly phi(t). Hence V = phi at the last sample
///       while t is in [a,b], then V = min(V, phi) per later sample (max for G F); -inf (+inf) until
///       the first sample in [a,b] (1 slot). Guarded, F[a,b](A & G phi), G[a,b](A | F phi) and
///       G[a,b](A -> F phi) with A free of temporal operators: a new sample maps every earlier
///       candidate by min(., phi) (max under G), which commutes with the guard's min (max), so in
///       [a,b] V = max(min(V, phi), min(A, phi)) (G: min(max(V, phi), max(+-A, phi))), after b
///       only the first term. Its star is star until t_last >= b: before, a later sample may still
///       set V to any value, and taking V (phi now) would charge the cost for every node away from
///       R long before the trajectory has to settle there (measured: plain SST-STL solved 95
///       instead of 127 of 180 patrols to the end, docs/benchmarks.md);
///     - anything else (a temporal operator with temporal operands): "inexact leaf", no slot; its
///       value is only known to lie in [-inf, +inf] and its star is NaN. Making it exact needs the
///       samples of a whole window per record (records would grow with the horizon), which we do not
///       do; the Boolean skeleton still propagates the exact leaves' bounds, so e.g.
///       `F[0,5](p) & G(q -> F[0,2] r)` keeps hi <= hi(F[0,5] p). exact() is false for such formulas.
///   Every leaf program (predicate arithmetic, Boolean operators of the operand) is compiled into a
///   flat postorder stack program (no virtual calls, no recursion per sample); dist((x,y),(cx,cy))
///   and comparisons against a constant are fused instructions.
/// * step() skips a leaf whose window is not active: F/G while t < a, and every leaf once decided
///   (t_last >= b, or F's max is +inf, G's min -inf, U's P <= V). U evaluates phi before its window
///   (its prefix-min matters) and psi only inside it.
/// * verdict() runs the skeleton (O(formula size)) with four numbers per operand:
///     value = offline robustness of the samples so far (docs/formats.md section 2, windows cut at the
///             last sample): bit-for-bit the same operations as robustness();
///     [lo, hi] = sound bounds on the offline value of every extension (new samples at later times),
///             including no extension: F leaf [M, +inf] (M if decided), G leaf [-inf, m], U leaf
///             [V, max(V, P)], F G leaf [-inf, +inf] until t_last >= b, then [-inf, V] (G F the
///             mirror); ! & | -> by interval arithmetic. lo == hi means decided.
///     star  = the paper's rho-bar: a temporal leaf whose window has not been reached (t_last < a) is
///             star (NaN) instead of its -inf/+inf value, a to-the-end leaf until t_last >= b; & | -> skip
///             star operands (all star = star), ! of star is star; predicates of the skeleton are evaluated
///             at sample 0.
///   For a formula outside the exact fragment value is NaN unless lo == hi (then value = lo).
///   An empty record (no sample yet) has value NaN, [-inf, +inf], star NaN.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/stl/ast.hpp"
#include "lgsst/stl/robustness.hpp"

namespace lgsst::stl {

/// What the monitor knows about a (partial) trajectory; see the comment at the top of monitor.hpp.
struct Verdict {
  double value;  ///< offline robustness of the samples so far (NaN when not exact and not decided)
  double lo;     ///< lower bound on the robustness of every extension
  double hi;     ///< upper bound on the robustness of every extension
  double star;   ///< paper's rho-bar; NaN = star (nothing known yet)
  bool exact;    ///< formula in the exact fragment
  /// No extension can change the value.
  bool decided() const { return lo == hi; }
  /// No extension can satisfy the formula (the upper bound is below 0).
  bool hopeless() const { return hi < 0; }
};

namespace detail {

/// Instructions of the flat stack programs the monitor runs per sample.
enum class Op : std::uint8_t {
  Sig,    ///< push state[i0]
  Const,  ///< push c0
  Neg,    ///< also !
  Abs,
  Sqrt,
  Add,
  Sub,  ///< a - b
  Mul,
  Div,
  Min,      ///< also &
  Max,      ///< also |
  Implies,  ///< max(-a, b)
  Cmp,      ///< a - b as a predicate (>= and >): NaN becomes -inf (predicate_value)
  RCmp,     ///< b - a as a predicate (<= and <)
  SubC,     ///< top - c0 as a predicate (e >= c)
  RSubC,    ///< c0 - top as a predicate (e <= c)
  Dist,     ///< pop 2n, push dist
  Dist2SC,  ///< push dist((state[i0], state[i1]), (c0, c1))
};

struct Instr {
  Op op = Op::Const;
  std::uint32_t n = 0;
  std::size_t i0 = 0, i1 = 0;
  double c0 = 0.0, c1 = 0.0;
};

/// Run a program on one state; `st` must hold the program's stack need.
inline double run_program(const Instr* p, const Instr* end, const double* x, double* st) noexcept {
  double* sp = st;
  for (; p != end; ++p) {
    switch (p->op) {
      case Op::Sig:
        *sp++ = x[p->i0];
        break;
      case Op::Const:
        *sp++ = p->c0;
        break;
      case Op::Neg:
        sp[-1] = -sp[-1];
        break;
      case Op::Abs:
        sp[-1] = std::fabs(sp[-1]);
        break;
      case Op::Sqrt:
        sp[-1] = std::sqrt(sp[-1]);
        break;
      case Op::Add:
        --sp;
        sp[-1] = sp[-1] + sp[0];
        break;
      case Op::Sub:
        --sp;
        sp[-1] = sp[-1] - sp[0];
        break;
      case Op::Mul:
        --sp;
        sp[-1] = sp[-1] * sp[0];
        break;
      case Op::Div:
        --sp;
        sp[-1] = sp[-1] / sp[0];
        break;
      case Op::Min:
        --sp;
        sp[-1] = dmin(sp[-1], sp[0]);
        break;
      case Op::Max:
        --sp;
        sp[-1] = dmax(sp[-1], sp[0]);
        break;
      case Op::Implies:
        --sp;
        sp[-1] = dmax(-sp[-1], sp[0]);
        break;
      case Op::Cmp:
        --sp;
        sp[-1] = predicate_value(sp[-1] - sp[0]);
        break;
      case Op::RCmp:
        --sp;
        sp[-1] = predicate_value(sp[0] - sp[-1]);
        break;
      case Op::SubC:
        sp[-1] = predicate_value(sp[-1] - p->c0);
        break;
      case Op::RSubC:
        sp[-1] = predicate_value(p->c0 - sp[-1]);
        break;
      case Op::Dist: {
        const std::size_t m = p->n;
        double* base = sp - 2 * m;
        double acc = 0.0;
        for (std::size_t d = 0; d < m; ++d) acc = dist_term(acc, base[d], base[m + d]);
        base[0] = std::sqrt(acc);
        sp = base + 1;
        break;
      }
      case Op::Dist2SC:
        *sp++ = std::sqrt(dist_term(dist_term(0.0, x[p->i0], p->c0), x[p->i1], p->c1));
        break;
    }
  }
  return sp[-1];
}

/// A skeleton leaf that is a temporal operator.
struct Leaf {
  Kind kind = Kind::Eventually;
  double a = 0.0, b = 0.0;
  std::uint32_t slot = 0;        ///< F/G: running max/min; U: V at slot, P at slot + 1
  std::uint32_t p0 = 0, p1 = 0;  ///< program of phi (F, G: the operand; U: the left operand)
  std::uint32_t q0 = 0, q1 = 0;  ///< U: program of psi; a guarded to-the-end leaf: program of A
  /// F[a,b] G phi / G[a,b] F phi (inner window [0, inf]): p0, p1 are phi's program (file comment).
  bool to_end = false;
  /// How a to-the-end leaf's guard A combines with its inner operator: And (F[a,b](A & G phi)), Or
  /// (G[a,b](A | F phi)), Implies (G[a,b](A -> F phi)); True for no guard.
  Kind guard = Kind::True;
};

/// A to-the-end leaf found by to_end_leaf: phi, and the guard A and how it combines (Kind::True: none).
struct ToEnd {
  int phi = -1, guard = -1;
  Kind combine = Kind::True;
};

/// Whether the temporal node `id` is a "to the end" leaf (file comment): F[a,b] G phi or G[a,b] F phi,
/// the inner window [0, inf] and phi free of temporal operators, or guarded, F[a,b](A & G phi) and
/// G[a,b](A | F phi), G[a,b](A -> F phi) with A free of temporal operators too. phi = -1 for none.
inline ToEnd to_end_leaf(const Formula& f, int id) {
  const Node& n = f.node(id);
  if (n.kind != Kind::Eventually && n.kind != Kind::Always) return {};
  const Kind other = n.kind == Kind::Eventually ? Kind::Always : Kind::Eventually;
  auto inner = [&](int v) {  // v's phi when v is the other operator over [0, inf] of phi
    const Node& m = f.node(v);
    if (m.kind != other || !m.interval.is_default()) return -1;
    return f.has_temporal(f.child(v, 0)) ? -1 : f.child(v, 0);
  };
  const int body = f.child(id, 0);
  if (const int phi = inner(body); phi >= 0) return {phi, -1, Kind::True};
  // A new sample updates every earlier candidate by the same monotone map (min with phi for G, max
  // for F), which commutes with the guard's min (And, under F) or max (Or, Implies, under G).
  const Kind c = f.node(body).kind;
  const bool fits = n.kind == Kind::Eventually ? c == Kind::And : (c == Kind::Or || c == Kind::Implies);
  if (!fits) return {};
  const int l = f.child(body, 0), r = f.child(body, 1);
  if (const int phi = inner(r); phi >= 0 && !f.has_temporal(l)) return {phi, l, c};
  if (c == Kind::Implies) return {};  // (F phi) -> A is a min of -phi: no such map
  if (const int phi = inner(l); phi >= 0 && !f.has_temporal(r)) return {phi, r, c};
  return {};
}

/// A skeleton predicate (value at sample 0).
struct Pred {
  std::uint32_t slot = 0, p0 = 0, p1 = 0;
};

/// One step of the verdict program over the Boolean skeleton.
struct VOp {
  enum Type : std::uint8_t { LeafExact, LeafInexact, Predicate, Constant, Not, And, Or, Implies };
  Type type = Constant;
  std::uint32_t index = 0;  ///< LeafExact: leaves_ index; Predicate: preds_ index
  double c = 0.0;           ///< Constant: +inf / -inf
};

/// Value, bounds and star of one skeleton operand.
struct Quad {
  double v, lo, hi, star;
};

inline double star_min(double a, double b) noexcept {
  return std::isnan(a) ? b : std::isnan(b) ? a : dmin(a, b);
}
inline double star_max(double a, double b) noexcept {
  return std::isnan(a) ? b : std::isnan(b) ? a : dmax(a, b);
}

/// Scratch of `need` doubles: on the C++ stack when small, else one growing buffer per thread.
template <class T, std::size_t Local>
struct Scratch {
  T local[Local];
  T* ptr;
  explicit Scratch(std::size_t need) {
    if (need <= Local) {
      ptr = local;
    } else {
      static thread_local std::vector<T> big;
      if (big.size() < need) big.resize(need);
      ptr = big.data();
    }
  }
};

}  // namespace detail

namespace detail {

/// dist((x_i, x_j), (c0, c1)) with signals and numbers: compiled into one instruction (Dist2SC).
inline bool fused_dist(const Formula& f, int v) {
  const Node& n = f.node(v);
  if (n.kind != Kind::Dist || n.child_count != 4) return false;
  const auto k = f.children(v);
  return f.node(k[0]).kind == Kind::Signal && f.node(k[1]).kind == Kind::Signal &&
         f.node(k[2]).kind == Kind::Number && f.node(k[3]).kind == Kind::Number;
}

/// Appends to `code` the instruction of the non-temporal node `v`, whose operands are already
/// compiled (postorder); returns the change of the stack depth. A comparison with a constant is
/// folded into the constant's instruction instead (nothing appended).
inline int append_instruction(const Formula& f, int v, std::vector<Instr>& code) {
  const Node& n = f.node(v);
  Instr in;
  auto push = [&](const Instr& i, int delta) {
    code.push_back(i);
    return delta;
  };
  switch (n.kind) {
    case Kind::Number:
      in.op = Op::Const;
      in.c0 = n.number;
      return push(in, 1);
    case Kind::True:
      in.op = Op::Const;
      in.c0 = kPosInf;
      return push(in, 1);
    case Kind::False:
      in.op = Op::Const;
      in.c0 = -kPosInf;
      return push(in, 1);
    case Kind::Signal:
      in.op = Op::Sig;
      in.i0 = n.signal;
      return push(in, 1);
    case Kind::Neg:
    case Kind::Not:
      in.op = Op::Neg;
      return push(in, 0);
    case Kind::Abs:
      in.op = Op::Abs;
      return push(in, 0);
    case Kind::Sqrt:
      in.op = Op::Sqrt;
      return push(in, 0);
    case Kind::Dist:
      if (fused_dist(f, v)) {
        const auto k = f.children(v);
        in.op = Op::Dist2SC;
        in.i0 = f.node(k[0]).signal;
        in.i1 = f.node(k[1]).signal;
        in.c0 = f.node(k[2]).number;
        in.c1 = f.node(k[3]).number;
        return push(in, 1);
      }
      in.op = Op::Dist;
      in.n = n.child_count / 2;
      return push(in, 1 - static_cast<int>(n.child_count));
    case Kind::Ge:
    case Kind::Gt:
    case Kind::Le:
    case Kind::Lt: {
      const bool ge = n.kind == Kind::Ge || n.kind == Kind::Gt;
      if (code.back().op == Op::Const && f.node(f.child(v, 1)).kind == Kind::Number) {
        // e >= c / e <= c: fold the constant into the comparison (same arithmetic).
        code.back().op = ge ? Op::SubC : Op::RSubC;
        return -1;
      }
      in.op = ge ? Op::Cmp : Op::RCmp;
      return push(in, -1);
    }
    default:
      in.op = n.kind == Kind::Add                            ? Op::Add
              : n.kind == Kind::Sub                          ? Op::Sub
              : n.kind == Kind::Mul                          ? Op::Mul
              : n.kind == Kind::Div                          ? Op::Div
              : (n.kind == Kind::Min || n.kind == Kind::And) ? Op::Min
              : (n.kind == Kind::Max || n.kind == Kind::Or)  ? Op::Max
                                                             : Op::Implies;
      return push(in, -1);
  }
}

}  // namespace detail

/// Incremental robustness monitor; immutable after construction, so one instance may serve many
/// threads (each with its own records).
class Monitor {
 public:
  /// Compile `f` (the Monitor keeps no reference to it).
  explicit Monitor(const Formula& f) : dim_(f.signal_names().size()) {
    if (f.empty() || f.root() < 0) throw InvalidArgument("Monitor: the formula is empty");
    std::uint32_t next_slot = 2;
    std::size_t vdepth = 0;
    for_each_postorder(
        f, f.root(),
        [&](int id) {
          const Node& n = f.node(id);
          detail::VOp op;
          switch (n.kind) {
            case Kind::True:
            case Kind::False:
              op.type = detail::VOp::Constant;
              op.c = n.kind == Kind::True ? detail::kPosInf : -detail::kPosInf;
              ++vdepth;
              break;
            case Kind::Not:
              op.type = detail::VOp::Not;
              break;
            case Kind::And:
            case Kind::Or:
            case Kind::Implies:
              op.type = n.kind == Kind::And  ? detail::VOp::And
                        : n.kind == Kind::Or ? detail::VOp::Or
                                             : detail::VOp::Implies;
              --vdepth;
              break;
            case Kind::Eventually:
            case Kind::Always:
            case Kind::Until: {
              ++vdepth;
              bool nested = false;
              for (int c : f.children(id)) nested = nested || f.has_temporal(c);
              const detail::ToEnd to_end = nested ? detail::to_end_leaf(f, id) : detail::ToEnd{};
              if (nested && to_end.phi < 0) {
                exact_ = false;
                op.type = detail::VOp::LeafInexact;
                break;
              }
              detail::Leaf leaf;
              leaf.kind = n.kind;
              leaf.a = n.interval.a;
              leaf.b = n.interval.b;
              leaf.slot = next_slot;
              next_slot += n.kind == Kind::Until ? 2 : 1;
              leaf.to_end = to_end.phi >= 0;
              leaf.p0 = static_cast<std::uint32_t>(code_.size());
              compile(f, leaf.to_end ? to_end.phi : f.child(id, 0));
              leaf.p1 = static_cast<std::uint32_t>(code_.size());
              if (to_end.guard >= 0) {
                leaf.guard = to_end.combine;
                leaf.q0 = leaf.p1;
                compile(f, to_end.guard);
                leaf.q1 = static_cast<std::uint32_t>(code_.size());
              }
              if (n.kind == Kind::Until) {
                leaf.q0 = leaf.p1;
                compile(f, f.child(id, 1));
                leaf.q1 = static_cast<std::uint32_t>(code_.size());
              }
              op.type = detail::VOp::LeafExact;
              op.index = static_cast<std::uint32_t>(leaves_.size());
              leaves_.push_back(leaf);
              break;
            }
            default: {  // a comparison of the skeleton
              ++vdepth;
              detail::Pred p;
              p.slot = next_slot++;
              p.p0 = static_cast<std::uint32_t>(code_.size());
              compile(f, id);
              p.p1 = static_cast<std::uint32_t>(code_.size());
              op.type = detail::VOp::Predicate;
              op.index = static_cast<std::uint32_t>(preds_.size());
              preds_.push_back(p);
              break;
            }
          }
          verdict_stack_ = std::max(verdict_stack_, vdepth);
          vops_.push_back(op);
        },
        [&](int id) { return is_boolean(f.node(id).kind); });
    record_size_ = next_slot;
  }

  /// Doubles per record.
  std::size_t record_size() const noexcept { return record_size_; }
  /// Number of state values step() reads (the formula's signal count).
  std::size_t dim() const noexcept { return dim_; }
  /// Formula in the exact fragment (temporal operators with non-temporal operands, and the "to the
  /// end" leaves F[a,b] G phi, G[a,b] F phi, also guarded: file comment).
  bool exact() const noexcept { return exact_; }
  /// Samples stepped into `rec`.
  static std::size_t samples(const double* rec) noexcept { return static_cast<std::size_t>(rec[0]); }
  /// Time of the last sample in `rec` (-inf when empty).
  static double last_time(const double* rec) noexcept { return rec[1]; }

  /// Record of the empty trajectory.
  void reset(double* rec) const noexcept {
    rec[0] = 0.0;
    rec[1] = -detail::kPosInf;
    for (const auto& l : leaves_) {
      if (l.kind == Kind::Eventually) rec[l.slot] = -detail::kPosInf;
      if (l.kind == Kind::Always) rec[l.slot] = detail::kPosInf;
      if (l.kind == Kind::Until) {
        rec[l.slot] = -detail::kPosInf;     // V
        rec[l.slot + 1] = detail::kPosInf;  // P
      }
    }
    for (const auto& p : preds_) rec[p.slot] = detail::kNaN;
  }

  /// Append the sample (t, state) in place: t = 0 for the first sample, then strictly increasing.
  /// `state` holds dim() values. No allocation (for formulas with small predicates), no string work.
  void step(double* rec, double t, const double* state) const {
    const bool first = rec[0] == 0.0;
    if (first ? t != 0.0 : !(t > rec[1])) bad_time(rec, t);
    detail::Scratch<double, 64> stack(stack_need_);
    double* st = stack.ptr;
    const detail::Instr* code = code_.data();
    if (first)
      for (const auto& p : preds_) rec[p.slot] = detail::run_program(code + p.p0, code + p.p1, state, st);
    rec[0] += 1.0;
    rec[1] = t;
    // Offsets are t_j - t_0 = t_j (t_0 = 0), the very comparisons robustness() makes.
    for (const auto& l : leaves_) {
      double* s = rec + l.slot;
      if (l.to_end) {  // F[a,b] G phi (G[a,b] F phi): phi itself in [a,b], then min (max) with it
        // After b a min (max) only lowers (raises) V: at -inf (+inf) no later sample changes it.
        const double fixed = l.kind == Kind::Eventually ? -detail::kPosInf : detail::kPosInf;
        if (t < l.a || (t > l.b && s[0] == fixed)) continue;
        const double phi = detail::run_program(code + l.p0, code + l.p1, state, st);
        if (t <= l.b && l.guard == Kind::True) {
          s[0] = phi;  // max(min(V, phi), phi): the new candidate is the largest (the smallest for G F)
          continue;
        }
        const bool ev = l.kind == Kind::Eventually;
        const double kept = ev ? detail::dmin(s[0], phi) : detail::dmax(s[0], phi);  // earlier candidates
        if (t > l.b) {
          s[0] = kept;
          continue;
        }
        // The new candidate, A combined with phi itself, joins them.
        const double g = detail::run_program(code + l.q0, code + l.q1, state, st);
        const double own = l.guard == Kind::And  ? detail::dmin(g, phi)
                           : l.guard == Kind::Or ? detail::dmax(g, phi)
                                                 : detail::dmax(-g, phi);
        s[0] = ev ? detail::dmax(kept, own) : detail::dmin(kept, own);
        continue;
      }
      switch (l.kind) {
        case Kind::Eventually:
          if (t < l.a || t > l.b || s[0] == detail::kPosInf) break;
          s[0] = detail::dmax(s[0], detail::run_program(code + l.p0, code + l.p1, state, st));
          break;
        case Kind::Always:
          if (t < l.a || t > l.b || s[0] == -detail::kPosInf) break;
          s[0] = detail::dmin(s[0], detail::run_program(code + l.p0, code + l.p1, state, st));
          break;
        default: {  // Until: s[0] = V, s[1] = P (min of phi over the samples before this one)
          if (t > l.b || s[1] <= s[0] || s[0] == detail::kPosInf) break;
          if (t >= l.a)
            s[0] = detail::dmax(s[0],
                                detail::dmin(detail::run_program(code + l.q0, code + l.q1, state, st), s[1]));
          if (s[1] <= s[0]) break;  // decided: no later term can exceed V
          s[1] = detail::dmin(s[1], detail::run_program(code + l.p0, code + l.p1, state, st));
          break;
        }
      }
    }
  }

  /// Value, bounds and star of the samples stepped into `rec` (O(formula size)).
  Verdict verdict(const double* rec) const noexcept {
    constexpr double inf = detail::kPosInf;
    const double nan = detail::kNaN;
    if (rec[0] == 0.0) return {nan, -inf, inf, nan, exact_};
    const double tl = rec[1];
    detail::Scratch<detail::Quad, 32> scratch(verdict_stack_);
    detail::Quad* sp = scratch.ptr;
    for (const auto& op : vops_) {
      switch (op.type) {
        case detail::VOp::Constant:
          *sp++ = {op.c, op.c, op.c, op.c};
          break;
        case detail::VOp::Predicate: {
          const double v = rec[preds_[op.index].slot];
          *sp++ = {v, v, v, v};
          break;
        }
        case detail::VOp::LeafInexact:
          *sp++ = {nan, -inf, inf, nan};
          break;
        case detail::VOp::LeafExact: {
          const auto& l = leaves_[op.index];
          const double* s = rec + l.slot;
          const double v = s[0];
          const double star = tl < l.a ? nan : v;
          if (l.to_end) {  // later samples in [a,b] may give any value; after b they only lower (raise)
            const bool done = tl >= l.b;
            const double end_star = done ? v : nan;  // star until b (file comment)
            if (l.kind == Kind::Eventually)
              *sp++ = {v, -inf, done ? v : inf, end_star};
            else
              *sp++ = {v, done ? v : -inf, inf, end_star};
          } else if (l.kind == Kind::Eventually) {
            const bool done = tl >= l.b || v == inf;
            *sp++ = {v, v, done ? v : inf, star};
          } else if (l.kind == Kind::Always) {
            const bool done = tl >= l.b || v == -inf;
            *sp++ = {v, done ? v : -inf, v, star};
          } else {
            const bool done = tl >= l.b || s[1] <= v || v == inf;
            *sp++ = {v, v, done ? v : detail::dmax(v, s[1]), star};
          }
          break;
        }
        case detail::VOp::Not: {
          detail::Quad& q = sp[-1];
          q = {-q.v, -q.hi, -q.lo, -q.star};
          break;
        }
        case detail::VOp::And: {
          --sp;
          const detail::Quad a = sp[-1], b = sp[0];
          sp[-1] = {detail::dmin(a.v, b.v), detail::dmin(a.lo, b.lo), detail::dmin(a.hi, b.hi),
                    detail::star_min(a.star, b.star)};
          break;
        }
        case detail::VOp::Or: {
          --sp;
          const detail::Quad a = sp[-1], b = sp[0];
          sp[-1] = {detail::dmax(a.v, b.v), detail::dmax(a.lo, b.lo), detail::dmax(a.hi, b.hi),
                    detail::star_max(a.star, b.star)};
          break;
        }
        case detail::VOp::Implies: {  // a -> b = max(-a, b)
          --sp;
          const detail::Quad a = sp[-1], b = sp[0];
          sp[-1] = {detail::dmax(-a.v, b.v), detail::dmax(-a.hi, b.lo), detail::dmax(-a.lo, b.hi),
                    detail::star_max(-a.star, b.star)};
          break;
        }
      }
    }
    const detail::Quad r = sp[-1];
    double value = exact_ ? r.v : nan;
    if (!exact_ && r.lo == r.hi) value = r.lo;
    return {value, r.lo, r.hi, r.star, exact_};
  }

 private:
  [[noreturn]] static void bad_time(const double* rec, double t) {
    if (rec[0] == 0.0)
      throw InvalidArgument("Monitor::step: the first sample must be at t = 0, got " +
                            detail::format_number(t));
    throw InvalidArgument("Monitor::step: sample times must increase strictly: t = " +
                          detail::format_number(t) + " after t = " + detail::format_number(rec[1]));
  }

  /// Append the stack program of the non-temporal subtree `id` to code_.
  void compile(const Formula& f, int id) {
    std::size_t depth = 0;
    for_each_postorder(
        f, id,
        [&](int v) {
          const std::size_t before = code_.size();
          depth = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(depth) +
                                           detail::append_instruction(f, v, code_));
          if (code_.size() > before) stack_need_ = std::max(stack_need_, depth + 1);
        },
        [&](int v) { return !detail::fused_dist(f, v); });
  }

  std::vector<detail::Instr> code_;
  std::vector<detail::Leaf> leaves_;
  std::vector<detail::Pred> preds_;
  std::vector<detail::VOp> vops_;
  std::size_t record_size_ = 2;
  std::size_t stack_need_ = 1;
  std::size_t verdict_stack_ = 1;
  std::size_t dim_ = 0;
  bool exact_ = true;
};

}  // namespace lgsst::stl
