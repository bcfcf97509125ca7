// Energy: undamped free vibration of the paper's 64-element steel disk for 1e5
// steps keeps the ledger's balance error under 1e-4, and the hourglass energy
// small against the internal energy.
//
// Initial velocity: a rigid spin (500 rad/s) and translation plus a
// non-rigid field v = a (x, -y) (pure shear rate a = 200 1/s, strains ~1e-4,
// linear-elastic range), so every ledger term moves.
//
// Why 1e-4 is a real test: the ledger uses the central-difference shadow
// kinetic energy (1/2 v^{n-1/2} M v^{n+1/2}) and the exact strain energy of the
// co-rotational forces, so the balance closes to round-off for a linear system
// and to O((w dt)^2 x strain) for this geometrically non-linear one (~1e-8
// here). The same ledger with the kinetic energy of the step-mean velocity
// (the usual textbook choice) differs by (1/8) sum m |v^{n+1/2} - v^{n-1/2}|^2,
// of order (w dt)^2 / 8 of the vibration energy: the test computes that
// alternative too and asserts it would miss 1e-4 (so the bound discriminates),
// and any missing or mis-scaled force term (hourglass, thickness, mass) shows
// at the percent level.
//
// Hourglass bound: the initial field is linear, so its hourglass content is
// zero (gamma.X = gamma.1 = 0); hourglass modes are fed only through the
// O-grid's non-parallelogram elements, where the 1-point and hourglass parts
// couple at the level of the element distortion (|gamma . grad N| ~ 0.1 here).
// Energy scales with its square: E_hg <~ 1e-2 E_int (measured 1.0-1.3e-2
// on the O-grid of solver/mesh/disk_mesh.cpp). We require max E_hg < 5 % of
// max E_int: room for the exact O-grid layout, which the scene code owns, and
// still half the widely used engineering limit of 10 % (LS-DYNA user guidance).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

void run_balance(ElementKind kind, Step steps) {
  Model model;
  model.materials = {LinearElastic{}};
  const GrainMesh mesh = mesh_round(4.516e-5, 1);
  add_grain(model, mesh, 0, 0, 0, kind, 0, 0, "round");
  Nodes& nd = model.nodes;
  const Real spin = 500, shear = 200;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    nd.vx[i] = 0.3 - spin * nd.y0[i] + shear * nd.x0[i];
    nd.vy[i] = -0.1 + spin * nd.x0[i] - shear * nd.y0[i];
  }
  SolverSettings settings;
  settings.threads = 1;
  ExplicitSolver solver(model, settings);
  Real worst = 0, worst_mean_form = 0, e_int_max = 0, e_hg_max = 0;
  const Step chunk = steps / 100;
  for (int k = 0; k < 100; ++k) {
    solver.run(chunk);
    solver.update_energy();
    const EnergyLedger& l = solver.energy();
    worst = std::max(worst, l.balance_error());
    worst_mean_form =
        std::max(worst_mean_form, std::abs(l.imbalance() - l.kinetic + l.kinetic_step_mean) / l.max_energy_seen);
    e_int_max = std::max(e_int_max, l.internal);
    e_hg_max = std::max(e_hg_max, l.hourglass);
  }
  ASSERT_EQ(solver.step_count(), steps);
  const EnergyLedger& l = solver.energy();
  // Validity: the vibration is real (strain energy comparable to the
  // deformation kinetic energy put in) and nothing was dissipated or worked.
  ASSERT_GT(e_int_max, 1e-3 * l.max_energy_seen);
  ASSERT_EQ(l.damping_dissipated, 0.0);
  ASSERT_EQ(l.external_work, 0.0);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(worst_mean_form, 1e-4);  // the alternative kinetic form would fail
  if (kind == ElementKind::quad4_1pt) {
    EXPECT_LT(e_hg_max, 0.05 * e_int_max);
  }
  std::printf(
      "balance (kind %d, %lld steps): worst error %.3e (step-mean kinetic form %.3e), "
      "max E_int %.3e J, max E_hg %.3e J (%.2e of E_int), E_kin %.3e J\n",
      static_cast<int>(kind), static_cast<long long>(steps), worst, worst_mean_form, e_int_max, e_hg_max,
      e_hg_max / e_int_max, l.kinetic);
}

TEST(EnergyBalance, UndampedDiskClosesOverHundredThousandStepsQuad4OnePoint) {
  run_balance(ElementKind::quad4_1pt, 100000);
}
TEST(EnergyBalance, UndampedDiskClosesQuad4Full) { run_balance(ElementKind::quad4_full, 20000); }

}  // namespace
}  // namespace granfem
