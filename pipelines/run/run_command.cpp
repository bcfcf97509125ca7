#include "pipelines/run/run_command.hpp"

#include <algorithm>
#include <cstdio>

#include "pipelines/config/config_error.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/interrupt.hpp"
#include "pipelines/run/prepare.hpp"
#include "pipelines/run/render_stage.hpp"
#include "pipelines/run/run_scene.hpp"

namespace granfem::run {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CommandResult {
  int exit_code = 0;
  json summary = json::array();  // per run: folder, status, solve, render
  bool interrupted = false;      // a signal stopped it (interrupt.hpp)
};

CommandResult run_all(const std::vector<PreparedRun>& runs, const fs::path& out, const RunOptions& opt,
                      const std::string& name) {
  CommandResult res;
  std::vector<std::pair<std::string, fs::path>> sweep_runs;
  for (const auto& r : runs) {
    const fs::path dir = r.document.folder.empty() ? out : out / r.document.folder;
    const std::string label = r.document.folder.empty() ? name : name + "/" + r.document.folder;
    const RunOutcome o = run_scene(r, dir, opt, label);
    res.exit_code = std::max(res.exit_code, o.exit_code);
    const std::string status = o.report.value("status", "?");
    // Always said, also with --quiet (which silences progress only): what ran,
    // what was skipped and why.
    const bool interrupted = o.exit_code == exit_interrupted;
    const std::string said = status == "ok" ? "ok"
                             : interrupted  ? "INTERRUPTED: " + o.report["interrupted"].value("message", "")
                                            : "FAILED: " + status;
    std::fprintf(stderr, "granfem: %s: %s; %s; %s -> %s/report.json\n", label.c_str(), said.c_str(),
                 o.solve_note.c_str(), o.render_note.c_str(), dir.string().c_str());
    res.summary.push_back({{"run", label},
                           {"folder", dir.string()},
                           {"status", status},
                           {"solved", o.solved},
                           {"solve", o.solve_note},
                           {"rendered", o.rendered},
                           {"render", o.render_note}});
    std::string legend;
    for (const auto& l : r.document.labels) legend += (legend.empty() ? "" : ", ") + l;
    if (o.exit_code == 0) sweep_runs.push_back({legend, dir});
    // A signal (even one that came after this run's solve) ends the
    // command: the runs after it are not started.
    if (interrupt_signal() != 0) {
      res.exit_code = exit_interrupted;
      res.interrupted = true;
      break;
    }
  }
  if (!res.interrupted && (runs.size() > 1 || !runs.front().document.folder.empty())) {
    // Sweep: figures overlaying the runs, and the list of runs.
    json sweep = {{"runs", res.summary}, {"figures", json::array()}};
    if (runs.front().config.outputs.plots) {
      try {
        for (const auto& f : render_sweep_figures(out, runs.front().config, sweep_runs))
          sweep["figures"].push_back(fs::relative(f, out).generic_string());
      } catch (const std::exception& e) {
        sweep["figures_error"] = e.what();
        std::fprintf(stderr, "granfem: %s: sweep figures failed: %s\n", name.c_str(), e.what());
        res.exit_code = std::max(res.exit_code, 1);
      }
    }
    output::write_file_atomic(out / "sweep.json", sweep.dump(2) + "\n");
  }
  return res;
}

}  // namespace

int run_command(const fs::path& config_file, const RunOptions& opt) {
  std::vector<PreparedRun> runs;
  try {
    runs = prepare_runs(config_file, opt.sets);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;  // bad input: nothing written
  }
  return run_all(runs, opt.out, opt, config_file.stem().string()).exit_code;
}

int validate_command(const fs::path& config_file, const std::vector<std::string>& sets) {
  try {
    const auto runs = prepare_runs(config_file, sets);
    std::printf("%s: valid (%zu run%s)\n", config_file.string().c_str(), runs.size(), runs.size() == 1 ? "" : "s");
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

int nightly_command(const fs::path& config_dir, const RunOptions& opt) {
  if (!fs::is_directory(config_dir)) {
    std::fprintf(stderr, "granfem nightly: %s is not a folder\n", config_dir.string().c_str());
    return 2;
  }
  // Every *.json under the folder, in a fixed order; files whose name starts
  // with '_' are bases for `extends`, not runs.
  std::vector<fs::path> configs;
  for (const auto& e : fs::recursive_directory_iterator(config_dir))
    if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename().string()[0] != '_')
      configs.push_back(e.path());
  std::sort(configs.begin(), configs.end());
  int exit_code = 0;
  json summary = {{"granfem_version", GRANFEM_VERSION}, {"configs", json::array()}};
  for (const auto& cfg : configs) {
    fs::path relp = fs::relative(cfg, config_dir);
    relp.replace_extension();
    const fs::path out = opt.out / relp;
    json entry = {{"config", cfg.string()}, {"out", out.string()}};
    try {
      const auto runs = prepare_runs(cfg, opt.sets);
      const CommandResult r = run_all(runs, out, opt, relp.generic_string());
      entry["runs"] = r.summary;
      entry["status"] = r.interrupted ? "interrupted" : r.exit_code == 0 ? "ok" : "failed";
      exit_code = std::max(exit_code, r.exit_code);
    } catch (const config::ConfigError& e) {
      std::fprintf(stderr, "granfem nightly: %s: %s\n", cfg.string().c_str(), e.what());
      entry["status"] = e.what();
      exit_code = 2;
    }
    summary["configs"].push_back(entry);
    if (interrupt_signal() != 0) break;  // the signal reached the run in progress; start no other
  }
  // Which runs a signal stopped (each resumable with --resume), and which
  // configs it kept from starting.
  if (interrupt_signal() != 0) {
    json stopped = json::array(), not_started = json::array();
    for (const auto& c : summary["configs"])
      if (c.contains("runs"))
        for (const auto& r : c["runs"])
          if (r.value("status", "") == "interrupted") stopped.push_back(r["run"]);
    for (std::size_t i = summary["configs"].size(); i < configs.size(); ++i) not_started.push_back(configs[i].string());
    summary["interrupted"] = {
        {"signal", signal_name(interrupt_signal())}, {"runs", stopped}, {"not_started", not_started}};
    exit_code = exit_interrupted;
  }
  int solved = 0, reused = 0, rendered = 0;
  for (const auto& c : summary["configs"])
    if (c.contains("runs"))
      for (const auto& r : c["runs"]) {
        if (r.value("status", "") == "interrupted") continue;  // neither solved nor reused
        (r["solved"].get<bool>() ? solved : reused) += 1;
        rendered += r["rendered"].get<bool>() ? 1 : 0;
      }
  summary["solved"] = solved;
  summary["solve_skipped"] = reused;
  summary["rendered"] = rendered;
  output::write_file_atomic(opt.out / "nightly.json", summary.dump(2) + "\n");
  std::fprintf(
      stderr,
      "granfem nightly: %zu config(s): %d run(s) solved, %d re-solve(s) skipped (cache current), %d rendered -> %s\n",
      configs.size(), solved, reused, rendered, (opt.out / "nightly.json").string().c_str());
  return exit_code;
}

}  // namespace granfem::run
