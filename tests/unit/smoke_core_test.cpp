#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/core/random.hpp>

#include <string>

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

TEST_CASE("printable escapes control characters and first_control_character finds them", "[core]") {
  using lgsst::first_control_character;
  using lgsst::printable;
  REQUIRE(printable("plain ASCII, UTF-8 \xc3\xa9 and tab-free") ==
          "plain ASCII, UTF-8 \xc3\xa9 and tab-free");
  REQUIRE(printable(std::string("a\0b", 3)) == "a\\u0000b");
  REQUIRE(printable("\x01\x1f\x7f\t\n") == "\\u0001\\u001f\\u007f\\u0009\\u000a");
  REQUIRE(printable(" ~") == " ~");  // 0x20 and 0x7e are printable: the range ends are right
  REQUIRE(first_control_character("no control") == nullptr);
  const std::string line(
      "a\tb\x01"
      "c",
      5);
  REQUIRE(first_control_character(line) == line.data() + 1);  // the tab, when none is allowed
  REQUIRE(first_control_character(line, "\t") == line.data() + 3);
  REQUIRE(first_control_character(line, "\t\x01") == nullptr);
  const std::string nul("x\0", 2);
  REQUIRE(first_control_character(nul, "\t\r") == nul.data() + 1);  // a NUL is never in a C-string list
  REQUIRE(first_control_character("\x7f") != nullptr);
}
