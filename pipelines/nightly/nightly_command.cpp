#include "pipelines/nightly/nightly_command.hpp"

#include <cstdio>

#include "pipelines/nightly/night_snapshot.hpp"
#include "pipelines/nightly/nightly_collect.hpp"
#include "pipelines/nightly/nightly_task.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/interrupt.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;

int nightly_command(const fs::path& config_dir, const NightlyOptions& opt) {
  if (!fs::is_directory(config_dir)) {
    std::fprintf(stderr, "granfem nightly: %s is not a folder\n", config_dir.string().c_str());
    return 2;
  }
  if (opt.scheduler != "local" && opt.scheduler != "slurm") {
    std::fprintf(stderr, "granfem nightly: --scheduler %s: must be local or slurm\n", opt.scheduler.c_str());
    return 2;
  }
  const NightlyPlan plan = make_nightly_plan(config_dir, opt.run);
  // Last night's task results and Slurm job are stale from here on.
  std::error_code ec;
  fs::remove_all(state_dir(plan.out) / "tasks", ec);
  fs::remove_all(state_dir(plan.out) / "slurm", ec);
  snapshot_previous_night(plan);  // for the page's "what changed"
  output::write_file_atomic(plan_file(plan.out), to_json(plan).dump(2) + "\n");
  if (opt.scheduler == "slurm") return slurm_night(plan, opt.slurm);
  // A signal (even one that came after a run's solve) ends the night: the
  // run it reached keeps its checkpoint and "interrupted" report, and no
  // other run starts.
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    run_task(plan, i, opt.run);
    if (run::interrupt_signal() != 0) return collect_night(plan, {}, {run::interrupt_signal(), i + 1});
  }
  return collect_night(plan, {});
}

int nightly_collect_command(const fs::path& out) { return slurm_collect(out); }

}  // namespace granfem::nightly
