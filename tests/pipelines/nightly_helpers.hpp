// Helpers of the nightly tests: a night's outputs compared file by file, and
// a granfem child process to signal or to watch while it runs.
#pragma once
#include <fcntl.h>

#include <functional>
#include <regex>
#include <set>

#include "cli_helpers.hpp"

namespace granfem_test {

// report.json and solve.json with their timing fields removed: every key that
// measures time ("*seconds*", "ns_per_element_step") or follows it (the
// parallel loops' team and serial calls: each call's choice follows its
// timing, and a resumed run counts its own) differs between any two runs;
// everything else must not. With `resumed`, also the bookkeeping of a
// run resumed from a checkpoint (where from, how many steps this process
// solved, the cache note "solved (--resume)"): it says how the bytes came
// about, not what they are.
inline nlohmann::json without_timings(nlohmann::json j, bool resumed = false) {
  if (j.is_object()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto& [k, v] : j.items()) {
      if (k.find("seconds") != std::string::npos || k == "ns_per_element_step" || k == "parallel_loops") continue;
      if (resumed && (k == "resume" || k == "resumed_from_step" || k == "cache")) continue;
      o[k] = without_timings(v, resumed);
    }
    return o;
  }
  if (j.is_array())
    for (auto& v : j) v = without_timings(v, resumed);
  return j;
}

// Every file under `a` (bookkeeping in .nightly aside) has the same bytes
// under `b`; JSON files that hold times or the output folder's name are
// compared with those taken out. [in] resumed: b's runs may have resumed
// from a checkpoint (without_timings).
inline void expect_same_outputs(const fs::path& a, const fs::path& b, bool resumed = false) {
  std::set<std::string> fa, fb;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file() && fs::relative(e.path(), a).generic_string().rfind(".nightly", 0) != 0)
      fa.insert(fs::relative(e.path(), a).generic_string());
  for (const auto& e : fs::recursive_directory_iterator(b))
    if (e.is_regular_file() && fs::relative(e.path(), b).generic_string().rfind(".nightly", 0) != 0)
      fb.insert(fs::relative(e.path(), b).generic_string());
  EXPECT_EQ(fa, fb);
  for (const auto& f : fa) {
    if (!fb.count(f)) continue;
    const std::string name = fs::path(f).filename().string();
    if (name == "index.html") continue;  // the page shows the timings: a view of the files compared here
    if (name == "report.json" || name == "solve.json") {
      EXPECT_EQ(without_timings(read_json(a / f), resumed), without_timings(read_json(b / f), resumed)) << f;
    } else if (name == "nightly.json" || name == "sweep.json") {
      // They name the output folder (a or b): equal once it is replaced;
      // a resumed run's note says so.
      std::string ta = std::regex_replace(read_text(a / f), std::regex(a.string()), "OUT");
      std::string tb = std::regex_replace(read_text(b / f), std::regex(b.string()), "OUT");
      if (resumed) tb = std::regex_replace(tb, std::regex("solved \\(--resume\\)"), "solved: no cached results");
      EXPECT_EQ(ta, tb) << f;
    } else {
      EXPECT_TRUE(read_text(a / f) == read_text(b / f)) << f << " differs";
    }
  }
}

// `granfem ARGS...` started as a child process, its stdout and stderr into log.
inline pid_t start_granfem(const std::vector<std::string>& args, const fs::path& log) {
  const std::string exe = granfem_exe();
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The child's exit code (-1 when a signal ended it).
inline int exit_code_of(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Polls `done` every 20 ms for at most `seconds`; whether it came true.
inline bool wait_until(const std::function<bool()>& done, int seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(seconds)) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// A checkpoint (*.ckpt) is in `folder`: its run is running.
inline bool has_checkpoint(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_directory(folder, ec))
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.path().extension() == ".ckpt") return true;
  return false;
}

// stdout and stderr of a shell command.
inline std::string shell_output(const std::string& cmd) {
  std::string out;
  if (std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

// 20 ms of the tiny scene (~260,000 steps at 1 thread, seconds of wall time)
// with a checkpoint every 1 ms: a run still running when its first
// checkpoint is on disk, for a signal or a failure to land mid-run.
inline const char* kLongRun = R"({"solver": {"t_end": "20 ms", "threads": 1},
    "outputs": {"plots": false, "histories": {"every": "0.05 ms"}, "checkpoints": {"every": "1 ms"}}})";
// A run that no signal's delivery outlasts (about 50 s alone): a test that
// stops it after its first checkpoint never sees it end first, whatever the
// machine's load (kLongRun's 2 s could end before scancel took effect).
inline const char* kRunToInterrupt = R"({"solver": {"t_end": "500 ms", "threads": 1},
    "outputs": {"plots": false, "histories": {"every": "0.05 ms"}, "checkpoints": {"every": "1 ms"}}})";

}  // namespace granfem_test
