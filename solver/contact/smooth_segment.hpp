// Smooth (C1) master surface for node-to-segment contact: each boundary
// segment a -> b is replaced by a cubic through the four nodes prev, a, b,
// next, the average of the uniform Catmull-Rom (interpolating) and the
// uniform cubic B-spline (approximating) pieces on the same control points
// (smooth contact surfaces: Wriggers, Computational Contact Mechanics, 2nd
// ed., ch. 9; El-Abbasi, Meguid & Czekanski, IJNME 50 (2001) 953-967 for the
// Catmull-Rom/Overhauser piece; Padmanabhan & Laursen, FE Anal. Des. 37
// (2001) 173-198 for the framework):
//
//   c(t) = sum_j N_j(t) P_j,  P_0 = prev node, P_1 = a, P_2 = b, P_3 = next node,
//   N_0 = (1-t)^2 (1-4t) / 12,        N_1 = 5/6 - 7t^2/4 + t^3,
//   N_2 = 1/12 + t/2 + 5t^2/4 - t^3,  N_3 = t^2 (4t-3) / 12,   sum_j N_j = 1.
//
// Both parent families are C1 on this control structure with the same end
// tangent (P_2 - P_0)/2, so the average is C1 too. Why the average: with
// linear precision c - chord = N_0 d_0 + N_3 d_3 (d the second differences
// P_0 - 2P_1 + P_2, P_1 - 2P_2 + P_3, pointing into a convex body), and the
// area between chord and curve is proportional to int_0^1 (N_0 + N_3) dt,
// -1/12 for Catmull-Rom (it bulges out to the circumscribed circle: a 16-gon
// grain would grow by 2.6 % in area, 1.3 % in radius) and +1/12 for the
// B-spline (it shrinks as much); the average encloses the mesh's own area to
// first order (inside by |d|/12 at the vertices, outside by (|d_0|+|d_3|)/48
// mid-segment, 0.05 and 0.02 mm on a 64-quad grain), so the grains keep the
// size their mesh has.
//
// Why a smooth surface (the energy defect of the averaged-normal law): the
// former law pushed along the interpolated vertex normal but booked the
// energy k g^2 / 2 of the distance g to the straight segment; the force then
// has a tangential part k g (n_smooth - n_seg) that does work while a node
// slides at constant g, so a frictionless sliding contact created or
// destroyed energy (the oblique spinning impact's 13 % balance error,
// bench/results/stability.md). Here the gap is the exact signed distance to a
// C1 curve, g = (x_s - c(t*)) . n(t*) at the closest point t*, and the force
// is its exact gradient:
//   dg/dx_s = n(t*),  dg/dP_j = -N_j(t*) n(t*)
// (envelope theorem: (x_s - c) . c'(t*) = 0 at the closest point, so the
// t-derivative drops out). The penalty energy k g^2 / 2 is then a potential:
// the work of the contact forces equals its change (up to the Newton
// tolerance), across vertices and master-segment switches, because the curve
// pieces meet with a common tangent and the closest point moves continuously
// from one piece to the next. The normal is continuous too, which keeps what
// the averaged normal was introduced for: no faceting kick at the vertices of
// a 16-sided disk in a head-on impact. (The alternative, keeping the smoothed
// normal and booking the energy as the integral of the force, would balance
// the ledger but leave the force non-conservative: a closed sliding path
// would still pump energy, only into a "stored" term that never returns.)
//
// sum_j N_j = 1 and x_s - c(t*) parallel to n give zero net force and zero
// net moment of the force pair on (slave, master).
//
// Sharp corners (rectangle, triangle, diamond grains; a meshed wall strip):
// at a vertex flagged sharp the neighbour is replaced by the straight
// extrapolation 2 P_1 - P_2 (resp. 2 P_2 - P_1), so d = 0 there: the curve
// passes through the corner node and, with both ends sharp, is the straight
// segment with the linear parametrisation, so polygonal grains keep their
// flat faces. The flag is fixed from the reference geometry (a vertex that
// turns by more than 30 degrees), so the surface never switches during a run.
#pragma once
#include <cmath>

#include "solver/core/types.hpp"

namespace granfem {

// Weights N_0..N_3 at t [-] (see above). [out] w[4].
inline void smooth_segment_weights(Real t, Real w[4]) {
  const Real t2 = t * t, t3 = t2 * t;
  w[0] = (1 - 6 * t + 9 * t2 - 4 * t3) / 12;
  w[1] = 5.0 / 6.0 - 1.75 * t2 + t3;
  w[2] = 1.0 / 12.0 + 0.5 * t + 1.25 * t2 - t3;
  w[3] = (4 * t3 - 3 * t2) / 12;
}

// Largest |N_0| = |N_3| on [0, 1] (at t = 0 and 1): 1/12 [-]. The curve
// departs from the chord by at most (1/12)(|d_0| + |d_3|).
constexpr Real smooth_segment_bulge_weight = 1.0 / 12.0;
// Largest sum_j |N_j| on [0, 1] (at t = 1/2: 1 + 1/12): a curve point moves
// at most 13/12 x the largest motion of its four nodes [-].
constexpr Real smooth_segment_motion_weight = 13.0 / 12.0;

struct CurveProjection {
  Real t = 0;                // curve parameter of the closest point, 0 at a, 1 at b [-]
  Real gap = 0;              // signed distance, > 0 outside the master body [m]
  Real cx = 0, cy = 0;       // closest point on the curve [m]
  Real nx = 0, ny = 0;       // outward unit normal at t [-]
  Real tx = 0, ty = 0;       // unit tangent (direction a -> b) at t [-]
  Real w[4] = {0, 0, 0, 0};  // weights of prev, a, b, next in c(t) (sharp ends folded in) [-]
  bool ok = false;           // Newton converged to a closest point (a local minimum of the distance)
};

// Closest point of the slave (xs, ys) on the curve of segment a -> b (body on
// the LEFT of a -> b, as in project_on_segment).
// [in] x[4], y[4]: prev, a, b, next node positions [m] (prev/next unused at a
// sharp end); sharp_a, sharp_b: the vertex at a (b) is a corner; t0: start
// value (the chord projection) [-].
// Newton on F(t) = (c(t) - x_s) . c'(t) = 0, F' = |c'|^2 + (c - x_s) . c'';
// converges quadratically from the chord projection (the curve is within a few
// percent of an element of the chord). Stops at |dt| < 1e-12 (the gap error
// of an inexact closest point is second order in dt: ~1e-24 of a segment).
inline CurveProjection project_on_curve(Real xs, Real ys, const Real x[4], const Real y[4], bool sharp_a, bool sharp_b,
                                        Real t0) {
  CurveProjection p;
  // Effective control points (sharp ends: straight extrapolation).
  const Real x0 = sharp_a ? 2 * x[1] - x[2] : x[0], y0 = sharp_a ? 2 * y[1] - y[2] : y[0];
  const Real x3 = sharp_b ? 2 * x[2] - x[1] : x[3], y3 = sharp_b ? 2 * y[2] - y[1] : y[3];
  // Power-basis coefficients c(t) = A + B t + C t^2 + D t^3 (from N_j above).
  const Real Ax = (x0 + 10 * x[1] + x[2]) / 12, Ay = (y0 + 10 * y[1] + y[2]) / 12;
  const Real Bx = 0.5 * (x[2] - x0), By = 0.5 * (y[2] - y0);
  const Real Cx = 0.75 * x0 - 1.75 * x[1] + 1.25 * x[2] - 0.25 * x3;
  const Real Cy = 0.75 * y0 - 1.75 * y[1] + 1.25 * y[2] - 0.25 * y3;
  const Real Dx = (-x0 + 3 * x[1] - 3 * x[2] + x3) / 3, Dy = (-y0 + 3 * y[1] - 3 * y[2] + y3) / 3;
  Real t = t0;
  Real cx = 0, cy = 0, dx = 0, dy = 0;
  for (int it = 0; it < 12; ++it) {
    cx = Ax + t * (Bx + t * (Cx + t * Dx));
    cy = Ay + t * (By + t * (Cy + t * Dy));
    dx = Bx + t * (2 * Cx + 3 * t * Dx);
    dy = By + t * (2 * Cy + 3 * t * Dy);
    const Real ex = 2 * Cx + 6 * t * Dx, ey = 2 * Cy + 6 * t * Dy;
    const Real rx = cx - xs, ry = cy - ys;
    const Real F = rx * dx + ry * dy;
    const Real dF = dx * dx + dy * dy + rx * ex + ry * ey;
    if (!(dF > 0)) return p;  // not a local minimum (a point beyond the centre of curvature)
    const Real step = F / dF;
    t -= step;
    // Keep the iterate near the piece: a closest point far outside [0, 1]
    // belongs to a neighbouring piece, which is a candidate of its own.
    if (t < -0.5 || t > 1.5) return p;
    if (std::abs(step) < 1e-12) {
      p.ok = true;
      break;
    }
  }
  if (!p.ok) return p;
  cx = Ax + t * (Bx + t * (Cx + t * Dx));
  cy = Ay + t * (By + t * (Cy + t * Dy));
  dx = Bx + t * (2 * Cx + 3 * t * Dx);
  dy = By + t * (2 * Cy + 3 * t * Dy);
  const Real l = std::sqrt(dx * dx + dy * dy);
  if (!(l > 0)) {
    p.ok = false;
    return p;
  }
  p.t = t;
  p.cx = cx;
  p.cy = cy;
  p.tx = dx / l;
  p.ty = dy / l;
  p.nx = p.ty;  // right-hand perpendicular: outward (body on the left)
  p.ny = -p.tx;
  p.gap = (xs - cx) * p.nx + (ys - cy) * p.ny;
  Real N[4];
  smooth_segment_weights(t, N);
  // Fold the extrapolated points back onto the real nodes.
  p.w[0] = sharp_a ? 0 : N[0];
  p.w[1] = N[1] + (sharp_a ? 2 * N[0] : 0) - (sharp_b ? N[3] : 0);
  p.w[2] = N[2] - (sharp_a ? N[0] : 0) + (sharp_b ? 2 * N[3] : 0);
  p.w[3] = sharp_b ? 0 : N[3];
  return p;
}

// Upper bound of the distance between the curve of a segment and its chord [m].
// [in] as project_on_curve.
inline Real curve_bulge_bound(const Real x[4], const Real y[4], bool sharp_a, bool sharp_b) {
  Real d = 0;
  // sqrt, not std::hypot: this runs per candidate per step (no overflow
  // concern at mesh scales).
  if (!sharp_a) {
    const Real ex = x[0] - 2 * x[1] + x[2], ey = y[0] - 2 * y[1] + y[2];
    d += std::sqrt(ex * ex + ey * ey);
  }
  if (!sharp_b) {
    const Real ex = x[3] - 2 * x[2] + x[1], ey = y[3] - 2 * y[2] + y[1];
    d += std::sqrt(ex * ex + ey * ey);
  }
  return smooth_segment_bulge_weight * d;
}

// Range [lo, hi] of the curve's signed offset from the chord along the
// chord's outward normal (nx, ny) [m]: delta(t) = N_0(t) a_0 + N_3(t) a_3 with
// a_j = d_j . n and N_0, N_3 in [-1/48, 1/12] on [0, 1] (a convex vertex has
// a < 0: the curve is inside by up to |a|/12 near it and outside by at most
// |a|/48). No square root: the per-candidate bound of the narrow phase.
// [in] as project_on_curve, plus the chord normal. [out] lo <= 0 <= hi.
inline void curve_offset_range(const Real x[4], const Real y[4], bool sharp_a, bool sharp_b, Real nx, Real ny, Real& lo,
                               Real& hi) {
  lo = hi = 0;
  auto add = [&](Real a) {
    if (a >= 0) {
      hi += a / 12;
      lo -= a / 48;
    } else {
      hi -= a / 48;
      lo += a / 12;
    }
  };
  if (!sharp_a) add((x[0] - 2 * x[1] + x[2]) * nx + (y[0] - 2 * y[1] + y[2]) * ny);
  if (!sharp_b) add((x[3] - 2 * x[2] + x[1]) * nx + (y[3] - 2 * y[2] + y[1]) * ny);
}

// Depth of the smooth surface below a vertex of a regular n-gon of
// circumradius R [m]: |d| / 12 with |d| = 2 R (1 - cos(2 pi / n)) (0.05 mm on
// the 64-quad grain). Two such grains touch vertex to vertex at a centre
// distance 2 (R - inset), not 2 R.
inline Real regular_polygon_vertex_inset(Real R, int n) {
  return R * (1 - std::cos(2 * 3.14159265358979323846 / n)) / 6;
}

}  // namespace granfem
