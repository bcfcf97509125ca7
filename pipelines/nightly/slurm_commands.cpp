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
  static const std::set<std::string> k = {"COMPLETED", "FAILED",    "CANCELLED",     "TIMEOUT",  "NODE_FAIL",
                                          "PREEMPTED", "BOOT_FAIL", "OUT_OF_MEMORY", "DEADLINE", "REVOKED"};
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

// `scontrol -o show job JOB`: one line per task with ArrayTaskId= and JobState=.
void from_scontrol(const std::string& job, TaskStates& t) {
  const Capture c = capture("scontrol -o show job " + shell_quote(job));
  t.finished = true;
  if (c.status != 0) return;  // the job is gone: nothing is pending or running
  std::istringstream in(c.output);
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find("ArrayTaskId="), s = line.find("JobState=");
    if (a == std::string::npos || s == std::string::npos) continue;
    const std::string idx = line.substr(a + 12, line.find(' ', a) - a - 12);
    const std::string state = first_word(line.substr(s + 9));
    if (idx.find_first_not_of("0123456789") != std::string::npos || !final_state(state)) {
      t.finished = false;
      continue;
    }
    t.states[std::stoul(idx)] = state;
  }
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
  if (!from_sacct(job_id, t)) from_scontrol(job_id, t);
  return t;
}

}  // namespace granfem::nightly
