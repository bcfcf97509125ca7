// Boundary extraction (see boundary_extraction.hpp for the conventions).
#include "solver/contact/boundary_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <variant>

#include "solver/core/errors.hpp"

namespace granfem {
namespace {

struct Edge {
  Index lo, hi;   // sorted node pair: the key that finds the neighbour
  Index a, b;     // in the element's counter-clockwise order
  Index element;  // element index within the block
};

// Reference area of an element (shoelace formula) [m^2].
Real element_area0(const Model& m, const ElementBlock& blk, Index e) {
  const int npe = nodes_per_element(blk.kind);
  Real twice = 0;
  for (int i = 0; i < npe; ++i) {
    const Index p = blk.conn[npe * e + i], q = blk.conn[npe * e + (i + 1) % npe];
    twice += m.nodes.x0[p] * m.nodes.y0[q] - m.nodes.x0[q] * m.nodes.y0[p];
  }
  return 0.5 * twice;
}

// A body's boundary edges: the element edges seen exactly once, with next[a]
// = the boundary edge leaving node a. Throws SceneError for an edge shared by
// more than two elements or a node that starts two boundary edges.
void boundary_edges(const Body& body, Index bi, const ElementBlock& blk, std::vector<Edge>& edges,
                    std::vector<Edge>& bnd, std::unordered_map<Index, Index>& next) {
  const int npe = nodes_per_element(blk.kind);
  edges.clear();
  for (Index e = body.elem_begin; e < body.elem_end; ++e)
    for (int i = 0; i < npe; ++i) {
      const Index a = blk.conn[npe * e + i], b = blk.conn[npe * e + (i + 1) % npe];
      edges.push_back({std::min(a, b), std::max(a, b), a, b, e});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& p, const Edge& q) {
    return p.lo != q.lo ? p.lo < q.lo : (p.hi != q.hi ? p.hi < q.hi : p.element < q.element);
  });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i > 2)
      throw SceneError("contact: body " + std::to_string(bi) + ": edge (" + std::to_string(edges[i].lo) + ", " +
                       std::to_string(edges[i].hi) + ") is shared by more than two elements");
    if (j - i == 1) {
      if (next.count(edges[i].a))
        throw SceneError("contact: body " + std::to_string(bi) + ": node " + std::to_string(edges[i].a) +
                         " starts two boundary edges (non-manifold boundary)");
      next[edges[i].a] = static_cast<Index>(bnd.size());
      bnd.push_back(edges[i]);
    }
    i = j;
  }
}

// Per-node sums of the adjacent segments' stiffness and size, for the
// boundary-node arrays.
struct NodeSums {
  std::vector<Real> k_sum, size_sum;
  std::vector<int> n_adj;
};

// Appends boundary edge ed of body bi as a segment, with its penalty
// stiffness k = penalty_scale K L^2 / A t (K the in-plane bulk modulus).
void append_segment(const Model& model, const Body& body, Index bi, const ElementBlock& blk, const Edge& ed,
                    Real penalty_scale, Real bulk, BoundarySurface& s, NodeSums& sums) {
  const Real area = element_area0(model, blk, ed.element);
  if (!(area > 0))
    throw SceneError("contact: body " + std::to_string(bi) + ": element " + std::to_string(ed.element) +
                     " has reference area " + std::to_string(area) + " <= 0 (not counter-clockwise?)");
  const Real len = std::hypot(model.nodes.x0[ed.b] - model.nodes.x0[ed.a], model.nodes.y0[ed.b] - model.nodes.y0[ed.a]);
  const Real k = penalty_scale * bulk * len * len / area * model.thickness;
  s.seg_a.push_back(ed.a);
  s.seg_b.push_back(ed.b);
  s.seg_body.push_back(bi);
  s.seg_block.push_back(body.block);
  s.seg_element.push_back(ed.element);
  s.seg_stiffness.push_back(k);
  s.seg_size.push_back(std::sqrt(area));
  s.seg_length0.push_back(len);
  for (Index nd : {ed.a, ed.b}) {
    sums.k_sum[nd] += k;
    sums.size_sum[nd] += std::sqrt(area);
    ++sums.n_adj[nd];
  }
}

// The closed chains of a body's boundary edges: follow next[] from the lowest
// unvisited start node, so the order is deterministic.
void append_chains(const Model& model, const Body& body, Index bi, const ElementBlock& blk,
                   const std::vector<Edge>& bnd, const std::unordered_map<Index, Index>& next, Real penalty_scale,
                   Real bulk, BoundarySurface& s, NodeSums& sums) {
  std::vector<char> used(bnd.size(), 0);
  std::vector<Index> order(bnd.size());
  for (std::size_t i = 0; i < bnd.size(); ++i) order[i] = static_cast<Index>(i);
  std::sort(order.begin(), order.end(), [&](Index p, Index q) { return bnd[p].a < bnd[q].a; });
  for (Index start : order) {
    if (used[start]) continue;
    Index cur = start;
    while (!used[cur]) {
      used[cur] = 1;
      const Edge& ed = bnd[cur];
      append_segment(model, body, bi, blk, ed, penalty_scale, bulk, s, sums);
      auto it = next.find(ed.b);
      if (it == next.end())
        throw SceneError("contact: body " + std::to_string(bi) + ": boundary is not closed at node " +
                         std::to_string(ed.b));
      cur = it->second;
    }
    if (cur != start)
      throw SceneError("contact: body " + std::to_string(bi) + ": boundary chain from node " +
                       std::to_string(bnd[start].a) + " does not close on itself");
    // Chain neighbours: a closed loop, so the first's previous is the last.
    const Index c0 = s.chain_begin.back(), c1 = s.n_segments();
    for (Index k = c0; k < c1; ++k) {
      s.seg_prev.push_back(k == c0 ? c1 - 1 : k - 1);
      s.seg_next.push_back(k + 1 == c1 ? c0 : k + 1);
    }
    s.chain_begin.push_back(s.n_segments());
  }
}

}  // namespace

BoundarySurface extract_boundary(const Model& model, Real penalty_scale) {
  if (!(penalty_scale > 0))
    throw SceneError("contact: penalty_scale = " + std::to_string(penalty_scale) + ": must be > 0 [-]");
  BoundarySurface s;
  const Index nb = model.n_bodies();
  s.body_seg_begin.resize(nb);
  s.body_seg_end.resize(nb);
  s.body_node_begin.resize(nb);
  s.body_node_end.resize(nb);
  s.chain_begin.push_back(0);
  const Index nn = model.nodes.n_nodes();
  NodeSums sums{std::vector<Real>(nn, 0), std::vector<Real>(nn, 0), std::vector<int>(nn, 0)};

  std::vector<Edge> edges;
  for (Index bi = 0; bi < nb; ++bi) {
    const Body& body = model.bodies[bi];
    s.body_seg_begin[bi] = s.n_segments();
    if (body.elem_end <= body.elem_begin) {  // a body without elements has no boundary
      s.body_seg_end[bi] = s.n_segments();
      continue;
    }
    const ElementBlock& blk = model.blocks.at(body.block);
    const auto* mat = std::get_if<LinearElastic>(&model.materials.at(blk.material));
    if (!mat) throw SceneError("contact: body " + std::to_string(bi) + ": material is not linear elastic");
    const PlaneLame lame = plane_lame(*mat, model.plane);
    // In-plane bulk modulus of the 2D model: K = lambda + mu (plane lambda).
    const Real bulk = lame.lambda + lame.mu;
    std::unordered_map<Index, Index> next;  // node -> index into `bnd`
    std::vector<Edge> bnd;
    boundary_edges(body, bi, blk, edges, bnd, next);
    append_chains(model, body, bi, blk, bnd, next, penalty_scale, bulk, s, sums);
    s.body_seg_end[bi] = s.n_segments();
  }

  // Boundary nodes in id order (bodies own contiguous node ranges, so this
  // groups them by body).
  for (Index bi = 0; bi < nb; ++bi) {
    const Body& body = model.bodies[bi];
    s.body_node_begin[bi] = s.n_nodes();
    for (Index nd = body.node_begin; nd < body.node_end; ++nd) {
      if (sums.n_adj[nd] == 0) continue;
      s.node.push_back(nd);
      s.node_stiffness.push_back(sums.k_sum[nd] / sums.n_adj[nd]);
      s.node_size.push_back(sums.size_sum[nd] / sums.n_adj[nd]);
    }
    s.body_node_end[bi] = s.n_nodes();
  }
  // The segments that end and start at each boundary node (s.node is sorted).
  s.node_seg_in.assign(s.node.size(), -1);
  s.node_seg_out.assign(s.node.size(), -1);
  const auto bn_of = [&](Index nd) {
    return static_cast<Index>(std::lower_bound(s.node.begin(), s.node.end(), nd) - s.node.begin());
  };
  for (Index sg = 0; sg < s.n_segments(); ++sg) {
    s.node_seg_out[bn_of(s.seg_a[sg])] = sg;
    s.node_seg_in[bn_of(s.seg_b[sg])] = sg;
  }
  return s;
}

}  // namespace granfem
