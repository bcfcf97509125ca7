// The candidate slot list of every contact kind, in one CSR shape: slot s pairs
// one slave with one master, and its candidates (the master's pieces it may
// touch) are item[slot_begin[s] .. slot_begin[s+1]). The broad phase
// (broad_phase_grid.hpp, rigid_wall_contact.hpp) builds the lists; the narrow
// phase evaluates each slot independently (contact_slot.hpp).
//
// The columns a kind does not use stay empty:
//   node-to-segment:  slot_node (slave boundary node), slot_body (master body),
//                     item = master segments;
//   node-to-wall:     slot_node, slot_wall (the wall), item = asperities of
//                     the wall near the node (indices into asperity_s);
//   asperity-to-chord: slot_body (the grain), slot_wall, slot_asperity (the
//                     asperity, the slave), slot_gid (its id over all walls),
//                     item = the grain's boundary segments (the master).
#pragma once
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

struct CandidateSlots {
  std::vector<Index> slot_node;      // slave boundary node (an index into BoundarySurface::node)
  std::vector<Index> slot_body;      // master body (segments), the grain (asperities)
  std::vector<Index> slot_wall;      // the wall (walls, asperities)
  std::vector<Index> slot_asperity;  // the asperity, in its wall (asperities)
  std::vector<Index> slot_gid;       // the asperity's id over all walls: the friction history's key
  std::vector<Index> slot_begin;     // n_slots + 1
  std::vector<Index> item;           // the candidates of every slot
  Index n_slots() const { return slot_begin.empty() ? 0 : static_cast<Index>(slot_begin.size()) - 1; }
  // Empties every column: a list of no slots.
  void clear() {
    for (std::vector<Index>* c : {&slot_node, &slot_body, &slot_wall, &slot_asperity, &slot_gid, &item}) c->clear();
    slot_begin.assign(1, 0);
  }
};

}  // namespace granfem
