// Any simple polygon outline meshed into quads or triangles by Gmsh's C++ API
// (Debian libgmsh-dev). This is how granfem shows the paper's claim that the
// explicit FEM can "analyze any particle shape" (Kabir & Lovell 2008, abstract).
//
// Gmsh keeps global state. Every call initialises Gmsh, builds one model,
// meshes it, copies the mesh out and finalises Gmsh again, under one mutex:
// calls from several threads are serialised and no Gmsh state survives a
// call. Gmsh's terminal output is switched off.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/mesh/grain_mesh.hpp"

namespace granfem {

using Outline = std::vector<std::array<Real, 2>>;  // polygon corners [m]

// Signed area of a polygon [m^2] (positive when counter-clockwise).
Real outline_signed_area(const Outline& poly);

// Throws SceneError (naming `who`) unless the polygon has >= 3 distinct
// corners, non-zero area and no two non-adjacent edges that touch or cross.
void check_simple_polygon(const Outline& poly, const std::string& who);

// The polygon made counter-clockwise, scaled to the area [m^2] and moved so
// its centroid is at the origin. [in] a simple polygon.
Outline normalise_outline(const Outline& poly, Real area);

// Meshes a simple polygon (corners in metres, counter-clockwise, as from
// normalise_outline) at the target element size h [m] > 0. quads = true:
// all-quad mesh (Gmsh Frontal-Delaunay for quads + Blossom full-quad
// recombination); false: triangles. The polygon's corners are mesh nodes, so
// the mesh area equals the polygon area. Elements come out counter-clockwise.
// Throws SceneError naming `who` when Gmsh fails or returns no elements.
GrainMesh mesh_outline(const Outline& poly, Real h, bool quads, const std::string& who);

}  // namespace granfem
