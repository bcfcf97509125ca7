#include "pipelines/run/prepare.hpp"

#include "pipelines/config/config_error.hpp"

namespace granfem::run {

std::vector<PreparedRun> prepare_runs(const std::filesystem::path& config_file, const std::vector<std::string>& sets) {
  nlohmann::json doc = config::load_config(config_file);
  for (const auto& s : sets) config::apply_set(doc, s);
  std::vector<PreparedRun> runs;
  for (auto& d : config::expand_sweep(doc)) {
    config::RunConfig c = config::read_run_config(d.doc);
    runs.push_back({std::move(d), std::move(c)});
  }
  return runs;
}

}  // namespace granfem::run
