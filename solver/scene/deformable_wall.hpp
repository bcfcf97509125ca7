// Deformable (meshed) walls: an elastic strip behind a top or bottom wall
// line, met by the grains through the ordinary body-to-body contact (the
// solver-level check is tests/verification/test_deformable_wall.cpp).
//
// Geometry. The strip is a structured rectangle of quads (or tri3 pairs)
// x in [0, L], bottom wall: y in [-t, 0], top wall: y in [gap, gap + t]. Its
// inner face (y = 0, resp. y = gap, exactly) is the wall surface the grains
// meet; its outer face nodes carry the wall's prescribed velocity (vx, vy) for
// the whole run (PrescribedVelocity, both components). Every strip node starts
// at (vx, vy): at t = 0 the strip translates rigidly, as the rigid wall it
// replaces does (no start-up stress wave).
//
// The seam of a periodic cell (x periodic, period L). The strip is exactly
// one period long and NOT connected across the seam: a cut at x = 0 = L. The
// solver's whole-body wrap (explicit_solver.cpp, wrap_periodic) shifts the
// strip by -L once its mass centroid passes x_max (a strip moving at U
// translates by U t, so this happens at U t = L / 2 and then every L): a
// rigid shift leaves every element's deformation gradient unchanged and the
// strip always covers one whole period. Contact takes the nearest periodic
// image of a grain node relative to each strip segment (broad_phase_grid.cpp),
// so a grain over the cut meets the segments on both sides of it; the strip
// does not contact itself (same body), so the two end faces never touch.
// What a grain crossing the cut sees is measured in
// tests/verification/test_deformable_wall.cpp (DeformableWallSeam.*): the cut
// is a free edge of the strip (locally softer than the continuous strip) and
// the two end corners sit at the same point of the period.
//
// Rough deformable walls (roughness R > 0): the half-disk asperities of
// rough_wall.hpp (same layout, same definition of R), centred on the wall
// line, are part of the strip: the outline (strip rectangle plus the
// polygonised half-disks, chords about one element long) is meshed by Gmsh
// (outline_mesh.hpp) at the element size; elements_through is then unused
// (Gmsh sets the elements through the thickness from the size). The mesh
// must meet the scene's mesh-quality limits.
//
// Closed cells (periodic_x = false): the strip spans [0, L] between the rigid
// side walls (whose lines pass through its end faces) and must not move
// along x (it would run into a side wall): vx != 0 is refused.
#pragma once
#include <string>

#include "solver/core/types.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/model/model.hpp"
#include "solver/scene/rough_wall.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {

// The resolved geometry of one strip (defaults filled in).
struct DeformableWallLayout {
  Real y0 = 0;                 // lower face [m] (bottom: -t; top: gap)
  Real thickness = 0;          // t [m]
  Real length = 0;             // along x [m] (the cell length)
  Index nx = 0, ny = 0;        // elements along x, through the thickness
  Index material = 0;          // index into Model::materials
  bool outer_is_lower = true;  // bottom wall: the lower face is the outer (prescribed) one
  Real element_size = 0;       // target element size along the wall [m]
  Real wall_y = 0;             // the wall line [m]
  RoughWallLayout rough;       // asperities (asperity_radius 0: smooth, a structured strip)
};

// Resolves the defaults and checks the spec (roughness: rough_wall.hpp's
// layout, refusals as there). [in] w: kind must be
// deformable; name "bottom" or "top" (side walls are refused); wall_y: the
// wall line [m] (bottom 0, top gap); length L > 0 [m]; periodic_x; grain
// diameter d [m] (default thickness d / 2); default element size [m] (used
// when w.element_size = 0); default material (used when w.material = -1);
// n_materials; limits (the strip's aspect ratio must meet max_aspect_ratio).
// Throws SceneError naming the wall and the setting.
DeformableWallLayout layout_deformable_wall(const WallSpec& w, const std::string& name, Real wall_y, Real length,
                                            bool periodic_x, Real grain_diameter, Real default_element_size,
                                            Index default_material, Index n_materials, const MeshQualityLimits& limits);

// Appends the strip as a new body (group w.group, shape "deformable_wall"),
// its elements in the block of (w.element, material) with zeroed stress
// arrays, the outer face's PrescribedVelocity entries, and every strip node's
// initial velocity (vx, vy). Returns the report entry (body id and counts).
// A rough strip's Gmsh mesh is checked against `limits` (SceneError naming
// the wall otherwise).
SceneReport::DeformableWall add_deformable_wall(Model& model, const WallSpec& w, const std::string& name,
                                                const DeformableWallLayout& layout, const MeshQualityLimits& limits);

// Mean boundary segment length of a grain mesh [m]: the default element size
// along a deformable wall (a strip element as long as a grain's boundary
// segment keeps the contact's segment lengths, and so its penalty, alike).
Real mean_boundary_segment(const GrainMesh& mesh);

}  // namespace granfem
