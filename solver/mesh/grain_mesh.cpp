// GrainMesh measures (area, centroid, bounding radius) and add_grain, the one
// place where a grain's mesh becomes a body of a Model.
#include "solver/mesh/grain_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "solver/core/errors.hpp"

namespace granfem {

namespace {
// Signed area of element e by the shoelace formula [m^2]; exact for straight
// edges, positive when its corners run counter-clockwise.
Real element_signed_area(const GrainMesh& mesh, Index e) {
  const int npe = mesh.nodes_per_element;
  Real a2 = 0;
  for (int c = 0; c < npe; ++c) {
    const Index i = mesh.conn[e * npe + c], j = mesh.conn[e * npe + (c + 1) % npe];
    a2 += mesh.x[i] * mesh.y[j] - mesh.x[j] * mesh.y[i];
  }
  return a2 / 2;
}
}  // namespace

Real mesh_area(const GrainMesh& mesh) {
  Real a = 0;
  for (Index e = 0; e < mesh.n_elements(); ++e) a += element_signed_area(mesh, e);
  return a;
}

void mesh_centroid(const GrainMesh& mesh, Real& cx, Real& cy) {
  // Per element: centroid of a polygon, sum (p_i + p_j)(p_i x p_j) / (6 A)
  // (the shoelace first moments); summed over elements.
  const int npe = mesh.nodes_per_element;
  Real a = 0, mx = 0, my = 0;
  for (Index e = 0; e < mesh.n_elements(); ++e)
    for (int c = 0; c < npe; ++c) {
      const Index i = mesh.conn[e * npe + c], j = mesh.conn[e * npe + (c + 1) % npe];
      const Real cr = mesh.x[i] * mesh.y[j] - mesh.x[j] * mesh.y[i];
      a += cr / 2;
      mx += (mesh.x[i] + mesh.x[j]) * cr / 6;
      my += (mesh.y[i] + mesh.y[j]) * cr / 6;
    }
  cx = a != 0 ? mx / a : 0;
  cy = a != 0 ? my / a : 0;
}

Real mesh_bounding_radius(const GrainMesh& mesh) {
  Real r2 = 0;
  for (Index i = 0; i < mesh.n_nodes(); ++i) r2 = std::max(r2, mesh.x[i] * mesh.x[i] + mesh.y[i] * mesh.y[i]);
  return std::sqrt(r2);
}

std::vector<Index> mesh_boundary_loop(const GrainMesh& mesh) {
  const int npe = mesh.nodes_per_element;
  // Directed edges; an edge is on the boundary when its reverse is absent.
  std::map<std::pair<Index, Index>, int> directed;
  for (Index e = 0; e < mesh.n_elements(); ++e)
    for (int c = 0; c < npe; ++c) directed[{mesh.conn[e * npe + c], mesh.conn[e * npe + (c + 1) % npe]}]++;
  std::map<Index, Index> next;  // boundary edge start -> end
  for (const auto& [edge, count] : directed) {
    if (directed.count({edge.second, edge.first})) continue;
    if (count != 1 || next.count(edge.first))
      throw SceneError("mesh_boundary_loop: node " + std::to_string(edge.first) +
                       " starts two boundary edges (mesh not a simple disk-like region)");
    next[edge.first] = edge.second;
  }
  if (next.empty()) throw SceneError("mesh_boundary_loop: mesh has no boundary");
  std::vector<Index> loop;
  const Index start = next.begin()->first;
  Index at = start;
  do {
    loop.push_back(at);
    const auto it = next.find(at);
    if (it == next.end()) throw SceneError("mesh_boundary_loop: boundary is not closed");
    at = it->second;
    if (loop.size() > next.size()) throw SceneError("mesh_boundary_loop: boundary does not close");
  } while (at != start);
  if (loop.size() != next.size())
    throw SceneError("mesh_boundary_loop: mesh has " + std::to_string(next.size() - loop.size()) +
                     " boundary edges off the outer loop (a hole or a second piece)");
  return loop;
}

std::vector<std::array<Real, 2>> mesh_boundary_corners(const GrainMesh& mesh) {
  const std::vector<Index> loop = mesh_boundary_loop(mesh);
  const std::size_t n = loop.size();
  std::vector<std::array<Real, 2>> corners;
  for (std::size_t k = 0; k < n; ++k) {
    const Index p = loop[(k + n - 1) % n], i = loop[k], q = loop[(k + 1) % n];
    const Real ax = mesh.x[i] - mesh.x[p], ay = mesh.y[i] - mesh.y[p];
    const Real bx = mesh.x[q] - mesh.x[i], by = mesh.y[q] - mesh.y[i];
    // Collinear within 1e-9 of the edge lengths' product: a node on a straight edge.
    if (std::abs(ax * by - ay * bx) <= 1e-9 * std::hypot(ax, ay) * std::hypot(bx, by)) continue;
    corners.push_back({mesh.x[i], mesh.y[i]});
  }
  return corners;
}

Index add_grain(Model& model, const GrainMesh& mesh, Real cx, Real cy, Real angle, ElementKind kind, Index material,
                Index group, const std::string& shape) {
  const Index body_id = model.n_bodies();
  const std::string who = "add_grain (body " + std::to_string(body_id) + ", " + shape + ")";
  if (mesh.nodes_per_element != nodes_per_element(kind))
    throw SceneError(who + ": mesh has " + std::to_string(mesh.nodes_per_element) +
                     "-node elements but the element kind needs " + std::to_string(nodes_per_element(kind)));
  // The material need not exist yet (tests may add materials afterwards); the
  // solver checks block materials when it is built.
  if (material < 0) throw SceneError(who + ": material index " + std::to_string(material) + " < 0");
  if (group < 0 || group >= static_cast<Index>(model.group_names.size()))
    throw SceneError(who + ": contact group " + std::to_string(group) + " not in the model (" +
                     std::to_string(model.group_names.size()) + " groups)");
  if (mesh.n_elements() == 0 || mesh.conn.size() % mesh.nodes_per_element != 0)
    throw SceneError(who + ": empty or malformed mesh");

  // The block of (kind, material), created when missing.
  Index block_id = -1;
  for (Index b = 0; b < static_cast<Index>(model.blocks.size()); ++b)
    if (model.blocks[b].kind == kind && model.blocks[b].material == material) block_id = b;
  if (block_id < 0) {
    ElementBlock blk;
    blk.kind = kind;
    blk.material = material;
    model.blocks.push_back(std::move(blk));
    block_id = static_cast<Index>(model.blocks.size()) - 1;
  }
  ElementBlock& block = model.blocks[block_id];

  Body body;
  body.node_begin = model.nodes.n_nodes();
  body.block = block_id;
  body.elem_begin = block.n_elements();
  body.group = group;
  body.shape = shape;
  body.area0 = mesh_area(mesh);  // rotation and translation preserve it

  // Rigid placement x = c + Q(angle) x_local: counter-clockwise order is kept.
  const Real c = std::cos(angle), s = std::sin(angle);
  for (Index i = 0; i < mesh.n_nodes(); ++i)
    model.nodes.add(cx + c * mesh.x[i] - s * mesh.y[i], cy + s * mesh.x[i] + c * mesh.y[i], body_id);
  for (Index k : mesh.conn) {
    if (k < 0 || k >= mesh.n_nodes()) throw SceneError(who + ": connectivity names a missing node");
    block.conn.push_back(body.node_begin + k);
  }
  block.body.insert(block.body.end(), mesh.n_elements(), body_id);
  const std::size_t n_points = static_cast<std::size_t>(block.n_elements()) * points_per_element(kind);
  block.sxx.resize(n_points, 0);
  block.syy.resize(n_points, 0);
  block.sxy.resize(n_points, 0);
  block.szz.resize(n_points, 0);

  body.node_end = model.nodes.n_nodes();
  body.elem_end = block.n_elements();
  model.bodies.push_back(std::move(body));
  return body_id;
}

}  // namespace granfem
