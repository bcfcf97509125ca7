// Node-to-rigid-wall narrow phase: each slot is one slave boundary node
// against one wall's line (the wall obstacle is the master). The asperities
// meet the grain's chords instead (asperity_slots.cpp).
#include "solver/contact/contact_slot.hpp"
#include "solver/contact/rigid_wall_contact.hpp"

namespace granfem {

void wall_slots(const SlotContext& c, const CandidateSlots& slots, SlotOutput o) {
  const BoundarySurface& S = c.surf;
  run_slots(c.threads, slots.n_slots(), o, [&](Index i) {
    SlotResult r;
    const Index bn = slots.slot_node[i];
    const Index ns = S.node[bn];
    const RigidWall& w = c.model.walls[slots.slot_wall[i]];
    const WallDistance d = wall_distance(w, wall_wraps(c.model, w), c.period, c.X[ns], c.Y[ns], nullptr, 0);
    if (d.phi < 0) {
      const Real pen = -d.phi;
      const Index bs = c.model.nodes.body[ns];
      const ContactResponse cr =
          c.respond(pen, node_contact_stiffness(S, bn), d.nx, d.ny, c.VX[ns] - w.vx, c.VY[ns] - w.vy,
                    c.body_vx(bs) - w.vx, c.body_vy(bs) - w.vy, c.M[ns], c.model.bodies[bs].group, w.group, o.hist[i]);
      // A half-plane has no wrong side to push towards, so a deep node is
      // still pushed out, and reported.
      r.deep = pen > pass_through_depth * S.node_size[bn];
      r.master = d.asperity;
      set_touching(r, cr, d.nx, d.ny, c.X[ns] + pen * d.nx, c.Y[ns] + pen * d.ny, pen, S.node_size[bn]);
    }
    return r;
  });
}

}  // namespace granfem
