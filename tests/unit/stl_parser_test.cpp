// Parser, AST and to_string of the specification language (docs/formats.md section 1).
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

#include <string>
#include <utility>
#include <vector>

#include "catch.hpp"
#include "stl_test_support.hpp"

using lgsst::stl::Formula;
using lgsst::stl::Kind;
using lgsst::stl::parse;

namespace {

const std::vector<std::string> kXY = {"x", "y"};

std::string canon(const std::string& text) {
  return parse(text, kXY).to_string();
}

// what() of the SpecError thrown by parsing `text` ("" when it parses).
std::string error_of(const std::string& text) {
  try {
    (void)parse(text, kXY);
  } catch (const lgsst::SpecError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every spelling and alias parses to the canonical form", "[stl]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"F[0,2](x >= 1)", "F[0,2](x >= 1)"},
      {"eventually[0:2] (x>=1)", "F[0,2](x >= 1)"},
      {"F x >= 1", "F(x >= 1)"},
      {"F[0,inf](x >= 1)", "F(x >= 1)"},
      {"F[1,inf](x >= 1)", "F[1,inf](x >= 1)"},
      {"F[2,2](x >= 1)", "F[2,2](x >= 1)"},
      {"always[0:5](x>=3)", "G[0,5](x >= 3)"},
      {"G(x>3)", "G(x > 3)"},
      {"x<=1 U[0,10] y<1", "x <= 1 U[0,10] y < 1"},
      {"x<=1 until y<1", "x <= 1 U y < 1"},
      {"!x >= 2", "!(x >= 2)"},
      {"not x >= 2", "!(x >= 2)"},
      {"x>=1 & y>=1", "x >= 1 & y >= 1"},
      {"x>=1 && y>=1", "x >= 1 & y >= 1"},
      {"x>=1 and y>=1", "x >= 1 & y >= 1"},
      {"x>=1 | y>=1", "x >= 1 | y >= 1"},
      {"x>=1 || y>=1", "x >= 1 | y >= 1"},
      {"x>=1 or y>=1", "x >= 1 | y >= 1"},
      {"x>=1 -> y>=1", "x >= 1 -> y >= 1"},
      {"x>=1 implies y>=1", "x >= 1 -> y >= 1"},
      {"true", "true"},
      {"false | true", "false | true"},
      {"x >= 0.5", "x >= 0.5"},
      {"x >= 1e-3", "x >= 0.001"},
      {"x >= .5", "x >= 0.5"},
      {"x >= 5.", "x >= 5"},
      {"x >= 1E+2", "x >= 100"},
      {"abs(x) <= sqrt(y)", "abs(x) <= sqrt(y)"},
      {"min(x, y) > max(x,1)", "min(x, y) > max(x, 1)"},
      {"dist((x,y),(5,4)) <= 0.3", "dist((x, y), (5, 4)) <= 0.3"},
      {"dist((x),(5)) <= 0.3", "dist((x), (5)) <= 0.3"},
      {"dist((x,y,x+y),(1,2,3)) <= 1", "dist((x, y, x + y), (1, 2, 3)) <= 1"},
      {"G(!(x >= 2.1 & x <= 2.5 & y >= 0.5 & y <= 2.5))", "G(!(x >= 2.1 & x <= 2.5 & y >= 0.5 & y <= 2.5))"},
      {"  F\n[ 0 , 2 ]\t( x\n>=1 )  ", "F[0,2](x >= 1)"},
  };
  for (const auto& [in, want] : cases) {
    INFO(in);
    REQUIRE(canon(in) == want);
    REQUIRE(canon(want) == want);  // canonical text is a fixed point
  }
}

TEST_CASE("precedence and associativity follow docs/formats.md", "[stl]") {
  // Loosest first: -> (right), |, &, U (left), prefix, comparisons, arithmetic.
  REQUIRE(canon("F[0,2] x >= 1 & y <= 4") == "F[0,2](x >= 1) & y <= 4");
  REQUIRE(canon("(x + 1) >= 3") == "x + 1 >= 3");
  REQUIRE(canon("(F[0,2](x >= 1)) & G(y <= 4)") == "F[0,2](x >= 1) & G(y <= 4)");
  REQUIRE(canon("((x + 1)) >= 3 & ((y >= 1))") == "x + 1 >= 3 & y >= 1");
  REQUIRE(canon("(x) - 1 >= (y)") == "x - 1 >= y");

  auto kind_of = [](const Formula& f, int id) { return f.node(id).kind; };
  {
    const Formula f = parse("x>=1 | y>=1 & x>=2", kXY);
    REQUIRE(kind_of(f, f.root()) == Kind::Or);
    REQUIRE(kind_of(f, f.child(f.root(), 1)) == Kind::And);
  }
  {
    const Formula f = parse("x>=1 & y>=1 | x>=2", kXY);
    REQUIRE(kind_of(f, f.root()) == Kind::Or);
    REQUIRE(kind_of(f, f.child(f.root(), 0)) == Kind::And);
  }
  {
    const Formula f = parse("x>=1 -> y>=1 -> x>=2", kXY);  // right-assoc
    REQUIRE(kind_of(f, f.root()) == Kind::Implies);
    REQUIRE(kind_of(f, f.child(f.root(), 1)) == Kind::Implies);
    REQUIRE(canon("(x>=1 -> y>=1) -> x>=2") == "(x >= 1 -> y >= 1) -> x >= 2");
  }
  {
    const Formula f = parse("x>=1 | y>=1 -> x>=2 | y>=2", kXY);
    REQUIRE(kind_of(f, f.root()) == Kind::Implies);
    REQUIRE(kind_of(f, f.child(f.root(), 0)) == Kind::Or);
  }
  {
    const Formula f = parse("x>=1 U y>=1 U x>=2", kXY);  // left-assoc
    REQUIRE(kind_of(f, f.root()) == Kind::Until);
    REQUIRE(kind_of(f, f.child(f.root(), 0)) == Kind::Until);
    REQUIRE(canon("x>=1 U (y>=1 U x>=2)") == "x >= 1 U (y >= 1 U x >= 2)");
  }
  {
    const Formula f = parse("x>=1 & y>=1 U x>=2", kXY);  // U binds tighter than &
    REQUIRE(kind_of(f, f.root()) == Kind::And);
    REQUIRE(kind_of(f, f.child(f.root(), 1)) == Kind::Until);
  }
  {
    const Formula f = parse("!x>=1 U F y>=1", kXY);  // prefix binds tighter than U
    REQUIRE(kind_of(f, f.root()) == Kind::Until);
    REQUIRE(kind_of(f, f.child(f.root(), 0)) == Kind::Not);
    REQUIRE(kind_of(f, f.child(f.root(), 1)) == Kind::Eventually);
  }
  {
    const Formula f = parse("!F[1,2] G x >= 1", kXY);
    REQUIRE(f.to_string() == "!F[1,2] G(x >= 1)");
    REQUIRE(kind_of(f, f.child(f.child(f.root(), 0), 0)) == Kind::Always);
  }
  {
    const Formula f = parse("x + y * 2 - -x / y >= -x * y", kXY);
    const int lhs = f.child(f.root(), 0);
    REQUIRE(kind_of(f, lhs) == Kind::Sub);
    REQUIRE(kind_of(f, f.child(lhs, 0)) == Kind::Add);
    REQUIRE(kind_of(f, f.child(f.child(lhs, 0), 1)) == Kind::Mul);
    REQUIRE(kind_of(f, f.child(lhs, 1)) == Kind::Div);
    REQUIRE(kind_of(f, f.child(f.child(lhs, 1), 0)) == Kind::Neg);
    const int rhs = f.child(f.root(), 1);
    REQUIRE(kind_of(f, rhs) == Kind::Mul);  // unary minus binds tighter than *
    REQUIRE(kind_of(f, f.child(rhs, 0)) == Kind::Neg);
    REQUIRE(f.to_string() == "x + y * 2 - -x / y >= -x * y");
  }
  REQUIRE(canon("x - (y - 1) >= x - y - 1") == "x - (y - 1) >= x - y - 1");
  REQUIRE(canon("x / (y * 2) >= (x + y) * 2") == "x / (y * 2) >= (x + y) * 2");
  REQUIRE(canon("x + (y + 1) >= -(x + y)") == "x + (y + 1) >= -(x + y)");  // float + is not associative: kept
  REQUIRE(canon("x>=1 & (y>=1 & x>=2)") == "x >= 1 & (y >= 1 & x >= 2)");
  REQUIRE(canon("!(x>=1 & y>=1)") == "!(x >= 1 & y >= 1)");
  REQUIRE(canon("!!x>=1") == "!!(x >= 1)");
  REQUIRE(canon("F (x>=1 | y>=1)") == "F(x >= 1 | y >= 1)");
  REQUIRE(canon("F true") == "F true");
}

TEST_CASE("nodes give kind, interval, children and bound signal indices", "[stl]") {
  const std::vector<std::string> names = {"theta", "y", "x"};
  const Formula f = parse("F[6,20](dist((x,y),(5,4)) <= 0.3) & x >= 0 U[1,inf] theta >= 0", names);
  REQUIRE(f.node(f.root()).kind == Kind::And);
  const int ev = f.child(f.root(), 0);
  REQUIRE(f.node(ev).kind == Kind::Eventually);
  REQUIRE(f.node(ev).interval.a == 6.0);
  REQUIRE(f.node(ev).interval.b == 20.0);
  const int le = f.child(ev, 0);
  const int d = f.child(le, 0);
  REQUIRE(f.node(d).kind == Kind::Dist);
  REQUIRE(f.children(d).size() == 4);
  REQUIRE(f.node(f.child(d, 0)).signal == 2);  // x
  REQUIRE(f.node(f.child(d, 1)).signal == 1);  // y
  REQUIRE(f.node(f.child(d, 2)).number == 5.0);
  REQUIRE(f.node(f.child(le, 1)).number == 0.3);
  REQUIRE(f.node(ev).line == 1);
  REQUIRE(f.node(ev).column == 1);
  REQUIRE(f.signal_names().size() == 3);
  REQUIRE(f.to_string(ev) == "F[6,20](dist((x, y), (5, 4)) <= 0.3)");
  REQUIRE(lgsst::stl::to_string(f, f.child(f.root(), 1)) == "x >= 0 U[1,inf] theta >= 0");
  // Children precede parents (postorder ids).
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int c : f.children(static_cast<int>(i))) REQUIRE(c < static_cast<int>(i));
  REQUIRE_THROWS_AS(f.node(-1), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(f.node(static_cast<int>(f.size())), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(f.child(f.root(), 2), lgsst::InvalidArgument);
  REQUIRE(f.has_temporal(f.root()));
  REQUIRE_FALSE(f.has_temporal(le));
}

TEST_CASE("errors name position, expectation and finding", "[stl]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"F[0,2](x >= 1 y)", "spec:1:15: expected ')' but found 'y'"},
      {"(x >= 1", "spec:1:8: expected ')' but found end of input"},
      {"x >= 1)", "spec:1:7: expected '&', '|', '->', 'U' or end of input but found ')'"},
      {"x >= 1 y >= 2", "spec:1:8: expected '&', '|', '->', 'U' or end of input but found 'y'"},
      {"", "spec:1:1: expected a formula but found end of input"},
      {"x >= 1 &", "spec:1:9: expected a formula but found end of input"},
      {"& x >= 1", "spec:1:1: expected a formula but found '&'"},
      {"F", "spec:1:2: expected a formula but found end of input"},
      {"x", "spec:1:2: expected a comparison ('<=', '<', '>=' or '>') but found end of input"},
      {"(x)", "spec:1:3: expected a comparison ('<=', '<', '>=' or '>') but found ')'"},
      {"x >= ", "spec:1:6: expected a number, a signal, a function or '(' but found end of input"},
      {"x >= F", "spec:1:6: expected a number, a signal, a function or '(' but found 'F'"},
      {"0 <= x <= 1", "spec:1:8: chained comparisons are not allowed (write 'a <= x & x <= b'): found '<='"},
      {"z >= 1", "spec:1:1: unknown signal 'z' (signals: x, y)"},
      {"x >= 1 &\n  zeta < 2", "spec:2:3: unknown signal 'zeta' (signals: x, y)"},
      {"min(x) >= 1", "spec:1:1: 'min' takes exactly 2 arguments but found 1"},
      {"max(x, y, 1) >= 1", "spec:1:1: 'max' takes exactly 2 arguments but found 3"},
      {"x >= abs(x, y)", "spec:1:6: 'abs' takes exactly 1 argument but found 2"},
      {"sqrt() >= 1", "spec:1:6: expected a number, a signal, a function or '(' but found ')'"},
      {"dist((x,y),(1)) <= 1", "spec:1:1: dist points have different dimensions: 2 and 1"},
      {"dist(x, y) <= 1",
       "spec:1:6: expected '(' starting a point of dist, as in dist((x,y),(1,2)), but found 'x'"},
      {"F[3,1] x >= 0", "spec:1:2: empty interval [3,1]: lower bound 3 is greater than upper bound 1"},
      {"F[-1,2] x >= 0", "spec:1:3: interval bound must not be negative, found -1"},
      {"G[0,-2] x >= 0", "spec:1:5: interval bound must not be negative, found -2"},
      {"F[inf,inf] x >= 0", "spec:1:3: interval lower bound must be finite, found 'inf'"},
      {"x >= 0 U[0 1] y >= 0", "spec:1:12: expected ',' or ':' in the interval but found '1'"},
      {"x >= 0 U[0;1] y >= 0", "spec:1:11: unexpected character ';'"},
      {"F[0,1 x >= 0", "spec:1:7: expected ']' but found 'x'"},
      {"F[a,1] x >= 0", "spec:1:3: expected a number in the interval but found 'a'"},
      {"F[0,b] x >= 0", "spec:1:5: expected a number or 'inf' in the interval but found 'b'"},
      {"x == 1", "spec:1:3: unexpected '==': comparisons are '<=', '<', '>=' and '>'"},
      {"x >= 1 $", "spec:1:8: unexpected character '$'"},
      {"x >= 1e999", "spec:1:6: number '1e999' is out of range"},
  };
  for (const auto& [in, want] : cases) {
    INFO(in);
    REQUIRE(error_of(in) == want);
  }
  // SpecError carries the position too.
  try {
    (void)parse("x >= 1 &\n\n   y >", kXY);
    FAIL("no error");
  } catch (const lgsst::SpecError& e) {
    REQUIRE(e.line() == 3);
    REQUIRE(e.column() == 7);
  }
  REQUIRE_THROWS_AS(parse("x >= 1", {"x", "x"}), lgsst::InvalidArgument);
  // A caller's signal name with control characters is listed escaped: a raw NUL ended the message.
  REQUIRE_THROWS_WITH(parse("z >= 1", {"x", std::string("a\0b", 3), "c\x1f"}),
                      Catch::EndsWith("(signals: x, a\\u0000b, c\\u001f)"));
}

TEST_CASE("deep nesting gives an error, never a stack overflow", "[stl]") {
  const std::size_t n = 10000;
  const std::string parens = std::string(n, '(') + "x >= 1" + std::string(n, ')');
  REQUIRE(error_of(parens).find("nested too deeply") != std::string::npos);
  const std::string nots = std::string(n, '!') + "x >= 1";
  REQUIRE(error_of(nots).find("nested too deeply") != std::string::npos);
  const std::string minus = "x >= " + std::string(n, '-') + "1";
  REQUIRE(error_of(minus).find("nested too deeply") != std::string::npos);
  std::string fs;
  for (std::size_t i = 0; i < n; ++i) fs += "F(";
  fs += "x >= 1" + std::string(n, ')');
  REQUIRE(error_of(fs).find("nested too deeply") != std::string::npos);
  std::string calls;
  for (std::size_t i = 0; i < n; ++i) calls += "abs(";
  calls += "x" + std::string(n, ')') + " >= 1";
  REQUIRE(error_of(calls).find("nested too deeply") != std::string::npos);
  std::string imps;
  for (std::size_t i = 0; i < n; ++i) imps += "x >= 1 -> ";
  imps += "y >= 1";
  REQUIRE(error_of(imps).find("nested too deeply") != std::string::npos);
  // Unbalanced and garbage inputs of the same size are plain errors.
  REQUIRE_FALSE(error_of(std::string(n, '(')).empty());
  REQUIRE_FALSE(error_of(std::string(n, ')')).empty());
  REQUIRE_FALSE(error_of(std::string(n, '[')).empty());
}

TEST_CASE("nesting within the limit parses, prints and re-parses", "[stl]") {
  const std::size_t depth = lgsst::stl::kMaxNesting - 2;
  const std::string parens = std::string(depth, '(') + "x >= 1" + std::string(depth, ')');
  REQUIRE(canon(parens) == "x >= 1");
  std::string deep = "x >= 1";  // F(!(F(!(...)))) of the same depth
  for (std::size_t i = 0; i < depth / 2; ++i) deep = (i % 2 ? "F(" : "G(!") + deep + ")";
  const Formula f = parse(deep, kXY);
  const std::string printed = f.to_string();
  REQUIRE(parse(printed, kXY).to_string() == printed);
  std::string fchain;
  for (std::size_t i = 0; i < lgsst::stl::kMaxNesting - 1; ++i) fchain += "F ";
  fchain += "x >= 1";
  REQUIRE(canon(canon(fchain)) == canon(fchain));
}

TEST_CASE("prefix chains at the nesting cap print and re-parse (regression)", "[stl]") {
  // Found by fuzz_spec_parser: 255 '!' + "x >= 1" parsed, printed as 255 '!' + "(x >= 1)" and that
  // failed with "nested too deeply" because the added '(' counted as one more level.
  const std::size_t n = lgsst::stl::kMaxNesting - 1;  // the top-level formula takes one level
  const std::pair<std::string, std::size_t> ops[] = {
      {"!", 1}, {"not ", 1}, {"F ", 1}, {"G[1,2] ", 1}, {"!F ", 2}, {"G !", 2}, {"F[0,3] !G ", 3}};
  for (const auto& [op, levels] : ops) {
    std::string text;
    for (std::size_t i = 0; i < n / levels; ++i) text += op;
    INFO(text);
    const Formula f = parse(text + "x >= 1", kXY);
    const std::string printed = f.to_string();
    INFO(printed);
    const Formula g = parse(printed, kXY);
    REQUIRE(g.to_string() == printed);
    REQUIRE(g.size() == f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      REQUIRE(f.node(static_cast<int>(k)).kind == g.node(static_cast<int>(k)).kind);
      REQUIRE(f.node(static_cast<int>(k)).interval == g.node(static_cast<int>(k)).interval);
    }
    // One more prefix operator is past the cap, with or without the parentheses.
    REQUIRE(error_of(op + text + "x >= 1").find("nested too deeply") != std::string::npos);
    REQUIRE(error_of(op + printed).find("nested too deeply") != std::string::npos);
  }
  const std::string nots(n, '!');
  REQUIRE(canon(nots + "x >= 1") == nots + "(x >= 1)");
  // The parenthesis after a prefix operator is free, the next one is not.
  REQUIRE(error_of(nots + "(x >= 1)").empty());
  REQUIRE(error_of(nots + "((x >= 1))").find("nested too deeply") != std::string::npos);
  REQUIRE(error_of(nots.substr(1) + "((x >= 1))").empty());
}

TEST_CASE("long chains (no nesting limit) are handled without recursion", "[stl]") {
  const std::size_t n = 100000;
  std::string chain = "x >= 0";
  chain.reserve(n * 12);
  for (std::size_t i = 1; i < n; ++i) chain += (i % 3 == 0 ? " | x >= " : " & y <= ") + std::to_string(i % 7);
  const Formula f = parse(chain, kXY);
  REQUIRE(f.size() > 3 * n);
  const std::string printed = f.to_string();
  REQUIRE(parse(printed, kXY).to_string() == printed);
  const std::vector<double> t = {0.0, 1.0};
  const std::vector<double> v = {0.5, 3.0, 2.0, 1.0};
  const lgsst::stl::SignalView s{t, v, 2};
  const auto tr = lgsst::stl::robustness_trace(f, s);
  REQUIRE(tr.size() == 2);
  // A long chain of U (left-deep) also evaluates.
  std::string until = "x >= 0";
  for (std::size_t i = 1; i < 20000; ++i) until += " U[0,1] y >= " + std::to_string(i % 3);
  REQUIRE(std::isfinite(lgsst::stl::robustness(parse(until, kXY), s)));
}

TEST_CASE("random formulas print and re-parse to the same tree", "[stl]") {
  lgsst::Rng rng(7);
  const stltest::Signal sig = stltest::gen_signal(rng, 12);
  const lgsst::stl::SignalView view{sig.t, sig.v, 2};
  for (int i = 0; i < 2000; ++i) {
    const std::string text = stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(0, 4)));
    INFO(text);
    const Formula f = parse(text, kXY);
    const std::string printed = f.to_string();
    const Formula g = parse(printed, kXY);
    REQUIRE(g.to_string() == printed);
    REQUIRE(g.size() == f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto& a = f.node(static_cast<int>(k));
      const auto& b = g.node(static_cast<int>(k));
      REQUIRE(a.kind == b.kind);
      REQUIRE(a.interval == b.interval);
      REQUIRE(a.number == b.number);
      REQUIRE(a.signal == b.signal);
    }
    const auto ra = lgsst::stl::robustness_trace(f, view), rb = lgsst::stl::robustness_trace(g, view);
    for (std::size_t k = 0; k < ra.size(); ++k) REQUIRE(ra[k] == rb[k]);
  }
}

TEST_CASE("mutated and garbage input either parses or throws SpecError", "[stl]") {
  lgsst::Rng rng(31337);
  static const char alphabet[] = "()[],:!&|-><=+*/.0123456789e xyzFGU\n\tinfabsqrtmdu";
  int parsed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text = stltest::gen_formula(rng, 2);
    const int edits = static_cast<int>(rng.uniform_int(1, 4));
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const auto pos =
          static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(text.size()) - 1));
      const char c = alphabet[rng.uniform_int(0, static_cast<std::int64_t>(sizeof alphabet) - 2)];
      switch (rng.uniform_int(0, 2)) {
        case 0:
          text.erase(pos, 1);
          break;
        case 1:
          text.insert(pos, 1, c);
          break;
        default:
          text[pos] = c;
          break;
      }
    }
    INFO(text);
    try {
      const Formula f = parse(text, kXY);
      REQUIRE(parse(f.to_string(), kXY).to_string() == f.to_string());
      ++parsed;
    } catch (const lgsst::SpecError& e) {
      REQUIRE(std::string(e.what()).rfind("spec:", 0) == 0);
    }
  }
  REQUIRE(parsed > 500);  // both outcomes are exercised
  REQUIRE(parsed < 19000);
}
