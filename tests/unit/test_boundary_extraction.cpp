// Boundary extraction: closed counter-clockwise chains with outward normals,
// the penalty stiffness rule, and a loud error on a non-manifold boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

Model steel() {
  Model m;
  m.materials = {LinearElastic{210e9, 0.294, 7850}};
  return m;
}

// Area enclosed by a chain (shoelace over its segments) [m^2].
Real chain_area(const Model& m, const BoundarySurface& s, Index c) {
  Real twice = 0;
  for (Index i = s.chain_begin[c]; i < s.chain_begin[c + 1]; ++i) {
    const Index a = s.seg_a[i], b = s.seg_b[i];
    twice += m.nodes.x0[a] * m.nodes.y0[b] - m.nodes.x0[b] * m.nodes.y0[a];
  }
  return 0.5 * twice;
}

TEST(BoundaryExtraction, RectangleIsOneClosedCounterClockwiseChain) {
  Model m = steel();
  RectangleMeshSpec r;
  r.lx = 3e-3;
  r.ly = 2e-3;
  r.nx = 3;
  r.ny = 2;
  add_rectangle_body(m, r);
  const BoundarySurface s = extract_boundary(m, 0.1);
  ASSERT_EQ(s.n_segments(), 10);  // 2 (3 + 2) edges on the perimeter
  ASSERT_EQ(s.n_chains(), 1);
  EXPECT_EQ(s.n_nodes(), 10);
  Real perimeter = 0;
  for (Index i = 0; i < s.n_segments(); ++i) {
    EXPECT_EQ(s.seg_b[i], s.seg_a[s.seg_next[i]]) << "chain does not continue at segment " << i;
    EXPECT_EQ(s.seg_prev[s.seg_next[i]], i);
    perimeter += s.seg_length0[i];
    // Outward: a point just outside along the normal leaves the rectangle.
    const Index a = s.seg_a[i], b = s.seg_b[i];
    const Real dx = m.nodes.x0[b] - m.nodes.x0[a], dy = m.nodes.y0[b] - m.nodes.y0[a];
    const Real l = std::hypot(dx, dy);
    const Real px = 0.5 * (m.nodes.x0[a] + m.nodes.x0[b]) + 1e-6 * dy / l;
    const Real py = 0.5 * (m.nodes.y0[a] + m.nodes.y0[b]) - 1e-6 * dx / l;
    EXPECT_TRUE(px < 0 || px > r.lx || py < 0 || py > r.ly) << "normal of segment " << i << " points inwards";
  }
  EXPECT_NEAR(perimeter, 2 * (r.lx + r.ly), 1e-15);
  // Counter-clockwise: the chain encloses +area.
  EXPECT_NEAR(chain_area(m, s, 0), r.lx * r.ly, 1e-18);
}

TEST(BoundaryExtraction, PenaltyStiffnessIsScaleTimesBulkTimesLSquaredOverArea) {
  Model m = steel();
  RectangleMeshSpec r;
  r.lx = 2e-3;
  r.ly = 1e-3;
  r.nx = 1;
  r.ny = 1;  // one 2 mm x 1 mm element
  add_rectangle_body(m, r);
  const BoundarySurface s = extract_boundary(m, 0.1);
  const PlaneLame l = plane_lame(std::get<LinearElastic>(m.materials[0]), m.plane);
  for (Index i = 0; i < s.n_segments(); ++i) {
    const Real L = s.seg_length0[i];
    // LS-DYNA: k = f_s K A_seg^2 / V, in 2D f_s (lambda + mu) L^2 / A.
    EXPECT_NEAR(s.seg_stiffness[i], 0.1 * (l.lambda + l.mu) * L * L / 2e-6, 1e-6 * s.seg_stiffness[i]);
  }
}

TEST(BoundaryExtraction, DiskChainEnclosesTheMeshAreaWithOutwardNormals) {
  Model m = steel();
  const GrainMesh g = mesh_round(4.516e-5, 1);
  add_grain(m, g, 0.01, 0.02, 0.3, ElementKind::quad4_1pt, 0, 0, "round");
  add_grain(m, g, 0.03, 0.02, 0.0, ElementKind::quad4_1pt, 0, 0, "round");
  const BoundarySurface s = extract_boundary(m, 0.1);
  ASSERT_EQ(s.n_chains(), 2);
  ASSERT_EQ(s.n_segments(), 32);  // 16 boundary edges per 64-quad O-grid
  for (Index b = 0; b < 2; ++b) {
    EXPECT_EQ(s.body_seg_end[b] - s.body_seg_begin[b], 16);
    EXPECT_EQ(s.body_node_end[b] - s.body_node_begin[b], 16);
    EXPECT_NEAR(chain_area(m, s, b), mesh_area(g), 1e-12 * mesh_area(g));
    const Real cx = b == 0 ? 0.01 : 0.03, cy = 0.02;
    for (Index i = s.body_seg_begin[b]; i < s.body_seg_end[b]; ++i) {
      EXPECT_EQ(s.seg_body[i], b);
      const Index a = s.seg_a[i], c = s.seg_b[i];
      const Real dx = m.nodes.x0[c] - m.nodes.x0[a], dy = m.nodes.y0[c] - m.nodes.y0[a];
      const Real mx = 0.5 * (m.nodes.x0[a] + m.nodes.x0[c]) - cx, my = 0.5 * (m.nodes.y0[a] + m.nodes.y0[c]) - cy;
      EXPECT_GT(dy * mx - dx * my, 0) << "segment " << i << ": normal not outward";
    }
  }
}

TEST(BoundaryExtraction, NodeSharedByTwoBoundaryLoopsIsRefused) {
  // Two quads touching at one corner (a bow tie): node 2 starts two boundary
  // edges, so the boundary is not a set of simple closed chains.
  Model m = steel();
  Body body;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}})
    m.nodes.add(x * 1e-3, y * 1e-3, 0);
  ElementBlock blk;
  blk.conn = {0, 1, 2, 3, 2, 4, 5, 6};
  blk.body = {0, 0};
  m.blocks.push_back(blk);
  body.node_end = 7;
  body.elem_end = 2;
  m.bodies.push_back(body);
  try {
    extract_boundary(m, 0.1);
    FAIL() << "a non-manifold boundary was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("body 0: node 2 starts two boundary edges"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granfem
