// One step's evaluation of a candidate slot list (candidate_slots.hpp): what
// every contact kind shares. A slot's result is written by exactly one thread
// into its own record; forces, energies and statistics are gathered serially
// in slot order afterwards (contact_gather.cpp), so the result is the same bits
// at any thread count.
//
// The three slot bodies have their files: node-to-segment (segment_slots.cpp),
// node-to-wall (wall_slots.cpp), asperity-to-chord (asperity_slots.cpp).
#pragma once

#include <cstdint>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/contact/candidate_slots.hpp"
#include "solver/contact/contact_response.hpp"
#include "solver/contact/contact_settings.hpp"
#include "solver/core/team_chooser.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// One candidate slot's result for this step (written by one thread only).
struct SlotResult {
  Real fx = 0, fy = 0;                         // contact force on the slave node [N/m]
  Real fn = 0, ft = 0;                         // normal and tangential parts [N/m]
  Real px = 0, py = 0;                         // contact point [m]
  Real xi = 0;                                 // master segment coordinate (body contacts) [-]
  Real stored = 0, friction = 0, damping = 0;  // [J/m]
  Real penetration = 0, penetration_rel = 0;   // [m], [-]
  Real fd = 0, nx = 0, ny = 0;                 // body dashpot's part of fn [N/m] (0: none), the normal [-]
  Index master = -1;                           // master segment (body contact) or asperity (wall; -1 = line)
  Real w[4] = {0, 0, 0, 0};                    // master weights of (prev, a, b, next) (smooth_segment.hpp) [-]
  char active = 0;                             // 1 = force applied
  char deep = 0;                               // 1 = node beyond the pass-through depth
  char released = 0;                           // 1 = an open contact let its elastic slip go (friction)
};

// Fraction of the master element size beyond which a node inside a body is
// no longer a contact but a pass-through (the nearest face would push it the
// wrong way through a thin part): half an element. Detection relies on the
// crossed face being the nearest one, so it holds for parts more than one
// element thick (every grain); a node past the middle of a one-element-thick
// part is indistinguishable from one entering through the far face. The
// default skin (half a boundary segment, 0.74 mm on a 64-quad grain) exceeds
// this depth (0.42 mm there), so the crossed face stays a candidate.
constexpr Real pass_through_depth = 0.5;

// Tolerance on the projection coordinate so that a node exactly at a vertex
// is seen by both segments (the nearer-face choice then picks one).
constexpr Real xi_tolerance = 1e-9;

// What every kind of touching slot records alike: the response resolved along
// the contact normal n and tangent t = (-ny, nx), the contact point, the
// energies and the penetration (absolute, and relative to the local size).
inline void set_touching(SlotResult& r, const ContactResponse& cr, Real nx, Real ny, Real px, Real py, Real pen,
                         Real size) {
  r.active = 1;
  r.fn = cr.fn;
  r.ft = cr.ft;
  r.fx = cr.fn * nx + cr.ft * -ny;
  r.fy = cr.fn * ny + cr.ft * nx;
  r.px = px;
  r.py = py;
  r.stored = cr.stored;
  r.friction = cr.friction_dissipated;
  r.damping = cr.damping_dissipated;
  r.penetration = pen;
  r.penetration_rel = pen / size;
  r.fd = cr.fd;
  r.nx = nx;
  r.ny = ny;
}

// The flag byte of a slot's result: nonzero when the gather must read it.
inline std::uint8_t slot_flag(const SlotResult& r) {
  return static_cast<std::uint8_t>((r.active ? 1 : 0) | (r.deep ? 2 : 0) | (r.released ? 4 : 0));
}

// What a slot reads this step: the boundary, the node state, the composed
// contact law (penalty + damping + Coulomb elastic slip, contact_response.hpp)
// with its per-group-pair friction table.
struct SlotContext {
  const Model& model;
  const BoundarySurface& surf;
  const Real* X;  // node positions [m]
  const Real* Y;
  const Real* VX;  // node velocities [m/s]
  const Real* VY;
  const Real* M;  // nodal masses [kg]
  bool periodic;
  Real period;  // [m]
  Real dt;      // [s]
  Real tscale;  // tangential penalty / normal penalty [-]
  Index n_groups;
  const FrictionLaw* law;  // [n_groups^2]
  const char* has_law;
  const Real* zeta;          // [n_groups^2] normal damping ratio [-]
  const char* body_dashpot;  // [n_groups^2] 1: the dashpot damps the bodies' velocity (DashpotVelocity::body)
  // Per body, the mass-weighted mean velocity of its boundary nodes at
  // t - dt/2 [m/s]; nullptr when no pair uses the body dashpot.
  const Real* BVX;
  const Real* BVY;
  int threads;  // of the slot loops

  Real body_vx(Index b) const { return BVX ? BVX[b] : 0; }
  Real body_vy(Index b) const { return BVY ? BVY[b] : 0; }

  // The response of one touching slot of any kind: penetration pen [m],
  // penalty k [N/m], unit normal (nx, ny) towards the slave, slave-minus-master
  // velocity (vrx, vry) and the same of the two bodies (vbx, vby; body_vx,
  // body_vy, a rigid wall's own) [m/s], effective mass [kg], the two contact
  // groups; the slot's friction history h (elastic slip force) is updated.
  ContactResponse respond(Real pen, Real k, Real nx, Real ny, Real vrx, Real vry, Real vbx, Real vby, Real m_eff,
                          Index group_a, Index group_b, SlipHistory& h) const {
    const Real tx = -ny, ty = nx;
    const Real vn = vrx * nx + vry * ny, vt = vrx * tx + vry * ty;
    const Index gp = group_a * n_groups + group_b;
    const Real vd = body_dashpot[gp] ? vbx * nx + vby * ny : vn;
    // The penalty of the contact's onset holds until it opens: the master
    // face's k differs from face to face, and a node pressed at a vertex
    // moving to the next face at unchanged depth made the booked (1/2) k p^2
    // jump with no work done. A constant k keeps the energy continuous and
    // the force its exact gradient.
    const Real k_held = h.k > 0 ? h.k : k;
    ContactResponse cr =
        contact_response(pen, k_held, tscale * k_held, vn, vt, vd, m_eff, zeta[gp], law[gp], has_law[gp], h, dt);
    if (body_dashpot[gp]) {
      // Its work is booked in halves (body_dashpot.hpp): this one at
      // v^{n-1/2}, the gather keeps the force for the other at v^{n+1/2}.
      cr.damping_dissipated *= 0.5;
      cr.fd = cr.fn - k_held * pen;
    }
    h = {cr.ft, tscale * k_held, k_held};
    return cr;
  }
  Index group_of_node(Index node) const { return model.bodies[model.nodes.body[node]].group; }
};

// Where a slot list's results go: per slot the full result (written only when
// its flag is set), the flag byte (always written), the friction history.
struct SlotOutput {
  SlotResult* out;
  std::uint8_t* flag;
  SlipHistory* hist;     // elastic slip per slot
  TeamChooser* chooser;  // this slot kind's: team or calling thread (solver/core/team_chooser.hpp)
};

// Below this many slots the loop never takes a team.
constexpr Index kTeamSlots = 256;
// Slots per chunk of a team's loop: a chunk's hand-out (an atomic increment,
// ~0.1 us) is a few percent of 64 slots' work.
constexpr Index kSlotChunk = 64;

// Runs contact(i) for every slot i in [0, n) and stores its result: across
// threads for many slots when the chooser finds the team pays, else serially
// without entering any OpenMP construct (even a region with a false `if`
// clause wakes the team, a syscall per step). Each slot's result is its own,
// so the bits do not depend on the choice.
// An open contact forgets its elastic slip, and the energy its spring held
// is booked as dissipated (the limit of the cap mu f_n -> 0 as the contact
// opens; without it the ledger lost that energy at every release). Tested
// first: most slots are open and hold nothing, and an unchanged line is not
// written back.
template <class Contact>
void run_slots(int threads, Index n, SlotOutput o, const Contact& contact) {
  const auto slot = [&](Index i) {
    SlotResult r = contact(i);
    if (!r.active && o.hist[i].k != 0) {
      r.friction = slip_energy(o.hist[i]);
      r.released = r.friction != 0;
      o.hist[i] = {};
    }
    o.flag[i] = slot_flag(r);
    if (o.flag[i]) o.out[i] = r;
  };
  run_chosen(*o.chooser, threads, n, kTeamSlots, [&](const int T) {
    if (T > 1) {
      // Chunks handed out as threads free up: open slots cost a fraction of
      // closed ones, so equal static shares leave one thread waiting.
#pragma omp parallel for schedule(dynamic, kSlotChunk) num_threads(T)
      for (Index i = 0; i < n; ++i) slot(i);
    } else {
      for (Index i = 0; i < n; ++i) slot(i);
    }
  });
}

// The three narrow phases, each over its whole slot list.
// Node-to-segment, both ways between bodies (each slot one slave node against
// one master body; the nearest face of that body's smooth surface decides).
// [in] vertex_sharp: per segment, whether its start vertex is a sharp corner;
// offset_bound: bound of any curve's offset from its chord [m].
void segment_slots(const SlotContext& c, const CandidateSlots& slots, const char* vertex_sharp, Real offset_bound,
                   SlotOutput o);
// Node-to-rigid-wall (the wall's line; the wall is the master).
void wall_slots(const SlotContext& c, const CandidateSlots& slots, SlotOutput o);
// Asperity-to-chord (rough walls; the grain's boundary is the master).
void asperity_slots(const SlotContext& c, const CandidateSlots& slots, SlotOutput o);

}  // namespace granfem
