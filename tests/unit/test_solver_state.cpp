// Checkpoint state of the solver: ExplicitSolver::save_state /
// restore_state with the model's public arrays must continue BITWISE as the
// uninterrupted run. A small contact scene (two grains in an oblique impact with
// friction, one falling onto a moving smooth floor with friction, one in free
// flight far away) runs N + M steps in one go, and N steps, a save (model
// arrays + blob), a NEW solver on a FRESH model with the same settings, a
// restore, M steps. Every node coordinate and velocity, the ledger, the
// counters and the contact/activity statistics must be equal bit for bit:
// EXPECT_EQ on doubles is the claim itself (the same operations in the same
// order on the same inputs give the same bits; any state the blob missed shows
// up as a difference, usually of ~1e-16 relative, which a tolerance would hide).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "solver/activity/activity_manager.hpp"
#include "solver/core/errors.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

const Real R = std::sqrt(grain_area / 3.141592653589793);  // grain radius [m]

// [in] n_grains: 4 = the scene; 3 = "another scene" (the free grain missing).
Model scene(int n_grains = 4) {
  Model m = steel_model();
  // An oblique impact (line of centres at 0.3 rad to the velocities: the
  // contact slides, friction and slip history work) and a grain falling onto
  // the moving floor, both starting 0.02 mm apart so that the contacts are on
  // within a few steps; they last ~50 steps (measured: 2 pairs at step 25).
  const Real gap = 2e-5, th = 0.3, d = 2 * R + gap;
  add_disk(m, -d / 2 * std::cos(th), 3 * R - d / 2 * std::sin(th), 1.0, 0.0);
  add_disk(m, d / 2 * std::cos(th), 3 * R + d / 2 * std::sin(th), -1.0, 0.0);
  add_disk(m, 4 * R, R + gap / (2 * std::cos(th)), 0.0, -1.0);
  if (n_grains > 3) add_disk(m, 12 * R, 6 * R, 0.3, 0.1);  // free flight: goes to sleep
  RigidWall floor = floor_wall(0.5);                       // [m/s]: the floor drags the grain (wall work, friction)
  floor.group = 1;
  m.walls.push_back(floor);
  return m;
}

struct Case {
  bool activity;                               // quiescent grains on (damping must be off then)
  bool ledger_at_save;                         // a ledger pass just before the save (forces of step N valid)
  GrainModelKind model = GrainModelKind::fem;  // every grain's (solver/fidelity/)
  Step n_save = 40;                            // the save's step: mid-contact
  bool body_dashpot = false;                   // the pairs' damping: body dashpot (its kept forces in the blob)
};

SolverSettings settings(const Case& c) {
  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.threads = 1;
  ss.energy_check_interval = 37;  // not a divisor of N: the save lands between ledger passes
  ss.activity.enabled = c.activity;
  ss.activity.check_interval = 20;
  ss.damping_alpha = c.activity ? 0.0 : 200.0;  // [1/s]: exercises the damping sums
  ss.fidelity.grains = {c.model, 6};
  return ss;
}

ContactSettings contact(const Case& c) {
  ContactSettings cs;
  FrictionLaw law;
  law.mu_static = law.mu_dynamic = 0.2;  // below the impacts' tangential/normal speed ratios (0.31, 0.5): they slide
  cs.friction.push_back({0, 0, law});
  cs.friction.push_back({0, 1, law});
  cs.damping_ratio = 0.05;
  // The body dashpot keeps the step's damping forces for the second half of
  // their work (solver/contact/body_dashpot.hpp): state the blob must carry.
  if (c.body_dashpot) cs.damping = {{0, 0, 0.5, DashpotVelocity::body}, {0, 1, 0.5, DashpotVelocity::body}};
  return cs;
}

// Public model state the pipeline's checkpoint carries (pipelines/run/checkpoint.cpp).
void copy_public_state(const Model& from, Model& to) {
  to.nodes.x = from.nodes.x;
  to.nodes.y = from.nodes.y;
  to.nodes.vx = from.nodes.vx;
  to.nodes.vy = from.nodes.vy;
  to.nodes.fx = from.nodes.fx;
  to.nodes.fy = from.nodes.fy;
  for (std::size_t w = 0; w < from.walls.size(); ++w) {
    to.walls[w].ux = from.walls[w].ux;
    to.walls[w].uy = from.walls[w].uy;
  }
}

bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_ledger(const EnergyLedger& a, const EnergyLedger& b) {
  EXPECT_EQ(a.kinetic, b.kinetic);
  EXPECT_EQ(a.internal, b.internal);
  EXPECT_EQ(a.hourglass, b.hourglass);
  EXPECT_EQ(a.contact, b.contact);
  EXPECT_EQ(a.friction_dissipated, b.friction_dissipated);
  EXPECT_EQ(a.damping_dissipated, b.damping_dissipated);
  EXPECT_EQ(a.deactivation, b.deactivation);
  EXPECT_EQ(a.external_work, b.external_work);
  EXPECT_EQ(a.initial_total, b.initial_total);
  EXPECT_EQ(a.max_energy_seen, b.max_energy_seen);
  EXPECT_EQ(a.kinetic_step_mean, b.kinetic_step_mean);
}

void run_case(const Case& c) {
  SCOPED_TRACE(std::string("activity ") + (c.activity ? "on" : "off") + ", ledger pass at save " +
               (c.ledger_at_save ? "yes" : "no") + ", grains " + grain_model_name(c.model) +
               (c.body_dashpot ? ", body dashpot" : ""));
  const Step N = c.n_save, M = 960;
  // Uninterrupted run (saved at N on the way).
  Model ma = scene();
  ExplicitSolver a(ma, settings(c), contact(c));
  a.run(N);
  if (c.ledger_at_save) a.update_energy();
  std::vector<char> blob;
  a.save_state(blob);
  const Model saved = ma;  // the checkpoint's model copy
  const Real t_save = a.time();
  const Index saved_contacts = a.contact()->stats().active_contacts;
  a.run(M);

  // Preconditions: the save landed mid-contact with friction and slip history,
  // and (activity on) with a grain asleep, so the blob's contents matter.
  ASSERT_GT(saved_contacts, 0);
  ASSERT_GT(a.contact()->stats().max_active_pairs, 1);
  ASSERT_GT(a.energy().friction_dissipated, 0.0);
  if (c.activity) {
    ASSERT_GT(a.activity()->n_deactivations(), 0);
  }

  // Restart: a fresh model and a new solver with the same settings.
  Model mb = scene();
  ExplicitSolver b(mb, settings(c), contact(c));
  copy_public_state(saved, mb);
  b.restore_state(blob);
  EXPECT_EQ(b.step_count(), N);
  EXPECT_EQ(b.time(), t_save);
  b.run(M);

  ASSERT_EQ(b.step_count(), a.step_count());
  EXPECT_EQ(b.time(), a.time());
  a.sync_quiescent_nodes();
  b.sync_quiescent_nodes();
  Index differing = 0;
  for (Index i = 0; i < ma.nodes.n_nodes(); ++i)
    differing += !same_bits(ma.nodes.x[i], mb.nodes.x[i]) + !same_bits(ma.nodes.y[i], mb.nodes.y[i]) +
                 !same_bits(ma.nodes.vx[i], mb.nodes.vx[i]) + !same_bits(ma.nodes.vy[i], mb.nodes.vy[i]);
  EXPECT_EQ(differing, 0) << "node coordinates/velocities that differ (of " << 4 * ma.nodes.n_nodes() << ")";
  EXPECT_EQ(ma.walls[0].ux, mb.walls[0].ux);
  // The ledger as the solvers hold it, then after one more pass each.
  expect_same_ledger(a.energy(), b.energy());
  a.update_energy();
  b.update_energy();
  expect_same_ledger(a.energy(), b.energy());
  EXPECT_EQ(a.counters().element_updates, b.counters().element_updates);
  EXPECT_EQ(a.counters().steps, b.counters().steps);
  EXPECT_EQ(a.counters().ledger_passes, b.counters().ledger_passes);
  EXPECT_EQ(a.counters().jumps, b.counters().jumps);
  EXPECT_EQ(a.counters().von_mises_evaluations, b.counters().von_mises_evaluations);
  EXPECT_EQ(a.fidelity_counts().fem_grain_steps, b.fidelity_counts().fem_grain_steps);
  EXPECT_EQ(a.fidelity_counts().modal_grain_steps, b.fidelity_counts().modal_grain_steps);
  EXPECT_EQ(a.fidelity_counts().rigid_grain_steps, b.fidelity_counts().rigid_grain_steps);
  if (c.model != GrainModelKind::fem) {
    EXPECT_GT(a.fidelity_counts().modal_grain_steps + a.fidelity_counts().rigid_grain_steps, 0);
  }
  const ContactStats &sa = a.contact()->stats(), &sb = b.contact()->stats();
  EXPECT_EQ(sa.max_penetration, sb.max_penetration);
  EXPECT_EQ(sa.broad_phase_rebuilds, sb.broad_phase_rebuilds);
  EXPECT_EQ(sa.pass_through_events, sb.pass_through_events);
  EXPECT_EQ(sa.max_active_pairs, sb.max_active_pairs);
  EXPECT_EQ(sa.calls, sb.calls);
  if (c.activity) {
    EXPECT_EQ(a.activity()->n_deactivations(), b.activity()->n_deactivations());
    EXPECT_EQ(a.activity()->n_wakes(), b.activity()->n_wakes());
    EXPECT_EQ(a.activity()->n_active(), b.activity()->n_active());
  }
}

TEST(SolverState, RestartContinuesBitwiseWithoutActivity) {
  run_case({false, false});
  run_case({false, true});
}

TEST(SolverState, RestartContinuesBitwiseWithQuiescentGrains) {
  run_case({true, false});
  run_case({true, true});
}

TEST(SolverState, RestartContinuesBitwiseWithTheBodyDashpot) {
  for (const bool activity : {false, true}) {
    run_case({activity, false, GrainModelKind::fem, 40, true});
    run_case({activity, true, GrainModelKind::fem, 40, true});
  }
}

// Reduced-order grains (modal K = 6, rigid): their coordinates, live flags,
// stale interiors and counters are in the blob; with activity on they also
// sleep and are projected again on waking.
TEST(SolverState, RestartContinuesBitwiseWithReducedGrains) {
  for (const GrainModelKind k : {GrainModelKind::modal, GrainModelKind::rigid}) {
    // Their steps are 2.6x (modal K = 6) and 6.5x (rigid) fem's: the
    // contacts start and end that much sooner.
    const Step n = k == GrainModelKind::rigid ? 6 : 14;
    run_case({false, false, k, n});
    run_case({false, true, k, n});
    run_case({true, false, k, n});
    run_case({true, true, k, n});
  }
}

// The blob is refused, with a message that says why, when it belongs to
// another scene, is cut short, or is not a solver blob at all.
TEST(SolverState, BlobOfAnotherSceneIsRefusedWithAClearMessage) {
  const Case c{false, false};
  Model ma = scene(4);
  ExplicitSolver a(ma, settings(c), contact(c));
  a.run(10);
  std::vector<char> blob;
  a.save_state(blob);

  Model mb = scene(3);
  ExplicitSolver b(mb, settings(c), contact(c));
  try {
    b.restore_state(blob);
    FAIL() << "a blob of a 4-grain scene was accepted by a 3-grain solver";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("node count differs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.step_count(), 0);  // refused before anything changed

  Model mc = scene(4);
  ExplicitSolver cut(mc, settings(c), contact(c));
  std::vector<char> truncated(blob.begin(), blob.end() - 9);
  try {
    cut.restore_state(truncated);
    FAIL() << "a truncated blob was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::vector<char> foreign;
  a.contact()->save_state(foreign);  // a contact section is not a solver blob
  try {
    cut.restore_state(foreign);
    FAIL() << "a contact blob was accepted as solver state";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a GFSOLVR1 blob"), std::string::npos) << e.what();
  }
  // Other settings, same scene: a different step is refused too.
  SolverSettings other = settings(c);
  other.dt_safety = 0.5;
  Model md = scene(4);
  ExplicitSolver d(md, other, contact(c));
  EXPECT_THROW(d.restore_state(blob), Error);
}

}  // namespace
}  // namespace granfem
