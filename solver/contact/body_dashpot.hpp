// The body dashpot's state (DashpotVelocity::body, contact_settings.hpp):
// per body the velocity it damps, and the damping forces of the last step,
// whose work is booked in the central-difference form.
//
// The ledger's balance is exact for a non-conservative force g when its work
// is booked as dt/2 g_n . (v^{n-1/2} + v^{n+1/2}) (explicit_forces.cpp). The
// node dashpot books g_n . v^{n-1/2} dt, which is close while the node's
// velocity changes little in a step. The body dashpot's force does not fall
// with the node's own velocity, and at e = 0.5 a light boundary node's
// velocity turns within a step at the contact's onset and release: booked
// that way, the ledger missed 6 % of the energy of a grain-wall impact and
// 65 % of a grain-grain one. So its work is booked in halves: dt/2 g_n .
// v^{n-1/2} when the force is computed, and dt/2 g_n . v^{n+1/2} at the next
// force evaluation (settle), from the forces kept per node here.
#pragma once
#include <cstdint>
#include <vector>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/state_blob.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

struct BodyDashpot {
  // Per body: the mass-weighted mean velocity of its boundary nodes at
  // t - dt/2 [m/s] (0 for an inactive body).
  std::vector<Real> vx, vy;
  // The damping forces of the last force evaluation, per node entry [N/m],
  // and their power on the rigid walls, sum of g . v_wall [W/m].
  std::vector<Index> node;
  std::vector<Real> gx, gy;
  Real wall_power = 0;

  // [in] model, surf: nodes and boundary; active: active-body mask (nullptr:
  // all). [out] vx, vy. Summed in node order: the same bits at any thread count.
  void update_velocities(const Model& model, const BoundarySurface& surf, const std::vector<std::uint8_t>* active);
  // The second half of the last evaluation's work, -dt/2 (sum g . v - wall
  // power) with v the nodes' velocities now (v^{n+1/2}) [J/m]; clears the kept forces.
  Real settle(const Model& model, Real dt);
  // Keeps a force g on node n for settle.
  void keep(Index n, Real fx, Real fy) {
    node.push_back(n);
    gx.push_back(fx);
    gy.push_back(fy);
  }
  // Checkpoints: the kept forces (what the next settle reads).
  void save(StateWriter& w) const;
  void restore(StateReader& r, Index n_nodes);
};

}  // namespace granfem
