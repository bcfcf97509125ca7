// Node-to-segment narrow phase: each slot is one slave boundary node against
// one master body, and the nearest face of that body's smooth C1 surface
// decides (smooth_segment.hpp: the force is the exact gradient of the booked
// penalty energy). Cheap bounds from the chords first, the closest-point
// iteration only where some face can touch.
#include <algorithm>
#include <cmath>

#include "solver/contact/contact_slot.hpp"
#include "solver/contact/node_to_segment.hpp"
#include "solver/contact/smooth_segment.hpp"

namespace granfem {
namespace {

// The nearest face found so far: its closest point on the smooth curve, the
// segment, and the periodic shift of the slave that put it there.
struct NearestFace {
  Real best_abs = 1e300;  // |gap| of the best [m]
  CurveProjection best;
  Index seg = -1;
  Real shift = 0;  // [m]
};

// A candidate face with a lower bound lb of its |gap| from the chord [m].
struct NearFace {
  Real lb, xi, shift;
  Index s;
};
constexpr int max_near = 16;

// The slot's view of the boundary and the node state.
struct SegmentSlot {
  const SlotContext& c;
  const char* sharp;
  Real offset_bound;

  // The four curve nodes of segment s: prev's start, a, b, next's end.
  void curve_nodes(Index s, Index (&id)[4]) const {
    const BoundarySurface& S = c.surf;
    id[0] = S.seg_a[S.seg_prev[s]];
    id[1] = S.seg_a[s];
    id[2] = S.seg_b[s];
    id[3] = S.seg_b[S.seg_next[s]];
  }

  // The x shift that puts node ns in the periodic image nearest node a [m].
  Real image_shift(Index ns, Index a) const {
    return c.periodic ? nearest_image(c.X[ns] - c.X[a], c.period) - (c.X[ns] - c.X[a]) : 0;
  }

  // Chord projection of node ns on segment s, with the nearest-image shift.
  SegmentProjection chord(Index ns, Index s, Real& shift) const {
    const Index a = c.surf.seg_a[s], b = c.surf.seg_b[s];
    shift = image_shift(ns, a);
    return project_on_segment(c.X[ns] + shift, c.Y[ns], c.X[a], c.Y[a], c.X[b], c.Y[b]);
  }

  // Closest point on candidate s's smooth curve (smooth_segment.hpp), started
  // from the chord projection xi0; keeps the nearest by |gap|.
  void try_segment(Index ns, Index s, Real shift, Real xi0, NearestFace& f) const {
    Index id[4];
    curve_nodes(s, id);
    const Real px[4] = {c.X[id[0]], c.X[id[1]], c.X[id[2]], c.X[id[3]]};
    const Real py[4] = {c.Y[id[0]], c.Y[id[1]], c.Y[id[2]], c.Y[id[3]]};
    const CurveProjection p = project_on_curve(c.X[ns] + shift, c.Y[ns], px, py, sharp[s] != 0,
                                               sharp[c.surf.seg_next[s]] != 0, std::clamp(xi0, Real(0), Real(1)));
    if (!p.ok || p.t < -xi_tolerance || p.t > 1 + xi_tolerance) return;
    if (std::abs(p.gap) < f.best_abs) {
      f.best_abs = std::abs(p.gap);
      f.best = p;
      f.seg = s;
      f.shift = shift;
    }
  }

  // A sharp reflex vertex (a concave notch's, where the boundary turns right
  // by more than 30 degrees) seen from a node inside the body behind it: in
  // that cone the foot of the node on either flank lies beyond the vertex, so
  // no face accepts it, yet the node is inside. Its closest boundary point is
  // the vertex itself: gap = -|x_s - V|, normal (V - x_s) / |V - x_s|, the
  // exact gradient of that distance (dg/dx_s = n, dg/dV = -n), which meets the
  // flanks' gaps continuously on the cone's edges (there the foot is V and a
  // sharp end's curve has the chord's tangent, smooth_segment.hpp). Without
  // it a corner driven onto a notch's vertex went unresisted into the cone
  // and was then pushed out by whatever face it met, deep: energy created.
  // Keeps the vertex in f when it is nearer than the face found.
  void reflex_vertex(const CandidateSlots& C, Index i, Index ns, NearestFace& f) const {
    const BoundarySurface& S = c.surf;
    for (Index k = C.slot_begin[i]; k < C.slot_begin[i + 1]; ++k) {
      const Index s = C.item[k];
      if (!sharp[s]) continue;  // the vertex at the start of s
      const Index v = S.seg_a[s], a = S.seg_a[S.seg_prev[s]], b = S.seg_b[s];
      const Real shift = image_shift(ns, v);
      const Real px = c.X[ns] + shift - c.X[v], py = c.Y[ns] - c.Y[v];
      const Real e1x = c.X[v] - c.X[a], e1y = c.Y[v] - c.Y[a];  // incoming flank
      const Real e2x = c.X[b] - c.X[v], e2y = c.Y[b] - c.Y[v];  // outgoing flank
      if (e1x * e2y - e1y * e2x >= 0) continue;                 // a left turn: convex (body on the left)
      // Behind both feet (beyond the incoming flank's end, before the
      // outgoing's start) and on the inner side of both flank lines (the
      // outward normals are the right-hand perpendiculars (e_y, -e_x)).
      if (!(px * e1x + py * e1y > 0 && px * e2x + py * e2y < 0)) continue;
      if (!(px * e1y - py * e1x < 0 && px * e2y - py * e2x < 0)) continue;
      const Real d = std::sqrt(px * px + py * py);
      if (!(d > 0) || d >= f.best_abs) continue;
      CurveProjection q;
      q.ok = true;
      q.t = 0;
      q.gap = -d;
      q.cx = c.X[v];
      q.cy = c.Y[v];
      q.nx = -px / d;
      q.ny = -py / d;
      q.tx = -q.ny;  // (nx, ny) is the right-hand perpendicular of (tx, ty)
      q.ty = q.nx;
      q.w[1] = 1;  // all of the reaction on the vertex node (node a of segment s)
      f.best_abs = d;
      f.best = q;
      f.seg = s;
      f.shift = shift;
    }
  }

  // Cheap bounds from the chord: the curve's offset from the chord along its
  // normal lies in [lo, hi] (curve_offset_range, smooth_segment.hpp), so an
  // accepted closest point has |gap| >= the distance from the chord gap to
  // [lo, hi], and a negative gap needs chord gap < hi (the curve normal stays
  // within 90 degrees of the chord's). A node beyond a chord's ends by half a
  // segment has its closest point on a neighbouring piece. Fills near (at most
  // max_near; overflow set beyond) and returns whether some candidate can touch.
  bool bound_faces(const CandidateSlots& C, Index i, Index ns, NearFace* near, int& n_near, bool& overflow) const {
    bool may_touch = false;
    for (Index k = C.slot_begin[i]; k < C.slot_begin[i + 1]; ++k) {
      const Index s = C.item[k];
      Real shift;
      const SegmentProjection q = chord(ns, s, shift);
      if (q.xi < -0.5 || q.xi > 1.5) continue;
      if (q.gap >= offset_bound) {  // far outside: cannot touch; a weaker bound, no neighbour loads
        if (n_near == max_near) {
          overflow = true;
          continue;
        }
        near[n_near++] = {q.gap - offset_bound, q.xi, shift, s};
        continue;
      }
      Index id[4];
      curve_nodes(s, id);
      const Real px[4] = {c.X[id[0]], c.X[id[1]], c.X[id[2]], c.X[id[3]]};
      const Real py[4] = {c.Y[id[0]], c.Y[id[1]], c.Y[id[2]], c.Y[id[3]]};
      Real lo, hi;
      curve_offset_range(px, py, sharp[s] != 0, sharp[c.surf.seg_next[s]] != 0, q.nx, q.ny, lo, hi);
      may_touch = may_touch || q.gap < hi;
      if (n_near == max_near) {
        overflow = true;
        continue;
      }
      near[n_near++] = {std::max({Real(0), q.gap - hi, lo - q.gap}), q.xi, shift, s};
    }
    return may_touch;
  }

  // The nearest face of slot i's master body to node ns. The closest-point
  // iteration runs only when some candidate can touch, and only on candidates
  // that can beat the best so far, in increasing order of the bound (the
  // result is the nearest face, as without the bounds).
  NearestFace nearest_face(const CandidateSlots& C, Index i, Index ns) const {
    NearestFace f;
    NearFace near[max_near];
    int n_near = 0;
    bool overflow = false;
    const bool may_touch = bound_faces(C, i, ns, near, n_near, overflow);
    if (may_touch && overflow) {  // many candidates (a very fine master): all of them, in id order
      for (Index k = C.slot_begin[i]; k < C.slot_begin[i + 1]; ++k) {
        Real shift;
        const SegmentProjection q = chord(ns, C.item[k], shift);
        if (q.xi >= -0.5 && q.xi <= 1.5) try_segment(ns, C.item[k], shift, q.xi, f);
      }
    } else if (may_touch) {
      for (;;) {
        int k = -1;
        for (int j = 0; j < n_near; ++j)
          if (near[j].lb < f.best_abs && (k < 0 || near[j].lb < near[k].lb)) k = j;
        if (k < 0) break;
        try_segment(ns, near[k].s, near[k].shift, near[k].xi, f);
        near[k].lb = 1e300;  // done
      }
    }
    if (may_touch) reflex_vertex(C, i, ns, f);
    return f;
  }

  // The response of boundary node bn (node ns) pressed into face f by pen [m].
  void touch(Index bn, Index ns, const NearestFace& f, Real pen, SlipHistory& hist, SlotResult& r) const {
    const BoundarySurface& S = c.surf;
    Index id[4];
    curve_nodes(f.seg, id);
    const Index a = id[1], b = id[2];
    const Real xi = std::clamp(f.best.t, Real(0), Real(1));
    // LS-DYNA uses the master segment's stiffness; the smaller of master and
    // slave keeps a fine slave mesh stable against a coarse master
    // (stable_step_limit bounds it with the slave's own k); a reduced grain's
    // truncated modes add their compliance in series (ContactSystem::set_compliance).
    const Real k = pair_contact_stiffness(S, bn, f.seg);
    // Contact direction: the normal of the smooth surface at the closest
    // point, the exact gradient of the gap (smooth_segment.hpp).
    const Real nx = f.best.nx, ny = f.best.ny;
    const Real* w = f.best.w;
    const Real vrx = c.VX[ns] - (w[0] * c.VX[id[0]] + w[1] * c.VX[a] + w[2] * c.VX[b] + w[3] * c.VX[id[3]]);
    const Real vry = c.VY[ns] - (w[0] * c.VY[id[0]] + w[1] * c.VY[a] + w[2] * c.VY[b] + w[3] * c.VY[id[3]]);
    const Real mm = (1 - xi) * c.M[a] + xi * c.M[b];
    const Real m_eff = (c.M[ns] > 0 && mm > 0) ? c.M[ns] * mm / (c.M[ns] + mm) : 0;
    const Index bs = c.model.nodes.body[ns], bm = S.seg_body[f.seg];
    const ContactResponse cr =
        c.respond(pen, k, nx, ny, vrx, vry, c.body_vx(bs) - c.body_vx(bm), c.body_vy(bs) - c.body_vy(bm), m_eff,
                  c.model.bodies[bs].group, c.model.bodies[bm].group, hist);
    r.master = f.seg;
    r.xi = xi;
    for (int j = 0; j < 4; ++j) r.w[j] = w[j];
    // The point on the master surface, in the slave's image.
    set_touching(r, cr, nx, ny, f.best.cx - f.shift, f.best.cy, pen, S.seg_size[f.seg]);
  }

  SlotResult operator()(const CandidateSlots& C, Index i, SlipHistory& hist) const {
    SlotResult r;
    const Index bn = C.slot_node[i];
    const Index ns = c.surf.node[bn];
    const NearestFace f = nearest_face(C, i, ns);
    if (f.seg < 0 || !(f.best.gap < 0)) return r;
    const Real pen = -f.best.gap;
    const Real size = c.surf.seg_size[f.seg];
    if (pen > pass_through_depth * size) {
      r.deep = 1;
      r.master = f.seg;
      r.penetration = pen;
      r.penetration_rel = pen / size;
    } else {
      touch(bn, ns, f, pen, hist, r);
    }
    return r;
  }
};

}  // namespace

void segment_slots(const SlotContext& c, const CandidateSlots& slots, const char* vertex_sharp, Real offset_bound,
                   SlotOutput o) {
  const SegmentSlot slot{c, vertex_sharp, offset_bound};
  run_slots(c.threads, slots.n_slots(), o, [&](Index i) { return slot(slots, i, o.hist[i]); });
}

}  // namespace granfem
