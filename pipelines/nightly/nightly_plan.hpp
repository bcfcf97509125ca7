// The night's work as data: every config under a folder, every run of its
// sweep, each run's folder and label, in a fixed order. Written to
// OUT/.nightly/plan.json so that a task on another node (a Slurm array task)
// runs exactly the run the submitter planned, by its index.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/run/run_command.hpp"

namespace granfem::nightly {

struct PlannedRun {
  std::string config;         // the config file, as found under DIR
  std::size_t sweep_index;    // its run in prepare_runs(config) order
  std::string label;          // "sub/b" or "sub/b/mu=0.5" (progress lines, nightly.json)
  std::string legend;         // sweep legend ("grain-grain = 0.5"); "" without a sweep
  std::filesystem::path dir;  // the run folder
  int threads = 1;            // cores the run uses (--threads, else solver.threads; 0 = 1)
};

struct PlannedConfig {
  std::string config;             // the config file
  std::string name;               // its path under DIR without ".json"
  std::filesystem::path out;      // OUT/<name>
  std::string error;              // a config error (exit 2); "" when valid
  bool sweep = false;             // writes sweep.json (and overlay figures)
  std::vector<std::size_t> runs;  // indices into NightlyPlan::runs
};

struct NightlyPlan {
  std::filesystem::path out;  // OUT
  int threads = -1;           // --threads (-1: the configs' own)
  long long max_steps = -1;   // --steps
  bool force = false;         // --force
  std::vector<PlannedConfig> configs;
  std::vector<PlannedRun> runs;
};

// The folder granfem keeps the night's own bookkeeping in: plan.json, the
// tasks' results (tasks/<index>.json), the Slurm job and its logs (slurm/).
std::filesystem::path state_dir(const std::filesystem::path& out);
std::filesystem::path plan_file(const std::filesystem::path& out);
std::filesystem::path task_result_file(const std::filesystem::path& out, std::size_t index);

// Every *.json under config_dir (names starting with '_' are `extends` bases),
// sorted; each prepared (a config error is recorded, not thrown). [in] opt:
// the nightly's options (out, threads, steps, force).
NightlyPlan make_nightly_plan(const std::filesystem::path& config_dir, const run::RunOptions& opt);

nlohmann::json to_json(const NightlyPlan& plan);
NightlyPlan plan_from_json(const nlohmann::json& j);
// Reads OUT/.nightly/plan.json; throws granfem::Error naming the file.
NightlyPlan read_plan(const std::filesystem::path& file);

// The options a task runs its run with (those of the night).
run::RunOptions task_options(const NightlyPlan& plan);

}  // namespace granfem::nightly
