// mesh_round: the paper's O-grid disk (Kabir & Lovell 2008: 64 quads per round
// grain). Area, element count, orientation, node sharing and convergence of the
// outline to the equal-area circle under refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"

namespace granfem {
namespace {

constexpr Real paper_area = 4.516e-5;  // 0.07 in^2 [m^2]

// Signed area of element e [m^2].
Real signed_area(const GrainMesh& m, Index e) {
  Real a2 = 0;
  for (int c = 0; c < 4; ++c) {
    const Index i = m.conn[4 * e + c], j = m.conn[4 * e + (c + 1) % 4];
    a2 += m.x[i] * m.y[j] - m.x[j] * m.y[i];
  }
  return a2 / 2;
}

// Boundary nodes: those on an edge used by exactly one element.
std::set<Index> boundary_nodes(const GrainMesh& m) {
  std::map<std::pair<Index, Index>, int> edges;
  for (Index e = 0; e < m.n_elements(); ++e)
    for (int c = 0; c < 4; ++c) {
      Index i = m.conn[4 * e + c], j = m.conn[4 * e + (c + 1) % 4];
      edges[{std::min(i, j), std::max(i, j)}]++;
    }
  std::set<Index> b;
  for (const auto& [edge, count] : edges) {
    EXPECT_LE(count, 2) << "edge shared by more than two elements";
    if (count == 1) {
      b.insert(edge.first);
      b.insert(edge.second);
    }
  }
  return b;
}

TEST(DiskMesh, DefaultHas64QuadsAsInThePaper) {
  const GrainMesh m = mesh_round(paper_area);
  EXPECT_EQ(m.nodes_per_element, 4);
  EXPECT_EQ(m.n_elements(), 64);
  // O-grid node count: (n+1)^2 square nodes + m rings of 4n, n = 4, m = 3.
  EXPECT_EQ(m.n_nodes(), 25 + 3 * 16);
}

TEST(DiskMesh, ElementCountScalesWithRefineSquared) {
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(mesh_round(paper_area, r).n_elements(), 64 * r * r);
}

TEST(DiskMesh, AreaWithinHalfPercentAndExactUnderRefinement) {
  // The requirement is 0.5 %. By construction (outer nodes on the radius that makes
  // the boundary polygon's area exact) the error is rounding only: 1e-12 leaves
  // room for ~1e3 ulp of summation over 64 r^2 shoelace terms.
  for (int r = 1; r <= 4; ++r) {
    const Real a = mesh_area(mesh_round(paper_area, r));
    EXPECT_LT(std::abs(a / paper_area - 1), 0.005) << "refine " << r;
    EXPECT_LT(std::abs(a / paper_area - 1), 1e-12) << "refine " << r;
  }
}

TEST(DiskMesh, EveryElementCounterClockwiseAndCentroidAtOrigin) {
  for (int r = 1; r <= 3; ++r) {
    const GrainMesh m = mesh_round(paper_area, r);
    for (Index e = 0; e < m.n_elements(); ++e) EXPECT_GT(signed_area(m, e), 0) << "element " << e;
    Real cx, cy;
    mesh_centroid(m, cx, cy);
    const Real d = std::sqrt(paper_area / pi);
    // Symmetric mesh: centroid at the origin to rounding (1e-12 of d).
    EXPECT_LT(std::abs(cx), 1e-12 * d);
    EXPECT_LT(std::abs(cy), 1e-12 * d);
  }
}

TEST(DiskMesh, OutlineConvergesToEqualAreaCircle) {
  // Outer nodes lie on R_N with (N/2) R_N^2 sin(2 pi/N) = A, so
  // R_N / r_circle - 1 = pi^2 / (3 N^2) + O(N^-4) -> 0 at second order.
  const Real r_circle = std::sqrt(paper_area / pi);
  Real previous = 1;
  for (int r = 1; r <= 4; ++r) {
    const GrainMesh m = mesh_round(paper_area, r);
    const std::set<Index> b = boundary_nodes(m);
    EXPECT_EQ(static_cast<int>(b.size()), 16 * r) << "boundary ring must have 4n nodes";
    Real max_dev = 0;
    for (Index i : b) max_dev = std::max(max_dev, std::abs(std::hypot(m.x[i], m.y[i]) / r_circle - 1));
    const int n = 16 * r;
    // Leading term within 1.5 %: with x = 2 pi/N the next term of
    // sqrt(x / sin x) - 1 is (7/720 - 1/288) x^4, 0.075 x^2 = 1.2 % of the
    // leading x^2/12 at N = 16 and less for finer meshes.
    const Real leading = pi * pi / (3.0 * n * n);
    EXPECT_NEAR(max_dev, leading, 0.015 * leading) << "refine " << r;
    // Second order: doubling the refinement divides the deviation by ~4 (> 3.5).
    if (r == 2 || r == 4) {
      EXPECT_LT(max_dev, previous / 3.5) << "refine " << r;
    }
    if (r == 1 || r == 2) previous = max_dev;
  }
}

TEST(DiskMesh, RejectsBadInput) {
  EXPECT_THROW(mesh_round(0.0), SceneError);
  EXPECT_THROW(mesh_round(-1.0), SceneError);
  EXPECT_THROW(mesh_round(paper_area, 0), SceneError);
}

}  // namespace
}  // namespace granfem
