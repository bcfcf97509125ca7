// Diamond, triangle, rectangle and regular-polygon grain meshes, the quad to
// triangle split, and the dispatcher from a GrainKindSpec to a checked mesh
// (see grain_shapes.hpp).
#include "solver/scene/grain_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "solver/core/errors.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/mesh/outline_mesh.hpp"

namespace granfem {

namespace {

using Point = std::array<Real, 2>;

// Collects nodes with exact sharing: the structured patches below place a
// shared node by the same arithmetic on both sides of a patch edge only up to
// rounding, so nodes are merged on a grid of `tol` [m].
class NodeMerger {
 public:
  explicit NodeMerger(Real tol) : tol_(tol) {}
  Index node(GrainMesh& m, Real x, Real y) {
    const auto key = std::make_pair(std::llround(x / tol_), std::llround(y / tol_));
    const auto it = ids_.find(key);
    if (it != ids_.end()) return it->second;
    const Index id = static_cast<Index>(m.x.size());
    m.x.push_back(x);
    m.y.push_back(y);
    ids_.emplace(key, id);
    return id;
  }

 private:
  Real tol_;
  std::map<std::pair<long long, long long>, Index> ids_;
};

// Meshes the bilinear patch p0 p1 p2 p3 (counter-clockwise) with nu x nv quads.
void add_bilinear_patch(GrainMesh& m, NodeMerger& merger, const Point& p0, const Point& p1, const Point& p2,
                        const Point& p3, int nu, int nv) {
  std::vector<Index> ids((nu + 1) * (nv + 1));
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const Real u = static_cast<Real>(i) / nu, v = static_cast<Real>(j) / nv;
      const Real w0 = (1 - u) * (1 - v), w1 = u * (1 - v), w2 = u * v, w3 = (1 - u) * v;
      ids[j * (nu + 1) + i] = merger.node(m, w0 * p0[0] + w1 * p1[0] + w2 * p2[0] + w3 * p3[0],
                                          w0 * p0[1] + w1 * p1[1] + w2 * p2[1] + w3 * p3[1]);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      m.conn.insert(m.conn.end(), {ids[j * (nu + 1) + i], ids[j * (nu + 1) + i + 1], ids[(j + 1) * (nu + 1) + i + 1],
                                   ids[(j + 1) * (nu + 1) + i]});
}

// Uniform subdivision of triangle a b c (counter-clockwise) into n^2 triangles.
void add_subdivided_triangle(GrainMesh& m, NodeMerger& merger, const Point& a, const Point& b, const Point& c, int n) {
  // Node (i, j), i + j <= n, at a + (i/n)(b - a) + (j/n)(c - a).
  const auto id = [&](int i, int j) {
    const Real u = static_cast<Real>(i) / n, v = static_cast<Real>(j) / n;
    return merger.node(m, a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]), a[1] + u * (b[1] - a[1]) + v * (c[1] - a[1]));
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      m.conn.insert(m.conn.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
      if (i + j + 1 < n) m.conn.insert(m.conn.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
}

// A polygon or outline kind through Gmsh: at the kind's element size when it
// gives one, else at its element count (default: the round grain's).
GrainMesh mesh_gmsh_kind(const Outline& poly, const GrainKindSpec& kind, bool tri, const std::string& who) {
  if (kind.element_size > 0)
    return mesh_outline(poly, kind.element_size, !tri, who);
  const Index target = kind.elements > 0 ? kind.elements : default_element_count(kind.refine, tri);
  return mesh_outline_for_count(poly, target, !tri, who);
}

void check_area_refine(Real area, int refine, const char* who) {
  if (!(area > 0) || !std::isfinite(area))
    throw SceneError(std::string(who) + ": grain area must be > 0 [m^2], got " + std::to_string(area));
  if (refine < 1 || refine > 64)
    throw SceneError(std::string(who) + ": refine must be in [1, 64], got " + std::to_string(refine));
}

}  // namespace

GrainMesh quads_to_triangles(const GrainMesh& q) {
  if (q.nodes_per_element != 4) return q;
  GrainMesh t;
  t.x = q.x;
  t.y = q.y;
  t.nodes_per_element = 3;
  for (Index e = 0; e < q.n_elements(); ++e) {
    const Index a = q.conn[4 * e], b = q.conn[4 * e + 1], c = q.conn[4 * e + 2], d = q.conn[4 * e + 3];
    // Split along the shorter diagonal: it keeps the larger minimum angle.
    const Real ac = std::hypot(q.x[c] - q.x[a], q.y[c] - q.y[a]);
    const Real bd = std::hypot(q.x[d] - q.x[b], q.y[d] - q.y[b]);
    if (ac <= bd)
      t.conn.insert(t.conn.end(), {a, b, c, a, c, d});
    else
      t.conn.insert(t.conn.end(), {a, b, d, b, c, d});
  }
  return t;
}

Index default_element_count(int refine, bool triangles) {
  const Index r = std::max(1, refine);
  return (triangles ? 128 : 64) * r * r;
}

Real default_element_size(Real area, int refine) { return std::sqrt(4 * area / pi) / (6.0 * std::max(1, refine)); }

GrainMesh mesh_diamond(Real area, Real acute_angle, int refine, bool triangles) {
  check_area_refine(area, refine, "mesh_diamond");
  if (!(acute_angle > 0) || acute_angle > pi / 2 + 1e-12)
    throw SceneError("mesh_diamond: acute angle must be in (0, pi/2] [rad], got " + std::to_string(acute_angle));
  // Rhombus of side s: area = s^2 sin(alpha); half-diagonals s cos(alpha/2)
  // (on x) and s sin(alpha/2) (on y).
  const Real s = std::sqrt(area / std::sin(acute_angle));
  const Real p = s * std::cos(acute_angle / 2), q = s * std::sin(acute_angle / 2);
  GrainMesh m;
  NodeMerger merger(1e-9 * s);
  // Parallelogram patch: every element is the rhombus scaled by 1/(3 refine).
  add_bilinear_patch(m, merger, {0, -q}, {p, 0}, {0, q}, {-p, 0}, 3 * refine, 3 * refine);
  return triangles ? quads_to_triangles(m) : m;
}

GrainMesh mesh_triangle(Real area, int refine, bool triangles) {
  check_area_refine(area, refine, "mesh_triangle");
  // Equilateral triangle of side a: area = sqrt(3)/4 a^2; circumradius a/sqrt(3).
  const Real a = std::sqrt(4 * area / std::sqrt(3.0));
  const Real rc = a / std::sqrt(3.0);
  Point v[3], mid[3];
  for (int k = 0; k < 3; ++k) {
    const Real th = pi / 2 + 2 * pi * k / 3;  // counter-clockwise, vertex 0 on +y
    v[k] = {rc * std::cos(th), rc * std::sin(th)};
  }
  for (int k = 0; k < 3; ++k) mid[k] = {(v[k][0] + v[(k + 1) % 3][0]) / 2, (v[k][1] + v[(k + 1) % 3][1]) / 2};
  const Point c{0, 0};
  GrainMesh m;
  NodeMerger merger(1e-9 * a);
  if (triangles) {
    // Centroid split: 6 triangles (30-60-90 deg), each subdivided refine^2.
    m.nodes_per_element = 3;
    for (int k = 0; k < 3; ++k) {
      add_subdivided_triangle(m, merger, c, v[k], mid[k], refine);
      add_subdivided_triangle(m, merger, c, mid[k], v[(k + 1) % 3], refine);
    }
  } else {
    // Three kites (vertex, midpoint, centroid, midpoint; angles 60-90-120-90
    // deg), each 2 refine x 2 refine quads.
    for (int k = 0; k < 3; ++k)
      add_bilinear_patch(m, merger, v[k], mid[(k + 2) % 3], c, mid[k], 2 * refine, 2 * refine);
    // (v[k], mid[k-1], c, mid[k]) runs clockwise; reverse each quad's corners.
    for (Index e = 0; e < m.n_elements(); ++e) std::reverse(m.conn.begin() + 4 * e, m.conn.begin() + 4 * e + 4);
  }
  return m;
}

GrainMesh mesh_rectangle(Real area, Real aspect, Real element_size, bool triangles) {
  check_area_refine(area, 1, "mesh_rectangle");
  if (!(aspect >= 1) || !std::isfinite(aspect))
    throw SceneError("mesh_rectangle: aspect ratio must be >= 1, got " + std::to_string(aspect));
  if (!(element_size > 0))
    throw SceneError("mesh_rectangle: element size must be > 0 [m], got " + std::to_string(element_size));
  const Real lx = std::sqrt(area * aspect), ly = std::sqrt(area / aspect);
  // At least 2 elements across the short side (bending of a one-point quad
  // strip is otherwise carried by hourglass control alone).
  const int ny = std::max(2, static_cast<int>(std::lround(ly / element_size)));
  const int nx = std::max(2, static_cast<int>(std::lround(lx / element_size)));
  GrainMesh m;
  NodeMerger merger(1e-9 * lx);
  add_bilinear_patch(m, merger, {-lx / 2, -ly / 2}, {lx / 2, -ly / 2}, {lx / 2, ly / 2}, {-lx / 2, ly / 2}, nx, ny);
  return triangles ? quads_to_triangles(m) : m;
}

std::vector<std::array<Real, 2>> regular_polygon_outline(Real area, int sides) {
  if (sides < 3) throw SceneError("regular polygon: needs >= 3 sides, got " + std::to_string(sides));
  const Real r = round_outer_radius(area, sides);  // circumradius for the exact area
  std::vector<std::array<Real, 2>> p(sides);
  for (int k = 0; k < sides; ++k) p[k] = {r * std::cos(2 * pi * k / sides), r * std::sin(2 * pi * k / sides)};
  return p;
}

const char* grain_shape_name(GrainShape shape) {
  switch (shape) {
    case GrainShape::round:
      return "round";
    case GrainShape::diamond:
      return "diamond";
    case GrainShape::triangle:
      return "triangle";
    case GrainShape::rectangle:
      return "rectangle";
    case GrainShape::polygon:
      return "polygon";
    case GrainShape::outline:
      return "outline";
  }
  return "unknown";
}

GrainMesh make_grain_mesh(const GrainKindSpec& kind, Real area, Index kind_index, const MeshQualityLimits& limits) {
  const std::string who = "grain kind " + std::to_string(kind_index) + " (" + grain_shape_name(kind.shape) + ")";
  const bool tri = kind.element == ElementKind::tri3;
  const Real h = kind.element_size > 0 ? kind.element_size : default_element_size(area, kind.refine);
  GrainMesh m;
  try {
    switch (kind.shape) {
      case GrainShape::round:
        m = mesh_round(area, kind.refine);
        if (tri) m = quads_to_triangles(m);
        break;
      case GrainShape::diamond:
        m = mesh_diamond(area, kind.diamond_angle, kind.refine, tri);
        break;
      case GrainShape::triangle:
        m = mesh_triangle(area, kind.refine, tri);
        break;
      case GrainShape::rectangle:
        m = mesh_rectangle(area, kind.aspect_ratio, h, tri);
        break;
      case GrainShape::polygon:
        m = mesh_gmsh_kind(regular_polygon_outline(area, kind.sides), kind, tri, who);
        break;
      case GrainShape::outline: {
        check_simple_polygon(kind.outline, who);
        m = mesh_gmsh_kind(normalise_outline(kind.outline, area), kind, tri, who);
        break;
      }
    }
  } catch (const SceneError& e) {
    const std::string what = e.what();
    if (what.rfind(who, 0) == 0) throw;
    throw SceneError(who + ": " + what);
  }
  // Centroid exactly at the origin (the packing and rigid placement assume it).
  Real cx, cy;
  mesh_centroid(m, cx, cy);
  for (auto& x : m.x) x -= cx;
  for (auto& y : m.y) y -= cy;
  check_mesh_quality(m, limits, who);
  return m;
}

}  // namespace granfem
