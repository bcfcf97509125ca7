#include "pipelines/run/sweep_outputs.hpp"

#include <cstdio>

#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/render_stage.hpp"

namespace granfem::run {

namespace fs = std::filesystem;
using nlohmann::json;

int write_sweep_outputs(const fs::path& out, const config::RunConfig& c, const json& summary,
                        const std::vector<std::pair<std::string, fs::path>>& ok_runs, const std::string& name) {
  int code = 0;
  json sweep = {{"runs", summary}, {"figures", json::array()}};
  if (c.outputs.plots) {
    try {
      for (const auto& f : render_sweep_figures(out, c, ok_runs))
        sweep["figures"].push_back(fs::relative(f, out).generic_string());
    } catch (const std::exception& e) {
      sweep["figures_error"] = e.what();
      std::fprintf(stderr, "granfem: %s: sweep figures failed: %s\n", name.c_str(), e.what());
      code = 1;
    }
  }
  output::write_file_atomic(out / "sweep.json", sweep.dump(2) + "\n");
  return code;
}

}  // namespace granfem::run
