// Quality measures of a grain mesh and the check that refuses a bad one.
//
// Measures, per element (straight-edged quads or triangles):
//   corner Jacobian  cross product of the two edges leaving each corner,
//                    e_next x e_prev [m^2]; for a bilinear quad it is the
//                    Jacobian determinant at that corner times 4 (reference
//                    square [-1, 1]^2: dx/dxi = edge / 2; the bilinear
//                    isoparametric quad of Hughes, The Finite Element
//                    Method, ch. 3), so "> 0 at every corner" is exactly the
//                    condition for an invertible (convex, counter-clockwise)
//                    element.
//   minimum angle    smallest interior corner angle [deg]
//   aspect ratio     longest edge / shortest edge [-] (1 for a square or an
//                    equilateral triangle)
//   Courant length   the element's own length l_e in the explicit step's
//                    Courant condition dt_e = l_e / c_d (c_d the plane
//                    dilatational wave speed): area / longest diagonal for a
//                    quad, area / longest edge x 2 (the smallest altitude) for
//                    a triangle (the characteristic lengths of explicit codes,
//                    e.g. Hallquist, LS-DYNA Theory Manual, 2D solids and
//                    shells). Its minimum over the mesh sets the mesh's step;
//                    relative to the mean element's side sqrt(area / n) it
//                    measures how far one element drags the step below what
//                    the element count would allow.
// The explicit stable step scales with the smallest element dimension, and
// one-point quads with angles near 0 or 180 deg hourglass easily, so a mesh
// is refused before the solver ever sees it.
#pragma once
#include <string>

#include "solver/core/types.hpp"
#include "solver/mesh/grain_mesh.hpp"

namespace granfem {

// Limits a generated grain mesh must meet (defaults suit explicit dynamics;
// every generator of solver/scene meets them, see test_mesh_quality).
struct MeshQualityLimits {
  Real min_angle_deg = 15;    // smallest allowed interior angle [deg]
  Real max_angle_deg = 165;   // largest allowed interior angle [deg]
  Real max_aspect_ratio = 8;  // largest allowed longest/shortest edge [-]
  // Smallest allowed Courant length / mean element side sqrt(area / n) [-]:
  // no element's own step below this fraction of the mean element's. The
  // O-grid disk has 0.56 (its rim quads), an equal-count Gmsh quad mesh of
  // the bench's outlines 0.3-0.5; 0.2 refuses a sliver.
  Real min_courant_length_rel = 0.2;
};

// Worst values over a mesh, and where they occur.
struct MeshQuality {
  Real min_jacobian_rel = 0;  // min corner Jacobian / (mean element area) [-]; must be > 0
  Index min_jacobian_element = -1;
  Real min_angle_deg = 180;  // [deg]
  Index min_angle_element = -1;
  Real max_angle_deg = 0;  // [deg]
  Index max_angle_element = -1;
  Real max_aspect_ratio = 1;  // [-]
  Index max_aspect_element = -1;
  Real min_courant_length = 0;      // smallest element Courant length [m]
  Real min_courant_length_rel = 0;  // that / sqrt(mesh area / elements) [-]
  Index min_courant_element = -1;
};

// Element e's Courant length [m] (see above).
Real element_courant_length(const GrainMesh& mesh, Index e);

// The Courant step of the mesh's worst element [s]: min l_e / c_d, for the
// dilatational wave speed c_d [m/s] of its material and plane mode.
inline Real courant_step(const MeshQuality& q, Real wave_speed) { return q.min_courant_length / wave_speed; }

// [in] mesh with at least one element. [out] the worst measures.
MeshQuality measure_mesh_quality(const GrainMesh& mesh);

// Throws SceneError naming `who` (e.g. "grain kind 2 (outline)"), the measure,
// its value, the limit and the element when the mesh fails any limit;
// returns the measures otherwise.
MeshQuality check_mesh_quality(const GrainMesh& mesh, const MeshQualityLimits& limits, const std::string& who);

}  // namespace granfem
