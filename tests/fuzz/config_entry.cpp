// The config fuzz entry (fuzz_entries.hpp).
#include <filesystem>

#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/run_setup.hpp"

namespace granfem::fuzz {

namespace {

// The input is written as configs/paper/input.json in a copy of the shipped
// configs/ folder, so that the seeds' "extends": "../_paper_base.json" (and
// "granfem:NAME", the shipped folder itself) resolve as they do for the
// shipped files.
std::string input_path() {
  static const std::string path = [] {
    namespace fs = std::filesystem;
    const fs::path src = fs::path(GRANFEM_SOURCE_DIR) / "configs";
    const fs::path dst = fs::path(scratch_dir()) / "configs";
    fs::copy(src, dst, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    ::setenv("GRANFEM_CONFIG_DIR", src.c_str(), 1);
    return "configs/paper/input.json";
  }();
  return path;
}

}  // namespace

std::string config_input(const std::uint8_t* data, std::size_t size) {
  // A file, as `granfem run FILE` reads it: extends and outline_file are
  // relative to its folder.
  const std::string path = write_input(input_path(), data, size);
  std::string refusals;
  refusals += refusal_of([&] {
    const std::vector<run::PreparedRun> runs = run::prepare_runs(path, {});
    for (const run::PreparedRun& r : runs)
      if (cheap_scene(r.config)) refusals += refusal_of([&] { set_up_run(r); });
  });
  return refusals;
}

}  // namespace granfem::fuzz
