// Rigid rough wall: only grain NODES are tested against the half-disk
// asperities (rigid_wall_contact.hpp), so an asperity tip can sink between
// two boundary nodes of a grain by the circle's sag over the segment,
// r - sqrt(r^2 - L^2/4) ~ L^2 / (8 r). This test measures the worst depth of
// the asperity circle into the grain's boundary polygon while a grain is
// pressed onto an asperity with the tip at every position along a boundary
// segment (the positions a grain sliding over the wall passes through), and
// checks it against the reported node penetration plus that sag.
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
    run.segment_length = std::max(run.segment_length, std::hypot(m.nodes.x[q] - m.nodes.x[p], m.nodes.y[q] - m.nodes.y[p]));
  }
  // Until 2000 steps after the first NODE contact with the asperity (~15 um
  // of squeeze beyond it); a tip at mid-segment first sinks by the sag
  // (0.075 mm, ~1e4 steps at 0.1 m/s) unseen.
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
    if (since_contact >= 0) ++since_contact;
    else if (node_depth > 0) since_contact = 0;
  }
  Real vmax = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) vmax = std::max(vmax, std::hypot(m.nodes.vx[i], m.nodes.vy[i]));
  run.one_step = (vmax + v) * solver.dt();
  run.max_penetration = solver.contact()->stats().max_penetration;
  run.pass_through = solver.contact()->stats().pass_through_events;
  return run;
}

TEST(AsperityTip, DepthBetweenNodesWithinReportedPenetrationPlusSag) {
  // Asperities of the grain's equal-area radius (the scene default, r_a = d/2).
  const Real r = std::sqrt(grain_area / kPi);
  Real worst_excess = 0;
  for (int j = 0; j <= 4; ++j) {
    const Real angle = j * (kPi / 16) / 4;  // tip from a vertex (j = 0) to mid-segment (j = 4)
    const TipRun run = press_on_asperity(angle, r);
    const Real L = run.segment_length;
    const Real sag = r - std::sqrt(r * r - 0.25 * L * L);
    std::printf("tip at %.2f of a half segment: worst tip depth %.3e m, deepest node %.3e m, reported penetration "
                "%.3e m, sag %.3e m (L^2/8r %.3e m)\n",
                j / 4.0, run.worst_tip_depth, run.worst_node_depth, run.max_penetration, sag, L * L / (8 * r));
    // Validity: the grain's nodes were pressed onto the asperity, and the
    // reported penetration covers them.
    ASSERT_GT(run.worst_node_depth, 0) << "no node contact at angle " << angle;
    ASSERT_LE(run.worst_node_depth, run.max_penetration + run.one_step);
    EXPECT_EQ(run.pass_through, 0);
    // The bound: the circle reaches at most its sag beyond the chord through
    // two nodes that are themselves at most max_penetration inside it (plus
    // one step of travel: positions are a step past the last evaluation).
    EXPECT_LE(run.worst_tip_depth, run.max_penetration + sag + run.one_step) << "angle " << angle;
    worst_excess = std::max(worst_excess, run.worst_tip_depth - run.max_penetration);
    if (j == 4) {
      // Mid-segment: the node-only check really is blind there (the test
      // would be vacuous otherwise), and the tip gets a good part of the way
      // to the bound (a grain squeezed this hard pushes its nodes down onto
      // the circle's flanks).
      EXPECT_GT(run.worst_tip_depth, run.max_penetration + 0.5 * sag);
    }
  }
  std::printf("worst tip depth beyond the reported penetration: %.3e m\n", worst_excess);
}

}  // namespace
}  // namespace granfem
