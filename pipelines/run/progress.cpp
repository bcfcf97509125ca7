#include "pipelines/run/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace granfem::run {

Progress::Progress(std::string label, Step first, Step total, Real dt, bool quiet)
    : label_(std::move(label)),
      first_(first),
      total_(total),
      dt_(dt),
      quiet_(quiet),
      tty_(::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void Progress::update(Step step) {
  if (quiet_ || (step & 63) != 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const int decile = total_ > 0 ? static_cast<int>(10 * step / total_) : 0;
  if (tty_ ? since > 0.2 : (decile != last_decile_ || since > 30)) {
    last_decile_ = decile;
    last_print_ = now;
    print(step, false);
  }
}

void Progress::finish(Step step) {
  if (!quiet_) print(step, true);
}

void Progress::print(Step step, bool final) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = wall > 0 ? static_cast<double>(step - first_) / wall : 0;  // steps per second
  const double eta = rate > 0 ? static_cast<double>(total_ - step) / rate : 0;
  const double frac = total_ > 0 ? static_cast<double>(step) / static_cast<double>(total_) : 1;
  if (tty_) {
    constexpr int width = 30;
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < frac * width ? '#' : '.';
    bar[width] = 0;
    std::fprintf(stderr, "\r%s [%s] %5.1f%% t = %.4e s, %.0f steps/s, ETA %.0f s   %s", label_.c_str(), bar, 100 * frac,
                 static_cast<double>(step) * dt_, rate, eta, final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: step %lld/%lld (%.0f%%), t = %.4e s, %.0f steps/s, ETA %.0f s\n", label_.c_str(),
                 static_cast<long long>(step), static_cast<long long>(total_), 100 * frac,
                 static_cast<double>(step) * dt_, rate, eta);
  }
  std::fflush(stderr);
}

}  // namespace granfem::run
