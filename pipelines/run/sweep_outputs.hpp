// What a sweep writes beside its runs: sweep.json (the list of runs) and the
// figures overlaying them (velocity profiles, kinetic energy). Shared by
// `granfem run` and the nightly's collector, which writes them after the
// runs finished, wherever they ran.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/config/run_config.hpp"

namespace granfem::run {

// [in] out: the sweep's folder; c: the config of its first run; summary: the
// runs' entries; ok_runs: (legend, folder) of the runs that succeeded; name:
// for messages. Returns 1 when the figures failed (sweep.json says why), else 0.
int write_sweep_outputs(const std::filesystem::path& out, const config::RunConfig& c, const nlohmann::json& summary,
                        const std::vector<std::pair<std::string, std::filesystem::path>>& ok_runs,
                        const std::string& name);

}  // namespace granfem::run
