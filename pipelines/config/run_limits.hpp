// Up-front refusal of configs that are well-formed key by key but imply a run
// that cannot happen: a step count beyond what the step counter and the step
// times hold, a material whose wave speed or stable step is not finite or is
// below a floor that makes any run meaningless, a cell the grains cannot be
// meshed in at double precision. Each refusal is a ConfigError naming the
// JSON pointer of the value to change, the value and what is allowed, found
// before anything is written (the step itself is known only once the mesh is
// built, so the checks use bounds on it that hold for every mesh).
#pragma once
#include "pipelines/config/run_config.hpp"

namespace granfem::config {

// The largest step count a run may have: times are k dt in double precision,
// and beyond 2^53 consecutive step numbers are no longer distinct doubles
// (the step counter itself, int64, would hold 2^63).
inline constexpr double max_run_steps = 9007199254740992.0;  // 2^53

// The floor on a material's stable step [s]: below it even 1 ms of flow is
// over 1e9 steps, far beyond any run granfem is made for (the paper's 5 s of
// flow are ~5e7 steps of ~1e-7 s).
inline constexpr double min_material_step = 1e-12;

// Largest ratio of the cell's extent to the grain's equal-area diameter: the
// grains' elements (d / (6 refine)) placed at coordinates up to the cell's
// extent then keep at least 8 significant digits of their shape in double
// precision (eps = 2.2e-16), which the quality checks and the Jacobians need.
inline constexpr double max_cell_to_grain = 1e6;

// Largest cell area in grain areas: the packing's count limit (1e7 grains)
// and its neighbour grid (one cell per grain diameter squared) follow it.
inline constexpr double max_cell_grain_areas = 1e7;

// Most elements across a grain's equal-area diameter an explicit element size
// may ask for: 100 (the finest automatic mesh, refine 16, has 96), so a grain
// has at most ~1e4 elements and the mesh's int indices never overflow.
inline constexpr double max_elements_across = 100;

// Throws ConfigError on the first impossible value, in the order materials,
// cell, element sizes, end time.
void check_run_limits(const RunConfig& c);

}  // namespace granfem::config
