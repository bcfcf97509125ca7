// Deformable (meshed) walls (see deformable_wall.hpp).
#include "solver/scene/deformable_wall.hpp"

#include <algorithm>
#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {

namespace {

// The rough strip's outline, counter-clockwise, in cell coordinates: the
// rectangle [0, L] x [-t, 0] whose upper edge carries the half-disks
// (centres on y = 0, chords of about h), mirrored to [gap, gap + t] with the
// half-disks pointing down for the top wall.
Outline rough_strip_outline(const DeformableWallLayout& l) {
  const Real r = l.rough.asperity_radius, t = l.thickness;
  const int n_arc = std::max(4, static_cast<int>(std::ceil(pi * r / l.element_size)));
  Outline p = {{0, -t}, {l.length, -t}, {l.length, 0}};
  for (auto c = l.rough.centres_x.rbegin(); c != l.rough.centres_x.rend(); ++c) {
    for (int j = 0; j <= n_arc; ++j) {  // from angle 0 to pi: right to left over the top
      const Real a = pi * j / n_arc;
      p.push_back({*c + r * std::cos(a), j == 0 || j == n_arc ? 0 : r * std::sin(a)});
    }
  }
  p.push_back({0, 0});
  // Drop repeated corners (an asperity touching the cell end or its neighbour).
  Outline q;
  for (const auto& v : p)
    if (q.empty() || std::hypot(v[0] - q.back()[0], v[1] - q.back()[1]) > 1e-12 * l.length) q.push_back(v);
  if (q.size() > 1 && std::hypot(q.front()[0] - q.back()[0], q.front()[1] - q.back()[1]) <= 1e-12 * l.length)
    q.pop_back();
  if (!l.outer_is_lower) {  // the top wall: y -> wall_y - y reverses the orientation
    for (auto& v : q) v[1] = l.wall_y - v[1];
    std::reverse(q.begin(), q.end());
  } else {
    for (auto& v : q) v[1] += l.wall_y;
  }
  return q;
}

// The report entry of a strip body b.
SceneReport::DeformableWall strip_report(const std::string& name, Index b, const Body& body, Index prescribed,
                                         Real thickness, Real element_size, ElementKind element) {
  SceneReport::DeformableWall r;
  r.name = name;
  r.body = b;
  r.elements = body.elem_end - body.elem_begin;
  r.nodes = body.node_end - body.node_begin;
  r.prescribed_nodes = prescribed;
  r.thickness = thickness;
  r.element_size = element_size;
  r.element = element_kind_name(element);
  return r;
}

}  // namespace

Real mean_boundary_segment(const GrainMesh& mesh) {
  const std::vector<Index> loop = mesh_boundary_loop(mesh);
  Real sum = 0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Index a = loop[k], b = loop[(k + 1) % loop.size()];
    sum += std::hypot(mesh.x[b] - mesh.x[a], mesh.y[b] - mesh.y[a]);
  }
  return loop.empty() ? 0 : sum / static_cast<Real>(loop.size());
}

DeformableWallLayout layout_deformable_wall(const WallSpec& w, const std::string& name, Real wall_y, Real length,
                                            bool periodic_x, Real grain_diameter, Real default_element_size,
                                            Index default_material, Index n_materials,
                                            const MeshQualityLimits& limits) {
  const std::string who = "scene: " + name + " wall (deformable)";
  if (w.kind != WallKind::deformable) throw SceneError(who + ": kind is not deformable");
  if (name != "bottom" && name != "top")
    throw SceneError(who + ": only the top and bottom walls may be deformable; side walls are rigid");
  if (!periodic_x && w.vx != 0)
    throw SceneError(who + ": vx = " + format_number(w.vx) +
                     " m/s in a closed cell (periodic_x false): the strip "
                     "would run into a side wall; use a periodic cell or vx = 0");
  if (!(w.thickness >= 0) || !std::isfinite(w.thickness))
    throw SceneError(who + ": thickness must be >= 0 [m] (0 = automatic), got " + format_number(w.thickness));
  if (w.elements_through < 1)
    throw SceneError(who + ": elements_through must be >= 1, got " + std::to_string(w.elements_through));
  if (!(w.element_size >= 0) || !std::isfinite(w.element_size))
    throw SceneError(who + ": element_size must be >= 0 [m] (0 = automatic), got " + format_number(w.element_size));
  DeformableWallLayout l;
  l.material = w.material >= 0 ? w.material : default_material;
  if (l.material < 0 || l.material >= n_materials)
    throw SceneError(who + ": material " + std::to_string(l.material) + " not in the " + std::to_string(n_materials) +
                     " materials");
  l.thickness = w.thickness > 0 ? w.thickness : 0.5 * grain_diameter;
  l.length = length;
  const Real h = w.element_size > 0 ? w.element_size : default_element_size;
  if (!(h > 0)) throw SceneError(who + ": no element size (the grain mesh gave none)");
  // Periodic: the period is divided evenly (the strip is exactly one period
  // long); the size is rounded to the nearest divisor of L.
  l.nx = std::max<Index>(1, static_cast<Index>(std::lround(length / h)));
  l.ny = w.elements_through;
  l.rough = layout_rough_wall(w.roughness, grain_diameter, w.asperity_radius, length, periodic_x, name + " wall",
                              w.touching_asperities);
  const Real hx = length / l.nx, hy = l.thickness / l.ny;
  const Real aspect = std::max(hx, hy) / std::min(hx, hy);
  if (l.rough.asperity_radius == 0 && aspect > limits.max_aspect_ratio)  // a rough strip's mesh is checked whole
    throw SceneError(who + ": elements of " + format_number(hx) + " m x " + format_number(hy) +
                     " m (element_size x thickness / "
                     "elements_through) have aspect ratio " +
                     format_number(aspect) + " > " + format_number(limits.max_aspect_ratio) +
                     "; change element_size, thickness or elements_through");
  l.outer_is_lower = name == "bottom";
  l.y0 = l.outer_is_lower ? wall_y - l.thickness : wall_y;
  l.element_size = h;
  l.wall_y = wall_y;
  return l;
}

SceneReport::DeformableWall add_deformable_wall(Model& model, const WallSpec& w, const std::string& name,
                                                const DeformableWallLayout& l, const MeshQualityLimits& limits) {
  if (l.rough.asperity_radius > 0) {
    const std::string who = "scene: " + name + " wall (deformable, rough)";
    GrainMesh mesh = mesh_outline(rough_strip_outline(l), l.element_size, w.element != ElementKind::tri3, who);
    check_mesh_quality(mesh, limits, who);
    // Outer face: the nodes Gmsh put on the line y = outer (its scaling to
    // units of h leaves them within round-off of it): snapped onto it.
    const Real outer = l.outer_is_lower ? l.y0 : l.y0 + l.thickness;
    const Real tol = 1e-9 * l.thickness;
    for (Real& y : mesh.y)
      if (std::abs(y - outer) <= tol) y = outer;
    const Index b = add_grain(model, mesh, 0, 0, 0, w.element, l.material, w.group, "deformable_wall");
    const Body& body = model.bodies[b];
    Nodes& nd = model.nodes;
    Index n_outer = 0;
    for (Index i = body.node_begin; i < body.node_end; ++i) {
      nd.vx[i] = w.vx;
      nd.vy[i] = w.vy;
      if (nd.y[i] != outer) continue;
      PrescribedVelocity p;
      p.node = i;
      p.fix_x = p.fix_y = true;
      p.vx = w.vx;
      p.vy = w.vy;
      model.prescribed.push_back(p);
      ++n_outer;
    }
    if (n_outer < 2) throw SceneError(who + ": Gmsh put fewer than two nodes on the outer face");
    return strip_report(name, b, body, n_outer, l.thickness, l.element_size, w.element);
  }
  RectangleMeshSpec rs;
  rs.x0 = 0;
  rs.y0 = l.y0;
  rs.lx = l.length;
  rs.ly = l.thickness;
  rs.nx = l.nx;
  rs.ny = l.ny;
  rs.kind = w.element;
  rs.material = l.material;
  rs.group = w.group;
  const Index b = add_rectangle_body(model, rs);
  Body& body = model.bodies[b];
  body.shape = "deformable_wall";
  // Zeroed stress state for the new elements (as add_grain does).
  ElementBlock& blk = model.blocks[body.block];
  const std::size_t n_points = static_cast<std::size_t>(points_per_element(blk.kind)) * blk.n_elements();
  for (auto* v : {&blk.sxx, &blk.syy, &blk.sxy, &blk.szz}) v->resize(n_points, 0);

  // Exact faces: node (i, j) = node_begin + j (nx + 1) + i; the top row is
  // set to y0 + t (y0 + ny (t / ny) may differ from it in the last bit), so
  // the inner face lies exactly on the wall line.
  Nodes& nd = model.nodes;
  const Index row = l.nx + 1;
  const Index lower = body.node_begin, upper = body.node_begin + l.ny * row;
  for (Index i = 0; i < row; ++i) {
    nd.y0[lower + i] = nd.y[lower + i] = l.y0;
    nd.y0[upper + i] = nd.y[upper + i] = l.y0 + l.thickness;
  }
  const Index outer = l.outer_is_lower ? lower : upper;
  for (Index i = 0; i < row; ++i) {
    PrescribedVelocity p;
    p.node = outer + i;
    p.fix_x = p.fix_y = true;
    p.vx = w.vx;
    p.vy = w.vy;
    model.prescribed.push_back(p);
  }
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    nd.vx[i] = w.vx;
    nd.vy[i] = w.vy;
  }

  return strip_report(name, b, body, row, l.thickness, l.length / l.nx, w.element);
}

}  // namespace granfem
