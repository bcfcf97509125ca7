// Node -> element-corner list in compressed sparse row form: the fixed-order
// gather of the deterministic assembly (LULESH IntegrateStressForElems,
// docs/CONVENTIONS.md, Deterministic assembly). Element kernels write corner forces without conflicts; each node
// then sums its corners in the order stored here, so the result has the same
// bits at any thread count.
#pragma once
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

struct NodeCornerMap {
  std::vector<Index> offset;  // n_nodes + 1 entries; node i owns [offset[i], offset[i+1])
  std::vector<Index> corner;  // global corner slot (block corner base + a * n_b + e)
  // The same lists padded to padded_width slots per node, [k * n_nodes + i], the
  // missing ones pointing at `zero_slot` (one past the last corner: the corner
  // arrays carry one extra entry that stays 0). padded_width is kPaddedWidth
  // when no node has more corners (the O-grid and the structured shapes: at
  // most 4), kWidePaddedWidth when none has more than that (unstructured Gmsh
  // meshes: quads 5-6 corners at a node, triangles up to 8), and 0, with
  // `padded` empty, otherwise. A fixed trip count removes the data-dependent
  // inner-loop branch, which mispredicts on unstructured valences (O-grid
  // disks: 2, 3 and 4 mixed) and cost more than the element kernel in the
  // 52-grain cell. The padding adds +0.0 after the real corners, so the sums
  // have the CSR loop's bits (up to the sign of a zero sum).
  static constexpr int kPaddedWidth = 4;
  static constexpr int kWidePaddedWidth = 8;
  int padded_width = 0;
  std::vector<Index> padded;
  Index zero_slot = 0;
  Index n_nodes() const { return static_cast<Index>(offset.size()) - 1; }
};

// Builds the map from per-block component-major connectivity.
// [in] n_nodes; conn[b]: block b's corner -> node list (slot a * n_b + e);
// corner_base[b]: first global corner slot of block b.
// Corners of a node are listed in increasing global slot order. The caller's
// corner arrays need zero_slot + 1 entries (the last one kept 0).
NodeCornerMap build_node_corner_map(Index n_nodes, const std::vector<const std::vector<Index>*>& conn,
                                    const std::vector<Index>& corner_base);

}  // namespace granfem
