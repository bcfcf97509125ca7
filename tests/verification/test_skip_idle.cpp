// Quiescent grains advanced as rigid bodies (solver/activity/): the
// skipping run must reproduce the all-active run where the physics is the
// same, close its energy ledger with the deactivation term, and prove by
// counters that it skipped element updates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/activity/activity_manager.hpp"
#include "solver/materials/von_mises.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

SolverSettings settings(bool skipping) {
  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.activity.enabled = skipping;
  return ss;
}

void spin_disk(Model& m, Index b, Real vx, Real omega) {
  // Rigid field v = V + omega e_z x (x - c) about the disk's centre.
  Real cx = 0, cy = 0, mass = 0;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    cx += m.nodes.x[i];
    cy += m.nodes.y[i];
    mass += 1;
  }
  cx /= mass;
  cy /= mass;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = vx - omega * (m.nodes.y[i] - cy);
    m.nodes.vy[i] = omega * (m.nodes.x[i] - cx);
  }
}

// A free spinning grain: the rigid advance must match the full element update
// over many turns. The element run is not exactly rigid: it lags the rigid
// body by a relative rate dw/w that grows as w^2 (measured 1.8e-6 at 500
// turns/s, 1.8e-8 at 50 turns/s: the disk's elastic breathing under the
// centripetal load, excited because the test starts it unstretched, raises its
// mean polar moment). At 50 turns/s, 10 turns lag by 1.1e-6 rad, 1.1e-6 R at
// the rim; 1e-5 R bounds that with margin and stays 100x below the contact
// scale (a contact's penetration is ~1e-3 R). A grain in the paper's cell
// turns at ~U/R ~ 5 rad/s, where the lag is ~1e-11.
TEST(SkipIdle, FreeGrainRigidAdvanceMatchesElementUpdateOverManyTurns) {
  const Real omega = 2 * pi * 50;  // 50 turns per second
  Model full = steel_model(), rigid = steel_model();
  for (Model* m : {&full, &rigid}) {
    add_disk(*m, 0, 0, 0, 0);
    spin_disk(*m, 0, 0.01778, omega);
  }
  // The rigid path (Vibration::drop): with modal, the centripetal breathing
  // the element run has (it starts unstretched) is kept as vibration, so the
  // sleeper is not stress-free (86 Pa here); test_modal_sleep covers that path.
  SolverSettings rigid_settings = settings(true);
  rigid_settings.activity.vibration = ActivitySettings::Vibration::drop;
  ExplicitSolver a(full, settings(false), ContactSettings{});
  ExplicitSolver b(rigid, rigid_settings, ContactSettings{});
  const Real R = std::sqrt(grain_area / pi);
  // 10 full turns.
  const Real t_end = 10 * 2 * pi / omega;
  while (a.time() < t_end) a.step();
  b.set_next_stop(a.time());
  while (b.time() < a.time() * (1 - 1e-12)) b.step();
  b.sync_quiescent_nodes();
  ASSERT_TRUE(b.activity() != nullptr);
  // Precondition: the grain really was quiescent (no element work), and the
  // two runs end at the same time.
  ASSERT_EQ(b.activity()->n_active(), 0);
  ASSERT_NEAR(b.time(), a.time(), 1e-12 * a.time());
  Real worst = 0;
  for (Index i = 0; i < full.nodes.n_nodes(); ++i)
    worst = std::max(worst, std::hypot(full.nodes.x[i] - rigid.nodes.x[i], full.nodes.y[i] - rigid.nodes.y[i]));
  EXPECT_LT(worst, 1e-5 * R) << "largest node distance " << worst << " m";
  // The rigid grain is stress-free: von Mises at round-off of E x 1e-16 x
  // (coordinate / element size) ~ 1e-4 Pa; 1 Pa is the bound.
  std::vector<Real> vm;
  b.von_mises(vm);
  EXPECT_LT(*std::max_element(vm.begin(), vm.end()), 1.0);
  // Skipped by counter: the skipping run did (almost) no element work.
  EXPECT_LT(b.counters().element_updates, a.counters().element_updates / 100);
  std::printf("free spin: %lld vs %lld element updates, worst node distance %.3e m (R %.3e m)\n",
              static_cast<long long>(b.counters().element_updates),
              static_cast<long long>(a.counters().element_updates), worst, R);
}

struct ImpactResult {
  Real restitution = 0, peak_force = 0, balance = 0;
  Step element_updates = 0;
  Index wakes = 0;
};

// Two initially quiescent grains approach head-on from several diameters
// apart; the skipping run wakes them before contact.
ImpactResult head_on(bool skipping) {
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / pi);
  const Real v = 0.01778;
  add_disk(m, -1.6 * R, 0, v, 0);  // ~1.2 R apart: ~0.13 s of free flight
  add_disk(m, 1.6 * R, 0, -v, 0);
  ExplicitSolver s(m, settings(skipping), ContactSettings{});
  s.contact()->set_record_pair_forces(true);  // peak contact force from the pair resultants
  ImpactResult r;
  bool touched = false;
  Step apart = 0;
  while (s.time() < 0.5) {
    s.step();
    Real fn = 0;
    const bool touching = s.contact()->stats().active_contacts > 0;
    if (touching) {
      touched = true;
      apart = 0;
      for (const PairResultant& p : s.contact()->pair_resultants()) fn += p.fn;
      r.peak_force = std::max(r.peak_force, fn);
    } else if (touched && ++apart > 2000) {
      break;
    }
  }
  s.sync_quiescent_nodes();
  Real v0x, v0y, v1x, v1y;
  s.body_mean_velocity(0, v0x, v0y);
  s.body_mean_velocity(1, v1x, v1y);
  r.restitution = (v1x - v0x) / (2 * v);
  s.update_energy();
  r.balance = s.energy().balance_error();
  r.element_updates = s.counters().element_updates;
  r.wakes = s.activity() ? s.activity()->n_wakes() : 0;
  return r;
}

TEST(SkipIdle, HeadOnImpactOfQuiescentGrainsMatchesAllActiveRun) {
  const ImpactResult all = head_on(false), skip = head_on(true);
  // Preconditions: the grains collided and the skipping run woke both.
  ASSERT_GT(all.peak_force, 0);
  ASSERT_GE(skip.wakes, 2);
  // 0.5 %: the required tolerance. Woken grains are stress-free with their
  // rigid velocity field, exactly the all-active state before contact (a
  // free grain in the element run carries no stress either), so only the
  // steps at which contact starts may differ by the step phase.
  EXPECT_NEAR(skip.restitution / all.restitution, 1.0, 0.005);
  EXPECT_NEAR(skip.peak_force / all.peak_force, 1.0, 0.005);
  // The ledger closes with the deactivation term (same bound as the impact
  // test: O(dt^2) work of the stiff penalty spring).
  EXPECT_LT(skip.balance, 1e-3);
  EXPECT_LT(skip.element_updates, all.element_updates);
  std::printf("head-on: e %.6f vs %.6f, peak %.6e vs %.6e N/m, balance %.2e, element updates %lld vs %lld\n",
              skip.restitution, all.restitution, skip.peak_force, all.peak_force, skip.balance,
              static_cast<long long>(skip.element_updates), static_cast<long long>(all.element_updates));
}

// After a collision the grains ring; the skipping run drops that vibration
// when it puts them back to sleep, and books it as the deactivation term.
TEST(SkipIdle, LedgerClosesWithDeactivationTerm) {
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / pi);
  add_disk(m, -1.02 * R, 0, 0.5, 0);  // fast impact: ringing well above round-off
  add_disk(m, 1.02 * R, 0, -0.5, 0);
  SolverSettings ss = settings(true);
  ss.activity.energy_ratio = 0.2;  // let the ringing grains sleep after the bounce
  ExplicitSolver s(m, ss, ContactSettings{});
  while (s.time() < 2e-3) s.step();
  ASSERT_GT(s.activity()->n_deactivations(), 0) << "precondition: the grains went back to sleep";
  s.update_energy();
  const EnergyLedger& l = s.energy();
  EXPECT_GT(l.deactivation, 0);
  // The bound: the dropped vibration is booked exactly (E_before - E_after of
  // the projection); what remains is the impact's O(dt^2) penalty-work error.
  EXPECT_LT(l.balance_error(), 1e-3) << "deactivation " << l.deactivation << " J, kinetic " << l.kinetic;
}

// A grain at rest inside a rough wall's asperity band (below the asperity
// tops, between two asperities) while the wall carries an asperity towards it.
// Its height above the asperity tops is negative, yet nothing touches it: the
// exact clearance to the line and the asperities lets it sleep, and it must be
// woken before the asperity arrives. Before the exact clearance the band test
// kept it awake for the whole approach (element updates equal to the
// all-active run's), as it kept grain 41 of the paper cell awake for 0.1 s.
struct AsperityHit {
  Real vx = 0, vy = 0, peak_force = 0, balance = 0;
  Step element_updates = 0;
  Index wakes = 0;
};

AsperityHit asperity_hit(bool skipping) {
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / pi);
  const Real v = 0.1;  // wall speed [m/s]
  // Height 1.5 R: 0.5 R above the line, 0.5 R below the asperity tops (r_a = R).
  add_disk(m, 0, 1.5 * R, 0, 0);
  RigidWall w;
  w.name = "bottom";
  w.vx = v;
  w.asperity_radius = R;
  // Tangent t = (-ny, nx) = (-1, 0): s = -x. One asperity 1.8 R behind the
  // grain (clearance 0.34 R; contact at 1.32 R, after ~18 ms) and one 2.5 R
  // ahead, moving away.
  w.asperity_s = {1.8 * R, -2.5 * R};
  m.walls.push_back(w);
  ExplicitSolver s(m, settings(skipping), ContactSettings{});
  s.contact()->set_record_pair_forces(true);
  AsperityHit r;
  bool touched = false;
  Step apart = 0;
  while (s.time() < 0.05) {
    s.step();
    const bool touching = s.contact()->stats().active_contacts > 0;
    if (touching) {
      touched = true;
      apart = 0;
      Real fn = 0;
      for (const PairResultant& p : s.contact()->pair_resultants()) fn += p.fn;
      r.peak_force = std::max(r.peak_force, fn);
    } else if (touched && ++apart > 2000) {
      break;
    }
  }
  s.sync_quiescent_nodes();
  s.body_mean_velocity(0, r.vx, r.vy);
  s.update_energy();
  r.balance = s.energy().balance_error();
  r.element_updates = s.counters().element_updates;
  r.wakes = s.activity() ? s.activity()->n_wakes() : 0;
  return r;
}

TEST(SkipIdle, GrainBetweenAsperitiesSleepsAndIsWokenBeforeTheAsperityArrives) {
  const AsperityHit all = asperity_hit(false), skip = asperity_hit(true);
  // Preconditions: the asperity hit the grain (it was pushed forward and up).
  ASSERT_GT(all.peak_force, 0);
  ASSERT_GT(all.vx, 0);
  ASSERT_GE(skip.wakes, 1);
  // It slept through most of the approach (~18 ms of the ~19 ms run):
  // fewer than half the element updates. The band test gave equal counts.
  EXPECT_LT(skip.element_updates, all.element_updates / 2);
  // 0.5 %: the required tolerance for a woken grain's collision (see the
  // head-on test: a woken grain is the all-active grain before contact).
  EXPECT_NEAR(skip.vx / all.vx, 1.0, 0.005);
  EXPECT_NEAR(skip.vy / all.vy, 1.0, 0.005);
  EXPECT_NEAR(skip.peak_force / all.peak_force, 1.0, 0.005);
  // Balance: the impact tests' O(dt^2) bound on the penalty work.
  EXPECT_LT(skip.balance, 1e-3);
  std::printf(
      "asperity hit: v (%.6f, %.6f) vs (%.6f, %.6f) m/s, peak %.6e vs %.6e N/m, "
      "element updates %lld vs %lld, balance %.2e\n",
      skip.vx, skip.vy, all.vx, all.vy, skip.peak_force, all.peak_force, static_cast<long long>(skip.element_updates),
      static_cast<long long>(all.element_updates), skip.balance);
}

// A grain falling onto a meshed deformable strip (a deformable wall: its
// outer face is prescribed, so the strip is pinned awake). The strip is
// bounded by its box, not by a bounding circle spanning it (which kept every
// grain of a deformable-wall scene awake), so the grain sleeps during the
// fall, is woken before the impact, and bounces as in the all-active run.
struct StripDrop {
  Real vy = 0, balance = 0;
  Step element_updates = 0;
  Index wakes = 0, deactivations = 0;
};

StripDrop drop_on_strip(bool skipping) {
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / pi);
  const Real v = 0.1;
  add_disk(m, 0, 2 * R, 0, -v);  // bottom R above the strip: ~38 ms of fall
  RectangleMeshSpec rs;
  rs.x0 = -10e-3;
  rs.y0 = -2e-3;
  rs.lx = 20e-3;
  rs.ly = 2e-3;
  rs.nx = 24;
  rs.ny = 3;
  rs.group = 1;
  const Index strip = add_rectangle_body(m, rs);
  for (Index i = 0; i <= rs.nx; ++i) {  // bottom row fixed: the strip's outer face
    PrescribedVelocity p;
    p.node = m.bodies[strip].node_begin + i;
    p.fix_x = p.fix_y = true;
    m.prescribed.push_back(p);
  }
  ExplicitSolver s(m, settings(skipping), ContactSettings{});
  bool touched = false;
  Step apart = 0;
  while (s.time() < 0.1) {
    s.step();
    if (s.contact()->stats().active_contacts > 0) {
      touched = true;
      apart = 0;
    } else if (touched && ++apart > 2000) {
      break;
    }
  }
  s.sync_quiescent_nodes();
  StripDrop r;
  Real vx;
  s.body_mean_velocity(0, vx, r.vy);
  s.update_energy();
  r.balance = s.energy().balance_error();
  r.element_updates = s.counters().element_updates;
  if (const ActivityManager* a = s.activity()) {
    r.wakes = a->n_wakes();
    r.deactivations = a->n_deactivations();
  }
  return r;
}

TEST(SkipIdle, GrainFallingOnADeformableStripSleepsUntilItsImpact) {
  const StripDrop all = drop_on_strip(false), skip = drop_on_strip(true);
  ASSERT_GT(all.vy, 0) << "precondition: the grain bounced";
  ASSERT_GE(skip.deactivations, 1);
  ASSERT_GE(skip.wakes, 1);
  // The strip (72 quads) stays awake; the grain (64 quads) slept through most
  // of the ~38 ms fall: well under the all-active count.
  EXPECT_LT(skip.element_updates, 0.75 * all.element_updates);
  // 0.5 %: the required tolerance for a woken grain's collision.
  EXPECT_NEAR(skip.vy / all.vy, 1.0, 0.005);
  EXPECT_LT(skip.balance, 1e-3);
  std::printf("drop on a strip: vy %.6f vs %.6f m/s, element updates %lld vs %lld, balance %.2e\n", skip.vy, all.vy,
              static_cast<long long>(skip.element_updates), static_cast<long long>(all.element_updates), skip.balance);
}

// advance_to, the pipeline's one call per event, takes the steps a caller
// stepping one by one with the same stop would take: the same positions and
// velocities bit for bit, the same steps and jumps between contacts.
TEST(SkipIdle, AdvanceToTakesTheStepsOfSteppingToEachEvent) {
  Model one = steel_model(), event = steel_model();
  for (Model* m : {&one, &event}) {
    add_disk(*m, 0, 0, 0, 0);
    spin_disk(*m, 0, 0.01778, 2 * pi * 5);
  }
  ExplicitSolver a(one, settings(true), ContactSettings{});
  ExplicitSolver b(event, settings(true), ContactSettings{});
  for (Step target = 733; target <= 7330; target += 733) {  // not on the check steps
    a.set_next_stop(a.time() + static_cast<Real>(target - a.step_count()) * a.dt());
    while (a.step_count() < target) a.step();
    b.advance_to(target, false);
    ASSERT_EQ(b.step_count(), a.step_count());
  }
  a.sync_quiescent_nodes();
  b.sync_quiescent_nodes();
  ASSERT_GT(a.counters().jumps, 0);  // the precondition: jumps happened
  EXPECT_EQ(b.counters().jumps, a.counters().jumps);
  EXPECT_EQ(b.counters().steps, a.counters().steps);
  for (Index i = 0; i < one.nodes.n_nodes(); ++i) {
    EXPECT_EQ(event.nodes.x[i], one.nodes.x[i]) << "node " << i;
    EXPECT_EQ(event.nodes.vx[i], one.nodes.vx[i]) << "node " << i;
  }
}

}  // namespace
}  // namespace granfem
