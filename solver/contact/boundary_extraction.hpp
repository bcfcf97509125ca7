// Boundary extraction: every body's boundary as closed chains of segments
// with outward normals, plus the per-segment penalty stiffness and element
// size the contact kernels need. Built once, from the reference mesh, when the
// ContactSystem is constructed (topology never changes during a run).
//
// A boundary edge is an element edge that no other element of the same body
// shares. Elements are counter-clockwise, so the body lies to the LEFT of each
// boundary edge a -> b taken in its element's order, and the outward normal is
// the right-hand perpendicular n = (t_y, -t_x), t = (x_b - x_a) / |x_b - x_a|.
//
// Penalty stiffness follows the LS-DYNA solid-segment rule (LS-DYNA Theory
// Manual, sec. "Contact-impact algorithm", penalty method):
//   k = f_s K A_seg^2 / V_elem,
// which in 2D per unit thickness reads k = f_s K L^2 / A_e [N/m per m], with
// K = lambda + mu the in-plane bulk modulus of the plane model (plane strain
// or plane stress), L the reference segment length and A_e the reference area
// of the element that owns the segment; times Model::thickness, the same
// factor the element forces carry.
#pragma once
#include <algorithm>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

struct BoundarySurface {
  // Segments (structure of arrays), grouped by body, each body's chains in
  // order; segment i runs from node seg_a[i] to node seg_b[i].
  std::vector<Index> seg_a, seg_b;            // node ids
  std::vector<Index> seg_body;                // owning body
  std::vector<Index> seg_prev, seg_next;      // neighbouring segments in the chain (for vertex normals)
  std::vector<Index> seg_block, seg_element;  // the element that owns the segment
  std::vector<Real> seg_stiffness;            // normal penalty k = f_s K L^2 / A_e x thickness [N/m]
  std::vector<Real> seg_size;                 // sqrt(A_e) of the owning element [m] (local element size)
  std::vector<Real> seg_length0;              // reference length [m]

  // Boundary nodes (sorted by id, hence grouped by body).
  std::vector<Index> node;           // node ids
  std::vector<Real> node_stiffness;  // mean k of the node's two boundary segments [N/m]
  std::vector<Real> node_size;       // mean element size of those segments [m]
  // The segment that ends at / starts from each boundary node (-1: none; a
  // closed chain has both), fixed by the topology.
  std::vector<Index> node_seg_in, node_seg_out;
  // Compliance in series with the penalty springs (ContactSystem::set_compliance:
  // what a reduced-order grain's truncated modes would add), per boundary node
  // and per segment (the mean of its ends); empty: none [m per N/m].
  std::vector<Real> node_compliance, seg_compliance;

  // Per body: ranges into the segment and boundary-node arrays, and the
  // closed chains (chain c spans segments [chain_begin[c], chain_begin[c+1])).
  std::vector<Index> body_seg_begin, body_seg_end;
  std::vector<Index> body_node_begin, body_node_end;
  std::vector<Index> chain_begin;  // n_chains + 1 entries

  Index n_segments() const { return static_cast<Index>(seg_a.size()); }
  Index n_nodes() const { return static_cast<Index>(node.size()); }
  Index n_chains() const { return chain_begin.empty() ? 0 : static_cast<Index>(chain_begin.size()) - 1; }
};

// A penalty spring k in series with a compliance c [m per N/m] (c = 0: k).
inline Real series_stiffness(Real k, Real c) { return k / (1 + k * c); }

// The normal stiffness of a contact [N/m], with S's compliances in series
// where it has them: boundary node bn against a rigid surface; segment s
// against a rigid asperity; slave node bn against master segment s (the
// smaller penalty of the two, LS-DYNA's master rule kept stable for a fine
// slave mesh, and both sides' compliances).
inline Real node_contact_stiffness(const BoundarySurface& S, Index bn) {
  const Real k = S.node_stiffness[bn];
  return S.node_compliance.empty() ? k : series_stiffness(k, S.node_compliance[bn]);
}
inline Real segment_contact_stiffness(const BoundarySurface& S, Index s) {
  const Real k = S.seg_stiffness[s];
  return S.seg_compliance.empty() ? k : series_stiffness(k, S.seg_compliance[s]);
}
inline Real pair_contact_stiffness(const BoundarySurface& S, Index bn, Index s) {
  const Real k = std::min(S.seg_stiffness[s], S.node_stiffness[bn]);
  return S.node_compliance.empty() ? k : series_stiffness(k, S.node_compliance[bn] + S.seg_compliance[s]);
}

// [in] model: bodies, blocks (counter-clockwise elements), materials, reference
//      coordinates; [in] penalty_scale f_s > 0 [-].
// Returns the boundary of every body. Throws SceneError naming the body when
// its boundary is not a set of closed chains (non-manifold mesh) or an element
// has non-positive reference area.
BoundarySurface extract_boundary(const Model& model, Real penalty_scale);

}  // namespace granfem
