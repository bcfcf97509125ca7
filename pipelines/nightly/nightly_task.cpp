#include "pipelines/nightly/nightly_task.hpp"

#include <cstdio>

#include "pipelines/config/config_error.hpp"
#include "pipelines/nightly/run_lock.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/prepare.hpp"
#include "pipelines/run/run_scene.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The entry with its exit code, left for the collector.
json recorded(const NightlyPlan& plan, std::size_t index, json entry, int code) {
  entry["exit_code"] = code;
  output::write_file_atomic(task_result_file(plan.out, index), entry.dump(2) + "\n");
  return entry;
}

}  // namespace

json run_task(const NightlyPlan& plan, std::size_t index, const run::RunOptions& opt) {
  const PlannedRun& p = plan.runs.at(index);
  json entry = {{"run", p.label}, {"folder", p.dir.string()}};
  try {
    const auto runs = run::prepare_runs(p.config, opt.sets);
    if (p.sweep_index >= runs.size())
      throw config::ConfigError(p.config + ": its sweep has " + std::to_string(runs.size()) +
                                " runs now, the plan expected run " + std::to_string(p.sweep_index));
    // The lock is held until the task's result is written, so that a retry
    // of this task (which waits for the lock) always writes after it: a task
    // on a node Slurm declared failed may still be stopping when its retry
    // starts elsewhere.
    const RunLock lock(p.dir);
    const run::RunOutcome o = run::run_scene(runs[p.sweep_index], p.dir, opt, p.label);
    const std::string status = o.report.value("status", "?");
    // Always said, also with --quiet (which silences progress only): what ran,
    // what was skipped and why.
    std::fprintf(stderr, "granfem: %s: %s; %s; %s -> %s/report.json\n", p.label.c_str(),
                 status == "ok" || status == "interrupted" ? status.c_str() : ("FAILED: " + status).c_str(), o.solve_note.c_str(), o.render_note.c_str(),
                 p.dir.string().c_str());
    entry.update(json{{"status", status},
                      {"solved", o.solved},
                      {"solve", o.solve_note},
                      {"rendered", o.rendered},
                      {"render", o.render_note}});
    return recorded(plan, index, entry, o.exit_code);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "granfem nightly: %s: %s\n", p.config.c_str(), e.what());
    entry.update(json{{"status", e.what()}, {"solved", false}, {"solve", ""}, {"rendered", false}, {"render", ""}});
    return recorded(plan, index, entry, 2);
  }
}

int nightly_task_command(const fs::path& plan_path, long long index, bool resume) {
  const NightlyPlan plan = read_plan(plan_path);
  if (index < 0 || static_cast<std::size_t>(index) >= plan.runs.size()) {
    std::fprintf(stderr, "granfem nightly-task: index %lld: the plan %s has %zu runs\n", index,
                 plan_path.string().c_str(), plan.runs.size());
    return 2;
  }
  run::RunOptions opt = task_options(plan);
  // The cores the scheduler counted for this run (solver.threads, 0 = 1):
  // a run's own default (every core) beside others would oversubscribe them.
  if (opt.threads <= 0) opt.threads = plan.runs[static_cast<std::size_t>(index)].threads;
  opt.resume = resume;
  return run_task(plan, static_cast<std::size_t>(index), opt).at("exit_code").get<int>();
}

}  // namespace granfem::nightly
