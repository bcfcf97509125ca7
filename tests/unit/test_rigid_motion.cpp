// Rigid fit of a body's nodes (solver/activity/rigid_motion): it must recover
// an exact rigid motion, conserve momentum when the motion is not rigid, and
// place the body so that a free rigid body's state is reproduced.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/activity/rigid_motion.hpp"

namespace granfem {
namespace {

// A body of 7 nodes with unequal masses, no elements (the fit needs none).
Model seven_node_body() {
  Model m;
  m.bodies.push_back(Body{});
  const Real xs[] = {0.0, 1.0, 2.0, 0.5, 1.5, 0.2, 1.8};
  const Real ys[] = {0.0, 0.1, 0.0, 1.0, 0.9, 0.5, 0.6};
  for (int i = 0; i < 7; ++i) {
    m.nodes.add(xs[i] * 1e-3, ys[i] * 1e-3, 0);
    m.nodes.mass.back() = 1.0 + 0.3 * i;
  }
  m.bodies[0].node_end = 7;
  return m;
}

TEST(RigidMotion, FitRecoversExactRigidMotion) {
  Model m = seven_node_body();
  RigidState truth = fit_rigid_motion(m, 0);  // at rest, reference placement
  EXPECT_NEAR(truth.theta, 0.0, 1e-15);
  truth.cx += 0.25;
  truth.cy -= 0.1;
  truth.theta = 2.0;  // beyond pi/2: the atan2 branch must hold
  truth.vx = 0.3;
  truth.vy = -0.2;
  truth.omega = 17.0;
  place_rigid_body(m, 0, truth, 0.0);
  const RigidState fit = fit_rigid_motion(m, 0);
  // Round-off only: coordinates ~0.25 m, so ~1e-16 relative; 1e-12 leaves margin.
  EXPECT_NEAR(fit.cx, truth.cx, 1e-12);
  EXPECT_NEAR(fit.cy, truth.cy, 1e-12);
  EXPECT_NEAR(fit.theta, truth.theta, 1e-10);
  EXPECT_NEAR(fit.vx, truth.vx, 1e-12);
  EXPECT_NEAR(fit.omega, truth.omega, 1e-9);
  // A rigid field carries no relative kinetic energy (round-off relative to the total).
  EXPECT_LT(relative_kinetic_energy(m, 0, fit), 1e-12 * rigid_kinetic_energy(fit));
}

TEST(RigidMotion, FitConservesLinearAndAngularMomentum) {
  Model m = seven_node_body();
  RigidState s = fit_rigid_motion(m, 0);
  s.vx = 0.1;
  s.omega = 5.0;
  place_rigid_body(m, 0, s, 0.0);
  // Superpose a non-rigid velocity (vibration) and a small deformation.
  for (Index i = 0; i < 7; ++i) {
    m.nodes.vx[i] += 0.01 * std::sin(3.0 * i);
    m.nodes.vy[i] += 0.02 * std::cos(2.0 * i);
    m.nodes.x[i] += 1e-6 * std::cos(5.0 * i);
  }
  Real px = 0, py = 0, l = 0;
  const RigidState fit = fit_rigid_motion(m, 0);
  for (Index i = 0; i < 7; ++i) {
    px += m.nodes.mass[i] * m.nodes.vx[i];
    py += m.nodes.mass[i] * m.nodes.vy[i];
    l += m.nodes.mass[i] * ((m.nodes.x[i] - fit.cx) * m.nodes.vy[i] - (m.nodes.y[i] - fit.cy) * m.nodes.vx[i]);
  }
  EXPECT_NEAR(fit.mass * fit.vx, px, 1e-14);
  EXPECT_NEAR(fit.mass * fit.vy, py, 1e-14);
  // Angular momentum: omega uses the reference polar moment, the arms are the
  // deformed ones; the deformation is 1e-6 m on arms of ~1e-3 m, so the two
  // moments differ by ~1e-3 relative: the bound below is 1e-2 of |L|.
  EXPECT_NEAR(fit.inertia * fit.omega, l, 1e-2 * std::abs(l));
  // The relative motion is what was superposed: strictly positive.
  EXPECT_GT(relative_kinetic_energy(m, 0, fit), 0.0);
}

TEST(RigidMotion, FreeFlightIsExactAfterManyTurns) {
  Model m = seven_node_body();
  RigidState s = fit_rigid_motion(m, 0);
  s.vx = 0.01778;
  s.omega = 2 * pi * 3;
  RigidState moved = s;
  for (int k = 0; k < 1000; ++k) advance_free_flight(moved, 1e-2);  // 30 turns in 10 s
  place_rigid_body(m, 0, moved, 0.0);
  const RigidState fit = fit_rigid_motion(m, 0);
  EXPECT_NEAR(fit.cx, s.cx + 0.1778, 1e-12);
  // theta is recovered modulo 2 pi.
  EXPECT_NEAR(std::remainder(fit.theta - moved.theta, 2 * pi), 0.0, 1e-9);
}

}  // namespace
}  // namespace granfem
