// Incremental monitor: equals the offline evaluator when exact, encloses every extension always,
// and gives the paper's rho-bar ("star") values.
#include <lgsst/stl/monitor.hpp>
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "catch.hpp"
#include "stl_test_support.hpp"

using lgsst::stl::Formula;
using lgsst::stl::Kind;
using lgsst::stl::Monitor;
using lgsst::stl::parse;
using lgsst::stl::SignalView;
using lgsst::stl::Verdict;
using stltest::kInf;

namespace {

const std::vector<std::string> kXY = {"x", "y"};

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

// Offline robustness of the first m samples.
double offline_prefix(const Formula& f, const stltest::Signal& s, std::size_t m) {
  return lgsst::stl::robustness(
      f, SignalView{std::span<const double>(s.t.data(), m), std::span<const double>(s.v.data(), 2 * m), 2});
}

// F[a,b] G phi or G[a,b] F phi with the inner window [0, inf] and phi free of temporal operators,
// also guarded, F[a,b](A & G phi), F[a,b](G phi & A), G[a,b](A | F phi), G[a,b](F phi | A) and
// G[a,b](A -> F phi), A free of temporal operators: the nested shapes the monitor evaluates exactly
// ("to the end" leaves), read from the formula (independent of monitor.hpp).
bool to_end_shape(const Formula& f, int id) {
  const auto& n = f.node(id);
  if (n.kind != Kind::Eventually && n.kind != Kind::Always) return false;
  auto unbounded_other = [&](int v) {
    const auto& m = f.node(v);
    const bool opposite = (n.kind == Kind::Eventually && m.kind == Kind::Always) ||
                          (n.kind == Kind::Always && m.kind == Kind::Eventually);
    return opposite && m.interval.a == 0.0 && m.interval.b == kInf && !f.has_temporal(f.child(v, 0));
  };
  const int body = f.child(id, 0);
  if (unbounded_other(body)) return true;
  const Kind c = f.node(body).kind;
  if (n.kind == Kind::Eventually ? c != Kind::And : c != Kind::Or && c != Kind::Implies) return false;
  const int l = f.child(body, 0), r = f.child(body, 1);
  if (unbounded_other(r) && !f.has_temporal(l)) return true;
  return c != Kind::Implies && unbounded_other(l) && !f.has_temporal(r);
}

// Whether some temporal operator of `f` has a temporal operand, other than the to-the-end shapes.
bool nested_beyond_to_end(const Formula& f) {
  for (std::size_t k = 0; k < f.size(); ++k) {
    const int id = static_cast<int>(k);
    if (!lgsst::stl::is_temporal(f.node(id).kind) || to_end_shape(f, id)) continue;
    for (int c : f.children(id))
      if (f.has_temporal(c)) return true;
  }
  return false;
}

// The paper's rho-bar written from its definition (independent of monitor.hpp): skeleton predicates
// at sample 0, temporal operators star until t_last >= a (NaN also for nested ones, which the
// monitor cannot evaluate; the to-the-end shapes star until t_last >= b, while a later sample can
// still set their value), star operands skipped by & | ->.
double star_oracle(const Formula& f, int id, const stltest::Signal& s, std::size_t m) {
  const auto& n = f.node(id);
  const std::vector<double> t(s.t.begin(), s.t.begin() + static_cast<std::ptrdiff_t>(m));
  const std::vector<double> v(s.v.begin(), s.v.begin() + static_cast<std::ptrdiff_t>(2 * m));
  auto skip = [](double a, double b, bool mx) {
    if (std::isnan(a)) return b;
    if (std::isnan(b)) return a;
    return mx ? std::max(a, b) : std::min(a, b);
  };
  switch (n.kind) {
    case Kind::True:
      return kInf;
    case Kind::False:
      return -kInf;
    case Kind::Not:
      return -star_oracle(f, f.child(id, 0), s, m);
    case Kind::And:
      return skip(star_oracle(f, f.child(id, 0), s, m), star_oracle(f, f.child(id, 1), s, m), false);
    case Kind::Or:
      return skip(star_oracle(f, f.child(id, 0), s, m), star_oracle(f, f.child(id, 1), s, m), true);
    case Kind::Implies:
      return skip(-star_oracle(f, f.child(id, 0), s, m), star_oracle(f, f.child(id, 1), s, m), true);
    case Kind::Eventually:
    case Kind::Always:
    case Kind::Until: {
      if (to_end_shape(f, id))
        return t.back() < n.interval.b ? std::numeric_limits<double>::quiet_NaN()
                                       : stltest::brute(f, id, t, v, 2)[0];
      for (int c : f.children(id))
        if (f.has_temporal(c)) return std::numeric_limits<double>::quiet_NaN();
      if (t.back() < n.interval.a) return std::numeric_limits<double>::quiet_NaN();
      return stltest::brute(f, id, t, v, 2)[0];
    }
    default:
      return stltest::brute(f, id, t, v, 2)[0];
  }
}

struct Counts {
  int decided = 0, exact_values = 0, checks = 0, stars = 0;
};

// Step `mon` through every prefix of `s` and check value / bounds / decided / star against offline.
void check_trace(const Formula& f, const Monitor& mon, const stltest::Signal& s, Counts& counts) {
  const std::size_t n = s.t.size();
  std::vector<double> off(n);
  for (std::size_t m = 0; m < n; ++m) off[m] = offline_prefix(f, s, m + 1);
  std::vector<double> rec(mon.record_size());
  mon.reset(rec.data());
  const Verdict empty = mon.verdict(rec.data());
  REQUIRE(std::isnan(empty.value));
  REQUIRE(std::isnan(empty.star));
  for (std::size_t m = 0; m < n; ++m) {
    mon.step(rec.data(), s.t[m], &s.v[2 * m]);
    REQUIRE(Monitor::samples(rec.data()) == m + 1);
    const Verdict vd = mon.verdict(rec.data());
    INFO("prefix of " << m + 1 << " samples, value " << vd.value << " in [" << vd.lo << ", " << vd.hi
                      << "], offline " << off[m]);
    REQUIRE(vd.exact == mon.exact());
    REQUIRE(vd.lo <= vd.hi);
    if (mon.exact()) {
      REQUIRE(vd.value == off[m]);
      ++counts.exact_values;
    } else if (!vd.decided()) {
      REQUIRE(std::isnan(vd.value));
    }
    for (std::size_t later = m; later < n; ++later) {
      INFO("extension to " << later + 1 << " samples: " << off[later]);
      REQUIRE(vd.lo <= off[later]);
      REQUIRE(off[later] <= vd.hi);
      ++counts.checks;
    }
    if (vd.decided()) {
      REQUIRE(vd.value == vd.lo);
      ++counts.decided;
    }
    const double want_star = star_oracle(f, f.root(), s, m + 1);
    INFO("star " << vd.star << ", oracle " << want_star);
    REQUIRE(same(vd.star, want_star));
    counts.stars += std::isnan(vd.star) ? 1 : 0;
  }
}

}  // namespace

TEST_CASE("monitor equals offline robustness on every prefix (exact fragment)", "[stl]") {
  lgsst::Rng rng(99);
  Counts counts;
  for (int i = 0; i < 2500; ++i) {
    const std::string text = stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 4)), true);
    INFO(text);
    const Formula f = parse(text, kXY);
    const Monitor mon(f);
    REQUIRE(mon.exact());
    for (int k = 0; k < 2; ++k)
      check_trace(f, mon, stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 16))), counts);
  }
  // The random cases reach every situation.
  REQUIRE(counts.decided > counts.exact_values / 10);
  REQUIRE(counts.decided < counts.exact_values * 9 / 10);
  REQUIRE(counts.stars > counts.exact_values / 50);
}

TEST_CASE("monitor bounds are sound for nested formulas", "[stl]") {
  lgsst::Rng rng(1234);
  Counts counts;
  int inexact = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string text = stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 4)));
    INFO(text);
    const Formula f = parse(text, kXY);
    const Monitor mon(f);
    const bool nested = nested_beyond_to_end(f);
    REQUIRE(mon.exact() == !nested);
    inexact += nested ? 1 : 0;
    check_trace(f, mon, stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 14))), counts);
  }
  REQUIRE(inexact > 300);
}

TEST_CASE("monitor equals offline robustness with F[a,b] G phi and G[a,b] F phi leaves", "[stl]") {
  // Settle in R (F G R), patrol to the end (G F R) and, guarded, reach A then stay (F(A & G R)) and
  // respond before the end (G(T -> F R)): exact with one double per leaf. Each formula puts one or
  // two such leaves into a random skeleton with random fragment formulas.
  lgsst::Rng rng(4242);
  Counts counts;
  int finite_values = 0;
  for (int i = 0; i < 1500; ++i) {
    auto leaf = [&] {
      const bool fg = rng.bernoulli(0.5);
      const std::string inner = rng.bernoulli(0.3) ? "" : "[0,inf]";
      std::string body = std::string(fg ? "G" : "F") + inner + "(" +
                         stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(0, 2)), true, false) +
                         ")";
      if (rng.bernoulli(0.5)) {  // guarded: A & G phi under F, A | F phi or A -> F phi under G
        const std::string a = "(" + stltest::gen_formula(rng, 1, true, false) + ")";
        const int form = static_cast<int>(rng.uniform_int(0, 2));
        body = fg ? (form == 0 ? body + " & " + a : a + " & " + body)
                  : (form == 0   ? a + " -> " + body
                     : form == 1 ? a + " | " + body
                                 : body + " | " + a);
      }
      return std::string(fg ? "F" : "G") + stltest::gen_interval(rng) + "(" + body + ")";
    };
    std::string text = leaf();
    const int k = static_cast<int>(rng.uniform_int(0, 3));
    if (k == 1) text = "(" + text + " & " + stltest::gen_formula(rng, 2, true) + ")";
    if (k == 2) text = "(" + text + " | !" + leaf() + ")";
    if (k == 3) text = "(" + stltest::gen_formula(rng, 2, true) + " -> " + text + ")";
    INFO(text);
    const Formula f = parse(text, kXY);
    const Monitor mon(f);
    REQUIRE(mon.exact());
    REQUIRE(mon.record_size() <= 2 + 2 * f.size());
    for (int r = 0; r < 2; ++r) {
      const auto sig = stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 16)));
      check_trace(f, mon, sig, counts);
      finite_values += std::isfinite(offline_prefix(f, sig, sig.t.size())) ? 1 : 0;
    }
  }
  REQUIRE(counts.decided > 0);
  REQUIRE(counts.stars > counts.exact_values / 50);
  REQUIRE(finite_values > 1000);
}

TEST_CASE("monitor: G F R and F G R are R at the last sample, F[a,b] G R is bounded once b is past",
          "[stl]") {
  const Formula gf = parse("G F (x >= 1)", kXY), fg = parse("F G (x >= 1)", kXY);
  const Formula fgb = parse("F[0,1] G (x >= 1)", kXY);
  for (const Formula* f : {&gf, &fg, &fgb}) {
    const Monitor mon(*f);
    REQUIRE(mon.exact());
    REQUIRE(mon.record_size() == 3);
  }
  const Monitor mgf(gf), mfg(fg), mfgb(fgb);
  std::vector<double> a(3), b(3), c(3);
  mgf.reset(a.data());
  mfg.reset(b.data());
  mfgb.reset(c.data());
  const double xs[] = {0.0, 3.0, 2.0, 0.5, 4.0};
  for (int k = 0; k < 5; ++k) {
    const double st[2] = {xs[k], 0.0};
    mgf.step(a.data(), 0.5 * k, st);
    mfg.step(b.data(), 0.5 * k, st);
    mfgb.step(c.data(), 0.5 * k, st);
    REQUIRE(mgf.verdict(a.data()).value == xs[k] - 1.0);
    REQUIRE(mfg.verdict(b.data()).value == xs[k] - 1.0);
    REQUIRE(std::isnan(mgf.verdict(a.data()).star));  // b = inf: star to the end
  }
  // F[0,1] G: the last candidate is t = 1 (x = 2), then min with 0.5 - 1 and 4 - 1.
  const Verdict v = mfgb.verdict(c.data());
  REQUIRE(v.value == -0.5);
  REQUIRE(v.hi == -0.5);
  REQUIRE(v.lo == -kInf);
  REQUIRE(v.hopeless());
  REQUIRE(v.star == -0.5);  // t_last = 2 >= b
  REQUIRE(!mgf.verdict(a.data()).decided());
}

TEST_CASE("sibling records extend a shared parent independently", "[stl]") {
  lgsst::Rng rng(77);
  for (int trial = 0; trial < 60; ++trial) {
    const std::string text = stltest::gen_formula(rng, 3, trial % 3 != 0);
    INFO(text);
    const Formula f = parse(text, kXY);
    const Monitor mon(f);
    const std::size_t rs = mon.record_size();
    struct TreeNode {
      int parent;
      stltest::Signal path;
      Verdict verdict;
    };
    std::vector<TreeNode> nodes;
    std::vector<double> arena;  // one record per tree node, as the planner stores them
    arena.resize(rs);
    mon.reset(arena.data());
    stltest::Signal root;
    root.t = {0.0};
    root.v = {rng.uniform(-2, 2), rng.uniform(-2, 2)};
    mon.step(arena.data(), 0.0, root.v.data());
    nodes.push_back({-1, root, mon.verdict(arena.data())});
    for (int it = 0; it < 60; ++it) {
      const auto p =
          static_cast<std::size_t>(rng.uniform_int(0, static_cast<std::int64_t>(nodes.size()) - 1));
      TreeNode child{static_cast<int>(p), nodes[p].path, {}};
      arena.resize(arena.size() + rs);
      double* rec = arena.data() + (arena.size() - rs);
      std::copy_n(arena.data() + p * rs, rs, rec);  // copy of the parent's record
      const int steps = static_cast<int>(rng.uniform_int(1, 4));
      for (int k = 0; k < steps; ++k) {
        const double t = child.path.t.back() + 0.25 * static_cast<double>(rng.uniform_int(1, 3));
        const double x = static_cast<double>(rng.uniform_int(-2, 2)), y = rng.uniform(-2, 2);
        child.path.t.push_back(t);
        child.path.v.push_back(x);
        child.path.v.push_back(y);
        mon.step(rec, t, &child.path.v[child.path.v.size() - 2]);
      }
      child.verdict = mon.verdict(rec);
      const double off = offline_prefix(f, child.path, child.path.t.size());
      if (mon.exact()) REQUIRE(child.verdict.value == off);
      // Every ancestor's bounds enclose this extension, and the parent's record is untouched.
      for (int a = child.parent; a >= 0; a = nodes[static_cast<std::size_t>(a)].parent) {
        const Verdict& av = nodes[static_cast<std::size_t>(a)].verdict;
        REQUIRE(av.lo <= off);
        REQUIRE(off <= av.hi);
      }
      const Verdict again = mon.verdict(arena.data() + p * rs);
      REQUIRE(same(again.value, nodes[p].verdict.value));
      REQUIRE(same(again.star, nodes[p].verdict.star));
      nodes.push_back(std::move(child));
    }
  }
}

TEST_CASE("star (rho-bar) on the paper's cases", "[stl]") {
  // Paper: "Consider F[4,5](x > 2). It is not possible to assess the trajectory's robustness ...
  // until the first observation of the trajectory for time t = 4 has been made."
  const Formula f = parse("F[4,5](x > 2)", kXY);
  const Monitor mon(f);
  REQUIRE(mon.exact());
  std::vector<double> rec(mon.record_size());
  mon.reset(rec.data());
  const double xs[] = {0, 1, 2, 3, 2.5, 5, 1, 9};
  for (int k = 0; k < 8; ++k) {
    const double state[2] = {xs[k], 0};
    mon.step(rec.data(), k, state);
    const Verdict v = mon.verdict(rec.data());
    if (k < 4) {
      REQUIRE(std::isnan(v.star));  // star before t = 4: J = 0
      REQUIRE(v.value == -kInf);    // offline value of the cut window
      REQUIRE(v.lo == -kInf);
      REQUIRE(v.hi == kInf);
    } else if (k == 4) {
      REQUIRE(v.star == 0.5);
      REQUIRE(v.lo == 0.5);
      REQUIRE_FALSE(v.decided());
    } else {
      REQUIRE(v.star == 3);  // max(0.5, 3), then decided at t >= 5
      REQUIRE(v.decided());
      REQUIRE(v.value == 3);
    }
  }
  // & skips star operands; an all-star conjunction is star; ! keeps star.
  const Formula g = parse("F[4,5](x > 2) & G[0,10](y < 1) & !F[6,7](x > 0)", kXY);
  const Monitor mg(g);
  std::vector<double> r(mg.record_size());
  mg.reset(r.data());
  const double s0[2] = {0, 0.25};
  mg.step(r.data(), 0.0, s0);
  REQUIRE(mg.verdict(r.data()).star == 0.75);
  const double s1[2] = {3, -1};
  mg.step(r.data(), 4.0, s1);
  REQUIRE(mg.verdict(r.data()).star == 0.75);  // min(1, 0.75)
  const Formula h = parse("F[4,5](x > 2) | !G[3,5](x > 2)", kXY);
  const Monitor mh(h);
  std::vector<double> rh(mh.record_size());
  mh.reset(rh.data());
  mh.step(rh.data(), 0.0, s0);
  REQUIRE(std::isnan(mh.verdict(rh.data()).star));
  // Skeleton predicates are evaluated at sample 0 and never star.
  const Formula p = parse("x >= 1 & F[4,5](x > 2)", kXY);
  const Monitor mp(p);
  std::vector<double> rp(mp.record_size());
  mp.reset(rp.data());
  mp.step(rp.data(), 0.0, s0);
  REQUIRE(mp.verdict(rp.data()).star == -1);
  REQUIRE(mp.verdict(rp.data()).value == -kInf);
  REQUIRE(mp.verdict(rp.data()).hi == -1);
}

TEST_CASE("decided: F after its window, U when the prefix-min of phi drops, G at -inf", "[stl]") {
  auto run = [](const std::string& spec, const std::vector<std::pair<double, double>>& samples) {
    const Formula f = parse(spec, kXY);
    const Monitor mon(f);
    std::vector<double> rec(mon.record_size());
    mon.reset(rec.data());
    for (const auto& [t, x] : samples) {
      const double st[2] = {x, 0};
      mon.step(rec.data(), t, st);
    }
    return mon.verdict(rec.data());
  };
  REQUIRE_FALSE(run("F[0,2](x >= 0)", {{0, -1}, {1.5, -2}}).decided());
  REQUIRE(run("F[0,2](x >= 0)", {{0, -1}, {2, -2}}).decided());
  REQUIRE(run("F[0,2](x >= 0)", {{0, -1}, {2, -2}}).value == -1);
  REQUIRE(run("F(x >= 0) | true", {{0, -1}}).decided());
  REQUIRE(run("G(x >= 0) & false", {{0, -1}}).value == -kInf);
  const Verdict u1 = run("x >= 0 U y >= 1", {{0, 3}});  // psi = -1 at 0, phi = 3: later terms may reach 3
  REQUIRE(u1.value == -1);
  REQUIRE(u1.lo == -1);
  REQUIRE(u1.hi == 3);
  REQUIRE(run("x >= 0 U y >= 1", {{0, 3}, {1, -2}}).decided());  // P = -2 <= V = -1
  const Verdict u2 = run("x >= 0 U[5,6] y >= 1", {{0, -2}});  // before the window phi still caps every term
  REQUIRE(u2.lo == -kInf);
  REQUIRE(u2.hi == -2);
  REQUIRE(std::isnan(u2.star));
  REQUIRE(run("false U[5,6] y >= 1", {{0, -2}}).decided());
}

TEST_CASE("paper specifications: exact, small records, step validates times", "[stl]") {
  const std::vector<std::string> names = {"x", "y", "theta"};
  const std::string exp3 =
      "F[0,2](dist((x,y),(0.5,4)) <= 0.3) & F[6,20](dist((x,y),(5,4)) <= 0.3) & F[20,30](dist((x,y),(4,1)) "
      "<= 0.3) & "
      "F[25,90](dist((x,y),(1,1)) <= 0.3) & F[30,120](dist((x,y),(1.25,3.5)) <= 0.3) & "
      "F[35,150](dist((x,y),(4,6)) <= 0.3)";
  const Monitor m3(parse(exp3, names));
  REQUIRE(m3.exact());
  REQUIRE(m3.record_size() == 8);
  REQUIRE(m3.dim() == 3);
  REQUIRE(
      Monitor(parse("G(!(x >= 2.1 & x <= 2.5 & y >= 0.5 & y <= 2.5)) & F(dist((x,y),(5,4)) <= 0.3)", names))
          .exact());
  REQUIRE_FALSE(Monitor(parse("G(x >= 1 -> F[0,2](y >= 1))", names)).exact());
  std::vector<double> rec(m3.record_size());
  m3.reset(rec.data());
  const double s[3] = {0.1, 4.0, 0.0};
  REQUIRE_THROWS_AS(m3.step(rec.data(), 0.5, s), lgsst::InvalidArgument);  // first sample must be t = 0
  m3.step(rec.data(), 0.0, s);
  REQUIRE_THROWS_AS(m3.step(rec.data(), 0.0, s), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(m3.step(rec.data(), -1.0, s), lgsst::InvalidArgument);
  REQUIRE_THROWS_AS(m3.step(rec.data(), std::numeric_limits<double>::quiet_NaN(), s), lgsst::InvalidArgument);
  m3.step(rec.data(), 0.05, s);
  REQUIRE(Monitor::samples(rec.data()) == 2);
  REQUIRE(Monitor::last_time(rec.data()) == 0.05);
  // At (0.1, 4) goal 1 is 0.4 away (robustness 0.3 - 0.4); the other goals are star.
  const Verdict v = m3.verdict(rec.data());
  REQUIRE(v.star == Approx(-0.1));
  REQUIRE(v.value == -kInf);
  REQUIRE_THROWS_AS(Monitor(Formula{}), lgsst::InvalidArgument);
}

TEST_CASE("large predicates and long skeletons use the fallback scratch", "[stl]") {
  // A dist over 100 coordinates needs a stack deeper than the on-stack scratch.
  std::string a = "x", b = "1";
  for (int i = 1; i < 100; ++i) {
    a += ", x";
    b += ", " + std::to_string(i % 3);
  }
  std::string skeleton = "F(dist((" + a + "), (" + b + ")) <= 3)";
  for (int i = 0; i < 200; ++i)
    skeleton = "(" + skeleton + " | x >= " + std::to_string(i) + ") & F[0,1](y <= 1)";
  const Formula f = parse(skeleton, kXY);
  const Monitor mon(f);
  REQUIRE(mon.exact());
  lgsst::Rng rng(3);
  Counts counts;
  check_trace(f, mon, stltest::gen_signal(rng, 6), counts);
  // Right-deep skeletons (deep stacks in verdict()).
  std::string right = "x >= 0";
  for (int i = 0; i < 120; ++i) right = "F[0,1](y >= " + std::to_string(i % 5) + ") | (" + right + ")";
  const Formula g = parse(right, kXY);
  check_trace(g, Monitor(g), stltest::gen_signal(rng, 6), counts);
}

TEST_CASE("monitor equals offline robustness with NaN-producing predicates", "[stl][nan]") {
  lgsst::Rng rng(4242);
  Counts counts;
  for (int i = 0; i < 2000; ++i) {
    // Exact fragment (values compared to the bit) and nested formulas (bounds and star checked).
    const bool fragment = i % 2 == 0;
    const std::string text =
        stltest::gen_formula(rng, static_cast<int>(rng.uniform_int(1, 4)), fragment, true, /*nan*/ true);
    INFO(text);
    const Formula f = parse(text, kXY);
    const Monitor mon(f);
    if (fragment) REQUIRE(mon.exact());
    check_trace(f, mon, stltest::gen_signal(rng, static_cast<std::size_t>(rng.uniform_int(1, 14))), counts);
  }
  REQUIRE(counts.exact_values > 5000);
}

TEST_CASE("monitor: a NaN predicate is -inf in either operand order", "[stl][nan]") {
  const std::vector<std::string> names{"x"};
  for (const char* text : {"F[0,2](x >= 4) & sqrt(x - 5) >= 0", "sqrt(x - 5) >= 0 & F[0,2](x >= 4)",
                           "F[0,2](x >= 4) | sqrt(x - 5) >= 0", "sqrt(x - 5) >= 0 | F[0,2](x >= 4)"}) {
    INFO(text);
    const Formula f = parse(text, names);
    const Monitor mon(f);
    std::vector<double> rec(mon.record_size());
    mon.reset(rec.data());
    const double xs[] = {3.0, 3.0, 6.0};
    for (int k = 0; k < 3; ++k) mon.step(rec.data(), k, &xs[k]);
    const Verdict v = mon.verdict(rec.data());
    const bool is_and = std::string(text).find('&') != std::string::npos;
    CHECK(v.value == (is_and ? -kInf : 2.0));
    CHECK_FALSE(std::isnan(v.star));
  }
}
