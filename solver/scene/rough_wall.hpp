// Rough walls: half-disk asperities centred on the wall line, and the
// definition of the roughness R.
//
// Definition. R in [0, 1] is the fraction of a grain's diameter d that fits
// in the gap between neighbouring asperities: the clear gap (edge to edge,
// along the wall line) between neighbouring half-disks is s = R d, so the
// asperity pitch is p = 2 r_a + R d. R = 1: a whole grain fits between two
// asperities; R = 0: the wall is smooth (no asperities at all, by convention,
// as the paper's "zero roughness" cell). This is granfem's wording
// of the roughness of Kabir & Lovell, Tribol. Lett. 29 (2008) 85,
// who take it from Lun & Bent (J. Fluid Mech. 258, 1994) and Lun (Phys.
// Fluids 8, 1996), in the bumpy-wall geometry of Jenkins & Richman (J. Fluid
// Mech. 171, 1986). In Jenkins & Richman's terms the wall's bumpiness angle is
// sin(theta) = (2 r_a + s) / (2 r_a + d) = (2 r_a + R d) / (2 r_a + d),
// i.e. (1 + R) / 2 for asperities of the grain's radius. (The primary papers'
// text was not available to check the exact formula against; the definition
// above is what granfem implements and reports.)
//
// Layout. Asperity radius r_a defaults to the grains' equal-area radius d/2.
// With x periodicity the pitch must tile the cell length: the count is
// n = round(L / p) (at least 1), the pitch becomes L / n and the achieved R =
// (L/n - 2 r_a) / d is reported (it may differ slightly from the request).
// Closed cells keep the requested pitch and centre the row of asperities.
//
// Touching asperities (the bumpy wall of the molecular-dynamics Couette
// literature, pitch = asperity diameter) have no clear gap, s = 0, which the
// definition above would call R = 0, the smooth wall. They are asked for
// explicitly (touching = true, R = 0): pitch 2 r_a; with x periodicity the
// count n = floor(L / (2 r_a)) keeps the pitch L / n >= 2 r_a (never
// overlapping), and the achieved pitch is reported.
#pragma once
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

struct RoughWallLayout {
  Real asperity_radius = 0;     // [m]; 0 = smooth wall
  Real pitch = 0;               // centre-to-centre spacing [m]
  Real roughness = 0;           // achieved R [-]
  std::vector<Real> centres_x;  // asperity centres along x [m], ascending
};

// [in] roughness R in [0, 1]; grain_diameter d > 0 [m]; asperity_radius r_a
// [m] (0 = d/2); length L [m]; periodic_x; touching: pitch 2 r_a (R must be
// 0). Throws SceneError (naming `who`) for R outside [0, 1], touching with
// R > 0, or a pitch longer than the cell.
RoughWallLayout layout_rough_wall(Real roughness, Real grain_diameter, Real asperity_radius, Real length,
                                  bool periodic_x, const std::string& who, bool touching = false);

// Writes the layout into a RigidWall: asperity_radius and the centres' arc
// positions s = (X - P) . t along the wall's tangent t = (-ny, nx).
void apply_rough_wall(const RoughWallLayout& layout, Real wall_y, RigidWall& wall);

}  // namespace granfem
