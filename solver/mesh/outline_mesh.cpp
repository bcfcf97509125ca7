// Simple-polygon checks and normalisation, and meshing of an outline by Gmsh
// (see outline_mesh.hpp).
#include "solver/mesh/outline_mesh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "solver/core/errors.hpp"

namespace granfem {

Real outline_signed_area(const Outline& poly) {
  Real a2 = 0;  // shoelace formula
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % n];
    a2 += p[0] * q[1] - q[0] * p[1];
  }
  return a2 / 2;
}

namespace {

// Orientation of the triangle (a, b, c): > 0 counter-clockwise.
Real orient(const std::array<Real, 2>& a, const std::array<Real, 2>& b, const std::array<Real, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

bool on_segment(const std::array<Real, 2>& a, const std::array<Real, 2>& b, const std::array<Real, 2>& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
         p[1] <= std::max(a[1], b[1]);
}

// Closed segments ab and cd touch or cross (standard orientation test,
// e.g. Cormen et al., Introduction to Algorithms, sec. 33.1).
bool segments_intersect(const std::array<Real, 2>& a, const std::array<Real, 2>& b, const std::array<Real, 2>& c,
                        const std::array<Real, 2>& d) {
  const Real d1 = orient(c, d, a), d2 = orient(c, d, b);
  const Real d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

}  // namespace

void check_simple_polygon(const Outline& poly, const std::string& who) {
  const std::size_t n = poly.size();
  if (n < 3) throw SceneError(who + ": outline needs at least 3 corners, got " + std::to_string(n));
  for (const auto& p : poly)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw SceneError(who + ": outline has a non-finite corner");
  for (std::size_t i = 0; i < n; ++i)
    if (poly[i] == poly[(i + 1) % n])
      throw SceneError(who + ": outline corners " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                       " coincide");
  // Every pair of non-adjacent edges must be disjoint (O(n^2); outlines are small).
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a corner
      if (segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        throw SceneError(who + ": outline is not simple: edge " + std::to_string(i) + " meets edge " +
                         std::to_string(j));
    }
  if (outline_signed_area(poly) == 0) throw SceneError(who + ": outline has zero area");
  // Compactness P^2 / (4 pi A): 1 for a disk, 7.0 for the thinnest rectangle a
  // config may ask for (aspect 20). Gmsh 4.8's 2D mesher throws from inside
  // its OpenMP region on slivers (a 400:1 triangle), which ends the process
  // (std::terminate, no exception to catch), and spends seconds on spikes it
  // then meshes into triangles the quality checks refuse: refused here, with
  // a bound 7 times the thinnest rectangle's.
  constexpr Real max_compactness = 50;
  Real perimeter = 0;
  for (std::size_t i = 0; i < n; ++i)
    perimeter += std::hypot(poly[(i + 1) % n][0] - poly[i][0], poly[(i + 1) % n][1] - poly[i][1]);
  const Real compactness = perimeter * perimeter / (4 * pi * std::abs(outline_signed_area(poly)));
  if (!(compactness <= max_compactness))
    throw SceneError(who + ": outline is too thin to mesh: perimeter^2 / (4 pi area) = " +
                     std::to_string(compactness) + ", allowed <= " + std::to_string(max_compactness) +
                     " (a disk has 1, a 20:1 rectangle 7)");
}

Outline normalise_outline(const Outline& poly, Real area) {
  Outline p = poly;
  Real a = outline_signed_area(p);
  if (a < 0) {
    std::reverse(p.begin(), p.end());
    a = -a;
  }
  // Polygon centroid from the shoelace first moments.
  Real cx = 0, cy = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    const Real cr = u[0] * v[1] - v[0] * u[1];
    cx += (u[0] + v[0]) * cr;
    cy += (u[1] + v[1]) * cr;
  }
  cx /= 6 * a;
  cy /= 6 * a;
  const Real s = std::sqrt(area / a);  // area scales with the square of length
  for (auto& q : p) q = {(q[0] - cx) * s, (q[1] - cy) * s};
  return p;
}

namespace {

// Serialises every use of Gmsh's global state in this process.
std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

// Initialises Gmsh quietly for one call and always finalises it, also when
// meshing throws, so that no Gmsh state outlives the call.
struct GmshSession {
  GmshSession() {
    gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 0);
    // One meshing thread: the scene build is single-threaded and Gmsh's
    // threaded 2D meshers are not needed for one small surface.
    gmsh::option::setNumber("General.NumThreads", 1);
    gmsh::option::setNumber("Mesh.MaxNumThreads2D", 1);
    // Gmsh's default AbortOnError after initialize is 2 (throw); keep errors
    // as C++ exceptions that we rethrow as SceneError.
  }
  ~GmshSession() { gmsh::finalize(); }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

// Segments per outline edge at target size h: round(length / h), at least
// one, with an even total. An all-quad mesh needs an even number of boundary
// edges (each quad has 4 edges, each interior edge is shared by two), and with
// an even boundary Blossom's perfect matching recombines every triangle
// (Remacle et al., IJNME 89 (2012) 1102-1119). The extra segment goes to the
// edge whose segments are longest.
std::vector<int> edge_segments(const Outline& poly, Real h, bool even) {
  const std::size_t n = poly.size();
  std::vector<int> seg(n);
  std::vector<Real> len(n);
  int total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % n];
    len[i] = std::hypot(q[0] - p[0], q[1] - p[1]);
    seg[i] = std::max(1, static_cast<int>(std::lround(len[i] / h)));
    total += seg[i];
  }
  if (even && total % 2 == 1) {
    std::size_t worst = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (len[i] / seg[i] > len[worst] / seg[worst]) worst = i;
    ++seg[worst];
  }
  return seg;
}

// One Gmsh meshing of the outline at size h. quads:
// recombined, by Blossom (one quad per two triangles) or, full_quad, by
// Blossom full-quad (every element split into quads: half the size). Returns
// the mesh, or an empty one with `leftover` set to the triangles a quad
// recombination left.
GrainMesh gmsh_outline(const Outline& poly, Real h, bool quads, bool full_quad, const std::string& who,
                       std::size_t& leftover) {
  leftover = 0;
  GrainMesh mesh;
  std::lock_guard<std::mutex> lock(gmsh_mutex());
  try {
    GmshSession session;
    gmsh::model::add("granfem_outline");
    // Gmsh meshes in model units; metres at grain size (1e-3) are fine for its
    // tolerances, but scaling to O(1) keeps its relative epsilons well away
    // from the geometry. Work in units of h and scale back.
    const Real scale = h;
    std::vector<int> points, lines;
    // Full-quad recombination splits each element in four: it meshes at 2 h.
    const double lc = full_quad ? 2.0 : 1.0;
    for (const auto& p : poly) points.push_back(gmsh::model::geo::addPoint(p[0] / scale, p[1] / scale, 0, lc));
    for (std::size_t i = 0; i < points.size(); ++i)
      lines.push_back(gmsh::model::geo::addLine(points[i], points[(i + 1) % points.size()]));
    // The boundary's segments fixed per edge (uniform along it): the element
    // count follows h, and for quads their total is even (edge_segments).
    std::vector<int> seg = edge_segments(poly, full_quad ? 2 * h : h, quads);
    // Full-quad recombination halves every curve's segments before meshing
    // (and splits them again after); it needs an even count on each.
    if (full_quad)
      for (int& n : seg) n *= 2;
    for (std::size_t i = 0; i < lines.size(); ++i) gmsh::model::geo::mesh::setTransfiniteCurve(lines[i], seg[i] + 1);
    const int loop = gmsh::model::geo::addCurveLoop(lines);
    const int surface = gmsh::model::geo::addPlaneSurface({loop});
    gmsh::model::geo::synchronize();
    gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay triangles
    if (quads) {
      // Blossom recombination (1) of the Frontal-Delaunay triangles into
      // quads, one quad per two triangles: quads of about size h. (The
      // full-quad variant, 3, splits every element into four, halving the
      // size; Gmsh 4.8's Frontal-Delaunay for quads, algorithm 8, crashes in
      // its background-mesh lookup here.)
      gmsh::model::mesh::setRecombine(2, surface);
      gmsh::option::setNumber("Mesh.RecombinationAlgorithm", full_quad ? 3 : 1);
      gmsh::option::setNumber("Mesh.RecombineAll", 1);
    }
    // Laplacian smoothing passes: they even out the element sizes, and the
    // smallest element sets the explicit step.
    gmsh::option::setNumber("Mesh.Smoothing", 10);
    gmsh::option::setNumber("Mesh.ElementOrder", 1);
    gmsh::model::mesh::generate(2);

    std::vector<std::size_t> node_tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, true, false);
    std::unordered_map<std::size_t, std::size_t> where;  // Gmsh tag -> position in node_tags
    for (std::size_t i = 0; i < node_tags.size(); ++i) where[node_tags[i]] = i;

    const int type = quads ? 3 : 2;  // Gmsh element types: 3 = 4-node quad, 2 = 3-node triangle
    const int npe = quads ? 4 : 3;
    std::vector<std::size_t> elem_tags, elem_nodes;
    gmsh::model::mesh::getElementsByType(type, elem_tags, elem_nodes, surface);
    if (elem_tags.empty()) throw SceneError(who + ": Gmsh produced no elements");
    if (quads) {
      std::vector<std::size_t> tri_tags, tri_nodes;
      gmsh::model::mesh::getElementsByType(2, tri_tags, tri_nodes, surface);
      if (!tri_tags.empty()) {
        leftover = tri_tags.size();
        return {};
      }
    }
    // Keep only the nodes the elements use, in first-use order.
    std::unordered_map<std::size_t, Index> local;
    mesh.nodes_per_element = npe;
    for (std::size_t k = 0; k < elem_nodes.size(); ++k) {
      const std::size_t tag = elem_nodes[k];
      auto it = local.find(tag);
      if (it == local.end()) {
        const auto w = where.find(tag);
        if (w == where.end()) throw SceneError(who + ": Gmsh element names an unknown node");
        const Index id = static_cast<Index>(mesh.x.size());
        mesh.x.push_back(coord[3 * w->second] * scale);
        mesh.y.push_back(coord[3 * w->second + 1] * scale);
        it = local.emplace(tag, id).first;
      }
      mesh.conn.push_back(it->second);
    }
    gmsh::model::remove();
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    throw SceneError(who + ": Gmsh failed: " + e.what());
  } catch (...) {
    throw SceneError(who + ": Gmsh failed");
  }

  // Gmsh's plane surfaces are oriented by their normal; make every element
  // counter-clockwise in the xy plane (reverse the corner order if not).
  const int npe = mesh.nodes_per_element;
  for (Index e = 0; e < mesh.n_elements(); ++e) {
    Real a2 = 0;
    for (int c = 0; c < npe; ++c) {
      const Index i = mesh.conn[e * npe + c], j = mesh.conn[e * npe + (c + 1) % npe];
      a2 += mesh.x[i] * mesh.y[j] - mesh.x[j] * mesh.y[i];
    }
    if (a2 < 0) std::reverse(mesh.conn.begin() + e * npe, mesh.conn.begin() + (e + 1) * npe);
  }
  return mesh;
}

}  // namespace

GrainMesh mesh_outline(const Outline& poly, Real h, bool quads, const std::string& who) {
  if (!(h > 0) || !std::isfinite(h)) throw SceneError(who + ": element size must be > 0 [m], got " + std::to_string(h));
  check_simple_polygon(poly, who);
  if (outline_signed_area(poly) <= 0) throw SceneError(who + ": mesh_outline needs a counter-clockwise outline");
  std::size_t leftover = 0;
  GrainMesh m = gmsh_outline(poly, h, quads, false, who, leftover);
  if (leftover == 0) return m;
  // Blossom could not pair every triangle (it happens at sharp corners even
  // on an even boundary): full-quad recombination always gives quads. It
  // meshes at twice the size and splits every element in four.
  m = gmsh_outline(poly, h, quads, true, who, leftover);
  if (leftover > 0)
    throw SceneError(who + ": Gmsh left " + std::to_string(leftover) + " triangles in an all-quad mesh");
  return m;
}

}  // namespace granfem
