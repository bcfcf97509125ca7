// mesh_round: a disk of a given area meshed as an O-grid (a central square
// block and a ring of four curved blocks), as the paper's round grains
// (Kabir & Lovell 2008: 64 four-node elements per round grain).
//
// Layout at refinement r: the central square carries n x n quads (n = 4r) and
// the ring carries 4n x m quads (m = 3r) between the square's perimeter and the
// circle, so a grain has 16 r^2 + 48 r^2 = 64 r^2 quads.
//
// Area: the mesh's boundary is the regular N-gon (N = 4n) of its outer nodes,
// and the interior tiles that polygon exactly, so the mesh area is the polygon
// area (N/2) R^2 sin(2 pi / N). We put the outer nodes on the circle of the
// radius R that makes that polygon's area the requested one; the mesh area is
// then exact (to rounding) at every refinement, and the outline converges to
// the equal-area circle radius sqrt(A/pi) as R - sqrt(A/pi) = O(N^-2).
#include <cmath>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"

namespace granfem {

Real round_outer_radius(Real area, int n_boundary) {
  // Regular N-gon area (N/2) R^2 sin(2 pi/N) = area  =>  R.
  const Real n = static_cast<Real>(n_boundary);
  return std::sqrt(2 * area / (n * std::sin(2 * pi / n)));
}

GrainMesh mesh_round(Real area, int refine) {
  if (!(area > 0) || !std::isfinite(area))
    throw SceneError("mesh_round: grain area must be > 0 [m^2], got " + std::to_string(area));
  if (refine < 1 || refine > 64)
    throw SceneError("mesh_round: refine must be in [1, 64], got " + std::to_string(refine));

  const int n = 4 * refine;  // quads per side of the central square
  const int m = 3 * refine;  // radial layers of the ring
  const int n_ring = 4 * n;  // nodes per ring = boundary polygon's corner count
  const Real R = round_outer_radius(area, n_ring);
  // Half-width of the central square, a = 0.35 R: over a = 0.30 ... 0.50 R
  // at refine 1 it gives the largest smallest characteristic length (element
  // area / longest diagonal, 0.055 d, which sets the explicit stable step;
  // 0.050 d at 0.45 R, 0.046 d at 0.50 R) with the ring's aspect ratio 2.3
  // (3.2 at 0.45 R) and angles 63-135 deg (135 deg where three quads meet at
  // each square corner, inherent to an O-grid).
  const Real a = 0.35 * R;

  GrainMesh mesh;
  mesh.nodes_per_element = 4;
  // Central square grid nodes, (n+1)^2, id = j * (n+1) + i.
  const auto grid_id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      mesh.x.push_back(-a + 2 * a * i / n);
      mesh.y.push_back(-a + 2 * a * j / n);
    }
  // Ring 0 is the square's perimeter, walked counter-clockwise from the corner
  // (a, -a): side x = a upwards, y = a leftwards, x = -a downwards, y = -a rightwards.
  const auto perimeter_grid = [n, &grid_id](int k) {
    const int side = k / n, s = k % n;
    switch (side) {
      case 0:
        return grid_id(n, s);
      case 1:
        return grid_id(n - s, n);
      case 2:
        return grid_id(0, n - s);
      default:
        return grid_id(s, 0);
    }
  };
  std::vector<Index> ring_prev(n_ring), ring_cur(n_ring);
  for (int k = 0; k < n_ring; ++k) ring_prev[k] = perimeter_grid(k);

  // Ring j (1..m) node k: straight blend between the square's perimeter node
  // and the circle node at the equal angle -pi/4 + 2 pi k / N, so that the
  // square's corners map to the diagonals and the outer ring is a regular N-gon.
  for (int j = 1; j <= m; ++j) {
    const Real t = static_cast<Real>(j) / m;
    for (int k = 0; k < n_ring; ++k) {
      const Index p = perimeter_grid(k);
      const Real theta = -pi / 4 + 2 * pi * k / n_ring;
      const Real cx = R * std::cos(theta), cy = R * std::sin(theta);
      ring_cur[k] = static_cast<Index>(mesh.x.size());
      mesh.x.push_back((1 - t) * mesh.x[p] + t * cx);
      mesh.y.push_back((1 - t) * mesh.y[p] + t * cy);
    }
    // Quads between ring j-1 (inner) and ring j (outer): inner k, outer k,
    // outer k+1, inner k+1 is counter-clockwise (outward, then along the
    // counter-clockwise ring direction, then inward).
    for (int k = 0; k < n_ring; ++k) {
      const int k1 = (k + 1) % n_ring;
      mesh.conn.insert(mesh.conn.end(), {ring_prev[k], ring_cur[k], ring_cur[k1], ring_prev[k1]});
    }
    ring_prev = ring_cur;
  }
  // Central square quads, counter-clockwise (x right, y up).
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      mesh.conn.insert(mesh.conn.end(), {grid_id(i, j), grid_id(i + 1, j), grid_id(i + 1, j + 1), grid_id(i, j + 1)});
  return mesh;
}

}  // namespace granfem
