// What `granfem run` does before its first step, for the fuzz entries: the
// scene builder, the solver's set-up and the plan of one prepared run, when
// the run is small enough for a fuzzer (a few grains, coarse meshes).
#pragma once
#include "pipelines/run/prepare.hpp"

namespace granfem::fuzz {

// True when c's scene is cheap to build: the fuzzer then spends its time on
// the readers' branches, not on meshing thousands of elements. Validation
// (the run limits) has already refused what no run could do; this only
// bounds what the fuzzer may ask of the scene builder.
bool cheap_scene(const config::RunConfig& c);

// Builds the scene, the solver (masses, stable step) and the plan, and the
// solver cache key, exactly as run_scene's solve stage does up to step 0.
void set_up_run(const run::PreparedRun& r);

}  // namespace granfem::fuzz
