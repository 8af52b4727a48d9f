#include <lgsst/core/error.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>

#include "catch.hpp"

TEST_CASE("Rng is deterministic and in range", "[core]") {
  lgsst::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform01();
    REQUIRE(x == b.uniform01());
    differs = differs || (x != c.uniform01());
    REQUIRE(x >= 0.0);
    REQUIRE(x < 1.0);
  }
  REQUIRE(differs);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) {
    const auto k = a.uniform_int(-1, 1);
    REQUIRE(k >= -1);
    REQUIRE(k <= 1);
    ++counts[k + 1];
  }
  for (int n : counts) REQUIRE(n > 9000);
}

TEST_CASE("wrap_angle and regions", "[core]") {
  using lgsst::Vec2;
  REQUIRE(lgsst::wrap_angle(3.5 * 3.141592653589793) == Approx(-0.5 * 3.141592653589793));
  REQUIRE(lgsst::wrap_angle(0.25) == Approx(0.25));
  const auto disc = lgsst::Region::circle(Vec2(1, 1), 0.5);
  REQUIRE(disc.contains(Vec2(1.2, 1.2)));
  REQUIRE(disc.distance(Vec2(3, 1)) == Approx(1.5));
  const auto box = lgsst::Region::box(Vec2(0, 0), Vec2(2, 1));
  REQUIRE(box.distance(Vec2(3, 2)) == Approx(std::sqrt(2.0)));
  REQUIRE(box.distance(Vec2(1, 0.5)) == 0.0);
  REQUIRE(lgsst::point_segment_distance(Vec2(1, 1), Vec2(0, 0), Vec2(2, 0)) == Approx(1.0));
}

TEST_CASE("errors carry their position", "[core]") {
  const lgsst::SpecError e(2, 7, "expected ')'");
  REQUIRE(std::string(e.what()) == "spec:2:7: expected ')'");
  const lgsst::ProblemError p("/robot/wheelbase", "must be > 0, got -1");
  REQUIRE(std::string(p.what()) == "/robot/wheelbase: must be > 0, got -1");
}
