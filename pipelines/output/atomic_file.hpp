// Every file granfem writes goes through here: written to "<path>.tmp" in the
// same folder, flushed, then renamed over the target (rename(2) is atomic on
// POSIX file systems), so an interrupted run never leaves a truncated file
// that looks whole.
#pragma once
#include <filesystem>
#include <string_view>

namespace granfem::output {

// Writes `bytes` to `path` atomically, creating parent folders. Throws
// granfem::Error naming the path on any I/O fault.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace granfem::output
