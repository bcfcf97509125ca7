// The few Slurm client commands the scheduler needs, run as subprocesses
// (sbatch, sacct, scontrol): no Slurm library is linked, so granfem builds
// and runs where Slurm is absent, and any Slurm version's clients work.
#pragma once
#include <cstddef>
#include <map>
#include <string>

namespace granfem::nightly {

// "'...'" with embedded single quotes escaped, for /bin/sh.
std::string shell_quote(const std::string& s);

struct Capture {
  int status = -1;     // exit status of the command
  std::string output;  // its stdout and stderr
};
Capture capture(const std::string& command_line);

struct TaskStates {
  bool finished = false;                      // no task of the job is pending or running
  std::map<std::size_t, std::string> states;  // array index -> final state (COMPLETED, NODE_FAIL, ...)
};

// The states of a job array's tasks: from sacct when the cluster keeps
// accounting, else from scontrol (finished jobs stay there for MinJobAge). A
// job neither knows any more counts as finished with no states.
TaskStates task_states(const std::string& job_id);

}  // namespace granfem::nightly
