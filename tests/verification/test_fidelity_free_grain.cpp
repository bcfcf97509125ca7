// Free reduced-order grains (solver/fidelity/reduced_grains.hpp) against the
// full element update, and their momenta.
//
// A free disk whose motion lies in its retained modes: the element run of the
// same state at the same step stays in them to the order of the strain (the
// modes are the co-rotational kernel's small-strain eigenvectors, the scheme
// is the same central difference per mode), so the two runs agree to a few
// parts in 1e6 of the vibration's displacement -- the co-rotational kernel's
// nonlinearity at a strain of ~1e-7 -- where a single dropped mode would
// differ at order one.
//
// A spinning, ringing modal grain: the modes carry no momentum (exactly
// M-orthogonal to the rigid modes), so the nodes' linear momentum is M V to
// round-off, and their angular momentum about the mass centre is I omega plus
// the vibration's own second-order part sum m u x u'.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include "solver/activity/activity_manager.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

Real fem_step(const Model& m) {
  Model copy = m;
  SolverSettings ss;
  return ExplicitSolver(copy, ss).dt();
}

// Runs both solvers `steps` steps in lockstep; every `every` steps the
// largest node distance between them and the element run's largest node
// excursion from its mean translation (the vibration's displacement scale) [m].
struct Lockstep {
  Real worst = 0, amplitude = 0;
};
Lockstep run_lockstep(ExplicitSolver& modal, ExplicitSolver& fem, Step steps, Step every) {
  Lockstep r;
  Real c0x, c0y;
  fem.body_centroid(0, c0x, c0y);  // x^0 = the reference positions (ringing starts undisplaced)
  for (Step n = 0; n < steps; ++n) {
    modal.step();
    fem.step();
    if (n % every != 0) continue;
    const Nodes& a = modal.current_nodes();
    const Nodes& b = fem.current_nodes();
    Real cx, cy;
    fem.body_centroid(0, cx, cy);
    for (Index i = 0; i < a.n_nodes(); ++i) {
      r.worst = std::max(r.worst, std::hypot(a.x[i] - b.x[i], a.y[i] - b.y[i]));
      r.amplitude = std::max(r.amplitude, std::hypot(b.x[i] - b.x0[i] - (cx - c0x), b.y[i] - b.y0[i] - (cy - c0y)));
    }
  }
  return r;
}

TEST(FidelityFreeGrain, MotionInsideTheRetainedModesMatchesFem) {
  Model m1 = steel_model();
  ringing_disk(m1, 1e-3, 0.0);
  SolverSettings ss;
  ss.dt_fixed = fem_step(m1);
  ss.fidelity.grains = {GrainModelKind::modal, 8};
  ExplicitSolver modal(m1, ss);  // projects the ringing onto K = 8 modes and places the nodes there
  (void)modal.current_nodes();
  Model m2 = m1;  // the projected state, for the element run
  SolverSettings sf = ss;
  sf.fidelity = {};
  ExplicitSolver fem(m2, sf);
  ASSERT_EQ(fem.dt(), modal.dt());
  const auto [worst, amplitude] = run_lockstep(modal, fem, 4000, 40);
  std::printf("worst node distance %.3e m, vibration amplitude %.3e m, ratio %.3e\n", worst, amplitude,
              worst / amplitude);
  EXPECT_GT(amplitude, 1e-9);  // measured 1.6e-8 m: the ringing is there to compare
  // Measured 7.2e-9 of the amplitude (1.2e-16 m): the kernel's nonlinearity
  // at this strain (~4e-6) and round-off; 3e-8 leaves a factor of 4.
  EXPECT_LT(worst / amplitude, 3e-8);
}

// A modal grain that keeps every vibration mode of its mesh (the paper's
// 60-degree diamond: 9 quads, 16 nodes, 29 modes) is the linearised element
// run, bulk viscosity's linear term included: its damping enters as the whole
// modal matrix D = Phi^T C Phi, from q'^{n-1/2} as the element kernel reads
// v^{n-1/2}. Started ringing (node velocities of 1e-3 m/s with no rigid
// part), the two runs agree node by node while the high modes ring down.
TEST(FidelityFreeGrain, ModalGrainKeepingEveryModeRingsDownAsTheElementRun) {
  Model m1 = steel_model();
  add_grain(m1, mesh_diamond(grain_area, 3.141592653589793 / 3, 1, false), 0, 0, 0, ElementKind::quad4_1pt, 0, 0,
            "diamond");
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> u(-1e-3, 1e-3);
  for (Index i = 0; i < m1.nodes.n_nodes(); ++i) {
    m1.nodes.vx[i] = u(rng);
    m1.nodes.vy[i] = u(rng);
  }
  SolverSettings ss;
  ss.bulk_viscosity = {0, 0.06};  // the linear term alone: the quadratic one is not modal
  {
    Model probe = m1;
    ss.dt_fixed = ExplicitSolver(probe, ss).dt();
  }
  ss.fidelity.grains = {GrainModelKind::modal, 29};
  ExplicitSolver modal(m1, ss);  // the rigid part is taken out by the projection
  ASSERT_EQ(modal.grain_modes(0), 29);
  (void)modal.current_nodes();
  Model m2 = m1;
  SolverSettings sf = ss;
  sf.fidelity = {};
  ExplicitSolver fem(m2, sf);
  ASSERT_EQ(fem.dt(), modal.dt());
  const auto stored = [](ExplicitSolver& s) {
    s.update_energy();
    const EnergyLedger& l = s.energy();
    return l.kinetic + l.internal + l.hourglass;
  };
  const Real e0 = stored(fem);
  (void)stored(modal);  // the ledger starts here
  const auto [worst, amplitude] = run_lockstep(modal, fem, 2000, 20);
  const Real e_fem = stored(fem), e_modal = stored(modal);
  std::printf(
      "diamond, every mode kept, linear bulk viscosity: worst node distance %.3e of the amplitude %.3e m; stored "
      "energy after 2000 steps: fem %.4e, modal %.4e of the start (relative difference %.2e); balance fem %.2e, "
      "modal %.2e\n",
      worst / amplitude, amplitude, e_fem / e0, e_modal / e0, e_modal / e_fem - 1, fem.energy().balance_error(),
      modal.energy().balance_error());
  // Precondition: the viscosity visibly rings it down (to 0.342 of its
  // energy in 2,000 steps).
  ASSERT_LT(e_fem / e0, 0.5);
  // Measured 4.8e-8 of the amplitude apart and the stored energies 1.6e-8
  // apart (the kernel's nonlinearity at a strain of ~1e-5); with the
  // diagonal of D alone and the viscous force averaged over the half steps
  // (the earlier form) 8.0e-4 and 1.1e-2. Bounds: 1e-6 and 1e-6.
  EXPECT_LT(worst / amplitude, 1e-6);
  EXPECT_NEAR(e_modal / e_fem, 1.0, 1e-6);
  // The ledger books the viscous modal force's work exactly (measured 0;
  // round-off of its sums would be ~1e-15).
  EXPECT_LT(modal.energy().balance_error(), 1e-12);
}

// Nodes' linear momentum (against M V) and angular momentum about the mass
// centre (against I omega) of a spinning, ringing free grain over 20,000
// steps, modal K = 16 and rigid.
TEST(FidelityFreeGrain, SpinningGrainKeepsItsMomenta) {
  for (const GrainModelKind kind : {GrainModelKind::modal, GrainModelKind::rigid}) {
    Model m = steel_model();
    ringing_disk(m, 1e-3, 5.0);
    SolverSettings ss;
    ss.fidelity.grains = {kind, 16};
    // A free rigid grain has no step limit of its own; K = 16's modes allow 1.47e-7 s.
    ss.dt_fixed = kind == GrainModelKind::rigid ? 2e-7 : 1e-7;
    ExplicitSolver s(m, ss);
    const auto momenta = [&](Real& px, Real& py, Real& l) {
      const Nodes& nd = s.current_nodes();
      Real cx, cy;
      s.body_centroid(0, cx, cy);
      px = py = l = 0;
      for (Index i = 0; i < nd.n_nodes(); ++i) {
        px += nd.mass[i] * nd.vx[i];
        py += nd.mass[i] * nd.vy[i];
        l += nd.mass[i] * ((nd.x[i] - cx) * nd.vy[i] - (nd.y[i] - cy) * nd.vx[i]);
      }
    };
    Real px0, py0, l0;
    momenta(px0, py0, l0);
    Real worst_p = 0, worst_l = 0;
    for (Step n = 0; n < 20000; ++n) {
      s.step();
      if (n % 500 != 0) continue;
      Real px, py, l;
      momenta(px, py, l);
      worst_p = std::max(worst_p, std::hypot(px - px0, py - py0) / std::hypot(px0, py0));
      worst_l = std::max(worst_l, std::abs(l - l0) / std::abs(l0));
    }
    std::printf("%s: linear momentum drift %.2e, angular %.2e (relative)\n", grain_model_name(kind), worst_p, worst_l);
    // Linear: measured <= 8.3e-16 (round-off of the sums over 162 nodes).
    EXPECT_LT(worst_p, 1e-14);
    // Angular, nodes about the mass centre, with v at t - dt/2 and x at t: the
    // rigid part is I omega at every step; the vibration adds its own
    // sum m u x u', second order in an amplitude of 1e-3 m/s against the spin's
    // 0.02 m/s at the rim. Measured: rigid 5e-16, modal 1.6e-8.
    EXPECT_LT(worst_l, kind == GrainModelKind::rigid ? 1e-14 : 1e-7);
  }
}

}  // namespace
}  // namespace granfem

namespace granfem {
namespace {

// A lone ringing grain with quiescent-grain skipping on: it falls asleep at the
// first check and stays asleep (nothing can reach it), whatever its model. A
// reduced grain's step is above its elements' stability limit, so the kept
// vibration must hold only the modes the grain carries: projecting round-off
// onto the others once gave a 0.6 m displacement bound, and the grain was woken
// at every step.
TEST(FidelityFreeGrain, ALoneReducedGrainSleepsAndStaysAsleep) {
  for (const GrainModelKind kind : {GrainModelKind::fem, GrainModelKind::modal, GrainModelKind::rigid}) {
    Model m = contact_test::steel_model();
    contact_test::ringing_disk(m, 1e-3, 5.0);
    contact_test::add_disk(m, 0.05, 0.0, -0.01778, 0);  // a second grain, far away, flying in parallel
    SolverSettings ss;
    ss.fidelity.grains = {kind, 16};
    ss.activity.enabled = true;
    ContactSettings cs;
    ExplicitSolver s(m, ss, cs);
    s.run(2000);
    EXPECT_EQ(s.activity()->n_wakes(), 0) << grain_model_name(kind);
    EXPECT_EQ(s.activity()->n_active(), 0) << grain_model_name(kind);
  }
}

}  // namespace
}  // namespace granfem
