// Mesh quality measures on elements with known values, the refusal of a bad
// mesh with the grain and the measure named, and every generator meeting the
// default limits.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/scene/grain_shapes.hpp"

namespace granfem {
namespace {

GrainMesh one_quad(std::array<Real, 8> xy) {
  GrainMesh m;
  for (int i = 0; i < 4; ++i) {
    m.x.push_back(xy[2 * i]);
    m.y.push_back(xy[2 * i + 1]);
  }
  m.conn = {0, 1, 2, 3};
  return m;
}

TEST(MeshQuality, UnitSquareIsPerfect) {
  const MeshQuality q = measure_mesh_quality(one_quad({0, 0, 1, 0, 1, 1, 0, 1}));
  // Exact arithmetic on 0/1 coordinates; atan2 of (1, 0) is pi/2 to 1 ulp.
  EXPECT_NEAR(q.min_angle_deg, 90, 1e-12);
  EXPECT_NEAR(q.max_angle_deg, 90, 1e-12);
  EXPECT_DOUBLE_EQ(q.max_aspect_ratio, 1);
  EXPECT_DOUBLE_EQ(q.min_jacobian_rel, 1);  // corner cross product 1 / area 1
}

TEST(MeshQuality, ParallelogramAnglesAndAspect) {
  // Base 2, slanted side of length 1 at 60 deg: angles 60/120, aspect 2.
  const Real c = 0.5, s = std::sqrt(3.0) / 2;
  const MeshQuality q = measure_mesh_quality(one_quad({0, 0, 2, 0, 2 + c, s, c, s}));
  EXPECT_NEAR(q.min_angle_deg, 60, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 120, 1e-10);
  EXPECT_NEAR(q.max_aspect_ratio, 2, 1e-12);
}

TEST(MeshQuality, ConcaveQuadHasNegativeCornerJacobian) {
  // Dart: corner 2 pulled inside, reflex angle there.
  const MeshQuality q = measure_mesh_quality(one_quad({0, 0, 2, 0, 0.5, 0.5, 0, 2}));
  EXPECT_LT(q.min_jacobian_rel, 0);
  EXPECT_GT(q.max_angle_deg, 180);
}

TEST(MeshQuality, InvertedElementIsRefusedWithGrainNamed) {
  const GrainMesh clockwise = one_quad({0, 0, 0, 1, 1, 1, 1, 0});
  try {
    check_mesh_quality(clockwise, MeshQualityLimits{}, "grain kind 0 (outline)");
    FAIL() << "inverted element accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "mesh quality: grain kind 0 (outline): element 0 has a non-positive corner Jacobian "
              "(-1 x mean element area): inverted or degenerate element");
  }
}

TEST(MeshQuality, SliverIsRefusedByMinimumAngle) {
  // Parallelogram with a 10 deg corner: below the default 15 deg.
  const Real c = std::cos(10 * pi / 180), s = std::sin(10 * pi / 180);
  try {
    check_mesh_quality(one_quad({0, 0, 1, 0, 1 + c, s, c, s}), MeshQualityLimits{}, "grain kind 4 (polygon)");
    FAIL() << "10 deg corner accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "mesh quality: grain kind 4 (polygon): element 0 has minimum angle 10 deg < limit 15 deg");
  }
}

TEST(MeshQuality, LongStripIsRefusedByAspectRatio) {
  try {
    check_mesh_quality(one_quad({0, 0, 10, 0, 10, 1, 0, 1}), MeshQualityLimits{}, "grain kind 1 (rectangle)");
    FAIL() << "aspect 10 accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "mesh quality: grain kind 1 (rectangle): element 0 has aspect ratio 10 > limit 8");
  }
}

TEST(MeshQuality, EveryGeneratorMeetsTheDefaultLimits) {
  const Real A = 4.516e-5;
  const MeshQualityLimits lim;
  const auto check = [&](const GrainMesh& m, const char* what) {
    EXPECT_NO_THROW(check_mesh_quality(m, lim, what)) << what;
  };
  for (int r = 1; r <= 3; ++r) {
    check(mesh_round(A, r), "round");
    check(quads_to_triangles(mesh_round(A, r)), "round tri3");
    check(mesh_diamond(A, pi / 3, r, false), "diamond");
    check(mesh_diamond(A, pi / 3, r, true), "diamond tri3");
    check(mesh_triangle(A, r, false), "triangle");
    check(mesh_triangle(A, r, true), "triangle tri3");
    check(mesh_rectangle(A, 2, default_element_size(A, r), false), "rectangle");
    check(mesh_rectangle(A, 4, default_element_size(A, r), true), "rectangle tri3");
  }
}

TEST(MeshQuality, PapersRoundGrainFigures) {
  // The O-grid's worst angle is at the central square's corners, where three
  // quads meet: 135 deg by construction (to rounding, 1e-9 deg); its minimum
  // angle stays above 45 deg and its aspect ratio below 2.5 (2.32-2.33 for
  // the square half-width 0.35 R of disk_mesh.cpp) at every refinement.
  for (int r = 1; r <= 3; ++r) {
    const MeshQuality q = measure_mesh_quality(mesh_round(4.516e-5, r));
    EXPECT_NEAR(q.max_angle_deg, 135, 1e-9);
    EXPECT_GT(q.min_angle_deg, 45);
    EXPECT_LT(q.max_aspect_ratio, 2.5);
    EXPECT_GT(q.min_jacobian_rel, 0);
  }
}

}  // namespace
}  // namespace granfem
