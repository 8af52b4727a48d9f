// lgsst-stl-eval --spec TEXT --signal SIGNAL.csv [--trace]
//
// Robustness (docs/formats.md section 2) of a CSV signal at t = 0, printed with 17 significant digits
// (`inf`, `-inf` for infinities). The CSV header `t,<names>` names the signals the spec binds to.
// `--trace` prints a `t,rho` header, then rho at every sample. Exit 0 ok, 2 bad input (docs/formats.md
// section 5).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <lgsst/core/error.hpp>
#include <lgsst/core/format.hpp>
#include <lgsst/io/file.hpp>
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

namespace {

constexpr const char* kUsage = "usage: lgsst-stl-eval --spec TEXT --signal SIGNAL.csv [--trace]\n";

/// Bad command line or input file: message on stderr, exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Bad command line: also prints the usage.
struct UsageError : InputError {
  using InputError::InputError;
};

std::string format17(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// The whole field must be a finite number ("1", "-0.5", "+2", "1e-3").
bool parse_number(std::string_view field, double& out) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty() || field.front() == '+') return false;
  const auto r = std::from_chars(field.data(), field.data() + field.size(), out);
  return r.ec == std::errc() && r.ptr == field.data() + field.size();
}

struct Csv {
  std::vector<std::string> names;  // signal names (header without "t")
  std::vector<double> times;
  std::vector<double> values;  // row-major
};

Csv read_csv(const std::string& path) {
  // The file's name and text are quoted in messages with control characters escaped or refused: a
  // raw NUL would end a message, and others do not show on a terminal.
  lgsst::io::FileText file = lgsst::io::read_file(path);
  if (!file.error.empty()) throw InputError("cannot read '" + lgsst::printable(path) + "': " + file.error);
  const std::string text = std::move(file.text);

  Csv csv;
  std::vector<std::string_view> header;
  std::size_t line_no = 0, pos = 0;
  bool have_header = false;
  const std::string where = lgsst::printable(path) + ":";
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line =
        trim(std::string_view(text).substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++line_no;
    if (line.empty()) continue;  // blank lines are skipped
    const std::string at = where + std::to_string(line_no) + ": ";
    if (const char* c = lgsst::first_control_character(line, "\t"))
      throw InputError(at + "control character " + lgsst::printable(std::string_view(c, 1)) +
                       " (a signal file holds text: names and numbers)");
    const auto fields = split(line);
    if (!have_header) {
      double dummy = 0.0;
      if (parse_number(fields[0], dummy))
        throw InputError(at + "no header: the first line must be 't,<signal names>', found '" +
                         std::string(line) + "'");
      if (fields[0] != "t")
        throw InputError(at + "the header must start with 't', found '" + std::string(fields[0]) + "'");
      for (std::size_t i = 1; i < fields.size(); ++i) {
        if (fields[i].empty())
          throw InputError(at + "header column " + std::to_string(i + 1) + " has no name");
        for (std::size_t j = 0; j < i; ++j)
          if (fields[j] == fields[i])
            throw InputError(at + "header names '" + std::string(fields[i]) + "' twice");
        csv.names.emplace_back(fields[i]);
      }
      header = fields;
      have_header = true;
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(at + "expected " + std::to_string(header.size()) +
                       " fields (as in the header) but found " + std::to_string(fields.size()));
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0.0;
      const std::string col =
          "column " + std::to_string(i + 1) + " ('" + (i == 0 ? std::string("t") : csv.names[i - 1]) + "')";
      if (!parse_number(fields[i], v))
        throw InputError(at + col + ": '" + std::string(fields[i]) + "' is not a number");
      if (!std::isfinite(v))
        throw InputError(at + col + ": '" + std::string(fields[i]) + "' is not a finite number");
      if (i == 0) {
        if (csv.times.empty() && v != 0.0)
          throw InputError(at + "the first sample must be at t = 0, found t = " + std::string(fields[i]));
        if (!csv.times.empty() && !(v > csv.times.back()))
          throw InputError(at + "time " + std::string(fields[i]) + " is not greater than the previous time " +
                           shortest(csv.times.back()) + " (times must increase strictly)");
        csv.times.push_back(v);
      } else {
        csv.values.push_back(v);
      }
    }
  }
  if (!have_header)
    throw InputError(where + " empty file (expected a header 't,<signal names>' and samples)");
  if (csv.times.empty()) throw InputError(where + " no samples after the header");
  return csv;
}

int run(int argc, char** argv) {
  std::string spec, signal;
  bool have_spec = false, have_signal = false, trace = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const std::string& name, bool& seen, std::string& out) {
      if (seen) throw UsageError(name + " given twice");
      seen = true;
      if (arg.size() > name.size() && arg[name.size()] == '=') {
        out = arg.substr(name.size() + 1);
      } else {
        if (i + 1 >= argc) throw UsageError(name + " needs a value");
        out = argv[++i];
      }
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--spec" || arg.rfind("--spec=", 0) == 0) {
      value("--spec", have_spec, spec);
    } else if (arg == "--signal" || arg.rfind("--signal=", 0) == 0) {
      value("--signal", have_signal, signal);
    } else if (arg == "--trace") {
      trace = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'");
    } else {
      throw UsageError("unexpected argument '" + arg + "'");
    }
  }
  if (!have_spec) throw UsageError("missing --spec TEXT");
  if (!have_signal) throw UsageError("missing --signal SIGNAL.csv");

  const Csv csv = read_csv(signal);
  const lgsst::stl::Formula f = lgsst::stl::parse(spec, csv.names);
  const lgsst::stl::SignalView view{csv.times, csv.values, csv.names.size()};
  const std::vector<double> rho = lgsst::stl::robustness_trace(f, view);
  if (trace) {
    std::string out = "t,rho\n";
    for (std::size_t k = 0; k < rho.size(); ++k)
      out += shortest(csv.times[k]) + "," + format17(rho[k]) + "\n";
    std::cout << out;
  } else {
    std::cout << format17(rho[0]) << "\n";
  }
  std::cout.flush();
  return std::cout ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {  // it quotes an argument: control characters escaped
    std::cerr << "lgsst-stl-eval: " << lgsst::printable(e.what()) << "\n" << kUsage;
    return 2;
  } catch (const InputError& e) {
    std::cerr << "lgsst-stl-eval: " << e.what() << "\n";
    return 2;
  } catch (const lgsst::Error& e) {  // SpecError (spec:L:C: ...) and InvalidArgument
    std::cerr << "lgsst-stl-eval: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lgsst-stl-eval: internal error: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "lgsst-stl-eval: internal error\n";
    return 2;
  }
}
