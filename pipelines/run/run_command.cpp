#include "pipelines/run/run_command.hpp"

#include <algorithm>
#include <cstdio>

#include "pipelines/config/config_error.hpp"
#include "pipelines/run/interrupt.hpp"
#include "pipelines/run/prepare.hpp"
#include "pipelines/run/run_scene.hpp"
#include "pipelines/run/sweep_outputs.hpp"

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
  if (!res.interrupted && (runs.size() > 1 || !runs.front().document.folder.empty()))
    res.exit_code =
        std::max(res.exit_code, write_sweep_outputs(out, runs.front().config, res.summary, sweep_runs, name));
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

}  // namespace granfem::run
