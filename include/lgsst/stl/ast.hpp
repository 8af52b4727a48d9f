#pragma once
/// \file STL abstract syntax tree (docs/formats.md section 1) stored as flat arrays.
///
/// A Formula is a vector of nodes plus one vector of child ids; every node's children are added
/// before the node itself, so ids are a topological order (children < parent) and every routine
/// here walks the tree with an explicit stack: no recursion, whatever the depth. Signal names are
/// bound to state indices when the formula is built, so evaluation never touches a string.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "lgsst/core/format.hpp"

#include "lgsst/core/error.hpp"

namespace lgsst::stl {

/// Node kinds: arithmetic expressions first (Number..Dist), then formulas (True..Until).
enum class Kind : std::uint8_t {
  Number,  ///< constant; Node::number
  Signal,  ///< state component; Node::signal is its index
  Neg,     ///< unary minus
  Add,
  Sub,
  Mul,
  Div,
  Abs,
  Sqrt,
  Min,   ///< min(e1, e2)
  Max,   ///< max(e1, e2)
  Dist,  ///< dist((e1..en),(c1..cn)): 2n children, the first point's n then the second's n
  True,
  False,
  Ge,  ///< e1 >= e2, robustness e1 - e2
  Gt,  ///< e1 > e2, robustness e1 - e2
  Le,  ///< e1 <= e2, robustness e2 - e1
  Lt,  ///< e1 < e2, robustness e2 - e1
  Not,
  And,
  Or,
  Implies,
  Eventually,  ///< F[a,b] phi
  Always,      ///< G[a,b] phi
  Until,       ///< phi U[a,b] psi
};

/// True for arithmetic expression kinds (Number..Dist).
constexpr bool is_expression(Kind k) noexcept {
  return k <= Kind::Dist;
}
/// True for formula kinds (True..Until).
constexpr bool is_formula(Kind k) noexcept {
  return k >= Kind::True;
}
/// True for the four comparisons (the predicates).
constexpr bool is_comparison(Kind k) noexcept {
  return k >= Kind::Ge && k <= Kind::Lt;
}
/// True for F, G and U.
constexpr bool is_temporal(Kind k) noexcept {
  return k >= Kind::Eventually;
}
/// True for ! & | ->.
constexpr bool is_boolean(Kind k) noexcept {
  return k >= Kind::Not && k <= Kind::Implies;
}

/// Time interval [a, b] of a temporal operator; b may be +inf; [0, inf] when none is written.
struct Interval {
  double a = 0.0;
  double b = std::numeric_limits<double>::infinity();
  /// True for [0, inf], the interval of `F phi` written without one.
  bool is_default() const noexcept { return a == 0.0 && b == std::numeric_limits<double>::infinity(); }
  /// Whether a time offset d lies in [a, b] (closed at both ends, docs/formats.md section 2).
  bool contains(double d) const noexcept { return d >= a && d <= b; }
  friend bool operator==(const Interval&, const Interval&) = default;
};

/// One AST node; children are reached through Formula::children().
struct Node {
  Kind kind = Kind::True;
  std::uint32_t first_child = 0;  ///< offset into the formula's child array
  std::uint32_t child_count = 0;
  double number = 0.0;     ///< Kind::Number: the value
  std::size_t signal = 0;  ///< Kind::Signal: the state index
  Interval interval{};     ///< F, G, U: the interval
  std::uint32_t line = 0;  ///< source position of the node's operator (0 when built by hand)
  std::uint32_t column = 0;
};

/// Visit the subtree of `id` in postorder (children left to right, then the node) without recursion.
/// `enter(id)` returning false makes the walk treat that node as a leaf (its children are skipped).
template <class Tree, class Visit, class Enter>
void for_each_postorder(const Tree& f, int id, Visit&& visit, Enter&& enter);

/// A parsed STL formula: flat node array, child ids, bound signal names, root id.
class Formula {
 public:
  /// Root node id (-1 for an empty formula).
  int root() const noexcept { return root_; }
  /// Number of nodes.
  std::size_t size() const noexcept { return nodes_.size(); }
  /// True when no node has been added.
  bool empty() const noexcept { return nodes_.empty(); }
  /// Node `id`; throws InvalidArgument for a bad id.
  const Node& node(int id) const {
    check(id);
    return nodes_[static_cast<std::size_t>(id)];
  }
  /// Child ids of node `id`, in source order.
  std::span<const int> children(int id) const {
    const Node& n = node(id);
    return {kids_.data() + n.first_child, n.child_count};
  }
  /// The i-th child of node `id`.
  int child(int id, std::size_t i) const {
    const auto c = children(id);
    if (i >= c.size())
      throw InvalidArgument("node " + std::to_string(id) + " has no child " + std::to_string(i));
    return c[i];
  }
  /// Signal names the formula was bound to (index = state index).
  std::span<const std::string> signal_names() const noexcept { return names_; }
  /// Re-parseable text of the whole formula (minimal parentheses; structure is preserved exactly).
  std::string to_string() const { return root_ < 0 ? std::string() : to_string(root_); }
  /// Re-parseable text of the subtree rooted at `id`.
  std::string to_string(int id) const;
  /// True when the subtree of `id` contains F, G or U.
  bool has_temporal(int id) const {
    bool found = false;
    for_each_postorder(
        *this, id, [&](int v) { found = found || is_temporal(node(v).kind); }, [&](int) { return !found; });
    return found;
  }

  /// Append a node whose children (ids) already exist; checks arity and operand kinds. Returns its id.
  int add_node(Node n, std::span<const int> kids);
  /// Set the root (a formula node).
  void set_root(int id) {
    check(id);
    if (!is_formula(nodes_[static_cast<std::size_t>(id)].kind))
      throw InvalidArgument("the root must be a formula, not an expression");
    root_ = id;
  }
  /// Set the signal names (index = state index) used by to_string.
  void set_signal_names(std::vector<std::string> names) { names_ = std::move(names); }

 private:
  void check(int id) const {
    if (id < 0 || static_cast<std::size_t>(id) >= nodes_.size())
      throw InvalidArgument("no formula node " + std::to_string(id) + " (formula has " +
                            std::to_string(nodes_.size()) + ")");
  }
  std::vector<Node> nodes_;
  std::vector<int> kids_;
  std::vector<std::string> names_;
  int root_ = -1;
};

/// Re-parseable text of node `id` of `f` (same as f.to_string(id)).
inline std::string to_string(const Formula& f, int id) {
  return f.to_string(id);
}
/// Re-parseable text of the whole formula.
inline std::string to_string(const Formula& f) {
  return f.to_string();
}

namespace detail {

using lgsst::format_number;  // core/format.hpp

/// Spelling of a formula or expression operator in to_string().
inline std::string_view op_text(Kind k) noexcept {
  switch (k) {
    case Kind::Add:
      return " + ";
    case Kind::Sub:
      return " - ";
    case Kind::Mul:
      return " * ";
    case Kind::Div:
      return " / ";
    case Kind::Ge:
      return " >= ";
    case Kind::Gt:
      return " > ";
    case Kind::Le:
      return " <= ";
    case Kind::Lt:
      return " < ";
    case Kind::And:
      return " & ";
    case Kind::Or:
      return " | ";
    case Kind::Implies:
      return " -> ";
    default:
      return " ? ";
  }
}

/// Binding strength used for printing: formulas 1 (->) .. 6 (atoms); expressions 1 (+ -) .. 4 (primaries).
inline int precedence(Kind k) noexcept {
  switch (k) {
    case Kind::Implies:
      return 1;
    case Kind::Or:
      return 2;
    case Kind::And:
      return 3;
    case Kind::Until:
      return 4;
    case Kind::Not:
    case Kind::Eventually:
    case Kind::Always:
      return 5;
    case Kind::True:
    case Kind::False:
    case Kind::Ge:
    case Kind::Gt:
    case Kind::Le:
    case Kind::Lt:
      return 6;
    case Kind::Add:
    case Kind::Sub:
      return 1;
    case Kind::Mul:
    case Kind::Div:
      return 2;
    case Kind::Neg:
      return 3;
    default:
      return 4;
  }
}

inline std::string interval_text(const Interval& iv) {
  if (iv.is_default()) return {};
  return "[" + format_number(iv.a) + "," + format_number(iv.b) + "]";
}

}  // namespace detail

template <class Tree, class Visit, class Enter>
void for_each_postorder(const Tree& f, int id, Visit&& visit, Enter&& enter) {
  struct Frame {
    int id;
    std::uint32_t next;
  };
  std::vector<Frame> stack;
  stack.push_back({id, 0});
  if (!enter(id)) {
    visit(id);
    return;
  }
  while (!stack.empty()) {
    Frame& top = stack.back();
    const auto kids = f.children(top.id);
    if (top.next < kids.size()) {
      const int c = kids[top.next++];
      if (enter(c)) {
        stack.push_back({c, 0});
      } else {
        visit(c);
      }
    } else {
      const int done = top.id;
      stack.pop_back();
      visit(done);
    }
  }
}

inline int Formula::add_node(Node n, std::span<const int> kids) {
  const auto count = kids.size();
  auto want = [&](bool ok, const char* what) {
    if (!ok) throw InvalidArgument(std::string("bad formula node: ") + what);
  };
  for (int c : kids) check(c);
  auto kid_kind = [&](std::size_t i) { return nodes_[static_cast<std::size_t>(kids[i])].kind; };
  auto all_expr = [&] {
    for (std::size_t i = 0; i < count; ++i)
      if (!is_expression(kid_kind(i))) return false;
    return true;
  };
  auto all_formula = [&] {
    for (std::size_t i = 0; i < count; ++i)
      if (!is_formula(kid_kind(i))) return false;
    return true;
  };
  switch (n.kind) {
    case Kind::Number:
      want(count == 0 && std::isfinite(n.number), "a number has no children and is finite");
      break;
    case Kind::Signal:
      want(count == 0, "a signal has no children");
      break;
    case Kind::True:
    case Kind::False:
      want(count == 0, "a constant has no children");
      break;
    case Kind::Neg:
    case Kind::Abs:
    case Kind::Sqrt:
      want(count == 1 && all_expr(), "unary arithmetic takes one expression");
      break;
    case Kind::Add:
    case Kind::Sub:
    case Kind::Mul:
    case Kind::Div:
    case Kind::Min:
    case Kind::Max:
    case Kind::Ge:
    case Kind::Gt:
    case Kind::Le:
    case Kind::Lt:
      want(count == 2 && all_expr(), "binary arithmetic and comparisons take two expressions");
      break;
    case Kind::Dist:
      want(count >= 2 && count % 2 == 0 && all_expr(), "dist takes two points of the same dimension");
      break;
    case Kind::Not:
      want(count == 1 && all_formula(), "! takes one formula");
      break;
    case Kind::And:
    case Kind::Or:
    case Kind::Implies:
      want(count == 2 && all_formula(), "& | -> take two formulas");
      break;
    case Kind::Eventually:
    case Kind::Always:
    case Kind::Until:
      want(count == (n.kind == Kind::Until ? 2U : 1U) && all_formula(), "F and G take one formula, U two");
      want(std::isfinite(n.interval.a) && n.interval.a >= 0.0 && n.interval.b >= n.interval.a,
           "an interval [a,b] needs 0 <= a <= b and a finite");
      break;
  }
  if (nodes_.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InvalidArgument("formula too large");
  n.first_child = static_cast<std::uint32_t>(kids_.size());
  n.child_count = static_cast<std::uint32_t>(count);
  kids_.insert(kids_.end(), kids.begin(), kids.end());
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size() - 1);
}

namespace detail {

/// Formula::to_string's printer. An explicit work stack of "print this node (maybe in parentheses)"
/// and "print this text" items, so that formulas as deep as the parser accepts (and chains of any
/// length) print safely. Items are pushed in reverse order of printing.
class FormulaPrinter {
 public:
  explicit FormulaPrinter(const Formula& f) : f_(f) {}

  std::string print(int id) && {
    node(id, false);
    while (!work_.empty()) {
      Item it = std::move(work_.back());
      work_.pop_back();
      if (it.node < 0) {
        out_ += it.text;
        continue;
      }
      if (it.parens) {
        out_ += '(';
        text(")");
      }
      const Node& n = f_.node(it.node);
      if (is_expression(n.kind))
        expression(n, f_.children(it.node));
      else
        formula(n, f_.children(it.node));
    }
    return std::move(out_);
  }

 private:
  struct Item {
    int node;  // -1: literal text
    bool parens;
    std::string text;
  };

  void text(std::string s) { work_.push_back({-1, false, std::move(s)}); }
  void node(int v, bool parens) { work_.push_back({v, parens, {}}); }
  int prec_of(int v) const { return precedence(f_.node(v).kind); }

  void expression(const Node& n, std::span<const int> kids) {
    const int prec = precedence(n.kind);
    switch (n.kind) {
      case Kind::Number:
        out_ += n.number < 0 || std::signbit(n.number) ? "(" + detail::format_number(n.number) + ")"
                                                       : detail::format_number(n.number);
        break;
      case Kind::Signal:
        out_ += n.signal < f_.signal_names().size() ? f_.signal_names()[n.signal]
                                                    : "signal" + std::to_string(n.signal);
        break;
      case Kind::Neg:
        out_ += '-';
        node(kids[0], prec_of(kids[0]) < 3);
        break;
      case Kind::Abs:
      case Kind::Sqrt:
        out_ += n.kind == Kind::Abs ? "abs(" : "sqrt(";
        text(")");
        node(kids[0], false);
        break;
      case Kind::Min:
      case Kind::Max:
        out_ += n.kind == Kind::Min ? "min(" : "max(";
        text(")");
        node(kids[1], false);
        text(", ");
        node(kids[0], false);
        break;
      case Kind::Dist: {
        out_ += "dist((";
        const std::size_t dim = kids.size() / 2;
        text("))");
        for (std::size_t i = kids.size(); i-- > 0;) {
          node(kids[i], false);
          if (i == dim)
            text("), (");
          else if (i > 0)
            text(", ");
        }
        break;
      }
      case Kind::Add:
      case Kind::Sub:
      case Kind::Mul:
      case Kind::Div:
        // Left-associative: a right operand of the same level keeps its parentheses
        // (floating-point + and * are not associative, so the structure is kept exactly).
        node(kids[1], prec_of(kids[1]) <= prec);
        text(std::string(detail::op_text(n.kind)));
        node(kids[0], prec_of(kids[0]) < prec);
        break;
      default:
        break;
    }
  }

  void formula(const Node& n, std::span<const int> kids) {
    const int prec = precedence(n.kind);
    switch (n.kind) {
      case Kind::True:
        out_ += "true";
        break;
      case Kind::False:
        out_ += "false";
        break;
      case Kind::Ge:
      case Kind::Gt:
      case Kind::Le:
      case Kind::Lt:
        node(kids[1], false);
        text(std::string(detail::op_text(n.kind)));
        node(kids[0], false);
        break;
      case Kind::Not:
      case Kind::Eventually:
      case Kind::Always: {
        out_ += n.kind == Kind::Not ? "!" : n.kind == Kind::Eventually ? "F" : "G";
        if (n.kind != Kind::Not) out_ += detail::interval_text(n.interval);
        const Kind ck = f_.node(kids[0]).kind;
        // Readability: F[0,2](x >= 1), !(x >= 1), G(!(x >= 1)). The parser does not count a '('
        // right after !, F or G as a nesting level, so printing never nests deeper than the source.
        const bool p = prec_of(kids[0]) < 5 || is_comparison(ck) || (n.kind != Kind::Not && ck == Kind::Not);
        node(kids[0], p);
        if (!p && n.kind != Kind::Not) text(" ");  // F G(x >= 1), F true
        break;
      }
      case Kind::And:
      case Kind::Or:
        node(kids[1], prec_of(kids[1]) <= prec);
        text(std::string(detail::op_text(n.kind)));
        node(kids[0], prec_of(kids[0]) < prec);
        break;
      case Kind::Implies:  // right-associative
        node(kids[1], prec_of(kids[1]) < prec);
        text(" -> ");
        node(kids[0], prec_of(kids[0]) <= prec);
        break;
      case Kind::Until:
        node(kids[1], prec_of(kids[1]) <= prec);
        text(" U" + detail::interval_text(n.interval) + " ");
        node(kids[0], prec_of(kids[0]) < prec);
        break;
      default:
        break;
    }
  }

  const Formula& f_;
  std::string out_;
  std::vector<Item> work_;
};

}  // namespace detail

inline std::string Formula::to_string(int id) const {
  check(id);
  return detail::FormulaPrinter(*this).print(id);
}

}  // namespace lgsst::stl
