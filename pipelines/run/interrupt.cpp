#include "pipelines/run/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <utility>

namespace granfem::run {

namespace {

// Written by the handler only: a lock-free atomic int is async-signal-safe
// (sig_atomic_t would be too; std::atomic also orders it for the OpenMP
// threads that may run the handler).
std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  received.store(sig, std::memory_order_relaxed);
  std::signal(sig, SIG_DFL);  // a second one ends the process (async-signal-safe)
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // writes in flight are resumed, not failed with EINTR
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int interrupt_signal() { return received.load(std::memory_order_relaxed); }

void set_interrupt_signal(int sig) { received.store(sig, std::memory_order_relaxed); }

std::string signal_name(int sig) {
  if (sig == SIGTERM) return "SIGTERM";
  if (sig == SIGINT) return "SIGINT";
  return "signal " + std::to_string(sig);
}

Interrupted::Interrupted(int sig, Step step, Real time, std::string checkpoint)
    : Error("interrupted by " + signal_name(sig) + " at step " + std::to_string(step) + " (t = " + format_number(time) +
            " s); state saved in " + checkpoint + "; --resume continues from it"),
      sig_(sig),
      step_(step),
      time_(time),
      checkpoint_(std::move(checkpoint)) {}

}  // namespace granfem::run
