// `granfem nightly DIR --out OUT`: every config under DIR, re-solving only
// what changed and re-rendering only what changed. The night is planned
// (nightly_plan), its runs executed by a scheduler — in this process one
// after another (local, the default) or as one Slurm job array (slurm) — and
// collected (nightly_collect). Both schedulers run the same tasks, so their
// outputs are the same bytes.
#pragma once
#include <filesystem>
#include <string>

#include "pipelines/nightly/slurm_scheduler.hpp"
#include "pipelines/run/run_command.hpp"

namespace granfem::nightly {

struct NightlyOptions {
  run::RunOptions run;              // out, threads, steps, force, quiet
  std::string scheduler = "local";  // "local" or "slurm"
  int jobs = 0;                     // local: runs side by side (--jobs); 0 = default_jobs(plan)
  SlurmOptions slurm;
};

// Exit codes: 0 ok, 1 a run failed (named on stderr), 2 bad input, 3
// interrupted by SIGTERM/SIGINT (run::exit_interrupted; nightly.json's
// "interrupted" names the runs it stopped and those it kept from starting).
int nightly_command(const std::filesystem::path& config_dir, const NightlyOptions& opt);

// `granfem nightly --collect OUT`.
int nightly_collect_command(const std::filesystem::path& out);

}  // namespace granfem::nightly
