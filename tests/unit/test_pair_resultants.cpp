// Per-body-pair contact resultants (force chains): kept only when asked for;
// a body-body pair's normal resultant is the total normal force between the
// two (both passes merged into one pair), a body-wall pair is tagged with the
// wall (body_b = -wall - 1); the active-pair count counts each pair once.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

Model stack() {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec lower;
  lower.lx = 4e-3;
  lower.ly = 1e-3;
  lower.nx = 4;
  lower.ny = 1;
  lower.y0 = -1e-6;  // 1 um into the floor
  add_rectangle_body(m, lower);
  RectangleMeshSpec upper = lower;
  upper.lx = 2e-3;
  upper.nx = 2;
  upper.x0 = 1.25e-3;
  upper.y0 = 1e-3 - 3e-6;  // 2 um into the lower block
  add_rectangle_body(m, upper);
  m.nodes.mass.assign(m.nodes.n_nodes(), 1e-3);
  RigidWall floor;
  floor.name = "bottom";
  m.walls.push_back(floor);
  return m;
}

TEST(PairResultants, OnlyWhenRequestedAndOnePerPair) {
  Model m = stack();
  ContactSettings cs;
  ContactSystem off(m, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  off.add_forces(m, 1e-9, e, f, d, w);
  EXPECT_TRUE(off.pair_resultants().empty()) << "resultants kept although no output asked for them";
  EXPECT_EQ(off.stats().active_pairs, 2);  // block-block and block-floor

  Model m2 = stack();
  cs.record_pair_forces = true;
  ContactSystem on(m2, cs);
  on.add_forces(m2, 1e-9, e, f, d, w);
  const auto& pr = on.pair_resultants();
  ASSERT_EQ(pr.size(), 2u);
  // Sorted by pair: (0, 1) first, then (0, floor).
  EXPECT_EQ(pr[0].body_a, 0);
  EXPECT_EQ(pr[0].body_b, 1);
  EXPECT_EQ(pr[1].body_a, 0);
  EXPECT_EQ(pr[1].body_b, -1);
  // The upper block's contact force: sum of the forces on its nodes; they
  // are all normal (+y) here, so its magnitude is the pair's fn.
  Real fy_upper = 0;
  for (Index i = m2.bodies[1].node_begin; i < m2.bodies[1].node_end; ++i) fy_upper += m2.nodes.fy[i];
  EXPECT_NEAR(pr[0].fn, fy_upper, 1e-9 * fy_upper);
  EXPECT_EQ(pr[0].ft, 0.0);
  // Contact point: on the interface (y = 1e-3 within the penetration), under the upper block.
  EXPECT_NEAR(pr[0].py, 1e-3, 3e-6);
  EXPECT_GT(pr[0].px, 1.25e-3);
  EXPECT_LT(pr[0].px, 3.25e-3);
  // Floor: pushes up on the lower block, at the wall line.
  EXPECT_GT(pr[1].fn, 0);
  EXPECT_NEAR(pr[1].py, 0.0, 1e-9);
}

}  // namespace
}  // namespace granfem
