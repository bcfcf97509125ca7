// One run, start to end: scene -> solver loop with the plan's samplers
// between steps -> frames, CSVs, VTU, checkpoints -> render stage ->
// report.json. Caches solver results in the run folder under the solver key
// (solve.json), and the render under the render key (render.json).
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "pipelines/run/prepare.hpp"
#include "pipelines/run/run_command.hpp"

namespace granfem::run {

struct RunOutcome {
  int exit_code = 0;       // 0 ok, 1 failed (report.json says why)
  bool solved = false;     // false: solver results reused from the cache
  bool rendered = false;   // false: render reused or nothing to render
  std::string solve_note;  // why solved or not ("cache key ... unchanged", "--force", ...)
  std::string render_note;
  nlohmann::json report;
};

// [in] run: validated config; run_dir: its folder (created); opt: CLI options;
// label: name in progress lines. Never throws for a run failure: the failure
// is in report.json (status) and exit_code 1.
RunOutcome run_scene(const PreparedRun& run, const std::filesystem::path& run_dir, const RunOptions& opt,
                     const std::string& label);

}  // namespace granfem::run
