// ExplicitSolver behaviour: bitwise determinism (same bits at the same thread
// count, and positions identical at 1 and 2 threads since forces and updates
// have no thread-dependent sums), free flight is exact, prescribed velocities
// hold and their work enters the ledger, walls advance, periodic wrap shifts a
// whole body without touching its stress, counters count, settings are checked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "solver/core/errors.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

Model vibrating_plate(ElementKind kind, Index n = 24) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.nx = s.ny = n;
  s.lx = s.ly = n * 0.5e-3;
  s.kind = kind;
  s.distortion = 0.15;
  add_rectangle_body(m, s);
  std::mt19937_64 rng(9);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    m.nodes.vx[i] = 0.05 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5) + 1.0;
    m.nodes.vy[i] = 0.05 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5);
  }
  return m;
}

std::vector<Real> run(ElementKind kind, int threads, Step steps) {
  Model m = vibrating_plate(kind);
  SolverSettings s;
  s.threads = threads;
  ExplicitSolver solver(m, s);
  solver.run(steps);
  std::vector<Real> state = m.nodes.x;
  state.insert(state.end(), m.nodes.y.begin(), m.nodes.y.end());
  state.insert(state.end(), m.nodes.vx.begin(), m.nodes.vx.end());
  return state;
}

bool same_bits(const std::vector<Real>& a, const std::vector<Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0;
}

TEST(Determinism, SameBitsAtTwoThreadsAndAcrossThreadCounts) {
  for (ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3}) {
    const auto a = run(kind, 2, 200), b = run(kind, 2, 200), c = run(kind, 1, 200);
    EXPECT_TRUE(same_bits(a, b)) << "two 2-thread runs differ, kind " << static_cast<int>(kind);
    EXPECT_TRUE(same_bits(a, c)) << "1 and 2 threads differ, kind " << static_cast<int>(kind);
    const auto d = run(kind, 1, 199);
    EXPECT_FALSE(same_bits(a, d));  // the comparison is sensitive: one step less differs
  }
}

// The ledger pass must not perturb the run: checking energy every step (the
// separate gather and update passes) gives the same bits as every 100 steps
// (mostly the fused gather-update pass).
TEST(Determinism, LedgerFrequencyDoesNotChangeTheBits) {
  for (ElementKind kind : {ElementKind::quad4_1pt, ElementKind::tri3}) {
    std::vector<Real> states[2];
    for (int k = 0; k < 2; ++k) {
      Model m = vibrating_plate(kind, 8);
      SolverSettings s;
      s.threads = 1;
      s.energy_check_interval = k == 0 ? 1 : 100;
      ExplicitSolver solver(m, s);
      solver.run(300);
      states[k] = m.nodes.x;
      states[k].insert(states[k].end(), m.nodes.vy.begin(), m.nodes.vy.end());
    }
    EXPECT_TRUE(same_bits(states[0], states[1])) << "kind " << static_cast<int>(kind);
  }
}

TEST(ExplicitSolver, FreeFlightOfAnUnstressedBodyIsExact) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.nx = s.ny = 3;
  s.lx = s.ly = 3e-3;
  add_rectangle_body(m, s);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    m.nodes.vx[i] = 0.25;
    m.nodes.vy[i] = -0.5;
  }
  SolverSettings st;
  st.threads = 1;
  ExplicitSolver solver(m, st);
  solver.run(1000);
  // Zero strain -> zero force, and x += dt v accumulates only the rounding of
  // 1000 additions (~1000 x 1e-19 m).
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    EXPECT_NEAR(m.nodes.x[i], m.nodes.x0[i] + 0.25 * solver.time(), 1e-15);
    EXPECT_NEAR(m.nodes.y[i], m.nodes.y0[i] - 0.5 * solver.time(), 1e-15);
    // Rounding of x += dt v leaves strains ~1e-14, stresses ~2e-3 Pa, i.e.
    // velocities ~ stress / (rho c) ~ 4e-11 m/s: 1e-9 m/s bounds them.
    EXPECT_NEAR(m.nodes.vx[i], 0.25, 1e-9);
  }
  EXPECT_EQ(solver.counters().element_updates, 1000 * 9);
  EXPECT_EQ(solver.counters().steps, 1000);
}

TEST(ExplicitSolver, PrescribedVelocityHoldsAndItsWorkIsBooked) {
  // A strip pulled at one end (the other clamped): the ledger's external work
  // equals the stored + kinetic energy (no damping), balance under 1e-4.
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.nx = 20;
  s.ny = 2;
  s.lx = 0.01;
  s.ly = 1e-3;
  add_rectangle_body(m, s);
  for (Index j = 0; j <= s.ny; ++j) {
    PrescribedVelocity left, right;
    left.node = j * (s.nx + 1);
    left.fix_x = left.fix_y = true;
    right.node = j * (s.nx + 1) + s.nx;
    right.fix_x = true;
    right.vx = 0.5;
    m.prescribed.push_back(left);
    m.prescribed.push_back(right);
  }
  SolverSettings st;
  st.threads = 1;
  ExplicitSolver solver(m, st);
  solver.run(3000);
  solver.update_energy();
  const EnergyLedger& l = solver.energy();
  EXPECT_EQ(m.nodes.vx[s.nx], 0.5);
  EXPECT_EQ(m.nodes.vx[0], 0.0);
  // 3000 roundings of x ~ 0.01 m (ulp 1.7e-18 m) against one product.
  EXPECT_NEAR(m.nodes.x[s.nx] - m.nodes.x0[s.nx], 0.5 * solver.time(), 1e-14);
  ASSERT_GT(l.external_work, 0);
  EXPECT_LT(l.balance_error(), 1e-4);
  EXPECT_GT(l.internal, 0.1 * l.external_work);
}

Model wrap_model(bool periodic) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.nx = s.ny = 2;
  s.lx = s.ly = 2e-3;
  s.x0 = 0.009;
  add_rectangle_body(m, s);
  m.periodic_x = periodic;
  m.x_min = 0;
  m.x_max = 0.01;
  RigidWall w;
  w.vx = 0.7;
  m.walls.push_back(w);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) m.nodes.vx[i] = 20.0;  // centroid reaches 0.010
  m.nodes.vy[4] = 0.1;  // a little deformation, to see the stress survive the wrap
  return m;
}

TEST(ExplicitSolver, WallsAdvanceAndPeriodicWrapKeepsStress) {
  Model m = wrap_model(true), ref = wrap_model(false);
  SolverSettings st;
  st.threads = 1;
  ExplicitSolver solver(m, st), reference(ref, st);
  std::vector<Real> vm, vm_ref;
  bool wrapped = false;
  for (int k = 0; k < 2000 && !wrapped; ++k) {
    Real cx, cy, cx2;
    solver.body_centroid(0, cx, cy);
    solver.step();
    reference.step();
    solver.body_centroid(0, cx2, cy);
    if (cx2 < cx) {
      wrapped = true;
      EXPECT_NEAR(cx2, cx + 20.0 * solver.dt() - 0.01, 1e-12);
      EXPECT_GE(cx2, 0.0);
    }
  }
  ASSERT_TRUE(wrapped);
  for (int k = 0; k < 20; ++k) {
    solver.step();
    reference.step();
  }  // and it keeps going
  solver.von_mises(vm);
  reference.von_mises(vm_ref);
  // The shifted body deforms exactly as the unshifted one: F = sum x_a grad N_a
  // sees the shift only through sum grad N_a = O(1e-16 |grad N|), so stresses
  // agree to ~L |grad N| 1e-16 E ~ 1e-2 Pa; a wrong wrap (some nodes shifted)
  // would give strains ~ 0.01 m / 1 mm, i.e. stresses ~E.
  ASSERT_GT(vm_ref[0], 1e4);
  for (size_t e = 0; e < vm.size(); ++e) EXPECT_NEAR(vm[e], vm_ref[e], 1e-6 * vm_ref[e] + 1.0);
  EXPECT_NEAR(m.walls[0].ux, 0.7 * solver.time(), 1e-15);
  EXPECT_EQ(solver.counters().von_mises_evaluations, 4);
}

TEST(ExplicitSolver, SettingsAreChecked) {
  Model m = vibrating_plate(ElementKind::quad4_1pt, 2);
  SolverSettings s;
  s.dt_safety = 1.5;
  EXPECT_THROW(ExplicitSolver(m, s), Error);
  s.dt_safety = 0.9;
  s.damping_alpha = -1;
  EXPECT_THROW(ExplicitSolver(m, s), Error);
  Model empty;
  EXPECT_THROW(ExplicitSolver(empty, SolverSettings{}), SceneError);
}

TEST(ExplicitSolver, RunStopsAtEndTime) {
  Model m = vibrating_plate(ElementKind::tri3, 4);
  SolverSettings s;
  s.threads = 1;
  ExplicitSolver probe(m, s);
  s.t_end = 100.5 * probe.dt();
  Model m2 = vibrating_plate(ElementKind::tri3, 4);
  ExplicitSolver solver(m2, s);
  solver.run();
  EXPECT_EQ(solver.step_count(), 101);
  EXPECT_GE(solver.time(), s.t_end);
}

}  // namespace
}  // namespace granfem
