#include "pipelines/config/installed_configs.hpp"

#include <cstdlib>
#include <string_view>
#include <system_error>

namespace granfem::config {

namespace fs = std::filesystem;

fs::path installed_configs_dir() {
  if (const char* env = std::getenv("GRANFEM_CONFIG_DIR"); env && *env) return fs::path(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return fs::path("/usr/share/granfem/configs");  // no /proc: the Debian package's layout
  return (exe.parent_path().parent_path() / "share" / "granfem" / "configs").lexically_normal();
}

fs::path resolve_extends(const std::string& name, const fs::path& dir) {
  const std::string_view prefix(kInstalledConfigPrefix);
  if (name.rfind(prefix, 0) == 0) return installed_configs_dir() / name.substr(prefix.size());
  return dir / name;
}

}  // namespace granfem::config
