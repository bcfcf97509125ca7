// An outline's mesh sized for the explicit step (see outline_mesh.hpp): the
// element count of the round grain of the same area rather than a size.
//
// The explicit step is set by the smallest element (Courant: dt <= l / c_d),
// and the cost of a simulated second by element count / dt. A grain of any
// shape meshed with the round O-grid's count (64 quads at the paper's area)
// has elements of the O-grid's mean size, so its step and its cost per step
// match the disk's; Gmsh's size field does not map a target size to a count
// exactly (the frontal mesher and the recombination both shift it), so the
// size is corrected from the count a few times.
#include <cmath>
#include <cstdlib>
#include <utility>

#include "solver/core/errors.hpp"
#include "solver/mesh/outline_mesh.hpp"

namespace granfem {

namespace {

// Turning angle of the counter-clockwise polygon at corner i [rad]: pi minus
// the interior angle, 0 on a straight edge.
Real turning_angle(const Outline& p, std::size_t i) {
  const std::size_t n = p.size();
  const auto& a = p[(i + n - 1) % n];
  const auto& b = p[i];
  const auto& c = p[(i + 1) % n];
  const Real ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
  return std::abs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy));
}

Real edge_length(const Outline& p, std::size_t i) {
  const auto& a = p[i];
  const auto& b = p[(i + 1) % p.size()];
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}

}  // namespace

Outline coarsen_outline(const Outline& poly, Real h) {
  // Every corner is a mesh node, so corners closer than the element size
  // force elements smaller than it, and the smallest element sets the step.
  // A sampled curve (an ellipse's 40 points) has such corners where it bends
  // gently; they are dropped, gentlest first, while the turn there is below
  // kMaxTurn and an edge beside it is shorter than h / 2. Real corners (an
  // L's 90 deg, a pentagon's 72, a star's points and notches) turn more and
  // stay. 40 deg: the 40-point 4:1 ellipse's tips turn 36 deg over 0.3 mm
  // edges, and kept they set 0.57x the round grain's step (0.76x dropped;
  // bench shapes).
  constexpr Real kMaxTurn = 40 * pi / 180;
  Outline p = poly;
  const Real area = outline_signed_area(poly);
  while (p.size() > 3) {
    std::size_t best = p.size();
    Real best_turn = kMaxTurn;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Real shorter = std::min(edge_length(p, (i + p.size() - 1) % p.size()), edge_length(p, i));
      const Real t = turning_angle(p, i);
      if (shorter < h / 2 && t < best_turn) {
        best = i;
        best_turn = t;
      }
    }
    if (best == p.size()) break;
    Outline q = p;
    q.erase(q.begin() + static_cast<std::ptrdiff_t>(best));
    try {
      check_simple_polygon(q, "coarsen_outline");
    } catch (const SceneError&) {
      break;  // dropping it would make the outline cross itself: keep what we have
    }
    p = std::move(q);
  }
  // The chords cut the bends: scale back to the outline's area (about the
  // centroid, as normalise_outline does).
  return p.size() == poly.size() ? p : normalise_outline(p, area);
}

Real mesh_mean_element_size(const GrainMesh& mesh) {
  return mesh.n_elements() > 0 ? std::sqrt(std::abs(mesh_area(mesh)) / mesh.n_elements()) : 0;
}

GrainMesh mesh_outline_for_count(const Outline& poly, Index target, bool quads, const std::string& who) {
  if (target < 1) throw SceneError(who + ": target element count must be >= 1, got " + std::to_string(target));
  const Real area = std::abs(outline_signed_area(poly));
  // First guess: elements of the target's mean area, as squares (quads) or
  // equilateral triangles (area sqrt(3)/4 h^2).
  Real h = quads ? std::sqrt(area / target) : std::sqrt(area / (target * std::sqrt(3.0) / 4));
  GrainMesh best;
  Index best_miss = -1;
  // Four passes: the count moves by ~ (h_old / h_new)^2 and settles within a
  // few per cent in two or three (measured on the bench's shapes).
  for (int pass = 0; pass < 4; ++pass) {
    GrainMesh m = mesh_outline(coarsen_outline(poly, h), h, quads, who);
    const Index n = m.n_elements();
    const Index miss = std::abs(n - target);
    if (best_miss < 0 || miss < best_miss) {
      best = std::move(m);
      best_miss = miss;
    }
    if (20 * miss <= target) break;  // within 5 %
    h *= std::sqrt(static_cast<Real>(n) / target);
  }
  return best;
}

}  // namespace granfem
