// Contact of grains with rigid walls: a straight wall line with a prescribed
// velocity, optionally carrying a row of half-disk asperities of radius r
// centred on the line (rough wall). Against the line, the grain's boundary
// nodes are the slaves (a line meets a polygon deepest at a vertex). Against
// an asperity, the grain's boundary chords are the master and the asperity's
// circle the slave: the contact point is the chord point closest to the
// asperity's centre (asperity_to_segments), so a tip between two nodes is
// seen at its real depth (a node-only test let it sink by the sag
// L^2 / (8 r), 75 um on a 64-quad grain, 9 % of an element:
// tests/verification/test_asperity_tip.cpp). Exact circle geometry, no
// faceting; x-periodic scenes use the nearest image of each asperity along a
// wall parallel to x.
//
// Roughness R (which asperity radius and pitch) is decided by the scene
// builder (solver/scene/rough_wall.hpp); this file only needs the circles.
#pragma once
#include <cmath>
#include <vector>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/contact/candidate_slots.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// Node-to-wall candidates (candidate_slots.hpp): slot s pairs slave boundary
// node slot_node[s] with wall slot_wall[s] (line always tested); its candidate
// asperities are item[slot_begin[s] .. slot_begin[s+1]) (indices into asperity_s).
using WallCandidates = CandidateSlots;

// Whether asperity images wrap with the period (wall parallel to x in an
// x-periodic scene).
inline bool wall_wraps(const Model& m, const RigidWall& w) { return m.periodic_x && std::abs(w.ny) > 1 - 1e-12; }

// [in] model (current positions, walls with current ux, uy), surface, skin [m],
// asperity_reach [m] (<= 0: skin).
// [out] every (boundary node, wall) pair with the node within `skin` of the
// wall line or within asperity_reach of an asperity, with those asperities.
void build_wall_candidates(const Model& model, const BoundarySurface& surface, Real skin, WallCandidates& out,
                           Real asperity_reach = 0);

// Asperity-to-segment candidates. The asperities are tested against the
// grains' boundary chords (the asperity is the slave, the grain's segments the
// master), not against the grains' nodes: a node test lets a tip sink between
// two nodes by the sag L^2 / (8 r) (75 um for a 64-quad grain on an asperity
// of its own radius, 9 % of an element, against contact penetrations of
// microns: tests/verification/test_asperity_tip.cpp). Slot s pairs asperity
// slot_asperity[s] of wall slot_wall[s] with body slot_body[s]; its candidate
// segments are item[slot_begin[s] .. slot_begin[s+1]). Slots are sorted by
// (body, wall, asperity); slot_gid is the asperity's id over all walls
// (the key of the friction history across rebuilds).
using AsperityCandidates = CandidateSlots;

// From the node candidates (their asperity lists): one slot per (body, wall,
// asperity) with the boundary segments at those nodes.
// [in] model, surface, node candidates. [out] out.
void build_asperity_candidates(const Model& model, const BoundarySurface& surface, const WallCandidates& nodes,
                               AsperityCandidates& out);

struct WallDistance {
  Real phi = 0;         // signed distance to the obstacle, > 0 outside [m]
  Real nx = 0, ny = 0;  // unit normal pointing out of the obstacle at the closest point [-]
  Index asperity = -1;  // the asperity that is closest (-1: the line)
};

// Signed distance of a point to one asperity of wall w (a half-disk on the
// line). [in] h, s: the point's height above the line and position along the
// tangent [m]; a: asperity id. [out] normal (nx, ny). Returns phi [m].
inline Real asperity_distance(const RigidWall& w, bool wraps, Real period, Real h, Real s, Index a, Real& nx,
                              Real& ny) {
  const Real tx = -w.ny, ty = w.nx;
  const Real r = w.asperity_radius;
  Real ds = s - w.asperity_s[a];
  if (wraps) ds -= period * std::round(ds / period);
  if (h >= 0) {  // above the line: exact distance to the half-disk's arc
    const Real dist = std::sqrt(ds * ds + h * h);
    if (dist > 0) {
      nx = (ds * tx + h * w.nx) / dist;
      ny = (ds * ty + h * w.ny) / dist;
    } else {
      nx = w.nx;
      ny = w.ny;
    }
    return dist - r;
  }
  // Below the line (only reached after a deep penetration): depth below the
  // disk's top at this ds, pushed out along the wall normal.
  nx = w.nx;
  ny = w.ny;
  return std::abs(ds) < r ? h - std::sqrt(r * r - ds * ds) : h;
}

// Signed distance of a point to wall w's obstacle, testing the line and the
// given asperities. [in] node position (xs, ys) [m]; asp: n_asp asperity ids.
inline WallDistance wall_distance(const RigidWall& w, bool wraps, Real period, Real xs, Real ys, const Index* asp,
                                  Index n_asp) {
  const Real tx = -w.ny, ty = w.nx;  // wall tangent (model.hpp: t = (-ny, nx))
  const Real rx = xs - (w.px + w.ux), ry = ys - (w.py + w.uy);
  const Real h = rx * w.nx + ry * w.ny;  // height above the line [m]
  const Real s = rx * tx + ry * ty;      // position along the tangent [m]
  WallDistance d{h, w.nx, w.ny, -1};
  for (Index i = 0; i < n_asp; ++i) {
    Real nx, ny;
    const Real phi = asperity_distance(w, wraps, period, h, s, asp[i], nx, ny);
    if (phi < d.phi) d = {phi, nx, ny, asp[i]};
  }
  return d;
}

// The deepest point of asperity a of wall w into a body's boundary polygon,
// over candidate segments segs[0..n) (straight chords of the mesh).
struct AsperityPoint {
  Real phi = 1e300;     // signed clearance: centre-to-boundary distance (negative inside) - r_a [m]
  Index seg = -1;       // the segment with the closest point (-1: none)
  Real xi = 0;          // its parameter in [0, 1] (0 at seg_a) [-]
  Real nx = 0, ny = 0;  // unit direction from the asperity into the grain (the push on the grain) [-]
  Real px = 0, py = 0;  // the closest point on the grain's boundary [m]
};

// The closest boundary point P of the candidate chords to the asperity centre
// C: the contact potential (1/2) k (r_a - |P - C|)^2 then has the gradient
// k g n (1 - xi), k g n xi on the chord's two nodes (the closest point's own
// motion along the chord is second order), continuous from a chord's interior
// to its ends, where it is the node contact. The distance is signed by the
// side of the boundary, so a centre that crossed into the grain keeps pushing
// the same way (and is reported: phi < -r_a): by the chord's outward normal
// where P is inside the chord, and by the vertex's pseudo-normal (the sum of
// its two chords' outward normals; Baerentzen & Aanaes, IEEE TVCG 11 (2005)
// 243-253) where P is a vertex. The chord's own side is wrong there at an
// acute corner (a triangle's or a diamond's 60 degree vertex): the region of
// centres closest to the vertex reaches behind the extension of each chord,
// so a centre still clear of the grain would be taken as inside it, by
// |P - C| + r_a, and the corner node thrown by that penalty force.
// [in] seg_prev, seg_next: each segment's neighbours in its boundary chain.
inline AsperityPoint asperity_to_segments(const RigidWall& w, bool wraps, Real period, Index a, const Real* X,
                                          const Real* Y, const Index* seg_a, const Index* seg_b, const Index* seg_prev,
                                          const Index* seg_next, const Index* segs, Index n) {
  const Real tx = -w.ny, ty = w.nx;
  const Real s = w.asperity_s[a];
  const Real cx0 = w.px + w.ux + s * tx, cy = w.py + w.uy + s * ty;
  AsperityPoint best;
  Real best_abs = 1e300;
  for (Index k = 0; k < n; ++k) {
    const Index sg = segs[k];
    const Real xa = X[seg_a[sg]], ya = Y[seg_a[sg]], xb = X[seg_b[sg]], yb = Y[seg_b[sg]];
    // Nearest image of the centre relative to the chord (walls parallel to x).
    const Real cx = wraps ? cx0 + period * std::round((xa - cx0) / period) : cx0;
    const Real dx = xb - xa, dy = yb - ya;
    const Real l2 = dx * dx + dy * dy;
    if (!(l2 > 0)) continue;
    Real xi = ((cx - xa) * dx + (cy - ya) * dy) / l2;
    xi = xi < 0 ? 0 : (xi > 1 ? 1 : xi);
    const Real qx = xa + xi * dx, qy = ya + xi * dy;
    const Real ex = qx - cx, ey = qy - cy;
    const Real d = std::sqrt(ex * ex + ey * ey);
    if (!(d < best_abs)) continue;
    // Side: outward normal (dy, -dx) / L (body to the left of a -> b); at a
    // vertex, the sum of both chords' outward normals.
    Real side = (cx - xa) * dy - (cy - ya) * dx;  // L x (outward normal . (C - A))
    if (xi <= 0 || xi >= 1) {
      const Index nb = xi <= 0 ? seg_prev[sg] : seg_next[sg];
      const Real ndx = X[seg_b[nb]] - X[seg_a[nb]], ndy = Y[seg_b[nb]] - Y[seg_a[nb]];
      const Real nl = std::sqrt(ndx * ndx + ndy * ndy);
      if (nl > 0) {
        const Real inv = 1 / std::sqrt(l2);
        const Real mx = dy * inv + ndy / nl, my = -dx * inv - ndx / nl;  // pseudo-normal
        side = (cx - qx) * mx + (cy - qy) * my;
      }
    }
    const bool inside = side < 0;
    const Real sd = inside ? -d : d;
    best_abs = d;
    best.seg = sg;
    best.xi = xi;
    best.px = qx;
    best.py = qy;
    best.phi = sd - w.asperity_radius;
    if (d > 0) {
      best.nx = ex / sd;
      best.ny = ey / sd;
    } else {  // on the chord: push along the inward normal
      const Real inv = 1 / std::sqrt(l2);
      best.nx = -dy * inv;
      best.ny = dx * inv;
    }
  }
  return best;
}

// A lower bound on the clearance between a circle (centre cx, cy, radius rc)
// and wall w's obstacle (line plus half-disk asperities) [m]: the smallest of
// the centre's height above the line less rc, and each asperity's centre
// distance less rc + r_a (exact circle geometry). Asperities farther along
// the tangent than rc + r_a + cap are not examined, so the result is capped
// at cap. Used to let a grain in a rough wall's valley, or above the row
// between two passing asperities, be quiescent: the band gap (height above
// the asperity tops) is negative there although nothing touches.
inline Real circle_wall_clearance(const RigidWall& w, bool wraps, Real period, Real cx, Real cy, Real rc, Real cap) {
  const Real tx = -w.ny, ty = w.nx;
  const Real rx = cx - (w.px + w.ux), ry = cy - (w.py + w.uy);
  const Real h = rx * w.nx + ry * w.ny;
  Real g = std::min(h - rc, cap);
  const Real ra = w.asperity_radius;
  if (ra <= 0) return g;
  const Real s = rx * tx + ry * ty;
  const Real window = rc + ra + cap;
  for (const Real sa : w.asperity_s) {
    Real ds = s - sa;
    if (wraps) ds -= period * std::round(ds / period);
    if (std::abs(ds) > window) continue;
    g = std::min(g, std::sqrt(ds * ds + h * h) - rc - ra);
  }
  return g;
}

}  // namespace granfem
