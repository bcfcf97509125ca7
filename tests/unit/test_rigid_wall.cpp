// Rigid walls: distance to the line and to half-disk asperities (exact circle
// geometry, nearest periodic image), the asperity candidate search across the
// periodic boundary, and the wall's work on the grains.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/contact/rigid_wall_contact.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

RigidWall rough_bottom() {
  RigidWall w;
  w.name = "bottom";
  w.nx = 0;
  w.ny = 1;
  w.asperity_radius = 1e-3;
  // Tangent t = (-ny, nx) = (-1, 0): s = -x. Asperities at x = 0, 5, 10 mm... of a 20 mm period.
  for (int k = 0; k < 4; ++k) w.asperity_s.push_back(-5e-3 * k);
  return w;
}

TEST(RigidWall, DistanceToLineAndAsperity) {
  const RigidWall w = rough_bottom();
  const Index all[] = {0, 1, 2, 3};
  // Straight above asperity 1 (x = 5 mm): distance to its top.
  WallDistance d = wall_distance(w, false, 0, 5e-3, 1.5e-3, all, 4);
  EXPECT_EQ(d.asperity, 1);
  EXPECT_NEAR(d.phi, 0.5e-3, 1e-15);
  EXPECT_NEAR(d.ny, 1.0, 1e-15);
  // At 45 degrees from asperity 0's centre, inside it: radial normal.
  d = wall_distance(w, false, 0, 0.5e-3, 0.5e-3, all, 4);
  EXPECT_EQ(d.asperity, 0);
  EXPECT_NEAR(d.phi, std::sqrt(0.5) * 1e-3 - 1e-3, 1e-15);
  EXPECT_NEAR(d.nx, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(d.ny, std::sqrt(0.5), 1e-12);
  // Between asperities: the line.
  d = wall_distance(w, false, 0, 2.5e-3, 0.2e-3, all, 4);
  EXPECT_EQ(d.asperity, -1);
  EXPECT_NEAR(d.phi, 0.2e-3, 1e-15);
  // The wall moved by ux: the asperities move with it.
  RigidWall moved = w;
  moved.ux = 1e-3;
  d = wall_distance(moved, false, 0, 6e-3, 1.5e-3, all, 4);
  EXPECT_NEAR(d.phi, 0.5e-3, 1e-15);
}

// The circle clearance used by the activity manager: exact against
// line and asperities, across the periodic seam, never above the cap.
TEST(RigidWall, CircleClearanceIsExactAgainstLineAndAsperities) {
  const RigidWall w = rough_bottom();  // r_a = 1 mm at x = 0, 5, 10, 15 mm
  const Real rc = 1e-3;
  // Centre (2.5, 1.5) mm, between asperities 0 and 1 and below their tops +
  // rc: the band gap 1.5 - 1 - 1 = -0.5 mm, yet the clearance is the distance
  // to either asperity, sqrt(2.5^2 + 1.5^2) - 2 = 0.9155 mm, or the line's 0.5.
  EXPECT_NEAR(circle_wall_clearance(w, false, 0, 2.5e-3, 1.5e-3, rc, 1.0), 0.5e-3, 1e-15);
  // Higher up (centre 3 mm above the line, 2 mm of line clearance): the
  // asperities decide, hypot(2.5, 3) - 2 = 1.905 mm.
  EXPECT_NEAR(circle_wall_clearance(w, false, 0, 2.5e-3, 3e-3, rc, 1.0), std::hypot(2.5e-3, 3e-3) - 2e-3, 1e-15);
  // Overlapping asperity 1: negative.
  EXPECT_LT(circle_wall_clearance(w, false, 0, 5e-3, 1.5e-3, rc, 1.0), 0);
  // Period 20 mm: at x = 19 mm the nearest asperity is the image of x = 0 at
  // 20 mm (1 mm away), not x = 15 mm (4 mm away).
  EXPECT_NEAR(circle_wall_clearance(w, true, 20e-3, 19e-3, 2.5e-3, rc, 1.0), std::hypot(1e-3, 2.5e-3) - 2e-3, 1e-15);
  // Capped: a circle far above returns the cap.
  EXPECT_EQ(circle_wall_clearance(w, false, 0, 2.5e-3, 50e-3, rc, 1e-3), 1e-3);
}

TEST(RigidWall, AsperityImageAcrossPeriodicBoundary) {
  // Period 20 mm: asperity 0 at x = 0 is also at x = 20 mm.
  Model m;
  m.materials = {LinearElastic{}};
  m.periodic_x = true;
  m.x_min = -2.5e-3;
  m.x_max = 17.5e-3;
  RectangleMeshSpec r;
  r.x0 = 19.6e-3;
  r.y0 = 0.95e-3;
  r.lx = 1e-3;
  r.ly = 1e-3;
  r.nx = 1;
  r.ny = 1;  // its corner sits on the image's top
  add_rectangle_body(m, r);
  m.walls.push_back(rough_bottom());
  const BoundarySurface s = extract_boundary(m, 0.1);
  WallCandidates c;
  build_wall_candidates(m, s, 1e-4, c);
  bool found_image = false;
  for (Index i = 0; i < c.n_slots(); ++i)
    for (Index k = c.slot_begin[i]; k < c.slot_begin[i + 1]; ++k) found_image |= c.item[k] == 0;
  EXPECT_TRUE(found_image);
  const Index all[] = {0, 1, 2, 3};
  const WallDistance d = wall_distance(m.walls[0], wall_wraps(m, m.walls[0]), 20e-3, 20e-3, 0.95e-3, all, 4);
  EXPECT_EQ(d.asperity, 0);
  EXPECT_NEAR(d.phi, -0.05e-3, 1e-15);
}

TEST(RigidWall, WallWorkIsForceTimesWallVelocity) {
  // A block pressed onto a wall that drags it along x with friction: the
  // reported wall work of one call is F_contact . v_wall dt.
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec r;
  r.lx = 2e-3;
  r.ly = 1e-3;
  r.nx = 2;
  r.ny = 1;
  r.y0 = -1e-6;
  add_rectangle_body(m, r);
  m.nodes.mass.assign(m.nodes.n_nodes(), 1e-3);
  RigidWall w;
  w.name = "bottom";
  w.vx = 0.7;
  w.vy = 0.01;
  m.walls.push_back(w);
  ContactSettings cs;
  cs.friction.push_back({0, 1, {0.5, 0.5, 0}});
  ContactSystem c(m, cs);
  Real e = 0, f = 0, d = 0, work = 0;
  const Real dt = 1e-6;
  c.add_forces(m, dt, e, f, d, work);
  Real fx = 0, fy = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    fx += m.nodes.fx[i];
    fy += m.nodes.fy[i];
  }
  ASSERT_GT(fx, 0);  // dragged along +x by the moving wall
  EXPECT_NEAR(work, (fx * w.vx + fy * w.vy) * dt, 1e-12 * std::abs(work));
}

}  // namespace
}  // namespace granfem
