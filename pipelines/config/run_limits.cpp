#include "pipelines/config/run_limits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "pipelines/config/config_error.hpp"
#include "pipelines/config/json_reader.hpp"
#include "solver/scene/grain_shapes.hpp"

namespace granfem::config {
namespace {

// Equal-area diameter of the grains [m]: sqrt(4 A / pi).
Real grain_diameter(const RunConfig& c) { return std::sqrt(4 * c.scene.grain_area / pi); }

// The key of a material to blame for its wave speed: E when it departs more
// from the default steel than rho does (c^2 ~ E / rho), else rho.
std::string wave_speed_pointer(const std::string& name, const LinearElastic& m) {
  const LinearElastic steel;
  const bool blame_e = std::abs(std::log(m.E / steel.E)) >= std::abs(std::log(steel.rho / m.rho));
  return "/materials/" + name + (blame_e ? "/E" : "/rho");
}

// The materials used by the grains and by the deformable walls, each with the
// length that bounds its elements [m]: every grain element is smaller than the
// grain's diameter d; a wall strip's elements are at most its element size or
// thickness (each 0 = automatic, at most d).
std::vector<std::pair<Index, Real>> used_materials(const RunConfig& c) {
  const Real d = grain_diameter(c);
  std::vector<std::pair<Index, Real>> used;
  for (const GrainKindSpec& k : c.scene.grains) used.emplace_back(k.material, d);
  for (const WallSpec* w : {&c.scene.cell.bottom, &c.scene.cell.top})
    if (w->present && w->kind == WallKind::deformable) {
      const Index m = w->material >= 0 ? w->material : c.scene.grains.front().material;
      used.emplace_back(m, std::max({d, w->element_size, w->thickness}));
    }
  return used;
}

// The stable step of an element no longer than h of a material of P-wave
// speed c is below h / c (Courant; 2 / omega_max of a square quad of side h is
// h / (sqrt(2) c) for lumped mass): an upper bound on the solver's step.
// Returns the smallest such bound over the grain materials [s].
Real check_materials(const RunConfig& c) {
  Real grain_dt = std::numeric_limits<Real>::infinity();
  const auto used = used_materials(c);
  for (std::size_t i = 0; i < c.scene.materials.size() && i < c.material_names.size(); ++i) {
    const auto* m = std::get_if<LinearElastic>(&c.scene.materials[i]);
    if (!m) continue;
    const std::string& name = c.material_names[i];
    const Real speed = dilatational_wave_speed(*m, c.scene.plane);
    const std::string where = wave_speed_pointer(name, *m);
    const Real value = where.ends_with("/E") ? m->E : m->rho;
    if (!(std::isfinite(speed) && speed > 0))
      throw ConfigError(where + " = " + format_number(value) + ": the P-wave speed sqrt((lambda + 2 mu) / rho) is " +
                        format_number(speed) + " m/s, not a finite positive number (E = " + format_number(m->E) +
                        " Pa, nu = " + format_number(m->nu) + ", rho = " + format_number(m->rho) + " kg/m^3)");
    for (const auto& [mat, h] : used) {
      if (mat != static_cast<Index>(i)) continue;
      const Real dt = h / speed;
      if (!(dt >= min_material_step))
        throw ConfigError(where + " = " + format_number(value) + ": its stable step is below " + format_number(dt) +
                          " s (element length <= " + format_number(h) + " m over the P-wave speed " +
                          format_number(speed) +
                          " m/s); allowed: a material whose step is >= " + format_number(min_material_step) + " s");
      if (h == grain_diameter(c)) grain_dt = std::min(grain_dt, dt);
    }
  }
  return grain_dt;
}

void check_cell(const RunConfig& c) {
  const Real d = grain_diameter(c);
  auto check = [&](const char* where, Real extent) {
    if (!(extent <= max_cell_to_grain * d))
      throw ConfigError(std::string(where) + " = " + format_number(extent) +
                        ": must be <= " + format_number(max_cell_to_grain) + " grain diameters (" +
                        format_number(max_cell_to_grain * d) + " m; /scene/grain_area gives d = " + format_number(d) +
                        " m): beyond it the grains cannot be meshed at double precision [m]");
  };
  check("/scene/cell/length", c.scene.cell.length);
  check("/scene/cell/gap", c.scene.cell.gap);
  // The packing's neighbour grid and the grain count follow the cell's area
  // in grain areas; the packing's own count limit (1e7) bounds it.
  const Real cell_area = c.scene.cell.length * c.scene.cell.gap;
  if (!(cell_area <= max_cell_grain_areas * c.scene.grain_area))
    throw ConfigError("/scene/cell/length = " + format_number(c.scene.cell.length) +
                      ": the cell (length x /scene/cell/gap = " + format_number(cell_area) +
                      " m^2) must be <= " + format_number(max_cell_grain_areas) + " grain areas (" +
                      format_number(max_cell_grain_areas * c.scene.grain_area) + " m^2) [m]");
}

// Explicit element sizes: at least d / max_elements_across, else a grain (or
// a wall strip) would need more elements than any run can step, and the
// element counts overflow the mesh's indices.
void check_element_sizes(const RunConfig& c) {
  const Real h_min = grain_diameter(c) / max_elements_across;
  auto check = [&](const std::string& where, Real h) {
    if (h > 0 && !(h >= h_min))
      throw ConfigError(where + " = " + format_number(h) + ": must be 0 (automatic) or >= " + format_number(h_min) +
                        " (the grain's equal-area diameter / " + format_number(max_elements_across) + ") [m]");
  };
  for (std::size_t i = 0; i < c.scene.grains.size(); ++i)
    check("/scene/grains/" + std::to_string(i) + "/element_size", c.scene.grains[i].element_size);
  check("/scene/cell/bottom/element_size", c.scene.cell.bottom.element_size);
  check("/scene/cell/top/element_size", c.scene.cell.top.element_size);
}

// Every grain kind's mesh, built as the scene builder will build it: a mesh
// that cannot be run stably (an element angle or aspect outside the quality
// limits, an inverted element) is refused here, with the kind and the reason,
// before any folder is made.
void check_grain_meshes(const RunConfig& c) {
  for (std::size_t i = 0; i < c.scene.grains.size(); ++i) {
    try {
      (void)make_grain_mesh(c.scene.grains[i], c.scene.grain_area, static_cast<Index>(i), c.scene.mesh_quality);
    } catch (const Error& e) {
      const MeshQualityLimits& q = c.scene.mesh_quality;
      throw ConfigError("/scene/grains/" + std::to_string(i) + ": its mesh cannot be run: " + e.what() +
                        " (allowed: element angles in [" + format_number(q.min_angle_deg) + ", " +
                        format_number(q.max_angle_deg) +
                        "] deg, edge aspect ratio <= " + format_number(q.max_aspect_ratio) + ", no inverted element)");
    }
  }
}

// An upper bound on the run's step [s]: dt_fixed when set, else the safety
// factor times the element bound, or a mass-scaling target above it.
Real step_upper_bound(const RunConfig& c, Real element_dt) {
  const SolverSettings& s = c.solver;
  if (s.dt_fixed > 0) return s.dt_fixed;
  Real dt = s.dt_safety * element_dt;
  if (s.mass_scaling.kind != MassScalingKind::none) dt = std::max(dt, s.mass_scaling.dt_target);
  return std::max(dt, s.mass_scaling_dt);
}

}  // namespace

void check_run_limits(const RunConfig& c) {
  const Real element_dt = check_materials(c);
  check_cell(c);
  check_element_sizes(c);
  check_grain_meshes(c);
  if (!std::isfinite(element_dt)) return;  // no grain material (documenting)
  const Real dt_hi = step_upper_bound(c, element_dt);
  const Real steps = c.solver.t_end / dt_hi;
  if (!(steps <= max_run_steps))
    throw ConfigError("/solver/t_end = " + format_number(c.solver.t_end) + ": needs at least " + format_number(steps) +
                      " steps (the step is at most " + format_number(dt_hi) + " s); allowed: at most " +
                      format_number(max_run_steps) + " steps (2^53, the step times' precision) [s]");
}

}  // namespace granfem::config
