// --scheduler slurm: the night as one Slurm job array, one task per planned
// run (`granfem nightly-task OUT/.nightly/plan.json $SLURM_ARRAY_TASK_ID`),
// submitted with sbatch; waited for by polling the tasks' states (sacct when
// the cluster keeps accounting, else scontrol); a task that ended for a
// reason outside its run (node failure, time limit, preemption) and left no
// result, or an "interrupted" one (Slurm's SIGTERM stopped the run with a
// checkpoint), is submitted once more, resuming from its checkpoint; then the
// collector gathers the results. A signal to the waiting nightly cancels the
// night's arrays (scancel), waits for the stopped tasks and collects the night
// as interrupted (exit code 3). The
// output folder must be shared between the submitting host and the nodes, and
// the granfem executable reachable at the same path on them.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

struct SlurmOptions {
  int cpus_per_task = 0;                 // 0: the largest thread count of the runs
  int mem_mb = 0;                        // 0: estimated (see estimate_resources)
  int time_minutes = 0;                  // 0: estimated
  std::vector<std::string> sbatch_args;  // passed through (--partition=..., --account=...)
  bool wait = true;                      // false: return once submitted (--no-wait)
};

struct TaskResources {
  int cpus_per_task = 1;
  int mem_mb = 0;
  int time_minutes = 0;
  std::string basis;  // how they were found, for the log and job.json
};

// Per task (one array has one set of limits: the largest over its runs).
// Memory: 512 MB plus 64 kB per element (the solver's arrays, frames kept for
// rendering and the renderer's buffers stay well below it); time: three times
// the run's last wall time (solve + render, from its report.json) plus 10
// minutes, or 60 minutes when a run has never run. Flags override.
TaskResources estimate_resources(const NightlyPlan& plan, const SlurmOptions& opt);

// The sbatch command line that submits `indices` of the plan (for the log and tests).
std::vector<std::string> sbatch_command(const NightlyPlan& plan, const std::vector<std::size_t>& indices,
                                        const TaskResources& res, const SlurmOptions& opt,
                                        const std::filesystem::path& script);

// Submits the plan (OUT/.nightly/plan.json must be written) and, unless
// opt.wait is false, waits, retries and collects. Exit code of the night (0
// when submitted with --no-wait).
int slurm_night(const NightlyPlan& plan, const SlurmOptions& opt);

// `granfem nightly --collect OUT`: waits for the submitted array, retries,
// collects. Exit code of the night; 2 when OUT has no submitted night.
int slurm_collect(const std::filesystem::path& out);

}  // namespace granfem::nightly
