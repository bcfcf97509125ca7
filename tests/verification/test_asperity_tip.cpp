// Rigid rough wall: the half-disk asperities meet the grains' boundary chords
// (rigid_wall_contact.hpp: asperity_to_segments). Tested against the grain
// NODES only, as before, an asperity tip could sink between two boundary
// nodes by the circle's sag over the segment, r - sqrt(r^2 - L^2/4) ~
// L^2 / (8 r) = 75 um here, unseen by the reported penetration. This test
// measures the worst depth of the asperity circle into the grain's boundary
// polygon while a grain is pressed onto an asperity with the tip at every
// position along a boundary segment (the positions a grain sliding over the
// wall passes through), and checks that the reported penetration is that
// depth, wherever the tip is. Measured with the node-only test: at
// mid-segment 8.1e-5 m of tip depth against 8.1e-6 m reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/contact/node_to_segment.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

constexpr Real kPi = 3.14159265358979323846;

struct TipRun {
  Real worst_tip_depth = 0;   // deepest circle into the boundary polygon [m]
  Real max_penetration = 0;   // reported (node-based) over the run [m]
  Real worst_node_depth = 0;  // deepest boundary node inside the asperity circle [m]
  Real one_step = 0;          // the fastest node's travel in one step [m]
  Real segment_length = 0;    // longest boundary segment of the grain [m]
  Index pass_through = 0;
};

// Grain rotated by `angle` [rad] from "vertex at the bottom" (0) towards
// "segment midpoint at the bottom" (pi/16), above one asperity of radius r
// [m] centred at the origin on the bottom wall line y = 0; a smooth top wall
// with friction (it holds the grain on the bump, which is unstable otherwise)
// presses it down at 0.1 m/s.
TipRun press_on_asperity(Real angle, Real r) {
  Model m = steel_model();
  m.group_names.push_back("top");
  const Real R = round_outer_radius(grain_area, 16);
  const Real v = 0.1;
  // Lowest boundary point: the vertex at -pi/2 + angle, R cos(angle) below
  // the centre (angle in [0, pi/16]); 0.1 um clear of the asperity's top.
  const Real cy = r + R * std::cos(angle) + 1e-7;
  const GrainMesh mesh = mesh_round(grain_area, 1);
  const Index b = add_grain(m, mesh, 0.0, cy, angle, ElementKind::quad4_1pt, 0, 0, "round");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) m.nodes.vy[i] = -v;
  RigidWall bottom;
  bottom.name = "bottom";
  bottom.asperity_radius = r;
  bottom.asperity_s = {0.0};
  RigidWall top;
  top.name = "top";
  top.py = cy + R + 1e-7;
  top.ny = -1;
  top.vy = -v;
  top.group = 2;
  m.walls = {bottom, top};
  SolverSettings ss;
  ss.threads = 1;
  ContactSettings cs;
  cs.friction.push_back({0, 2, {0.5, 0.5, 0}});
  ExplicitSolver solver(m, ss, cs);
  const std::vector<Index> loop = mesh_boundary_loop(mesh);
  TipRun run;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Index p = m.bodies[b].node_begin + loop[k], q = m.bodies[b].node_begin + loop[(k + 1) % loop.size()];
    run.segment_length =
        std::max(run.segment_length, std::hypot(m.nodes.x[q] - m.nodes.x[p], m.nodes.y[q] - m.nodes.y[p]));
  }
  // Until 2000 steps after the circle first reaches the polygon (~15 um of
  // squeeze beyond it at 0.1 m/s).
  Step since_contact = -1;
  for (Step n = 0; n < 40000 && since_contact < 2000; ++n) {
    solver.step();
    Real dmin = 1e300, node_depth = 0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Index p = m.bodies[b].node_begin + loop[k], q = m.bodies[b].node_begin + loop[(k + 1) % loop.size()];
      dmin = std::min(dmin, distance_to_segment(0.0, 0.0, m.nodes.x[p], m.nodes.y[p], m.nodes.x[q], m.nodes.y[q]));
      node_depth = std::max(node_depth, r - std::hypot(m.nodes.x[p], m.nodes.y[p]));
    }
    run.worst_tip_depth = std::max(run.worst_tip_depth, r - dmin);
    run.worst_node_depth = std::max(run.worst_node_depth, node_depth);
    if (since_contact >= 0)
      ++since_contact;
    else if (r - dmin > 0)
      since_contact = 0;
  }
  Real vmax = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) vmax = std::max(vmax, std::hypot(m.nodes.vx[i], m.nodes.vy[i]));
  run.one_step = (vmax + v) * solver.dt();
  run.max_penetration = solver.contact()->stats().max_penetration;
  run.pass_through = solver.contact()->stats().pass_through_events;
  return run;
}

TEST(AsperityTip, TipDepthBetweenNodesIsTheReportedPenetration) {
  // Asperities of the grain's equal-area radius (the scene default, r_a = d/2).
  const Real r = std::sqrt(grain_area / kPi);
  Real worst_excess = 0;
  for (int j = 0; j <= 4; ++j) {
    const Real angle = j * (kPi / 16) / 4;  // tip from a vertex (j = 0) to mid-segment (j = 4)
    const TipRun run = press_on_asperity(angle, r);
    const Real L = run.segment_length;
    const Real sag = r - std::sqrt(r * r - 0.25 * L * L);
    std::printf(
        "tip at %.2f of a half segment: worst tip depth %.3e m, deepest node %.3e m, reported penetration "
        "%.3e m, sag %.3e m (L^2/8r %.3e m)\n",
        j / 4.0, run.worst_tip_depth, run.worst_node_depth, run.max_penetration, sag, L * L / (8 * r));
    // Validity: the circle was pressed into the grain (depth far above
    // round-off, ~1e-16 m at these coordinates).
    ASSERT_GT(run.worst_tip_depth, 1e-8) << "no contact at angle " << angle;
    EXPECT_EQ(run.pass_through, 0);
    // The reported penetration is the tip's depth into the polygon (plus one
    // step of travel: positions are a step past the last evaluation), at a
    // vertex and between the nodes alike.
    EXPECT_LE(run.worst_tip_depth, run.max_penetration + run.one_step) << "angle " << angle;
    // ... and the depth stays at the contact's scale, not the sag's: measured
    // 5.4e-6 m with the tip at a vertex, 2.7e-7 m at mid-segment (the grain
    // rolls off the bump's top there), against 8.1e-5 m at mid-segment with
    // the node-only test; 0.2 sag = 15 um separates the two.
    EXPECT_LT(run.worst_tip_depth, 0.2 * sag) << "angle " << angle;
    worst_excess = std::max(worst_excess, run.worst_tip_depth - run.max_penetration);
  }
  std::printf("worst tip depth beyond the reported penetration: %.3e m\n", worst_excess);
}

// The chord contact is the gradient of its booked energy (1/2) k pen^2 along
// each chord, continuous at the vertices (where it is the node contact), so a
// frictionless, undamped grain rattling in a rough wall's valley keeps its
// energy: balance to the impact tests' O(dt^2) bound, 1e-3 (test_impact.cpp).
// The grain's 16 vertices meet the asperities' flanks at every angle as it
// spins, so chord interiors and vertices both carry the contact.
TEST(AsperityTip, GrainRattlingBetweenAsperitiesConservesEnergy) {
  Model m = steel_model();
  const Real r = std::sqrt(grain_area / kPi);
  const GrainMesh mesh = mesh_round(grain_area, 1);
  const Index b = add_grain(m, mesh, -1.65 * r, 1.4 * r, 0.1, ElementKind::quad4_1pt, 0, 0, "round");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = 0.5;
    m.nodes.vy[i] = -0.3;
  }
  RigidWall bottom;
  bottom.name = "bottom";
  bottom.asperity_radius = r;
  // Tangent (-1, 0): s = -x. Asperities at x = -3.3 r, 0, 3.3 r (valleys 1.3 r
  // wide at the line); the grain starts mid-valley, 0.16 r clear of both.
  bottom.asperity_s = {3.3 * r, 0.0, -3.3 * r};
  RigidWall top;  // a smooth lid 0.3 r above the grain keeps it rattling
  top.name = "top";
  top.py = 2.7 * r;
  top.ny = -1;
  m.walls = {bottom, top};
  SolverSettings ss;
  ss.threads = 1;
  ExplicitSolver solver(m, ss, ContactSettings{});
  Index touches = 0;
  bool was = false;
  Real balance = 0;
  while (solver.time() < 1e-2) {
    solver.step();
    const bool now = solver.contact()->stats().active_contacts > 0;
    touches += now && !was;
    was = now;
    if (solver.step_count() % 1000 == 0) {
      solver.update_energy();
      balance = std::max(balance, solver.energy().balance_error());
    }
  }
  solver.update_energy();
  balance = std::max(balance, solver.energy().balance_error());
  const ContactStats& st = solver.contact()->stats();
  std::printf("rattling grain: %d contacts, balance error %.3e, max penetration %.3e m, pass-through %d\n",
              static_cast<int>(touches), balance, st.max_penetration, static_cast<int>(st.pass_through_events));
  ASSERT_GE(touches, 3) << "precondition: several impacts (asperities and lid)";
  EXPECT_LT(balance, 1e-3);
  EXPECT_EQ(st.pass_through_events, 0);
  // Penetration at 0.5 m/s: the impact tests' scale (~1e-3 of an element, 0.85 mm).
  EXPECT_LT(st.max_penetration, 2e-3 * 0.85e-3);
}

}  // namespace
}  // namespace granfem
