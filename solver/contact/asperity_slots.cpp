// Asperity-to-chord narrow phase (rough walls): each slot is one asperity of a
// wall against one grain's boundary chords near it; the grain's boundary is the
// master (rigid_wall_contact.hpp: asperity_to_segments). A node test would let
// a tip sink between two nodes by the sag L^2 / (8 r).
#include "solver/contact/contact_slot.hpp"
#include "solver/contact/rigid_wall_contact.hpp"

namespace granfem {

void asperity_slots(const SlotContext& c, const CandidateSlots& slots, SlotOutput o) {
  const BoundarySurface& S = c.surf;
  run_slots(c.threads, slots.n_slots(), o, [&](Index i) {
    SlotResult r;
    const RigidWall& w = c.model.walls[slots.slot_wall[i]];
    const AsperityPoint q =
        asperity_to_segments(w, wall_wraps(c.model, w), c.period, slots.slot_asperity[i], c.X, c.Y, S.seg_a.data(),
                             S.seg_b.data(), S.seg_prev.data(), S.seg_next.data(),
                             slots.item.data() + slots.slot_begin[i], slots.slot_begin[i + 1] - slots.slot_begin[i]);
    if (q.seg >= 0 && q.phi < 0) {
      const Real pen = -q.phi;
      const Index a = S.seg_a[q.seg], b = S.seg_b[q.seg];
      const Real xi = q.xi;
      // The chord's own penalty stiffness (constant along it: the force is
      // the gradient of (1/2) k pen^2, test_asperity_tip.cpp).
      const Real k = segment_contact_stiffness(S, q.seg);
      const Real vrx = (1 - xi) * c.VX[a] + xi * c.VX[b] - w.vx, vry = (1 - xi) * c.VY[a] + xi * c.VY[b] - w.vy;
      const Real m_eff = (1 - xi) * c.M[a] + xi * c.M[b];  // against a rigid (infinitely heavy) wall
      const Index bg = slots.slot_body[i];
      const ContactResponse cr = c.respond(pen, k, q.nx, q.ny, vrx, vry, c.body_vx(bg) - w.vx, c.body_vy(bg) - w.vy,
                                           m_eff, c.model.bodies[bg].group, w.group, o.hist[i]);
      r.deep = pen > pass_through_depth * S.seg_size[q.seg];
      r.master = q.seg;
      r.xi = xi;
      set_touching(r, cr, q.nx, q.ny, q.px, q.py, pen, S.seg_size[q.seg]);
    }
    return r;
  });
}

}  // namespace granfem
