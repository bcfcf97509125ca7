// Where an installed granfem keeps its shipped configs: PREFIX/share/granfem/configs,
// PREFIX being the folder above the running executable's bin/. Found at run
// time, never compiled in, so an installed tree works wherever it is copied.
// `"extends": "granfem:paper/fig6_round.json"` names a file there, so a user's
// config inherits a shipped one whatever the prefix.
#pragma once
#include <filesystem>
#include <string>

namespace granfem::config {

// The `extends` prefix that names a shipped config.
inline constexpr const char* kInstalledConfigPrefix = "granfem:";

// The shipped configs' folder: $GRANFEM_CONFIG_DIR when set (a build tree, an
// unusual layout), else PREFIX/share/granfem/configs. Not checked for existence.
std::filesystem::path installed_configs_dir();

// `name` with kInstalledConfigPrefix: that file in installed_configs_dir();
// else `name` relative to `dir` (the folder of the file that names it).
std::filesystem::path resolve_extends(const std::string& name, const std::filesystem::path& dir);

}  // namespace granfem::config
