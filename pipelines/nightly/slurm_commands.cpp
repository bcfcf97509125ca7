#include "pipelines/nightly/slurm_commands.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <set>
#include <sstream>

namespace granfem::nightly {

namespace {

// States after which a task does not change any more (Slurm's job state codes).
bool final_state(const std::string& s) {
  static const std::set<std::string> k = {"COMPLETED", "FAILED",    "CANCELLED",    "TIMEOUT",
                                          "NODE_FAIL", "PREEMPTED", "BOOT_FAIL",    "OUT_OF_MEMORY",
                                          "DEADLINE",  "REVOKED",   "LAUNCH_FAILED"};
  return k.count(s) > 0;
}

// "CANCELLED by 0" -> "CANCELLED".
std::string first_word(const std::string& s) { return s.substr(0, s.find_first_of(" +")); }

// "12_3|COMPLETED" lines; false when sacct has no accounting to read.
bool from_sacct(const std::string& job, TaskStates& t) {
  const Capture c = capture("sacct -n -P -X -o JobID,State -j " + shell_quote(job));
  if (c.status != 0) return false;
  std::istringstream in(c.output);
  std::string line;
  bool any = false, pending = false;
  while (std::getline(in, line)) {
    const auto bar = line.find('|'), us = line.find('_');
    if (bar == std::string::npos || us == std::string::npos || us > bar) continue;
    any = true;
    const std::string idx = line.substr(us + 1, bar - us - 1), state = first_word(line.substr(bar + 1));
    if (idx.find_first_not_of("0123456789") != std::string::npos || !final_state(state)) {
      pending = true;  // "[1-2]": tasks not started yet
      continue;
    }
    t.states[std::stoul(idx)] = state;
  }
  if (!any) return false;
  t.finished = !pending;
  return true;
}

// The value of `key=` in a `scontrol -o` line ("" when absent).
std::string field(const std::string& line, const std::string& key) {
  const auto a = line.find(" " + key + "=");
  if (a == std::string::npos) return "";
  const auto b = a + key.size() + 2;
  return line.substr(b, line.find(' ', b) - b);
}

// `scontrol -o show job JOB`: one line per task with ArrayTaskId= and
// JobState=; false when scontrol does not know the job (any more).
bool from_scontrol(const std::string& job, TaskStates& t) {
  const Capture c = capture("scontrol -o show job " + shell_quote(job));
  if (c.status != 0) return false;
  t.finished = true;
  std::istringstream in(" " + c.output);
  std::string line;
  while (std::getline(in, line)) {
    line = " " + line;
    const std::string idx = field(line, "ArrayTaskId");
    std::string state = first_word(field(line, "JobState"));
    if (idx.empty() || state.empty()) continue;
    // A task whose launch failed is held by Slurm and would wait forever: it
    // ended, outside its run. Cancel it so that it never starts later.
    const std::string reason = field(line, "Reason");
    if (state == "PENDING" && reason.find("held") != std::string::npos &&
        idx.find_first_not_of("0123456789") == std::string::npos) {
      capture("scancel " + shell_quote(job + "_" + idx));
      state = "LAUNCH_FAILED";
    }
    if (idx.find_first_not_of("0123456789") != std::string::npos || !final_state(state)) {
      t.finished = false;
      continue;
    }
    t.states[std::stoul(idx)] = state;
  }
  return true;
}

}  // namespace

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Capture capture(const std::string& command_line) {
  Capture c;
  std::FILE* p = ::popen((command_line + " 2>&1").c_str(), "r");
  if (!p) return c;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) c.output.append(buf.data(), n);
  const int st = ::pclose(p);
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

TaskStates task_states(const std::string& job_id) {
  TaskStates t;
  // scontrol first: it knows pending tasks' reasons (a held task); sacct for
  // jobs scontrol forgot (older than MinJobAge); neither: the job is gone.
  if (!from_scontrol(job_id, t) && !from_sacct(job_id, t)) t.finished = true;
  return t;
}

}  // namespace granfem::nightly
