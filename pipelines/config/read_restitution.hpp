// The key contact.restitution (a target coefficient of restitution per pair
// of contact groups), declared next to the code that reads it
// (docs/CONVENTIONS.md, Configs), in its own file. What it does with the
// target is pipelines/run/restitution_stage.hpp.
#pragma once
#include <string>
#include <vector>

#include "pipelines/config/json_reader.hpp"
#include "pipelines/config/run_config.hpp"

namespace granfem::config {

// [in] k: the contact object (read or document mode); groups: the contact
// groups; c.scene.grains read. [out] c.restitution. Throws ConfigError for a
// target outside (0, 1], an unknown group, or a pair without a grain group.
void read_restitution(const JsonReader& k, RunConfig& c, const std::vector<std::string>& groups);

}  // namespace granfem::config
