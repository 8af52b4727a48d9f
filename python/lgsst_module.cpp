// The Python module `lgsst` (pybind11): plan(), robustness(), robustness_trace(), parse(), Monitor.
// Documentation: README.md "Python", python/lgsst.pyi (the stubs), docs/formats.md "Python module".
//
// plan() reads its problem with the library's own loader (lgsst::io::parse_problem / load_problem)
// and plans through lgsst::io::plan_problem, the helper lgsst-plan uses, so validation, error
// messages and results are exactly the program's. The planner runs on a worker thread while the
// calling thread waits with the GIL released and, every kPollPeriod, takes the GIL to run Python's
// signal handlers (they only ever run in the main thread): a KeyboardInterrupt sets the planner's
// cancellation flag (PlannerOptions::cancel) and plan() returns the best trajectory found so far with
// `interrupted = True`.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <filesystem>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/io/plan_problem.hpp>
#include <lgsst/io/problem.hpp>
#include <lgsst/io/result.hpp>
#include <lgsst/stl/stl.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace py = pybind11;
using nlohmann::json;

namespace {

constexpr auto kPollPeriod = std::chrono::milliseconds(50);

// ---- Exceptions ------------------------------------------------------------------------------------------

PyObject* g_error = nullptr;          // lgsst.Error(ValueError): every bad input
PyObject* g_spec_error = nullptr;     // lgsst.SpecError(Error): .line, .column
PyObject* g_problem_error = nullptr;  // lgsst.ProblemError(Error): .path

PyObject* new_exception(const char* name, PyObject* base, const char* doc) {
  PyObject* cls = PyErr_NewExceptionWithDoc(name, doc, base, nullptr);
  if (cls == nullptr) throw py::error_already_set();
  return cls;
}

/// Raises `cls(message)` with the attributes `attrs` set on the instance. Invalid UTF-8 in the message
/// (a value quoted from a file) is kept visible as \xNN escapes.
void raise(PyObject* cls, const std::string& message,
           std::initializer_list<std::pair<const char*, py::object>> attrs) {
  PyObject* text =
      PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()), "backslashreplace");
  if (text == nullptr) throw py::error_already_set();
  py::object e = py::reinterpret_borrow<py::object>(cls)(py::reinterpret_steal<py::str>(text));
  for (const auto& [key, value] : attrs) e.attr(key) = value;
  PyErr_SetObject(cls, e.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const lgsst::SpecError& e) {
    raise(g_spec_error, e.what(), {{"line", py::int_(e.line())}, {"column", py::int_(e.column())}});
  } catch (const lgsst::ProblemError& e) {
    raise(g_problem_error, e.what(), {{"path", py::str(e.path().empty() ? std::string("/") : e.path())}});
  } catch (const lgsst::Error& e) {
    raise(g_error, e.what(), {});
  }
}

// ---- Python objects to JSON ---------------------------------------------------------------------------

py::str type_name(py::handle h) {
  return py::str(py::type::handle_of(h).attr("__name__"));
}

/// A problem given as Python objects, as the JSON document the loader reads. Anything that is not
/// JSON (a set, an object, a non-string key, a too deep or cyclic structure) is a ProblemError at
/// the JSON path of the offending value; numpy arrays and scalars become lists and numbers.
json to_json(py::handle h, const std::string& path, std::size_t depth = 0) {
  using lgsst::io::detail::child;
  if (depth > lgsst::io::detail::kMaxJsonDepth)
    throw lgsst::ProblemError(path, "nested more than " + std::to_string(lgsst::io::detail::kMaxJsonDepth) +
                                        " levels deep (a cyclic structure?)");
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow == 0) {
      if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
      return static_cast<std::int64_t>(v);
    }
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(h.ptr());
      if (!PyErr_Occurred()) return static_cast<std::uint64_t>(u);
      PyErr_Clear();
    }
    throw lgsst::ProblemError(path, "integer " + py::str(h).cast<std::string>() + " does not fit in 64 bits");
  }
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) {
    // Strict UTF-8: a lone surrogate is reported here rather than replaced.
    PyObject* bytes = PyUnicode_AsUTF8String(h.ptr());
    if (bytes == nullptr) {
      PyErr_Clear();
      throw lgsst::ProblemError(path, "the string is not valid Unicode (a lone surrogate?)");
    }
    auto owned = py::reinterpret_steal<py::bytes>(bytes);
    return owned.cast<std::string>();
  }
  if (py::isinstance<py::dict>(h)) {
    json out = json::object();
    for (auto [key, value] : py::reinterpret_borrow<py::dict>(h)) {
      if (!py::isinstance<py::str>(key))
        throw lgsst::ProblemError(path, "object keys must be strings, got " +
                                            type_name(key).cast<std::string>() + " " +
                                            py::repr(key).cast<std::string>());
      const std::string k = to_json(key, path, depth + 1).get<std::string>();
      out[k] = to_json(value, child(path, k), depth + 1);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    json out = json::array();
    std::size_t i = 0;
    for (py::handle item : h) out.push_back(to_json(item, child(path, i++), depth + 1));
    return out;
  }
  // numpy arrays and scalars (np.int64, np.bool_, np.float32, ...): their Python equivalents.
  const py::object numpy_generic = py::module_::import("numpy").attr("generic");
  if (py::isinstance<py::array>(h) || py::isinstance(h, numpy_generic))
    return to_json(h.attr("tolist")(), path, depth + 1);
  throw lgsst::ProblemError(path,
                            "expected a JSON value (dict, list, tuple, str, int, float, bool or None), got " +
                                type_name(h).cast<std::string>());
}

/// Sets the planner keys of `overrides` (plan()'s keyword arguments) in the document's "planner"
/// object, creating it when absent; the loader then checks them like any other key.
void merge_overrides(json& doc, const py::kwargs& overrides) {
  if (overrides.empty() || !doc.is_object()) return;
  json& planner = doc["planner"];
  if (planner.is_null()) planner = json::object();
  if (!planner.is_object()) return;  // the loader reports /planner
  for (auto [key, value] : overrides) {
    const std::string k = key.cast<std::string>();
    planner[k] = to_json(value, lgsst::io::detail::child("/planner", k));
  }
}

/// plan()'s `problem` argument: a dict in the problem-file schema, or the path of a problem file.
lgsst::io::Problem load(py::handle problem, const py::kwargs& overrides) {
  if (py::isinstance<py::dict>(problem)) {
    json doc = to_json(problem, "");
    merge_overrides(doc, overrides);
    return lgsst::io::parse_problem(doc);
  }
  const py::object pathlike = py::module_::import("os").attr("PathLike");
  if (!py::isinstance<py::str>(problem) && !py::isinstance(problem, pathlike))
    throw py::type_error(
        "lgsst.plan: problem must be a dict (the problem-file schema) or a path (str or "
        "os.PathLike), got " +
        type_name(problem).cast<std::string>());
  // fsencode: the file name's bytes, as the program gets them from argv (need not be UTF-8).
  const std::string path = py::module_::import("os").attr("fsencode")(problem).cast<std::string>();
  // The program's loader first: every error (unreadable file, bad JSON, bad value) exactly as lgsst-plan's.
  json doc;
  lgsst::io::Problem loaded = lgsst::io::load_problem(path, &doc);
  if (overrides.empty()) return loaded;
  merge_overrides(doc, overrides);
  // Relative paths inside the file (workspace.map) resolve against the file's folder, as without overrides.
  lgsst::io::Problem p = lgsst::io::parse_problem(doc, std::filesystem::path(path).parent_path().string());
  if (p.name.empty()) p.name = loaded.name;
  return p;
}

// ---- plan() -------------------------------------------------------------------------------------------

/// Everything plan() returns, in plain C++ (built without the GIL on the planner's thread).
struct PlanOutput {
  std::string problem, algorithm, integration, notes, json_text;
  std::uint64_t seed = 0;
  std::vector<std::string> state_names, control_names;
  std::vector<double> times, states, controls, durations;  // row-major states/controls; durations in s
  std::vector<int> steps;
  bool satisfied = false, interrupted = false;
  double robustness = 0, monitor_robustness = 0, cost = 0, time_to_first_solution = -1, planning_time = 0,
         step = 0;
  std::uint64_t iterations = 0;
  std::size_t tree_states = 0, candidates = 0, tried = 0;
  std::vector<int> chosen;
};

/// The one place that reads lgsst::PlanResult (its layout may change; adapt here only).
template <lgsst::Dynamics D>
PlanOutput convert(const D& dynamics, const lgsst::PlanResult<D>& r, const lgsst::io::Problem& problem) {
  PlanOutput o;
  o.problem = problem.name;
  o.seed = problem.planner.seed;
  o.algorithm = lgsst::to_string(r.algorithm);
  o.integration = lgsst::to_string(r.trajectory.integration);
  o.notes = r.notes;
  for (const auto& n : dynamics.state_names()) o.state_names.emplace_back(n);
  for (const auto& n : dynamics.control_names()) o.control_names.emplace_back(n);
  o.times = r.trajectory.times;
  for (const auto& s : r.trajectory.states)
    for (int i = 0; i < D::kStateDim; ++i) o.states.push_back(s[i]);
  for (const auto& u : r.trajectory.controls)
    for (int i = 0; i < D::kControlDim; ++i) o.controls.push_back(u[i]);
  o.steps = r.trajectory.durations;
  // The result file's duration: the same double (steps * step) lgsst::io::result_json writes.
  for (int n : r.trajectory.durations) o.durations.push_back(static_cast<double>(n) * r.trajectory.step);
  o.satisfied = r.satisfied;
  o.robustness = r.robustness;
  o.monitor_robustness = r.monitor_robustness;
  o.cost = r.cost;
  o.time_to_first_solution = r.statistics.time_to_first_solution;
  o.planning_time = r.statistics.planning_time;
  o.step = r.trajectory.step;
  o.iterations = r.statistics.iterations;
  o.tree_states = r.statistics.tree_states;
  o.candidates = r.statistics.candidates;
  o.tried = r.statistics.tried;
  o.chosen = r.chosen;
  o.json_text =
      lgsst::io::result_text(lgsst::io::result_json(dynamics, r, problem.name, problem.planner.seed));
  return o;
}

py::array_t<double> matrix(const std::vector<double>& v, std::size_t columns) {
  const auto rows = static_cast<py::ssize_t>(columns == 0 ? 0 : v.size() / columns);
  py::array_t<double> a({rows, static_cast<py::ssize_t>(columns)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  a.attr("flags").attr("writeable") = false;
  return a;
}

template <class T>
py::array_t<T> vector_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// lgsst.Result: the numpy arrays are made once (read-only: they must keep matching to_json()).
class Result {
 public:
  explicit Result(PlanOutput o)
      : out_(std::move(o)),
        times_(vector_array(out_.times)),
        states_(matrix(out_.states, out_.state_names.size())),
        controls_(matrix(out_.controls, out_.control_names.size())),
        durations_(vector_array(out_.durations)),
        steps_(vector_array(out_.steps)) {}

  const PlanOutput& out() const { return out_; }
  py::array_t<double> times() const { return times_; }
  py::array_t<double> states() const { return states_; }
  py::array_t<double> controls() const { return controls_; }
  py::array_t<double> durations() const { return durations_; }
  py::array_t<int> steps() const { return steps_; }
  py::object time_to_first_solution() const {
    return out_.time_to_first_solution >= 0 ? py::object(py::float_(out_.time_to_first_solution))
                                            : py::none();
  }
  py::dict orders() const {
    py::dict d;
    d["candidates"] = out_.candidates;
    d["tried"] = out_.tried;
    d["chosen"] = out_.chosen;
    return d;
  }
  py::object to_dict() const { return py::module_::import("json").attr("loads")(py::str(out_.json_text)); }
  std::string repr() const {
    std::ostringstream s;
    s << "<lgsst.Result " << (out_.problem.empty() ? std::string("(unnamed)") : out_.problem) << " "
      << out_.algorithm << " seed " << out_.seed << ": " << (out_.satisfied ? "satisfied" : "NOT satisfied")
      << ", robustness " << lgsst::format_number(out_.robustness) << ", " << out_.times.size() << " samples, "
      << out_.iterations << " iterations" << (out_.interrupted ? ", interrupted" : "") << ">";
    return s.str();
  }

 private:
  PlanOutput out_;
  py::array_t<double> times_, states_, controls_, durations_;
  py::array_t<int> steps_;
};

Result plan(py::handle problem_arg, const py::kwargs& overrides) {
  lgsst::io::Problem problem = load(problem_arg, overrides);
  std::atomic<bool> cancel{false};
  problem.planner.cancel = &cancel;

  PlanOutput out;
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  std::thread worker([&] {
    try {
      out = lgsst::io::plan_problem(
          problem, lgsst::PlanHooks{},
          [&](const auto& d, const auto&, const auto& r) { return convert(d, r, problem); });
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    finished_cv.notify_one();
  });

  bool interrupted = false;
  std::optional<py::error_already_set> raised;  // a signal handler's exception other than KeyboardInterrupt
  while (true) {
    bool done = false;
    {
      const py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      done = finished_cv.wait_for(lock, kPollPeriod, [&] { return finished; });
    }
    if (done) break;
    // Handlers run only in the main thread; elsewhere PyErr_CheckSignals() does nothing.
    if (!cancel.load() && PyErr_CheckSignals() != 0) {
      cancel.store(true);
      if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt) != 0) {
        PyErr_Clear();
        interrupted = true;
      } else {
        raised.emplace();  // fetches (and clears) the pending exception
      }
    }
  }
  worker.join();
  if (raised) throw std::move(*raised);
  if (failure) std::rethrow_exception(failure);
  out.interrupted = interrupted;
  return Result(std::move(out));
}

// ---- STL ---------------------------------------------------------------------------------------------

std::vector<std::string> names_of(const py::object& names, const char* what) {
  if (names.is_none()) throw py::type_error(std::string(what) + ": names= is required");
  if (py::isinstance<py::str>(names))
    throw py::type_error(std::string(what) + ": names must be a sequence of strings, not one string");
  try {
    return names.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(what) + ": names must be a sequence of strings, got " +
                         py::repr(names).cast<std::string>());
  }
}

lgsst::stl::Formula parse_formula(const std::string& spec, const std::vector<std::string>& names) {
  return lgsst::stl::parse(spec, names);
}

/// A sampled signal (times, row-major values) from robustness()'s arguments.
struct Signal {
  std::vector<std::string> names;
  std::vector<double> times, values;
};

Signal make_signal(const py::object& times_arg, const py::object& signals, const py::object& names_arg) {
  Signal s;
  const auto times = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(times_arg);
  if (!times || times.ndim() != 1) throw lgsst::Error("times must be a 1-D array of numbers");
  s.times.assign(times.data(), times.data() + times.size());
  const std::size_t n = s.times.size();
  if (py::isinstance<py::dict>(signals)) {
    if (!names_arg.is_none())
      throw lgsst::Error("names= is only for a 2-D array of signals; a dict names its signals by its keys");
    std::vector<std::vector<double>> columns;
    for (auto [key, value] : py::reinterpret_borrow<py::dict>(signals)) {
      if (!py::isinstance<py::str>(key)) throw lgsst::Error("signal names (the dict's keys) must be strings");
      const std::string name = key.cast<std::string>();
      const auto col = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
      if (!col || col.ndim() != 1) throw lgsst::Error("signal '" + name + "' must be a 1-D array of numbers");
      if (static_cast<std::size_t>(col.size()) != n)
        throw lgsst::Error("signal '" + name + "' has " + std::to_string(col.size()) +
                           " samples, times has " + std::to_string(n));
      s.names.push_back(name);
      columns.emplace_back(col.data(), col.data() + col.size());
    }
    s.values.resize(n * columns.size());
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < columns.size(); ++i) s.values[k * columns.size() + i] = columns[i][k];
    return s;
  }
  s.names = names_of(names_arg, "lgsst.robustness with a 2-D array of signals");
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(signals);
  if (!a || a.ndim() != 2)
    throw lgsst::Error(
        "signals must be a dict name -> 1-D array, or a 2-D array (samples x signals) with names=");
  if (static_cast<std::size_t>(a.shape(0)) != n)
    throw lgsst::Error("signals has " + std::to_string(a.shape(0)) + " rows (samples), times has " +
                       std::to_string(n));
  if (static_cast<std::size_t>(a.shape(1)) != s.names.size())
    throw lgsst::Error("signals has " + std::to_string(a.shape(1)) + " columns, names has " +
                       std::to_string(s.names.size()));
  s.values.assign(a.data(), a.data() + a.size());
  return s;
}

lgsst::stl::SignalView view(const Signal& s) {
  return {s.times, s.values, s.names.size()};
}

double robustness(const std::string& spec, const py::object& times, const py::object& signals,
                  const py::object& names) {
  const Signal s = make_signal(times, signals, names);
  const lgsst::stl::Formula f = parse_formula(spec, s.names);
  return lgsst::stl::robustness(f, view(s));
}

py::array_t<double> robustness_trace(const std::string& spec, const py::object& times,
                                     const py::object& signals, const py::object& names) {
  const Signal s = make_signal(times, signals, names);
  const lgsst::stl::Formula f = parse_formula(spec, s.names);
  const std::vector<double> trace = lgsst::stl::robustness_trace(f, view(s));
  py::array_t<double> a(static_cast<py::ssize_t>(trace.size()));
  std::copy(trace.begin(), trace.end(), a.mutable_data());
  return a;
}

/// lgsst.Monitor: the planner's incremental monitor over one growing trajectory.
class Monitor {
 public:
  Monitor(const std::string& spec, const py::object& names)
      : names_(names_of(names, "lgsst.Monitor")),
        formula_(parse_formula(spec, names_)),
        monitor_(formula_),
        record_(monitor_.record_size()) {
    monitor_.reset(record_.data());
  }

  void push(double t, const py::object& state_arg) {
    const auto state = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(state_arg);
    if (!state || state.ndim() != 1)
      throw lgsst::Error("Monitor.push: state must be a 1-D sequence of " + std::to_string(names_.size()) +
                         " numbers");
    if (static_cast<std::size_t>(state.size()) != names_.size())
      throw lgsst::Error("Monitor.push: state has " + std::to_string(state.size()) + " values, expected " +
                         std::to_string(names_.size()) + " (one per name)");
    if (!std::isfinite(t))
      throw lgsst::Error("Monitor.push: t must be finite, got " + lgsst::format_number(t));
    monitor_.step(record_.data(), t, state.data());
  }
  lgsst::stl::Verdict verdict() const { return monitor_.verdict(record_.data()); }
  std::size_t samples() const { return lgsst::stl::Monitor::samples(record_.data()); }
  double last_time() const { return lgsst::stl::Monitor::last_time(record_.data()); }
  bool exact() const { return monitor_.exact(); }
  const std::vector<std::string>& names() const { return names_; }
  std::string spec() const { return formula_.to_string(); }
  void reset() { monitor_.reset(record_.data()); }

 private:
  std::vector<std::string> names_;
  lgsst::stl::Formula formula_;
  lgsst::stl::Monitor monitor_;
  std::vector<double> record_;
};

}  // namespace

PYBIND11_MODULE(lgsst, m) {
  m.doc() =
      "lgsst: kinodynamic planning for Signal Temporal Logic tasks (LG-SST-STL).\n\n"
      "plan() plans a problem (dict in the problem-file schema, or a file path) exactly as the\n"
      "lgsst-plan program does; robustness(), robustness_trace(), parse() and Monitor give the STL\n"
      "layer. Bad input raises lgsst.Error (a ValueError) or its subclasses SpecError (spec:L:C)\n"
      "and ProblemError (JSON path).";

  g_error = new_exception("lgsst.Error", PyExc_ValueError,
                          "Bad input to lgsst (a ValueError); the message says what is wrong and where.");
  g_spec_error = new_exception("lgsst.SpecError", g_error,
                               "A specification that does not parse or bind: message 'spec:LINE:COLUMN: "
                               "...'; attributes line, column.");
  g_problem_error = new_exception(
      "lgsst.ProblemError", g_error,
      "A problem with a bad value: message '/json/path: ...'; attribute path (the RFC 6901 JSON pointer).");
  m.add_object("Error", py::handle(g_error));
  m.add_object("SpecError", py::handle(g_spec_error));
  m.add_object("ProblemError", py::handle(g_problem_error));
  py::register_exception_translator(&translate);

  py::class_<Result>(
      m, "Result",
      "What plan() returns: the trajectory (satisfying, or the best found) and how it was found.")
      .def_property_readonly("times", &Result::times, "Sample times t_k = k * step (s), shape (n,).")
      .def_property_readonly(
          "states", &Result::states,
          "State after every integration step, starting with the start: shape (n, state_dim).")
      .def_property_readonly("controls", &Result::controls,
                             "Piecewise-constant controls, shape (m, control_dim).")
      .def_property_readonly("durations", &Result::durations, "Duration of each control (s), shape (m,).")
      .def_property_readonly("steps", &Result::steps,
                             "Duration of each control in integration steps, shape (m,).")
      .def_property_readonly(
          "state_names", [](const Result& r) { return r.out().state_names; }, "Names of the state columns.")
      .def_property_readonly(
          "control_names", [](const Result& r) { return r.out().control_names; },
          "Names of the control columns.")
      .def_property_readonly(
          "satisfied", [](const Result& r) { return r.out().satisfied; }, "robustness >= 0.")
      .def_property_readonly(
          "robustness", [](const Result& r) { return r.out().robustness; },
          "Offline robustness of `states` (FORMATS.md section 2; may be +-inf).")
      .def_property_readonly(
          "monitor_robustness", [](const Result& r) { return r.out().monitor_robustness; },
          "What the planner's incremental monitor said (equal to robustness when exact).")
      .def_property_readonly(
          "cost", [](const Result& r) { return r.out().cost; }, "The planner's cost of the trajectory.")
      .def_property_readonly("time_to_first_solution", &Result::time_to_first_solution,
                             "Seconds until the first satisfying trajectory, or None.")
      .def_property_readonly(
          "planning_time", [](const Result& r) { return r.out().planning_time; }, "Seconds spent planning.")
      .def_property_readonly(
          "iterations", [](const Result& r) { return r.out().iterations; },
          "SST iterations over every order tried.")
      .def_property_readonly(
          "tree_states", [](const Result& r) { return r.out().tree_states; }, "Tree nodes at the end.")
      .def_property_readonly(
          "orders", &Result::orders,
          "{'candidates': int, 'tried': int, 'chosen': [goal indices]} as in the result file.")
      .def_property_readonly(
          "algorithm", [](const Result& r) { return r.out().algorithm; }, "'lg-sst-stl' or 'sst-stl'.")
      .def_property_readonly(
          "integration", [](const Result& r) { return r.out().integration; },
          "Integration method ('rk4', ...).")
      .def_property_readonly(
          "step", [](const Result& r) { return r.out().step; }, "Integration step (s).")
      .def_property_readonly(
          "seed", [](const Result& r) { return r.out().seed; }, "The planner's seed.")
      .def_property_readonly(
          "problem", [](const Result& r) { return r.out().problem; }, "The problem's name.")
      .def_property_readonly(
          "notes", [](const Result& r) { return r.out().notes; }, "Why orders were pruned, fallbacks taken.")
      .def_property_readonly(
          "interrupted", [](const Result& r) { return r.out().interrupted; },
          "True when Ctrl-C (KeyboardInterrupt) stopped the planner: the result is the best found so far.")
      .def(
          "to_json", [](const Result& r) { return r.out().json_text; },
          "The result file (FORMATS.md section 4), byte for byte what `lgsst-plan --out` writes.")
      .def("to_dict", &Result::to_dict, "json.loads(to_json()): the result file as Python objects.")
      .def("__repr__", &Result::repr);

  m.def("plan", &plan, py::arg("problem"),
        "plan(problem, **overrides) -> Result\n\n"
        "Plans `problem`, a dict in the problem-file schema (docs/formats.md) or the path (str or\n"
        "os.PathLike) of a problem file, exactly as lgsst-plan does: same loader, same validation and\n"
        "messages, same result for the same seed (to the bit when max_iterations bounds the run).\n"
        "Keyword arguments set keys of the problem's 'planner' object (seed=2, time_limit=5,\n"
        "max_iterations=20000, stop_at_first=True, ...) and are validated like the file's keys.\n"
        "A dict's 'name' defaults to ''; a file's to its name without extension. Relative paths inside\n"
        "a problem resolve against the current directory for a dict, against the file's folder for a\n"
        "path (with or without overrides).\n\n"
        "The GIL is released while planning. Ctrl-C (KeyboardInterrupt, in the main thread) stops the\n"
        "planner within about 50 ms and plan() RETURNS the best trajectory found so far with\n"
        "result.interrupted == True (no exception: check it to stop a loop). An exception another\n"
        "signal handler raises also stops the planner and is re-raised.\n\n"
        "Raises ProblemError (message '/json/path: ...', attribute path; a bad spec at /spec with\n"
        "'spec:L:C') and TypeError for a problem that is neither a dict nor a path.");

  m.def("robustness", &robustness, py::arg("spec"), py::arg("times"), py::arg("signals"), py::kw_only(),
        py::arg("names") = py::none(),
        "robustness(spec, times, signals, *, names=None) -> float\n\n"
        "Robustness at t = 0 (FORMATS.md section 2) of the sampled signal: times (1-D, t[0] = 0,\n"
        "strictly increasing) and signals, either a dict name -> 1-D array (the spec binds to the\n"
        "keys) or a 2-D array (samples x signals) with names=[...]. >= 0 iff satisfied.\n"
        "Raises SpecError (spec:L:C) for a bad spec, Error for a bad signal.");
  m.def("robustness_trace", &robustness_trace, py::arg("spec"), py::arg("times"), py::arg("signals"),
        py::kw_only(), py::arg("names") = py::none(),
        "robustness_trace(spec, times, signals, *, names=None) -> numpy.ndarray\n\n"
        "rho(spec, k) at every sample k (as `lgsst-stl-eval --trace`); arguments as robustness().");
  m.def(
      "parse",
      [](const std::string& spec, const py::object& names) {
        return parse_formula(spec, names_of(names, "lgsst.parse")).to_string();
      },
      py::arg("spec"), py::arg("names"),
      "parse(spec, names) -> str\n\n"
      "Parses `spec` against the signal names and returns the library's normalised text (what the\n"
      "programs print): aliases replaced by F G U ! & | ->, intervals and numbers in canonical form,\n"
      "parentheses wherever the structure is not given by precedence. Parsing the text again gives\n"
      "the same formula. Raises SpecError (spec:L:C).");

  py::class_<Monitor>(
      m, "Monitor",
      "Monitor(spec, names): the planner's incremental STL monitor over one growing trajectory.\n\n"
      "push(t, state) appends a sample (t = 0 first, then strictly increasing; state holds one\n"
      "number per name). lower/upper bound the robustness of every extension of the samples so\n"
      "far; decided (lower == upper) means no later sample can change it, and then value equals\n"
      "lgsst.robustness() of the samples.")
      .def(py::init<const std::string&, const py::object&>(), py::arg("spec"), py::arg("names"))
      .def("push", &Monitor::push, py::arg("t"), py::arg("state"), "Append the sample (t, state).")
      .def("reset", &Monitor::reset, "Forget every sample.")
      .def_property_readonly(
          "lower", [](const Monitor& mo) { return mo.verdict().lo; },
          "Lower bound on the robustness of every extension (-inf before any sample).")
      .def_property_readonly(
          "upper", [](const Monitor& mo) { return mo.verdict().hi; },
          "Upper bound on the robustness of every extension (+inf before any sample).")
      .def_property_readonly(
          "bounds",
          [](const Monitor& mo) {
            const auto v = mo.verdict();
            return py::make_tuple(v.lo, v.hi);
          },
          "(lower, upper).")
      .def_property_readonly(
          "decided", [](const Monitor& mo) { return mo.samples() > 0 && mo.verdict().decided(); },
          "lower == upper: no later sample can change the robustness.")
      .def_property_readonly(
          "value", [](const Monitor& mo) { return mo.verdict().value; },
          "Offline robustness of the samples so far (NaN for a formula outside the exact fragment unless "
          "decided).")
      .def_property_readonly(
          "star", [](const Monitor& mo) { return mo.verdict().star; },
          "The paper's rho-bar (NaN = star: no window reached yet).")
      .def_property_readonly(
          "exact", &Monitor::exact,
          "The formula is in the monitor's exact fragment (temporal operators over non-temporal operands,\n"
          "and F[a,b] G phi, G[a,b] F phi with the inner window [0, inf], also as F[a,b](A & G phi),\n"
          "G[a,b](A | F phi), G[a,b](A -> F phi)).")
      .def_property_readonly("samples", &Monitor::samples, "Number of samples pushed.")
      .def_property_readonly("last_time", &Monitor::last_time, "Time of the last sample (-inf when none).")
      .def_property_readonly("names", &Monitor::names, "The signal names, in state order.")
      .def_property_readonly("spec", &Monitor::spec, "The normalised specification text.");

  m.attr("__version__") = LGSST_VERSION;
}
