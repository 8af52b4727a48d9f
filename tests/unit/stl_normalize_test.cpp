// Normalisation for the task layer (stl/normalize.hpp) and the keep-outs it lets the task layer see.

#include <cmath>
#include <lgsst/stl/stl.hpp>
#include <string>
#include <vector>

#include "catch.hpp"
#include "stl_test_support.hpp"

namespace {

const std::vector<std::string> kXY{"x", "y"};

std::string normal(const std::string& text) {
  return lgsst::stl::normalize(lgsst::stl::parse(text, kXY)).formula.to_string();
}

}  // namespace

TEST_CASE("normalisation rules on hand-written formulas", "[stl][normalize]") {
  CHECK(normal("!(x >= 1)") == "x < 1");
  CHECK(normal("!(x > 1 & y <= 2)") == "x <= 1 | y > 2");
  CHECK(normal("!!(x < 1)") == "x < 1");
  CHECK(normal("x >= 1 -> y >= 2") == "x < 1 | y >= 2");
  CHECK(normal("!(x >= 1 -> y >= 2)") == "x >= 1 & y < 2");
  CHECK(normal("!F[0,2](x >= 1)") == "G[0,2](x < 1)");
  CHECK(normal("!G[1,2](x >= 1)") == "F[1,2](x < 1)");
  CHECK(normal("G[0,5](x >= 1 & y >= 2)") == "G[0,5](x >= 1) & G[0,5](y >= 2)");
  CHECK(normal("F[0,5](x >= 1 | y >= 2)") == "F[0,5](x >= 1) | F[0,5](y >= 2)");
  CHECK(normal("!true") == "false");
  CHECK(normal("!((x >= 1) U[0,3] (y >= 1))") == "!(x >= 1 U[0,3] y >= 1)");
  CHECK(normal("x >= 1 & (y >= 1 & (x >= 2 & y >= 2))") == "x >= 1 & y >= 1 & x >= 2 & y >= 2");
  // G distributes inside a top-level chain: the pieces are top-level conjuncts, origin kept.
  const auto f = lgsst::stl::parse("F[0,3](x >= 1) & G(!(x >= 4 & x <= 5) & !(y >= 1)) ", kXY);
  const auto nf = lgsst::stl::normalize(f);
  REQUIRE(nf.conjuncts.size() == 3);
  CHECK(nf.formula.to_string(nf.conjuncts[1]) == "G(x < 4 | x > 5)");
  CHECK(nf.formula.to_string(nf.conjuncts[2]) == "G(y < 1)");
  CHECK(nf.origin[0] == f.child(f.root(), 0));
  CHECK(nf.origin[1] == f.child(f.root(), 1));
  CHECK(nf.origin[2] == f.child(f.root(), 1));
}

TEST_CASE("normalised formulas have exactly the robustness of the original on random traces",
          "[stl][normalize]") {
  // Every rule is exact (negation is -, & | are min max, F G max min over the same window), so the
  // values must be equal, not only their signs; the parser's text of the normal form re-parses.
  lgsst::Rng rng(77);
  int sign_changes = 0;
  for (int i = 0; i < 3000; ++i) {
    const std::string text = stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 5)));
    const auto f = lgsst::stl::parse(text, kXY);
    const auto nf = lgsst::stl::normalize(f);
    INFO(text << "  ->  " << nf.formula.to_string());
    REQUIRE(lgsst::stl::parse(nf.formula.to_string(), kXY).to_string() == nf.formula.to_string());
    for (int s = 0; s < 3; ++s) {
      const auto sig = stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 18)));
      const lgsst::stl::SignalView view{sig.t, sig.v, 2};
      const double want = lgsst::stl::robustness(f, view);
      const double got = lgsst::stl::robustness(nf.formula, view);
      REQUIRE(((std::isnan(want) && std::isnan(got)) || got == want));
      sign_changes += (want >= 0) != (got >= 0) ? 1 : 0;
    }
  }
  REQUIRE(sign_changes == 0);
}

TEST_CASE("keep-outs: !(box), the outside written out, discs, either side of the comparison",
          "[stl][normalize]") {
  using lgsst::stl::keep_outs;
  using lgsst::stl::normalize;
  using lgsst::stl::parse;
  const char* boxes[] = {
      "G[0,12](!(x >= 4 & x <= 6 & y >= 3 & y <= 7))", "G[0,12](x <= 4 | x >= 6 | y <= 3 | y >= 7)",
      "G[0,12](y > 7 | 4 > x | y < 3 | 6 < x)",        "G[0,12](!(abs(x - 5) <= 1 & abs(y - 5) <= 2))",
      "!F[0,12](x >= 4 & 6 >= x & y >= 3 & y <= 7)",
  };
  for (const char* text : boxes) {
    INFO(text);
    const auto k = keep_outs(normalize(parse(text, kXY)), 0, 1);
    REQUIRE(k.size() == 1);
    CHECK(k[0].region.kind == lgsst::Region::Kind::Box);
    CHECK(k[0].region.min == lgsst::Vec2(4, 3));
    CHECK(k[0].region.max == lgsst::Vec2(6, 7));
    CHECK(k[0].interval.a == 0.0);
    CHECK(k[0].interval.b == 12.0);
  }
  for (const char* text :
       {"G(!(dist((x,y),(2,3)) <= 0.5))", "G(dist((x,y),(2,3)) > 0.5)", "G(0.5 < dist((x,y),(2,3)))"}) {
    INFO(text);
    const auto k = keep_outs(normalize(parse(text, kXY)), 0, 1);
    REQUIRE(k.size() == 1);
    CHECK(k[0].region.kind == lgsst::Region::Kind::Circle);
    CHECK(k[0].region.center == lgsst::Vec2(2, 3));
    CHECK(k[0].region.radius == 0.5);
    CHECK(std::isinf(k[0].interval.b));
  }
  // A bound against the other signal is a half-plane: the outside of a convex polygon (y < x < 6,
  // 3 < y < 7), a keep-out since polygons are regions.
  {
    const auto k = keep_outs(normalize(parse("G(x <= y | x >= 6 | y <= 3 | y >= 7)", kXY)), 0, 1);
    REQUIRE(k.size() == 1);
    CHECK(k[0].region.kind == lgsst::Region::Kind::Polygon);
    CHECK(k[0].region.contains(lgsst::Vec2(5, 4)));
    CHECK(!k[0].region.contains(lgsst::Vec2(4, 5)));
  }
  // Not keep-outs: unbounded outside, an inside, a half-plane, a non-linear bound.
  for (const char* text :
       {"G(x <= 4 | y >= 7)", "G(x >= 4 & x <= 6 & y >= 3 & y <= 7)", "G(x > 4)",
        "G(x * y <= 4 | x >= 6 | y <= 3 | y >= 7)", "F[0,3](x < 4 | x > 6 | y < 3 | y > 7)"}) {
    INFO(text);
    CHECK(keep_outs(normalize(parse(text, kXY)), 0, 1).empty());
  }
}

TEST_CASE("guidance: keep-outs that hold for the whole lead path are obstacles, the rest is listed",
          "[stl][normalize]") {
  const std::vector<std::string> names{"x", "y", "theta"};
  // The first example: G[0,12] covers every goal window, so it is an obstacle.
  auto g = lgsst::stl::guidance(
      lgsst::stl::parse(
          "G[0,12](!(x >= 4 & x <= 6 & y >= 3 & y <= 7)) & F[0,12](x >= 8 & x <= 9 & y >= 4.5 & y <= 5.5)",
          names),
      0, 1);
  CHECK(g.fragment.goals.size() == 1);
  CHECK(g.lead_obstacles.size() == 1);
  CHECK(g.unguided.empty());
  // A keep-out that ends before the last deadline is time-varying: not an obstacle, but guided (the
  // schedule waits for it); one without an end that starts later cannot be waited for: listed.
  g = lgsst::stl::guidance(
      lgsst::stl::parse(
          "G[0,5](!(x >= 4 & x <= 6 & y >= 3 & y <= 7)) & F[0,12](x >= 8 & x <= 9 & y >= 4 & y <= 5) & "
          "G[3,inf](!(dist((x,y),(1,1)) <= 0.5))",
          names),
      0, 1);
  CHECK(g.keep_outs.size() == 2);
  CHECK(g.lead_obstacles.empty());
  REQUIRE(g.timed_obstacles.size() == 1);
  CHECK(g.timed_obstacles[0].interval.b == 5.0);
  CHECK(g.unguided == std::vector<std::string>{"G[3,inf](!(dist((x, y), (1, 1)) <= 0.5))"});
  // Two keep-outs in one conjunct: guided; a keep-out with a non-spatial piece: listed whole.
  g = lgsst::stl::guidance(
      lgsst::stl::parse("F(dist((x,y),(9,9)) <= 0.5) & G(!(dist((x,y),(2,2)) <= 1) & "
                        "!(dist((x,y),(5,5)) <= 1)) & G(!(dist((x,y),(7,7)) <= 1) & theta <= 1)",
                        names),
      0, 1);
  CHECK(g.lead_obstacles.size() == 3);
  CHECK(g.unguided == std::vector<std::string>{"G(!(dist((x, y), (7, 7)) <= 1) & theta <= 1)"});
}
