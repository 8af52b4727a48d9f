// A downstream program: it sees only the umbrella header and the lgsst::lgsst target.
// Exit status 0 only if everything checked here behaves; any other value names the first failure.
// (Shared by find-package/ and add-subdirectory/ so the two consumers test the same thing.)
#include <lgsst/lgsst.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

int fail(int code, const char* what) {
  std::fprintf(stderr, "lgsst consumer: %s\n", what);
  return code;
}

}  // namespace

int main() {
  // Rng: same seed, same stream; values in range.
  lgsst::Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(-2.0, 3.0);
    if (x != b.uniform(-2.0, 3.0)) return fail(1, "Rng is not deterministic");
    if (!(x >= -2.0 && x < 3.0)) return fail(2, "Rng::uniform out of range");
  }

  // Region: a disc and a box, distances worked by hand.
  const auto disc = lgsst::Region::circle(lgsst::Vec2(5.0, 4.0), 0.3);
  if (!disc.contains(lgsst::Vec2(5.1, 4.1))) return fail(3, "disc does not contain an inner point");
  if (std::abs(disc.distance(lgsst::Vec2(6.0, 4.0)) - 0.7) > 1e-12) return fail(4, "disc distance wrong");
  const auto box = lgsst::Region::box(lgsst::Vec2(0.0, 0.0), lgsst::Vec2(2.0, 1.0));
  if (std::abs(box.distance(lgsst::Vec2(5.0, 5.0)) - 5.0) > 1e-12) return fail(5, "box distance wrong");

  const lgsst::TimedGoal goal{disc, 6.0, 20.0, 0};
  if (!goal.bounded()) return fail(6, "TimedGoal [6,20] is not bounded");

  // Errors: the exceptions are part of the interface.
  try {
    throw lgsst::SpecError(1, 4, "expected ')'");
  } catch (const lgsst::Error& e) {
    if (std::string(e.what()) != "spec:1:4: expected ')'") return fail(7, "SpecError message format");
  }

  // When the planner lands (include/lgsst/planner.hpp), plan paper-exp1 here with a short time limit.
  std::puts("lgsst consumer: ok");
  return 0;
}
