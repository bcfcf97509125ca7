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

struct RunConfig {
  std::string description;  // what the config reproduces (one line)
  DisplayUnits display_units = DisplayUnits::si;
  SceneSpec scene;
  std::vector<std::string> material_names;  // parallel to scene.materials
  SolverSettings solver;
  ContactSettings contact;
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
