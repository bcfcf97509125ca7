// Outline and polygon meshes aimed at the explicit step (outline_sizing.cpp,
// mesh_quality.hpp): by default the round grain's element count, quality
// bounds met, each element's own Courant step not far below the mesh's mean,
// and a finer mesh when a config asks for one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"

namespace granfem {
namespace {

constexpr Real kArea = 4.516e-5;  // the paper's grain, 0.07 in^2 [m^2]

struct Case {
  std::string name;
  GrainKindSpec kind;
};

std::vector<Case> outline_cases() {
  std::vector<Case> c;
  const auto outline = [&](const char* name, Outline p) {
    GrainKindSpec k;
    k.shape = GrainShape::outline;
    k.outline = std::move(p);
    c.push_back({name, k});
  };
  Outline e2, e4, star;
  for (int k = 0; k < 40; ++k) {
    e2.push_back({2 * std::cos(2 * pi * k / 40), std::sin(2 * pi * k / 40)});
    e4.push_back({4 * std::cos(2 * pi * k / 40), std::sin(2 * pi * k / 40)});
  }
  for (int k = 0; k < 10; ++k) {
    const Real r = k % 2 ? 0.55 : 1.0;
    star.push_back({r * std::cos(pi / 2 + pi * k / 5), r * std::sin(pi / 2 + pi * k / 5)});
  }
  outline("ellipse 2:1", e2);
  outline("ellipse 4:1", e4);
  outline("L", {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  outline("star", star);
  GrainKindSpec pent;
  pent.shape = GrainShape::polygon;
  pent.sides = 5;
  c.push_back({"pentagon", pent});
  return c;
}

TEST(CourantLength, SquareAndEquilateralTriangle) {
  // Square of side 1: area / diagonal = 1 / sqrt 2. Equilateral triangle of
  // side 1: its altitude sqrt(3) / 2.
  GrainMesh q;
  q.x = {0, 1, 1, 0};
  q.y = {0, 0, 1, 1};
  q.conn = {0, 1, 2, 3};
  EXPECT_NEAR(element_courant_length(q, 0), 1 / std::sqrt(2.0), 1e-15);
  GrainMesh t;
  t.nodes_per_element = 3;
  t.x = {0, 1, 0.5};
  t.y = {0, 0, std::sqrt(3.0) / 2};
  t.conn = {0, 1, 2};
  EXPECT_NEAR(element_courant_length(t, 0), std::sqrt(3.0) / 2, 1e-15);
}

TEST(CourantLength, AThinElementIsRefusedByItsStep) {
  // A 1 x 1 square beside a 1 x 0.15 strip: angles 90 deg and aspect 6.7
  // pass, but the strip's Courant length 0.15 / 1.011 is 0.196 x the mean
  // side sqrt(1.15 / 2) = 0.758, below the 0.2 limit.
  GrainMesh m;
  m.x = {0, 1, 1, 0, 1.15, 1.15};
  m.y = {0, 0, 1, 1, 0, 1};
  m.conn = {0, 1, 2, 3, 1, 4, 5, 2};
  const MeshQuality q = measure_mesh_quality(m);
  EXPECT_EQ(q.min_courant_element, 1);
  EXPECT_NEAR(q.min_courant_length_rel, 0.15 / std::hypot(0.15, 1.0) / std::sqrt(1.15 / 2), 1e-12);
  try {
    check_mesh_quality(m, MeshQualityLimits{}, "two quads");
    FAIL() << "a sliver passed";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("two quads: element 1 has Courant length"), std::string::npos) << e.what();
  }
}

TEST(OutlineSizing, DefaultMeshesHaveTheRoundGrainsCountAndStep) {
  const GrainMesh round = mesh_round(kArea, 1);
  const Real round_step = measure_mesh_quality(round).min_courant_length;
  for (const Case& c : outline_cases()) {
    const GrainMesh m = make_grain_mesh(c.kind, kArea, 0, MeshQualityLimits{});
    const MeshQuality q = measure_mesh_quality(m);
    std::printf("%s: %d quads, min angle %.1f deg, aspect %.2f, Courant length %.3f x the O-grid's\n", c.name.c_str(),
                static_cast<int>(m.n_elements()), q.min_angle_deg, q.max_aspect_ratio,
                q.min_courant_length / round_step);
    // The round grain's 64 quads: the count iteration stops within 5 % or
    // keeps its closest of four meshes; measured 56-63, and 78 for the star,
    // whose sharp points make Blossom leave triangles, so that the full-quad
    // fallback meshes it (a coarser size step). 25 % covers all.
    EXPECT_NEAR(m.n_elements(), 64, 16) << c.name;
    EXPECT_EQ(m.nodes_per_element, 4) << c.name;
    // The quality limits (make_grain_mesh checked them; here the margins).
    EXPECT_GE(q.min_angle_deg, 40) << c.name;  // measured >= 45.1 deg
    EXPECT_LE(q.max_aspect_ratio, 3) << c.name;  // measured <= 2.97 (2:1 ellipse)
    // Each grain's worst element step against the O-grid's: measured 0.76
    // (star) and 0.77 (4:1 ellipse) up to 1.05 (L).
    EXPECT_GE(q.min_courant_length / round_step, 0.72) << c.name;
    // The area is the outline's (coarsening is scaled back; 1e-12: Gmsh's
    // unit scaling and rounding).
    EXPECT_NEAR(mesh_area(m) / kArea, 1, 1e-12) << c.name;
  }
}

TEST(OutlineSizing, AConfigCanAskForAFinerMesh) {
  for (const Case& c : outline_cases()) {
    GrainKindSpec k = c.kind;
    k.elements = 256;  // four times the default count
    const GrainMesh by_count = make_grain_mesh(k, kArea, 0, MeshQualityLimits{});
    // Within 20 %: measured 208 for the 4:1 ellipse (its coarsened outline
    // changes with the size, so the count does not follow h smoothly), the
    // others within 10 %.
    EXPECT_NEAR(by_count.n_elements(), 256, 256 / 5) << c.name;
    k.elements = 0;
    k.element_size = 4e-4;  // about half the default mean size (8.4e-4 m)
    const GrainMesh by_size = make_grain_mesh(k, kArea, 0, MeshQualityLimits{});
    // The mean element's side within 25 % of the size asked for (measured).
    EXPECT_NEAR(mesh_mean_element_size(by_size) / 4e-4, 1, 0.25) << c.name;
  }
}

TEST(OutlineSizing, CoarseningDropsOnlyGentleBendsAndKeepsTheArea) {
  // A 40-point 2:1 ellipse at h = 1.2 mm (about where the count iteration
  // settles for it) loses the points closer than h / 2 (edges 0.42 mm at the
  // tips, 0.84 mm on the flanks, bends of 4-18 deg); an L keeps all six
  // corners (90 and 270 deg: far above the 40 deg bend).
  Outline e;
  for (int k = 0; k < 40; ++k) e.push_back({2 * std::cos(2 * pi * k / 40), std::sin(2 * pi * k / 40)});
  const Outline en = normalise_outline(e, kArea);
  EXPECT_EQ(coarsen_outline(en, 8e-4).size(), en.size());  // no edge below 0.4 mm: unchanged
  const Outline ec = coarsen_outline(en, 1.2e-3);
  EXPECT_LT(ec.size(), en.size());
  EXPECT_GE(ec.size(), 16u);  // still resolves the ellipse at the element size
  EXPECT_NEAR(outline_signed_area(ec) / kArea, 1, 1e-12);
  const Outline l = normalise_outline({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, kArea);
  EXPECT_EQ(coarsen_outline(l, 8.4e-4).size(), 6u);
}

}  // namespace
}  // namespace granfem
