// The commands behind build/granfem: run (one config or every run of its
// sweep) and validate; the nightly is in pipelines/nightly/.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::run {

struct RunOptions {
  std::filesystem::path out = "out";  // output folder
  int threads = -1;                   // -1 = the config's solver.threads
  std::vector<std::string> sets;      // --set assignments
  Step max_steps = -1;                // --steps: stop after N steps (outputs of that state written)
  bool force = false;                 // re-solve even when the cache is current
  bool resume = false;                // continue from the last checkpoint
  bool quiet = false;                 // no progress output
};

// Exit codes: 0 ok, 1 the run failed (report.json says why), 2 bad input
// (message on stderr, nothing written).
int run_command(const std::filesystem::path& config_file, const RunOptions& opt);
int validate_command(const std::filesystem::path& config_file, const std::vector<std::string>& sets);

}  // namespace granfem::run
