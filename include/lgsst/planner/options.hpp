#pragma once
/// \file Options of the high-level planner (Alg. 1) and of the SST planners it runs (Alg. 4).
///
/// Each option is declared once: its field and default in PlannerOptions, and everything else (problem
/// file key, type, range, unit, one-line meaning) in the table planner_options() below. The table
/// drives the JSON loader (io/problem.hpp: keys, parsing and range checks), PlannerOptions::validate()
/// (called by plan(), so C++ callers get the same checks and messages as file users) and the table of
/// docs/formats.md section 3.5 (planner_options_markdown(); a test fails when the two differ).

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "lgsst/core/error.hpp"
#include "lgsst/core/format.hpp"
#include "lgsst/core/geometry.hpp"
#include "lgsst/dynamics/integration_method.hpp"  // IntegrationMethod, to_string(IntegrationMethod)
#include "lgsst/kinodynamic/sst_options.hpp"
#include "lgsst/kinodynamic/stl_cost.hpp"

namespace lgsst {

/// Which tree planner runs: the paper's LG-SST-STL, or its baseline SST-STL (uniform sampling, no lead path).
enum class Algorithm { LgSstStl, SstStl };

inline const char* to_string(Algorithm a) {
  return a == Algorithm::LgSstStl ? "lg-sst-stl" : "sst-stl";
}

/// All planner parameters; defaults are the ones the benchmarks in docs/benchmarks.md use. What each
/// means, its range and unit: planner_options() (and docs/formats.md section 3.5).
///
/// The options of the SST runs (Alg. 4) are the base, declared once in kinodynamic::SstOptions; the
/// high-level planner (Alg. 1) adds its own below and hands each tree the base with its horizon
/// (detail::sst_options()). Two base fields mean the planner's whole run here: `horizon` (0 = derived
/// from the goals' windows, planning_horizon()) and `max_iterations` (the total over all trees).
struct PlannerOptions : kinodynamic::SstOptions {
  PlannerOptions() { horizon = 0.0; }

  Algorithm algorithm = Algorithm::LgSstStl;
  double time_limit = 10.0;
  std::uint64_t seed = 1;
  int threads = 1;
  // Beyond the paper (the defaults reproduce the paper's method).
  int lead_iterations = 3000;
  double lead_margin = 0.1;
  bool timed_lead = true;
  double nominal_speed = 0.6;
  /// LG only, beyond the paper: besides the orders, plain SST-STL's tree runs as one more job of the
  /// schedule, so that guidance never does worse than none (planner/order_search.hpp, unguided_weight).
  bool unguided_job = true;

  /// Throws InvalidArgument (field "planner", message "<key> <rule>, got <value>") for the first
  /// option outside its range in planner_options(), or min_steps > max_steps.
  void validate() const;
};

/// The field an option sets (its C++ type says how the loader reads it).
using OptionField =
    std::variant<bool PlannerOptions::*, int PlannerOptions::*, std::uint64_t PlannerOptions::*,
                 double PlannerOptions::*, Algorithm PlannerOptions::*, CostMode PlannerOptions::*,
                 IntegrationMethod PlannerOptions::*>;

/// The accepted values of a numeric option: [lo, hi] with either end open. `interval` options are
/// described as a whole ("must be in [0, 1]"), the others by the end that is broken ("must be > 0").
struct OptionRange {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  bool interval = false;
};

/// One planner option: the problem-file key under "planner" (docs/formats.md section 3.5) and its rules.
struct OptionSpec {
  std::string_view name;
  OptionField field;
  OptionRange range;           ///< numbers and integers only
  std::string_view unit;       ///< "" = none
  std::string_view meaning;    ///< one line
  std::string_view note = {};  ///< said before the rule in messages (e.g. "is a fraction of the top speed: ")
  std::string_view extra = {};                   ///< a further rule, for the docs (e.g. "<= max_steps")
  std::string_view default_note = {};            ///< e.g. "no limit" for a default 0
  std::array<std::string_view, 3> choices = {};  ///< strings of an enum option, in enum order ("" = unused)
  std::string_view choice_noun = {};             ///< "unknown <noun> ..." in messages
};

namespace detail {
constexpr OptionRange positive() {
  return {0, kInf, true, false, false};
}
constexpr OptionRange non_negative() {
  return {0, kInf, false, false, false};
}
constexpr OptionRange at_least(double lo) {
  return {lo, kInf, false, false, false};
}
constexpr OptionRange between(double lo, double hi) {
  return {lo, hi, false, false, false};
}
constexpr OptionRange unit_interval() {
  return {0, 1, false, false, true};
}

/// Every planner option, in the order of the problem file's documentation (a compile-time table).
inline constexpr std::array<OptionSpec, 34> kPlannerOptions{{
    {"algorithm",
     &PlannerOptions::algorithm,
     {},
     "",
     "LG-SST-STL (guided by a lead path) or its baseline SST-STL",
     {},
     {},
     {},
     {"lg-sst-stl", "sst-stl"},
     "algorithm"},
    {"time_limit",
     &PlannerOptions::time_limit,
     {0, 1e9, true, false, false},
     "s",
     "wall-clock budget of the whole plan"},
    {"seed", &PlannerOptions::seed, at_least(0), "",
     "random seed (one thread and max_iterations: same seed, same result)"},
    {"step", &PlannerOptions::step, positive(), "s", "integration step"},
    {"min_steps",
     &PlannerOptions::min_steps,
     between(1, 1000000),
     "steps",
     "shortest duration of a control",
     {},
     "<= max_steps"},
    {"max_steps",
     &PlannerOptions::max_steps,
     between(1, 1000000),
     "steps",
     "longest duration of a control",
     {},
     ">= min_steps"},
    {"selection_radius", &PlannerOptions::selection_radius, positive(), "weighted metric",
     "SST best-near radius delta_BN: m of position, angles weighted by angle_weight, time by time_weight"},
    {"pruning_radius", &PlannerOptions::pruning_radius, positive(), "weighted metric",
     "SST witness radius delta_s, in the same weighted state metric"},
    {"sampler_radius", &PlannerOptions::sampler_radius, positive(), "m",
     "s_r of Alg. 5: samples near the lead path"},
    {"propagation_radius", &PlannerOptions::propagation_radius, positive(), "m",
     "r_prop of Alg. 4 line 9: edges farther from the lead path are rejected"},
    {"goal_bias", &PlannerOptions::goal_bias, unit_interval(), "", "probability of sampling inside a goal"},
    {"threads", &PlannerOptions::threads, between(1, 1024), "", "candidate orders planned in parallel"},
    {"stop_at_first", &PlannerOptions::stop_at_first, {}, "", "return the first satisfying trajectory"},
    {"cost",
     &PlannerOptions::cost,
     {},
     "",
     "node cost: the paper's, or minus the robustness (keeps widening the margin)",
     {},
     {},
     {},
     {"paper", "robustness"},
     "cost"},
    {"prune",
     &PlannerOptions::prune,
     {},
     "",
     "false = OMPL's SST (dominated nodes stay active, none is deleted)"},
    {"time_weight", &PlannerOptions::time_weight, non_negative(), "m/s", "weight of time in the SST metrics"},
    {"angle_weight", &PlannerOptions::angle_weight, non_negative(), "m/rad",
     "weight of angles in the SST metrics"},
    {"spatial_bias", &PlannerOptions::spatial_bias, {}, "", "Alg. 5 sampler near the lead path (LG only)"},
    {"propagation_check",
     &PlannerOptions::propagation_check,
     {},
     "",
     "the r_prop test of Alg. 4 line 9 (LG only)"},
    {"layer_check",
     &PlannerOptions::layer_check,
     {},
     "",
     "a child's layer is adjacent to its parent's, Alg. 4 line 11 (LG only)"},
    {"integration",
     &PlannerOptions::integration,
     {},
     "",
     "integrator of the dynamics (`exact`: only and always the double integrator's closed form)",
     {},
     {},
     {},
     {"rk4", "euler", "exact"},
     "integration method"},
    {"max_iterations",
     &PlannerOptions::max_iterations,
     at_least(0),
     "",
     "iterations over every order",
     {},
     {},
     "no limit"},
    {"lead_iterations", &PlannerOptions::lead_iterations, between(1, 100000000), "",
     "RRT* iterations per sub-path"},
    {"lead_margin", &PlannerOptions::lead_margin, non_negative(), "m", "clearance of the lead path"},
    {"horizon",
     &PlannerOptions::horizon,
     non_negative(),
     "s",
     "latest time of any tree node",
     {},
     {},
     "automatic: from the windows and the lead path"},
    {"timed_lead",
     &PlannerOptions::timed_lead,
     {},
     "",
     "sample times from the lead path's schedule, pace the speed"},
    {"nominal_speed",
     &PlannerOptions::nominal_speed,
     {0, 1, true, false, true},
     "of the top speed",
     "speed of the lead path's schedule",
     "is a fraction of the top speed: "},
    {"time_spread", &PlannerOptions::time_spread, non_negative(), "s",
     "noise around the scheduled time of a sample"},
    {"speed_bias", &PlannerOptions::speed_bias, unit_interval(), "",
     "probability of pacing the speed control"},
    {"blossom", &PlannerOptions::blossom, between(1, 1000), "",
     "edges tried per iteration, nearest to the sample kept"},
    {"sst_star",
     &PlannerOptions::sst_star,
     {},
     "",
     "SST*: shrink both SST radii in phases of growing length"},
    {"sst_star_iterations", &PlannerOptions::sst_star_iterations, at_least(1), "",
     "K, iterations of SST*'s first phase"},
    {"sst_star_factor",
     &PlannerOptions::sst_star_factor,
     {0, 1, true, true, true},
     "",
     "xi, SST*'s shrink factor per phase"},
    {"unguided_job",
     &PlannerOptions::unguided_job,
     {},
     "",
     "LG only: plain SST-STL's tree runs as one more job, so guidance never does worse than none"},
}};
}  // namespace detail

/// Every planner option, in the order of the problem file's documentation.
inline std::span<const OptionSpec> planner_options() {
  return detail::kPlannerOptions;
}

/// The option named `name`, nullptr if none.
inline const OptionSpec* find_planner_option(std::string_view name) {
  for (const OptionSpec& s : planner_options())
    if (s.name == name) return &s;
  return nullptr;
}

namespace detail {

template <class T>
constexpr bool is_choice_v = std::is_enum_v<T>;

/// A bound as messages and docs write it: integers in full; for numbers, powers of ten from 1e7 as
/// "1e9", others shortest.
inline std::string bound_text(double v, bool integral) {
  if (!integral && v >= 1e7 && v < 1e16 && v == std::floor(v)) {
    const double e = std::round(std::log10(v));
    if (std::pow(10.0, e) == v) return "1e" + std::to_string(static_cast<int>(e));
  }
  if (std::abs(v) < 1e16 && v == std::floor(v)) return std::to_string(static_cast<std::int64_t>(v));
  return format_number(v);
}

/// The value of a numeric option as a double; nullopt for booleans and choices.
inline std::optional<double> numeric_value(const OptionSpec& s, const PlannerOptions& o) {
  return std::visit(
      [&](auto field) -> std::optional<double> {
        using T = std::remove_cvref_t<decltype(o.*field)>;
        if constexpr (std::is_same_v<T, bool> || is_choice_v<T>)
          return std::nullopt;
        else
          return static_cast<double>(o.*field);
      },
      s.field);
}

inline bool integral(const OptionSpec& s) {
  return !std::holds_alternative<double PlannerOptions::*>(s.field);
}

inline std::string value_text(const OptionSpec& s, double v) {
  return integral(s) && std::abs(v) < 1e18 ? std::to_string(static_cast<std::int64_t>(v)) : format_number(v);
}

inline std::string bound_text(const OptionSpec& s, double v) {
  return bound_text(v, integral(s));
}

}  // namespace detail

/// The value of option `s` in `o` as the problem file writes it: true/false, the choice's string, or
/// the number (shortest text that reads back to it).
inline std::string option_text(const OptionSpec& s, const PlannerOptions& o) {
  return std::visit(
      [&](auto field) -> std::string {
        using T = std::remove_cvref_t<decltype(o.*field)>;
        if constexpr (std::is_same_v<T, bool>)
          return o.*field ? "true" : "false";
        else if constexpr (detail::is_choice_v<T>)
          return std::string(s.choices[static_cast<std::size_t>(o.*field)]);
        else if constexpr (std::is_integral_v<T>)
          return std::to_string(o.*field);  // exact, also past 2^53
        else
          return format_number(o.*field);
      },
      s.field);
}

/// The rule `s` breaks with value `v` ("must be > 0, got -1"), or nullopt when `v` is accepted.
/// Numbers must be finite; a finite upper bound of a number that is not an interval carries its unit.
inline std::optional<std::string> option_range_error(const OptionSpec& s, double v) {
  const OptionRange& r = s.range;
  const std::string got = ", got " + detail::value_text(s, v);
  if (!std::isfinite(v)) return "must be finite" + got;
  const bool low = r.lo_open ? !(v > r.lo) : !(v >= r.lo);
  const bool high = r.hi_open ? !(v < r.hi) : !(v <= r.hi);
  if (!low && !high) return std::nullopt;
  std::string rule;
  if (r.interval) {
    rule = std::string("in ") + (r.lo_open ? "(" : "[") + detail::bound_text(s, r.lo) + ", " +
           detail::bound_text(s, r.hi) + (r.hi_open ? ")" : "]");
  } else if (low) {
    rule = std::string(r.lo_open ? "> " : ">= ") + detail::bound_text(s, r.lo);
  } else {
    rule = std::string(r.hi_open ? "< " : "<= ") + detail::bound_text(s, r.hi);
    if (!s.unit.empty() && !detail::integral(s)) rule += " (" + std::string(s.unit) + ")";
  }
  return std::string(s.note) + "must be " + rule + got;
}

/// min_steps <= max_steps, or which of the two breaks it (`min_given`: blame min_steps) and how.
inline std::optional<std::pair<std::string_view, std::string>> steps_order_error(const PlannerOptions& o,
                                                                                 bool min_given) {
  if (o.min_steps <= o.max_steps) return std::nullopt;
  if (min_given)
    return std::pair<std::string_view, std::string>{
        "min_steps",
        "must be <= max_steps (" + std::to_string(o.max_steps) + "), got " + std::to_string(o.min_steps)};
  return std::pair<std::string_view, std::string>{
      "max_steps",
      "must be >= min_steps (" + std::to_string(o.min_steps) + "), got " + std::to_string(o.max_steps)};
}

inline void PlannerOptions::validate() const {
  for (const OptionSpec& s : planner_options()) {
    const auto v = detail::numeric_value(s, *this);
    if (!v) continue;
    if (auto e = option_range_error(s, *v)) throw InvalidArgument(std::string(s.name) + " " + *e, "planner");
  }
  if (auto e = steps_order_error(*this, true))
    throw InvalidArgument(std::string(e->first) + " " + e->second, "planner");
  // No problem-file key: set in code only.
  if (auto e = kinodynamic::allowed_speed_error(allowed_speed)) throw InvalidArgument(*e, "planner");
}

/// The table of docs/formats.md section 3.5, one row per option (generated: edit planner_options()).
inline std::string planner_options_markdown() {
  const PlannerOptions defaults;
  std::string out = "| key | type | default | accepted | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const OptionSpec& s : planner_options()) {
    std::string type, value, accepted;
    std::visit(
        [&](auto field) {
          using T = std::remove_cvref_t<decltype(defaults.*field)>;
          if constexpr (std::is_same_v<T, bool>) {
            type = "boolean";
            value = defaults.*field ? "true" : "false";
          } else if constexpr (detail::is_choice_v<T>) {
            type = "string";
            value = "`\"" + std::string(s.choices[static_cast<std::size_t>(defaults.*field)]) + "\"`";
            for (std::string_view c : s.choices)
              if (!c.empty()) accepted += (accepted.empty() ? "`\"" : ", `\"") + std::string(c) + "\"`";
          } else {
            type = std::is_same_v<T, double> ? "number" : "integer";
            value = detail::value_text(s, static_cast<double>(defaults.*field));
          }
        },
        s.field);
    if (!s.default_note.empty()) value += " (" + std::string(s.default_note) + ")";
    const OptionRange& r = s.range;
    if (type == "integer" && std::isfinite(r.hi))
      accepted = "`" + detail::bound_text(s, r.lo) + " .. " + detail::bound_text(s, r.hi) + "`";
    else if (r.interval)
      accepted = std::string("`") + (r.lo_open ? "(" : "[") + detail::bound_text(s, r.lo) + ", " +
                 detail::bound_text(s, r.hi) + (r.hi_open ? ")" : "]") + "`";
    else if (type == "number" || type == "integer") {
      accepted = std::string("`") + (r.lo_open ? "> " : ">= ") + detail::bound_text(s, r.lo) + "`";
      if (std::isfinite(r.hi))
        accepted += std::string(", `") + (r.hi_open ? "< " : "<= ") + detail::bound_text(s, r.hi) + "`";
    }
    if (!s.extra.empty()) accepted += ", `" + std::string(s.extra) + "`";
    out += "| `" + std::string(s.name) + "` | " + type + " | " + value + " | " + accepted + " | " +
           std::string(s.unit) + " | " + std::string(s.meaning) + " |\n";
  }
  return out;
}

}  // namespace lgsst
