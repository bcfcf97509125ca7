#include "tests/fuzz/run_setup.hpp"

#include <cmath>
#include <optional>

#include "pipelines/run/cache_key.hpp"
#include "pipelines/run/plan.hpp"
#include "pipelines/run/run_command.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::fuzz {

namespace {

// Fuzz-only bounds (not granfem's limits): at most 12 grains, round meshes
// of refine <= 2 (256 quads), explicit element sizes of at least a tenth of
// the grain diameter d, a cell of at most 40 d a side and a deformable
// strip of at most 8 elements through. Packing tries and sweeps bounded so
// that a jammed packing ends in well under a second.
constexpr double max_grains = 12;
constexpr int max_refine = 2;
constexpr double min_element_fraction = 0.1;
constexpr double max_cell_diameters = 40;
constexpr int max_through = 8;
constexpr int max_attempts = 20000;
constexpr int max_sweeps = 200;
constexpr int max_grow_rounds = 300;

bool cheap_wall(const WallSpec& w, double d) {
  if (!w.present || w.kind != WallKind::deformable) return true;
  return w.elements_through <= max_through && (w.element_size == 0 || w.element_size >= min_element_fraction * d) &&
         w.thickness <= 4 * d;
}

}  // namespace

bool cheap_scene(const config::RunConfig& c) {
  const SceneSpec& s = c.scene;
  const double d = std::sqrt(4 * s.grain_area / 3.14159265358979323846);
  if (!(s.cell.length <= max_cell_diameters * d && s.cell.gap <= max_cell_diameters * d)) return false;
  const double grains =
      s.packing.count > 0 ? s.packing.count : s.packing.solid_fraction * s.cell.length * s.cell.gap / s.grain_area;
  if (!(grains <= max_grains)) return false;
  if (s.packing.max_attempts > max_attempts || s.packing.shake_sweeps > max_sweeps ||
      s.packing.grow_rounds > max_grow_rounds)
    return false;
  for (const GrainKindSpec& k : s.grains)
    if (k.refine > max_refine || (k.element_size != 0 && !(k.element_size >= min_element_fraction * d))) return false;
  return cheap_wall(s.cell.bottom, d) && cheap_wall(s.cell.top, d);
}

void set_up_run(const run::PreparedRun& r) {
  const config::RunConfig& c = r.config;
  Model model = build_scene(c.scene);
  SolverSettings ss = c.solver;
  ss.threads = 1;  // one process, one thread: the machine is shared
  std::optional<ContactSettings> cs;
  if (c.contact.enabled) cs = c.contact;
  ExplicitSolver solver(model, ss, cs);
  // The CLI's defaults: no --steps.
  const Step max_steps = run::RunOptions{}.max_steps;
  (void)run::make_plan(c, solver.dt(), max_steps, true);
  (void)run::solver_key(r.document.doc, max_steps);
}

}  // namespace granfem::fuzz
