// RunConfig: one run's config, typed. Parsed once from a JSON document
// (after extends/--set/sweep, config_document.hpp); nothing below pipelines/
// sees JSON. The key table (configs/README.md) is generated from the same
// reader functions (document_keys()).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/config/key_table.hpp"
#include "pipelines/config/outputs_spec.hpp"
#include "pipelines/config/render_spec.hpp"
#include "pipelines/config/units.hpp"
#include "solver/contact/contact_settings.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/solver_settings.hpp"

namespace granfem::config {

// contact.restitution: a target coefficient of restitution for one pair of
// contact groups, met by calibrating that pair's normal damping on a binary
// impact of the scene's own grains (pipelines/run/restitution_stage.hpp).
struct RestitutionTarget {
  std::string pair;  // the key as written, "<group>-<group>"
  Index group_a = 0, group_b = 0;
  Real e = 0;  // target, in (0, 1] [-]
};

struct RunConfig {
  std::string description;  // what the config reproduces (one line)
  DisplayUnits display_units = DisplayUnits::si;
  SceneSpec scene;
  std::vector<std::string> material_names;  // parallel to scene.materials
  SolverSettings solver;
  ContactSettings contact;
  std::vector<RestitutionTarget> restitution;  // contact.restitution, in the key order
  RenderSpec render;
  OutputsSpec outputs;
};

// The defaults a config starts from (SolverSettings::t_end = 0 would be no
// run; the default end time is 1 ms).
RunConfig default_run_config();

// Parses and validates one run's document. Throws ConfigError naming the JSON
// pointer, the value and what is allowed. Reads outline files (a missing one
// is a ConfigError).
RunConfig read_run_config(const nlohmann::json& doc);

// The key table, from the same reader code in document mode.
KeyTable document_keys();

// The configs/README.md text: header, merge rules, units, key table.
std::string keys_markdown();

}  // namespace granfem::config
