// Extraction of the paper's fragment (timed goals) from parsed specifications.
#include <lgsst/core/random.hpp>
#include <lgsst/stl/fragment.hpp>
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "catch.hpp"
#include "stl_test_support.hpp"

using lgsst::Region;
using lgsst::Vec2;
using lgsst::stl::extract_fragment;
using lgsst::stl::Kind;
using lgsst::stl::parse;

namespace {

const std::vector<std::string> kXYT = {"x", "y", "theta"};

lgsst::stl::Fragment frag(const std::string& spec, const std::vector<std::string>& names = kXYT) {
  const auto f = parse(spec, names);
  std::size_t xi = 0, yi = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "x") xi = i;
    if (names[i] == "y") yi = i;
  }
  return extract_fragment(f, xi, yi);
}

void require_circle(const lgsst::TimedGoal& g, double cx, double cy, double r, double a, double b) {
  REQUIRE(g.region.kind == Region::Kind::Circle);
  REQUIRE(g.region.center.x() == cx);
  REQUIRE(g.region.center.y() == cy);
  REQUIRE(g.region.radius == r);
  REQUIRE(g.a == a);
  REQUIRE(g.b == b);
}

void require_box(const lgsst::TimedGoal& g, double x0, double y0, double x1, double y1) {
  REQUIRE(g.region.kind == Region::Kind::Box);
  REQUIRE(g.region.min.x() == Approx(x0));
  REQUIRE(g.region.min.y() == Approx(y0));
  REQUIRE(g.region.max.x() == Approx(x1));
  REQUIRE(g.region.max.y() == Approx(y1));
}

}  // namespace

TEST_CASE("fragment of the three paper specifications", "[stl]") {
  const double inf = lgsst::kInf;
  {
    const auto fr = frag("F(dist((x,y),(5,4)) <= 0.3) & F(dist((x,y),(10,4)) <= 0.3)");
    REQUIRE(fr.goals.size() == 2);
    REQUIRE(fr.other_conjuncts.empty());
    require_circle(fr.goals[0], 5, 4, 0.3, 0, inf);
    require_circle(fr.goals[1], 10, 4, 0.3, 0, inf);
    REQUIRE_FALSE(fr.goals[0].bounded());
  }
  {
    const std::string exp2 =
        "F[0,3](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3) & "
        "F[20,40](dist((x,y),(10,4)) <= 0.3) & "
        "F[35,65](dist((x,y),(10,1)) <= 0.3)";
    const auto f = parse(exp2, kXYT);
    const auto fr = extract_fragment(f, 0, 1);
    REQUIRE(fr.goals.size() == 4);
    REQUIRE(fr.other_conjuncts.empty());
    require_circle(fr.goals[0], 0.5, 4, 0.3, 0, 3);
    require_circle(fr.goals[1], 5, 4, 0.3, 6, 20);
    require_circle(fr.goals[2], 10, 4, 0.3, 20, 40);
    require_circle(fr.goals[3], 10, 1, 0.3, 35, 65);
    for (const auto& g : fr.goals) {
      REQUIRE(f.node(g.formula_node).kind == Kind::Eventually);
      REQUIRE(f.node(g.formula_node).interval.a == g.a);
    }
    REQUIRE(f.to_string(fr.goals[1].formula_node) == "F[6,20](dist((x, y), (5, 4)) <= 0.3)");
  }
  {
    const std::string exp3 =
        "F[0,2](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3) & F[20,30](dist((x,y),(4,1)) "
        "<= 0.3) & "
        "F[25,90](dist((x,y),(1,1)) <= 0.3) & F[30,120](dist((x,y),(1.25,3.5)) <= 0.3) & "
        "F[35,150](dist((x,y),(4,6)) <= 0.3)";
    const auto fr = frag(exp3);
    REQUIRE(fr.goals.size() == 6);
    require_circle(fr.goals[4], 1.25, 3.5, 0.3, 30, 120);
    require_circle(fr.goals[5], 4, 6, 0.3, 35, 150);
  }
}

TEST_CASE("disc spellings, boxes and abs() boxes are goals", "[stl]") {
  require_circle(frag("F[1,2](dist((x,y),(1,2)) < 0.5)").goals.at(0), 1, 2, 0.5, 1, 2);
  require_circle(frag("eventually[1:2](0.5 >= dist((x,y),(1,2)))").goals.at(0), 1, 2, 0.5, 1, 2);
  require_circle(frag("F(0.5 > dist((x, y), (-1, 2 * 1.5)))").goals.at(0), -1, 3, 0.5, 0, lgsst::kInf);
  require_box(frag("F[0,5](x >= 1 & x <= 2 & y >= 3 & y <= 4)").goals.at(0), 1, 3, 2, 4);
  require_box(frag("F((y <= 4 & 1 <= x) & (3 < y & (x < 2)))").goals.at(0), 1, 3, 2, 4);
  require_box(frag("F(2 >= x & 4 > y & x > 1 & y >= 3 & x <= 5)").goals.at(0), 1, 3, 2,
              4);  // tightest bounds
  require_box(frag("F[0,5](abs(x - 1.5) <= 0.5 & abs(y - 3.5) <= 0.5)").goals.at(0), 1, 3, 2, 4);
  require_box(frag("F(0.5 >= abs(y - 3.5) & abs(x + 1) < 0.25)").goals.at(0), -1.25, 3, -0.75, 4);
  require_box(frag("F(abs(x) <= 1 & y >= 0 & y <= 1)").goals.at(0), -1, 0, 1, 1);
  // Signal order is taken from the indices, not the names' positions.
  const auto fr = frag("F(dist((x,y),(7,8)) <= 1)", {"theta", "y", "x"});
  require_circle(fr.goals.at(0), 7, 8, 1, 0, lgsst::kInf);
}

TEST_CASE("a disc written as a distance any other way, and squares written with max", "[stl][fragment]") {
  // dist with its points or coordinates swapped: exact.
  require_circle(frag("F(dist((1,2),(x,y)) <= 0.5)").goals.at(0), 1, 2, 0.5, 0, lgsst::kInf);
  require_circle(frag("F(dist((y,x),(2,1)) <= 0.5)").goals.at(0), 1, 2, 0.5, 0, lgsst::kInf);
  require_circle(frag("F(0.5 > dist((2,1),(y,x)))").goals.at(0), 1, 2, 0.5, 0, lgsst::kInf);
  // Squared distances, square roots and mixed points: by completing the square.
  auto circle = [](const std::string& spec, double cx, double cy, double r) {
    INFO(spec);
    const auto fr = frag(spec);
    REQUIRE(fr.goals.size() == 1);
    const Region& g = fr.goals[0].region;
    REQUIRE(g.kind == Region::Kind::Circle);
    CHECK(g.center.x() == Approx(cx).margin(1e-12));
    CHECK(g.center.y() == Approx(cy).margin(1e-12));
    CHECK(g.radius == Approx(r));
  };
  circle("F[1,2]((x - 1)*(x - 1) + (y - 2)*(y - 2) <= 0.25)", 1, 2, 0.5);
  circle("F(sqrt((x - 1)*(x - 1) + (y - 2)*(y - 2)) < 0.5)", 1, 2, 0.5);
  circle("F(0.5 >= sqrt((1 - x)*(1 - x) + (2 - y)*(2 - y)))", 1, 2, 0.5);
  circle("F(x*x + y*y <= 4)", 0, 0, 2);
  circle("F(4 >= (2 - x)*(2 - x) + y*y)", 2, 0, 2);
  circle("F(2*((x + 1)*(x + 1) + (y - 2)*(y - 2)) <= 0.5)", -1, 2, 0.5);
  circle("F(x*x - 2*x + y*y <= 3)", 1, 0, 2);
  circle("F((x - 3)*(x - 3) <= 1 - (y - 4)*(y - 4))", 3, 4, 1);
  circle("F(dist((x, 3), (1, y)) <= 0.5)", 1, 3, 0.5);
  circle("F(dist((x - 1, y), (0, 2)) <= 0.5)", 1, 2, 0.5);
  circle("F((x - sqrt(4))*(x - abs(-2)) + y*y <= min(9, 16))", 2, 0, 3);
  // Not discs: an ellipse, a product, an empty disc, a root of what goes negative (NaN inside), a
  // distance over another signal, the outside of a disc.
  CHECK(frag("F((x - 1)*(x - 1) + 2*(y - 2)*(y - 2) <= 1)").goals.empty());
  CHECK(frag("F(x*y <= 1)").goals.empty());
  CHECK(frag("F((x - 1)*(x - 1) + (y - 2)*(y - 2) <= -1)").goals.empty());
  CHECK(frag("F(sqrt(x*x + y*y - 4) <= 1)").goals.empty());
  CHECK(frag("F(dist((x, theta), (1, 0)) <= 1)").goals.empty());
  CHECK(frag("F(x*x + y*y >= 4)").goals.empty());
  CHECK(frag("F(sqrt(x*x + y*y) <= -1)").goals.empty());
  // max(...) <= r and min(...) >= r bound both operands: boxes.
  require_box(frag("F(max(abs(x - 1.5), abs(y - 3.5)) <= 0.5)").goals.at(0), 1, 3, 2, 4);
  require_box(frag("F(0.5 >= max(abs(y - 3.5), abs(x - 1.5)))").goals.at(0), 1, 3, 2, 4);
  require_box(frag("F(min(x, y) >= 1 & max(x, y) <= 2)").goals.at(0), 1, 1, 2, 2);
  require_box(frag("F(max(max(x, -x), abs(y - 1)) <= 1)").goals.at(0), -1, 0, 1, 2);
  // ... and not the other way round: the outside of a square, a cross.
  CHECK(frag("F(max(abs(x - 1), abs(y - 2)) >= 0.5)").goals.empty());
  CHECK(frag("F(min(abs(x), abs(y)) <= 1)").goals.empty());
  // Keep-outs in the same spellings: the outside of a disc, of a square.
  const auto f = parse(
      "G(!((x - 5)*(x - 5) + (y - 5)*(y - 5) <= 1)) & G(max(abs(x - 5), abs(y - 5)) > 1) & "
      "G(sqrt((x - 5)*(x - 5) + (y - 5)*(y - 5)) >= 1)",
      kXYT);
  const auto k = lgsst::stl::keep_outs(lgsst::stl::normalize(f), 0, 1);
  REQUIRE(k.size() == 3);
  CHECK(k[0].region.kind == Region::Kind::Circle);
  CHECK(k[1].region.kind == Region::Kind::Box);
  CHECK(k[2].region.kind == Region::Kind::Circle);
  for (const auto& ko : k) {
    CHECK(ko.region.contains(Vec2(5.5, 5.5)));
    CHECK(!ko.region.contains(Vec2(6.5, 5)));
  }
  CHECK(lgsst::stl::guidance(f, 0, 1).unguided.empty());
}

TEST_CASE("goals cut to the workspace: half-planes, strips and quadrants are goals", "[stl][fragment]") {
  const lgsst::stl::Clip ws{Vec2(0, 0), Vec2(10, 10)};
  const auto f = parse(
      "F[0,10](x >= 9) & F[0,20](min(x - 3, y - 9) >= 0) & F[0,30](y >= 2 & y <= 3) & F[0,40](x + y >= 15) & "
      "F[0,50](x >= 9 & x <= 12 & y >= 1 & y <= 2)",
      kXYT);
  CHECK(extract_fragment(f, 0, 1).goals.size() == 1);  // unclipped: only the bounded box
  const auto g = extract_fragment(f, 0, 1, ws).goals;
  REQUIRE(g.size() == 5);
  require_box(g[0], 9, 0, 10, 10);
  require_box(g[1], 3, 9, 10, 10);
  require_box(g[2], 0, 2, 10, 3);
  CHECK(g[3].region.kind == Region::Kind::Polygon);  // the triangle (5,10), (10,5), (10,10)
  CHECK(g[3].region.contains(Vec2(9, 9)));
  CHECK(!g[3].region.contains(Vec2(6, 6)));
  require_box(g[4], 9, 1, 12, 2);  // a bounded box stays as written, even where it leaves the workspace
  // Outside the workspace: no goal.
  CHECK(extract_fragment(parse("F(x >= 11)", kXYT), 0, 1, ws).goals.empty());
}

TEST_CASE("responses: G(T -> phi) keeps the lead path out of T, nothing else does", "[stl][fragment]") {
  const auto f = parse(
      "G[0,20](dist((x,y),(3,3)) <= 1 -> F[0,4](x >= 8 & x <= 9 & y >= 8 & y <= 9)) & "
      "G(x >= 1 & x <= 2 & y >= 5 & y <= 6 -> theta <= 1) & "
      "G(theta <= 1 -> F[0,4](dist((x,y),(3,3)) <= 1)) & G(x >= 5 -> theta <= 1) & "
      "F[0,30](dist((x,y),(8,2)) <= 0.5)",
      kXYT);
  const auto nf = lgsst::stl::normalize(f);
  const auto r = lgsst::stl::response_keep_outs(nf, 0, 1);
  REQUIRE(r.size() == 2);  // a trigger that is no region (theta, a half-plane x >= 5): none
  CHECK(r[0].region.kind == Region::Kind::Circle);
  CHECK(r[0].region.center == Vec2(3, 3));
  CHECK(r[0].interval.b == 20.0);
  CHECK(r[1].region.kind == Region::Kind::Box);
  CHECK(r[1].region.contains(Vec2(1.5, 5.5)));
  CHECK(std::isinf(r[1].interval.b));
  CHECK(lgsst::stl::keep_outs(nf, 0, 1).empty());  // not keep-outs of their own
  const auto g = lgsst::stl::guidance(f, 0, 1);
  CHECK(g.lead_obstacles.size() == 1);   // G(...): for the whole lead path
  CHECK(g.timed_obstacles.size() == 1);  // G[0,20] ends before the goal's window (30)
  CHECK(g.unguided.size() == 2);
  // A plain keep-out written as a disjunction is read whole by keep_outs, not as a response.
  const auto box = lgsst::stl::normalize(parse("G(x <= 1 | x >= 2 | y <= 1 | y >= 2)", kXYT));
  CHECK(lgsst::stl::keep_outs(box, 0, 1).size() == 1);
  CHECK(lgsst::stl::response_keep_outs(box, 0, 1).empty());
}

TEST_CASE("chains of G are read folded: keep-outs, responses and stay-withins of G[a,b] G[c,d]",
          "[stl][fragment]") {
  const auto f = parse(
      "G[0,5] G[0,10] !(x >= 4 & x <= 5 & y >= 4 & y <= 6) & G G (dist((x,y),(8,8)) >= 1) & "
      "G[1,2] G[3,4] (x <= 9 & y <= 9) & G[0,5] G[2,5](dist((x,y),(2,8)) <= 1 -> F[0,3](theta <= 1)) & "
      "F[0,30](dist((x,y),(8,2)) <= 0.5)",
      kXYT);
  const auto g = lgsst::stl::guidance(f, 0, 1);
  CHECK(g.unguided.empty());
  REQUIRE(g.lead_obstacles.size() == 1);  // G G: G[0, inf], the whole lead path
  CHECK(g.lead_obstacles[0].center == Vec2(8, 8));
  REQUIRE(g.timed_obstacles.size() == 2);
  CHECK(g.timed_obstacles[0].region.kind == Region::Kind::Box);
  CHECK(g.timed_obstacles[0].interval == lgsst::stl::Interval{0, 15});
  CHECK(g.timed_obstacles[1].region.center == Vec2(2, 8));  // the response's trigger
  CHECK(g.timed_obstacles[1].interval == lgsst::stl::Interval{2, 10});
  REQUIRE(g.stay_within.size() == 1);
  CHECK(g.stay_within[0].interval == lgsst::stl::Interval{4, 6});
  CHECK(g.stay_within[0].hi == Vec2(9, 9));
  // A chain is read to its first node of another kind; the fold's parts.
  const auto c = parse("G[1,2] G[0,inf] F[1,1] (x >= 1)", kXYT);
  const auto chain = lgsst::stl::fold_chain(c, c.root(), Kind::Always);
  CHECK(chain.depth == 2);
  CHECK(chain.interval.a == 1.0);
  CHECK(std::isinf(chain.interval.b));
  CHECK(c.node(chain.body).kind == Kind::Eventually);
  CHECK(lgsst::stl::fold_chain(c, c.root(), Kind::Eventually).depth == 0);
}

TEST_CASE("a folded G asks no less than its chain, a folded F lets no visit out (random signals)",
          "[stl][fragment]") {
  // On samples (FORMATS.md 2) G[a,b] G[c,d] phi looks at instants in [a+c, b+d] only, so
  // rho(G[a+c,b+d] phi) <= rho(G[a,b] G[c,d] phi), and F the other way round: what makes the guidance
  // read from a folded chain sound (a keep-out kept, a visit in the folded window).
  lgsst::Rng rng(2027);
  const char* const bounds[] = {"0", "0.25", "0.5", "1", "1.5", "2", "3"};
  for (int trial = 0; trial < 400; ++trial) {
    std::string w[2];
    double lo = 0, hi = 0;
    for (auto& iv : w) {
      std::string a = stltest::one_of(rng, bounds), b = stltest::one_of(rng, bounds);
      if (std::stod(a) > std::stod(b)) std::swap(a, b);
      if (rng.bernoulli(0.2)) b = "inf";
      lo += std::stod(a);
      hi += b == "inf" ? stltest::kInf : std::stod(b);
      iv = "[" + a + "," + b + "]";
    }
    const std::string phi = "(" + stltest::gen_pred(rng) + ")";
    const std::string folded =
        "[" + std::to_string(lo) + "," + (std::isinf(hi) ? "inf" : std::to_string(hi)) + "]";
    const auto sig = stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 14)));
    const std::vector<std::string> xy{"x", "y"};
    auto rho = [&](const std::string& text) {
      const auto f = parse(text, xy);
      return stltest::brute(f, f.root(), sig.t, sig.v, 2)[0];
    };
    INFO(w[0] << " " << w[1] << " " << phi);
    CHECK(rho("G" + folded + phi) <= rho("G" + w[0] + " G" + w[1] + phi));
    CHECK(rho("F" + w[0] + " F" + w[1] + phi) <= rho("F" + folded + phi));
  }
}

TEST_CASE("the regions of random disc and square spellings agree with their formula's robustness",
          "[stl][fragment]") {
  // Oracle: the offline robustness of the region's formula at one sample is >= 0 exactly inside.
  lgsst::Rng rng(23);
  auto num = [](double v) { return "(" + std::to_string(v) + ")"; };
  for (int trial = 0; trial < 200; ++trial) {
    const double cx = rng.uniform(-20, 20), cy = rng.uniform(-20, 20), r = rng.uniform(0.2, 3.0);
    const std::string dx = "(x - " + num(cx) + ")", dy = "(y - " + num(cy) + ")";
    const std::string ex = "(" + num(cx) + " - x)", ey = "(" + num(cy) + " - y)";
    const double s = rng.uniform(0.5, 4.0);
    const std::vector<std::string> spellings = {
        dx + "*" + dx + " + " + dy + "*" + dy + " <= " + num(r * r),
        "sqrt(" + ey + "*" + ey + " + " + dx + "*" + dx + ") < " + num(r),
        num(s) + " * (" + dx + "*" + ex + " + " + dy + "*" + ey + ") >= " + num(-s * r * r),
        "x*x + y*y - " + num(2 * cx) + "*x - " + num(2 * cy) + "*y <= " + num(r * r - cx * cx - cy * cy),
        "dist((y, x), (" + num(cy) + ", " + num(cx) + ")) <= " + num(r),
        "max(abs(" + dx + "), abs(" + dy + ")) <= " + num(r),
        num(r) + " >= max(abs(" + ey + "), max(" + dx + ", " + ex + "))",
        "min(x - " + num(cx - r) + ", " + num(cy + r) + " - y) >= 0 & max(x - " + num(cx) + ", 2 * (y - " +
            num(cy) + ") - " + num(r) + ") <= " + num(r) + " & 2 * (y - " + num(cy) + ") >= " + num(-2 * r),
    };
    const std::string& body = spellings[static_cast<std::size_t>(trial) % spellings.size()];
    const auto f = parse(body, kXYT);
    const auto region = lgsst::stl::detail::region_of(f, f.root(), 0, 1);
    INFO("trial " << trial << ": " << body);
    REQUIRE(region.has_value());
    int inside = 0;
    for (int k = 0; k < 80; ++k) {
      const Vec2 p(cx + rng.uniform(-1.6 * r, 1.6 * r), cy + rng.uniform(-1.6 * r, 1.6 * r));
      const std::vector<double> t{0.0}, v{p.x(), p.y(), 0.0};
      const double rho = lgsst::stl::robustness(f, lgsst::stl::SignalView{t, v, 3});
      if (std::abs(rho) < 1e-6) continue;  // on the boundary
      INFO("at (" << p.x() << ", " << p.y() << "), robustness " << rho);
      CHECK(region->contains(p) == (rho > 0));
      inside += rho > 0;
    }
    CHECK(inside > 0);
  }
}

TEST_CASE("conjuncts outside the fragment are reported by node id", "[stl]") {
  const std::vector<std::string> others = {
      "G(!(x >= 2.1 & x <= 2.5 & y >= 0.5 & y <= 2.5))",
      "F(dist((x,y),(1,2)) >= 0.3)",           // outside a disc
      "F(dist((x,y),(1,y)) <= 0.3)",           // non-constant centre
      "F(dist((x,y,theta),(1,2,3)) <= 0.3)",   // 3-D
      "F(dist((x,y),(1,2)) <= -0.3)",          // negative radius
      "F(x >= 1)",                             // half-plane
      "F(x >= 1 & x <= 2 & y >= 3)",           // unbounded box
      "F(x >= 2 & x <= 1 & y >= 0 & y <= 1)",  // empty box
      "F(x >= 1 & x <= 2 & y >= 0 & y <= 1 & theta <= 1)",
      "F(x >= 1 & x <= 2 & (y >= 0 | y <= 1))",
      "F(abs(x - y) <= 1 & y >= 0 & y <= 1)",
      "F(F(dist((x,y),(1,2)) <= 0.3))",
      "G[0,5](dist((x,y),(1,2)) <= 0.3)",
      "x >= 0",
      "true",
      "x >= 0 U[0,2] y >= 1",
  };
  for (const auto& spec : others) {
    INFO(spec);
    const auto f = parse(spec, kXYT);
    const auto fr = extract_fragment(f, 0, 1);
    REQUIRE(fr.goals.empty());
    REQUIRE(fr.other_conjuncts == std::vector<int>{f.root()});
  }
  const auto f = parse(
      "F[0,3](dist((x,y),(0.5,4)) <= 0.3) & (G(!(x >= 2 & x <= 3 & y >= 0 & y <= 1)) & F(abs(x - 1) <= 0.5 & "
      "abs(y - 1) <= 0.5)) & "
      "x >= 0",
      kXYT);
  const auto fr = extract_fragment(f, 0, 1);
  REQUIRE(fr.goals.size() == 2);
  require_circle(fr.goals[0], 0.5, 4, 0.3, 0, 3);
  require_box(fr.goals[1], 0.5, 0.5, 1.5, 1.5);
  REQUIRE(fr.other_conjuncts.size() == 2);
  REQUIRE(f.to_string(fr.other_conjuncts[0]) == "G(!(x >= 2 & x <= 3 & y >= 0 & y <= 1))");
  REQUIRE(f.to_string(fr.other_conjuncts[1]) == "x >= 0");
  // A disjunction at the top is one non-goal conjunct.
  const auto g = parse("F(dist((x,y),(1,2)) <= 1) | F(dist((x,y),(3,2)) <= 1)", kXYT);
  REQUIRE(extract_fragment(g, 0, 1).goals.empty());
  REQUIRE(extract_fragment(lgsst::stl::Formula{}, 0, 1).goals.empty());
}

TEST_CASE("convex polygons: conjunctions of half-planes linear in x and y", "[stl][fragment]") {
  // A triangle, its half-planes in several written forms.
  const auto g = frag("F[0,10](x + y <= 9 & 2 <= x & y - 3 >= 0)");
  REQUIRE(g.goals.size() == 1);
  const Region& t = g.goals[0].region;
  REQUIRE(t.kind == Region::Kind::Polygon);
  REQUIRE(t.vertex_count == 3);
  CHECK(t.min.x() == Approx(2));
  CHECK(t.min.y() == Approx(3));
  CHECK(t.max.x() == Approx(6));
  CHECK(t.max.y() == Approx(7));
  CHECK(t.contains(Vec2(3, 4)));
  CHECK(!t.contains(Vec2(5, 5)));  // x + y = 10
  CHECK(t.distance(Vec2(5, 5)) == Approx(std::sqrt(0.5)));
  CHECK(t.distance(Vec2(0, 3)) == Approx(2));
  // Axis-aligned bounds stay a box; scaled and divided forms are linear too.
  CHECK(frag("F(x >= 1 & x <= 2 & y >= 1 & y <= 2)").goals[0].region.kind == Region::Kind::Box);
  CHECK(frag("F((x + y) / 2 <= 4.5 & -x <= -2 & 3 * (y - 3) >= 0)").goals[0].region.kind ==
        Region::Kind::Polygon);
  // Unbounded, empty, non-linear, or more than kMaxPolygonVertices half-planes: no region.
  CHECK(frag("F(x + y <= 9 & x >= 2)").goals.empty());
  CHECK(frag("F(x + y <= 1 & x >= 2 & y >= 3)").goals.empty());
  CHECK(frag("F(x * y <= 9 & x >= 2 & y >= 3)").goals.empty());
  // The keep-out: !(polygon) and its normal form written out.
  const auto f = parse("G(!(x + y <= 9 & 2 <= x & y >= 3)) & G(x + y > 9 | x < 2 | y < 3)", kXYT);
  const auto k = lgsst::stl::keep_outs(lgsst::stl::normalize(f), 0, 1);
  REQUIRE(k.size() == 2);
  for (const auto& ko : k) {
    REQUIRE(ko.region.kind == Region::Kind::Polygon);
    CHECK(ko.region.contains(Vec2(3, 4)));
    CHECK(!ko.region.contains(Vec2(1, 4)));
  }
}

TEST_CASE("convex polygons agree with the robustness of their formula (random half-planes)",
          "[stl][fragment]") {
  // Oracle: the offline robustness of the region's formula at one sample is >= 0 exactly inside.
  lgsst::Rng rng(11);
  int polygons = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 3 + static_cast<int>(rng.uniform01() * 5);  // 3..7 half-planes
    std::string body;
    for (int k = 0; k < m; ++k) {
      // A half-plane through a point near (5, 5) with a random outward normal: n . p <= n . q.
      const double ang = rng.uniform(-3.14159, 3.14159), d = rng.uniform(0.5, 3.0);
      const double nx = std::cos(ang), ny = std::sin(ang);
      const double c = nx * (5 + d * nx) + ny * (5 + d * ny);
      body += (k ? " & " : "") + std::to_string(nx) + " * x + " + std::to_string(ny) +
              " * y <= " + std::to_string(c);
    }
    const auto f = parse(body, kXYT);
    const auto r = lgsst::stl::detail::region_of(f, f.root(), 0, 1);
    if (!r) continue;  // unbounded
    ++polygons;
    REQUIRE(r->kind == Region::Kind::Polygon);
    REQUIRE(r->contains(r->center));
    const Region wide = lgsst::grown(*r, 0.4);
    for (int s = 0; s < 60; ++s) {
      const Vec2 p(rng.uniform(0, 10), rng.uniform(0, 10));
      const std::vector<double> t{0.0}, v{p.x(), p.y(), 0.0};
      const double rho = lgsst::stl::robustness(f, lgsst::stl::SignalView{t, v, 3});
      if (std::abs(rho) < 1e-6) continue;  // on an edge
      INFO("trial " << trial << ": " << body << " at (" << p.x() << ", " << p.y() << ")");
      CHECK(r->contains(p) == (rho > 0));
      CHECK((r->distance(p) == 0) == (rho > 0));
      // The grown polygon holds every point within 0.4 of the polygon.
      if (r->distance(p) <= 0.4) CHECK(wide.contains(p));
    }
  }
  CHECK(polygons > 100);
}

TEST_CASE("allowed_speed reads the speed caps of G conjuncts that hold for the whole lead path",
          "[stl][fragment]") {
  const std::vector<std::string> names{"x", "y", "theta", "v", "steer"};
  const std::vector<lgsst::TimedGoal> goals =
      extract_fragment(parse("F[0,20](dist((x,y),(5,5)) <= 0.5)", names), 0, 1).goals;
  REQUIRE(goals.size() == 1);
  auto window = [&](const std::string& spec) {
    return lgsst::stl::allowed_speed(parse(spec, names), 3, goals);
  };
  const double inf = lgsst::kInf;
  using W = std::array<double, 2>;
  CHECK(window("F[0,20](x >= 5)") == W{-inf, inf});
  CHECK(window("F[0,20](x >= 5) & G(v <= 0.88)") == W{-inf, 0.88});
  CHECK(window("G(v <= 1.5) & F[0,20](x >= 5) & G(-0.25 <= v)") == W{-0.25, 1.5});
  CHECK(window("G[0,30](v < 1 & v > -0.5)") == W{-0.5, 1});       // strict bounds compare as closed
  CHECK(window("G(0.5 >= v) & G(2 * v >= -1)") == W{-0.5, 0.5});  // either side, a scale
  CHECK(window("G(-v <= 0.4)") == W{-0.4, inf});                  // a negative coefficient flips it
  CHECK(window("G(abs(v) <= 0.7)") == W{-0.7, 0.7});
  CHECK(window("G(0.7 > abs(v))") == W{-0.7, 0.7});
  CHECK(window("G(v <= 2) & G(v <= 1)") == W{-inf, 1});  // the tighter of two
  // Not for the whole lead path (20 s): a later start, an earlier end. Not a speed bound alone: with
  // x, inside an |, of another signal, not affine, or under a negation.
  for (const std::string spec : {"G[1,30](v <= 1)", "G[0,10](v <= 1)", "G(v <= 1 & x >= 0)",
                                 "G(v <= 1 | x >= 3)", "G(steer <= 0.2)", "G(v * v <= 1)", "G(!(v > 1))",
                                 "F[0,20](v <= 1)", "G(v - x <= 1)", "G(abs(v - 1) <= 1)", "G(0 * v <= 1)"}) {
    INFO(spec);
    CHECK(window(spec) == W{-inf, inf});
  }
  // Inside a disjunction at the top: not a cap of every branch.
  CHECK(window("G(v <= 1) | F[0,20](x >= 5)") == W{-inf, inf});
  // A cap under a conjunction inside G joins the others; an empty intersection is kept as it is.
  CHECK(window("G((v <= 1 & v >= 0.5) & v <= 0.8)") == W{0.5, 0.8});
  CHECK(window("G(v <= -1) & G(v >= 1)") == W{1, -1});
  // Without goals only an unbounded G covers the lead path.
  CHECK(lgsst::stl::allowed_speed(parse("G(v <= 1) & G[0,5](v >= -1)", names), 3, {}) == W{-inf, 1});

  // Oracle: over random affine atoms a v + b (op) c v + d, a speed inside the window is exactly one
  // where the atom's robustness is >= 0 (off the boundary).
  lgsst::Rng rng(41);
  auto num = [](double v) { return "(" + std::to_string(v) + ")"; };
  const char* ops[] = {"<=", "<", ">=", ">"};
  for (int trial = 0; trial < 300; ++trial) {
    const double a = rng.uniform(-2, 2), b = rng.uniform(-2, 2), c = rng.uniform(-2, 2),
                 d = rng.uniform(-2, 2);
    if (std::abs(a - c) < 0.05) continue;
    const std::string atom =
        num(a) + " * v + " + num(b) + " " + ops[trial % 4] + " " + num(c) + " * v + " + num(d);
    const auto f = parse("G(" + atom + ")", names);
    const W w = lgsst::stl::allowed_speed(f, 3, goals);
    INFO("trial " << trial << ": " << atom << " window [" << w[0] << ", " << w[1] << "]");
    REQUIRE((std::isinf(w[0]) != std::isinf(w[1])));  // one side bounded
    const auto body = parse(atom, names);
    for (int k = 0; k < 40; ++k) {
      const double v = rng.uniform(-5, 5);
      const std::vector<double> t{0.0}, s{0.0, 0.0, 0.0, v, 0.0};
      const double rho = lgsst::stl::robustness(body, lgsst::stl::SignalView{t, s, 5});
      if (std::abs(rho) < 1e-9) continue;
      CHECK((v >= w[0] && v <= w[1]) == (rho > 0));
    }
  }
}
