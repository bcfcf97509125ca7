#include "pipelines/run/init_command.hpp"

#include <cstdio>
#include <string>
#include <system_error>

#include "pipelines/config/config_error.hpp"
#include "pipelines/config/installed_configs.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/prepare.hpp"

namespace granfem::run {

namespace fs = std::filesystem;

namespace {

// The shipped config the starter extends: the paper's single-run scene.
constexpr const char* kStarterBase = "paper/fig6_round.json";
constexpr const char* kStarterConfig = "configs/shear_cell.json";

std::string starter_config() {
  return std::string("{\n  \"extends\": \"") + config::kInstalledConfigPrefix + kStarterBase + "\",\n" +
         "  \"description\": \"Starter: the paper's 52-grain shear cell at mu 0.25 (granfem's " + kStarterBase +
         ", about two minutes on one thread); any key set here overrides it (granfem keys lists them).\"\n}\n";
}

std::string starter_readme() {
  return R"(# granfem configs

Scenes that granfem runs each night and on every change. Each
`configs/*.json` is one run (a file whose name starts with `_` is a base for
`extends`, not a run). `configs/shear_cell.json` extends a config shipped with
granfem (`"extends": "granfem:paper/fig6_round.json"`, found in the installed
granfem's share/granfem/configs); a key set in it overrides the shipped value.

    granfem validate configs/shear_cell.json
    granfem run configs/shear_cell.json --out out/shear_cell --steps 20   # a quick look
    granfem nightly configs --out out                                     # every config

`granfem nightly` re-solves only the configs that changed and re-renders only
the outputs whose render settings changed. `out/nightly.json` lists every run;
each run's folder holds its report.json (with the granfem version), fringe
images, plots and movie. `granfem keys` prints every config key.

## CI

Install the granfem Debian package, then run the nightly and keep its outputs:

    apt-get install -y ./granfem_*.deb
    granfem --version
    granfem nightly configs --out out --threads 2
    # artifacts: out/nightly.json, out/**/report.json, out/**/*.png, out/**/*.mp4
)";
}

}  // namespace

int init_command(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    std::fprintf(stderr,
                 "granfem init: %s exists and is not an empty folder: init writes into a new or empty folder only "
                 "(nothing written)\n",
                 dir.string().c_str());
    return 2;
  }
  const fs::path base = config::installed_configs_dir() / kStarterBase;
  if (!fs::exists(base)) {
    std::fprintf(stderr,
                 "granfem init: the shipped config %s is missing: run an installed granfem "
                 "(make install), or set GRANFEM_CONFIG_DIR to the folder of the shipped configs\n",
                 base.string().c_str());
    return 1;
  }
  try {
    output::write_file_atomic(dir / kStarterConfig, starter_config());
    output::write_file_atomic(dir / "README.md", starter_readme());
    output::write_file_atomic(dir / ".gitignore", "/out/\n");
    prepare_runs(dir / kStarterConfig, {});  // the starter is valid against this granfem
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granfem init: %s\n", e.what());
    return 1;
  }
  std::printf(
      "granfem init: wrote %s (extends granfem:%s), README.md and .gitignore in %s\n"
      "next: cd %s && granfem nightly configs --out out\n",
      kStarterConfig, kStarterBase, dir.string().c_str(), dir.string().c_str());
  return 0;
}

}  // namespace granfem::run
