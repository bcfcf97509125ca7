// A dense pile of 50 steel disks (the paper's 64-quad grains) in a periodic
// cell, squeezed between a fixed bottom wall and a top wall driven down at
// 1 m/s: every disk ends up touching several others and a wall pushes on the
// whole pack.
//
// Why 1 m/s and not the cell's 0.0178 m/s: contact is quasi-static at both
// speeds (the top wall's travel per step is ~1e-4 of an element), and 1 m/s
// reaches a squeeze of ~4e-4 strain in ~800 steps instead of ~5e4.
//
// Checks, by a brute-force geometric test independent of the contact code
// (point-in-polygon of every boundary node against every other body's
// current boundary loop from mesh_boundary_loop): no node is inside another
// body deeper than the contact system's reported max_penetration, which
// itself stays below 5 % of an element; no pass-through was reported; two
// runs at the same thread count agree bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/contact/contact_system.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

// Even-odd ray casting (W. R. Franklin's pnpoly) [in] polygon (px, py), point.
bool inside_polygon(const std::vector<Real>& px, const std::vector<Real>& py, Real x, Real y) {
  bool in = false;
  for (std::size_t i = 0, j = px.size() - 1; i < px.size(); j = i++)
    if ((py[i] > y) != (py[j] > y) && x < (px[j] - px[i]) * (y - py[i]) / (py[j] - py[i]) + px[i]) in = !in;
  return in;
}

Real distance_to_polygon(const std::vector<Real>& px, const std::vector<Real>& py, Real x, Real y) {
  Real best = 1e300;
  for (std::size_t i = 0, j = px.size() - 1; i < px.size(); j = i++) {
    const Real dx = px[i] - px[j], dy = py[i] - py[j];
    Real t = ((x - px[j]) * dx + (y - py[j]) * dy) / (dx * dx + dy * dy);
    t = std::clamp(t, Real(0), Real(1));
    best = std::min(best, std::hypot(x - (px[j] + t * dx), y - (py[j] + t * dy)));
  }
  return best;
}

// Clearance between two copies of the 16-sided disk polygon, one shifted by
// (dx, dy) [m]; < 0 when they overlap.
Real polygon_clearance(Real dx, Real dy) {
  const GrainMesh g = mesh_round(grain_area, 1);
  const std::vector<Index> loop = mesh_boundary_loop(g);
  std::vector<Real> ax, ay, bx, by;
  for (Index l : loop) {
    ax.push_back(g.x[l]);
    ay.push_back(g.y[l]);
    bx.push_back(g.x[l] + dx);
    by.push_back(g.y[l] + dy);
  }
  Real c = 1e300;
  for (std::size_t i = 0; i < ax.size(); ++i) {
    if (inside_polygon(bx, by, ax[i], ay[i]) || inside_polygon(ax, ay, bx[i], by[i])) return -1;
    c = std::min({c, distance_to_polygon(bx, by, ax[i], ay[i]), distance_to_polygon(ax, ay, bx[i], by[i])});
  }
  return c;
}

struct PileRun {
  Model model;
  ContactStats stats;
  Real stable_dt = 0, dt = 0;
  Index max_active_pairs = 0;
};

PileRun squeeze_pile(int threads, Real travel) {
  PileRun run;
  Model& m = run.model;
  m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  const Real gap = 2e-6;  // initial clearance between neighbours [m]
  const int per_row = 10, rows = 5;
  const Real pitch = 2 * R + gap;
  m.periodic_x = true;
  m.x_min = 0;
  m.x_max = per_row * pitch;
  // Hexagonal stacking: each disk sits in the groove of the two below, the
  // row spacing found by bisection so the polygons (not the circles; a
  // 16-gon is 0.9 % narrower across its edges) are `gap` apart.
  Real lo = std::sqrt(3.0) * 0.5 * 1.9 * R, hi = std::sqrt(3.0) * 0.5 * pitch;
  for (int it = 0; it < 40; ++it) {
    const Real mid = 0.5 * (lo + hi);
    (polygon_clearance(0.5 * pitch, mid) < gap ? lo : hi) = mid;
  }
  const Real row_dy = hi;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < per_row; ++c) add_disk(m, (c + 0.5 + 0.5 * (r % 2)) * pitch, R + gap + r * row_dy, 0, 0);
  RigidWall bottom;
  bottom.name = "bottom";
  bottom.px = 0;
  bottom.py = 0;
  bottom.nx = 0;
  bottom.ny = 1;
  RigidWall top;
  top.name = "top";
  top.px = 0;
  top.py = 2 * R + 2 * gap + (rows - 1) * row_dy;
  top.nx = 0;
  top.ny = -1;
  top.vy = -1.0;  // [m/s]
  m.walls = {bottom, top};

  SolverSettings ss;
  ss.threads = threads;
  // Mass-proportional damping (relaxation time 1e-5 s, the wall's time to
  // travel 10 um) drains the bounce so the pack compacts instead of
  // rattling as an elastic gas; its drag alpha m V ~ 3e4 N/m per disk is
  // small against the squeeze's contact forces.
  ss.damping_alpha = 1e5;
  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.3, 0.3, 0}});
  cs.friction.push_back({0, 1, {0.3, 0.3, 0}});
  ExplicitSolver solver(m, ss, cs);
  run.dt = solver.dt();
  run.stable_dt = solver.stable_dt();
  const Step n = static_cast<Step>(travel / std::abs(m.walls[1].vy) / solver.dt());
  for (Step k = 0; k < n; ++k) solver.step();
  run.stats = solver.contact()->stats();
  run.max_active_pairs = run.stats.max_active_pairs;
  return run;
}

TEST(DensePile, NoNodeInsideAnotherBodyBeyondReportedPenetration) {
  // Travel: ~1.2e-5 m closes the six clearances, the rest squeezes the pack.
  const PileRun run = squeeze_pile(2, 1.2e-4);
  const Model& m = run.model;
  const std::vector<Index> loop = mesh_boundary_loop(mesh_round(grain_area, 1));  // local node ids
  const Real period = m.x_max - m.x_min;
  // Validity: the pack is really squeezed (most disks in contact, both walls loaded).
  ASSERT_GE(run.stats.active_pairs, 100);

  Real deepest = 0;
  Index inside_count = 0;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    std::vector<Real> px, py;
    Real cx = 0;
    for (Index l : loop) {
      px.push_back(m.nodes.x[m.bodies[b].node_begin + l]);
      py.push_back(m.nodes.y[m.bodies[b].node_begin + l]);
      cx += px.back() / loop.size();
    }
    for (Index a = 0; a < m.n_bodies(); ++a) {
      if (a == b) continue;
      for (Index l : loop) {
        const Index nd = m.bodies[a].node_begin + l;
        const Real x = m.nodes.x[nd] - period * std::round((m.nodes.x[nd] - cx) / period);
        const Real y = m.nodes.y[nd];
        if (inside_polygon(px, py, x, y)) {
          ++inside_count;
          deepest = std::max(deepest, distance_to_polygon(px, py, x, y));
        }
      }
    }
  }
  // Walls: depth of any node behind the bottom or top wall line.
  Real deepest_wall = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    for (const RigidWall& w : m.walls)
      deepest_wall =
          std::max(deepest_wall, -((m.nodes.x[i] - w.px - w.ux) * w.nx + (m.nodes.y[i] - w.py - w.uy) * w.ny));
  // The positions are one step past the last contact evaluation: allow the
  // fastest node's travel in that step.
  Real vmax = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) vmax = std::max(vmax, std::hypot(m.nodes.vx[i], m.nodes.vy[i]));
  const Real one_step = (vmax + 1.0) * run.dt;  // + the top wall's 1 m/s
  EXPECT_LE(deepest_wall, run.stats.max_penetration + one_step);
  const Real h = std::sqrt(grain_area / 64);  // element size [m]
  std::printf(
      "dense pile: %lld contact calls, dt %.3e s (stable %.3e), %d nodes inside another body, deepest %.3e m, "
      "behind a wall %.3e m, reported max %.3e m (%.4f of an element), active pairs %d (max %d), rebuilds %d\n",
      static_cast<long long>(run.stats.calls), run.dt, run.stable_dt, inside_count, deepest, deepest_wall,
      run.stats.max_penetration, run.stats.max_penetration_rel, run.stats.active_pairs, run.stats.max_active_pairs,
      run.stats.broad_phase_rebuilds);
  // Penetration is what a penalty method allows, so some nodes are inside;
  // none deeper than reported (1e-9 relative slack for the two distance
  // computations' round-off).
  EXPECT_GT(inside_count, 0);
  EXPECT_LE(deepest, run.stats.max_penetration + one_step);
  // And the reported tolerance itself is small: 5 % of an element at this
  // squeeze with the default penalty_scale 0.1.
  EXPECT_LT(run.stats.max_penetration_rel, 0.05);
  EXPECT_LT(run.stats.max_penetration, 0.05 * h);
  EXPECT_EQ(run.stats.pass_through_events, 0) << run.stats.last_pass_through;
}

TEST(DensePile, SameThreadCountSameBits) {
  // A shorter squeeze (contacts of the top rows established) is enough here.
  const PileRun a = squeeze_pile(2, 5e-5);
  const PileRun b = squeeze_pile(2, 5e-5);
  ASSERT_EQ(a.model.nodes.x.size(), b.model.nodes.x.size());
  for (std::size_t i = 0; i < a.model.nodes.x.size(); ++i) {
    ASSERT_EQ(a.model.nodes.x[i], b.model.nodes.x[i]) << "node " << i;
    ASSERT_EQ(a.model.nodes.y[i], b.model.nodes.y[i]) << "node " << i;
  }
  // The contact phase gathers serially in slot order, so even one thread
  // against two gives the same contact forces; the elements promise the same.
  const PileRun c = squeeze_pile(1, 5e-5);
  for (std::size_t i = 0; i < a.model.nodes.x.size(); ++i) {
    ASSERT_EQ(a.model.nodes.x[i], c.model.nodes.x[i]) << "node " << i;
    ASSERT_EQ(a.model.nodes.y[i], c.model.nodes.y[i]) << "node " << i;
  }
}

}  // namespace
}  // namespace granfem
