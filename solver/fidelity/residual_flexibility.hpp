// The residual flexibility of a reduced grain: the static response of the
// elastic modes it does not keep to loads at its boundary nodes,
//   R = sum over the elastic modes j not kept of phi_j phi_j^T / omega_j^2
// (body frame, M-orthonormal phi_j; the rigid modes left out, so R f is the
// deformation under f balanced by the rigid-body inertia forces: inertia
// relief). Two uses (Craig & Kurdila, Fundamentals of Structural Dynamics,
// 2006, 14.3-14.4; Craig & Chang 1977):
//   - n . R_ii n at a boundary node is the compliance the truncated modes
//     would add under a normal load there (in series with the contact spring);
//   - u = sum_kept q_j phi_j + R f is the mode-acceleration (static-correction)
//     recovery of the displacement field: the truncated modes answer the
//     contact loads quasi-statically (their periods are short against a
//     contact's duration), so the local contact stress the kept modes miss
//     comes back, at no cost to the step: it is evaluated only where an
//     output reads stresses.
#pragma once
#include <vector>

#include "solver/activity/grain_modes.hpp"
#include "solver/core/types.hpp"

namespace granfem {

struct ResidualFlexibility {
  Index n_nodes = 0;            // nodes of the grain
  std::vector<Index> boundary;  // local ids of the loaded (boundary) nodes, one column pair each
  // Column (k, d) = R e_(boundary[k], d), d = 0 (x) or 1 (y): the body-frame
  // displacement of every node, 2 n_nodes values (x, y per node) from
  // (2 k + d) 2 n_nodes [m per N/m].
  std::vector<Real> columns;
  bool empty() const { return columns.empty(); }
  const Real* column(Index k, int d) const {
    return columns.data() + static_cast<size_t>(2 * k + d) * 2 * static_cast<size_t>(n_nodes);
  }
};

// R's columns at the boundary nodes (local ids) from the grain's modes; the
// elastic modes are `elastic` (ascending frequency), of which the first
// `kept` are retained.
ResidualFlexibility residual_flexibility(const GrainModes& g, const std::vector<Index>& elastic, Index kept,
                                         const std::vector<Index>& boundary);

// n . R_ii n at the k-th column node for the unit vector n [m per N/m].
Real normal_compliance(const ResidualFlexibility& R, Index k, Real nx, Real ny);

// u += R f for a body-frame force (fx, fy) at the k-th column node; u holds
// 2 n_nodes values.
void add_static_response(const ResidualFlexibility& R, Index k, Real fx, Real fy, Real* u);

}  // namespace granfem
