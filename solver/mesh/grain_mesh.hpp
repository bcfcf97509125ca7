// Meshes of single grains in local coordinates (centroid at the origin), and
// the one function that appends a grain to a Model. Owned by the scene builder.
//
// Mesh generators (each in its own file):
//   mesh_round        solver/mesh/disk_mesh.cpp       O-grid disk, 64 refine^2 quads
//   mesh_diamond ...  solver/scene/grain_shapes.cpp   diamond, triangle, rectangle, regular polygon
//   mesh_outline      solver/mesh/outline_mesh.cpp    any simple polygon, meshed by Gmsh
// Checks: mesh_quality.hpp. Appending to a Model: add_grain (grain_mesh.cpp).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/model/element_block.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// A single grain's mesh, centroid at the origin [m]. All elements are of one
// node count (4 for quads, 3 for triangles), counter-clockwise.
struct GrainMesh {
  std::vector<Real> x, y;     // node coordinates [m]
  std::vector<Index> conn;    // nodes_per_element node ids per element, counter-clockwise
  int nodes_per_element = 4;  // 4 (quads) or 3 (triangles)
  Index n_elements() const { return static_cast<Index>(conn.size()) / nodes_per_element; }
  Index n_nodes() const { return static_cast<Index>(x.size()); }
};

// Disk of the given area as an O-grid: a central square block plus four
// curved blocks, 64 * refine^2 quads (the paper's 64 at refine = 1).
// The boundary nodes lie on the circle of radius round_outer_radius(area,
// 16 refine) so that the mesh's (polygonal) area equals `area` exactly.
// [in] area > 0 [m^2]; refine in [1, 64]. Throws SceneError otherwise.
GrainMesh mesh_round(Real area, int refine = 1);

// Radius [m] of the regular polygon with n_boundary corners whose area is
// `area` [m^2] (the outer radius mesh_round uses).
Real round_outer_radius(Real area, int n_boundary);

// Sum of the signed element areas [m^2] (positive for counter-clockwise
// elements): the mesh's area, exact for straight-edged elements.
Real mesh_area(const GrainMesh& mesh);

// Area-weighted centroid of the mesh [m] ([out] cx, cy).
void mesh_centroid(const GrainMesh& mesh, Real& cx, Real& cy);

// Largest distance of a node from the origin [m] (bounding-circle radius when
// the centroid is at the origin, as for every generator here).
Real mesh_bounding_radius(const GrainMesh& mesh);

// The mesh's outer boundary as a closed loop of node ids, counter-clockwise
// (the boundary edges, used by exactly one element, chained in element
// order). Throws SceneError when the boundary is not one simple loop (a hole
// or a node shared by two boundary loops).
std::vector<Index> mesh_boundary_loop(const GrainMesh& mesh);

// The boundary loop's corners: collinear boundary nodes dropped [m].
std::vector<std::array<Real, 2>> mesh_boundary_corners(const GrainMesh& mesh);

// Appends the grain (rotated by `angle` [rad], centroid at (cx, cy) [m]) as a
// new body: its nodes, its elements in the block of (element kind, material)
// (created when missing), and the Body record (node and element ranges, group,
// shape, area0 = mesh_area). Returns the body id. Masses are not set here: the
// solver assembles lumped masses from the elements. The block's stress arrays
// are extended with zeros for the new elements.
// [in] mesh.nodes_per_element must equal nodes_per_element(kind), else SceneError.
// [in] material: index into model.materials (>= 0; may be added to the model
//      later, the solver checks it); group: index into model.group_names (must exist).
Index add_grain(Model& model, const GrainMesh& mesh, Real cx, Real cy, Real angle, ElementKind kind, Index material,
                Index group, const std::string& shape);

}  // namespace granfem
