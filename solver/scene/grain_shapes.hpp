// Grain shapes of a given area besides the disk (Kabir & Lovell 2008, Fig. 3b:
// round, diamond, triangle and rectangle grains of one area), their meshes in
// local coordinates (centroid at the origin), and the one dispatcher from a
// GrainKindSpec to a mesh.
//
// Element counts at refine = 1 (the paper's counts where it states them):
//   diamond    rhombus, 3 x 3 parallelogram quads = 9 (the paper's 9);
//              tri3: each quad split in two = 18
//   triangle   equilateral; tri3: centroid-to-vertex and centroid-to-midpoint
//              split = 6 (the paper's 6-7). Quads: a triangle has no good
//              6-quad mesh (a quad mesh with n_b boundary and n_i interior
//              nodes has n_b/2 + n_i - 1 elements, and every 6-quad topology
//              gives a 30 deg or 180 deg corner or a concave element), so the
//              three centroid kites are split 2 x 2: 12 quads, angles 60-120 deg
//   rectangle  long/short = aspect ratio, structured nx x ny quads at the
//              target element size; tri3: each quad split in two
//   polygon    regular polygon of `sides` sides, meshed by Gmsh (outline_mesh)
//   outline    any simple polygon (scaled to the area), meshed by Gmsh
// refine multiplies the element count by refine^2 for the structured shapes.
// Polygon and outline meshes are aimed at the explicit step: by default the
// round grain's element count (64 refine^2 quads), so their elements have
// the O-grid's mean size (outline_sizing.cpp), outline detail finer than
// half of it on gentle bends dropped (coarsen_outline); an explicit
// element_size or element count overrides it.
#pragma once
#include <array>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {

// Rhombus of the given area [m^2] and acute angle [rad] (long diagonal on
// x), meshed 3 refine x 3 refine. [in] area > 0, acute_angle in (0, pi/2].
GrainMesh mesh_diamond(Real area, Real acute_angle, int refine, bool triangles);

// Equilateral triangle of the given area [m^2] (a vertex on +y).
GrainMesh mesh_triangle(Real area, int refine, bool triangles);

// Rectangle of the given area [m^2], long side on x, long/short = aspect
// (>= 1), elements of about element_size [m] (> 0).
GrainMesh mesh_rectangle(Real area, Real aspect, Real element_size, bool triangles);

// Regular polygon's corners, counter-clockwise, area `area` [m^2], a corner on +x.
std::vector<std::array<Real, 2>> regular_polygon_outline(Real area, int sides);

// Splits every quad into two triangles along alternating diagonals (the
// shorter one), keeping counter-clockwise order.
GrainMesh quads_to_triangles(const GrainMesh& quads);

// Default element count of a polygon or outline grain: the round O-grid's,
// 64 refine^2 quads, or its triangle split, 128 refine^2.
Index default_element_count(int refine, bool triangles);

// Default target element size of a grain of the given area [m]: the
// equal-area diameter / (6 refine), close to the round O-grid's mean size.
Real default_element_size(Real area, int refine);

// The mesh of one grain kind at the scene's grain area [m^2], centroid at the
// origin, elements of the kind's ElementKind; checked against `limits` with
// the kind named ("grain kind <index> (<shape>)") in any SceneError.
GrainMesh make_grain_mesh(const GrainKindSpec& kind, Real area, Index kind_index, const MeshQualityLimits& limits);

// "round", "diamond", ... (Body::shape and the config keyword).
const char* grain_shape_name(GrainShape shape);

}  // namespace granfem
