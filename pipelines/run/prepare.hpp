// From a config file to validated runs: load (extends), apply --set, expand
// the sweep, type and validate each run. Everything that can be wrong with the
// input is found here, before anything is written (OpenRadioss starter/engine
// split).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/config/config_document.hpp"
#include "pipelines/config/run_config.hpp"

namespace granfem::run {

struct PreparedRun {
  config::RunDocument document;  // resolved JSON (written to the run folder as config.json)
  config::RunConfig config;      // typed
};

// Throws config::ConfigError (CLI: exit 2). [in] sets: "--set" assignments in order.
std::vector<PreparedRun> prepare_runs(const std::filesystem::path& config_file, const std::vector<std::string>& sets);

}  // namespace granfem::run
