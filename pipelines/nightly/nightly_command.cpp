#include "pipelines/nightly/nightly_command.hpp"

#include <cstdio>

#include "pipelines/nightly/local_scheduler.hpp"
#include "pipelines/nightly/night_snapshot.hpp"
#include "pipelines/output/atomic_file.hpp"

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
  return local_night(plan, opt.run, opt.jobs > 0 ? opt.jobs : default_jobs(plan));
}

int nightly_collect_command(const fs::path& out) { return slurm_collect(out); }

}  // namespace granfem::nightly
