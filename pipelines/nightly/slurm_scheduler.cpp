#include "pipelines/nightly/slurm_scheduler.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "pipelines/nightly/nightly_collect.hpp"
#include "pipelines/nightly/slurm_commands.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/output/json_file.hpp"
#include "pipelines/run/interrupt.hpp"
#include "solver/core/errors.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path slurm_dir(const fs::path& out) { return state_dir(out) / "slurm"; }
fs::path job_file(const fs::path& out) { return slurm_dir(out) / "job.json"; }

// The script every array task runs: the planned run of its index; a retry
// resumes from the checkpoint its first attempt left.
fs::path write_task_script(const NightlyPlan& plan, bool retry) {
  const fs::path script = fs::absolute(slurm_dir(plan.out) / (retry ? "retry.sh" : "task.sh"));
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  output::write_file_atomic(script, "#!/bin/sh\n# granfem nightly: one array task = one planned run\nexec " +
                                        shell_quote(exe) + " nightly-task " +
                                        shell_quote(fs::absolute(plan_file(plan.out)).string()) +
                                        " \"$SLURM_ARRAY_TASK_ID\"" + (retry ? " --resume" : "") + "\n");
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return script;
}

std::string submit(const NightlyPlan& plan, const std::vector<std::size_t>& indices, const TaskResources& res,
                   const SlurmOptions& opt, bool retry) {
  const fs::path script = write_task_script(plan, retry);
  const auto argv = sbatch_command(plan, indices, res, opt, script);
  std::string line;
  for (const auto& a : argv) {
    if (!line.empty()) line += ' ';
    line += shell_quote(a);
  }
  const Capture c = capture(line);
  std::string id;
  for (char ch : c.output) {
    if (ch >= '0' && ch <= '9')
      id += ch;
    else if (!id.empty())
      break;
  }
  if (c.status != 0 || id.empty())
    throw Error("sbatch failed (exit " + std::to_string(c.status) + "): " + c.output + "\n  command: " + line);
  std::fprintf(stderr, "granfem nightly: submitted Slurm job array %s (%zu task(s)): %s\n", id.c_str(), indices.size(),
               line.c_str());
  return id;
}

// Waits until every task of the night's last job reached a final state;
// returns them. A signal to the nightly ([out] sig) cancels the night's jobs:
// scancel passes SIGTERM on to the running tasks, which stop at their next
// step with a checkpoint, and Slurm reports them COMPLETING until their
// processes ended, so that the wait goes on until their results are written.
std::map<std::size_t, std::string> wait_for(const json& job, int& sig) {
  for (;;) {
    if (!sig && (sig = run::interrupt_signal()) != 0) {
      std::string ids;
      for (const auto& j : job["job_ids"]) ids += " " + shell_quote(j.get<std::string>());
      const Capture c = capture("scancel" + ids);
      std::fprintf(stderr, "granfem nightly: %s: cancelled Slurm job(s)%s%s; waiting for the running tasks to stop\n",
                   run::signal_name(sig).c_str(), ids.c_str(), c.status == 0 ? "" : (" (scancel: " + c.output + ")").c_str());
    }
    const TaskStates s = task_states(job["job_ids"].back());
    if (s.finished) return s.states;
    std::this_thread::sleep_for(std::chrono::seconds(sig ? 1 : 2));
  }
}

// Slurm states of a task that ended for a reason outside its run: the run
// itself may well succeed when given another node or another try.
bool outside_the_run(const std::string& state) {
  static const std::set<std::string> k = {"NODE_FAIL", "BOOT_FAIL",     "TIMEOUT", "PREEMPTED",
                                          "DEADLINE",  "LAUNCH_FAILED", "UNKNOWN"};
  return k.count(state) > 0;
}

// A task finished by itself when it left a result that is not
// "interrupted": ok, or failed on its own (bad physics, exit 1; a config
// error, 2), never retried.
bool finished_by_itself(const fs::path& result) {
  const json r = output::read_json_or_null(result);
  return r.is_object() && r.value("exit_code", run::exit_interrupted) != run::exit_interrupted;
}

int finish(const NightlyPlan& plan, json job, const SlurmOptions& opt) {
  std::map<std::size_t, std::string> unfinished;
  int sig = 0;
  for (;;) {
    const std::string id = job["job_ids"].back();
    const auto states = wait_for(job, sig);
    if (sig) break;
    std::vector<std::size_t> again;
    for (const std::size_t i : job["indices"].back().get<std::vector<std::size_t>>()) {
      const fs::path result = task_result_file(plan.out, i);
      if (finished_by_itself(result)) {
        unfinished.erase(i);
        continue;
      }
      const auto st = states.find(i);
      const std::string state = st == states.end() ? "UNKNOWN" : st->second;
      unfinished[i] = "Slurm job " + id + "_" + std::to_string(i) + " ended " + state +
                      (fs::exists(result) ? " (the run was stopped before its end)" : " with no result") +
                      (job["retried"].get<bool>() ? ", on its one retry" : "");
      if (outside_the_run(state) && !job["retried"].get<bool>()) again.push_back(i);
    }
    if (again.empty()) break;
    std::fprintf(stderr,
                 "granfem nightly: %zu task(s) ended outside their run (node failure, time limit): "
                 "submitting them once more, resuming from their checkpoints\n",
                 again.size());
    TaskResources res;
    res.cpus_per_task = job["resources"]["cpus_per_task"];
    res.mem_mb = job["resources"]["mem_mb"];
    res.time_minutes = job["resources"]["time_minutes"];
    job["job_ids"].push_back(submit(plan, again, res, opt, true));
    job["indices"].push_back(again);
    job["retried"] = true;
    output::write_file_atomic(job_file(plan.out), job.dump(2) + "\n");
  }
  NightStop stop;
  if (sig) {
    // Interrupted: the runs with a result ran (or were stopped, with a
    // checkpoint: "interrupted"); the others never started.
    stop.signal = sig;
    for (std::size_t i = 0; i < plan.runs.size(); ++i)
      if (!fs::exists(task_result_file(plan.out, i))) stop.not_started.insert(i);
  }
  return collect_night(plan, unfinished, stop);
}

}  // namespace

TaskResources estimate_resources(const NightlyPlan& plan, const SlurmOptions& opt) {
  TaskResources r;
  int mem = 0, minutes = 0;
  bool all_known = true;
  for (const auto& p : plan.runs) {
    r.cpus_per_task = std::max(r.cpus_per_task, p.threads);
    const json rep = output::read_json_or_null(p.dir / "report.json");
    long long elements = 0;
    double seconds = -1;
    if (rep.is_object() && rep.contains("scene") && rep["scene"].is_object() && rep.contains("stages")) {
      elements = rep["scene"].value("elements", 0LL);
      seconds = 0;
      for (const auto& [k, v] : rep["stages"].items())
        if (v.is_number() && k.find("seconds") != std::string::npos) seconds += v.get<double>();
    }
    if (seconds < 0) all_known = false;
    mem = std::max(mem, 512 + static_cast<int>(elements * 64 / 1024));
    minutes = std::max(minutes, seconds < 0 ? 60 : static_cast<int>(3 * seconds / 60) + 10);
  }
  r.mem_mb = opt.mem_mb > 0 ? opt.mem_mb : mem;
  r.time_minutes = opt.time_minutes > 0 ? opt.time_minutes : minutes;
  if (opt.cpus_per_task > 0) r.cpus_per_task = opt.cpus_per_task;
  r.basis = all_known ? "last night's report.json (elements, stage seconds)" : "defaults (a run has never run)";
  return r;
}

std::vector<std::string> sbatch_command(const NightlyPlan& plan, const std::vector<std::size_t>& indices,
                                        const TaskResources& res, const SlurmOptions& opt, const fs::path& script) {
  std::string list;
  for (const auto i : indices) {
    if (!list.empty()) list += ',';
    list += std::to_string(i);
  }
  std::vector<std::string> a = {"sbatch",
                                "--parsable",
                                "--job-name=granfem-nightly",
                                "--array=" + list,
                                "--ntasks=1",
                                // One retry, granfem's own (recorded in
                                // job.json, resumed from the checkpoint), not
                                // Slurm's requeue of a failed node's tasks.
                                "--no-requeue",
                                "--cpus-per-task=" + std::to_string(res.cpus_per_task),
                                "--mem=" + std::to_string(res.mem_mb) + "M",
                                "--time=" + std::to_string(res.time_minutes),
                                "--output=" + fs::absolute(slurm_dir(plan.out)).string() + "/%A_%a.log",
                                "--chdir=" + fs::current_path().string()};
  a.insert(a.end(), opt.sbatch_args.begin(), opt.sbatch_args.end());
  a.push_back(script.string());
  return a;
}

int slurm_night(const NightlyPlan& plan, const SlurmOptions& opt) {
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) all.push_back(i);
  if (all.empty()) return collect_night(plan, {});
  const TaskResources res = estimate_resources(plan, opt);
  json job = {{"job_ids", json::array()},
              {"indices", json::array()},
              {"retried", false},
              {"resources",
               {{"cpus_per_task", res.cpus_per_task},
                {"mem_mb", res.mem_mb},
                {"time_minutes", res.time_minutes},
                {"basis", res.basis}}},
              {"sbatch_args", opt.sbatch_args}};
  job["job_ids"].push_back(submit(plan, all, res, opt, false));
  job["indices"].push_back(all);
  output::write_file_atomic(job_file(plan.out), job.dump(2) + "\n");
  if (!opt.wait) {
    std::fprintf(stderr, "granfem nightly: not waiting (--no-wait); gather with: granfem nightly --collect %s\n",
                 plan.out.string().c_str());
    return 0;
  }
  return finish(plan, job, opt);
}

int slurm_collect(const fs::path& out) {
  const json job = output::read_json_or_null(job_file(out));
  if (!fs::exists(plan_file(out))) {
    std::fprintf(stderr, "granfem nightly --collect: %s holds no planned night (%s missing)\n", out.string().c_str(),
                 plan_file(out).string().c_str());
    return 2;
  }
  const NightlyPlan plan = read_plan(plan_file(out));
  if (!job.is_object()) return collect_night(plan, {});  // a local night: its results are all there
  SlurmOptions opt;
  opt.sbatch_args = job.value("sbatch_args", std::vector<std::string>{});
  return finish(plan, job, opt);
}

}  // namespace granfem::nightly
