// Contact of grain boundary nodes with rigid walls: a straight wall line with a
// prescribed velocity, optionally carrying a row of half-disk asperities of
// radius r centred on the line (rough wall). The wall is the master, the
// grain's boundary nodes are the slaves; the obstacle is the union of the
// half-plane behind the line and the half-disks, so a node's signed distance
// is the smallest of its distance to the line and to each asperity (exact
// circle geometry, no faceting). x-periodic scenes use the nearest image of
// each asperity along a wall parallel to x.
//
// Roughness R (which asperity radius and pitch) is decided by the scene
// builder (solver/scene/rough_wall.hpp); this file only needs the circles.
// Limitation: only nodes are tested against asperities, so a circle of radius
// r can sink between two slave nodes a distance L apart by at most the sag
// r - sqrt(r^2 - L^2/4) ~ L^2 / (8 r) beyond the nodes' own penetration:
// 0.075 mm (9 % of an element) for a 64-quad grain (L = 1.50 mm) against
// r = the grain radius 3.79 mm, reached with the tip at mid-segment
// (measured: tests/verification/test_asperity_tip.cpp).
#pragma once
#include <cmath>
#include <vector>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/types.hpp"
#include "solver/mesh/model.hpp"

namespace granfem {

// Candidates: slot s pairs slave boundary node slot_node[s] with wall
// slot_wall[s] (line always tested); its candidate asperities are
// asperity[slot_begin[s] .. slot_begin[s+1]) (indices into asperity_s).
struct WallCandidates {
  std::vector<Index> slot_node;
  std::vector<Index> slot_wall;
  std::vector<Index> slot_begin;  // n_slots + 1
  std::vector<Index> asperity;
  Index n_slots() const { return static_cast<Index>(slot_node.size()); }
};

// Whether asperity images wrap with the period (wall parallel to x in an
// x-periodic scene).
inline bool wall_wraps(const Model& m, const RigidWall& w) {
  return m.periodic_x && std::abs(w.ny) > 1 - 1e-12;
}

// [in] model (current positions, walls with current ux, uy), surface, skin [m].
// [out] every (boundary node, wall) pair with the node within `skin` of the
// wall obstacle, with the asperities within skin of the node.
void build_wall_candidates(const Model& model, const BoundarySurface& surface, Real skin, WallCandidates& out);

struct WallDistance {
  Real phi = 0;         // signed distance to the obstacle, > 0 outside [m]
  Real nx = 0, ny = 0;  // unit normal pointing out of the obstacle at the closest point [-]
  Index asperity = -1;  // the asperity that is closest (-1: the line)
};

// Signed distance of a point to one asperity of wall w (a half-disk on the
// line). [in] h, s: the point's height above the line and position along the
// tangent [m]; a: asperity id. [out] normal (nx, ny). Returns phi [m].
inline Real asperity_distance(const RigidWall& w, bool wraps, Real period, Real h, Real s, Index a,
                              Real& nx, Real& ny) {
  const Real tx = -w.ny, ty = w.nx;
  const Real r = w.asperity_radius;
  Real ds = s - w.asperity_s[a];
  if (wraps) ds -= period * std::round(ds / period);
  if (h >= 0) {  // above the line: exact distance to the half-disk's arc
    const Real dist = std::sqrt(ds * ds + h * h);
    if (dist > 0) { nx = (ds * tx + h * w.nx) / dist; ny = (ds * ty + h * w.ny) / dist; }
    else { nx = w.nx; ny = w.ny; }
    return dist - r;
  }
  // Below the line (only reached after a deep penetration): depth below the
  // disk's top at this ds, pushed out along the wall normal.
  nx = w.nx; ny = w.ny;
  return std::abs(ds) < r ? h - std::sqrt(r * r - ds * ds) : h;
}

// Signed distance of a point to wall w's obstacle, testing the line and the
// given asperities. [in] node position (xs, ys) [m]; asp: n_asp asperity ids.
inline WallDistance wall_distance(const RigidWall& w, bool wraps, Real period, Real xs, Real ys,
                                  const Index* asp, Index n_asp) {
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

// A lower bound on the clearance between a circle (centre cx, cy, radius rc)
// and wall w's obstacle (line plus half-disk asperities) [m]: the smallest of
// the centre's height above the line less rc, and each asperity's centre
// distance less rc + r_a (exact circle geometry). Asperities farther along
// the tangent than rc + r_a + cap are not examined, so the result is capped
// at cap. Used to let a grain in a rough wall's valley, or above the row
// between two passing asperities, be quiescent: the band gap (height above
// the asperity tops) is negative there although nothing touches.
inline Real circle_wall_clearance(const RigidWall& w, bool wraps, Real period, Real cx, Real cy,
                                  Real rc, Real cap) {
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
