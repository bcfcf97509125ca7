// Broad phase: a uniform grid (bucket sort) over boundary segments padded by a
// skin distance, producing the node-versus-segment candidate list the narrow
// phase walks every step (Verlet-list idea: a list built with a skin stays
// complete until some node has moved more than half the skin; Allen &
// Tildesley, Computer Simulation of Liquids, sec. 5.3).
//
// Each segment is inserted into every cell its skin-padded bounding box
// overlaps (cells are at least as large as any padded box, so at most 2 x 2
// cells); each boundary node looks only at its own cell. Bodies whose padded
// boxes are apart never meet in a cell: distant pairs cost nothing.
// Periodic x: cells wrap in x and the node-segment test uses the nearest image.
//
// Output order is deterministic: candidate slots sorted by (slave boundary
// node, master body), each slot's segments in increasing id.
#pragma once
#include <vector>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/contact/candidate_slots.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// Node-to-segment candidates (candidate_slots.hpp): slot s pairs slave
// boundary node slot_node[s] with master body slot_body[s]; its candidate
// segments are item[slot_begin[s] .. slot_begin[s+1]).
using SegmentCandidates = CandidateSlots;

struct GridStats {
  Index n_cells_x = 0, n_cells_y = 0;
  Real cell_size = 0;  // [m]
  Index n_candidate_pairs = 0;
};

class BroadPhaseGrid {
 public:
  // [in] model (current positions), surface, skin > 0 [m].
  // [out] candidates: every (boundary node, segment of another body) pair
  // whose clamped distance is <= skin (nearest periodic image).
  void build(const Model& model, const BoundarySurface& surface, Real skin, SegmentCandidates& out);
  const GridStats& stats() const { return stats_; }

 private:
  struct GridLayout;
  static GridLayout grid_layout(const Model& model, Index ns, Real extent, Real x_lo, Real x_hi, Real y_lo, Real y_hi);
  GridLayout pad_segment_boxes(const Model& model, const BoundarySurface& surface, Real skin);
  void node_slots(const Model& model, const BoundarySurface& surface, Real skin, Index bn, Index cell,
                  SegmentCandidates& out) const;

  GridStats stats_;
  // Reused buffers (no allocation per rebuild once warm).
  std::vector<Index> cell_count_, cell_begin_, cell_items_;
  std::vector<Real> box_x0_, box_x1_, box_y0_, box_y1_;
};

}  // namespace granfem
