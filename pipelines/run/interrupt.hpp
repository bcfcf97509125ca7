// Graceful interruption: SIGTERM (a batch scheduler's time limit) and SIGINT
// (Ctrl-C) set a flag and nothing else (async-signal-safe); the solve loop
// polls it between steps (the solver's stop predicate), finishes the step it
// is in, writes a checkpoint, flushes what it recorded and throws
// Interrupted; the run's report.json says "interrupted" and the CLI exits
// with exit_interrupted. A second signal of either kind ends the process at
// once (the handler restores the default action), for a user who will not
// wait for the step to end.
#pragma once
#include <string>

#include "solver/core/errors.hpp"
#include "solver/core/types.hpp"

namespace granfem::run {

// The CLI's exit code of an interrupted run (0 ok, 1 failed, 2 bad input).
inline constexpr int exit_interrupted = 3;

// Installs the handlers of SIGTERM and SIGINT (the CLI's run and nightly).
void install_interrupt_handlers();
// The signal received (SIGTERM, SIGINT), 0 if none.
int interrupt_signal();
// "SIGTERM", "SIGINT" or "signal N".
std::string signal_name(int sig);
// For tests: as if `sig` had been received (0 clears).
void set_interrupt_signal(int sig);

// A run stopped by a signal at `step`, its state in `checkpoint`.
class Interrupted : public Error {
 public:
  Interrupted(int sig, Step step, Real time, std::string checkpoint);
  int signal() const { return sig_; }
  Step step() const { return step_; }
  Real time() const { return time_; }
  const std::string& checkpoint() const { return checkpoint_; }  // relative to the run's folder

 private:
  int sig_;
  Step step_;
  Real time_;
  std::string checkpoint_;
};

}  // namespace granfem::run
