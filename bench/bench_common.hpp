// What every benchmark prints beside its figures: the machine, the date, the
// build, and a monotonic clock (docs/CONVENTIONS.md, Benchmarks).
#pragma once
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "solver/scene/scene_spec.hpp"

namespace granfem::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU model from /proc/cpuinfo ("unknown" elsewhere).
inline std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

// The load average over the last minute (-1 where unknown): a benchmark's
// timings are the machine's as shared.
inline double load_average() {
  double l[1] = {0};
  return getloadavg(l, 1) == 1 ? l[0] : -1;
}

// Runs argv (a child process, argv[0] a path), returns its exit code (-1: it
// did not start or did not exit); adds its CPU time to cpu_s.
inline int spawn_wait(const std::vector<std::string>& argv, double& cpu_s) {
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, a[0], nullptr, nullptr, a.data(), environ) != 0) return -1;
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) return -1;
  cpu_s += ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string utc_date() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

inline std::string build_kind() {
#ifdef NDEBUG
  return "Release -O3";
#else
  return "Debug";
#endif
}

// The paper's 52-grain round shear cell (Kabir & Lovell 2008 Fig. 3a): the
// default 12 x 1.7 in periodic cell, R = 1 rough bottom wall moving at
// wall_speed [m/s], 16 grains (from seed 1) starting at that speed.
inline SceneSpec paper_cell_scene(Real wall_speed) {
  SceneSpec s;
  s.packing.count = 52;
  s.packing.seed = 1;
  s.cell.bottom.roughness = 1.0;
  s.cell.bottom.vx = wall_speed;
  s.initial.mode = InitialVelocitySpec::Mode::k_grains;
  s.initial.count = 16;
  s.initial.vx = wall_speed;
  return s;
}

}  // namespace granfem::bench
