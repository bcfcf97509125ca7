// Node-to-segment contact: projection geometry; the penalty force is the
// negative gradient of the stored energy (finite differences), carries no net
// force or moment; one pair alone equals the same pair inside a scene full of
// distant bodies (LAMMPS "single vs plain" consistency); the default penalty
// shrinks the stable step by no more than a few percent.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/contact/node_to_segment.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

TEST(NodeToSegment, ProjectionGapAndNormal) {
  // Segment (0,0) -> (2,0): body on the left (y > 0), outward normal -y.
  const SegmentProjection p = project_on_segment(0.5, -0.25, 0, 0, 2, 0);
  EXPECT_DOUBLE_EQ(p.xi, 0.25);
  EXPECT_DOUBLE_EQ(p.gap, 0.25);  // outside, below
  EXPECT_DOUBLE_EQ(p.nx, 0.0);
  EXPECT_DOUBLE_EQ(p.ny, -1.0);
  const SegmentProjection q = project_on_segment(1.5, 0.1, 0, 0, 2, 0);
  EXPECT_DOUBLE_EQ(q.xi, 0.75);
  EXPECT_DOUBLE_EQ(q.gap, -0.1);                                 // inside the body
  EXPECT_DOUBLE_EQ(distance_to_segment(3, 0, 0, 0, 2, 0), 1.0);  // clamped to b
}

// Two 2x1-element blocks, the upper one pushed down into the lower one so
// that its bottom nodes penetrate the lower block's top face.
Model two_blocks(Real overlap, Real shift_x) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec lower;
  lower.lx = 4e-3;
  lower.ly = 1e-3;
  lower.nx = 4;
  lower.ny = 1;
  add_rectangle_body(m, lower);
  RectangleMeshSpec upper = lower;
  upper.lx = 2e-3;
  upper.nx = 2;
  upper.x0 = 1e-3 + shift_x;
  upper.y0 = 1e-3 - overlap;
  add_rectangle_body(m, upper);
  for (Real& mass : m.nodes.mass) mass = 1e-3;
  return m;
}

Real stored_energy(Model m, const ContactSettings& cs) {
  ContactSystem c(m, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  std::fill(m.nodes.fx.begin(), m.nodes.fx.end(), 0.0);
  c.add_forces(m, 1e-9, e, f, d, w);
  return e;
}

TEST(NodeToSegment, ForceIsMinusGradientOfPenaltyEnergy) {
  const ContactSettings cs;  // frictionless, undamped
  Model m = two_blocks(2e-6, 0.13e-3);
  ContactSystem c(m, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  c.add_forces(m, 1e-9, e, f, d, w);
  ASSERT_GT(e, 0) << "no penetration: nothing to test";
  // Central differences of the stored energy per node coordinate; the
  // energy is quadratic in the gap, so the step 1e-9 m (5e-4 of the
  // penetration) gives ~1e-7 relative truncation error.
  const Real h = 1e-9;
  Real fmax = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    fmax = std::max({fmax, std::abs(m.nodes.fx[i]), std::abs(m.nodes.fy[i])});
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    for (int comp = 0; comp < 2; ++comp) {
      Model p = m, q = m;
      (comp ? p.nodes.y : p.nodes.x)[i] += h;
      (comp ? q.nodes.y : q.nodes.x)[i] -= h;
      const Real grad = (stored_energy(p, cs) - stored_energy(q, cs)) / (2 * h);
      const Real force = comp ? m.nodes.fy[i] : m.nodes.fx[i];
      EXPECT_NEAR(force, -grad, 1e-6 * fmax) << "node " << i << " component " << comp;
    }
}

TEST(NodeToSegment, NoNetForceOrMoment) {
  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.5, 0.5, 0}});
  Model m = two_blocks(3e-6, 0.37e-3);
  for (Index i = m.bodies[1].node_begin; i < m.bodies[1].node_end; ++i) m.nodes.vx[i] = 0.3;  // sliding
  ContactSystem c(m, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  // dt 1e-5 s: the trial elastic slip k_t v dt (6e4 N/m) exceeds mu f_n, so
  // the pair slides in this one call.
  c.add_forces(m, 1e-5, e, f, d, w);
  Real sx = 0, sy = 0, mz = 0, scale = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    sx += m.nodes.fx[i];
    sy += m.nodes.fy[i];
    mz += m.nodes.x[i] * m.nodes.fy[i] - m.nodes.y[i] * m.nodes.fx[i];
    scale += std::hypot(m.nodes.fx[i], m.nodes.fy[i]);
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(std::abs(sx), 1e-12 * scale);
  EXPECT_LT(std::abs(sy), 1e-12 * scale);
  // Moment: zero for the normal part; the tangential pair acts a penetration
  // depth apart, so |M| <= F_t x penetration.
  EXPECT_LE(std::abs(mz), scale * 3e-6);
  EXPECT_GT(f, 0) << "the sliding pair dissipated nothing";
}

TEST(NodeToSegment, SinglePairEqualsSamePairAmongManyBodies) {
  const ContactSettings cs;
  Model alone = two_blocks(2e-6, 0.2e-3);
  Model crowd = alone;
  for (int b = 0; b < 30; ++b) {  // distant bodies, some touching each other
    RectangleMeshSpec r;
    r.lx = 1e-3;
    r.ly = 1e-3;
    r.nx = 2;
    r.ny = 2;
    r.x0 = 0.02 + (b % 10) * 0.99e-3;
    r.y0 = 0.01 + (b / 10) * 2e-3;
    add_rectangle_body(crowd, r);
  }
  crowd.nodes.mass.assign(crowd.nodes.n_nodes(), 1e-3);
  ContactSystem ca(alone, cs), cc(crowd, cs);
  Real e1 = 0, e2 = 0, f = 0, d = 0, w = 0;
  ca.add_forces(alone, 1e-9, e1, f, d, w);
  cc.add_forces(crowd, 1e-9, e2, f, d, w);
  ASSERT_GT(e1, 0);
  for (Index i = 0; i < alone.nodes.n_nodes(); ++i) {
    EXPECT_EQ(alone.nodes.fx[i], crowd.nodes.fx[i]) << "node " << i;
    EXPECT_EQ(alone.nodes.fy[i], crowd.nodes.fy[i]) << "node " << i;
  }
}

TEST(NodeToSegment, PassThroughIsReportedNotHidden) {
  // The upper block sunk 0.7 element sizes into a 4-element-thick lower
  // one: its bottom nodes are past the pass-through depth (0.5 of the master
  // element) from the nearest face, so they get no (wrong-way) force and the
  // event is counted and named. (Skin 1 mm so that the crossed face is a
  // candidate of this artificial start; in a run the crossed face was listed
  // when the node was still outside.)
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec lower;
  lower.lx = 4e-3;
  lower.ly = 4e-3;
  lower.nx = 4;
  lower.ny = 4;
  add_rectangle_body(m, lower);
  RectangleMeshSpec upper;
  upper.lx = 2e-3;
  upper.ly = 1e-3;
  upper.nx = 2;
  upper.ny = 1;
  upper.x0 = 1.25e-3;
  upper.y0 = 4e-3 - 0.7e-3;
  add_rectangle_body(m, upper);
  m.nodes.mass.assign(m.nodes.n_nodes(), 1e-3);
  ContactSettings wide;
  wide.skin = 1e-3;
  ContactSystem c(m, wide);
  Real e = 0, f = 0, d = 0, w = 0;
  c.add_forces(m, 1e-9, e, f, d, w);
  EXPECT_GE(c.stats().pass_through_events, 1);
  EXPECT_NE(c.stats().last_pass_through.find("pass-through"), std::string::npos) << c.stats().last_pass_through;
  EXPECT_NE(c.stats().last_pass_through.find("inside body"), std::string::npos);
  // A node that stays through is one event, not one per step.
  const Index before = c.stats().pass_through_events;
  c.add_forces(m, 1e-9, e, f, d, w);
  EXPECT_EQ(c.stats().pass_through_events, before);
  // A shallow penetration is a contact, not a pass-through.
  Model ok = two_blocks(2e-6, 0.25e-3);
  ContactSystem c2(ok, ContactSettings{});
  c2.add_forces(ok, 1e-9, e, f, d, w);
  EXPECT_EQ(c2.stats().pass_through_events, 0);
  EXPECT_GT(c2.stats().active_contacts, 0);
  EXPECT_NEAR(c2.stats().penetration_now, 2e-6, 1e-12);
  EXPECT_NEAR(c2.stats().penetration_rel_now, 2e-6 / 1e-3, 1e-9);  // element size sqrt(1 mm^2)
}

TEST(ContactStableStep, DefaultPenaltyShrinksStableStepByAFewPercent) {
  // A 64-quad steel grain resting on a rigid wall next to another grain.
  auto build = [] {
    Model m;
    m.materials = {LinearElastic{}};
    const GrainMesh g = mesh_round(4.516e-5, 1);
    const Real R = round_outer_radius(4.516e-5, 16);
    add_grain(m, g, 0, R, 0, ElementKind::quad4_1pt, 0, 0, "round");
    add_grain(m, g, 2 * R, R, 0, ElementKind::quad4_1pt, 0, 0, "round");
    RigidWall w;
    w.name = "bottom";
    m.walls.push_back(w);
    return m;
  };
  Model a = build(), b = build();
  const SolverSettings ss;
  ExplicitSolver without(a, ss);
  ExplicitSolver with(b, ss, ContactSettings{});
  const Real ratio = with.stable_dt() / without.stable_dt();
  // The contact's own bound (elements at the boundary + penalty springs).
  const Real boundary_ratio = with.contact()->stable_step_limit(b) / without.stable_dt();
  std::printf("stable step with contact / without = %.4f; contact bound / elements' step = %.4f (penalty_scale 0.1)\n",
              ratio, boundary_ratio);
  // Contact may shorten the stable step by "a few percent": at most 5 %.
  EXPECT_GE(ratio, 0.95);
  EXPECT_LE(ratio, 1.0);
  EXPECT_GE(boundary_ratio, 0.95);
  // Ten times the penalty must cost visibly more: the limit follows the
  // stiffness (the bound is not ignored).
  ContactSettings stiff;
  stiff.penalty_scale = 1.0;
  Model c = build();
  ExplicitSolver with_stiff(c, ss, stiff);
  EXPECT_LT(with_stiff.stable_dt(), 0.9 * with.stable_dt());
}

}  // namespace
}  // namespace granfem
