#pragma once
// SIGINT / SIGTERM for the programs (not part of the library): the first signal sets a flag that the
// planner polls through PlannerOptions::cancel, so planning stops as at the time limit and the program
// writes its results as usual; a second signal ends the program at once with status 128 + signal
// (130 for SIGINT, 143 for SIGTERM), as a shell reports a process killed by that signal.

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace lgsst::cli {

namespace detail {
/// Set by the first SIGINT or SIGTERM. A lock-free atomic is safe to store from a signal handler.
inline std::atomic<bool> stop_requested{false};
/// The signal that set stop_requested (0 = none).
inline volatile std::sig_atomic_t stop_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free);

/// Async-signal-safe only: atomics, write(2), _exit(2).
extern "C" inline void on_stop_signal(int sig) {
  if (stop_requested.exchange(true)) _exit(128 + sig);  // the second signal: quit at once
  stop_signal = sig;
  static const char kMessage[] =
      "\nstopping: writing the best result so far (signal again to quit at once)\n";
  const ssize_t n = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  (void)n;
}
}  // namespace detail

/// Installs the handler for SIGINT and SIGTERM (sigaction, SA_RESTART so that interrupted reads and
/// writes resume) and returns the flag to give PlannerOptions::cancel.
inline const std::atomic<bool>* install_stop_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = detail::on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return &detail::stop_requested;
}

/// Whether a stop signal arrived, and which ("SIGINT", "SIGTERM"; nullptr when none).
inline const char* stop_signal_name() {
  if (!detail::stop_requested.load()) return nullptr;
  return detail::stop_signal == SIGTERM ? "SIGTERM" : "SIGINT";
}

}  // namespace lgsst::cli
