// libFuzzer target: the STL parser (docs/formats.md section 1) must turn ANY byte string into either a
// Formula or an lgsst::Error (SpecError / InvalidArgument) -- never a crash, a hang, another exception
// or a sanitizer report. For inputs that parse it also checks what the AST promises:
//   * to_string() is re-parseable and preserves the structure exactly (same tree, same numbers/intervals),
//     so printing is idempotent;
//   * the offline robustness of the original and the re-parsed formula agree bit for bit on a short signal.
// Any violation calls fuzz_bug(), which prints the reason and aborts so libFuzzer saves the input.
// LGSST_FUZZ_TOLERATE_DEPTH=1 in the environment skips "nested too deeply" failures of the re-parse. It
// was added for a finding now fixed (255 '!' + "x >= 1" printed as 255 '!' + "(x >= 1)", one level too
// deep: a '(' right after '!' now shares the operator's level; seed corpus/spec/nots-at-cap.stl).
#include <lgsst/core/error.hpp>
#include <lgsst/stl/ast.hpp>
#include <lgsst/stl/parser.hpp>
#include <lgsst/stl/robustness.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

[[noreturn]] void fuzz_bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_spec_parser BUG: %s\n%s\n", what, detail.c_str());
  std::abort();
}

bool same_double(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;  // also tells -0.0 from 0.0
}

// Structural equality of two subtrees (kind, value, signal, interval, children in order); iterative.
bool same_tree(const lgsst::stl::Formula& f, const lgsst::stl::Formula& g) {
  std::vector<std::pair<int, int>> stack{{f.root(), g.root()}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const auto& a = f.node(i);
    const auto& b = g.node(j);
    if (a.kind != b.kind || a.signal != b.signal || !same_double(a.number, b.number) ||
        !same_double(a.interval.a, b.interval.a) || !same_double(a.interval.b, b.interval.b))
      return false;
    const auto ca = f.children(i);
    const auto cb = g.children(j);
    if (ca.size() != cb.size()) return false;
    for (std::size_t k = 0; k < ca.size(); ++k) stack.emplace_back(ca[k], cb[k]);
  }
  return true;
}

// A fixed 3-D signal (x, y, theta) with uneven steps, so windows start and end between samples.
constexpr double kTimes[] = {0.0, 0.5, 1.0, 2.5, 4.0, 7.0};
constexpr double kValues[] = {0.5, 1.0, 1.57, 1.0,  2.0, 0.0,   5.0,  4.0, -0.3,
                              4.9, 4.1, 3.14, -2.0, 0.0, 1e300, 10.0, 4.0, -1e-9};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> names{"x", "y", "theta"};
  const std::span<const std::string> name_span(names);

  lgsst::stl::Formula f;
  try {
    f = lgsst::stl::parse(text, name_span);
  } catch (const lgsst::Error&) {
    return 0;  // rejected with a proper lgsst error: fine
  } catch (const std::exception& e) {
    fuzz_bug("parse threw a non-lgsst exception", e.what());
  } catch (...) {
    fuzz_bug("parse threw a non-std exception", "");
  }

  // Printing and re-parsing.
  std::string printed;
  lgsst::stl::Formula g;
  try {
    printed = f.to_string();
    g = lgsst::stl::parse(printed, name_span);
  } catch (const std::exception& e) {
    static const bool tolerate_depth = std::getenv("LGSST_FUZZ_TOLERATE_DEPTH") != nullptr;
    if (tolerate_depth && std::strstr(e.what(), "nested too deeply") != nullptr) return 0;
    fuzz_bug("to_string() of a parsed formula does not parse again", printed + "\n" + e.what());
  }
  if (!same_tree(f, g)) fuzz_bug("re-parsing to_string() changed the tree", printed + "\n" + g.to_string());
  if (g.to_string() != printed) fuzz_bug("to_string() is not idempotent", printed + "\n" + g.to_string());

  // Robustness of both must agree exactly (same tree, same arithmetic).
  const lgsst::stl::SignalView signal{kTimes, kValues, 3};
  try {
    const auto rf = lgsst::stl::robustness_trace(f, signal);
    const auto rg = lgsst::stl::robustness_trace(g, signal);
    if (rf.size() != signal.size() || rg.size() != rf.size())
      fuzz_bug("robustness_trace has the wrong length", printed);
    for (std::size_t k = 0; k < rf.size(); ++k)
      if (!same_double(rf[k], rg[k])) fuzz_bug("re-parsed formula has a different robustness", printed);
  } catch (const lgsst::Error&) {
    // e.g. a signal rejected for this formula: fine
  } catch (const std::exception& e) {
    fuzz_bug("robustness threw a non-lgsst exception", printed + "\n" + e.what());
  }
  return 0;
}
