// build_scene: from a SceneSpec to a Model: grain meshes per kind (checked),
// walls (smooth or rough), the packing, the grains as bodies, initial
// velocities, and the SceneReport. See scene_spec.hpp for the geometry.
#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/scene/deformable_wall.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/initial_velocity.hpp"
#include "solver/scene/packing.hpp"
#include "solver/scene/random_stream.hpp"
#include "solver/scene/rough_wall.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {

namespace {

// Densest packing of equal disks in the plane, pi / (2 sqrt 3) (Thue 1910;
// Fejes Toth 1940): no cell holds disks above this solid fraction.
constexpr Real densest_disk_packing = 0.90689968211710892;

void validate(const SceneSpec& spec) {
  const CellSpec& c = spec.cell;
  if (!(c.length > 0) || !std::isfinite(c.length))
    throw SceneError("scene: cell length must be > 0 [m], got " + format_number(c.length));
  if (!(c.gap > 0) || !std::isfinite(c.gap))
    throw SceneError("scene: cell gap must be > 0 [m], got " + format_number(c.gap));
  if (!(spec.grain_area > 0) || !std::isfinite(spec.grain_area))
    throw SceneError("scene: grain area must be > 0 [m^2], got " + format_number(spec.grain_area));
  if (spec.grains.empty()) throw SceneError("scene: no grain kinds");
  if (spec.materials.empty()) throw SceneError("scene: no materials");
  if (!(spec.thickness > 0)) throw SceneError("scene: thickness must be > 0 [m]");
  const Index n_groups = static_cast<Index>(spec.group_names.size());
  for (std::size_t k = 0; k < spec.grains.size(); ++k) {
    const GrainKindSpec& g = spec.grains[k];
    const std::string who = "scene: grain kind " + std::to_string(k) + " (" + grain_shape_name(g.shape) + ")";
    if (!(g.weight > 0)) throw SceneError(who + ": weight must be > 0, got " + format_number(g.weight));
    if (g.material < 0 || g.material >= static_cast<Index>(spec.materials.size()))
      throw SceneError(who + ": material " + std::to_string(g.material) + " not in the " +
                       std::to_string(spec.materials.size()) + " materials");
    if (g.group < 0 || g.group >= n_groups)
      throw SceneError(who + ": group " + std::to_string(g.group) + " not in the " + std::to_string(n_groups) +
                       " contact groups");
  }
  for (const auto* w : {&c.bottom, &c.top, &c.left, &c.right})
    if (w->group < 0 || w->group >= n_groups)
      throw SceneError("scene: wall group " + std::to_string(w->group) + " not in the " + std::to_string(n_groups) +
                       " contact groups");
  for (const auto* w : {&c.left, &c.right})
    if (w->kind != WallKind::rigid)
      throw SceneError(
          "scene: side walls (left, right) must be rigid; only the top and bottom walls may be "
          "deformable");
  if (spec.packing.count < 0) throw SceneError("scene: packing count must be >= 0");
  if (spec.packing.min_gap < 0) throw SceneError("scene: packing min_gap must be >= 0 [m]");
  if (spec.packing.max_attempts < 1) throw SceneError("scene: packing max_attempts must be >= 1");
}

// Grain counts per kind from the weights by the largest-remainder method
// (deterministic; ties to the lower kind index).
std::vector<Index> counts_per_kind(const std::vector<GrainKindSpec>& kinds, Index total) {
  Real wsum = 0;
  for (const auto& k : kinds) wsum += k.weight;
  std::vector<Index> n(kinds.size());
  std::vector<std::pair<Real, std::size_t>> rest;
  Index assigned = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const Real exact = total * kinds[k].weight / wsum;
    n[k] = static_cast<Index>(std::floor(exact));
    assigned += n[k];
    rest.push_back({exact - n[k], k});
  }
  std::stable_sort(rest.begin(), rest.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; assigned < total; ++i, ++assigned) n[rest[i % rest.size()].second]++;
  return n;
}

RigidWall make_wall(const std::string& name, Real px, Real py, Real nx, Real ny, const WallSpec& w) {
  RigidWall wall;
  wall.name = name;
  wall.px = px;
  wall.py = py;
  wall.nx = nx;
  wall.ny = ny;
  wall.vx = w.vx;
  wall.vy = w.vy;
  wall.group = w.group;
  return wall;
}

// One grain kind's line of the report: its mesh and its Courant step with
// its material's plane dilatational wave speed (mesh_quality.hpp).
SceneReport::GrainKindMesh grain_kind_mesh(const SceneSpec& spec, const GrainKindSpec& kind, const GrainMesh& mesh,
                                           const MeshQuality& q) {
  SceneReport::GrainKindMesh g;
  g.shape = grain_shape_name(kind.shape);
  g.element = element_kind_name(kind.element);
  g.elements = mesh.n_elements();
  g.nodes = mesh.n_nodes();
  g.min_courant_length = q.min_courant_length;
  g.min_angle_deg = q.min_angle_deg;
  const Material& mat = spec.materials.at(static_cast<std::size_t>(kind.material));
  g.courant_step = courant_step(q, dilatational_wave_speed(std::get<LinearElastic>(mat), spec.plane));
  return g;
}

// The grains' equal-area diameter [m].
Real equal_area_diameter(const SceneSpec& spec) { return std::sqrt(4 * spec.grain_area / pi); }

// The grain meshes, one per kind, checked before anything else is built,
// with their packing outlines.
struct GrainKinds {
  std::vector<GrainMesh> meshes;
  std::vector<PackingShape> shapes;
  bool all_round = true;
};

GrainKinds mesh_grain_kinds(const SceneSpec& spec, SceneReport& report) {
  GrainKinds g;
  for (std::size_t k = 0; k < spec.grains.size(); ++k) {
    g.meshes.push_back(make_grain_mesh(spec.grains[k], spec.grain_area, static_cast<Index>(k), spec.mesh_quality));
    const MeshQuality q = measure_mesh_quality(g.meshes.back());
    report.min_angle_deg = std::min(report.min_angle_deg, q.min_angle_deg);
    report.max_aspect_ratio = std::max(report.max_aspect_ratio, q.max_aspect_ratio);
    report.grain_kinds.push_back(grain_kind_mesh(spec, spec.grains[k], g.meshes.back(), q));
    PackingShape s;
    s.outline = mesh_boundary_corners(g.meshes.back());
    s.bound_radius = mesh_bounding_radius(g.meshes.back());
    s.round = spec.grains[k].shape == GrainShape::round;
    g.all_round = g.all_round && s.round;
    g.shapes.push_back(std::move(s));
  }
  return g;
}

// Grain count, from the count or the target solid fraction, and the density
// bounds that make a target impossible before any packing starts.
Index grain_count(const SceneSpec& spec, bool all_round) {
  const Real A = spec.grain_area, cell_area = spec.cell.length * spec.cell.gap;
  Index count = spec.packing.count;
  if (count == 0) {
    const Real sf = spec.packing.solid_fraction;
    if (!(sf > 0)) throw SceneError("packing: neither a grain count nor a solid fraction > 0 was given");
    count = static_cast<Index>(std::lround(sf * cell_area / A));
    if (count < 1) throw SceneError("packing: solid fraction " + format_number(sf) + " gives no grain in this cell");
  }
  const Real target_sf = count * A / cell_area;
  if (target_sf >= 1)
    throw SceneError("packing: solid fraction " + format_number(target_sf) + " (" + std::to_string(count) +
                     " grains) cannot be reached: grains would cover the whole cell");
  if (all_round && target_sf > densest_disk_packing)
    throw SceneError("packing: solid fraction " + format_number(target_sf) + " (" + std::to_string(count) +
                     " grains) cannot be reached: above the densest packing of equal disks, "
                     "pi/(2 sqrt 3) = 0.9069");
  return count;
}

// The model's frame: plane, materials, groups, the cell's x extent.
Model empty_model(const SceneSpec& spec) {
  Model model;
  model.plane = spec.plane;
  model.thickness = spec.thickness;
  model.materials = spec.materials;
  model.group_names = spec.group_names;
  model.periodic_x = spec.cell.periodic_x;
  model.x_min = 0;
  model.x_max = spec.cell.length;
  return model;
}

// A deformable wall, laid out before any packing and added as a body after
// the grains, so that grain body ids stay 0 .. count - 1.
struct PendingStrip {
  std::string name;
  const WallSpec* spec;
  DeformableWallLayout layout;
};

// What the walls give the rest of the build: the packing's obstacles (the
// asperities) and the deformable walls still to add.
struct CellWalls {
  PackingRegion region;
  std::vector<PendingStrip> strips;
};

// The report's words for touching asperities, with the achieved pitch over
// the asperity diameter.
std::string touching_note(const WallSpec& w, const RoughWallLayout& l) {
  return w.touching_asperities
             ? "; touching asperities: pitch / (2 r_a) = " + format_number(l.pitch / (2 * l.asperity_radius), 6)
             : std::string();
}

struct WallFigures {
  Real& roughness;
  Real& pitch;
  Real& asperity_radius;
};

// A wall's asperity layout at height y: its figures into the report, its
// asperities into the packing's obstacles.
void take_rough_layout(const RoughWallLayout& l, Real y, CellWalls& walls, WallFigures out) {
  out.roughness = l.roughness;
  out.pitch = l.pitch;
  out.asperity_radius = l.asperity_radius;
  for (Real x : l.centres_x) walls.region.obstacles.push_back({x, y, l.asperity_radius});
}

void lay_out_deformable_wall(const SceneSpec& spec, const std::string& name, const WallSpec& w, Real y,
                             const GrainMesh& first_mesh, CellWalls& walls, WallFigures out, SceneReport& report) {
  const CellSpec& cell = spec.cell;
  const Real d = equal_area_diameter(spec);
  walls.strips.push_back({name, &w,
                          layout_deformable_wall(w, name, y, cell.length, cell.periodic_x, d,
                                                 mean_boundary_segment(first_mesh), spec.grains.front().material,
                                                 static_cast<Index>(spec.materials.size()), spec.mesh_quality)});
  const RoughWallLayout& rough = walls.strips.back().layout.rough;
  take_rough_layout(rough, y, walls, out);
  if (rough.asperity_radius > 0)
    report.notes.push_back(name + " wall (deformable) rough: " + std::to_string(rough.centres_x.size()) +
                           " meshed half-disk asperities of radius " + format_number(rough.asperity_radius) +
                           " m, pitch " + format_number(rough.pitch) +
                           " m, achieved R = " + format_number(rough.roughness) + " (requested " +
                           format_number(w.roughness) + ")" + touching_note(w, rough));
}

void add_rigid_wall(const SceneSpec& spec, const std::string& name, const WallSpec& w, Real y, Real ny, Model& model,
                    CellWalls& walls, WallFigures out, SceneReport& report) {
  const CellSpec& cell = spec.cell;
  const Real d = equal_area_diameter(spec);
  RigidWall wall = make_wall(name, 0, y, 0, ny, w);
  wall.length = cell.length;
  const RoughWallLayout layout = layout_rough_wall(w.roughness, d, w.asperity_radius, cell.length, cell.periodic_x,
                                                   name + " wall", w.touching_asperities);
  apply_rough_wall(layout, y, wall);
  take_rough_layout(layout, y, walls, out);
  if (layout.asperity_radius > 0) {
    report.notes.push_back(name + " wall rough: " + std::to_string(layout.centres_x.size()) +
                           " half-disk asperities of radius " + format_number(layout.asperity_radius) + " m, pitch " +
                           format_number(layout.pitch) + " m, achieved R = " + format_number(layout.roughness) +
                           " (requested " + format_number(w.roughness) +
                           "); R = clear gap between asperities / "
                           "grain diameter (solver/scene/rough_wall.hpp)" +
                           touching_note(w, layout));
  }
  model.walls.push_back(std::move(wall));
}

// Walls: bottom (normal +y) at y = 0, top (normal -y) at y = gap, and the
// side walls of a cell that is not periodic.
CellWalls build_walls(const SceneSpec& spec, const GrainMesh& first_mesh, Model& model, SceneReport& report) {
  const CellSpec& cell = spec.cell;
  CellWalls walls;
  walls.region.length = cell.length;
  walls.region.gap = cell.gap;
  walls.region.periodic_x = cell.periodic_x;
  const auto add = [&](const std::string& name, const WallSpec& w, Real y, Real ny, WallFigures out) {
    if (!w.present) return;
    if (w.kind == WallKind::deformable)
      lay_out_deformable_wall(spec, name, w, y, first_mesh, walls, out, report);
    else
      add_rigid_wall(spec, name, w, y, ny, model, walls, out, report);
  };
  add("bottom", cell.bottom, 0, 1, {report.roughness_bottom, report.pitch_bottom, report.asperity_radius_bottom});
  add("top", cell.top, cell.gap, -1, {report.roughness_top, report.pitch_top, report.asperity_radius_top});
  if (!cell.periodic_x) {
    model.walls.push_back(make_wall("left", 0, 0, 1, 0, cell.left));
    model.walls.push_back(make_wall("right", cell.length, 0, -1, 0, cell.right));
    model.walls[model.walls.size() - 2].length = model.walls.back().length = cell.gap;
  }
  return walls;
}

// Which grain is which kind: counts by weight, order shuffled from the seed.
std::vector<Index> shuffled_kinds(const SceneSpec& spec, Index count) {
  const std::vector<Index> per_kind = counts_per_kind(spec.grains, count);
  std::vector<Index> kinds;
  for (std::size_t k = 0; k < per_kind.size(); ++k) kinds.insert(kinds.end(), per_kind[k], static_cast<Index>(k));
  RandomStream kind_rng(spec.packing.seed, stream_kinds);
  for (std::size_t i = 0; i + 1 < kinds.size(); ++i) std::swap(kinds[i], kinds[i + kind_rng.below(kinds.size() - i)]);
  return kinds;
}

void note_packing(const PackingSpec& spec, const PackingResult& packed, Real min_gap, SceneReport& report) {
  report.packing_method = packed.method;
  if (packed.method == "random_sequential") {
    report.notes.push_back("packing: random sequential addition, " + std::to_string(packed.attempts) +
                           " attempts, clearance " + format_number(min_gap) + " m");
  } else if (packed.method == "grow_and_relax") {
    report.notes.push_back(
        "packing: grow and relax (random sequential addition at half size, then "
        "Monte Carlo shaking and growth to full size, acceptance " +
        format_number(packed.shake_acceptance, 3) + "), clearance " + format_number(min_gap) + " m");
  } else {
    report.notes.push_back("packing: hexagonal lattice of " + std::to_string(packed.lattice_sites) +
                           " bounding-circle sites, random vacancies, " + std::to_string(spec.shake_sweeps) +
                           " Monte Carlo shaking sweeps (acceptance " + format_number(packed.shake_acceptance, 3) +
                           "), clearance " + format_number(min_gap) + " m" +
                           (spec.method == PackingMethod::automatic ? " (random sequential addition jammed first)"
                                                                    : ""));
  }
}

// The grains as bodies, in packing order; returns their body ids and adds
// their area to grain_area. The node arrays are reserved once: growing ten
// vectors of ~1e6 entries by doubling costs more than filling them.
std::vector<Index> add_grains(const SceneSpec& spec, const std::vector<GrainMesh>& meshes,
                              const PackingResult& packed, Model& model, Real& grain_area) {
  std::size_t n_nodes_total = 0;
  for (const PlacedGrain& g : packed.grains) n_nodes_total += meshes[g.kind].x.size();
  Nodes& nodes = model.nodes;
  for (auto* v : {&nodes.x0, &nodes.y0, &nodes.x, &nodes.y, &nodes.vx, &nodes.vy, &nodes.fx, &nodes.fy, &nodes.mass})
    v->reserve(n_nodes_total);
  nodes.body.reserve(n_nodes_total);
  model.bodies.reserve(packed.grains.size());
  std::vector<Index> grain_bodies;
  for (const PlacedGrain& g : packed.grains) {
    const GrainKindSpec& k = spec.grains[g.kind];
    const Index b =
        add_grain(model, meshes[g.kind], g.x, g.y, g.angle, k.element, k.material, k.group, grain_shape_name(k.shape));
    grain_bodies.push_back(b);
    grain_area += model.bodies[b].area0;
  }
  return grain_bodies;
}

void add_deformable_walls(const SceneSpec& spec, const std::vector<PendingStrip>& strips, Model& model,
                          SceneReport& report) {
  for (const PendingStrip& s : strips) {
    report.deformable_walls.push_back(add_deformable_wall(model, *s.spec, s.name, s.layout, spec.mesh_quality));
    const SceneReport::DeformableWall& r = report.deformable_walls.back();
    model.wall_strips.push_back({s.name, r.body, 0, s.layout.outer_is_lower ? 1.0 : -1.0, s.layout.length});
    report.notes.push_back(s.name + " wall deformable: body " + std::to_string(r.body) + ", " +
                           std::to_string(r.elements) + " " + r.element + " elements (" +
                           (s.layout.rough.asperity_radius > 0
                                ? std::string("Gmsh, with the asperities")
                                : std::to_string(s.layout.nx) + " x " + std::to_string(s.layout.ny)) +
                           "), " + std::to_string(r.nodes) + " nodes, " + format_number(r.thickness) +
                           " m thick, outer face at the wall velocity" +
                           (spec.cell.periodic_x ? "; cut at the periodic seam (solver/scene/deformable_wall.hpp)"
                                                 : ""));
  }
}

}  // namespace

Model build_scene(const SceneSpec& spec, SceneReport* report_out) {
  validate(spec);
  SceneReport report;
  const Real cell_area = spec.cell.length * spec.cell.gap;
  const Real d = equal_area_diameter(spec);
  report.grain_diameter = d;
  const GrainKinds kinds = mesh_grain_kinds(spec, report);
  const Index count = grain_count(spec, kinds.all_round);
  Model model = empty_model(spec);
  CellWalls walls = build_walls(spec, kinds.meshes.front(), model, report);
  // Clearance at t = 0: 1 % of a diameter is far above any contact skin's
  // penetration tolerance and far below the room the packing has.
  const Real min_gap = spec.packing.min_gap > 0 ? spec.packing.min_gap : 0.01 * d;
  report.min_gap = min_gap;
  const PackingResult packed = pack_grains(kinds.shapes, shuffled_kinds(spec, count), walls.region, spec.packing, min_gap);
  note_packing(spec.packing, packed, min_gap, report);
  Real grain_area_total = 0;
  const std::vector<Index> grain_bodies = add_grains(spec, kinds.meshes, packed, model, grain_area_total);
  report.moving_grains = apply_initial_velocities(model, grain_bodies, spec.initial, spec.packing.seed);
  add_deformable_walls(spec, walls.strips, model, report);
  report.particles = static_cast<Index>(grain_bodies.size());
  report.elements = model.n_elements();
  report.nodes = model.nodes.n_nodes();
  report.solid_fraction = grain_area_total / cell_area;
  report.notes.push_back("solid fraction " + format_number(report.solid_fraction, 3) +
                         " = grain area / (cell length x gap), asperities not subtracted");
  if (report_out) *report_out = std::move(report);
  return model;
}

}  // namespace granfem
