// Any simple polygon meshed by Gmsh ("an L-shape and a star outline mesh with
// positive Jacobians everywhere"): the paper's claim that the
// method takes any grain shape.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"

namespace granfem {
namespace {

constexpr Real paper_area = 4.516e-5;  // [m^2]

Outline l_shape() { return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}; }

// Five-pointed star, inner/outer radius 0.45, listed clockwise on purpose.
Outline star() {
  Outline s;
  for (int k = 0; k < 10; ++k) {
    const Real r = (k % 2) ? 0.45 : 1.0;
    const Real th = pi / 2 - 2 * pi * k / 10;
    s.push_back({r * std::cos(th), r * std::sin(th)});
  }
  return s;
}

void expect_valid_mesh(const GrainMesh& m, int npe, const char* what) {
  ASSERT_GT(m.n_elements(), 0) << what;
  EXPECT_EQ(m.nodes_per_element, npe) << what;
  const MeshQuality q = measure_mesh_quality(m);
  // The requirement: every corner Jacobian positive.
  EXPECT_GT(q.min_jacobian_rel, 0) << what << ": element " << q.min_jacobian_element;
  // And the default limits the scene builder enforces.
  const MeshQualityLimits lim;
  EXPECT_GE(q.min_angle_deg, lim.min_angle_deg) << what;
  EXPECT_LE(q.max_angle_deg, lim.max_angle_deg) << what;
  EXPECT_LE(q.max_aspect_ratio, lim.max_aspect_ratio) << what;
  // Gmsh keeps the outline's corners as nodes, so the mesh tiles the polygon
  // exactly: area to rounding (1e-12 relative; Gmsh works in units of h and
  // the coordinates are scaled back, a few ulp each).
  EXPECT_NEAR(mesh_area(m) / paper_area, 1, 1e-12) << what;
}

TEST(OutlineMesh, LShapeMeshesWithPositiveJacobians) {
  const Outline p = normalise_outline(l_shape(), paper_area);
  const Real h = default_element_size(paper_area, 1);
  expect_valid_mesh(mesh_outline(p, h, true, "L"), 4, "L quads");
  expect_valid_mesh(mesh_outline(p, h, false, "L"), 3, "L triangles");
  // The re-entrant corner is a mesh corner: the boundary keeps all 6 corners.
  EXPECT_EQ(mesh_boundary_corners(mesh_outline(p, h, true, "L")).size(), 6u);
}

TEST(OutlineMesh, StarMeshesWithPositiveJacobians) {
  const Outline p = normalise_outline(star(), paper_area);
  EXPECT_GT(outline_signed_area(p), 0);  // normalised to counter-clockwise
  const Real h = default_element_size(paper_area, 1);
  expect_valid_mesh(mesh_outline(p, h, true, "star"), 4, "star quads");
  expect_valid_mesh(mesh_outline(p, h, false, "star"), 3, "star triangles");
  EXPECT_EQ(mesh_boundary_corners(mesh_outline(p, h, true, "star")).size(), 10u);
}

TEST(OutlineMesh, FinerTargetGivesMoreElements) {
  const Outline p = normalise_outline(l_shape(), paper_area);
  const Real h = default_element_size(paper_area, 1);
  const Index coarse = mesh_outline(p, h, true, "L").n_elements();
  const Index fine = mesh_outline(p, h / 2, true, "L").n_elements();
  // Element count ~ area / h^2: halving h gives ~4x; accept > 2.5x (Gmsh's
  // frontal mesher does not hit the size exactly).
  EXPECT_GT(fine, 2.5 * coarse);
}

TEST(OutlineMesh, RepeatedCallsGiveTheSameMesh) {
  // Gmsh is initialised and finalised per call: no state carries over.
  const Outline p = normalise_outline(star(), paper_area);
  const Real h = default_element_size(paper_area, 1);
  const GrainMesh a = mesh_outline(p, h, true, "star");
  const GrainMesh b = mesh_outline(p, h, true, "star");
  EXPECT_EQ(a.conn, b.conn);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
}

TEST(OutlineMesh, NormaliseScalesAndCentres) {
  const Outline p = normalise_outline(l_shape(), paper_area);
  EXPECT_NEAR(outline_signed_area(p) / paper_area, 1, 1e-12);
  // L of unit squares: centroid (5/6, 5/6) moved to the origin; the corner
  // (0, 0) lands at -5/6 of the scaled unit.
  const Real unit = std::sqrt(paper_area / 3);
  EXPECT_NEAR(p[0][0] / unit, -5.0 / 6, 1e-12);
  EXPECT_NEAR(p[0][1] / unit, -5.0 / 6, 1e-12);
}

TEST(OutlineMesh, SelfIntersectingOutlineIsRefused) {
  const Outline bowtie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  try {
    check_simple_polygon(bowtie, "grain kind 1 (outline)");
    FAIL() << "bow-tie accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "grain kind 1 (outline): outline is not simple: edge 0 meets edge 2");
  }
  EXPECT_THROW(check_simple_polygon({{0, 0}, {1, 0}}, "x"), SceneError);
  EXPECT_THROW(check_simple_polygon({{0, 0}, {1, 0}, {2, 0}}, "x"), SceneError);  // zero area
}

TEST(OutlineMesh, SceneKindRefusesABadOutlineNamingTheKind) {
  GrainKindSpec k;
  k.shape = GrainShape::outline;
  k.outline = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  try {
    make_grain_mesh(k, paper_area, 2, MeshQualityLimits{});
    FAIL() << "bow-tie kind accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "grain kind 2 (outline): outline is not simple: edge 0 meets edge 2");
  }
}

}  // namespace
}  // namespace granfem
