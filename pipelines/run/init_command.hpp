// `granfem init DIR`: a starter folder for a user's repository. A config that
// extends a shipped paper config ("granfem:paper/..."), a README saying how to
// run it and how to run it in CI, and a .gitignore for the outputs.
#pragma once
#include <filesystem>

namespace granfem::run {

// Exit codes: 0 written; 2 DIR exists and is not an empty folder (nothing
// written); 1 the shipped configs are not where the installed granfem keeps
// them, or a file cannot be written.
int init_command(const std::filesystem::path& dir);

}  // namespace granfem::run
