#include "pipelines/nightly/night_snapshot.hpp"

#include <set>

namespace granfem::nightly {

namespace fs = std::filesystem;

fs::path previous_dir(const fs::path& out) { return state_dir(out) / "previous"; }

namespace {

void keep(const fs::path& out, const fs::path& file) {
  const fs::path to = previous_dir(out) / fs::relative(file, out);
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::create_hard_link(file, to, ec);
  if (ec) fs::copy_file(file, to, fs::copy_options::overwrite_existing, ec);
}

}  // namespace

void snapshot_previous_night(const NightlyPlan& plan) {
  std::error_code ec;
  fs::remove_all(previous_dir(plan.out), ec);
  std::set<fs::path> dirs;
  for (const auto& r : plan.runs) dirs.insert(r.dir);
  for (const auto& c : plan.configs)
    if (c.sweep) dirs.insert(c.out);
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) continue;
    // Each folder's own files and its figure folders, not the sub-folders of
    // the sweep's runs (they are folders of their own in the plan).
    for (auto it = fs::recursive_directory_iterator(d, ec); it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (it->is_directory() && dirs.count(it->path())) {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file()) continue;
      const fs::path& p = it->path();
      const std::string name = p.filename().string();
      if (p.extension() == ".png" || name == "config.json" || name == "report.json" || name == "profiles.csv")
        keep(plan.out, p);
    }
  }
}

}  // namespace granfem::nightly
