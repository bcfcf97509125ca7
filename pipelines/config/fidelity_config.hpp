// The config's solver.fidelity object (solver/fidelity/fidelity_settings.hpp):
// the model that advances each grain -- fem (every element), modal (rigid
// motion plus K elastic modes) or rigid -- for every grain, and per grain
// shape.
#pragma once
#include "pipelines/config/json_reader.hpp"
#include "solver/fidelity/fidelity_settings.hpp"

namespace granfem::config {

// Reads solver.fidelity from the solver object's reader s into f (absent:
// f unchanged: every grain fem). Throws ConfigError naming the pointer.
void read_fidelity(const JsonReader& s, FidelitySettings& f);

}  // namespace granfem::config
