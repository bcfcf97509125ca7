// Layout of a rough wall's half-disk asperities (definition in rough_wall.hpp).
#include "solver/scene/rough_wall.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "solver/core/errors.hpp"

namespace granfem {

RoughWallLayout layout_rough_wall(Real roughness, Real grain_diameter, Real asperity_radius, Real length,
                                  bool periodic_x, const std::string& who, bool touching) {
  if (!(roughness >= 0 && roughness <= 1)) {
    std::ostringstream m;
    m << who << ": roughness R = " << roughness << " outside [0, 1]";
    throw SceneError(m.str());
  }
  if (!(asperity_radius >= 0)) throw SceneError(who + ": asperity radius must be >= 0 [m]");
  if (touching && roughness != 0) {
    std::ostringstream m;
    m << who << ": touching asperities have no clear gap: roughness must be 0 (it is " << roughness << ")";
    throw SceneError(m.str());
  }
  RoughWallLayout layout;
  if (roughness == 0 && !touching) return layout;  // smooth by convention
  const Real d = grain_diameter;
  const Real ra = asperity_radius > 0 ? asperity_radius : d / 2;
  const Real pitch = 2 * ra + roughness * d;  // s = R d between asperity edges (touching: 0)
  if (pitch > length) {
    std::ostringstream m;
    m << who << ": asperity pitch " << pitch << " m (2 r_a + R d) exceeds the cell length " << length << " m";
    throw SceneError(m.str());
  }
  layout.asperity_radius = ra;
  if (periodic_x) {
    // The row must tile the period: round the count, stretch the pitch.
    // Touching: never fewer than fit, so the stretched pitch never overlaps.
    const long fit = touching ? static_cast<long>(std::floor(length / pitch)) : std::lround(length / pitch);
    const int n = std::max(1, static_cast<int>(fit));
    layout.pitch = length / n;
    for (int k = 0; k < n; ++k) layout.centres_x.push_back((k + 0.5) * layout.pitch);
  } else {
    const int n = std::max(1, static_cast<int>(std::floor(length / pitch)));
    layout.pitch = pitch;
    const Real x0 = (length - (n - 1) * pitch) / 2;
    for (int k = 0; k < n; ++k) layout.centres_x.push_back(x0 + k * pitch);
  }
  layout.roughness = (layout.pitch - 2 * ra) / d;
  return layout;
}

void apply_rough_wall(const RoughWallLayout& layout, Real wall_y, RigidWall& wall) {
  wall.asperity_radius = layout.asperity_radius;
  wall.asperity_s.clear();
  const Real tx = -wall.ny, ty = wall.nx;  // tangent t = (-ny, nx) (model.hpp)
  for (Real x : layout.centres_x) wall.asperity_s.push_back((x - wall.px) * tx + (wall_y - wall.py) * ty);
}

}  // namespace granfem
