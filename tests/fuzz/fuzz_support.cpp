#include "tests/fuzz/fuzz_support.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "tests/fuzz/fuzz_entries.hpp"

namespace granfem::fuzz {

// One folder per process (libFuzzer's -fork/-jobs run several), under TMPDIR.
std::string scratch_dir() {
  static const std::string dir = [] {
    const char* t = std::getenv("TMPDIR");
    const std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") /
                                    ("granfem_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "granfem fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace granfem::fuzz
