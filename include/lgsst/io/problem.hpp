#pragma once
/// \file The problem file of docs/formats.md section 3 (nlohmann_json; the core never includes io/).
///
/// Strict: every key is checked (unknown and duplicate keys are errors everywhere), every number must be
/// finite and in range, and every error is a ProblemError whose message starts with the RFC 6901 JSON
/// pointer of the offending value, e.g. `/planner/step: must be > 0, got -0.1`. The specification text is
/// only checked to be a non-empty string here; the programs parse it with the STL parser (errors at /spec).
/// Limits that keep hostile input cheap: JSON nesting <= kMaxJsonDepth (256), planner.time_limit <=
/// kMaxTimeLimit (1e9 s), polygons <= kMaxPolygonPoints (10000) vertices.

#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/core/geometry.hpp>
#include <lgsst/io/file.hpp>
#include <lgsst/io/map.hpp>
#include <lgsst/planner/options.hpp>
#include <lgsst/world/shapes.hpp>
#include <lgsst/world/workspace.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace lgsst::io {

/// The `robot` object: the model name and every model's parameters (a model reads the ones it needs).
struct RobotSpec {
  std::string model = "ackermann";  ///< "ackermann" | "unicycle" | "second-order-car" | "double-integrator"
  double wheelbase = 0.4;           ///< ackermann, second-order-car (m)
  std::array<double, 2> speed{0, 1.5};  ///< [min, max] forward speed (m/s)
  std::array<double, 2> steering{-0.5,
                                 0.5};  ///< [min, max] steering angle (rad); ackermann, second-order-car
  double radius = 0;                    ///< robot disc radius: obstacles and walls are inflated by it (m)
  /* unicycle */
  std::array<double, 2> turn_rate{-1, 1};  ///< [min, max] yaw rate (rad/s)
  /* second-order car */
  std::array<double, 2> acceleration{-1, 1};   ///< [min, max] (m/s^2); also the double integrator's ax, ay
  std::array<double, 2> steering_rate{-1, 1};  ///< [min, max] (rad/s)
  /* double integrator */
  std::array<double, 2> velocity{-1, 1};  ///< [min, max] of each of vx, vy (m/s)
};

/// A whole problem file.
struct Problem {
  std::string name;            ///< "name" (default: the file name without extension, or empty)
  world::Workspace workspace;  ///< bounds, obstacles and robot radius
  RobotSpec robot;
  std::vector<double> start;  ///< the start state, one number per state variable of the model
  std::string spec;           ///< STL text (not parsed here)
  PlannerOptions planner;
};

/// Longest planner time limit accepted (s, about 31 years): a time point that far ahead still fits
/// std::chrono::steady_clock's 64-bit nanoseconds, a longer one would overflow.
inline constexpr double kMaxTimeLimit = 1e9;

/// Most vertices a polygon obstacle may have (the workspace's simple-polygon check is quadratic).
inline constexpr std::size_t kMaxPolygonPoints = 10000;

/// Number of state variables of a robot model (the length of `start`), or 0 for an unknown model.
inline std::size_t model_state_dim(std::string_view model) noexcept {
  if (model == "ackermann" || model == "unicycle") return 3;  // x, y, theta
  if (model == "second-order-car") return 5;                  // x, y, theta, v, steering
  if (model == "double-integrator") return 4;                 // x, y, vx, vy
  return 0;
}

namespace detail {

using nlohmann::json;

/// RFC 6901 escaping of one reference token; control characters (a key may hold any, "\u0000"
/// included) escaped by printable(): a raw NUL cut the message short (fuzz_problem_loader found
/// "/robo" and nothing else).
inline std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return printable(out);
}

inline std::string child(const std::string& path, std::string_view key) {
  return path + "/" + pointer_token(key);
}
inline std::string child(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

/// Deepest JSON nesting a problem file may have (a real one needs 6); deeper input is rejected while
/// parsing, so no recursive nlohmann routine (dump, copy, ==) ever sees an unbounded document.
inline constexpr std::size_t kMaxJsonDepth = 256;

/// Appends at most about `budget` characters of the JSON text of `j`. Iterative over elements and at
/// most 3 containers deep (deeper ones print as `[...]` / `{...}`), so a huge or deeply nested value
/// given to parse_problem(json) by a caller costs O(budget), never a stack overflow.
inline void preview(const json& j, std::string& out, std::size_t budget, int depth = 0) {
  if (out.size() >= budget) return;
  if (!j.is_structured()) {
    // replace: a caller-built string with invalid UTF-8 must not throw from an error message.
    std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
    if (text.size() > budget) text.resize(budget);
    out += text;
    return;
  }
  const bool array = j.is_array();
  if (depth >= 3 && !j.empty()) {
    out += array ? "[...]" : "{...}";
    return;
  }
  out += array ? '[' : '{';
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (out.size() >= budget) return;
    if (!first) out += ',';
    first = false;
    if (!array) {
      preview(json(it.key()), out, budget, depth + 1);
      out += ':';
    }
    preview(*it, out, budget, depth + 1);
  }
  out += array ? ']' : '}';
}

/// "string \"a\"", "number 3", "array [1,2]", ... (long values cut).
inline std::string describe(const json& j) {
  std::string text;
  preview(j, text, 61);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  const char* type = j.is_boolean() ? "boolean" : j.is_number() ? "number" : j.type_name();
  return std::string(type) + " " + text;
}

/// `"text"` for a message, cut to 60 characters.
inline std::string quote_text(const std::string& s) {
  return describe(json(s)).substr(7);
}

[[noreturn]] inline void fail(const std::string& path, const std::string& message) {
  throw ProblemError(path, message);
}

inline const json& as_object(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path, "expected an object, got " + describe(j));
  return j;
}

/// Every key of `obj` must be in `allowed`.
inline void check_keys(const json& obj, const std::string& path, std::span<const std::string_view> allowed,
                       const std::string& context = "") {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    fail(child(path, it.key()), "unknown key" + context + " (expected one of: " + list + ")");
  }
}
inline void check_keys(const json& obj, const std::string& path,
                       std::initializer_list<std::string_view> allowed, const std::string& context = "") {
  check_keys(obj, path, std::span<const std::string_view>(allowed.begin(), allowed.size()), context);
}

inline const json* find(const json& obj, std::string_view key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

inline const json& require(const json& obj, const std::string& path, std::string_view key) {
  const json* v = find(obj, key);
  if (v == nullptr) fail(child(path, key), "required key is missing");
  return *v;
}

inline double number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "expected a number, got " + describe(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite, got " + format_number(v));
  return v;
}

inline double positive(const json& j, const std::string& path) {
  const double v = number(j, path);
  if (!(v > 0.0)) fail(path, "must be > 0, got " + format_number(v));
  return v;
}

inline double non_negative(const json& j, const std::string& path) {
  const double v = number(j, path);
  if (!(v >= 0.0)) fail(path, "must be >= 0, got " + format_number(v));
  return v;
}

/// A JSON integer (or a float with an integral value) in [lo, hi].
inline std::int64_t integer(const json& j, const std::string& path, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number()) fail(path, "expected an integer, got " + describe(j));
  std::int64_t v = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi))
      fail(path, "must be <= " + std::to_string(hi) + ", got " + std::to_string(u));
    v = static_cast<std::int64_t>(u);
  } else if (j.is_number_integer()) {
    v = j.get<std::int64_t>();
  } else {
    const double d = j.get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 9007199254740992.0)
      fail(path, "expected an integer, got " + describe(j));
    v = static_cast<std::int64_t>(d);
  }
  if (v < lo) fail(path, "must be >= " + std::to_string(lo) + ", got " + std::to_string(v));
  if (v > hi) fail(path, "must be <= " + std::to_string(hi) + ", got " + std::to_string(v));
  return v;
}

inline std::uint64_t unsigned_integer(const json& j, const std::string& path) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  return static_cast<std::uint64_t>(integer(j, path, 0, std::numeric_limits<std::int64_t>::max()));
}

inline bool boolean(const json& j, const std::string& path) {
  if (!j.is_boolean()) fail(path, "expected true or false, got " + describe(j));
  return j.get<bool>();
}

inline std::string string(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "expected a string, got " + describe(j));
  return j.get<std::string>();
}

/// Exactly two finite numbers.
inline std::array<double, 2> pair(const json& j, const std::string& path, const char* what = "2 numbers") {
  if (!j.is_array()) fail(path, std::string("expected an array of ") + what + ", got " + describe(j));
  if (j.size() != 2) fail(path, std::string("expected ") + what + ", got " + std::to_string(j.size()));
  return {number(j[0], child(path, std::size_t{0})), number(j[1], child(path, std::size_t{1}))};
}

/// [lo, hi] with lo <= hi (strict: lo < hi).
inline std::array<double, 2> interval(const json& j, const std::string& path, bool strict) {
  const auto v = pair(j, path, "2 numbers [min, max]");
  if (strict ? !(v[0] < v[1]) : !(v[0] <= v[1]))
    fail(path, std::string("min must be ") + (strict ? "<" : "<=") + " max, got [" + format_number(v[0]) +
                   ", " + format_number(v[1]) + "]");
  return v;
}

inline Vec2 point(const json& j, const std::string& path) {
  const auto v = pair(j, path, "2 numbers [x, y]");
  return Vec2(v[0], v[1]);
}

inline RobotSpec parse_robot(const json& j, const std::string& path) {
  as_object(j, path);
  RobotSpec r;
  r.model = string(require(j, path, "model"), child(path, "model"));
  const std::string mp = child(path, "model");
  if (r.model == "ackermann") {
    check_keys(j, path, {"model", "wheelbase", "speed", "steering", "radius"}, " for model ackermann");
  } else if (r.model == "unicycle") {
    check_keys(j, path, {"model", "speed", "turn_rate", "radius"}, " for model unicycle");
  } else if (r.model == "second-order-car") {
    check_keys(j, path,
               {"model", "wheelbase", "speed", "steering", "acceleration", "steering_rate", "radius"},
               " for model second-order-car");
  } else if (r.model == "double-integrator") {
    check_keys(j, path, {"model", "velocity", "acceleration", "radius"}, " for model double-integrator");
  } else {
    fail(mp, "unknown robot model " + quote_text(r.model) +
                 " (expected ackermann, unicycle, second-order-car or double-integrator)");
  }
  if (const json* v = find(j, "wheelbase")) r.wheelbase = positive(*v, child(path, "wheelbase"));
  if (const json* v = find(j, "speed")) {
    r.speed = interval(*v, child(path, "speed"), false);
    if (r.speed[0] == 0.0 && r.speed[1] == 0.0)
      fail(child(path, "speed"), "the robot cannot move: speed is [0, 0]");
  }
  if (const json* v = find(j, "steering")) {
    r.steering = interval(*v, child(path, "steering"), false);
    for (double s : r.steering)
      if (!(std::abs(s) < std::numbers::pi / 2))
        fail(child(path, "steering"), "steering angles must lie in (-pi/2, pi/2), got " + format_number(s));
  }
  if (const json* v = find(j, "radius")) r.radius = non_negative(*v, child(path, "radius"));
  if (const json* v = find(j, "turn_rate")) r.turn_rate = interval(*v, child(path, "turn_rate"), false);
  if (const json* v = find(j, "acceleration"))
    r.acceleration = interval(*v, child(path, "acceleration"), false);
  if (const json* v = find(j, "steering_rate"))
    r.steering_rate = interval(*v, child(path, "steering_rate"), false);
  if (const json* v = find(j, "velocity")) {
    r.velocity = interval(*v, child(path, "velocity"), false);
    if (r.velocity[0] == 0.0 && r.velocity[1] == 0.0)
      fail(child(path, "velocity"), "the robot cannot move: velocity is [0, 0]");
  }
  return r;
}

inline const char* shape_name(const world::Shape& s) {
  return std::holds_alternative<world::Box>(s)      ? "box"
         : std::holds_alternative<world::Circle>(s) ? "circle"
                                                    : "polygon";
}

inline world::Shape parse_obstacle(const json& j, const std::string& path) {
  as_object(j, path);
  const std::string type = string(require(j, path, "type"), child(path, "type"));
  if (type == "box") {
    check_keys(j, path, {"type", "min", "max"}, " for a box");
    const Vec2 lo = point(require(j, path, "min"), child(path, "min"));
    const Vec2 hi = point(require(j, path, "max"), child(path, "max"));
    if (!(lo.x() < hi.x()) || !(lo.y() < hi.y()))
      fail(child(path, "max"), "must be > min in both axes, got min [" + format_number(lo.x()) + ", " +
                                   format_number(lo.y()) + "], max [" + format_number(hi.x()) + ", " +
                                   format_number(hi.y()) + "]");
    return world::Box{lo, hi};
  }
  if (type == "circle") {
    check_keys(j, path, {"type", "center", "radius"}, " for a circle");
    const Vec2 c = point(require(j, path, "center"), child(path, "center"));
    const double r = positive(require(j, path, "radius"), child(path, "radius"));
    return world::Circle{c, r};
  }
  if (type == "polygon") {
    check_keys(j, path, {"type", "points"}, " for a polygon");
    const std::string pp = child(path, "points");
    const json& pts = require(j, path, "points");
    if (!pts.is_array()) fail(pp, "expected an array of [x, y] points, got " + describe(pts));
    if (pts.size() < 3) fail(pp, "a polygon needs at least 3 points, got " + std::to_string(pts.size()));
    if (pts.size() > kMaxPolygonPoints)
      fail(pp, "a polygon may have at most " + std::to_string(kMaxPolygonPoints) + " points, got " +
                   std::to_string(pts.size()));
    world::Polygon poly;
    for (std::size_t i = 0; i < pts.size(); ++i) poly.points.push_back(point(pts[i], child(pp, i)));
    return poly;
  }
  fail(child(path, "type"),
       "unknown obstacle type " + quote_text(type) + " (expected box, circle or polygon)");
}

/// The problem's `workspace`: x and y bounds, or `map` (a map_server YAML file relative to `base_dir`, whose
/// extent gives the bounds), plus optional `obstacles`.
inline world::Workspace parse_workspace(const json& j, const std::string& path, double robot_radius,
                                        const std::string& base_dir) {
  as_object(j, path);
  check_keys(j, path, {"x", "y", "obstacles", "map"});
  std::optional<world::Workspace> made;
  if (const json* m = find(j, "map")) {
    const std::string mp = child(path, "map");
    for (const char* k : {"x", "y"})
      if (find(j, k) != nullptr)
        fail(child(path, k),
             std::string("not allowed together with ") + mp + " (the map's extent is the workspace)");
    const std::string file = string(*m, mp);
    if (file.empty()) fail(mp, "expected the path of a map_server YAML file, got an empty string");
    const std::filesystem::path rel(file);
    const std::string full =
        rel.is_absolute() || base_dir.empty() ? file : (std::filesystem::path(base_dir) / rel).string();
    std::shared_ptr<const world::OccupancyGrid> grid;
    try {
      grid = std::make_shared<const world::OccupancyGrid>(load_map(full).grid);
    } catch (const Error& e) {
      fail(mp, e.what());
    }
    const Vec2 hi = grid->extent_hi();
    made.emplace(grid->origin(), hi, robot_radius);
    made->set_map(std::move(grid));
  } else {
    const auto x = interval(require(j, path, "x"), child(path, "x"), true);
    const auto y = interval(require(j, path, "y"), child(path, "y"), true);
    made.emplace(Vec2(x[0], y[0]), Vec2(x[1], y[1]), robot_radius);
  }
  world::Workspace& ws = *made;
  if (2 * robot_radius >= ws.hi().x() - ws.lo().x() || 2 * robot_radius >= ws.hi().y() - ws.lo().y())
    fail("/robot/radius",
         "the robot (radius " + format_number(robot_radius) + ") does not fit in the workspace");
  if (const json* obs = find(j, "obstacles")) {
    const std::string op = child(path, "obstacles");
    if (!obs->is_array()) fail(op, "expected an array of obstacles, got " + describe(*obs));
    for (std::size_t i = 0; i < obs->size(); ++i) {
      const std::string ip = child(op, i);
      world::Shape s = parse_obstacle((*obs)[i], ip);
      const bool polygon = std::holds_alternative<world::Polygon>(s);
      try {
        ws.add(std::move(s));
      } catch (const InvalidArgument& e) {
        // Workspace messages start with "obstacle i: "; the path already says which.
        std::string m = e.what();
        const std::string prefix = "obstacle " + std::to_string(i) + ": ";
        if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
        fail(polygon ? child(ip, "points") : ip, m);
      }
    }
  }
  return std::move(*made);
}

/// Reads one planner option (the type of its field says how) and checks it against its range.
inline void read_option(const OptionSpec& spec, const json& v, const std::string& path, PlannerOptions& o) {
  std::visit(
      [&](auto field) {
        using T = std::remove_cvref_t<decltype(o.*field)>;
        if constexpr (std::is_same_v<T, bool>) {
          o.*field = boolean(v, path);
        } else if constexpr (std::is_same_v<T, int>) {
          o.*field = static_cast<int>(integer(v, path, static_cast<std::int64_t>(spec.range.lo),
                                              static_cast<std::int64_t>(spec.range.hi)));
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          o.*field = unsigned_integer(v, path);
        } else if constexpr (std::is_same_v<T, double>) {
          o.*field = number(v, path);
        } else {
          const std::string text = string(v, path);
          const auto& c = spec.choices;
          const auto it = text.empty() ? c.end() : std::find(c.begin(), c.end(), text);
          if (it == c.end()) {
            std::string expected;
            for (std::size_t i = 0; i < c.size() && !c[i].empty(); ++i)
              expected += (i == 0                                    ? ""
                           : (i + 1 == c.size() || c[i + 1].empty()) ? " or "
                                                                     : ", ") +
                          std::string(c[i]);
            fail(path, "unknown " + std::string(spec.choice_noun) + " " + quote_text(text) + " (expected " +
                           expected + ")");
          }
          o.*field = static_cast<T>(it - c.begin());
        }
      },
      spec.field);
  if (const auto value = lgsst::detail::numeric_value(spec, o))
    if (auto e = option_range_error(spec, *value)) fail(path, *e);
}

/// The `planner` object: every key, its parsing and its range come from planner_options().
inline PlannerOptions parse_planner(const json& j, const std::string& path) {
  as_object(j, path);
  std::vector<std::string_view> keys;
  for (const OptionSpec& s : planner_options()) keys.push_back(s.name);
  check_keys(j, path, keys);
  PlannerOptions o;
  for (const OptionSpec& s : planner_options())
    if (const json* v = find(j, s.name)) read_option(s, *v, child(path, s.name), o);
  if (auto e = steps_order_error(o, find(j, "min_steps") != nullptr)) fail(child(path, e->first), e->second);
  return o;
}

inline std::vector<double> parse_start(const json& j, const std::string& path, const RobotSpec& robot,
                                       const world::Workspace& ws) {
  const std::size_t dim = model_state_dim(robot.model);
  if (!j.is_array())
    fail(path, "expected an array of " + std::to_string(dim) + " numbers, got " + describe(j));
  if (j.size() != dim)
    fail(path, "expected " + std::to_string(dim) + " numbers for model " + robot.model + ", got " +
                   std::to_string(j.size()));
  std::vector<double> s;
  for (std::size_t i = 0; i < j.size(); ++i) s.push_back(number(j[i], child(path, i)));
  const Vec2 p(s[0], s[1]);
  const std::string where = "start (" + format_number(p.x()) + ", " + format_number(p.y()) + ")";
  if (!ws.in_bounds(p))
    fail(path, where + " is out of bounds: the workspace is [" + format_number(ws.lo().x()) + ", " +
                   format_number(ws.hi().x()) + "] x [" + format_number(ws.lo().y()) + ", " +
                   format_number(ws.hi().y()) + "]" +
                   (ws.robot_radius() > 0 ? " shrunk by the robot radius " + format_number(ws.robot_radius())
                                          : std::string()));
  const auto& obs = ws.obstacles();
  for (std::size_t i = 0; i < obs.size(); ++i)
    if (world::distance(obs[i], p) <= ws.robot_radius())
      fail(path,
           where + " is in collision with obstacle " + std::to_string(i) + " (" + shape_name(obs[i]) + ")");
  if (const world::OccupancyGrid* map = ws.map(); map != nullptr && map->hits(p, ws.robot_radius())) {
    const int c = map->col(p.x()), r = map->row(p.y());
    fail(path, where + " is in collision with /workspace/map" + " (robot radius " +
                   format_number(ws.robot_radius()) + "; the start lies in cell column " + std::to_string(c) +
                   ", row " + std::to_string(map->height() - 1 - r) + " of the image, " +
                   (map->blocked(c, r) ? "a non-free cell" : "next to a non-free cell") + ")");
  }
  if (robot.model == "second-order-car") {
    if (s[3] < robot.speed[0] || s[3] > robot.speed[1])
      fail(child(path, std::size_t{3}), "initial speed " + format_number(s[3]) + " is outside robot speed [" +
                                            format_number(robot.speed[0]) + ", " +
                                            format_number(robot.speed[1]) + "]");
    if (s[4] < robot.steering[0] || s[4] > robot.steering[1])
      fail(child(path, std::size_t{4}),
           "initial steering " + format_number(s[4]) + " is outside robot steering [" +
               format_number(robot.steering[0]) + ", " + format_number(robot.steering[1]) + "]");
  }
  if (robot.model == "double-integrator") {
    for (std::size_t i : {std::size_t{2}, std::size_t{3}})
      if (s[i] < robot.velocity[0] || s[i] > robot.velocity[1])
        fail(child(path, i), std::string("initial ") + (i == 2 ? "vx " : "vy ") + format_number(s[i]) +
                                 " is outside robot velocity [" + format_number(robot.velocity[0]) + ", " +
                                 format_number(robot.velocity[1]) + "]");
  }
  return s;
}

/// The double integrator is integrated exactly (its closed-form solution; FORMATS.md section 3): its
/// problem files may leave planner.integration out or say "exact", and "rk4" / "euler" are an error
/// (they would only approximate what the planner computes exactly). Every other model has no exact
/// solution, so "exact" is an error for it.
inline void check_integration(const RobotSpec& robot, const json& doc, PlannerOptions& planner) {
  const json* pl = find(doc, "planner");
  const bool given = pl != nullptr && find(*pl, "integration") != nullptr;
  const bool exact_model = robot.model == "double-integrator";
  if (exact_model) {
    if (given && planner.integration != IntegrationMethod::Exact)
      fail("/planner/integration",
           std::string("the double-integrator is integrated exactly: expected \"exact\" ") +
               "(or no key), got " + quote_text(to_string(planner.integration)));
    planner.integration = IntegrationMethod::Exact;
  } else if (planner.integration == IntegrationMethod::Exact) {
    fail("/planner/integration", "model " + robot.model +
                                     " has no closed-form solution: \"exact\" is only for the "
                                     "double-integrator (expected rk4 or euler)");
  }
}

/// JSON parsing that also rejects duplicate keys (nlohmann would keep the last one silently).
class DuplicateKeyCheck {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        element();
        frames_.push_back({event == json::parse_event_t::array_start, 0, {}, {}});
        if (frames_.size() > kMaxJsonDepth)
          fail(path(), "nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        auto& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) fail(path() + "/" + pointer_token(f.key), "duplicate key");
        break;
      }
      case json::parse_event_t::value:
        element();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::set<std::string> keys;
    std::string key;
  };
  void element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
      const auto& f = frames_[i];
      p.push_back('/');
      p.append(f.array ? std::to_string(f.index - 1) : pointer_token(f.key));
    }
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace detail

/// Builds a Problem from a parsed JSON document; throws ProblemError naming the offending value.
/// `base_dir`: the folder `workspace.map` is relative to (the problem file's; empty = the current one).
inline Problem parse_problem(const nlohmann::json& j, const std::string& base_dir = "") {
  using namespace detail;
  as_object(j, "");
  check_keys(j, "", {"name", "workspace", "robot", "start", "spec", "planner"});
  std::string name;
  if (const json* v = find(j, "name")) name = string(*v, "/name");
  RobotSpec robot = parse_robot(require(j, "", "robot"), "/robot");
  world::Workspace ws = parse_workspace(require(j, "", "workspace"), "/workspace", robot.radius, base_dir);
  std::vector<double> start = parse_start(require(j, "", "start"), "/start", robot, ws);
  std::string spec = string(require(j, "", "spec"), "/spec");
  if (spec.find_first_not_of(" \t\r\n") == std::string::npos) fail("/spec", "the specification is empty");
  PlannerOptions planner;
  if (const json* v = find(j, "planner")) planner = parse_planner(*v, "/planner");
  check_integration(robot, j, planner);
  return Problem{std::move(name),  std::move(ws),   std::move(robot),
                 std::move(start), std::move(spec), planner};
}

namespace detail {

/// The JSON document of problem text, duplicate keys rejected; syntax errors at `/` with line and column.
inline nlohmann::json parse_problem_document(std::string_view text) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    throw ProblemError("", "empty file (expected a JSON object)");
  try {
    return nlohmann::json::parse(text.begin(), text.end(), DuplicateKeyCheck{});
  } catch (const nlohmann::json::exception& e) {
    std::string m = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep "parse error at line L, column C: ...".
    if (!m.empty() && m[0] == '[') {
      const auto close = m.find("] ");
      if (close != std::string::npos) m = m.substr(close + 2);
    }
    throw ProblemError("", "not valid JSON: " + m);
  }
}

}  // namespace detail

/// Parses problem text (JSON); errors as parse_problem, syntax errors at `/` with line and column.
inline Problem parse_problem_text(std::string_view text, const std::string& base_dir = "") {
  return parse_problem(detail::parse_problem_document(text), base_dir);
}

/// Reads and parses a problem file; `name` defaults to the file name without its extension.
/// `document`, if given, receives the JSON document read (the Python module merges its overrides into
/// it, so that the file is read once).
inline Problem load_problem(const std::string& path, nlohmann::json* document = nullptr) {
  const FileText f = read_file(path);
  if (!f.error.empty()) throw ProblemError("", "cannot read " + printable(path) + ": " + f.error);
  nlohmann::json j = detail::parse_problem_document(f.text);
  Problem p = parse_problem(j, std::filesystem::path(path).parent_path().string());
  if (p.name.empty()) {
    std::string stem =
        path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
    if (const auto dot = stem.find_last_of('.'); dot != std::string::npos && dot > 0) stem.resize(dot);
    p.name = stem;
  }
  if (document != nullptr) *document = std::move(j);
  return p;
}

}  // namespace lgsst::io
