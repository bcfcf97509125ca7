// Last night, kept for the comparison on the report page: before a night
// runs, every run folder's figures (*.png), config.json, report.json and
// velocity profile (profiles.csv, for the profile's change) are
// linked into OUT/.nightly/previous/ under their path in OUT. A hard link
// costs no copy and keeps the old bytes, because granfem replaces a file by
// renaming a new one over it (output/atomic_file, render::write_png), which
// leaves the linked old inode alone. Where linking fails (another file
// system) the file is copied.
#pragma once
#include <filesystem>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

std::filesystem::path previous_dir(const std::filesystem::path& out);

// Replaces OUT/.nightly/previous with the current state of the plan's run
// folders (and the sweeps' folders). Folders that do not exist yet are skipped.
void snapshot_previous_night(const NightlyPlan& plan);

}  // namespace granfem::nightly
