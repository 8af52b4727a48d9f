// Task templates (task/templates.hpp): which conjuncts become goals, with which windows.

#include <cmath>
#include <lgsst/core/random.hpp>
#include <lgsst/stl/stl.hpp>
#include <lgsst/task/templates.hpp>
#include <string>
#include <utility>
#include <vector>

#include "catch.hpp"

namespace {

const std::vector<std::string> kNames{"x", "y", "theta"};

lgsst::task::Tasks compile(const std::string& text) {
  return lgsst::task::compile(lgsst::stl::parse(text, kNames), 0, 1);
}

// The goals of `t` are one recurrence's visits, with the windows `w`, and nothing is left unguided.
void require_recurrence(const lgsst::task::Tasks& t, const std::vector<std::pair<double, double>>& w) {
  REQUIRE(t.extra.size() == w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    CHECK(t.extra[k].kind == lgsst::task::Template::Recurrence);
    CHECK(t.extra[k].goal.a == w[k].first);
    CHECK(t.extra[k].goal.b == w[k].second);
  }
  CHECK(t.guidance.unguided.empty());
}

}  // namespace

TEST_CASE("recurrence windows: fewest visits, every t in [a,b] sees one within c", "[task][templates]") {
  lgsst::Rng rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const double a = rng.uniform(0, 10), b = a + rng.uniform(0, 60), c = rng.uniform(2, 25);
    const auto w = lgsst::task::recurrence_windows(a, b, c);
    INFO("a " << a << " b " << b << " c " << c);
    // The fewest visits m0 = floor((b - a) / c) + 1 (m0 - 1 visits cannot span [a, b] with gaps of at
    // most c), one more only when m0 would leave windows narrower than c / 2.
    const auto m0 = static_cast<std::size_t>(std::floor((b - a) / c)) + 1;
    REQUIRE(static_cast<double>(m0 - 1) * c <= b - a);
    const bool narrow = c - (b - a) / static_cast<double>(m0) < 0.5 * c;
    REQUIRE(w.size() == m0 + (narrow ? 1 : 0));
    REQUIRE(w.front().second - w.front().first > 0);
    // Any visit times inside the windows satisfy the recurrence (checked on a fine grid of t).
    std::vector<double> visits;
    for (const auto& [lo, hi] : w) {
      REQUIRE(lo <= hi);
      visits.push_back(rng.uniform(lo, hi));
    }
    for (double t = a; t <= b; t += (b - a) / 200 + 1e-9) {
      bool seen = false;
      for (double v : visits) seen = seen || (v >= t - 1e-9 && v <= t + c + 1e-9);
      REQUIRE(seen);
    }
  }
  CHECK(lgsst::task::recurrence_windows(0, 30, 20) ==
        std::vector<std::pair<double, double>>{{10, 20}, {20, 30}, {30, 40}});
  CHECK(lgsst::task::recurrence_windows(0, 10, 20) == std::vector<std::pair<double, double>>{{10, 20}});
  CHECK(lgsst::task::recurrence_windows(0, 50, 20) ==  // 3 visits would leave 3.3 s windows
        std::vector<std::pair<double, double>>{{12.5, 20}, {25, 32.5}, {37.5, 45}, {50, 57.5}});
  CHECK(lgsst::task::recurrence_windows(0, 100, 1).empty());  // more than 32 visits: left unguided
  CHECK(lgsst::task::recurrence_windows(0, 10, 0).empty());
}

TEST_CASE("reach-and-stay: goal window shifted by the stay's start, dwell recorded", "[task][templates]") {
  for (const char* text : {"F[5,25](G[0,3](x >= 6 & x <= 8 & y >= 6 & y <= 8))",
                           "F[5,25] G[0,3] (abs(x - 7) <= 1 & abs(y - 7) <= 1)"}) {
    INFO(text);
    const auto t = compile(text);
    REQUIRE(t.extra.size() == 1);
    CHECK(t.extra[0].kind == lgsst::task::Template::ReachAndStay);
    CHECK(t.extra[0].dwell == 3.0);
    CHECK(t.extra[0].goal.a == 5.0);
    CHECK(t.extra[0].goal.b == 25.0);
    CHECK(t.extra[0].goal.region.min == lgsst::Vec2(6, 6));
    CHECK(t.guidance.fragment.goals.size() == 1);
    CHECK(t.guidance.unguided.empty());
  }
  const auto t = compile("F[1,4](G[2,5](dist((x,y),(1,2)) <= 0.5))");
  REQUIRE(t.extra.size() == 1);
  CHECK(t.extra[0].goal.a == 3.0);
  CHECK(t.extra[0].goal.b == 6.0);
  CHECK(t.extra[0].dwell == 3.0);
  // Stay to the end (G unbounded): the same goal without a dwell (the trajectory may end there).
  for (const char* stay :
       {"F[1,4](G[2,inf](dist((x,y),(1,2)) <= 0.5))", "F[1,4] G (dist((x,y),(1,2)) <= 0.5)"}) {
    INFO(stay);
    const auto e = compile(stay);
    REQUIRE(e.extra.size() == 1);
    CHECK(e.extra[0].kind == lgsst::task::Template::ReachAndStay);
    CHECK(e.extra[0].goal.a == (std::string(stay).find("[2,inf]") != std::string::npos ? 3.0 : 1.0));
    CHECK(e.extra[0].goal.b == (std::string(stay).find("[2,inf]") != std::string::npos ? 6.0 : 4.0));
    CHECK(e.extra[0].dwell == 0.0);
    CHECK(e.guidance.unguided.empty());
  }
}

TEST_CASE("nested reach: F[a,b] F[c,d] R is R in [a+c, b+d], before sequences and stays too",
          "[task][templates]") {
  const auto one = compile("F[0,5](F[2,10](dist((x,y),(1,2)) <= 0.5))");
  REQUIRE(one.extra.size() == 1);
  CHECK(one.extra[0].kind == lgsst::task::Template::Reach);
  CHECK(one.extra[0].goal.a == 2.0);
  CHECK(one.extra[0].goal.b == 15.0);
  CHECK(one.guidance.unguided.empty());
  const auto three = compile("F[0,5] F[1,2] F[3,4] (x >= 1 & x <= 2 & y >= 1 & y <= 2)");
  REQUIRE(three.extra.size() == 1);
  CHECK(three.extra[0].goal.a == 4.0);
  CHECK(three.extra[0].goal.b == 11.0);
  CHECK(three.extra[0].goal.region.min == lgsst::Vec2(1, 1));
  // A sequence behind an F, and an F F inside a step.
  const auto seq =
      compile("F[0,5](F[1,3](dist((x,y),(1,2)) <= 0.5 & F[2,4] F[1,1](dist((x,y),(5,6)) <= 0.5)))");
  REQUIRE(seq.extra.size() == 2);
  CHECK(seq.extra[0].goal.a == 1.0);
  CHECK(seq.extra[0].goal.b == 8.0);
  CHECK(seq.extra[1].kind == lgsst::task::Template::Sequence);
  CHECK(seq.extra[1].goal.a == 4.0);
  CHECK(seq.extra[1].goal.b == 13.0);
  CHECK(seq.extra[1].goal.region.center == lgsst::Vec2(5, 6));
  const auto stay = compile("F[1,2] F[0,3] G[0,2](dist((x,y),(1,2)) <= 0.5)");
  REQUIRE(stay.extra.size() == 1);
  CHECK(stay.extra[0].kind == lgsst::task::Template::ReachAndStay);
  CHECK(stay.extra[0].goal.a == 1.0);
  CHECK(stay.extra[0].goal.b == 5.0);
  CHECK(stay.extra[0].dwell == 2.0);
  // Not a region inside: unguided as before.
  CHECK(compile("F[0,5] F[1,2] (theta <= 1)").guidance.unguided.size() == 1);
}

TEST_CASE("precedence: the key is a goal with the until's window", "[task][templates]") {
  for (const char* text : {"(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[0,40] (dist((x,y),(2,8.5)) <= 0.5)",
                           "(theta <= 1) U[2,40] (x >= 1 & x <= 2 & y >= 8 & y <= 9)"}) {
    INFO(text);
    const auto t = compile(std::string(text) + " & F[0,60](dist((x,y),(8.5,5)) <= 0.5)");
    REQUIRE(t.extra.size() == 1);
    CHECK(t.extra[0].kind == lgsst::task::Template::Precedence);
    CHECK(t.extra[0].goal.b == 40.0);
    CHECK(t.guidance.fragment.goals.size() == 2);  // E (reach) then K
    CHECK(t.guidance.fragment.goals[1].b == 40.0);
    CHECK(t.guidance.unguided.empty());
  }
}

TEST_CASE("precedence with a next step: phi U[a,b] (K & F[c,d] R) is K in [a,b], then R in [a+c, b+d]",
          "[task][templates]") {
  for (const char* text :
       {"(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[0,30] (dist((x,y),(9,2)) <= 0.6 & "
        "F[0,10](dist((x,y),(2,6)) <= 0.6))",
        "(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[0,30] (F[0,10](dist((x,y),(2,6)) <= 0.6) & "
        "dist((x,y),(9,2)) <= 0.6)"}) {
    INFO(text);
    const auto t = compile(text);
    REQUIRE(t.extra.size() == 2);
    CHECK(t.extra[0].kind == lgsst::task::Template::Precedence);
    CHECK(t.extra[0].goal.region.center == lgsst::Vec2(9, 2));
    CHECK(t.extra[0].goal.b == 30.0);
    REQUIRE(t.extra[0].door.has_value());
    CHECK(t.extra[0].door->min == lgsst::Vec2(4.8, 4));
    CHECK(t.extra[1].kind == lgsst::task::Template::Sequence);
    CHECK(t.extra[1].goal.region.center == lgsst::Vec2(2, 6));
    CHECK(t.extra[1].goal.a == 0.0);
    CHECK(t.extra[1].goal.b == 40.0);
    CHECK(!t.extra[1].door.has_value());
    CHECK(t.guidance.unguided.empty());
  }
  // A longer sequence after K, with an F F inside a step: every step, as a sequence's.
  const auto longer = compile(
      "(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[2,30] (dist((x,y),(9,2)) <= 0.6 & "
      "F[1,10](dist((x,y),(2,6)) <= 0.6 & F[0,5] F[1,2](dist((x,y),(2,2)) <= 0.6)))");
  REQUIRE(longer.extra.size() == 3);
  CHECK(longer.extra[0].kind == lgsst::task::Template::Precedence);
  CHECK(longer.extra[0].door.has_value());
  CHECK(longer.extra[1].kind == lgsst::task::Template::Sequence);
  CHECK(longer.extra[1].goal.a == 3.0);
  CHECK(longer.extra[1].goal.b == 40.0);
  CHECK(longer.extra[2].kind == lgsst::task::Template::Sequence);
  CHECK(longer.extra[2].goal.region.center == lgsst::Vec2(2, 2));
  CHECK(longer.extra[2].goal.a == 4.0);
  CHECK(longer.extra[2].goal.b == 47.0);
  CHECK(!longer.extra[2].door.has_value());
  CHECK(longer.guidance.unguided.empty());
  // An F (chain) after the until: phi U[a,b] F[c,d] K is K in [a+c, b+d], with the door.
  const auto later =
      compile("(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[0,20] F[2,5] F[0,1](dist((x,y),(9,2)) <= 0.6)");
  REQUIRE(later.extra.size() == 1);
  CHECK(later.extra[0].kind == lgsst::task::Template::Precedence);
  CHECK(later.extra[0].goal.a == 2.0);
  CHECK(later.extra[0].goal.b == 26.0);
  CHECK(later.extra[0].door.has_value());
  const auto later_seq = compile(
      "(!(x >= 4.8 & x <= 5.2 & y >= 4 & y <= 6)) U[0,20] F[2,5](dist((x,y),(9,2)) <= 0.6 & "
      "F[0,10](dist((x,y),(2,6)) <= 0.6))");
  REQUIRE(later_seq.extra.size() == 2);
  CHECK(later_seq.extra[0].goal.b == 25.0);
  CHECK(later_seq.extra[1].goal.a == 2.0);
  CHECK(later_seq.extra[1].goal.b == 35.0);
  // Anything else after K stays unguided.
  CHECK(compile("(x >= 1) U[0,30] (dist((x,y),(9,2)) <= 0.6 & G[0,10](x >= 2))").guidance.unguided.size() ==
        1);
}

TEST_CASE("bounded recurrence: unrolled visits, and non-templates stay unguided", "[task][templates]") {
  const auto t =
      compile("G[0,30](F[0,20](dist((x,y),(2,8)) <= 0.6)) & G[0,30](F[0,20](dist((x,y),(8,2)) <= 0.6))");
  REQUIRE(t.extra.size() == 6);
  for (const auto& g : t.extra) CHECK(g.kind == lgsst::task::Template::Recurrence);
  CHECK(t.extra[0].goal.a == 10.0);
  CHECK(t.extra[1].goal.a == 20.0);
  CHECK(t.extra[3].goal.region.center == lgsst::Vec2(8, 2));
  CHECK(t.guidance.unguided.empty());
  const auto u = compile(
      "G[0,30](F[2,2](x >= 1 & x <= 2 & y >= 1 & y <= 2)) & G[0,10](F[0,5](theta <= 1)) & "
      "F[0,5](G(theta <= 1 & x >= 1 & x <= 2))");
  CHECK(u.extra.empty());
  CHECK(u.guidance.unguided.size() == 3);
}

TEST_CASE("delayed and unbounded recurrence: G[a,b] F[c,d] is G[a+c,b+c] F[0,d-c]", "[task][templates]") {
  // F[c,d] with c > 0: the visits of the recurrence shifted by c.
  require_recurrence(compile("G[0,30](F[1,20](x >= 1 & x <= 2 & y >= 1 & y <= 2))"),
                     lgsst::task::recurrence_windows(1, 31, 19));
  // F without a bound (and F[c,inf]): one visit from b + c on. Before, the infinite bound gave the
  // windows inf - inf = NaN, and the planner refused the problem as a bad window.
  CHECK(lgsst::task::recurrence_windows(0, 10, lgsst::kInf) ==
        std::vector<std::pair<double, double>>{{10, lgsst::kInf}});
  for (const auto& [text, a] :
       std::vector<std::pair<std::string, double>>{{"G[0,10](F(dist((x,y),(4,4)) <= 0.8))", 10.0},
                                                   {"G[1,10](F[2,inf](dist((x,y),(4,4)) <= 0.8))", 12.0}}) {
    INFO(text);
    const auto g = compile(text);
    REQUIRE(g.extra.size() == 1);
    CHECK(g.extra[0].goal.a == a);
    CHECK(std::isinf(g.extra[0].goal.b));
    CHECK(g.guidance.unguided.empty());
  }
  // Any visits in the windows satisfy G[a,b] F[c,d]: every t in [a,b] sees one in [t+c, t+d].
  lgsst::Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const double a = rng.uniform(0, 10), b = a + rng.uniform(0, 40), c = rng.uniform(0, 8),
                 d = c + rng.uniform(2, 20);
    const auto windows = lgsst::task::recurrence_windows(a + c, b + c, d - c);
    INFO("a " << a << " b " << b << " c " << c << " d " << d);
    REQUIRE(!windows.empty());
    std::vector<double> visits;
    for (const auto& [lo, hi] : windows) visits.push_back(rng.uniform(lo, hi));
    for (double t = a; t <= b; t += (b - a) / 200 + 1e-9) {
      bool seen = false;
      for (double v : visits) seen = seen || (v >= t + c - 1e-9 && v <= t + d + 1e-9);
      REQUIRE(seen);
    }
  }
}

TEST_CASE("chains of G: G[a,b] G[c,d] F[e,f] R is a recurrence, F G G R a reach-and-stay",
          "[task][templates]") {
  // G[0,10] G[0,5] F[1,7] F[0,2] R is read G[0,15] F[1,9] R: the visits of G[1,16] F[0,8].
  require_recurrence(compile("G[0,10] G[0,5] F[1,7] F[0,2] (x >= 1 & x <= 2 & y >= 1 & y <= 2)"),
                     lgsst::task::recurrence_windows(1, 16, 8));
  const auto stay = compile("F[0,30] G[1,2] G[0,3] (dist((x,y),(1,2)) <= 0.5)");
  REQUIRE(stay.extra.size() == 1);
  CHECK(stay.extra[0].kind == lgsst::task::Template::ReachAndStay);
  CHECK(stay.extra[0].goal.a == 1.0);
  CHECK(stay.extra[0].goal.b == 31.0);
  CHECK(stay.extra[0].dwell == 4.0);
  CHECK(stay.guidance.unguided.empty());
  // Not a region below the chain: unguided as before.
  CHECK(compile("G[0,10] G[0,5] F[0,2] (theta <= 1)").guidance.unguided.size() == 1);
}

TEST_CASE("patrols to the end: G F R ends in R, G F[0,c] R visits R every c s and ends there",
          "[task][templates]") {
  const auto end = compile("G F(dist((x,y),(1,2)) <= 0.5) & F[0,20](x >= 1 & x <= 2 & y >= 1 & y <= 2)");
  REQUIRE(end.extra.size() == 1);
  CHECK(end.extra[0].kind == lgsst::task::Template::End);
  CHECK(end.extra[0].goal.last);
  CHECK(end.extra[0].goal.a == 0.0);
  CHECK(std::isinf(end.extra[0].goal.b));
  CHECK(!end.guidance.fragment.goals[0].last);
  CHECK(end.guidance.unguided.empty());
  // G F[0,10] R beside a goal that opens at 25: the recurrence's visits over [0, 25], the last one
  // the trajectory's end (the G chain and the F chain folded).
  const auto patrol =
      compile("G G F[0,4] F[0,6](dist((x,y),(1,2)) <= 0.5) & F[25,40](x >= 1 & x <= 2 & y >= 1 & y <= 2)");
  const auto w = lgsst::task::recurrence_windows(0, 25, 10);
  REQUIRE(w.size() > 1);
  REQUIRE(patrol.extra.size() == w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const bool last = k + 1 == w.size();
    CHECK(patrol.extra[k].kind == (last ? lgsst::task::Template::End : lgsst::task::Template::Recurrence));
    CHECK(patrol.extra[k].goal.last == last);
    CHECK(patrol.extra[k].goal.a == w[k].first);
    CHECK(patrol.extra[k].goal.b == w[k].second);
  }
  CHECK(patrol.guidance.unguided.empty());
  // Not patrols to the end: a delayed F (unsatisfiable at the last sample), a bounded G, no region,
  // a window below the F that opens later (empty at the last sample).
  CHECK(compile("G F[2,10](dist((x,y),(1,2)) <= 0.5)").guidance.unguided.size() == 1);
  CHECK(compile("G F(theta <= 1)").guidance.unguided.size() == 1);
  CHECK(compile("G F G[1,2](dist((x,y),(1,2)) <= 0.5)").guidance.unguided.size() == 1);
  // G F phi is phi at the last sample: G F G R and G F F[0,3] G[0,2] R are R there.
  for (const char* text :
       {"G F G(dist((x,y),(1,2)) <= 0.5)", "G[3,inf] F F[0,3] G[0,2](dist((x,y),(1,2)) <= 0.5)"}) {
    INFO(text);
    const auto gfg = compile(text);
    REQUIRE(gfg.extra.size() == 1);
    CHECK(gfg.extra[0].kind == lgsst::task::Template::End);
    CHECK(gfg.extra[0].goal.last);
    CHECK(gfg.extra[0].goal.region.contains(lgsst::Vec2(1.2, 2.2)));
    CHECK(!gfg.extra[0].goal.region.contains(lgsst::Vec2(1.6, 2.0)));
    CHECK(gfg.guidance.unguided.empty());
  }
}

TEST_CASE("settle: F[a,inf] G R ends in R from a on, after every other goal", "[task][templates]") {
  // F[a,inf] G phi is phi at the last sample (the trajectory lasting until a): a goal from a on that
  // the trajectory ends in, like the patrol to the end's.
  const auto settle =
      compile("F[4,inf] G(dist((x,y),(1,2)) <= 0.5) & F[0,20](x >= 1 & x <= 2 & y >= 1 & y <= 2)");
  REQUIRE(settle.extra.size() == 1);
  CHECK(settle.extra[0].kind == lgsst::task::Template::ReachAndStay);
  CHECK(settle.extra[0].goal.last);
  CHECK(settle.extra[0].goal.a == 4.0);
  CHECK(std::isinf(settle.extra[0].goal.b));
  CHECK(settle.extra[0].dwell == 0.0);
  CHECK(settle.guidance.unguided.empty());
  // F G F R: R at the last sample as well (a patrol to the end below the F).
  const auto fgf = compile("F G F(dist((x,y),(1,2)) <= 0.5)");
  REQUIRE(fgf.extra.size() == 1);
  CHECK(fgf.extra[0].kind == lgsst::task::Template::End);
  CHECK(fgf.extra[0].goal.last);
  // A bounded arrival F[a,b] G R stays a reach-and-stay in [a,b], not the trajectory's last goal: an
  // order may visit another goal inside R after b.
  const auto bounded = compile("F[0,5] G(dist((x,y),(1,2)) <= 0.5)");
  REQUIRE(bounded.extra.size() == 1);
  CHECK(bounded.extra[0].kind == lgsst::task::Template::ReachAndStay);
  CHECK(!bounded.extra[0].goal.last);
  CHECK(bounded.extra[0].goal.b == 5.0);
  // F G F[1,2] R is F[1,2] R at the last sample, an empty window (-inf): no goal.
  CHECK(compile("F[0,inf] G F[1,2](dist((x,y),(1,2)) <= 0.5)").extra.empty());
}

TEST_CASE("sequence: one goal per step, windows shifted by the delays, any depth", "[task][templates]") {
  // Box first, disc last; and box last (a box is itself a conjunction).
  for (const char* text :
       {"F[0,25](x >= 7 & x <= 8 & y >= 1 & y <= 2 & F[3,30](dist((x,y),(2,8)) <= 0.5))",
        "F[0,25](dist((x,y),(7.5,1.5)) <= 0.5 & F[3,30](x >= 1.5 & x <= 2.5 & y >= 7.5 & y <= 8.5))",
        "F[0,25](F[3,30](dist((x,y),(2,8)) <= 0.5) & dist((x,y),(7.5,1.5)) <= 0.5)"}) {
    INFO(text);
    const auto t = compile(text);
    REQUIRE(t.extra.size() == 2);
    for (const auto& g : t.extra) CHECK(g.kind == lgsst::task::Template::Sequence);
    CHECK(t.extra[0].goal.a == 0.0);
    CHECK(t.extra[0].goal.b == 25.0);
    CHECK(t.extra[1].goal.a == 3.0);
    CHECK(t.extra[1].goal.b == 55.0);
    CHECK(t.extra[0].goal.region.contains(lgsst::Vec2(7.5, 1.5)));
    CHECK(t.extra[1].goal.region.contains(lgsst::Vec2(2, 8)));
    CHECK(t.guidance.unguided.empty());
  }
  const auto three = compile(
      "F[1,10](dist((x,y),(1,1)) <= 0.5 & F[2,4](dist((x,y),(5,5)) <= 0.5 & F[0,6](dist((x,y),(9,1)) <= "
      "0.5)))");
  REQUIRE(three.extra.size() == 3);
  CHECK(three.extra[2].goal.a == 3.0);
  CHECK(three.extra[2].goal.b == 20.0);
  CHECK(three.extra[2].goal.region.center == lgsst::Vec2(9, 1));
  // Not sequences: a step that is not a region, a second F beside the region, a non-F next step.
  const auto u = compile(
      "F[0,5](theta <= 1 & F[1,2](dist((x,y),(1,1)) <= 0.5)) & "
      "F[0,5](dist((x,y),(1,1)) <= 0.5 & G[1,2](dist((x,y),(2,2)) <= 0.5))");
  CHECK(u.extra.empty());
  CHECK(u.guidance.unguided.size() == 2);
}

TEST_CASE("either-or: alternatives from F(R1 | R2 ...) and F R1 | F R2, at most kMaxAlternatives",
          "[task][templates]") {
  // Regions under one F (nested disjunctions flattened), and reaches with their own windows.
  const auto t = compile(
      "F[0,20]((x >= 2 & x <= 3 & y >= 7 & y <= 8) | (dist((x,y),(8,2)) <= 0.5 | dist((x,y),(5,5)) <= 0.3)) "
      "& "
      "(F[0,30](dist((x,y),(8,8)) <= 0.5) | F[5,20](dist((x,y),(8,2)) <= 0.5) | F[1,2](dist((x,y),(1,1)) <= "
      "0.2 | "
      "dist((x,y),(2,2)) <= 0.2))");
  REQUIRE(t.extra.size() == 2);
  CHECK(t.guidance.unguided.empty());
  const auto& a = t.extra[0];
  CHECK(a.kind == lgsst::task::Template::Choice);
  REQUIRE(a.alternatives.size() == 3);
  CHECK(a.alternatives[0].region.kind == lgsst::Region::Kind::Box);
  CHECK(a.alternatives[1].region.center == lgsst::Vec2(8, 2));
  CHECK(a.alternatives[2].region.radius == 0.3);
  for (const auto& g : a.alternatives) CHECK((g.a == 0.0 && g.b == 20.0));
  CHECK(a.goal.region.center == a.alternatives[0].region.center);
  const auto& b = t.extra[1];
  REQUIRE(b.alternatives.size() == 4);
  CHECK(b.alternatives[0].b == 30.0);
  CHECK(b.alternatives[1].a == 5.0);
  CHECK(b.alternatives[3].region.center == lgsst::Vec2(2, 2));
  CHECK(b.alternatives[3].a == 1.0);
  // An F chain above the disjunction, or above a disjunct's region, is folded.
  const auto ff = compile(
      "F[0,5] F[1,2](dist((x,y),(8,2)) <= 0.5 | dist((x,y),(2,8)) <= 0.5) & "
      "(F[2,4] F[0,3](dist((x,y),(5,5)) <= 0.5) | F[0,3](dist((x,y),(1,1)) <= 0.5))");
  REQUIRE(ff.extra.size() == 2);
  CHECK(ff.guidance.unguided.empty());
  REQUIRE(ff.extra[0].alternatives.size() == 2);
  for (const auto& g : ff.extra[0].alternatives) CHECK((g.a == 1.0 && g.b == 7.0));
  REQUIRE(ff.extra[1].alternatives.size() == 2);
  CHECK(ff.extra[1].alternatives[0].a == 2.0);
  CHECK(ff.extra[1].alternatives[0].b == 7.0);
  CHECK(ff.extra[1].alternatives[1].b == 3.0);
  // Not either-or: a disjunct that is no region, or no reach; a single region stays the paper's goal.
  const auto u = compile(
      "F[0,20](dist((x,y),(8,2)) <= 0.5 | theta <= 1) & (F[0,30](dist((x,y),(8,8)) <= 0.5) | G[0,5](x <= 3)) "
      "& "
      "F[0,3](x < 4 | x > 6 | y < 3 | y > 7)");
  CHECK(u.extra.empty());
  CHECK(u.guidance.unguided.size() == 3);
  // Seven choices of two: 2^6 = 64 combinations are guided, the seventh (128) stays unguided.
  std::string many;
  for (int k = 0; k < 7; ++k) {
    if (k > 0) many += " & ";
    many += "F[0,50](dist((x,y),(" + std::to_string(k + 1) + ",1)) <= 0.3 | dist((x,y),(" +
            std::to_string(k + 1) + ",9)) <= 0.3)";
  }
  const auto m = compile(many);
  CHECK(m.extra.size() == 6);
  CHECK(m.guidance.unguided.size() == 1);
}
