// An advance ended early by its stop predicate (the pipeline's SIGTERM), its
// state saved, restored into a new solver and continued with
// continue_interrupted_advance(), ends on the same bits as the uninterrupted
// advance, with jumps between contacts (which end at the advance's stop
// time). The continuation keeps the stop time its start computed, since
// t_base + (k0 - step_base) dt + (target - k0) dt need not be the same double
// for every k0; in this scene recomputing it happens to give the same bits
// too (checked by hand), so the test shows that stop and continuation are
// bitwise, not that keeping the stop time is needed. EXPECT_EQ on doubles is
// the claim itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

const Real R = std::sqrt(grain_area / 3.141592653589793);  // grain radius [m]

// Two grains in free flight that hit the floor (at rest) and each other
// rarely: mostly asleep, so the solver jumps between contacts.
Model scene() {
  Model m = steel_model();
  add_disk(m, 0, R + 2e-5, 0.0, -0.05);
  add_disk(m, 6 * R, 4 * R, 0.02, -0.2);
  RigidWall floor = floor_wall(0.0);
  floor.group = 1;
  m.walls.push_back(floor);
  return m;
}

SolverSettings settings() {
  SolverSettings ss;
  ss.threads = 1;
  ss.activity.enabled = true;
  ss.activity.jumps = true;
  ss.activity.check_interval = 20;
  ss.damping_alpha = 0;  // activity needs it off
  return ss;
}

ContactSettings contact() {
  ContactSettings cs;
  FrictionLaw law;
  law.mu_static = law.mu_dynamic = 0.2;
  cs.friction.push_back({0, 0, law});
  cs.friction.push_back({0, 1, law});
  return cs;
}

bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(InterruptedAdvance, StopEndsTheAdvanceAndTheContinuationIsBitwise) {
  constexpr Step target = 4000;
  Model ma = scene();
  ExplicitSolver a(ma, settings(), contact());
  a.advance_to(target, false);
  ASSERT_EQ(a.step_count(), target);
  ASSERT_GT(a.counters().jumps, 0) << "no jump: the stop time never mattered, the test proves little";

  // The same advance, stopped once 1234 steps are past.
  Model mb = scene();
  ExplicitSolver b(mb, settings(), contact());
  b.advance_to(target, false, {}, [&] { return b.step_count() >= 1234; });
  const Step stopped = b.step_count();
  EXPECT_GE(stopped, 1234);  // a jump may carry it past 1234
  ASSERT_LT(stopped, target);
  std::vector<char> blob;
  b.save_state(blob);

  // Restored into a new solver on a fresh model (the checkpoint's path).
  Model mc = scene();
  ExplicitSolver c(mc, settings(), contact());
  mc.nodes.x = mb.nodes.x;
  mc.nodes.y = mb.nodes.y;
  mc.nodes.vx = mb.nodes.vx;
  mc.nodes.vy = mb.nodes.vy;
  mc.nodes.fx = mb.nodes.fx;
  mc.nodes.fy = mb.nodes.fy;
  c.restore_state(blob);
  c.continue_interrupted_advance();
  c.advance_to(target, false);

  ASSERT_EQ(c.step_count(), a.step_count());
  EXPECT_TRUE(same_bits(c.time(), a.time()));
  EXPECT_EQ(c.counters().jumps, a.counters().jumps);
  a.sync_quiescent_nodes();
  c.sync_quiescent_nodes();
  Index differing = 0;
  for (Index i = 0; i < ma.nodes.n_nodes(); ++i)
    differing += !same_bits(ma.nodes.x[i], mc.nodes.x[i]) + !same_bits(ma.nodes.y[i], mc.nodes.y[i]) +
                 !same_bits(ma.nodes.vx[i], mc.nodes.vx[i]) + !same_bits(ma.nodes.vy[i], mc.nodes.vy[i]);
  EXPECT_EQ(differing, 0) << "of " << 4 * ma.nodes.n_nodes();
}

}  // namespace granfem
