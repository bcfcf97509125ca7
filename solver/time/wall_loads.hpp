// The load each wall carries: the force the grains exert on it, resolved
// along the wall's normal and tangent, and as stresses (divided by the wall's
// length and the model's thickness). For a rigid wall it is the opposite of
// the summed contact forces the wall exerts on the grains (its line and its
// asperities, ContactSystem::wall_resultants); for a deformable wall strip it
// is the reaction at the strip's prescribed face (PrescribedVelocities), which
// equals the grains' load on the strip up to the strip's own inertia.
//
// Signs, the same for every wall: with n the wall's unit normal into the
// domain and t = (-ny, nx) its tangent (model.hpp), G the force the wall
// exerts on the grains,
//   sigma = G . n / (L b) > 0 when the grains press on the wall (compression),
//   tau   = G . t / (L b).
// In a Couette cell (bottom at rest, normal +y, t = -x; top moving +x, normal
// -y, t = +x) both walls' tau are positive, and the steady momentum balance
// across the gap makes them equal; tau / sigma is the effective friction
// coefficient of the layer.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

struct WallLoad {
  std::string name;         // the wall's name ("bottom", "top", "left", "right")
  bool deformable = false;  // a meshed wall strip (reaction at its prescribed face)
  Real fn = 0, ft = 0;      // G . n, G . t per unit thickness [N/m]
  Real sigma = 0, tau = 0;  // fn / L, ft / L [Pa]; NaN when the length is not set
  Real length = 0;          // L [m]
};

// G (per the model's thickness b, [N]) resolved on wall normal (nx, ny).
// [in] gx, gy: force the wall exerts on the grains; thickness b [m]; length L [m].
inline WallLoad resolve_wall_load(const std::string& name, bool deformable, Real gx, Real gy, Real nx, Real ny,
                                  Real thickness, Real length) {
  WallLoad w;
  w.name = name;
  w.deformable = deformable;
  w.length = length;
  w.fn = (gx * nx + gy * ny) / thickness;
  w.ft = (gx * -ny + gy * nx) / thickness;
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  w.sigma = length > 0 ? w.fn / length : nan;
  w.tau = length > 0 ? w.ft / length : nan;
  return w;
}

}  // namespace granfem
