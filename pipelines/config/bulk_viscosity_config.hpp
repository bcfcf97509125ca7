// The config's solver.bulk_viscosity object (solver/elements/bulk_viscosity.hpp):
// a preset ("off", or "lsdyna": LS-DYNA's *CONTROL_BULK_VISCOSITY defaults
// Q1 = 1.5, Q2 = 0.06), and the quadratic and linear coefficients, each of
// which replaces the preset's when given.
#pragma once
#include "pipelines/config/json_reader.hpp"
#include "solver/elements/bulk_viscosity.hpp"

namespace granfem::config {

// Reads solver.bulk_viscosity from the solver object's reader s into b
// (absent: b unchanged, off by default). Throws ConfigError naming the pointer.
void read_bulk_viscosity(const JsonReader& s, BulkViscosity& b);

}  // namespace granfem::config
