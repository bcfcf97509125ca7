#include "pipelines/nightly/local_scheduler.hpp"

#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "pipelines/nightly/nightly_collect.hpp"
#include "pipelines/nightly/nightly_task.hpp"
#include "pipelines/run/interrupt.hpp"
#include "solver/core/errors.hpp"

extern char** environ;

namespace granfem::nightly {

namespace fs = std::filesystem;

namespace {

std::set<std::size_t> from(std::size_t first, std::size_t n) {
  std::set<std::size_t> s;
  for (std::size_t i = first; i < n; ++i) s.insert(i);
  return s;
}

// A signal (even one that came after a run's solve) ends the night: the run
// it reached keeps its checkpoint and "interrupted" report, and no other run
// starts.
int one_after_another(const NightlyPlan& plan, const run::RunOptions& opt) {
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    run_task(plan, i, opt);
    if (const int sig = run::interrupt_signal())
      return collect_night(plan, {}, {sig, from(i + 1, plan.runs.size())});
  }
  return collect_night(plan, {});
}

// `granfem nightly-task PLAN INDEX` in a process group of its own.
pid_t spawn_task(const NightlyPlan& plan, std::size_t index) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string(), plan_path = plan_file(plan.out).string(),
                    idx = std::to_string(index), cmd = "nightly-task";
  std::vector<char*> argv = {const_cast<char*>(exe.c_str()), const_cast<char*>(cmd.c_str()),
                             const_cast<char*>(plan_path.c_str()), const_cast<char*>(idx.c_str()), nullptr};
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw Error("cannot start " + exe + " nightly-task: " + std::to_string(rc));
  return pid;
}

int side_by_side(const NightlyPlan& plan, int jobs) {
  std::fprintf(stderr, "granfem nightly: %zu run(s), up to %d side by side (--jobs)\n", plan.runs.size(), jobs);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int sig = 0;
  while ((!sig && next < plan.runs.size()) || !running.empty()) {
    while (!sig && next < plan.runs.size() && running.size() < static_cast<std::size_t>(jobs)) {
      running[spawn_task(plan, next)] = next;
      ++next;
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (::waitpid(it->first, &status, WNOHANG) == it->first) {
        it = running.erase(it);
        reaped = true;
      } else {
        ++it;
      }
    }
    if (!sig && (sig = run::interrupt_signal()) != 0)
      for (const auto& [pid, i] : running) ::kill(pid, sig);
    // A child's end is polled, not waited for with a blocking waitpid, so
    // that a signal to the nightly is passed on within the poll period.
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (sig) return collect_night(plan, {}, {sig, from(next, plan.runs.size())});
  return collect_night(plan, {});
}

}  // namespace

int default_jobs(const NightlyPlan& plan) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cores = ::sched_getaffinity(0, sizeof set, &set) == 0
                        ? CPU_COUNT(&set)
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int threads = 1;
  for (const auto& r : plan.runs) threads = std::max(threads, r.threads);
  return std::max(1, cores / threads);
}

int local_night(const NightlyPlan& plan, const run::RunOptions& opt, int jobs) {
  if (jobs <= 1 || plan.runs.size() <= 1) return one_after_another(plan, opt);
  return side_by_side(plan, jobs);
}

}  // namespace granfem::nightly
