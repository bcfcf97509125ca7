#include "pipelines/nightly/nightly_collect.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "pipelines/config/config_error.hpp"
#include "pipelines/nightly/report_page.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/output/json_file.hpp"
#include "pipelines/run/interrupt.hpp"
#include "pipelines/run/prepare.hpp"
#include "pipelines/run/sweep_outputs.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json not_run(const PlannedRun& r, const std::string& status) {
  return {{"run", r.label}, {"folder", r.dir.string()}, {"status", status}, {"solved", false},
          {"solve", ""},    {"rendered", false},         {"render", ""}};
}

// The task's entry, or a failed one saying why there is none. [out] code:
// the run's exit code.
json task_entry(const NightlyPlan& plan, std::size_t i, const std::map<std::size_t, std::string>& unfinished,
                const NightStop& stop, int& code) {
  if (stop.not_started.count(i)) {
    code = 0;  // the night's code is exit_interrupted: nothing failed
    return not_run(plan.runs[i], "not started");
  }
  json e = output::read_json_or_null(task_result_file(plan.out, i));
  const auto u = unfinished.find(i);
  // A task stopped by a signal the night did not get (Slurm's time limit,
  // a failed node) did not finish: the run failed, for the reason recorded.
  const bool stopped_outside = u != unfinished.end() && !stop.signal && e.is_object() &&
                               e.value("exit_code", 0) == run::exit_interrupted;
  if (!e.is_object() || stopped_outside) {
    const std::string why = u != unfinished.end() ? u->second : "no result (the task did not finish)";
    e = not_run(plan.runs[i], "not run: " + why);
    e["exit_code"] = 1;
  }
  code = e.at("exit_code").get<int>();
  e.erase("exit_code");
  return e;
}

// Which runs the signal stopped (each resumable with --resume), which it
// kept from starting, and the configs none of whose runs started.
json interruption(const NightlyPlan& plan, const json& summary, const NightStop& stop, const json& not_started) {
  json stopped = json::array(), waiting = json::array();
  for (const auto& c : summary["configs"])
    if (c.contains("runs"))
      for (const auto& r : c["runs"])
        if (r.value("status", "") == "interrupted") stopped.push_back(r["run"]);
  for (const std::size_t i : stop.not_started) waiting.push_back(plan.runs[i].label);
  return {{"signal", run::signal_name(stop.signal)},
          {"runs", stopped},
          {"runs_not_started", waiting},
          {"not_started", not_started}};
}

}  // namespace

int collect_night(const NightlyPlan& plan, const std::map<std::size_t, std::string>& unfinished,
                  const NightStop& stop) {
  json not_started = json::array();
  int exit_code = 0;
  std::vector<std::string> failed;
  json summary = {{"granfem_version", GRANFEM_VERSION}, {"configs", json::array()}};
  for (const auto& c : plan.configs) {
    const bool none_started = std::all_of(c.runs.begin(), c.runs.end(),
                                          [&](std::size_t i) { return stop.not_started.count(i) > 0; });
    if (stop.signal && !c.runs.empty() && none_started) {
      not_started.push_back(c.config);
      continue;
    }
    json entry = {{"config", c.config}, {"out", c.out.string()}};
    if (!c.error.empty()) {
      std::fprintf(stderr, "granfem nightly: %s: %s\n", c.config.c_str(), c.error.c_str());
      entry["status"] = c.error;
      exit_code = 2;
      failed.push_back(c.name + " (config error)");
      summary["configs"].push_back(entry);
      continue;
    }
    int config_code = 0;
    json runs = json::array();
    std::vector<std::pair<std::string, fs::path>> ok_runs;
    for (const std::size_t i : c.runs) {
      int code = 0;
      runs.push_back(task_entry(plan, i, unfinished, stop, code));
      if (code != 0 && !(stop.signal && code == run::exit_interrupted))
        failed.push_back(plan.runs[i].label);
      else if (!stop.not_started.count(i))
        ok_runs.push_back({plan.runs[i].legend, plan.runs[i].dir});
      config_code = std::max(config_code, code);
    }
    if (c.sweep) {
      try {
        const auto prepared = run::prepare_runs(c.config, {});
        config_code =
            std::max(config_code, run::write_sweep_outputs(c.out, prepared.front().config, runs, ok_runs, c.name));
      } catch (const config::ConfigError& e) {
        config_code = 2;
      }
    }
    entry["runs"] = runs;
    bool interrupted = false;
    for (const auto& r : runs)
      interrupted = interrupted || r.value("status", "") == "interrupted" || r.value("status", "") == "not started";
    entry["status"] = interrupted ? "interrupted" : config_code == 0 ? "ok" : "failed";
    exit_code = std::max(exit_code, config_code);
    summary["configs"].push_back(entry);
  }
  int solved = 0, reused = 0, rendered = 0;
  for (const auto& c : summary["configs"])
    if (c.contains("runs"))
      for (const auto& r : c["runs"]) {
        const std::string st = r.value("status", "");
        if (st == "interrupted" || st == "not started") continue;  // neither solved nor reused
        (r["solved"].get<bool>() ? solved : reused) += 1;
        rendered += r["rendered"].get<bool>() ? 1 : 0;
      }
  summary["solved"] = solved;
  summary["solve_skipped"] = reused;
  summary["rendered"] = rendered;
  if (stop.signal) {
    summary["interrupted"] = interruption(plan, summary, stop, not_started);
    exit_code = run::exit_interrupted;
  }
  output::write_file_atomic(plan.out / "nightly.json", summary.dump(2) + "\n");
  try {
    const json changes = write_report_page(plan, summary);
    std::fprintf(stderr, "granfem nightly: %zu figure(s) changed since the previous night%s -> %s\n",
                 changes["changed_figures"].size(),
                 changes["nondeterministic"].empty() ? "" : " (NON-DETERMINISM: see the page)",
                 (plan.out / "index.html").string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granfem nightly: the report page failed: %s\n", e.what());
    exit_code = std::max(exit_code, 1);
  }
  std::fprintf(
      stderr,
      "granfem nightly: %zu config(s): %d run(s) solved, %d re-solve(s) skipped (cache current), %d rendered -> %s\n",
      plan.configs.size(), solved, reused, rendered, (plan.out / "nightly.json").string().c_str());
  if (stop.signal) {
    std::string stopped, waiting;
    for (const auto& r : summary["interrupted"]["runs"]) stopped.append(" ").append(r.get<std::string>());
    for (const auto& r : summary["interrupted"]["runs_not_started"]) waiting.append(" ").append(r.get<std::string>());
    std::fprintf(stderr, "granfem nightly: interrupted by %s; stopped (resumable):%s; not started:%s\n",
                 run::signal_name(stop.signal).c_str(), stopped.empty() ? " none" : stopped.c_str(),
                 waiting.empty() ? " none" : waiting.c_str());
  }
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
    std::fprintf(stderr, "granfem nightly: %zu run(s) failed: %s\n", failed.size(), list.c_str());
  }
  return exit_code;
}

}  // namespace granfem::nightly
