// Oblique impact of two spinning steel grains, frictionless: the
// bench case that tripped the energy alarm (balance
// error 0.127 with the former averaged-normal law, bench/results/stability.md)
// must conserve energy up to the explicit integration error, and the contact
// pair forces must conserve angular momentum (they are moment-free by
// construction, solver/contact/smooth_segment.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

// Adds spin omega [rad/s] about (cx, cy) [m], the grain's placement centre.
void add_spin(Model& m, Index b, Real cx, Real cy, Real omega) {
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] -= omega * (m.nodes.y[i] - cy);
    m.nodes.vy[i] += omega * (m.nodes.x[i] - cx);
  }
}

// Angular momentum about the origin [kg m^2/s per m].
Real angular_momentum(const Model& m) {
  Real L = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    L += m.nodes.mass[i] * (m.nodes.x[i] * m.nodes.vy[i] - m.nodes.y[i] * m.nodes.vx[i]);
  return L;
}

TEST(ObliqueImpact, SpinningFrictionlessConservesEnergyAndAngularMomentum) {
  Model m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  // The bench's layout: centres offset by R across the line of approach,
  // 1 m/s closing, spins +-50 rad/s (rim speed 0.19 m/s).
  const Real dx = std::sqrt(std::pow(2.0001 * R, 2) - R * R);
  const Index b0 = add_disk(m, -dx / 2, -0.5 * R, 0.5, 0);
  const Index b1 = add_disk(m, dx / 2, 0.5 * R, -0.5, 0);
  add_spin(m, b0, -dx / 2, -0.5 * R, 50.0);
  add_spin(m, b1, dx / 2, 0.5 * R, -50.0);
  SolverSettings ss;
  ss.threads = 1;
  ss.damping_alpha = 0;
  ContactSettings cs;  // frictionless, undamped, default penalty
  ExplicitSolver solver(m, ss, cs);
  solver.update_energy();
  const Real L0 = angular_momentum(m);
  // Tangential approach speed across the line of centres (30 degrees off the
  // approach direction): 1 m/s x sin 30 = 0.5 m/s.
  const Real v_t = 0.5;

  Step first = -1, last = -1;
  Real worst_L = 0;
  const Real t_end = 3e-4;  // the bench's window: through the contact and well apart
  while (solver.time() < t_end) {
    solver.step();
    if (solver.contact()->stats().active_contacts > 0) {
      if (first < 0) first = solver.step_count();
      last = solver.step_count();
    }
    worst_L = std::max(worst_L, std::abs(angular_momentum(m) - L0));
  }
  solver.update_energy();
  const ContactStats& st = solver.contact()->stats();
  const Real duration = (last - first) * solver.dt();
  const Real balance = solver.energy().balance_error();
  std::printf(
      "oblique spinning frictionless impact: %lld contact steps (%.3e s), sliding ~%.3e m vs max penetration "
      "%.3e m, balance error %.3e, |dL|/|L0| %.3e\n",
      static_cast<long long>(last - first), duration, v_t * duration, st.max_penetration, balance,
      worst_L / std::abs(L0));
  // Validity: the grains met, over enough steps to resolve the contact, slid
  // across each other by more than the penetration (the averaged-normal
  // defect's work scales with sliding / penetration), and separated again.
  ASSERT_GE(first, 0) << "the grains never touched";
  ASSERT_GT(last - first, 20);
  ASSERT_GT(v_t * duration, 2 * st.max_penetration);
  ASSERT_EQ(st.active_contacts, 0) << "still in contact at the end";
  ASSERT_EQ(st.pass_through_events, 0) << st.last_pass_through;
  // Energy: the force is the gradient of the booked penalty energy, so what
  // remains is the explicit integrator's error at contact onset and release
  // (the penalty force has a kink at zero gap), the same error the head-on
  // impact bounds by 1e-3 (test_impact.cpp); the former law gave 0.127 here.
  EXPECT_LT(balance, 1e-3);
  // Angular momentum: the element forces and the contact pair forces are each
  // moment-free, so only round-off of ~1e4 steps x 1e-16 remains; 1e-10
  // relative leaves a wide margin yet fails for any reaction applied off the
  // line of the slave force (e.g. at the chord point instead of the closest
  // point of the curve, an O(sag) moment arm).
  EXPECT_LT(worst_L / std::abs(L0), 1e-10);
}

}  // namespace
}  // namespace granfem
