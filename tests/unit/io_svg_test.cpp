#include <lgsst/io/file.hpp>
#include <lgsst/io/svg.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "catch.hpp"

using lgsst::Vec2;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t k = 0; (k = s.find(what, k)) != std::string::npos; k += what.size()) ++n;
  return n;
}

bool exists(const std::string& path) {
  return std::ifstream(path).good();
}

}  // namespace

TEST_CASE("io: SVG scene transform, escaping, content", "[io]") {
  lgsst::world::Workspace ws(Vec2(0, 0), Vec2(12, 8), 0.2);
  ws.add(lgsst::world::Box{Vec2(2.1, 0.5), Vec2(2.5, 2.5)});
  ws.add(lgsst::world::Circle{Vec2(6, 2), 0.5});
  ws.add(lgsst::world::Polygon{{Vec2(1, 5), Vec2(2, 5), Vec2(1.5, 6)}});
  lgsst::io::SvgScene scene(ws);
  // y up: the top of the world is above (smaller pixel y than) its bottom; x grows to the right; 1 m = scale
  // px.
  REQUIRE(scene.py(8) < scene.py(0));
  REQUIRE(scene.px(12) > scene.px(0));
  REQUIRE(scene.px(1) - scene.px(0) == Approx(scene.scale()));
  REQUIRE(scene.py(0) - scene.py(1) == Approx(scene.scale()));

  scene.set_title("a <title> & \"quotes\" 'too'");
  scene.add_workspace(ws);
  std::vector<lgsst::TimedGoal> goals(2);
  goals[0].region = lgsst::Region::circle(Vec2(0.5, 4), 0.3);
  goals[0].a = 6;
  goals[0].b = 20;
  goals[1].region = lgsst::Region::box(Vec2(9, 3), Vec2(10, 4));
  const lgsst::geometric::LeadPath lead({{Vec2(0.5, 1), Vec2(0.5, 4)}, {Vec2(0.5, 4), Vec2(9.5, 3.5)}},
                                        {goals[0].region, goals[1].region});
  scene.add_lead_path(lead, 0.5, 0.8);
  scene.add_goals(goals);
  const std::vector<lgsst::Region> keep_out{lgsst::Region::circle(Vec2(7.5, 4), 0.6),
                                            lgsst::Region::box(Vec2(3, 6), Vec2(4, 7))};
  scene.add_keep_out(keep_out);
  scene.add_keep_out({});  // nothing to draw, no legend entry
  const std::vector<std::pair<Vec2, Vec2>> tree{{Vec2(1, 1), Vec2(2, 2)}, {Vec2(2, 2), Vec2(3, 2)}};
  scene.add_tree(tree);
  const std::vector<Vec2> traj{Vec2(0.5, 1), Vec2(0.5, 2), Vec2(0.6, 3), Vec2(0.5, 4)};
  const std::vector<double> times{0, 1, 2, 3};
  scene.add_trajectory(traj, times);
  scene.add_start(Vec2(0.5, 1), 1.5707963267948966);
  const std::string svg = scene.str();

  REQUIRE(svg.rfind("<?xml", 0) == 0);
  REQUIRE(svg.find("</svg>\n") == svg.size() - 7);
  REQUIRE(svg.find("a &lt;title&gt; &amp; &quot;quotes&quot; &apos;too&apos;") != std::string::npos);
  REQUIRE(svg.find("<title>") == std::string::npos);
  REQUIRE(svg.find("G0 [6,20]") != std::string::npos);
  REQUIRE(svg.find("G1 [0,\xE2\x88\x9E)") != std::string::npos);  // unbounded window
  for (const char* label : {">L0<", ">L1<", ">L2<"}) REQUIRE(svg.find(label) != std::string::npos);
  REQUIRE(svg.find(">1 m<") != std::string::npos);
  REQUIRE(svg.find("sampler band s_r = 0.5 m") != std::string::npos);
  REQUIRE(svg.find("propagation band r_prop = 0.8 m") != std::string::npos);
  REQUIRE(svg.find("inflated by robot radius 0.2 m") != std::string::npos);
  REQUIRE(svg.find("time along the trajectory (s)") != std::string::npos);
  REQUIRE(svg.find("keep-out region, G(!region)") != std::string::npos);
  REQUIRE(count(svg, "url(#keepout)") == 3);  // two regions and the legend swatch
  REQUIRE(count(svg, "<pattern id=\"keepout\"") == 1);
  REQUIRE(count(svg, "<svg") == 1);
  REQUIRE(count(svg, "<g") == count(svg, "</g>"));
  REQUIRE(count(svg, "<text") == count(svg, "</text>"));
  // The box obstacle [2.1, 2.5] x [0.5, 2.5] is drawn at its pixel rectangle.
  std::ostringstream rect;
  rect << "<rect x=\"" << lgsst::io::svg_detail::f(scene.px(2.1)) << "\" y=\""
       << lgsst::io::svg_detail::f(scene.py(2.5)) << "\"";
  REQUIRE(svg.find(rect.str()) != std::string::npos);
}

TEST_CASE("io: SVG keep-outs for a while are dashed and say when they hold", "[io]") {
  lgsst::io::SvgScene scene(Vec2(0, 0), Vec2(10, 10));
  scene.add_keep_out(std::vector<lgsst::Region>{lgsst::Region::box(Vec2(1, 1), Vec2(2, 2))});
  const std::vector<lgsst::Region> timed{lgsst::Region::box(Vec2(4, 3), Vec2(6, 7)),
                                         lgsst::Region::circle(Vec2(8, 8), 0.5)};
  const std::vector<std::string> labels{"during [0,15]", "door until G2"};
  scene.add_timed_keep_out(timed, labels);
  scene.add_timed_keep_out({}, {});  // nothing to draw
  const std::string svg = scene.str();
  REQUIRE(svg.find(">during [0,15]<") != std::string::npos);
  REQUIRE(svg.find(">door until G2<") != std::string::npos);
  REQUIRE(count(svg, "stroke-dasharray=\"5 3\"") == 3);  // two regions and the legend swatch
  REQUIRE(count(svg, "<pattern id=\"keepout\"") == 1);   // one hatch for both kinds
  REQUIRE(svg.find("keep-out for a while") != std::string::npos);
  REQUIRE(svg.find("keep-out region, G(!region)") != std::string::npos);
}

TEST_CASE("io: SVG write is atomic", "[io]") {
  lgsst::io::SvgScene scene(Vec2(0, 0), Vec2(1, 1));
  const std::string good = std::string(LGSST_BINARY_DIR) + "/io_svg_test.svg";
  scene.write(good);
  REQUIRE(exists(good));
  REQUIRE_FALSE(exists(good + ".tmp"));
  std::ifstream in(good);
  std::stringstream ss;
  ss << in.rdbuf();
  REQUIRE(ss.str() == scene.str());
  std::remove(good.c_str());
  const std::string bad = "/nonexistent-dir/x.svg";
  REQUIRE_THROWS_AS(scene.write(bad), lgsst::Error);
  REQUIRE_THROWS_WITH(scene.write(bad), Catch::Contains("cannot write /nonexistent-dir/x.svg"));
  REQUIRE_FALSE(exists(bad));
  REQUIRE_THROWS_AS(lgsst::io::SvgScene(Vec2(0, 0), Vec2(0, 1)), lgsst::InvalidArgument);
}

TEST_CASE("io: a file name with control characters is written escaped, and one with a NUL is refused",
          "[io]") {
  const std::string dir = std::string(LGSST_BINARY_DIR);
  // "x\0y.json" would open "x": nothing is written, under either name.
  const std::string nul = dir + "/io_svg_test_x" + std::string("\0y.json", 7);
  REQUIRE_THROWS_WITH(lgsst::io::write_file_atomic(nul, "text"),
                      Catch::StartsWith("cannot write " + dir + "/io_svg_test_x\\u0000y.json: ") &&
                          Catch::EndsWith("a file name cannot hold a NUL character"));
  REQUIRE_FALSE(exists(dir + "/io_svg_test_x"));
  REQUIRE_FALSE(exists(dir + "/io_svg_test_x.tmp"));
  // \x01 in a folder that does not exist: the message holds it escaped, as JSON writes it.
  REQUIRE_THROWS_WITH(
      lgsst::io::write_file_atomic(dir + "/no\x01such/x.svg", "text"),
      Catch::Equals("cannot write " + dir + "/no\\u0001such/x.svg: No such file or directory"));
  REQUIRE_THROWS_WITH(lgsst::io::write_file_atomic(dir, "text"),
                      Catch::Equals("cannot write " + dir + ": Is a directory"));
}

TEST_CASE("io: SVG tree thinning draws a bounded, deterministic, evenly spread set of whole edges",
          "[io][svg]") {
  // 1000 edges (chains of 5 segments each, every edge starting at a new point), and a trajectory.
  std::vector<std::pair<Vec2, Vec2>> tree;
  for (int e = 0; e < 1000; ++e) {
    Vec2 a(0.01 * e, 1.0);
    for (int s = 0; s < 5; ++s) {
      const Vec2 b = a + Vec2(0.001, 0.002 * (s + 1));
      tree.emplace_back(a, b);
      a = b;
    }
  }
  std::vector<Vec2> traj;
  std::vector<double> times;
  for (int k = 0; k <= 300; ++k) {
    traj.emplace_back(0.02 * k, 2.0 + 0.001 * k);
    times.push_back(0.05 * k);
  }
  auto picture = [&](std::size_t max_edges, std::size_t* drawn = nullptr) {
    lgsst::io::SvgScene scene(Vec2(0, 0), Vec2(12, 8));
    scene.set_tree_label("tree");
    const std::size_t n = scene.add_tree(tree, max_edges);
    if (drawn != nullptr) *drawn = n;
    scene.add_trajectory(traj, times);
    return scene.str();
  };
  // The tree is one path: its moves (M) are the drawn edges, its lines (L) their segments.
  auto tree_path = [](const std::string& svg) {
    const auto end = svg.find("stroke=\"#78909c\" stroke-opacity=\"0.5\"");
    if (end == std::string::npos) return std::string();
    const auto start = svg.rfind("<path d=\"", end);
    return svg.substr(start, end - start);
  };
  std::size_t drawn = 0;
  const std::string all = picture(lgsst::io::SvgScene::kAllTreeEdges, &drawn);
  REQUIRE(drawn == 1000);
  REQUIRE(count(tree_path(all), "M") == 1000);
  REQUIRE(count(tree_path(all), "L") == 5000);
  REQUIRE(all.find("edges drawn") == std::string::npos);  // nothing left out, nothing said
  for (std::size_t m : {std::size_t{1}, std::size_t{7}, std::size_t{300}, std::size_t{999}}) {
    const std::string thin = picture(m, &drawn);
    INFO("max " << m);
    REQUIRE(drawn == m);
    REQUIRE(count(tree_path(thin), "M") == m);
    REQUIRE(count(tree_path(thin), "L") == 5 * m);  // whole edges
    REQUIRE(thin.find(", " + std::to_string(m) + " of 1000 edges drawn") != std::string::npos);
    REQUIRE(thin == picture(m));  // deterministic
    REQUIRE(thin.size() < all.size());
  }
  // Evenly spread: with 10 of 1000, the kept edges are every 100th (starting x 0.99, 1.99, ...).
  const std::string ten = tree_path(picture(10));
  lgsst::io::SvgScene probe(Vec2(0, 0), Vec2(12, 8));
  for (int e = 99; e < 1000; e += 100)
    REQUIRE(ten.find("M" + lgsst::io::svg_detail::f(probe.px(0.01 * e)) + " ") != std::string::npos);
  REQUIRE(ten.find("M" + lgsst::io::svg_detail::f(probe.px(0.0)) + " ") == std::string::npos);
  // None: no tree at all; the trajectory is drawn in full in every case.
  const std::string none = picture(0, &drawn);
  REQUIRE(drawn == 0);
  REQUIRE(tree_path(none).empty());
  // The trajectory (its white casing is one path through every point) is the same in every picture.
  auto casing = [](const std::string& svg) {
    const auto end = svg.find("stroke=\"white\" stroke-width=\"5\"");
    REQUIRE(end != std::string::npos);
    const auto start = svg.rfind("<path d=\"", end);
    return svg.substr(start, end - start);
  };
  REQUIRE(count(casing(all), "L") == 300);
  REQUIRE(casing(none) == casing(all));
  REQUIRE(casing(picture(10)) == casing(all));
  // The default bound applies when none is given.
  lgsst::io::SvgScene scene(Vec2(0, 0), Vec2(12, 8));
  REQUIRE(scene.add_tree(tree) == lgsst::io::SvgScene::kDefaultTreeEdges);
}
