// The material keyword table: the only list of material models a config may
// name in /materials/<name>/model (docs/CONVENTIONS.md, Registries;
// LAMMPS gran_sub_mod_register).
// Adding a model = one struct in solver/materials/ + one alternative of
// Material + one row here with its reader.
#pragma once
#include <string>
#include <vector>

#include "pipelines/config/json_reader.hpp"
#include "solver/materials/linear_elastic.hpp"

namespace granfem::config {

struct MaterialEntry {
  const char* keyword;
  Material (*read)(const JsonReader& r);  // reads the model's keys (all but "model")
  const char* doc;
};

const std::vector<MaterialEntry>& material_table();
// Reads one /materials/<name> object: "model" (default linear_elastic) + its keys.
Material read_material(const JsonReader& r);

}  // namespace granfem::config
