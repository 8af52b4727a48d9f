// libFuzzer target: the problem loader (docs/formats.md section 3) must turn ANY byte string into either a
// Problem or an lgsst::Error (ProblemError naming the JSON path) -- never a crash, a hang, an escaping
// nlohmann exception or a sanitizer report. A problem it accepts is also checked the way the programs
// use it: build the robot model, the start state and the parsed spec (models.hpp), which again may
// only fail with an lgsst::Error. Any violation aborts with the reason so libFuzzer saves the input.
#include <lgsst/core/error.hpp>
#include <lgsst/io/problem.hpp>
#if __has_include(<lgsst/dynamics/dynamics.hpp>)
#include <lgsst/io/models.hpp>
#define LGSST_FUZZ_HAVE_MODELS 1
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void fuzz_bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_problem_loader BUG: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<lgsst::io::Problem> parsed;  // Problem has no default constructor
  try {
    parsed.emplace(lgsst::io::parse_problem_text(text));
  } catch (const lgsst::ProblemError& e) {
    // The contract: the message starts with a JSON pointer ("/" or "/key/..."), then ": ".
    const std::string m = e.what();
    if (m.empty() || m[0] != '/' || m.find(": ") == std::string::npos)
      fuzz_bug("ProblemError message does not start with a JSON path", m);
    return 0;
  } catch (const lgsst::Error&) {
    return 0;
  } catch (const std::exception& e) {
    fuzz_bug("parse_problem_text threw a non-lgsst exception", e.what());
  } catch (...) {
    fuzz_bug("parse_problem_text threw a non-std exception", "");
  }

  const lgsst::io::Problem& p = *parsed;

  // Accepted: what the loader promises about it.
  for (const double v : p.start)
    if (!std::isfinite(v)) fuzz_bug("accepted a non-finite start value", std::string(text));
  if (p.spec.find_first_not_of(" \t\r\n") == std::string::npos)
    fuzz_bug("accepted an empty spec", std::string(text));

#ifdef LGSST_FUZZ_HAVE_MODELS
  try {
    lgsst::io::visit_model(p.robot, [&](const auto& model) {
      (void)lgsst::io::start_state(model, p);
      (void)lgsst::io::parse_spec(model, p);
      return 0;
    });
  } catch (const lgsst::Error&) {
    // a spec naming an unknown signal, a bad model parameter, ...: fine
  } catch (const std::exception& e) {
    fuzz_bug("building the model/start/spec threw a non-lgsst exception", e.what());
  }
#endif
  return 0;
}
