// build_scene and add_grain: the paper's scenes (Kabir & Lovell 2008) come out
// with the stated counts, solid fractions, walls and initial velocities; an
// impossible target is refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {
namespace {

constexpr Real inch = 0.0254;                    // [m]
constexpr Real paper_area = 0.07 * inch * inch;  // 0.07 in^2 = 4.516e-5 m^2
constexpr Real U = 0.7 * inch;                   // wall speed 0.7 in/s [m/s]

SceneSpec paper_fig3a() {
  SceneSpec s;
  s.cell.length = 12 * inch;
  s.cell.gap = 1.7 * inch;
  s.grain_area = paper_area;
  s.cell.bottom.roughness = 1;
  s.cell.bottom.vx = U;
  s.packing.count = 52;
  s.initial.mode = InitialVelocitySpec::Mode::k_grains;
  s.initial.count = 16;
  s.initial.vx = U;
  return s;
}

Real signed_area(const Model& m, const ElementBlock& b, Index e) {
  const int npe = nodes_per_element(b.kind);
  Real a2 = 0;
  for (int c = 0; c < npe; ++c) {
    const Index i = b.conn[e * npe + c], j = b.conn[e * npe + (c + 1) % npe];
    a2 += m.nodes.x[i] * m.nodes.y[j] - m.nodes.x[j] * m.nodes.y[i];
  }
  return a2 / 2;
}

TEST(SceneBuilder, PapersFiftyTwoGrainsHaveSolidFraction0178) {
  SceneReport rep;
  const Model m = build_scene(paper_fig3a(), &rep);
  EXPECT_EQ(rep.particles, 52);
  EXPECT_EQ(m.n_bodies(), 52);
  // 52 x 0.07 in^2 / (12 in x 1.7 in) = 3.64 / 20.4 = 0.17843: 0.178 to three
  // decimals, and equal to grain area over cell area to rounding.
  EXPECT_NEAR(rep.solid_fraction, 0.178, 0.0005);
  EXPECT_NEAR(rep.solid_fraction, 52 * 0.07 / (12 * 1.7), 1e-12);
  EXPECT_NEAR(rep.grain_diameter, 7.583e-3, 1e-6);  // docs/ARCHITECTURE.md: d = 7.583 mm
}

TEST(SceneBuilder, RoundGrainsHaveSixtyFourElementsByDefault) {
  SceneReport rep;
  const Model m = build_scene(paper_fig3a(), &rep);
  EXPECT_EQ(rep.elements, 52 * 64);
  EXPECT_EQ(m.n_elements(), 52 * 64);
  ASSERT_EQ(m.blocks.size(), 1u);  // one kind, one material: one block
  for (const Body& b : m.bodies) {
    EXPECT_EQ(b.elem_end - b.elem_begin, 64);
    EXPECT_EQ(b.shape, "round");
    EXPECT_EQ(b.group, 0);
    EXPECT_NEAR(b.area0 / paper_area, 1, 1e-12);  // exact O-grid area (test_disk_mesh)
  }
  // Every element counter-clockwise after random placement.
  const ElementBlock& blk = m.blocks[0];
  for (Index e = 0; e < blk.n_elements(); ++e) EXPECT_GT(signed_area(m, blk, e), 0) << e;
}

TEST(SceneBuilder, PapersWallsAndInitialVelocities) {
  SceneReport rep;
  const SceneSpec spec = paper_fig3a();
  const Model m = build_scene(spec, &rep);
  ASSERT_EQ(m.walls.size(), 2u);
  const RigidWall& bottom = m.walls[0];
  const RigidWall& top = m.walls[1];
  EXPECT_EQ(bottom.name, "bottom");
  EXPECT_EQ(bottom.ny, 1);  // normals into the domain
  EXPECT_EQ(top.ny, -1);
  EXPECT_DOUBLE_EQ(top.py, 1.7 * inch);
  EXPECT_DOUBLE_EQ(bottom.vx, U);  // rough bottom moving at U
  EXPECT_EQ(top.vx, 0);            // smooth stationary top
  EXPECT_GT(bottom.asperity_radius, 0);
  EXPECT_EQ(top.asperity_radius, 0);
  EXPECT_TRUE(m.periodic_x);
  EXPECT_DOUBLE_EQ(m.x_max - m.x_min, 12 * inch);
  // 16 of 52 grains at U along x, every node of those grains; the rest at rest.
  ASSERT_EQ(rep.moving_grains.size(), 16u);
  const std::set<Index> moving(rep.moving_grains.begin(), rep.moving_grains.end());
  EXPECT_EQ(moving.size(), 16u);
  for (Index b = 0; b < m.n_bodies(); ++b)
    for (Index n = m.bodies[b].node_begin; n < m.bodies[b].node_end; ++n) {
      EXPECT_EQ(m.nodes.vx[n], moving.count(b) ? U : 0.0);
      EXPECT_EQ(m.nodes.vy[n], 0.0);
    }
}

TEST(SceneBuilder, SameSeedSameSceneOtherSeedOther) {
  const Model a = build_scene(paper_fig3a());
  const Model b = build_scene(paper_fig3a());
  EXPECT_EQ(a.nodes.x, b.nodes.x);
  EXPECT_EQ(a.nodes.y, b.nodes.y);
  EXPECT_EQ(a.nodes.vx, b.nodes.vx);
  SceneSpec s = paper_fig3a();
  s.packing.seed = 2;
  const Model c = build_scene(s);
  EXPECT_NE(a.nodes.x, c.nodes.x);
}

TEST(SceneBuilder, SolidFractionTargetGivesTheCount) {
  // fig3a_round_sf055: 0.55 x 20.4 in^2 / 0.07 in^2 = 160.3 -> 160 grains.
  SceneSpec s = paper_fig3a();
  s.packing.count = 0;
  s.packing.solid_fraction = 0.55;
  SceneReport rep;
  build_scene(s, &rep);
  EXPECT_EQ(rep.particles, 160);
  EXPECT_NEAR(rep.solid_fraction, 160 * 0.07 / 20.4, 1e-12);
  EXPECT_EQ(rep.packing_method, "lattice_shaken");
}

TEST(SceneBuilder, JammedEightyPercentCanBeBuilt) {
  // The stability stress test's 0.8 of disks, smooth walls: 233 grains.
  SceneSpec s;
  s.packing.solid_fraction = 0.8;
  SceneReport rep;
  build_scene(s, &rep);
  EXPECT_EQ(rep.particles, 233);
  EXPECT_NEAR(rep.solid_fraction, 0.8, 0.002);  // one grain is 0.0034 of the cell
}

TEST(SceneBuilder, ImpossibleTargetIsRefusedClearly) {
  SceneSpec s;
  s.packing.solid_fraction = 0.95;
  try {
    build_scene(s);
    FAIL() << "0.95 of disks accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "packing: solid fraction 0.9505 (277 grains) cannot be reached: above the densest "
              "packing of equal disks, pi/(2 sqrt 3) = 0.9069");
  }
  s.packing.solid_fraction = 0;
  try {
    build_scene(s);
    FAIL() << "no count, no fraction accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "packing: neither a grain count nor a solid fraction > 0 was given");
  }
}

TEST(SceneBuilder, MixedShapesSplitByWeightWithEqualArea) {
  // fig3b_mixed: 52 grains of round, diamond, triangle and rectangle.
  SceneSpec s = paper_fig3a();
  s.grains.resize(4);
  s.grains[1].shape = GrainShape::diamond;
  s.grains[2].shape = GrainShape::triangle;
  s.grains[3].shape = GrainShape::rectangle;
  SceneReport rep;
  const Model m = build_scene(s, &rep);
  std::map<std::string, int> n;
  for (const Body& b : m.bodies) {
    n[b.shape]++;
    EXPECT_NEAR(b.area0 / paper_area, 1, 1e-12) << b.shape;  // exact by construction
  }
  // 52 / 4 = 13 each (largest remainder is exact here).
  EXPECT_EQ(n["round"], 13);
  EXPECT_EQ(n["diamond"], 13);
  EXPECT_EQ(n["triangle"], 13);
  EXPECT_EQ(n["rectangle"], 13);
  EXPECT_NEAR(rep.solid_fraction, 0.178, 0.0005);
}

TEST(SceneBuilder, KindsOfOneElementAndMaterialShareABlock) {
  SceneSpec s = paper_fig3a();
  s.materials.push_back(LinearElastic{70e9, 0.33, 2700});
  s.grains.resize(3);
  s.grains[1].shape = GrainShape::diamond;  // quad4_1pt, material 0: block 0
  s.grains[2].shape = GrainShape::triangle;
  s.grains[2].element = ElementKind::tri3;  // tri3, material 1: own block
  s.grains[2].material = 1;
  const Model m = build_scene(s);
  ASSERT_EQ(m.blocks.size(), 2u);
  for (const Body& b : m.bodies) {
    const ElementBlock& blk = m.blocks[b.block];
    EXPECT_EQ(blk.kind, b.shape == "triangle" ? ElementKind::tri3 : ElementKind::quad4_1pt);
    EXPECT_EQ(blk.material, b.shape == "triangle" ? 1 : 0);
    for (Index e = b.elem_begin; e < b.elem_end; ++e) EXPECT_EQ(blk.body[e], &b - &m.bodies[0]);
  }
}

TEST(SceneBuilder, ClosedCellHasSideWalls) {
  SceneSpec s = paper_fig3a();
  s.cell.periodic_x = false;
  const Model m = build_scene(s);
  EXPECT_FALSE(m.periodic_x);
  ASSERT_EQ(m.walls.size(), 4u);
  EXPECT_EQ(m.walls[2].name, "left");
  EXPECT_EQ(m.walls[2].nx, 1);
  EXPECT_EQ(m.walls[3].nx, -1);
  EXPECT_DOUBLE_EQ(m.walls[3].px, 12 * inch);
  for (Index n = 0; n < m.nodes.n_nodes(); ++n) {
    EXPECT_GT(m.nodes.x[n], 0);
    EXPECT_LT(m.nodes.x[n], 12 * inch);
  }
}

TEST(SceneBuilder, DenseClosedRoughCellKeepsGrainsInside) {
  // The shaken lattice in a closed cell with both walls rough: every node
  // inside the side walls and above the asperity tops' clearance or between
  // them, and the lattice packing is deterministic too.
  SceneSpec s = paper_fig3a();
  s.cell.periodic_x = false;
  s.cell.top.roughness = 0.5;
  s.packing.count = 0;
  s.packing.solid_fraction = 0.55;
  SceneReport rep;
  const Model m = build_scene(s, &rep);
  EXPECT_EQ(rep.particles, 160);
  EXPECT_EQ(rep.packing_method, "lattice_shaken");
  for (Index n = 0; n < m.nodes.n_nodes(); ++n) {
    EXPECT_GE(m.nodes.x[n], rep.min_gap * (1 - 1e-9));
    EXPECT_LE(m.nodes.x[n], 12 * inch - rep.min_gap * (1 - 1e-9));
    EXPECT_GE(m.nodes.y[n], rep.min_gap * (1 - 1e-9));
    EXPECT_LE(m.nodes.y[n], 1.7 * inch - rep.min_gap * (1 - 1e-9));
  }
  const Model again = build_scene(s);
  EXPECT_EQ(m.nodes.x, again.nodes.x);
  EXPECT_EQ(m.nodes.y, again.nodes.y);
}

TEST(SceneBuilder, LunsCouetteCellBothWallsRoughTopMoving) {
  // fig11_couette: 72 round grains, gap 5 d, solid fraction 0.50 (the length
  // follows: 72 A / (0.5 x 5 d)), both walls rough, top moving.
  const Real d = std::sqrt(4 * paper_area / pi);
  SceneSpec s;
  s.grain_area = paper_area;
  s.cell.gap = 5 * d;
  s.cell.length = 72 * paper_area / (0.5 * 5 * d);
  s.cell.bottom.roughness = 1;
  s.cell.top.roughness = 1;
  s.cell.top.vx = U;
  s.packing.count = 72;
  SceneReport rep;
  const Model m = build_scene(s, &rep);
  EXPECT_EQ(rep.particles, 72);
  EXPECT_NEAR(rep.solid_fraction, 0.5, 1e-12);
  EXPECT_GT(m.walls[0].asperity_radius, 0);
  EXPECT_GT(m.walls[1].asperity_radius, 0);
  EXPECT_EQ(m.walls[1].vx, U);
}

TEST(SceneBuilder, GaussianVelocitiesHaveTheRequestedSpread) {
  SceneSpec s;
  s.packing.count = 150;
  s.initial.mode = InitialVelocitySpec::Mode::gaussian;
  s.initial.vx = 0.01;
  s.initial.sigma = 0.002;
  SceneReport rep;
  const Model m = build_scene(s, &rep);
  Real mean = 0, var = 0;
  for (const Body& b : m.bodies) mean += m.nodes.vx[b.node_begin];
  mean /= m.n_bodies();
  for (const Body& b : m.bodies) var += std::pow(m.nodes.vx[b.node_begin] - mean, 2);
  var /= m.n_bodies() - 1;
  // 150 samples: the mean's standard error is sigma/sqrt(150) = 1.6e-4; 5
  // standard errors (4 of them 8e-4) makes a false failure ~1e-6 likely. The
  // sample deviation's relative standard error is 1/sqrt(2 x 149) = 5.8 %;
  // 30 % is 5 of them.
  EXPECT_NEAR(mean, 0.01, 8e-4);
  EXPECT_NEAR(std::sqrt(var), 0.002, 0.3 * 0.002);
}

TEST(SceneBuilder, BadGrainMeshIsRefusedWithTheKindNamed) {
  // A 40:1 rectangle at 8 mm elements: 2 elements across 1.06 mm, 5 along
  // 42.5 mm, aspect ratio 16 > 8.
  SceneSpec s = paper_fig3a();
  s.grains.resize(2);
  s.grains[1].shape = GrainShape::rectangle;
  s.grains[1].aspect_ratio = 40;
  s.grains[1].element_size = 8e-3;
  try {
    build_scene(s);
    FAIL() << "aspect-16 elements accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mesh quality: grain kind 1 (rectangle): element 0 has aspect ratio 16", 0),
              0u)
        << e.what();
  }
  // The same kind passes when the limit allows it: the limits are the spec's.
  s.mesh_quality.max_aspect_ratio = 20;
  EXPECT_NO_THROW(build_scene(s));
}

TEST(SceneBuilder, KGrainsMoreThanExistIsRefused) {
  SceneSpec s = paper_fig3a();
  s.initial.count = 60;
  try {
    build_scene(s);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "initial velocity: k_grains count 60 outside [0, 52] (the number of grains)");
  }
}

TEST(AddGrain, AppendsBodyBlockAndRotatedNodes) {
  Model m;
  m.materials = {LinearElastic{}};
  const GrainMesh g = mesh_round(paper_area, 1);
  const Index b0 = add_grain(m, g, 0.01, 0.02, 0, ElementKind::quad4_1pt, 0, 0, "round");
  const Index b1 = add_grain(m, g, 0.05, 0.02, pi / 7, ElementKind::quad4_1pt, 0, 0, "round");
  EXPECT_EQ(b0, 0);
  EXPECT_EQ(b1, 1);
  ASSERT_EQ(m.blocks.size(), 1u);
  EXPECT_EQ(m.blocks[0].n_elements(), 128);
  EXPECT_EQ(m.blocks[0].sxx.size(), 128u);  // stress state sized with the elements
  const Body& b = m.bodies[1];
  EXPECT_EQ(b.node_begin, g.n_nodes());
  EXPECT_EQ(b.node_end, 2 * g.n_nodes());
  EXPECT_EQ(b.elem_begin, 64);
  EXPECT_EQ(b.elem_end, 128);
  for (Index n = b.node_begin; n < b.node_end; ++n) {
    EXPECT_EQ(m.nodes.body[n], 1);
    EXPECT_EQ(m.nodes.x0[n], m.nodes.x[n]);
    // Rigid placement preserves each node's distance from the centroid
    // (1e-15 m: rounding of the rotation at 4 mm).
    const Index k = n - b.node_begin;
    EXPECT_NEAR(std::hypot(m.nodes.x[n] - 0.05, m.nodes.y[n] - 0.02), std::hypot(g.x[k], g.y[k]), 1e-15);
  }
  for (Index e = 0; e < m.blocks[0].n_elements(); ++e) EXPECT_GT(signed_area(m, m.blocks[0], e), 0);
  // A tri3 mesh needs a tri3 kind: a quad kind refuses it.
  EXPECT_THROW(add_grain(m, quads_to_triangles(g), 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "x"), SceneError);
}

}  // namespace
}  // namespace granfem
