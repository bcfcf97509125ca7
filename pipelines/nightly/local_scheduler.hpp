// --scheduler local: the night's runs on this machine, either one after
// another in this process (--jobs 1) or up to N side by side, each a child
// process `granfem nightly-task PLAN INDEX`: the very task a Slurm array task
// runs. Runs share nothing but the output folder (each writes its own run
// folder under its lock, and its own task result), and a run's bits depend
// on its own thread count only, so every N gives the same bytes. Children
// rather than threads: the renderer's GL contexts and VTK's object factories
// are process-wide state.
//
// A signal (SIGTERM, SIGINT) ends the night: the running runs get it once
// (each stops at its next step with a checkpoint and an "interrupted"
// report), no other run starts. The children run in process groups of their
// own, so that a terminal's Ctrl-C reaches the nightly alone and each child
// gets exactly one signal (a second one would end it without a checkpoint).
#pragma once
#include "pipelines/nightly/nightly_plan.hpp"
#include "pipelines/run/run_command.hpp"

namespace granfem::nightly {

// The cores this process may use (its CPU affinity) over the largest thread
// count of a planned run; at least 1.
int default_jobs(const NightlyPlan& plan);

// [in] plan (OUT/.nightly/plan.json written); opt: the options of the
// in-process runs (progress unless quiet); jobs >= 1. Exit code of the night
// (nightly_collect).
int local_night(const NightlyPlan& plan, const run::RunOptions& opt, int jobs);

}  // namespace granfem::nightly
