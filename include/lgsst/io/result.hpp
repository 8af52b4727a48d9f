#pragma once
/// \file The result file of docs/formats.md section 4 (nlohmann_json; the core never includes io/).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "lgsst/core/error.hpp"
#include "lgsst/io/file.hpp"  // write_file_atomic (was defined here)
#include "lgsst/planner.hpp"

namespace lgsst::io {

/// A number as docs/formats.md writes it: finite numbers as JSON numbers (nlohmann writes the shortest
/// text that reads back to the same double), infinities as the strings "inf" / "-inf", NaN as null.
inline nlohmann::json number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

/// Reads a number written by number(): a JSON number or "inf"/"-inf".
inline double read_number(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  throw Error("expected a number or \"inf\"/\"-inf\", got " + j.dump());
}

/// The result document of a plan (docs/formats.md section 4, plus optional extra keys).
template <Dynamics D>
nlohmann::json result_json(const D& dynamics, const PlanResult<D>& r, const std::string& problem_name,
                           std::uint64_t seed) {
  using nlohmann::json;
  json out;
  out["problem"] = problem_name;
  out["algorithm"] = to_string(r.algorithm);
  out["seed"] = seed;
  out["satisfied"] = r.satisfied;
  out["robustness"] = number(r.robustness);
  // FORMATS.md gives `cost` as a number (its checker takes a finite number or null): an infinite cost
  // (the paper's J = -min(rho_bar, 0) of a node whose star robustness is -inf, e.g. under a `false`
  // operand) is written as null.
  out["cost"] = std::isfinite(r.cost) ? json(r.cost) : json(nullptr);
  const PlanStatistics& st = r.statistics;
  const Trajectory<D>& tr = r.trajectory;
  out["time_to_first_solution"] =
      st.time_to_first_solution >= 0 ? json(st.time_to_first_solution) : json(nullptr);
  out["planning_time"] = st.planning_time;
  out["iterations"] = st.iterations;
  out["tree_states"] = st.tree_states;
  out["orders"] = {{"candidates", st.candidates}, {"tried", st.tried}, {"chosen", r.chosen}};
  out["integration"] = {{"method", to_string(tr.integration)}, {"step", tr.step}};
  json controls = json::array();
  for (std::size_t i = 0; i < tr.controls.size(); ++i) {
    json u = json::array();
    for (int k = 0; k < D::kControlDim; ++k) u.push_back(tr.controls[i][k]);
    controls.push_back(
        {{"u", u}, {"duration", static_cast<double>(tr.durations[i]) * tr.step}, {"steps", tr.durations[i]}});
  }
  out["controls"] = std::move(controls);
  json names = json::array({"t"});
  for (const auto& n : dynamics.state_names()) names.push_back(std::string(n));
  json samples = json::array();
  for (std::size_t k = 0; k < tr.states.size(); ++k) {
    json row = json::array({tr.times[k]});
    for (int i = 0; i < D::kStateDim; ++i) row.push_back(tr.states[k][i]);
    samples.push_back(std::move(row));
  }
  out["trajectory"] = {{"names", names}, {"samples", std::move(samples)}};
  json names_u = json::array();
  for (const auto& n : dynamics.control_names()) names_u.push_back(std::string(n));
  out["control_names"] = names_u;
  out["monitor_robustness"] = number(r.monitor_robustness);
  if (!r.unguided_conjuncts.empty()) out["unguided_conjuncts"] = r.unguided_conjuncts;
  if (!r.notes.empty()) out["notes"] = r.notes;
  return out;
}

/// The text of a result file as lgsst-plan writes it: one-space indentation, a final newline, and
/// invalid UTF-8 replaced (a name taken from a file name need not be UTF-8, and dump() would throw).
inline std::string result_text(const nlohmann::json& doc) {
  return doc.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace lgsst::io
