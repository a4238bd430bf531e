#pragma once
// SIGINT and SIGTERM for the commands that step a simulation (`gale run`, `gale compare`): while
// an InterruptGuard lives, either signal only records its number (an async-signal-safe store),
// and the command polls interruptSignal() once per sample, finishes that sample, finalises its
// outputs and exits with interruptedExitStatus() (128 + the signal: 130 for SIGINT).

#include <string>

namespace gale::cli {

class InterruptGuard {
 public:
  /// Installs the handlers (and clears any signal recorded before).
  InterruptGuard();
  /// Puts the previous handlers back.
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The signal received since the guard was installed (SIGINT or SIGTERM), or 0.
int interruptSignal();

/// 128 + interruptSignal(), the status a shell reports for a program stopped by that signal.
int interruptedExitStatus();

/// "SIGINT", "SIGTERM" or "signal N".
std::string signalName(int signal);

}  // namespace gale::cli
