#pragma once
/// \file Normalisation of a specification for the task layer (issue 10). The rules, each exact for the
/// robustness of FORMATS.md section 2 (negation is `-`, `&`/`|` are min/max, F/G are max/min over a
/// window, so every rewrite below preserves the value, not only its sign):
///
/// - negation normal form: `!` pushed through `& | -> F G` (`!F_I a` = `G_I !a`, `a -> b` = `!a | b`)
///   and into comparisons (`!(e1 >= e2)` = `e1 < e2`, `!true` = `false`); `!(a U b)` stays as it is
///   (its dual, release, is not in the language);
/// - nested `&` and `|` flattened into chains of the same operator;
/// - `G_I(a & b)` = `G_I a & G_I b` and `F_I(a | b)` = `F_I a | F_I b`.
///
/// The formula that is planned and checked is always the original one: the normalised formula only
/// feeds the guidance (the keep-outs of the lead path, the list of unguided conjuncts).

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "lgsst/stl/ast.hpp"

namespace lgsst::stl {

/// A normalised formula and where its top-level conjuncts come from.
struct Normalized {
  Formula formula;
  std::vector<int> conjuncts;  ///< node ids (in `formula`) of its top-level conjuncts
  std::vector<int> origin;     ///< per conjunct: node id of the original top-level conjunct it came from
};

/// Node ids of the top-level conjuncts of `f` below `id`: the leaves of the `&` chain, in source order.
inline std::vector<int> and_operands(const Formula& f, int id) {
  std::vector<int> out;
  for_each_postorder(
      f, id,
      [&](int v) {
        if (f.node(v).kind != Kind::And) out.push_back(v);
      },
      [&](int v) { return f.node(v).kind == Kind::And; });
  return out;
}

namespace detail {

/// Builds the normal form of one formula into another. Chains of `&`/`|` are walked with an explicit
/// stack; recursion happens only where the operator changes, so its depth is bounded by the parser's
/// nesting limit, not by the length of a chain.
class Normalizer {
 public:
  explicit Normalizer(const Formula& f) : f_(f) {
    std::vector<std::string> names(f.signal_names().begin(), f.signal_names().end());
    out_.set_signal_names(std::move(names));
  }

  Formula& output() noexcept { return out_; }

  /// Normal form of `id` (negated when `neg`); returns its node id in the output.
  int build(int id, bool neg) {
    const Node& n = f_.node(id);
    switch (n.kind) {
      case Kind::True:
      case Kind::False: {
        Node m;
        m.kind = (n.kind == Kind::True) != neg ? Kind::True : Kind::False;
        return out_.add_node(m, {});
      }
      case Kind::Ge:
      case Kind::Gt:
      case Kind::Le:
      case Kind::Lt: {
        Node m = n;
        if (neg) m.kind = negated(n.kind);
        const int kids[2] = {copy_expression(f_.child(id, 0)), copy_expression(f_.child(id, 1))};
        return out_.add_node(m, kids);
      }
      case Kind::Not:
        return build(f_.child(id, 0), !neg);
      case Kind::And:
      case Kind::Or:
      case Kind::Implies: {
        const Kind k = junction(n.kind, neg);
        return fold(k, operands(id, neg, k));
      }
      case Kind::Eventually:
      case Kind::Always: {
        // F under negation is G (and back); G distributes over &, F over | (exact: min/max commute).
        const bool always = (n.kind == Kind::Always) != neg;
        const Kind spread = always ? Kind::And : Kind::Or;
        std::vector<int> inner = operands(f_.child(id, 0), neg, spread);
        for (int& c : inner) {
          Node m = n;
          m.kind = always ? Kind::Always : Kind::Eventually;
          const int kid[1] = {c};
          c = out_.add_node(m, kid);
        }
        return fold(spread, inner);
      }
      case Kind::Until: {
        const int kids[2] = {build(f_.child(id, 0), false), build(f_.child(id, 1), false)};
        const int u = out_.add_node(n, kids);
        if (!neg) return u;
        Node m;
        m.kind = Kind::Not;
        const int kid[1] = {u};
        return out_.add_node(m, kid);
      }
      default:
        throw InvalidArgument("normalize: node " + std::to_string(id) + " is an expression, not a formula");
    }
  }

 private:
  static Kind negated(Kind k) {
    switch (k) {
      case Kind::Ge:
        return Kind::Lt;
      case Kind::Gt:
        return Kind::Le;
      case Kind::Le:
        return Kind::Gt;
      default:
        return Kind::Ge;  // Lt
    }
  }

  /// The junction a `&`, `|` or `->` node becomes under polarity `neg` (`a -> b` is `!a | b`).
  static Kind junction(Kind k, bool neg) {
    const bool is_and = k == Kind::And;
    return is_and != neg ? Kind::And : Kind::Or;
  }

  /// Normal forms of the operands of the `k` chain rooted at `id` (under `neg`), flattened, in order.
  /// A node that is not a `k` junction under its polarity is one operand.
  std::vector<int> operands(int id, bool neg, Kind k) {
    std::vector<int> out;
    std::vector<std::pair<int, bool>> stack{{id, neg}};
    while (!stack.empty()) {
      const auto [v, nv] = stack.back();
      stack.pop_back();
      const Node& n = f_.node(v);
      if (n.kind == Kind::Not) {
        stack.emplace_back(f_.child(v, 0), !nv);
        continue;
      }
      const bool junction_node = n.kind == Kind::And || n.kind == Kind::Or || n.kind == Kind::Implies;
      if (junction_node && junction(n.kind, nv) == k) {
        // Pushed right first so that the left operand is built first (source order).
        const bool left_neg = n.kind == Kind::Implies ? !nv : nv;
        stack.emplace_back(f_.child(v, 1), nv);
        stack.emplace_back(f_.child(v, 0), left_neg);
        continue;
      }
      // An operand that is itself a chain of the same junction after normalisation (G over &
      // inside an & chain) is split too, so the chain stays flat.
      const int built = build(v, nv);
      if (out_.node(built).kind == k) {
        for_each_postorder(
            out_, built,
            [&](int w) {
              if (out_.node(w).kind != k) out.push_back(w);
            },
            [&](int w) { return out_.node(w).kind == k; });
      } else {
        out.push_back(built);
      }
    }
    return out;
  }

  /// Left fold of `ids` with the binary junction `k` (one operand: itself).
  int fold(Kind k, const std::vector<int>& ids) {
    int acc = ids.front();
    for (std::size_t i = 1; i < ids.size(); ++i) {
      Node m;
      m.kind = k;
      const int kids[2] = {acc, ids[i]};
      acc = out_.add_node(m, kids);
    }
    return acc;
  }

  /// Copy of an expression subtree (postorder, no recursion).
  int copy_expression(int id) {
    std::vector<int> built;
    for_each_postorder(
        f_, id,
        [&](int v) {
          const Node& n = f_.node(v);
          const std::size_t c = n.child_count;
          std::vector<int> kids(built.end() - static_cast<std::ptrdiff_t>(c), built.end());
          built.resize(built.size() - c);
          built.push_back(out_.add_node(n, kids));
        },
        [](int) { return true; });
    return built.back();
  }

  const Formula& f_;
  Formula out_;
};

}  // namespace detail

/// The normal form of `f` (rules in the file comment) with its top-level conjuncts and their origin.
inline Normalized normalize(const Formula& f) {
  Normalized out;
  if (f.empty() || f.root() < 0) return out;
  detail::Normalizer norm(f);
  std::vector<int> pieces;
  for (int c : and_operands(f, f.root())) {
    const int built = norm.build(c, false);
    for (int p : and_operands(norm.output(), built)) {
      pieces.push_back(p);
      out.conjuncts.push_back(p);
      out.origin.push_back(c);
    }
  }
  Formula& g = norm.output();
  int acc = pieces.front();
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    Node m;
    m.kind = Kind::And;
    const int kids[2] = {acc, pieces[i]};
    acc = g.add_node(m, kids);
  }
  g.set_root(acc);
  out.formula = std::move(g);
  return out;
}

}  // namespace lgsst::stl
