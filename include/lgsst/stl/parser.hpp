#pragma once
/// \file Recursive-descent parser of the specification language (docs/formats.md section 1).
///
/// Grammar, loosest first (left-assoc unless noted):
///   formula := or ('->' formula)?                       (right-assoc)
///   or      := and ('|' and)*
///   and     := until ('&' until)*
///   until   := unary ('U' interval? unary)*
///   unary   := ('!' | 'F' interval? | 'G' interval?) unary | atom
///   atom    := 'true' | 'false' | '(' formula ')' | expr cmp expr      (no chains)
///   expr    := term (('+'|'-') term)* ; term := factor (('*'|'/') factor)* ; factor := '-' factor | primary
///   primary := number | signal | abs(e) | sqrt(e) | min(e,e) | max(e,e) | dist((e..),(e..)) | '(' expr ')'
/// A '(' in atom position holds an expression exactly when the token after its matching ')' is an
/// arithmetic or comparison operator (`(x + 1) >= 3`); otherwise it holds a formula
/// (`(F[0,2](x >= 1)) & G(y <= 4)`). Matching parentheses are found once by the lexer, so the choice
/// costs O(1) and there is no backtracking. Nesting (parentheses, prefix operators, unary minus,
/// function calls, `->` chains) is capped at kMaxNesting levels with a SpecError, so the parser's own
/// recursion can never overflow the stack; all other routines on a Formula are iterative. A formula
/// '(' directly after `!`, `F` or `G` shares that operator's level, so to_string() (which writes
/// `!(x >= 1)` for `!x >= 1`) always re-parses.

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/stl/ast.hpp"
#include "lgsst/stl/lexer.hpp"

namespace lgsst::stl {

/// Deepest nesting the parser accepts (parentheses, prefix operators, unary minus, calls, `->`).
inline constexpr std::size_t kMaxNesting = 256;

namespace detail {

class Parser {
 public:
  Parser(std::string_view text, std::span<const std::string> names) : toks_(tokenize(text)), names_(names) {
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (names[i] == names[j]) throw InvalidArgument("duplicate signal name '" + names[i] + "'");
    f_.set_signal_names(std::vector<std::string>(names.begin(), names.end()));
  }

  Formula run() {
    const int root = parse_formula();
    if (peek().kind != Tok::End)
      fail(peek(), "expected '&', '|', '->', 'U' or end of input but found " + describe(peek()));
    f_.set_root(root);
    return std::move(f_);
  }

 private:
  // ---- helpers ----------------------------------------------------------------------------------
  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t k = pos_ + ahead;
    return k < toks_.size() ? toks_[k] : toks_.back();
  }
  const Token& take() {
    const Token& t = toks_[pos_];
    if (t.kind != Tok::End) ++pos_;
    return t;
  }
  [[noreturn]] static void fail(const Token& t, const std::string& msg) {
    throw SpecError(t.line, t.column, msg);
  }
  static bool is_word(const Token& t, std::string_view w) { return t.kind == Tok::Ident && t.text == w; }
  static bool is_keyword(const Token& t) {
    static constexpr std::string_view kw[] = {"F",   "G",  "U",       "eventually", "always", "until", "not",
                                              "and", "or", "implies", "true",       "false",  "inf"};
    if (t.kind != Tok::Ident) return false;
    for (auto k : kw)
      if (t.text == k) return true;
    return false;
  }
  static bool is_function(const Token& t) {
    return t.kind == Tok::Ident &&
           (t.text == "abs" || t.text == "sqrt" || t.text == "min" || t.text == "max" || t.text == "dist");
  }
  const Token& expect(Tok kind, const char* spelled) {
    if (peek().kind != kind)
      fail(peek(), std::string("expected ") + spelled + " but found " + describe(peek()));
    return take();
  }
  static Node at(Kind k, const Token& t) {
    Node n;
    n.kind = k;
    n.line = t.line;
    n.column = t.column;
    return n;
  }
  int add(Node n, std::initializer_list<int> kids) {
    return f_.add_node(n, std::span<const int>(kids.begin(), kids.size()));
  }

  // RAII nesting counter: every recursive rule that can nest passes through one.
  struct Nest {
    Parser& p;
    Nest(Parser& parser, const Token& where) : p(parser) {
      if (++p.depth_ > kMaxNesting)
        fail(where, "formula is nested too deeply (more than " + std::to_string(kMaxNesting) + " levels)");
    }
    ~Nest() { --p.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;
  };

  static bool is_cmp(Tok k) { return k == Tok::Ge || k == Tok::Gt || k == Tok::Le || k == Tok::Lt; }
  static bool is_arith(Tok k) {
    return k == Tok::Plus || k == Tok::Minus || k == Tok::Star || k == Tok::Slash;
  }

  // ---- formulas ---------------------------------------------------------------------------------
  int parse_formula(bool free_level = false) {
    // `F(...)`, `!(...)`: a parenthesis right after a prefix operator shares the operator's level, so
    // the parentheses Formula::to_string adds there (`!x >= 1` prints as `!(x >= 1)`) never push a
    // formula accepted near kMaxNesting past it.
    std::optional<Nest> guard;
    if (!free_level) guard.emplace(*this, peek());
    const int lhs = parse_or();
    if (peek().kind == Tok::Arrow || is_word(peek(), "implies")) {
      const Token& op = take();
      const int rhs = parse_formula();
      return add(at(Kind::Implies, op), {lhs, rhs});
    }
    return lhs;
  }
  int parse_or() {
    int lhs = parse_and();
    while (peek().kind == Tok::OrOp || is_word(peek(), "or")) {
      const Token& op = take();
      const int rhs = parse_and();
      lhs = add(at(Kind::Or, op), {lhs, rhs});
    }
    return lhs;
  }
  int parse_and() {
    int lhs = parse_until();
    while (peek().kind == Tok::AndOp || is_word(peek(), "and")) {
      const Token& op = take();
      const int rhs = parse_until();
      lhs = add(at(Kind::And, op), {lhs, rhs});
    }
    return lhs;
  }
  int parse_until() {
    int lhs = parse_unary();
    while (is_word(peek(), "U") || is_word(peek(), "until")) {
      const Token& op = take();
      Node n = at(Kind::Until, op);
      n.interval = parse_interval();
      const int rhs = parse_unary();
      lhs = add(n, {lhs, rhs});
    }
    return lhs;
  }
  int parse_unary() {
    const Token& t = peek();
    const bool after_prefix = std::exchange(after_prefix_, false);
    if (t.kind == Tok::Bang || is_word(t, "not")) {
      const Nest guard(*this, t);
      take();
      after_prefix_ = true;
      const int op = parse_unary();
      return add(at(Kind::Not, t), {op});
    }
    const bool ev = is_word(t, "F") || is_word(t, "eventually");
    if (ev || is_word(t, "G") || is_word(t, "always")) {
      const Nest guard(*this, t);
      take();
      Node n = at(ev ? Kind::Eventually : Kind::Always, t);
      n.interval = parse_interval();
      after_prefix_ = true;
      const int op = parse_unary();
      return add(n, {op});
    }
    return parse_atom(after_prefix);
  }
  int parse_atom(bool after_prefix = false) {
    const Token& t = peek();
    if (is_word(t, "true") || is_word(t, "false")) {
      take();
      return add(at(t.text == "true" ? Kind::True : Kind::False, t), {});
    }
    if (t.kind == Tok::LParen && paren_holds_formula(pos_)) {
      take();
      const int inner = parse_formula(after_prefix);
      expect(Tok::RParen, "')'");
      return inner;
    }
    const bool starts_expr = t.kind == Tok::Number || t.kind == Tok::LParen || t.kind == Tok::Minus ||
                             (t.kind == Tok::Ident && !is_keyword(t));
    if (!starts_expr) fail(t, "expected a formula but found " + describe(t));
    return parse_comparison();
  }
  bool paren_holds_formula(std::size_t lparen) const {
    const std::size_t m = toks_[lparen].match;
    if (m == static_cast<std::size_t>(-1))
      return true;                        // unmatched: the formula rule reports the missing ')'
    const Tok after = toks_[m + 1].kind;  // m < last index: the End token follows every ')'
    return !(is_cmp(after) || is_arith(after));
  }
  int parse_comparison() {
    const int lhs = parse_expr();
    const Token& op = peek();
    if (!is_cmp(op.kind))
      fail(op, "expected a comparison ('<=', '<', '>=' or '>') but found " + describe(op));
    take();
    const int rhs = parse_expr();
    if (is_cmp(peek().kind))
      fail(peek(),
           "chained comparisons are not allowed (write 'a <= x & x <= b'): found " + describe(peek()));
    const Kind k = op.kind == Tok::Ge   ? Kind::Ge
                   : op.kind == Tok::Gt ? Kind::Gt
                   : op.kind == Tok::Le ? Kind::Le
                                        : Kind::Lt;
    return add(at(k, op), {lhs, rhs});
  }

  // [a,b] or [a:b]; none = [0, inf].
  Interval parse_interval() {
    Interval iv;
    if (peek().kind != Tok::LBracket) return iv;
    const Token& open = take();
    iv.a = parse_bound(true);
    if (peek().kind != Tok::Comma && peek().kind != Tok::Colon)
      fail(peek(), "expected ',' or ':' in the interval but found " + describe(peek()));
    take();
    iv.b = parse_bound(false);
    expect(Tok::RBracket, "']'");
    if (iv.a > iv.b)
      fail(open, "empty interval [" + format_number(iv.a) + "," + format_number(iv.b) + "]: lower bound " +
                     format_number(iv.a) + " is greater than upper bound " + format_number(iv.b));
    return iv;
  }
  double parse_bound(bool lower) {
    const Token& t = peek();
    if (t.kind == Tok::Minus) {
      const Token& num = peek(1);
      fail(t, "interval bound must not be negative, found -" +
                  std::string(num.kind == Tok::End ? "" : num.text));
    }
    if (is_word(t, "inf")) {
      if (lower) fail(t, "interval lower bound must be finite, found 'inf'");
      take();
      return std::numeric_limits<double>::infinity();
    }
    if (t.kind != Tok::Number)
      fail(t, std::string("expected a number") + (lower ? "" : " or 'inf'") + " in the interval but found " +
                  describe(t));
    take();
    return t.number;
  }

  // ---- arithmetic -------------------------------------------------------------------------------
  int parse_expr() {
    int lhs = parse_term();
    while (peek().kind == Tok::Plus || peek().kind == Tok::Minus) {
      const Token& op = take();
      const int rhs = parse_term();
      lhs = add(at(op.kind == Tok::Plus ? Kind::Add : Kind::Sub, op), {lhs, rhs});
    }
    return lhs;
  }
  int parse_term() {
    int lhs = parse_factor();
    while (peek().kind == Tok::Star || peek().kind == Tok::Slash) {
      const Token& op = take();
      const int rhs = parse_factor();
      lhs = add(at(op.kind == Tok::Star ? Kind::Mul : Kind::Div, op), {lhs, rhs});
    }
    return lhs;
  }
  int parse_factor() {
    const Token& t = peek();
    if (t.kind == Tok::Minus) {
      const Nest guard(*this, t);
      take();
      const int op = parse_factor();
      return add(at(Kind::Neg, t), {op});
    }
    return parse_primary();
  }
  int parse_primary() {
    const Token& t = peek();
    if (t.kind == Tok::Number) {
      take();
      Node n = at(Kind::Number, t);
      n.number = t.number;
      return add(n, {});
    }
    if (t.kind == Tok::LParen) {
      const Nest guard(*this, t);
      take();
      const int inner = parse_expr();
      expect(Tok::RParen, "')'");
      return inner;
    }
    if (is_function(t) && peek(1).kind == Tok::LParen) return parse_call();
    if (t.kind == Tok::Ident && !is_keyword(t)) {
      take();
      for (std::size_t i = 0; i < names_.size(); ++i) {
        if (names_[i] == t.text) {
          Node n = at(Kind::Signal, t);
          n.signal = i;
          return add(n, {});
        }
      }
      std::string known;
      for (const auto& nm : names_) known += (known.empty() ? "" : ", ") + printable(nm);
      fail(t, "unknown signal " + describe(t) + " (signals: " + (known.empty() ? "none" : known) + ")");
    }
    fail(t, "expected a number, a signal, a function or '(' but found " + describe(t));
  }
  int parse_call() {
    const Token& name = take();
    const Nest guard(*this, name);
    expect(Tok::LParen, "'('");
    if (name.text == "dist") {
      std::vector<int> a = parse_point();
      expect(Tok::Comma, "',' between the two points of dist");
      std::vector<int> b = parse_point();
      expect(Tok::RParen, "')'");
      if (a.size() != b.size())
        fail(name, "dist points have different dimensions: " + std::to_string(a.size()) + " and " +
                       std::to_string(b.size()));
      a.insert(a.end(), b.begin(), b.end());
      return f_.add_node(at(Kind::Dist, name), a);
    }
    std::vector<int> args{parse_expr()};
    while (peek().kind == Tok::Comma) {
      take();
      args.push_back(parse_expr());
    }
    expect(Tok::RParen,
           args.size() == 1 && (name.text == "min" || name.text == "max") ? "',' or ')'" : "')'");
    const bool binary = name.text == "min" || name.text == "max";
    const std::size_t want = binary ? 2 : 1;
    if (args.size() != want)
      fail(name, "'" + std::string(name.text) + "' takes exactly " + std::to_string(want) +
                     (want == 1 ? " argument" : " arguments") + " but found " + std::to_string(args.size()));
    const Kind k = name.text == "abs"    ? Kind::Abs
                   : name.text == "sqrt" ? Kind::Sqrt
                   : name.text == "min"  ? Kind::Min
                                         : Kind::Max;
    return f_.add_node(at(k, name), args);
  }
  std::vector<int> parse_point() {
    if (peek().kind != Tok::LParen)
      fail(peek(),
           "expected '(' starting a point of dist, as in dist((x,y),(1,2)), but found " + describe(peek()));
    const Token& open = take();
    const Nest guard(*this, open);
    std::vector<int> coords{parse_expr()};
    while (peek().kind == Tok::Comma) {
      take();
      coords.push_back(parse_expr());
    }
    expect(Tok::RParen, "',' or ')'");
    return coords;
  }

  std::vector<Token> toks_;
  std::span<const std::string> names_;
  Formula f_;
  std::size_t pos_ = 0;
  std::size_t depth_ = 0;
  bool after_prefix_ = false;  // the next unary operand directly follows !, F or G (and its interval)
};

}  // namespace detail

/// Parse `text` against the signal names (index i = state index i); throws SpecError
/// (`spec:LINE:COLUMN: message`) on any syntax or binding error.
inline Formula parse(std::string_view text, std::span<const std::string> signal_names) {
  return detail::Parser(text, signal_names).run();
}

/// Convenience overload: parse("F(x >= 1)", {"x", "y"}).
inline Formula parse(std::string_view text, std::initializer_list<std::string_view> signal_names) {
  const std::vector<std::string> names(signal_names.begin(), signal_names.end());
  return parse(text, std::span<const std::string>(names));
}

}  // namespace lgsst::stl
