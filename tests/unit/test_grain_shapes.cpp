// Grain shapes of one area (Kabir & Lovell 2008, Fig. 3b: round, diamond,
// triangle, rectangle), the element counts the paper states, and the
// dispatcher from a GrainKindSpec.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/scene/grain_shapes.hpp"

namespace granfem {
namespace {

constexpr Real paper_area = 4.516e-5;  // 0.07 in^2 [m^2]
// Straight-edged meshes tile their outline exactly, and each generator sizes
// its outline in closed form, so areas agree to rounding: 1e-12 relative is
// ~5e3 ulp, room for the shoelace sums of up to a few hundred elements.
constexpr Real area_rounding = 1e-12;

void expect_ccw_and_centred(const GrainMesh& m, const char* what) {
  const int npe = m.nodes_per_element;
  for (Index e = 0; e < m.n_elements(); ++e) {
    Real a2 = 0;
    for (int c = 0; c < npe; ++c) {
      const Index i = m.conn[e * npe + c], j = m.conn[e * npe + (c + 1) % npe];
      a2 += m.x[i] * m.y[j] - m.x[j] * m.y[i];
    }
    EXPECT_GT(a2, 0) << what << " element " << e << " not counter-clockwise";
  }
  Real cx, cy;
  mesh_centroid(m, cx, cy);
  const Real d = std::sqrt(4 * paper_area / pi);
  // Symmetric shapes: centroid at the origin to rounding (1e-12 of d).
  EXPECT_LT(std::hypot(cx, cy), 1e-12 * d) << what;
}

TEST(GrainShapes, DiamondHasThePapersNineElements) {
  const GrainMesh m = mesh_diamond(paper_area, pi / 3, 1, false);
  EXPECT_EQ(m.n_elements(), 9);
  EXPECT_EQ(m.nodes_per_element, 4);
  EXPECT_NEAR(mesh_area(m) / paper_area, 1, area_rounding);
  expect_ccw_and_centred(m, "diamond");
  EXPECT_EQ(mesh_diamond(paper_area, pi / 3, 2, false).n_elements(), 36);
  EXPECT_EQ(mesh_diamond(paper_area, pi / 3, 1, true).n_elements(), 18);
}

TEST(GrainShapes, DiamondCornerAngleIsTheRequestedOne) {
  // Parallelogram elements of a rhombus: every element angle is alpha or
  // pi - alpha, so the minimum angle is alpha to rounding (1e-9 deg).
  for (Real alpha_deg : {45.0, 60.0, 90.0}) {
    const MeshQuality q = measure_mesh_quality(mesh_diamond(paper_area, alpha_deg * pi / 180, 1, false));
    EXPECT_NEAR(q.min_angle_deg, alpha_deg, 1e-9);
    EXPECT_NEAR(q.max_angle_deg, 180 - alpha_deg, 1e-9);
  }
}

TEST(GrainShapes, TriangleHasSixTrianglesOrTwelveQuads) {
  const GrainMesh t = mesh_triangle(paper_area, 1, true);
  EXPECT_EQ(t.n_elements(), 6);  // the paper's 6-7
  EXPECT_EQ(t.nodes_per_element, 3);
  EXPECT_NEAR(mesh_area(t) / paper_area, 1, area_rounding);
  expect_ccw_and_centred(t, "triangle tri3");
  const GrainMesh q = mesh_triangle(paper_area, 1, false);
  EXPECT_EQ(q.n_elements(), 12);
  EXPECT_EQ(q.nodes_per_element, 4);
  EXPECT_NEAR(mesh_area(q) / paper_area, 1, area_rounding);
  expect_ccw_and_centred(q, "triangle quads");
  EXPECT_EQ(mesh_triangle(paper_area, 2, true).n_elements(), 24);
  // Outline: three corners, an equilateral triangle of the given area.
  const auto corners = mesh_boundary_corners(q);
  ASSERT_EQ(corners.size(), 3u);
  const Real side = std::sqrt(4 * paper_area / std::sqrt(3.0));
  for (int k = 0; k < 3; ++k) {
    const auto& a = corners[k];
    const auto& b = corners[(k + 1) % 3];
    EXPECT_NEAR(std::hypot(b[0] - a[0], b[1] - a[1]) / side, 1, 1e-12);
  }
}

TEST(GrainShapes, RectangleHasTheAspectRatioAndArea) {
  for (Real ar : {1.0, 2.0, 3.5}) {
    const GrainMesh m = mesh_rectangle(paper_area, ar, default_element_size(paper_area, 1), false);
    EXPECT_NEAR(mesh_area(m) / paper_area, 1, area_rounding);
    expect_ccw_and_centred(m, "rectangle");
    Real xmax = 0, ymax = 0;
    for (Index i = 0; i < m.n_nodes(); ++i) {
      xmax = std::max(xmax, std::abs(m.x[i]));
      ymax = std::max(ymax, std::abs(m.y[i]));
    }
    EXPECT_NEAR(xmax / ymax, ar, 1e-12 * ar);
    EXPECT_EQ(mesh_boundary_corners(m).size(), 4u);
  }
}

TEST(GrainShapes, RegularPolygonOutlineHasTheArea) {
  for (int n : {3, 5, 6, 12}) {
    const auto p = regular_polygon_outline(paper_area, n);
    ASSERT_EQ(static_cast<int>(p.size()), n);
    Real a2 = 0;
    for (int k = 0; k < n; ++k) a2 += p[k][0] * p[(k + 1) % n][1] - p[(k + 1) % n][0] * p[k][1];
    EXPECT_NEAR(a2 / 2 / paper_area, 1, area_rounding) << n << " sides";
  }
}

// Mixed shapes of equal area (the paper's Fig. 3b). All six kinds at the paper's
// area, through the same dispatcher the scene builder uses, quads and tri3.
TEST(GrainShapes, EveryShapeOfAMixHasTheSameArea) {
  std::vector<GrainKindSpec> kinds(6);
  kinds[0].shape = GrainShape::round;
  kinds[1].shape = GrainShape::diamond;
  kinds[2].shape = GrainShape::triangle;
  kinds[3].shape = GrainShape::rectangle;
  kinds[4].shape = GrainShape::polygon;
  kinds[4].sides = 5;
  kinds[5].shape = GrainShape::outline;
  kinds[5].outline = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}};  // an L, any scale
  for (ElementKind ek : {ElementKind::quad4_1pt, ElementKind::tri3}) {
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      GrainKindSpec spec = kinds[k];
      spec.element = ek;
      const GrainMesh m = make_grain_mesh(spec, paper_area, static_cast<Index>(k), MeshQualityLimits{});
      EXPECT_EQ(m.nodes_per_element, nodes_per_element(ek));
      // Exact by construction (see area_rounding); Gmsh's nodes on straight
      // edges keep the polygon's area, its corners being mesh nodes.
      EXPECT_NEAR(mesh_area(m) / paper_area, 1, area_rounding) << grain_shape_name(spec.shape);
      Real cx, cy;
      mesh_centroid(m, cx, cy);
      EXPECT_LT(std::hypot(cx, cy), 1e-12 * std::sqrt(paper_area)) << grain_shape_name(spec.shape);
    }
  }
}

TEST(GrainShapes, DispatcherNamesTheKindInErrors) {
  GrainKindSpec bad;
  bad.shape = GrainShape::rectangle;
  bad.aspect_ratio = 0.5;
  try {
    make_grain_mesh(bad, paper_area, 3, MeshQualityLimits{});
    FAIL() << "aspect ratio 0.5 accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "grain kind 3 (rectangle): mesh_rectangle: aspect ratio must be >= 1, got 0.500000");
  }
}

TEST(GrainShapes, BoundaryLoopOfTheDiskIsItsRing) {
  const GrainMesh m = mesh_round(paper_area, 1);
  const std::vector<Index> loop = mesh_boundary_loop(m);
  ASSERT_EQ(loop.size(), 16u);  // the O-grid's outer ring
  Real a2 = 0;                  // counter-clockwise: positive shoelace area
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Index i = loop[k], j = loop[(k + 1) % loop.size()];
    a2 += m.x[i] * m.y[j] - m.x[j] * m.y[i];
  }
  EXPECT_NEAR(a2 / 2 / paper_area, 1, area_rounding);  // the ring bounds the whole mesh
}

TEST(GrainShapes, BoundaryLoopRefusesTwoPieces) {
  // Two separate unit squares: two boundary loops, not a grain.
  GrainMesh m;
  m.x = {0, 1, 1, 0, 3, 4, 4, 3};
  m.y = {0, 0, 1, 1, 0, 0, 1, 1};
  m.conn = {0, 1, 2, 3, 4, 5, 6, 7};
  try {
    mesh_boundary_loop(m);
    FAIL() << "two pieces accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "mesh_boundary_loop: mesh has 4 boundary edges off the outer loop (a hole or a second piece)");
  }
}

TEST(GrainShapes, QuadsToTrianglesKeepsAreaAndOrientation) {
  const GrainMesh q = mesh_round(paper_area, 1);
  const GrainMesh t = quads_to_triangles(q);
  EXPECT_EQ(t.n_elements(), 2 * q.n_elements());
  EXPECT_NEAR(mesh_area(t) / mesh_area(q), 1, area_rounding);
  expect_ccw_and_centred(t, "round tri3");
}

}  // namespace
}  // namespace granfem
