// One planned run of the night, by its index in the plan: the unit of work of
// both schedulers (in-process for --scheduler local, one Slurm array task
// each for --scheduler slurm: `granfem nightly-task PLAN INDEX`). Holds the
// run folder's lock while it runs, and leaves its outcome in
// OUT/.nightly/tasks/<index>.json for the collector; a task whose file is
// missing never finished (its node failed, it ran out of time).
#pragma once
#include <cstddef>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

// [in] plan; index < plan.runs.size(); opt: the options of the run (out,
// threads, steps, force, quiet). [out] the run's nightly.json entry (run,
// folder, status, solved, solve, rendered, render) plus "exit_code".
// A config error (the config changed since planning) is an entry with exit
// code 2; a run failure one with exit code 1. Throws only when the result
// cannot be written.
nlohmann::json run_task(const NightlyPlan& plan, std::size_t index, const run::RunOptions& opt);

// `granfem nightly-task PLAN INDEX [--resume]`: exit code of the run. A
// retried task resumes from the checkpoint its first attempt left (a time
// limit's SIGTERM stops a run with one; checkpoint.hpp): a resumed run gives
// the bytes of an uninterrupted one.
int nightly_task_command(const std::filesystem::path& plan, long long index, bool resume = false);

}  // namespace granfem::nightly
