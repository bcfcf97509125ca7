// Progress on stderr: a one-line bar redrawn in place when stderr is
// a terminal (simulated time, steps per second, ETA); plain lines every 10 %
// (or 30 s) otherwise, for CI logs; nothing with --quiet.
#pragma once
#include <chrono>
#include <string>

#include "solver/core/types.hpp"

namespace granfem::run {

class Progress {
 public:
  // [in] label: the run's name; total: steps to take; dt [s]; quiet: silent.
  Progress(std::string label, Step first, Step total, Real dt, bool quiet);
  void update(Step step);  // cheap: looks at the clock every 64 steps
  void finish(Step step);

 private:
  void print(Step step, bool final);
  std::string label_;
  Step first_, total_;
  Real dt_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int last_decile_ = -1;
};

}  // namespace granfem::run
