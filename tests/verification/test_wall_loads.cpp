// The loads the walls carry (solver/time/wall_loads.hpp): the force the grains
// exert on each wall, normal and tangential, and as stresses over the wall's
// length.
//
// Checks:
//  - a square grain squeezed between a fixed bottom wall and a top wall pressed
//    down by a constant load P (a force-controlled lid, integrated here):
//    once the grain has settled, each wall's normal stress is P / L and its
//    shear stress vanishes (frictionless walls), through the solver's own
//    ExplicitSolver::wall_loads;
//  - a block dragged over a wall under a normal load N: the wall's shear
//    stress is mu times its normal stress (ContactSystem::wall_resultants
//    resolved on the wall), positive along the wall tangent the way the
//    grains are dragged;
//  - a grain bouncing obliquely off a rough (frictional) wall: the wall's
//    time-integrated load (ExplicitSolver::wall_impulses, what walls.csv's
//    interval means are made of) is the grain's momentum change, normal and
//    tangential.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/contact/contact_system.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/wall_loads.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

TEST(WallLoads, SqueezedGrainEachWallCarriesTheLoadOverItsLength) {
  // A square grain (a round one stands on a single boundary node at each
  // wall, an unstable equilibrium between frictionless walls: it tips over
  // after ~25,000 steps and the lid falls).
  Model m = steel_model();
  RectangleMeshSpec sq;
  sq.lx = sq.ly = 4e-3;
  sq.nx = sq.ny = 4;
  const Index b = add_rectangle_body(m, sq);
  Real y_lo = 1e300, y_hi = -1e300;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    y_lo = std::min(y_lo, m.nodes.y[i]);
    y_hi = std::max(y_hi, m.nodes.y[i]);
  }
  const Real L = 0.02;  // wall length [m]: any value, the stresses must scale with 1 / L
  RigidWall bottom = floor_wall();
  bottom.py = y_lo - 1e-7;
  bottom.length = L;
  RigidWall top = floor_wall();
  top.name = "top";
  top.py = y_hi + 1e-7;
  top.ny = -1;
  top.length = L;
  m.walls = {bottom, top};
  SolverSettings ss;
  ss.threads = 1;
  ss.energy_alarm = 0;     // the lid is driven by the test between steps: the ledger is not under test here
  ss.damping_alpha = 2e4;  // [1/s]: settles the grain's own vibration within the run
  ContactSettings cs;
  cs.damping_ratio = 0.5;  // settles the lid's bounce on the grain
  ExplicitSolver solver(m, ss, cs);
  const Real P = 2e5;                     // applied load on the lid [N/m]
  const Real lid_mass = body_mass(m, b);  // [kg/m]
  const Real dt = solver.dt();
  std::vector<WallLoad> loads;
  Real lid_vy = 0;
  const Step steps = 40000;
  for (Step n = 0; n < steps; ++n) {
    solver.step();
    solver.wall_loads(loads);
    // The lid: pushed down by P, up by the grain (its normal force on the lid
    // is fn of the top wall, whose normal points down into the cell).
    lid_vy += dt * (-P + loads[1].fn) / lid_mass;
    m.walls[1].vy = lid_vy;
  }
  solver.update_energy();  // the contact forces of the final state
  solver.wall_loads(loads);
  ASSERT_EQ(loads.size(), 2u);
  EXPECT_EQ(loads[0].name, "bottom");
  EXPECT_EQ(loads[1].name, "top");
  // Validity: the grain is squeezed (the lid has come down onto it and stopped).
  ASSERT_LT(m.walls[1].uy, 0);
  ASSERT_LT(std::abs(lid_vy), 1e-9);  // [m/s]: at rest (measured 7e-14)
  std::printf("squeezed grain: sigma_bottom L / P - 1 = %.2e, sigma_top L / P - 1 = %.2e, lid at %.3e m, vy %.2e m/s\n",
              loads[0].sigma * L / P - 1, loads[1].sigma * L / P - 1, m.walls[1].uy, lid_vy);
  // 1e-9: the damped lid and grain have settled to round-off after 40,000
  // steps (measured 1.3e-13 and 5e-14 of P); a wrong wall, a wrong sign or no
  // division by L is off by 100 % or more.
  EXPECT_NEAR(loads[0].sigma, P / L, 1e-9 * P / L);
  EXPECT_NEAR(loads[1].sigma, P / L, 1e-9 * P / L);
  EXPECT_NEAR(loads[0].fn, P, 1e-9 * P);
  // Frictionless walls carry no shear (exactly: no tangential force at all).
  EXPECT_EQ(loads[0].tau, 0.0);
  EXPECT_EQ(loads[1].tau, 0.0);
}

// A rigid block dragged over a wall at constant speed under a normal load
// (the rig of test_sliding.cpp, reduced): all its contact forces from
// ContactSystem::add_forces.
TEST(WallLoads, SlidingBlockShearStressIsMuTimesNormalStress) {
  const Real lx = 4e-3, ly = 1e-3, N = 1e4, mu = 0.35;
  Model model = steel_model();
  RectangleMeshSpec r;
  r.lx = lx;
  r.ly = ly;
  r.nx = 4;
  r.ny = 1;
  add_rectangle_body(model, r);
  const Index nn = model.nodes.n_nodes();
  const Real mass = 7850.0 * lx * ly;
  for (Index i = 0; i < nn; ++i) model.nodes.mass[i] = mass / nn;
  RigidWall floor = floor_wall();
  floor.length = 0.05;
  model.walls.push_back(floor);
  ContactSettings cs;
  cs.damping_ratio = 0.5;
  cs.friction.push_back({0, 1, {mu, mu, 0}});
  ContactSystem contact(model, cs);
  const Real dt = 2e-8;
  Real vy = 0, stored = 0, fr = 0, dm = 0, work = 0;
  Nodes& nd = model.nodes;
  const auto step = [&](Real vx) {
    std::fill(nd.fx.begin(), nd.fx.end(), 0.0);
    std::fill(nd.fy.begin(), nd.fy.end(), 0.0);
    contact.add_forces(model, dt, stored, fr, dm, work);
    Real fcy = 0;
    for (Index i = 0; i < nn; ++i) fcy += nd.fy[i];
    vy += dt * (fcy - N) / mass;
    for (Index i = 0; i < nn; ++i) {
      nd.x[i] += dt * vx;
      nd.y[i] += dt * vy;
      nd.vx[i] = vx;
      nd.vy[i] = vy;
    }
  };
  for (int n = 0; n < 3000; ++n) step(0);   // pressed until the bounce has died out
  for (int n = 0; n < 250; ++n) step(0.1);  // elastic slip built up (mu N / k_t ~ 4e-8 m)
  Real worst = 0;
  WallLoad w;
  for (int n = 0; n < 5000; ++n) {
    step(0.1);
    const WallResultant g = contact.wall_resultants().at(0);
    w = resolve_wall_load(floor.name, false, g.fx, g.fy, floor.nx, floor.ny, model.thickness, floor.length);
    worst = std::max(worst, std::abs(w.tau / (mu * w.sigma) - 1));
  }
  std::printf("sliding block: worst |tau / (mu sigma) - 1| = %.2e, sigma L / N = %.6f\n", worst,
              w.sigma * floor.length / N);
  // The Coulomb cap makes |ft| = mu fn to round-off while sliding; 1e-12
  // leaves room for the sums' rounding only.
  EXPECT_LT(worst, 1e-12);
  // Pressed by N: sigma = N / L to the bounce left after 3000 steps (1e-3,
  // as test_sliding.cpp's pressed block).
  EXPECT_NEAR(w.sigma * floor.length, N, 1e-3 * N);
  // Dragged along +x over a wall whose tangent is -x: the wall holds the
  // grains back (G along -x), tau > 0.
  EXPECT_GT(w.tau, 0);
}

TEST(WallLoads, ImpulseIsTheGrainsMomentumChangeInAnObliqueBounce) {
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / 3.141592653589793);
  add_disk(m, 0, R + 2e-6, 0.5, -1.0);  // 2 um above the floor, 1 m/s down, 0.5 m/s along it
  RigidWall floor = floor_wall();
  floor.length = 0.05;
  m.walls.push_back(floor);
  SolverSettings ss;
  ss.threads = 1;
  ContactSettings cs;
  cs.damping_ratio = 0.2;
  cs.friction.push_back({0, 1, {0.5, 0.5, 0}});  // slips: 0.5 / 1 m/s is above mu (1 + e) / 2
  ExplicitSolver solver(m, ss, cs);
  Real px0, py0;
  total_momentum(m, px0, py0);
  std::vector<WallLoad> imp;
  Step steps = 0, quiet = 0;
  // Until the grain has left the wall and stayed off for 200 steps.
  while (steps < 200000 && quiet < 200) {
    solver.step();
    ++steps;
    std::vector<WallLoad> now;
    solver.wall_loads(now);
    quiet = now.at(0).fn == 0 && solver.time() > 1e-5 ? quiet + 1 : 0;
  }
  solver.wall_impulses(imp);
  Real px1, py1;
  total_momentum(m, px1, py1);
  ASSERT_EQ(imp.size(), 1u);
  const Real b = m.thickness;
  // G = the wall's force on the grain; n = +y, t = (-n_y, n_x) = -x.
  const Real gy = imp[0].fn * b, gx = -imp[0].ft * b;
  std::printf("oblique bounce: %lld steps, dP = (%.6e, %.6e), impulse = (%.6e, %.6e) N s per m\n",
              static_cast<long long>(steps), px1 - px0, py1 - py0, gx, gy);
  // Validity: the grain bounced (its normal momentum turned) and the wall's
  // friction slowed its slide.
  ASSERT_GT(py1, 0);
  ASSERT_LT(px1, px0);
  ASSERT_EQ(quiet, 200);  // the loop ended because the grain had left
  // The wall is the only external force and internal forces cancel, so the
  // impulse is the momentum change to the sums' rounding: 1e-12 of it
  // (a sampled or half-step-shifted impulse misses by the contact's force
  // times a step, ~1e-3 of it here).
  EXPECT_NEAR(gy, py1 - py0, 1e-12 * std::abs(py1 - py0));
  EXPECT_NEAR(gx, px1 - px0, 1e-12 * std::abs(px1 - px0));
  // The stresses are the impulses over the wall length.
  EXPECT_NEAR(imp[0].sigma, imp[0].fn / floor.length, 1e-15 * std::abs(imp[0].fn / floor.length));
}

}  // namespace
}  // namespace granfem
