// Rough walls: the roughness definition R = (clear gap between neighbouring
// asperities) / (grain diameter) (rough_wall.hpp), tiling of a periodic cell,
// the RigidWall the builder writes, and grains kept clear of asperities.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/scene/rough_wall.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {
namespace {

constexpr Real d = 7.583e-3;  // the paper's equal-area diameter [m]

TEST(RoughWall, ZeroRoughnessIsSmooth) {
  const RoughWallLayout l = layout_rough_wall(0, d, 0, 0.3048, true, "bottom wall");
  EXPECT_EQ(l.asperity_radius, 0);
  EXPECT_TRUE(l.centres_x.empty());
}

TEST(RoughWall, PitchIsTwoRadiiPlusRTimesDiameter) {
  // Closed cell: the pitch is exactly 2 r_a + R d (no tiling constraint).
  for (Real R : {0.25, 0.5, 1.0}) {
    const RoughWallLayout l = layout_rough_wall(R, d, 0, 0.3048, false, "bottom wall");
    EXPECT_DOUBLE_EQ(l.asperity_radius, d / 2);  // default: the grain radius
    EXPECT_NEAR(l.pitch, d + R * d, 1e-15);
    EXPECT_NEAR(l.roughness, R, 1e-12);
    // Clear gap between neighbours = R d: a grain fits exactly at R = 1.
    const Real clear = (l.centres_x[1] - l.centres_x[0]) - 2 * l.asperity_radius;
    EXPECT_NEAR(clear / d, R, 1e-12);
    // The row is centred in the cell.
    EXPECT_NEAR(l.centres_x.front() + l.centres_x.back(), 0.3048, 1e-12);
  }
}

TEST(RoughWall, PeriodicPitchTilesTheCellAndReportsAchievedR) {
  // Paper cell, R = 1: pitch 2 d = 15.17 mm, 12 in / 15.17 mm = 20.1 -> 20
  // asperities of pitch 15.24 mm, achieved R = 15.24/7.583 - 1 = 1.0098.
  const RoughWallLayout l = layout_rough_wall(1, d, 0, 0.3048, true, "bottom wall");
  ASSERT_EQ(l.centres_x.size(), 20u);
  EXPECT_NEAR(l.pitch * 20, 0.3048, 1e-15);
  EXPECT_NEAR(l.roughness, 0.3048 / 20 / d - 1, 1e-12);
  // Across the periodic seam the spacing is the pitch too.
  EXPECT_NEAR(l.centres_x.front() + 0.3048 - l.centres_x.back(), l.pitch, 1e-12);
}

TEST(RoughWall, ExplicitAsperityRadius) {
  const RoughWallLayout l = layout_rough_wall(0.5, d, 1e-3, 0.3048, false, "top wall");
  EXPECT_DOUBLE_EQ(l.asperity_radius, 1e-3);
  EXPECT_NEAR(l.pitch, 2e-3 + 0.5 * d, 1e-15);
}

TEST(RoughWall, RoughnessOutsideZeroOneIsRefused) {
  try {
    layout_rough_wall(1.5, d, 0, 0.3048, true, "bottom wall");
    FAIL() << "R = 1.5 accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "bottom wall: roughness R = 1.5 outside [0, 1]");
  }
  EXPECT_THROW(layout_rough_wall(-0.1, d, 0, 0.3048, true, "w"), SceneError);
}

TEST(RoughWall, RigidWallArcPositionsMapBackToX) {
  const RoughWallLayout l = layout_rough_wall(1, d, 0, 0.3048, true, "w");
  RigidWall bottom;  // at y = 0, normal +y: tangent (-1, 0)
  bottom.px = 0;
  bottom.py = 0;
  bottom.nx = 0;
  bottom.ny = 1;
  apply_rough_wall(l, 0, bottom);
  RigidWall top;  // at y = gap, normal -y: tangent (1, 0)
  top.px = 0;
  top.py = 0.04318;
  top.nx = 0;
  top.ny = -1;
  apply_rough_wall(l, 0.04318, top);
  ASSERT_EQ(bottom.asperity_s.size(), l.centres_x.size());
  for (std::size_t k = 0; k < l.centres_x.size(); ++k) {
    // Centre = P + s t (model.hpp): x = px + s * (-ny).
    EXPECT_DOUBLE_EQ(bottom.px + bottom.asperity_s[k] * (-bottom.ny), l.centres_x[k]);
    EXPECT_DOUBLE_EQ(top.px + top.asperity_s[k] * (-top.ny), l.centres_x[k]);
  }
  EXPECT_DOUBLE_EQ(bottom.asperity_radius, d / 2);
}

TEST(RoughWall, SceneGrainsStayClearOfAsperities) {
  // Both walls rough (Lun's Couette cell), dense enough to crowd the walls.
  SceneSpec s;
  s.cell.bottom.roughness = 1;
  s.cell.top.roughness = 0.5;
  s.packing.count = 120;
  SceneReport rep;
  const Model m = build_scene(s, &rep);
  ASSERT_EQ(m.walls.size(), 2u);
  const Real gap = rep.min_gap;
  for (const RigidWall& w : m.walls) {
    ASSERT_GT(w.asperity_radius, 0);
    for (Real sa : w.asperity_s) {
      const Real ax = w.px + sa * (-w.ny), ay = w.py + sa * w.nx;
      for (Index n = 0; n < m.nodes.n_nodes(); ++n) {
        Real dx = m.nodes.x[n] - ax;
        dx -= 0.3048 * std::round(dx / 0.3048);
        // Every grain node at least min_gap outside the asperity (1e-9 of
        // the gap for rounding in the placement transforms).
        EXPECT_GE(std::hypot(dx, m.nodes.y[n] - ay) - w.asperity_radius, gap * (1 - 1e-9));
      }
    }
  }
  EXPECT_NEAR(rep.roughness_bottom, 0.3048 / 20 / rep.grain_diameter - 1, 1e-12);
  EXPECT_GT(rep.roughness_top, 0.45);
  EXPECT_LT(rep.roughness_top, 0.55);
}

TEST(RoughWall, TouchingAsperitiesHavePitchTwoRadiiAndNeverOverlap) {
  // Closed cell: pitch exactly 2 r_a, R = 0 (no clear gap), not smooth.
  const RoughWallLayout c = layout_rough_wall(0, 1.0, 0, 10.3, false, "bottom wall", true);
  EXPECT_EQ(c.asperity_radius, 0.5);
  EXPECT_EQ(c.pitch, 1.0);
  EXPECT_EQ(c.centres_x.size(), 10u);
  EXPECT_EQ(c.roughness, 0.0);
  // Periodic: n = floor(L / (2 r_a)) = 10, pitch L / n = 1.03 >= 2 r_a
  // (rounding the count, as for R > 0, would give overlapping asperities at
  // L = 10.6: 11 of pitch 0.96).
  const RoughWallLayout p = layout_rough_wall(0, 1.0, 0, 10.3, true, "bottom wall", true);
  EXPECT_EQ(p.centres_x.size(), 10u);
  EXPECT_NEAR(p.pitch, 1.03, 1e-15);
  const RoughWallLayout q = layout_rough_wall(0, 1.0, 0, 10.6, true, "bottom wall", true);
  EXPECT_EQ(q.centres_x.size(), 10u);
  EXPECT_GE(q.pitch, 2 * q.asperity_radius);
  // R = 0 without touching is still smooth; touching with R > 0 is refused.
  EXPECT_EQ(layout_rough_wall(0, 1.0, 0, 10.3, true, "w").asperity_radius, 0.0);
  EXPECT_THROW(layout_rough_wall(0.5, 1.0, 0, 10.3, true, "w", true), SceneError);
}

}  // namespace
}  // namespace granfem
