// Node-to-segment geometry: the closest-point projection of a slave node onto
// a master boundary segment and its signed gap (Wriggers, Computational
// Contact Mechanics, 2nd ed., sec. 4.1: normal gap g_N = (x_s - x_1) . n).
//
// For a projection inside the segment the gradient of the gap with respect to
// (x_s, x_a, x_b) is (n, -(1 - xi) n, -xi n) exactly (translation and rotation
// invariance of the point-line distance), so penalty forces distributed with
// these weights are conservative and carry no net force or moment.
#pragma once
#include <cmath>

#include "solver/core/types.hpp"

namespace granfem {

struct SegmentProjection {
  Real xi = 0;          // parametric position of the projection, 0 at a, 1 at b [-]
  Real gap = 0;         // signed normal distance, > 0 outside the master body [m]
  Real nx = 0, ny = 0;  // outward unit normal of the segment [-]
  Real tx = 0, ty = 0;  // unit tangent a -> b [-]
  Real length = 0;      // current segment length [m]
};

// [in] slave node (xs, ys), segment ends a, b [m], body to the LEFT of a -> b.
// Precondition: a != b (a degenerate segment gives length 0 and xi = 0).
inline SegmentProjection project_on_segment(Real xs, Real ys, Real xa, Real ya, Real xb, Real yb) {
  SegmentProjection p;
  const Real dx = xb - xa, dy = yb - ya;
  p.length = std::sqrt(dx * dx + dy * dy);
  if (p.length <= 0) return p;
  const Real inv = 1 / p.length;
  p.tx = dx * inv;
  p.ty = dy * inv;
  // Outward normal = right-hand perpendicular of the tangent (body on the left).
  p.nx = p.ty;
  p.ny = -p.tx;
  const Real rx = xs - xa, ry = ys - ya;
  p.xi = (rx * p.tx + ry * p.ty) * inv;
  p.gap = rx * p.nx + ry * p.ny;
  return p;
}

// Unsigned distance from a point to the segment with the projection clamped
// to [0, 1] [m] (the broad phase's exact filter).
inline Real distance_to_segment(Real xs, Real ys, Real xa, Real ya, Real xb, Real yb) {
  const Real dx = xb - xa, dy = yb - ya;
  const Real l2 = dx * dx + dy * dy;
  Real xi = l2 > 0 ? ((xs - xa) * dx + (ys - ya) * dy) / l2 : 0;
  xi = xi < 0 ? 0 : (xi > 1 ? 1 : xi);
  const Real ex = xs - (xa + xi * dx), ey = ys - (ya + xi * dy);
  return std::sqrt(ex * ex + ey * ey);
}

// Nearest periodic image of a difference dx [m] for period L [m]: two
// branches instead of std::round (a library call in the per-node loops).
// Exact for |dx| < 1.5 L, which holds because the solver wraps bodies whose
// centroid leaves the cell; larger differences fall back to std::round.
inline Real nearest_image(Real dx, Real period) {
  const Real half = 0.5 * period;
  if (dx > half)
    dx -= period;
  else if (dx < -half)
    dx += period;
  if (dx > half || dx < -half) dx -= period * std::round(dx / period);
  return dx;
}

// Unit outward normal of segment p -> q (body on the left) [-].
inline void segment_normal(Real xp, Real yp, Real xq, Real yq, Real& nx, Real& ny) {
  const Real dx = xq - xp, dy = yq - yp;
  const Real l = std::sqrt(dx * dx + dy * dy);
  nx = l > 0 ? dy / l : 0;
  ny = l > 0 ? -dx / l : 0;
}

// FORMER contact direction, no longer used by the contact system: pushing
// along it while booking the energy of the straight-segment gap is not
// conservative (smooth_segment.hpp explains; tests/unit/test_smooth_segment.cpp
// reproduces the defect with it). Kept for that reproduction.
// Smoothed contact normal at xi on segment a -> b: the segment's vertex
// normals (each the normalised sum of the two adjacent segment normals)
// interpolated linearly and normalised (averaged nodal normals, Wriggers,
// Computational Contact Mechanics, sec. 9.1). It removes the faceting tilt of
// a node meeting a vertex (half the corner angle, 11 degrees on a 16-sided
// disk) that would otherwise spin and deflect bodies in a head-on impact.
// [in] n_prev, n_seg, n_next: unit normals of the previous, this and the next
// segment; xi in [0, 1]. [out] (nx, ny).
// A vertex whose normals turn by more than sharp_corner_cos (30 degrees) is a
// real corner (rectangle, triangle, diamond grains): it keeps the segment's
// own normal there, since averaging would tilt the contact force by up to
// half the corner angle on a flat face.
constexpr Real sharp_corner_cos = 0.8660254037844386;  // cos(30 deg)
inline void smoothed_normal(Real npx, Real npy, Real nsx, Real nsy, Real nnx, Real nny, Real xi, Real& nx, Real& ny) {
  if (npx * nsx + npy * nsy < sharp_corner_cos) {
    npx = nsx;
    npy = nsy;
  }
  if (nnx * nsx + nny * nsy < sharp_corner_cos) {
    nnx = nsx;
    nny = nsy;
  }
  Real ax = npx + nsx, ay = npy + nsy, bx = nsx + nnx, by = nsy + nny;
  const Real la = std::sqrt(ax * ax + ay * ay), lb = std::sqrt(bx * bx + by * by);
  if (la > 0) {
    ax /= la;
    ay /= la;
  } else {
    ax = nsx;
    ay = nsy;
  }
  if (lb > 0) {
    bx /= lb;
    by /= lb;
  } else {
    bx = nsx;
    by = nsy;
  }
  nx = (1 - xi) * ax + xi * bx;
  ny = (1 - xi) * ay + xi * by;
  const Real l = std::sqrt(nx * nx + ny * ny);
  if (l > 0) {
    nx /= l;
    ny /= l;
  } else {
    nx = nsx;
    ny = nsy;
  }
}

}  // namespace granfem
