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
// all-quad mesh (Gmsh Frontal-Delaunay triangles + Blossom recombination, one
// quad per two triangles, on a boundary of an even segment count); false:
// triangles. Each outline edge is split into round(length / h) equal
// segments. Where Blossom leaves triangles (seen at sharp corners), Blossom
// full-quad recombination at 2 h (each element split in four). The polygon's corners are
// mesh nodes, so the mesh area equals the polygon area. Elements come out
// counter-clockwise. Throws SceneError naming `who` when Gmsh fails, returns
// no elements or leaves triangles in a quad mesh.
GrainMesh mesh_outline(const Outline& poly, Real h, bool quads, const std::string& who);

// The outline (counter-clockwise, centroid at the origin) with the corners
// finer than element size h dropped where the outline bends by < 40 deg and
// an adjacent edge is < h / 2 (a sampled curve's points), scaled back to its
// area: the mesh follows it to the element size, as the round O-grid's
// polygon follows its circle. Unchanged when no corner qualifies.
Outline coarsen_outline(const Outline& poly, Real h);

// The mesh_outline mesh of coarsen_outline(poly, h) with about `target` (>= 1)
// elements, the explicit step's choice (outline_sizing.cpp): the size is
// iterated, h <- h sqrt(n / target), from the equal-area element size, and
// the mesh closest to the target count is kept. Its area is the outline's.
GrainMesh mesh_outline_for_count(const Outline& poly, Index target, bool quads, const std::string& who);

// The size mesh_outline_for_count settled on for its mesh [m] (the mean
// element's equal-area square side, sqrt(area / elements)).
Real mesh_mean_element_size(const GrainMesh& mesh);

}  // namespace granfem
