// Offline robustness (docs/formats.md section 2) against a brute-force oracle and hand-worked cases.
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

#include <chrono>
#include <string>
#include <vector>

#include "catch.hpp"
#include "stl_test_support.hpp"

using lgsst::stl::parse;
using lgsst::stl::robustness;
using lgsst::stl::robustness_trace;
using lgsst::stl::SignalView;
using stltest::kInf;

namespace {

const std::vector<std::string> kXY = {"x", "y"};

// rho at t = 0 of `spec` on samples (t_k, x_k) (y = 0).
double rho1(const std::string& spec, const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> v;
  for (double xi : x) {
    v.push_back(xi);
    v.push_back(0.0);
  }
  return robustness(parse(spec, kXY), SignalView{t, v, 2});
}

}  // namespace

TEST_CASE("hand-worked robustness values", "[stl]") {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  const std::vector<double> x = {0, 3, 1, 5, 2};
  REQUIRE(rho1("x >= 1", t, x) == -1);
  REQUIRE(rho1("x > 1", t, x) == -1);  // no strictness margin
  REQUIRE(rho1("x <= 1", t, x) == 1);
  REQUIRE(rho1("!(x <= 1)", t, x) == -1);
  REQUIRE(rho1("F x >= 1", t, x) == 4);
  REQUIRE(rho1("F[1,2] x >= 1", t, x) == 2);  // closed at both ends: samples 1 and 2
  REQUIRE(rho1("F[2,2] x >= 1", t, x) == 0);
  REQUIRE(rho1("F[1.5,1.7] x >= 1", t, x) == -kInf);  // no sample in the window
  REQUIRE(rho1("F[3,10] x >= 1", t, x) == 4);         // window cut at the last sample
  REQUIRE(rho1("F[5,10] x >= 1", t, x) == -kInf);
  REQUIRE(rho1("G[5,10] x >= 1", t, x) == kInf);
  REQUIRE(rho1("G x >= 1", t, x) == -1);
  REQUIRE(rho1("G[1,4] x >= 1", t, x) == 0);
  REQUIRE(rho1("true", t, x) == kInf);
  REQUIRE(rho1("false", t, x) == -kInf);
  REQUIRE(rho1("false -> x >= 100", t, x) == kInf);
  REQUIRE(rho1("x >= 1 -> x >= 100", t, x) == 1);  // max(-(-1), -100)
  REQUIRE(rho1("F true", t, x) == kInf);
  REQUIRE(rho1("G false", t, x) == -kInf);
  // U: phi must hold on [t_k, t_j): x >= 0.5 U x >= 4.5 -> j = 3 needs phi at 0..2: min(-0.5, 2.5, 0.5) =
  // -0.5
  REQUIRE(rho1("x >= 0.5 U x >= 4.5", t, x) == -0.5);
  REQUIRE(rho1("x >= -1 U x >= 4.5", t, x) == 0.5);
  REQUIRE(rho1("x >= -1 U[4,4] x >= 4.5", t, x) == -2.5);
  REQUIRE(rho1("x >= -1 U[0,0] x >= 4.5", t, x) == -4.5);  // j = k: no phi needed
  REQUIRE(rho1("x >= -1 U[3.5,9] x >= 4.5", t, x) == -2.5);
  REQUIRE(rho1("x >= -1 U[4.5,9] x >= 4.5", t, x) == -kInf);
  REQUIRE(rho1("true U[1,3] x >= 0", t, x) == rho1("F[1,3] x >= 0", t, x));
  // Single sample: F and G see only it (windows containing 0), later windows are empty.
  REQUIRE(rho1("F[0,1](x >= 1) & G[0,1](x <= 3)", {0}, {2}) == 1);
  REQUIRE(rho1("F[0.5,1](x >= 1)", {0}, {2}) == -kInf);
  // Trace at every sample, non-uniform times.
  const std::vector<double> tn = {0, 0.5, 0.75, 2.0, 2.1};
  const std::vector<double> xn = {1, 4, -2, 3, 0};
  std::vector<double> v;
  for (double xi : xn) {
    v.push_back(xi);
    v.push_back(0);
  }
  const auto tr = robustness_trace(parse("F[0.25,1.5](x >= 0)", kXY), SignalView{tn, v, 2});
  REQUIRE(tr == std::vector<double>{4, 3, 3, -kInf, -kInf});  // 2.1 - 2.0 < 0.25
  const auto gt = robustness_trace(parse("G[0,1.25](x >= 0)", kXY), SignalView{tn, v, 2});
  REQUIRE(gt == std::vector<double>{-2, -2, -2, 0, 0});
  // An expression node's trace is its values.
  const auto f = parse("x * 2 >= 1", kXY);
  REQUIRE(robustness_trace(f, SignalView{tn, v, 2}, f.child(f.root(), 0)) ==
          std::vector<double>{2, 8, -4, 6, 0});
  REQUIRE(rho1("dist((x, 4), (0, 0)) <= 5", {0}, {3}) == 0);
  REQUIRE(rho1("min(x, 1) + max(x, 1) >= abs(-x) + sqrt(4)", {0}, {3}) == -1);
}

TEST_CASE("offline robustness equals the brute-force oracle on random formulas", "[stl]") {
  lgsst::Rng rng(2024);
  int nonfinite = 0, total = 0;
  for (int i = 0; i < 3000; ++i) {
    const std::string text = stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 4)));
    const auto f = parse(text, kXY);
    for (int s = 0; s < 3; ++s) {
      const auto sig = stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 18)));
      const auto got = robustness_trace(f, SignalView{sig.t, sig.v, 2});
      const auto want = stltest::brute(f, f.root(), sig.t, sig.v, 2);
      INFO(text);
      REQUIRE(got.size() == want.size());
      for (std::size_t k = 0; k < got.size(); ++k) {
        INFO("sample " << k << " of " << got.size());
        REQUIRE(got[k] == want[k]);
      }
      ++total;
      nonfinite += std::isfinite(got[0]) ? 0 : 1;
    }
  }
  // The generator must exercise both finite values and the infinities of empty windows / constants.
  REQUIRE(nonfinite > total / 50);
  REQUIRE(nonfinite < total / 2);
}

TEST_CASE("long signals: F, G, U[a,b] agree with brute force and run in O(n log n)", "[stl]") {
  lgsst::Rng rng(5);
  const auto f = parse(
      "(x >= -2 U[0.5,3] y >= 1.5) | G[1,2.5](x <= y + 1) & F[0,0.75] y >= 0 | (x >= -2.5 U y >= 2.9) & (y "
      "<= 2 U[0,1] x >= 2)",
      kXY);
  const auto sig = stltest::gen_signal(rng, 800);
  const auto got = robustness_trace(f, SignalView{sig.t, sig.v, 2});
  const auto want = stltest::brute(f, f.root(), sig.t, sig.v, 2);
  for (std::size_t k = 0; k < got.size(); ++k) REQUIRE(got[k] == want[k]);

  const auto big = stltest::gen_signal(rng, 200000);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = robustness_trace(f, SignalView{big.t, big.v, 2});
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(r.size() == 200000);
  REQUIRE(secs < 5.0);  // ~0.1 s in Release; O(n^2) would take minutes
}

TEST_CASE("bad signals are rejected with InvalidArgument", "[stl]") {
  const auto f = parse("F x >= 1", kXY);
  const std::vector<double> v2 = {0, 0, 1, 1};
  auto bad = [&](std::vector<double> t, std::vector<double> v, std::size_t dim, const std::string& words) {
    try {
      (void)robustness(f, SignalView{t, v, dim});
    } catch (const lgsst::InvalidArgument& e) {
      INFO(e.what());
      REQUIRE(std::string(e.what()).find(words) != std::string::npos);
      return;
    }
    FAIL("no InvalidArgument for " << words);
  };
  bad({}, {}, 2, "no samples");
  bad({0.5, 1}, v2, 2, "first sample time must be 0, got 0.5");
  bad({0, 0}, v2, 2, "strictly increasing: t[1] = 0 after t[0] = 0");
  bad({0, -1}, v2, 2, "strictly increasing");
  bad({0, std::numeric_limits<double>::quiet_NaN()}, v2, 2, "strictly increasing");
  bad({0, kInf}, v2, 2, "finite");
  bad({0, 1}, {0, 0, 1}, 2, "values has 3 entries, expected samples * dim = 2 * 2");
  bad({0, 1}, {0, 1}, 1, "1 values per sample but the formula is bound to 2 signals");
  REQUIRE_THROWS_AS(robustness(lgsst::stl::Formula{}, SignalView{}), lgsst::InvalidArgument);
  // Extra state columns are fine (dim larger than the formula's signals).
  const std::vector<double> t = {0, 1};
  const std::vector<double> v3 = {0, 0, 9, 2, 0, 9};
  REQUIRE(robustness(f, SignalView{t, v3, 3}) == 1);
}

TEST_CASE("a NaN predicate is -inf, its negation +inf, whatever the evaluation order", "[stl][nan]") {
  // One signal x: 3 left of 5 (sqrt(x - 5) is NaN there), then 6.
  const std::vector<double> t{0.0, 1.0, 2.0};
  const std::vector<double> v{3.0, 3.0, 6.0};
  const std::vector<std::string> names{"x"};
  auto rho = [&](const std::string& text) { return robustness(parse(text, names), SignalView{t, v, 1}); };
  CHECK(rho("sqrt(x - 5) >= 0") == -kInf);
  CHECK(rho("!(sqrt(x - 5) >= 0)") == kInf);
  CHECK(rho("sqrt(x - 5) <= 1") == -kInf);
  CHECK(rho("x / 0 >= 1") == kInf);                          // 3 / 0 = inf: defined, not NaN
  CHECK(rho("(x - 3) / 0 >= 1") == -kInf);                   // 0 / 0
  CHECK(rho("F[2,2](sqrt(x - 5) >= 0)") == std::sqrt(1.0));  // defined at t = 2
  // Order independence: & and | with a NaN operand give the same value both ways.
  CHECK(rho("F[0,2](x >= 4) & sqrt(x - 5) >= 0") == -kInf);
  CHECK(rho("sqrt(x - 5) >= 0 & F[0,2](x >= 4)") == -kInf);
  CHECK(rho("F[0,2](x >= 4) | sqrt(x - 5) >= 0") == 2.0);
  CHECK(rho("sqrt(x - 5) >= 0 | F[0,2](x >= 4)") == 2.0);
  CHECK(rho("(sqrt(x - 5) >= 0) -> (x >= 4)") == kInf);
  CHECK(rho("G(sqrt(x - 5) >= 0)") == -kInf);
  // psi at t = 2 needs phi on [0, 2), which is -inf there: only j = 0 counts (psi = 3 - 6).
  CHECK(rho("(sqrt(x - 5) >= 0) U[0,2] (x >= 6)") == -3.0);
  CHECK(rho("(x >= 0) U[0,2] (sqrt(x - 5) >= 1)") == std::sqrt(1.0) - 1.0);
  // A NaN state value is a NaN predicate too.
  const std::vector<double> vn{std::nan(""), 1.0, 2.0};
  CHECK(robustness(parse("x >= 0", names), SignalView{t, vn, 1}) == -kInf);
  CHECK(robustness(parse("F(x >= 0)", names), SignalView{t, vn, 1}) == 2.0);
}

TEST_CASE("offline robustness equals the brute-force oracle with NaN-producing predicates", "[stl][nan]") {
  lgsst::Rng rng(77);
  int nan_cases = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string text =
        stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 4)), false, true, /*nan*/ true);
    const auto f = parse(text, kXY);
    const auto sig = stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 18)));
    const auto got = robustness_trace(f, SignalView{sig.t, sig.v, 2});
    const auto want = stltest::brute(f, f.root(), sig.t, sig.v, 2);
    INFO(text);
    for (std::size_t k = 0; k < got.size(); ++k) {
      REQUIRE_FALSE(std::isnan(got[k]));
      REQUIRE(got[k] == want[k]);
    }
    // Count the cases where some predicate really was NaN: the unprotected oracle differs or is NaN.
    bool any_nan = false;
    for (std::size_t n = 0; n < f.size() && !any_nan; ++n) {
      const int id = static_cast<int>(n);
      if (!lgsst::stl::is_comparison(f.node(id).kind)) continue;
      const auto c = f.children(id);
      const auto a = stltest::brute(f, c[0], sig.t, sig.v, 2), b = stltest::brute(f, c[1], sig.t, sig.v, 2);
      for (std::size_t k = 0; k < a.size(); ++k) any_nan = any_nan || std::isnan(a[k] - b[k]);
    }
    nan_cases += any_nan;
  }
  REQUIRE(nan_cases > 300);
}
