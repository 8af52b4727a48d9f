#include <lgsst/io/file.hpp>
#include <lgsst/io/problem.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "catch.hpp"

using nlohmann::json;

namespace {

json base() {
  return json::parse(R"J({
    "name": "t",
    "workspace": {"x": [0, 12], "y": [0, 8],
                  "obstacles": [{"type": "box", "min": [2.1, 0.5], "max": [2.5, 2.5]},
                                {"type": "circle", "center": [6, 2], "radius": 0.5},
                                {"type": "polygon", "points": [[1, 5], [2, 5], [1.5, 6]]}]},
    "robot": {"model": "ackermann", "wheelbase": 0.4, "speed": [0, 1.5], "steering": [-0.5, 0.5]},
    "start": [0.5, 1.0, 1.5707963267948966],
    "spec": "F[0,3](dist((x,y),(0.5,4)) <= 0.3)",
    "planner": {"time_limit": 10.0, "seed": 1}
  })J");
}

std::string problem_path(const std::string& name) {
  return std::string(LGSST_SOURCE_DIR) + "/examples/problems/" + name + ".json";
}

// {"a":{"a":...{}...}} nested `depth` objects deep.
std::string deep_objects(std::size_t depth) {
  std::string text;
  for (std::size_t i = 0; i < depth; ++i) text += i + 1 < depth ? "{\"a\":" : "{";
  return text + std::string(depth, '}');
}

// An array nested `depth` deep, built without recursion.
json deep_array(std::size_t depth) {
  json j = json::array();
  for (std::size_t i = 1; i < depth; ++i) {
    json outer = json::array();
    outer.push_back(std::move(j));
    j = std::move(outer);
  }
  return j;
}

struct BadCase {
  const char* what;
  std::function<void(json&)> mutate;
  const char* prefix;    // expected start of the message (the JSON path and colon)
  const char* contains;  // and a piece of the explanation
};

}  // namespace

TEST_CASE("io: bad problem documents name the offending value", "[io]") {
  const std::vector<BadCase> cases{
      {"top level not an object", [](json& j) { j = json::array(); }, "/: ", "expected an object"},
      {"unknown top-level key", [](json& j) { j["colour"] = 1; }, "/colour: ", "unknown key"},
      {"name not a string", [](json& j) { j["name"] = 3; }, "/name: ", "expected a string, got number 3"},
      {"missing workspace", [](json& j) { j.erase("workspace"); }, "/workspace: ", "required key is missing"},
      {"missing robot", [](json& j) { j.erase("robot"); }, "/robot: ", "required key is missing"},
      {"missing start", [](json& j) { j.erase("start"); }, "/start: ", "required key is missing"},
      {"missing spec", [](json& j) { j.erase("spec"); }, "/spec: ", "required key is missing"},
      {"spec not a string", [](json& j) { j["spec"] = json::array(); }, "/spec: ", "expected a string"},
      {"empty spec", [](json& j) { j["spec"] = "  "; }, "/spec: ", "empty"},
      {"workspace not an object", [](json& j) { j["workspace"] = 5; }, "/workspace: ", "expected an object"},
      {"workspace unknown key",
       [](json& j) {
         j["workspace"]["z"] = json::array({0, 1});
       },
       "/workspace/z: ", "unknown key"},
      {"workspace x three numbers",
       [](json& j) {
         j["workspace"]["x"] = json::array({0, 1, 2});
       },
       "/workspace/x: ", "got 3"},
      {"workspace x reversed",
       [](json& j) {
         j["workspace"]["x"] = json::array({5, 1});
       },
       "/workspace/x: ", "min must be < max"},
      {"workspace y empty",
       [](json& j) {
         j["workspace"]["y"] = json::array({1, 1});
       },
       "/workspace/y: ", "min must be < max"},
      {"workspace y string element", [](json& j) { j["workspace"]["y"][1] = "8"; },
       "/workspace/y/1: ", "expected a number, got string \"8\""},
      {"obstacles not an array", [](json& j) { j["workspace"]["obstacles"] = json::object(); },
       "/workspace/obstacles: ", "expected an array"},
      {"obstacle missing type", [](json& j) { j["workspace"]["obstacles"][0].erase("type"); },
       "/workspace/obstacles/0/type: ", "missing"},
      {"obstacle unknown type", [](json& j) { j["workspace"]["obstacles"][1]["type"] = "triangle"; },
       "/workspace/obstacles/1/type: ", "unknown obstacle type \"triangle\""},
      {"obstacle unknown key", [](json& j) { j["workspace"]["obstacles"][1]["color"] = "red"; },
       "/workspace/obstacles/1/color: ", "unknown key for a circle"},
      {"circle radius string", [](json& j) { j["workspace"]["obstacles"][1]["radius"] = "a"; },
       "/workspace/obstacles/1/radius: ", "expected a number, got string \"a\""},
      {"circle radius zero", [](json& j) { j["workspace"]["obstacles"][1]["radius"] = 0; },
       "/workspace/obstacles/1/radius: ", "must be > 0"},
      {"circle radius negative", [](json& j) { j["workspace"]["obstacles"][1]["radius"] = -1; },
       "/workspace/obstacles/1/radius: ", "must be > 0, got -1"},
      {"box max below min",
       [](json& j) {
         j["workspace"]["obstacles"][0]["max"] = json::array({2.0, 2.5});
       },
       "/workspace/obstacles/0/max: ", "must be > min"},
      {"box min missing", [](json& j) { j["workspace"]["obstacles"][0].erase("min"); },
       "/workspace/obstacles/0/min: ", "missing"},
      {"polygon two points",
       [](json& j) { j["workspace"]["obstacles"][2]["points"] = json::parse("[[0,0],[1,1]]"); },
       "/workspace/obstacles/2/points: ", "at least 3 points"},
      {"polygon bad point", [](json& j) { j["workspace"]["obstacles"][2]["points"][1] = json::array({1}); },
       "/workspace/obstacles/2/points/1: ", "got 1"},
      {"polygon self-intersecting",
       [](json& j) { j["workspace"]["obstacles"][2]["points"] = json::parse("[[0,5],[1,6],[1,5],[0,6]]"); },
       "/workspace/obstacles/2/points: ", "not simple"},
      {"robot not an object", [](json& j) { j["robot"] = "car"; }, "/robot: ", "expected an object"},
      {"robot missing model", [](json& j) { j["robot"].erase("model"); }, "/robot/model: ", "missing"},
      {"unknown robot model", [](json& j) { j["robot"]["model"] = "tank"; },
       "/robot/model: ", "unknown robot model \"tank\""},
      {"robot unknown key", [](json& j) { j["robot"]["mass"] = 3; },
       "/robot/mass: ", "unknown key for model ackermann"},
      {"turn_rate is not an ackermann key",
       [](json& j) {
         j["robot"]["turn_rate"] = json::array({-1, 1});
       },
       "/robot/turn_rate: ", "unknown key"},
      {"wheelbase zero", [](json& j) { j["robot"]["wheelbase"] = 0; },
       "/robot/wheelbase: ", "must be > 0, got 0"},
      {"wheelbase negative", [](json& j) { j["robot"]["wheelbase"] = -0.4; },
       "/robot/wheelbase: ", "must be > 0, got -0.4"},
      {"wheelbase null", [](json& j) { j["robot"]["wheelbase"] = nullptr; },
       "/robot/wheelbase: ", "expected a number, got null"},
      {"speed reversed",
       [](json& j) {
         j["robot"]["speed"] = json::array({1.5, 0});
       },
       "/robot/speed: ", "min must be <= max"},
      {"speed zero",
       [](json& j) {
         j["robot"]["speed"] = json::array({0, 0});
       },
       "/robot/speed: ", "cannot move"},
      {"steering reversed",
       [](json& j) {
         j["robot"]["steering"] = json::array({0.5, -0.5});
       },
       "/robot/steering: ", "min must be <= max"},
      {"steering beyond 90 degrees",
       [](json& j) {
         j["robot"]["steering"] = json::array({-2, 2});
       },
       "/robot/steering: ", "(-pi/2, pi/2)"},
      {"radius negative", [](json& j) { j["robot"]["radius"] = -0.1; }, "/robot/radius: ", "must be >= 0"},
      {"radius too big", [](json& j) { j["robot"]["radius"] = 5; }, "/robot/radius: ", "does not fit"},
      {"start too short",
       [](json& j) {
         j["start"] = json::array({0.5, 1});
       },
       "/start: ", "expected 3 numbers for model ackermann, got 2"},
      {"start not an array", [](json& j) { j["start"] = 1; }, "/start: ", "expected an array"},
      {"start element string", [](json& j) { j["start"][2] = "north"; }, "/start/2: ", "expected a number"},
      {"start in a box",
       [](json& j) {
         j["start"] = json::array({2.3, 1.0, 0});
       },
       "/start: ", "start (2.3, 1) is in collision with obstacle 0 (box)"},
      {"start in a circle",
       [](json& j) {
         j["start"] = json::array({6, 2.2, 0});
       },
       "/start: ", "in collision with obstacle 1 (circle)"},
      {"start in a polygon",
       [](json& j) {
         j["start"] = json::array({1.5, 5.2, 0});
       },
       "/start: ", "in collision with obstacle 2 (polygon)"},
      {"start near a box with a robot radius",
       [](json& j) {
         j["robot"]["radius"] = 0.3;
         j["start"] = json::array({1.9, 1.0, 0});
       },
       "/start: ", "in collision with obstacle 0 (box)"},
      {"start out of bounds",
       [](json& j) {
         j["start"] = json::array({13, 1.0, 0});
       },
       "/start: ", "out of bounds"},
      {"start on the wall with a radius",
       [](json& j) {
         j["robot"]["radius"] = 0.2;
         j["start"] = json::array({0.1, 4.0, 0});
       },
       "/start: ", "out of bounds"},
      {"planner not an object", [](json& j) { j["planner"] = json::array(); },
       "/planner: ", "expected an object"},
      {"planner unknown key", [](json& j) { j["planner"]["foo"] = 1; }, "/planner/foo: ", "unknown key"},
      {"step negative", [](json& j) { j["planner"]["step"] = -0.1; },
       "/planner/step: ", "must be > 0, got -0.1"},
      {"step zero", [](json& j) { j["planner"]["step"] = 0; }, "/planner/step: ", "must be > 0"},
      {"time_limit zero", [](json& j) { j["planner"]["time_limit"] = 0; },
       "/planner/time_limit: ", "must be > 0"},
      {"time_limit too long for the clock", [](json& j) { j["planner"]["time_limit"] = 1e300; },
       "/planner/time_limit: ", "must be <= 1e9 (s), got 1e+300"},
      {"polygon with too many points",
       [](json& j) {
         json pts = json::array();
         for (int i = 0; i < 10001; ++i)
           pts.push_back({std::cos(i * 6.283185307179586 / 10001), std::sin(i * 6.283185307179586 / 10001)});
         j["workspace"]["obstacles"][2]["points"] = pts;
       },
       "/workspace/obstacles/2/points: ", "at most 10000 points, got 10001"},
      {"time_limit string", [](json& j) { j["planner"]["time_limit"] = "10"; },
       "/planner/time_limit: ", "expected a number"},
      {"unknown algorithm", [](json& j) { j["planner"]["algorithm"] = "rrt"; },
       "/planner/algorithm: ", "unknown algorithm \"rrt\""},
      {"unknown cost", [](json& j) { j["planner"]["cost"] = "time"; }, "/planner/cost: ", "unknown cost"},
      {"unknown integration", [](json& j) { j["planner"]["integration"] = "rk45"; },
       "/planner/integration: ", "unknown integration"},
      {"seed negative", [](json& j) { j["planner"]["seed"] = -1; }, "/planner/seed: ", "must be >= 0"},
      {"seed fractional", [](json& j) { j["planner"]["seed"] = 1.5; },
       "/planner/seed: ", "expected an integer"},
      {"min_steps zero", [](json& j) { j["planner"]["min_steps"] = 0; },
       "/planner/min_steps: ", "must be >= 1"},
      {"min_steps above max_steps",
       [](json& j) {
         j["planner"]["min_steps"] = 30;
         j["planner"]["max_steps"] = 20;
       },
       "/planner/min_steps: ", "must be <= max_steps (20), got 30"},
      {"max_steps below default min_steps", [](json& j) { j["planner"]["max_steps"] = 1; },
       "/planner/max_steps: ", "must be >= min_steps (2)"},
      {"selection_radius zero", [](json& j) { j["planner"]["selection_radius"] = 0; },
       "/planner/selection_radius: ", "must be > 0"},
      {"pruning_radius negative", [](json& j) { j["planner"]["pruning_radius"] = -1; },
       "/planner/pruning_radius: ", "must be > 0"},
      {"sampler_radius zero", [](json& j) { j["planner"]["sampler_radius"] = 0; },
       "/planner/sampler_radius: ", "must be > 0"},
      {"propagation_radius negative", [](json& j) { j["planner"]["propagation_radius"] = -0.8; },
       "/planner/propagation_radius: ", "must be > 0"},
      {"goal_bias above one", [](json& j) { j["planner"]["goal_bias"] = 1.5; },
       "/planner/goal_bias: ", "must be in [0, 1]"},
      {"threads zero", [](json& j) { j["planner"]["threads"] = 0; }, "/planner/threads: ", "must be >= 1"},
      {"stop_at_first not a bool", [](json& j) { j["planner"]["stop_at_first"] = 1; },
       "/planner/stop_at_first: ", "expected true or false"},
      {"prune not a bool", [](json& j) { j["planner"]["prune"] = "yes"; },
       "/planner/prune: ", "expected true or false"},
      {"time_weight negative", [](json& j) { j["planner"]["time_weight"] = -1; },
       "/planner/time_weight: ", "must be >= 0"},
      {"lead_iterations zero", [](json& j) { j["planner"]["lead_iterations"] = 0; },
       "/planner/lead_iterations: ", "must be >= 1"},
      {"lead_margin negative", [](json& j) { j["planner"]["lead_margin"] = -0.1; },
       "/planner/lead_margin: ", "must be >= 0"},
      {"horizon negative", [](json& j) { j["planner"]["horizon"] = -5; },
       "/planner/horizon: ", "must be >= 0"},
      {"timed_lead not a bool", [](json& j) { j["planner"]["timed_lead"] = 0; },
       "/planner/timed_lead: ", "expected true or false"},
      {"nominal_speed above one", [](json& j) { j["planner"]["nominal_speed"] = 1.2; },
       "/planner/nominal_speed: ", "(0, 1]"},
      {"nominal_speed zero", [](json& j) { j["planner"]["nominal_speed"] = 0; },
       "/planner/nominal_speed: ", "must be in (0, 1], got 0"},
      {"time_spread negative", [](json& j) { j["planner"]["time_spread"] = -1; },
       "/planner/time_spread: ", "must be >= 0"},
      {"blossom zero", [](json& j) { j["planner"]["blossom"] = 0; }, "/planner/blossom: ", "must be >= 1"},
      {"sst_star not a boolean", [](json& j) { j["planner"]["sst_star"] = 1; },
       "/planner/sst_star: ", "expected true or false"},
      {"sst_star_iterations zero", [](json& j) { j["planner"]["sst_star_iterations"] = 0; },
       "/planner/sst_star_iterations: ", "must be >= 1"},
      {"sst_star_factor one", [](json& j) { j["planner"]["sst_star_factor"] = 1.0; },
       "/planner/sst_star_factor: ", "(0, 1), got 1"},
      {"sst_star_factor negative", [](json& j) { j["planner"]["sst_star_factor"] = -0.5; },
       "/planner/sst_star_factor: ", "(0, 1), got -0.5"},
      {"speed_bias above one", [](json& j) { j["planner"]["speed_bias"] = 2; },
       "/planner/speed_bias: ", "must be in [0, 1]"},
      {"max_iterations negative", [](json& j) { j["planner"]["max_iterations"] = -5; },
       "/planner/max_iterations: ", "must be >= 0"},
      // A caller-built document may be deeper than any parsed one: messages must not recurse into it.
      {"name a 100000-deep array", [](json& j) { j["name"] = deep_array(100000); },
       "/name: ", "expected a string, got array [[[[...]]]]"},
      {"name a huge array", [](json& j) { j["name"] = json(std::vector<int>(1000000, 7)); },
       "/name: ", "expected a string, got array [7,7,7,"},
      {"model with invalid UTF-8", [](json& j) { j["robot"]["model"] = std::string("tank\xff"); },
       "/robot/model: ", "unknown robot model \"tank"},
      // Control characters in a key are written escaped: a raw NUL ended what() at "/ro".
      {"key with a NUL", [](json& j) { j["robot"][std::string("ro\0bo", 5)] = 1; },
       "/robot/ro\\u0000bo: ", "unknown key"},
      {"key with control characters", [](json& j) { j["planner"]["ti\x01\x1f\x7fme"] = 3; },
       "/planner/ti\\u0001\\u001f\\u007fme: ", "unknown key"},
  };
  REQUIRE(cases.size() >= 30);
  for (const auto& c : cases) {
    json j = base();
    c.mutate(j);
    INFO(c.what);
    try {
      (void)lgsst::io::parse_problem(j);
      FAIL("no error for: " << c.what);
    } catch (const lgsst::ProblemError& e) {
      const std::string m = e.what();
      INFO("message: " << m);
      REQUIRE(m.rfind(c.prefix, 0) == 0);
      REQUIRE(m.find(c.contains) != std::string::npos);
      // path() is the pointer without the trailing ": ".
      const std::string prefix = c.prefix;
      const std::string expected_path = prefix == "/: " ? "" : prefix.substr(0, prefix.size() - 2);
      REQUIRE(e.path() == expected_path);
    }
  }
}

TEST_CASE("io: bad problem text", "[io]") {
  struct TextCase {
    const char* what;
    std::string text;
    const char* prefix;
    const char* contains;
  };
  const std::string good = base().dump();
  std::string dup = good;
  dup.insert(dup.find("\"wheelbase\""), "\"wheelbase\":0.5,");
  std::string dup_nested = good;
  dup_nested.insert(dup_nested.find("\"radius\":0.5"), "\"radius\":1,");
  std::string huge = good;
  huge.replace(huge.find("\"wheelbase\":0.4"), 15, "\"wheelbase\":1e400");
  const std::vector<TextCase> cases{
      {"empty", "", "/: ", "empty file"},
      {"whitespace only", " \n\t ", "/: ", "empty file"},
      {"syntax error", "{\n  \"name\": \"x\",\n  \"spec\": ]\n}",
       "/: ", "not valid JSON: parse error at line 3, column"},
      {"truncated", good.substr(0, good.size() / 2), "/: ", "not valid JSON"},
      {"trailing garbage", good + " {}", "/: ", "not valid JSON"},
      {"duplicate key", dup, "/robot/wheelbase: ", "duplicate key"},
      {"duplicate key in an array element", dup_nested, "/workspace/obstacles/1/radius: ", "duplicate key"},
      {"number overflow", huge, "/: ", "not valid JSON"},
      {"a bare number", "42", "/: ", "expected an object, got number 42"},
      // Found by hand (issue: hardening): 100,000 nested arrays overflowed the stack in json::dump().
      {"arrays nested 100000 deep", std::string(100000, '[') + std::string(100000, ']'), "/0/0/0/0/0/",
       "nested more than 256 levels deep"},
      {"objects nested 100000 deep", deep_objects(100000), "/a/a/a/a/", "nested more than 256 levels deep"},
      {"a deep start array", R"({"start": )" + std::string(300, '[') + std::string(300, ']') + "}",
       "/start/0/0/0/", "nested more than 256 levels deep"},
      {"nesting just inside the cap is an ordinary error", std::string(256, '[') + std::string(256, ']'),
       "/: ", "expected an object, got array [[[[...]]]]"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    try {
      (void)lgsst::io::parse_problem_text(c.text);
      FAIL("no error for: " << c.what);
    } catch (const lgsst::ProblemError& e) {
      const std::string m = e.what();
      INFO("message: " << m);
      REQUIRE(m.rfind(c.prefix, 0) == 0);
      REQUIRE(m.find(c.contains) != std::string::npos);
    }
  }
  // The good document parses.
  const auto p = lgsst::io::parse_problem_text(good);
  REQUIRE(p.workspace.obstacles().size() == 3);
}

TEST_CASE("io: unreadable files", "[io]") {
  REQUIRE_THROWS_WITH(lgsst::io::load_problem("/nonexistent/dir/p.json"),
                      Catch::StartsWith("/: cannot read /nonexistent/dir/p.json: No such file or directory"));
  REQUIRE_THROWS_WITH(lgsst::io::load_problem("/tmp"), Catch::Contains("cannot read /tmp: Is a directory"));
  const std::string empty = std::string(LGSST_BINARY_DIR) + "/io_problem_test_empty.json";
  { std::ofstream(empty).flush(); }
  REQUIRE_THROWS_WITH(lgsst::io::load_problem(empty), Catch::Contains("empty file"));
  // A NUL ends the name the system would open: "<paper-exp1>\0x" must not read paper-exp1.
  REQUIRE_THROWS_WITH(lgsst::io::load_problem(problem_path("paper-exp1") + std::string("\0x", 2)),
                      Catch::EndsWith("paper-exp1.json\\u0000x: a file name cannot hold a NUL character"));
  json j = base();
  j["workspace"] = {{"map", std::string("../../examples/problems/warehouse.yaml\0x", 40)}};
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(j, std::string(LGSST_SOURCE_DIR) + "/tests/unit"),
                      Catch::StartsWith("/workspace/map: cannot read map file ") &&
                          Catch::EndsWith("warehouse.yaml\\u0000x: a file name cannot hold a NUL character"));
  std::remove(empty.c_str());
}

TEST_CASE("io: read_file gives a file's bytes or the reason, never throwing for a bad name", "[io]") {
  const std::string path = std::string(LGSST_BINARY_DIR) + "/io_problem_test_bytes.bin";
  const std::string bytes("a\0b\r\n\xff", 6);  // binary: no translation, a NUL kept
  { std::ofstream(path, std::ios::binary) << bytes; }
  const lgsst::io::FileText ok = lgsst::io::read_file(path);
  REQUIRE(ok.error.empty());
  REQUIRE(ok.text == bytes);
  REQUIRE(lgsst::io::read_file(path + std::string("\0", 1)).error ==
          "a file name cannot hold a NUL character");
  REQUIRE(lgsst::io::read_file(std::string(LGSST_BINARY_DIR)).error == "Is a directory");
  REQUIRE(lgsst::io::read_file(path + ".missing").error == "No such file or directory");
  const lgsst::io::FileText none = lgsst::io::read_file(path + ".missing");
  REQUIRE(none.text.empty());
  std::remove(path.c_str());
}

TEST_CASE("io: the paper's problems load", "[io]") {
  const auto p1 = lgsst::io::load_problem(problem_path("paper-exp1"));
  REQUIRE(p1.name == "paper-exp1");
  REQUIRE(p1.workspace.lo() == lgsst::Vec2(0, 0));
  REQUIRE(p1.workspace.hi() == lgsst::Vec2(12, 8));
  REQUIRE(p1.workspace.obstacles().empty());
  REQUIRE(p1.start == std::vector<double>{0.5, 4.0, 0.0});
  REQUIRE(p1.spec == "F(dist((x,y),(5,4)) <= 0.3) & F(dist((x,y),(10,4)) <= 0.3)");
  REQUIRE(p1.planner.time_limit == 10.0);
  REQUIRE(p1.planner.seed == 1);

  const auto p2 = lgsst::io::load_problem(problem_path("paper-exp2"));
  REQUIRE(p2.robot.model == "ackermann");
  REQUIRE(p2.robot.wheelbase == 0.4);
  REQUIRE(p2.robot.speed == std::array<double, 2>{0.0, 1.5});
  REQUIRE(p2.robot.steering == std::array<double, 2>{-0.5, 0.5});
  REQUIRE(p2.robot.radius == 0.0);
  REQUIRE(p2.workspace.obstacles().size() == 1);
  const auto& box = std::get<lgsst::world::Box>(p2.workspace.obstacles()[0]);
  REQUIRE(box.min == lgsst::Vec2(2.1, 0.5));
  REQUIRE(box.max == lgsst::Vec2(2.5, 2.5));
  REQUIRE(p2.start[2] == 1.5707963267948966);
  REQUIRE(p2.spec.find("F[35,65](dist((x,y),(10,1)) <= 0.3)") != std::string::npos);
  // Defaults of the keys the file leaves out.
  const lgsst::PlannerOptions defaults;
  REQUIRE(p2.planner.step == defaults.step);
  REQUIRE(p2.planner.algorithm == lgsst::Algorithm::LgSstStl);

  const auto p3 = lgsst::io::load_problem(problem_path("paper-exp3"));
  REQUIRE(p3.workspace.hi() == lgsst::Vec2(6, 7));
  REQUIRE(p3.start == std::vector<double>{0.1, 4.0, 0.0});
  REQUIRE(p3.spec.find("F[35,150](dist((x,y),(4,6)) <= 0.3)") != std::string::npos);

  // The document load_problem hands back (the Python module merges overrides into it) is the file's.
  nlohmann::json doc;
  const auto again = lgsst::io::load_problem(problem_path("paper-exp3"), &doc);
  REQUIRE(again.spec == p3.spec);
  std::ifstream in(problem_path("paper-exp3"));
  REQUIRE(doc == nlohmann::json::parse(in));
  REQUIRE(doc.at("spec").get<std::string>() == p3.spec);
  // A problem that does not load leaves the document untouched.
  nlohmann::json kept = {{"kept", true}};
  REQUIRE_THROWS(lgsst::io::load_problem("/nonexistent/p.json", &kept));
  REQUIRE(kept == nlohmann::json{{"kept", true}});
}

TEST_CASE("io: every planner key and the other models", "[io]") {
  json j = base();
  j["planner"] =
      json::parse(R"({"algorithm": "sst-stl", "time_limit": 2.5, "seed": 18446744073709551615, "step": 0.1,
    "min_steps": 3, "max_steps": 7, "selection_radius": 0.2, "pruning_radius": 0.05, "sampler_radius": 0.6,
    "propagation_radius": 0.9, "goal_bias": 0.1, "threads": 4, "stop_at_first": true, "cost": "robustness",
    "prune": false, "time_weight": 0.2, "angle_weight": 0.4, "spatial_bias": false, "propagation_check": false,
    "layer_check": false, "integration": "euler", "max_iterations": 5000, "lead_iterations": 100,
    "lead_margin": 0.05, "horizon": 80, "timed_lead": false, "nominal_speed": 0.8, "time_spread": 1.5,
    "speed_bias": 0.25, "blossom": 4, "sst_star": true, "sst_star_iterations": 777,
    "sst_star_factor": 0.6})");
  const auto p = lgsst::io::parse_problem(j);
  const auto& o = p.planner;
  REQUIRE(o.algorithm == lgsst::Algorithm::SstStl);
  REQUIRE(o.time_limit == 2.5);
  REQUIRE(o.seed == 18446744073709551615ULL);
  REQUIRE(o.step == 0.1);
  REQUIRE(o.min_steps == 3);
  REQUIRE(o.max_steps == 7);
  REQUIRE(o.selection_radius == 0.2);
  REQUIRE(o.pruning_radius == 0.05);
  REQUIRE(o.sampler_radius == 0.6);
  REQUIRE(o.propagation_radius == 0.9);
  REQUIRE(o.goal_bias == 0.1);
  REQUIRE(o.threads == 4);
  REQUIRE(o.stop_at_first);
  REQUIRE(o.cost == lgsst::CostMode::Robustness);
  REQUIRE_FALSE(o.prune);
  REQUIRE(o.time_weight == 0.2);
  REQUIRE(o.angle_weight == 0.4);
  REQUIRE_FALSE(o.spatial_bias);
  REQUIRE_FALSE(o.propagation_check);
  REQUIRE_FALSE(o.layer_check);
  REQUIRE(o.integration == lgsst::IntegrationMethod::Euler);
  REQUIRE(o.max_iterations == 5000);
  REQUIRE(o.lead_iterations == 100);
  REQUIRE(o.lead_margin == 0.05);
  REQUIRE(o.horizon == 80);
  REQUIRE_FALSE(o.timed_lead);
  REQUIRE(o.nominal_speed == 0.8);
  REQUIRE(o.time_spread == 1.5);
  REQUIRE(o.speed_bias == 0.25);
  REQUIRE(o.blossom == 4);
  REQUIRE(o.sst_star);
  REQUIRE(o.sst_star_iterations == 777);
  REQUIRE(o.sst_star_factor == 0.6);

  json u = base();
  u["robot"] =
      json::parse(R"({"model": "unicycle", "speed": [-0.5, 1], "turn_rate": [-2, 2], "radius": 0.1})");
  const auto pu = lgsst::io::parse_problem(u);
  REQUIRE(pu.robot.model == "unicycle");
  REQUIRE(pu.robot.turn_rate == std::array<double, 2>{-2, 2});
  REQUIRE(pu.workspace.robot_radius() == 0.1);
  u["robot"]["wheelbase"] = 0.3;
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(u),
                      Catch::StartsWith("/robot/wheelbase: unknown key for model unicycle"));

  json s = base();
  s["robot"] =
      json::parse(R"({"model": "second-order-car", "wheelbase": 0.5, "speed": [0, 2], "steering": [-0.4, 0.4],
                               "acceleration": [-2, 1], "steering_rate": [-0.5, 0.5]})");
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(s),
                      Catch::StartsWith("/start: expected 5 numbers for model second-order-car, got 3"));
  s["start"] = json::array({0.5, 1.0, 0.0, 0.0, 0.0});
  const auto ps = lgsst::io::parse_problem(s);
  REQUIRE(ps.robot.acceleration == std::array<double, 2>{-2, 1});
  REQUIRE(ps.start.size() == 5);
  s["start"][3] = 3.0;
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(s), Catch::StartsWith("/start/3: initial speed 3"));
  // The double integrator: velocity and acceleration default to [-1, 1]; start has x, y, vx, vy.
  json d = base();
  d["robot"] = json::parse(R"({"model": "double-integrator"})");
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(d),
                      Catch::StartsWith("/start: expected 4 numbers for model double-integrator, got 3"));
  d["start"] = json::array({0.5, 1.0, 0.0, 0.0});
  const auto pd = lgsst::io::parse_problem(d);
  REQUIRE(pd.robot.velocity == std::array<double, 2>{-1, 1});
  REQUIRE(pd.robot.acceleration == std::array<double, 2>{-1, 1});
  REQUIRE(pd.planner.integration == lgsst::IntegrationMethod::Exact);  // no key: integrated exactly
  d["robot"] = json::parse(R"({"model": "double-integrator", "velocity": [-2, 1.5], "acceleration": [-0.5, 2],
                               "radius": 0.1})");
  const auto pd2 = lgsst::io::parse_problem(d);
  REQUIRE(pd2.robot.velocity == std::array<double, 2>{-2, 1.5});
  REQUIRE(pd2.robot.acceleration == std::array<double, 2>{-0.5, 2});
  REQUIRE(pd2.workspace.robot_radius() == 0.1);
  d["planner"]["integration"] = "exact";
  REQUIRE(lgsst::io::parse_problem(d).planner.integration == lgsst::IntegrationMethod::Exact);
  const std::vector<std::pair<std::function<void(json&)>, std::string>> bad_di{
      {[](json& q) {
         q["robot"]["speed"] = json::array({0, 1});
       },
       "/robot/speed: unknown key for model double-integrator"},
      {[](json& q) {
         q["robot"]["velocity"] = json::array({0, 0});
       },
       "/robot/velocity: the robot cannot move"},
      {[](json& q) {
         q["robot"]["velocity"] = json::array({1, -1});
       },
       "/robot/velocity: min must be <= max"},
      {[](json& q) { q["robot"]["velocity"] = json::array({-1}); }, "/robot/velocity: expected 2 numbers"},
      {[](json& q) { q["robot"]["velocity"] = "fast"; }, "/robot/velocity: expected an array"},
      {[](json& q) {
         q["robot"]["acceleration"] = json::array({2, 1});
       },
       "/robot/acceleration: min must be <= max"},
      {[](json& q) {
         q["robot"]["acceleration"] = json::array({0.0, std::numeric_limits<double>::infinity()});
       },
       "/robot/acceleration/1: "},
      {[](json& q) { q["start"][2] = 3.0; }, "/start/2: initial vx 3 is outside robot velocity [-2, 1.5]"},
      {[](json& q) { q["start"][3] = -2.5; },
       "/start/3: initial vy -2.5 is outside robot velocity [-2, 1.5]"},
      {[](json& q) { q["start"].push_back(0.0); },
       "/start: expected 4 numbers for model double-integrator, got 5"},
      {[](json& q) { q["planner"]["integration"] = "rk4"; },
       "/planner/integration: the double-integrator is integrated exactly: expected \"exact\""},
      {[](json& q) { q["planner"]["integration"] = "euler"; }, "/planner/integration: the double-integrator"},
  };
  for (const auto& [mutate, message] : bad_di) {
    json q = d;
    mutate(q);
    INFO(q.dump());
    REQUIRE_THROWS_WITH(lgsst::io::parse_problem(q), Catch::StartsWith(message));
  }
  // "exact" is only for a model with a closed-form solution.
  json e = base();
  e["planner"]["integration"] = "exact";
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(e),
                      Catch::StartsWith("/planner/integration: model ackermann has no closed-form solution"));
  // Integral floats are accepted for integer keys; keys with '/' are escaped in paths.
  json f = base();
  f["planner"]["seed"] = 7.0;
  REQUIRE(lgsst::io::parse_problem(f).planner.seed == 7);
  f["planner"]["a/b~c"] = 1;
  REQUIRE_THROWS_WITH(lgsst::io::parse_problem(f), Catch::StartsWith("/planner/a~1b~0c: unknown key"));
}

TEST_CASE("io: the loader reads every option of planner_options(), with its type and choices", "[io]") {
  int strings = 0;
  for (const lgsst::OptionSpec& s : lgsst::planner_options()) {
    const std::string key(s.name);
    INFO("key " << key);
    // A value of the wrong type must give a type error at /planner/<key>, never "unknown key".
    json j = base();
    j["planner"][key] = json::object({{"x", 1}});
    try {
      (void)lgsst::io::parse_problem(j);
      FAIL("an object was accepted for " << key);
    } catch (const lgsst::ProblemError& e) {
      INFO(e.what());
      REQUIRE(e.path() == "/planner/" + key);
      REQUIRE(std::string(e.what()).find("unknown key") == std::string::npos);
    }
    // Every choice of a string option is accepted.
    for (std::string_view value : s.choices) {
      if (value.empty()) continue;
      json ok = base();
      ok["planner"][key] = std::string(value);
      if (value == "exact") {  // only the double integrator has a closed form
        ok["robot"] = json::object({{"model", "double-integrator"}});
        ok["start"] = json::array({ok["start"][0], ok["start"][1], 0.0, 0.0});
      }
      INFO("value " << value);
      REQUIRE_NOTHROW(lgsst::io::parse_problem(ok));
      ++strings;
    }
  }
  REQUIRE(lgsst::planner_options().size() == 34);
  REQUIRE(strings == 7);
}

TEST_CASE("io: option_text() writes what the loader reads back to the same options", "[io]") {
  // Non-default values (exact binary fractions would hide a text that loses digits: 0.1 + 0.2 does not).
  lgsst::PlannerOptions o;
  o.algorithm = lgsst::Algorithm::SstStl;
  o.cost = lgsst::CostMode::Robustness;
  o.prune = false;
  o.time_weight = 0.1 + 0.2;
  o.max_iterations = (std::uint64_t{1} << 60) + 1;  // not a double
  o.seed = 12345;
  json j = base();
  for (const lgsst::OptionSpec& s : lgsst::planner_options()) {
    const std::string text = lgsst::option_text(s, o);
    INFO(s.name << " = " << text);
    if (text == "true" || text == "false")
      j["planner"][std::string(s.name)] = text == "true";
    else if (s.choices[0].empty())
      j["planner"][std::string(s.name)] = json::parse(text);  // a number
    else
      j["planner"][std::string(s.name)] = text;
  }
  const lgsst::PlannerOptions back = lgsst::io::parse_problem(j).planner;
  for (const lgsst::OptionSpec& s : lgsst::planner_options()) {
    INFO(s.name);
    CHECK(lgsst::option_text(s, back) == lgsst::option_text(s, o));
  }
  CHECK(back.time_weight == o.time_weight);
  CHECK(back.max_iterations == o.max_iterations);
  CHECK(back.algorithm == lgsst::Algorithm::SstStl);
  CHECK(back.cost == lgsst::CostMode::Robustness);
  CHECK(!back.prune);
}

TEST_CASE("io: the loader and PlannerOptions::validate() give the same verdict and message", "[io]") {
  // For each numeric option, values on both sides of its bounds: the file and the C++ struct must
  // accept the same ones and reject the others with the same rule.
  for (const lgsst::OptionSpec& s : lgsst::planner_options()) {
    if (!lgsst::detail::numeric_value(s, lgsst::PlannerOptions{})) continue;
    const auto& r = s.range;
    std::vector<double> values{r.lo, r.lo - 1, r.lo + 0.5, r.lo + 1};
    if (std::isfinite(r.hi)) values.insert(values.end(), {r.hi, r.hi + 1, r.hi - 0.5});
    for (double v : values) {
      if (!std::isfinite(v)) continue;
      const bool integral = lgsst::detail::integral(s);
      const bool is_unsigned = std::holds_alternative<std::uint64_t lgsst::PlannerOptions::*>(s.field);
      if (integral && (v != std::floor(v) || (v < 0 && is_unsigned)))
        continue;  // not representable in the field: the loader's type check
      // min_steps <= max_steps (defaults 2 and 60) is checked apart.
      if ((s.name == "min_steps" && v > 60) || (s.name == "max_steps" && v < 2)) continue;
      INFO(s.name << " = " << v);
      json j = base();
      if (integral)
        j["planner"][std::string(s.name)] = static_cast<std::int64_t>(v);
      else
        j["planner"][std::string(s.name)] = v;
      std::string file_error, cpp_error;
      lgsst::PlannerOptions o;
      try {
        o = lgsst::io::parse_problem(j).planner;
      } catch (const lgsst::ProblemError& e) {
        file_error = e.what();
      }
      if (file_error.empty()) {
        REQUIRE_NOTHROW(o.validate());
        continue;
      }
      const std::string prefix = "/planner/" + std::string(s.name) + ": ";
      REQUIRE(file_error.rfind(prefix, 0) == 0);
      // The same value in the struct.
      lgsst::PlannerOptions c;
      std::visit(
          [&](auto field) {
            using T = std::remove_cvref_t<decltype(c.*field)>;
            if constexpr (!std::is_same_v<T, bool> && !std::is_enum_v<T>) c.*field = static_cast<T>(v);
          },
          s.field);
      try {
        c.validate();
      } catch (const lgsst::InvalidArgument& e) {
        cpp_error = e.what();
      }
      REQUIRE(cpp_error == std::string(s.name) + " " + file_error.substr(prefix.size()));
    }
  }
}

TEST_CASE("io: docs/formats.md's planner table is planner_options_markdown()", "[io]") {
  std::ifstream in(std::string(LGSST_SOURCE_DIR) + "/docs/formats.md");
  REQUIRE(in.good());
  std::string line, table;
  bool in_section = false, in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("### 3.5 `planner`", 0) == 0) in_section = true;
    if (!in_section) continue;
    if (line.rfind("| key |", 0) == 0) in_table = true;
    if (in_table && line.empty()) break;
    if (in_table) table += line + "\n";
  }
  INFO("expected (paste into docs/formats.md section 3.5):\n" << lgsst::planner_options_markdown());
  REQUIRE(table == lgsst::planner_options_markdown());
}
