// The outline-file fuzz entry (fuzz_entries.hpp): the input is the outline
// file that tests/fuzz/outline_config.json names, read, validated (the grain
// kind's mesh built by Gmsh and checked) and set up as a run.
#include <filesystem>
#include <fstream>

#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/run_setup.hpp"

namespace granfem::fuzz {

std::string outline_input(const std::uint8_t* data, std::size_t size) {
  static const std::string config = [] {
    const std::string path = scratch_dir() + "/outline_config.json";
    std::filesystem::copy_file(std::string(GRANFEM_SOURCE_DIR) + "/tests/fuzz/outline_config.json", path,
                               std::filesystem::copy_options::overwrite_existing);
    return path;
  }();
  write_input("outline.txt", data, size);
  return refusal_of([&] {
    for (const run::PreparedRun& r : run::prepare_runs(config, {}))
      if (cheap_scene(r.config)) set_up_run(r);
  });
}

}  // namespace granfem::fuzz
