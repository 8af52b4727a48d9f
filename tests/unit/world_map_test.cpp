// Occupancy-grid workspaces (FORMATS.md section 3, workspace.map): the grid's exact queries against brute
// force over every non-free cell, the map reader (YAML, PGM P5/P2, PNG), and planning on the example map
// with every sample re-checked against the map.

#include <lgsst/core/error.hpp>
#include <lgsst/core/random.hpp>
#include <lgsst/io/map.hpp>
#include <lgsst/io/models.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/planner.hpp>
#include <lgsst/world/world.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "catch.hpp"

using lgsst::Rng;
using lgsst::Vec2;
using lgsst::world::OccupancyGrid;

namespace {

struct RandomGrid {
  int w, h;
  double s;
  Vec2 origin;
  std::vector<std::uint8_t> blocked;
};

RandomGrid random_grid(Rng& rng, double density) {
  RandomGrid g{static_cast<int>(rng.uniform_int(1, 40)),
               static_cast<int>(rng.uniform_int(1, 40)),
               rng.uniform(0.02, 0.5),
               Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)),
               {}};
  g.blocked.resize(static_cast<std::size_t>(g.w * g.h));
  for (auto& b : g.blocked) b = rng.bernoulli(density) ? 1 : 0;
  return g;
}

/// Squared distance from p to every non-free square, by brute force (validate.py's rule: closed squares).
std::vector<double> brute_d2(const OccupancyGrid& m, const Vec2& p) {
  std::vector<double> out;
  for (int j = 0; j < m.height(); ++j)
    for (int c = 0; c < m.width(); ++c)
      if (m.blocked(c, j)) {
        const auto b = m.cell_box(c, j);
        out.push_back(lgsst::world::detail::box_distance_sq(b.min, b.max, p));
      }
  return out;
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::path(LGSST_BINARY_DIR) / "test-maps" / name;
  std::filesystem::create_directories(d);
  return d.string();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("occupancy grid queries agree with brute force over every non-free cell", "[world][map]") {
  Rng rng(4242);
  for (int g = 0; g < 60; ++g) {
    const double density = std::array<double, 5>{0.0, 0.02, 0.1, 0.5, 1.0}[static_cast<std::size_t>(g % 5)];
    RandomGrid rg = random_grid(rng, density);
    const OccupancyGrid m(rg.w, rg.h, rg.s, rg.origin, rg.blocked);
    const Vec2 lo = rg.origin, hi = m.extent_hi();
    INFO("grid " << g << ": " << rg.w << " x " << rg.h << " cells of " << rg.s << ", density " << density);
    for (int k = 0; k < 300; ++k) {
      // Points inside the extent, often exactly on cell edges and corners.
      Vec2 p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      if (k % 3 == 0) p.x() = lo.x() + static_cast<double>(rng.uniform_int(0, rg.w)) * rg.s;
      if (k % 4 == 0) p.y() = lo.y() + static_cast<double>(rng.uniform_int(0, rg.h)) * rg.s;
      const double r = k % 5 == 0 ? 0.0 : rng.uniform(0.0, 3.0 * rg.s);
      const auto d2 = brute_d2(m, p);
      double best2 = lgsst::kInf;
      bool hit = false;
      for (double v : d2) {
        best2 = std::min(best2, v);
        hit = hit || v <= r * r;
      }
      const double best = std::sqrt(best2);
      INFO("p = (" << p.x() << ", " << p.y() << "), r = " << r);
      REQUIRE(m.hits(p, r) == hit);
      REQUIRE(m.lower_bound(p) <= best);
      const double need = rng.uniform(0.0, 4.0 * rg.s);
      const double d = m.distance(p, need);
      if (best <= need)
        REQUIRE(d == best);  // exact, to the bit
      else
        REQUIRE((d > need && d <= best));
      // Segments: short and long, the predicate "some square within r".
      const Vec2 q = p + Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1)) * (k % 2 == 0 ? rg.s : 10 * rg.s);
      bool seg_hit = false;
      for (int j = 0; j < m.height(); ++j)
        for (int c = 0; c < m.width(); ++c)
          if (m.blocked(c, j)) {
            const auto b = m.cell_box(c, j);
            seg_hit = seg_hit || lgsst::world::detail::segment_box_distance(b.min, b.max, p, q) <= r;
          }
      INFO("q = (" << q.x() << ", " << q.y() << ")");
      REQUIRE(m.segment_hits(p, q, r, [&](double dist) { return dist <= r; }) == seg_hit);
    }
  }
}

TEST_CASE("a workspace with a map and shapes: grid and scan agree, clearance has the exact sign",
          "[world][map]") {
  Rng rng(99);
  RandomGrid rg = random_grid(rng, 0.05);
  rg.w = 60;
  rg.h = 50;
  rg.s = 0.1;
  rg.origin = Vec2(0, 0);
  rg.blocked.assign(60 * 50, 0);
  for (auto& b : rg.blocked) b = rng.bernoulli(0.05) ? 1 : 0;
  auto map = std::make_shared<const OccupancyGrid>(rg.w, rg.h, rg.s, rg.origin, rg.blocked);
  lgsst::world::Workspace ws(Vec2(0, 0), map->extent_hi(), 0.12);
  for (int i = 0; i < 40; ++i)
    ws.add(lgsst::world::Circle{Vec2(rng.uniform(0, 6), rng.uniform(0, 5)), rng.uniform(0.05, 0.2)});
  ws.set_map(map);
  REQUIRE(map->blocked_count() > 0);
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p(rng.uniform(0, 6), rng.uniform(0, 5));
    const bool v = ws.valid(p);
    REQUIRE(v == ws.valid_scan(p));
    const double c = ws.clearance(p);
    REQUIRE(c == ws.clearance_scan(p));
    // Shapes never touch p when v; the map term then is > r; the sign of c says valid or not (0 = touch).
    if (c > 0) REQUIRE(v);
    if (c < 0) REQUIRE(!v);
    const double req = rng.uniform(0.0, 0.3);
    const bool clear = ws.point_clear(p, req);
    // Exact: brute force over the map's squares and the shapes.
    double exact = -lgsst::kInf;
    if (v) {
      const auto d2 = brute_d2(*map, p);
      exact = std::sqrt(*std::min_element(d2.begin(), d2.end())) - ws.robot_radius();
      const Vec2 hi = map->extent_hi();
      double shapes = std::min(std::min(p.x() - 0.0, hi.x() - p.x()), std::min(p.y() - 0.0, hi.y() - p.y()));
      for (const auto& s : ws.obstacles()) shapes = std::min(shapes, lgsst::world::distance(s, p));
      exact = std::min(exact, shapes - ws.robot_radius());
    }
    REQUIRE(clear == (v && exact >= req));
    const Vec2 q = p + Vec2(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));
    REQUIRE(ws.segment_valid(q, p) == ws.segment_valid_scan(q, p));
    REQUIRE(ws.segment_clear(q, p, req) == ws.segment_clear_scan(q, p, req));
  }
}

TEST_CASE("map files: YAML fields, PGM P5 and P2, PNG, and their errors", "[io][map]") {
  const std::string dir = temp_dir("reader");
  // 3 x 2 image: top row 0 (occupied) 205 (unknown) 254 (free); bottom row 254 254 0.
  const std::string px = std::string("\x00\xcd\xfe\xfe\xfe\x00", 6);
  write(dir + "/m.pgm", "P5\n# comment\n3 2\n255\n" + px);
  write(dir + "/a.pgm", "P2\n3 2\n255\n0 205 254\n254 254 0\n");
  const std::string yaml =
      "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196  # unknown (205) is not free\n";
  write(dir + "/m.yaml", yaml);
  write(dir + "/a.yaml",
        "image: \"a.pgm\"\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
  for (const char* name : {"/m.yaml", "/a.yaml"}) {
    const auto m = lgsst::io::load_map(dir + name);
    REQUIRE(m.grid.width() == 3);
    REQUIRE(m.grid.height() == 2);
    CHECK(m.grid.origin() == Vec2(1.0, -2.0));
    CHECK(m.grid.extent_hi() == Vec2(2.5, -1.0));
    // Bottom row (j = 0) is the image's last row.
    CHECK(!m.grid.blocked(0, 0));
    CHECK(!m.grid.blocked(1, 0));
    CHECK(m.grid.blocked(2, 0));
    CHECK(m.grid.blocked(0, 1));
    CHECK(m.grid.blocked(1, 1));  // unknown is an obstacle
    CHECK(!m.grid.blocked(2, 1));
  }
  if (lgsst::io::kPngSupported) {
    const auto png =
        lgsst::io::load_map(std::string(LGSST_SOURCE_DIR) + "/examples/problems/warehouse-png.yaml");
    const auto pgm = lgsst::io::load_map(std::string(LGSST_SOURCE_DIR) + "/examples/problems/warehouse.yaml");
    REQUIRE(png.grid.width() == pgm.grid.width());
    REQUIRE(png.grid.height() == pgm.grid.height());
    for (int j = 0; j < pgm.grid.height(); ++j)
      for (int c = 0; c < pgm.grid.width(); ++c) REQUIRE(png.grid.blocked(c, j) == pgm.grid.blocked(c, j));
  }
  auto fails = [&](const std::string& text, const std::string& expect) {
    write(dir + "/bad.yaml", text);
    INFO(text);
    REQUIRE_THROWS_WITH(lgsst::io::load_map(dir + "/bad.yaml"), Catch::Contains(expect));
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = yaml;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  fails(with("resolution: 0.5", "resolution: 0"), "resolution: expected a number > 0");
  fails(with("resolution: 0.5", "resolution: -1"), "resolution: expected a number > 0");
  fails(with("resolution: 0.5", "resolution: abc"), "resolution: expected a number");
  fails(with("free_thresh: 0.196", "free_thresh: 1.5"), "free_thresh: expected a number in [0, 1]");
  fails(with("occupied_thresh: 0.65", "occupied_thresh: 0.1"), "free_thresh 0.196 above occupied_thresh 0.1");
  fails(with("negate: 0", "negate: 2"), "negate: expected 0 or 1");
  fails(with("origin: [1.0, -2.0, 0.0]", "origin: [1.0, -2.0, 0.5]"), "origin: yaw");
  fails(with("origin: [1.0, -2.0, 0.0]", "origin: [1.0, -2.0]"), "origin: expected three numbers");
  fails(with("image: m.pgm", "image: none.pgm"), "cannot read image");
  fails(with("negate: 0\n", ""), "missing key \"negate\"");
  fails(yaml + "color: red\n", "unknown key \"color\"");
  fails(yaml + "mode: raw\n", "mode: \"raw\" not supported");
  fails(yaml + "  nested: 1\n", "expected a flat `key: value` line");
  REQUIRE_THROWS_WITH(lgsst::io::load_map(dir + "/none.yaml"), Catch::Contains("cannot read map file"));
  // Control characters: refused in the YAML text (a message quotes its lines), escaped in file names,
  // and a NUL in a file name never opens the shorter name before it ("m.yaml\0x" is not "m.yaml").
  fails(with("image: m.pgm", std::string("image: m\0.pgm", 13)), "line 1: control character \\u0000");
  fails(with("negate: 0", "negate: \x01"),
        "line 4: control character \\u0001 (a YAML file holds none but tab)");
  fails(with("image: m.pgm", "image: m\x7f.pgm"), "control character \\u007f");
  REQUIRE_THROWS_WITH(lgsst::io::load_map(dir + std::string("/m.yaml\0x", 9)),
                      Catch::Contains("m.yaml\\u0000x: a file name cannot hold a NUL character"));
  REQUIRE_THROWS_WITH(lgsst::io::load_map(dir + "/no\x01ne.yaml"), Catch::Contains("no\\u0001ne.yaml: "));
  auto image_fails = [&](const std::string& data, const std::string& expect) {
    write(dir + "/bad.pgm", data);
    write(dir + "/bad.yaml", with("image: m.pgm", "image: bad.pgm"));
    INFO(expect);
    REQUIRE_THROWS_WITH(lgsst::io::load_map(dir + "/bad.yaml"), Catch::Contains(expect));
  };
  image_fails("P7\n3 2\n255\n" + px, "does not start with P5 or P2");
  image_fails("P5\n3 2\n255\n" + px.substr(0, 4), "PGM holds 4 bytes of pixels, expected 3 x 2 = 6");
  image_fails("P5\n3 2\n15\n" + px, "maxval 15 is not supported");
  image_fails("P5\n3\n", "bad PGM header");
  image_fails("P5\n100000 100000\n255\n" + px, "too large");
  image_fails("P2\n3 2\n255\n0 205 254\n254 254\n", "PGM (P2) holds 5 pixel values, expected 6");
  image_fails("P2\n3 2\n255\n0 205\n", "too few pixel values");
  image_fails("P2\n3 2\n255\n0 205 254\n254 254 999\n", "above maxval 255");
  image_fails("GIF89a", "not a PGM (P5, P2) or PNG image");
  image_fails(std::string("\x89PNG\r\n\x1a\n", 8) + "short", "PNG truncated");
}

TEST_CASE("planning on the example warehouse map keeps every sample off the map's cells", "[map][e2e]") {
  auto problem = lgsst::io::load_problem(std::string(LGSST_SOURCE_DIR) + "/examples/problems/warehouse.json");
  const OccupancyGrid* map = problem.workspace.map();
  REQUIRE(map != nullptr);
  REQUIRE(map->blocked_count() > 0);
  problem.planner.max_iterations = 60000;
  problem.planner.time_limit = 60;
  problem.planner.stop_at_first = true;
  lgsst::io::visit_model(problem.robot, [&](const auto& dyn) {
    const auto r = lgsst::plan(dyn, problem.workspace, lgsst::io::start_state(dyn, problem),
                               lgsst::io::parse_spec(dyn, problem), problem.planner);
    REQUIRE(r.satisfied);
    REQUIRE(r.trajectory.states.size() > 10);
    const double rad = problem.workspace.robot_radius();
    for (const auto& x : r.trajectory.states) {
      const Vec2 p = dyn.position(x);
      for (double d2 : brute_d2(*map, p)) REQUIRE(d2 > rad * rad);
      for (const auto& s : problem.workspace.obstacles()) REQUIRE(lgsst::world::distance(s, p) > rad);
      REQUIRE(problem.workspace.in_bounds(p));
    }
    return 0;
  });
}
