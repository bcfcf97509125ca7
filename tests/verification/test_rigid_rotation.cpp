// Rigid rotation: a free 64-element steel disk (mesh_round, the paper's grain)
// spun at omega = 1e4 rad/s for 10 full turns keeps its von Mises stress at the
// centripetal level sigma_c = rho omega^2 R^2, not growing.
//
// Level: the spinning plane-strain disk's steady stresses are at most
// (3 - 2 nu) / (8 (1 - nu)) sigma_c = 0.43 sigma_c (Timoshenko & Goodier,
// Theory of Elasticity, sec. 32, plane strain form); started stress-free, the
// centripetal load acts as a suddenly applied one, whose undamped response
// overshoots the static one by at most 2x. So the von Mises stress stays below
// 2 x 0.43 x sqrt(3) sigma_c < 1.5 sigma_c (sqrt 3: von Mises of a deviatoric
// state against its largest component, a generous cap), here required below
// 1.5 sigma_c over all 10 turns, and the largest value over the last turn
// within 1.5x that over the first (no growth; undamped, the vibration persists
// at constant amplitude up to the beating of modes).
//
// How a non-objective update fails it: the test evaluates, at the same
// positions, the small-strain stress eps = sym(F) - I (what a kernel that
// skipped the polar decomposition would compute). After a quarter turn F is
// about R(pi/2), eps ~ -I, so that stress is ~E = 2e11 Pa, 1e4 x sigma_c: the
// test asserts that this alternative exceeds the bound by > 1000x, so the bound
// is one that a non-objective kernel cannot meet. We also ran this test with
// the kernel's polar rotation replaced by the identity (c = 1, s = 0 in
// corotational::polar_strain, i.e. eps = sym(F) - I and P = S): it fails, the
// spurious strain of the rotation (~E) stops the disk after 0.25 turns
// (measured 0.247), so the 10-turn validity check already rejects it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver/materials/von_mises.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

// Largest small-strain (non-objective) von Mises stress over the elements of
// block 0, from 1-point centre gradients of the reference quads [Pa].
Real max_small_strain_von_mises(const Model& m) {
  const ElementBlock& blk = m.blocks[0];
  const PlaneLame l = plane_lame(LinearElastic{}, m.plane);
  Real vm_max = 0;
  for (Index e = 0; e < blk.n_elements(); ++e) {
    Real X[4], Y[4], x[4], y[4];
    for (int a = 0; a < 4; ++a) {
      const Index n = blk.conn[4 * e + a];
      X[a] = m.nodes.x0[n];
      Y[a] = m.nodes.y0[n];
      x[a] = m.nodes.x[n];
      y[a] = m.nodes.y[n];
    }
    // Centre gradients of a bilinear quad: b = (y24, y31, y42, y13) / 2A etc.
    const Real two_a = (X[2] - X[0]) * (Y[3] - Y[1]) - (X[3] - X[1]) * (Y[2] - Y[0]);
    const Real gx[4] = {(Y[1] - Y[3]) / two_a, (Y[2] - Y[0]) / two_a, (Y[3] - Y[1]) / two_a, (Y[0] - Y[2]) / two_a};
    const Real gy[4] = {(X[3] - X[1]) / two_a, (X[0] - X[2]) / two_a, (X[1] - X[3]) / two_a, (X[2] - X[0]) / two_a};
    Real f11 = 0, f12 = 0, f21 = 0, f22 = 0;
    for (int a = 0; a < 4; ++a) {
      f11 += x[a] * gx[a];
      f12 += x[a] * gy[a];
      f21 += y[a] * gx[a];
      f22 += y[a] * gy[a];
    }
    const Real e11 = f11 - 1, e22 = f22 - 1, e12 = 0.5 * (f12 + f21), tr = e11 + e22;
    vm_max = std::max(vm_max, von_mises(l.lambda * tr + 2 * l.mu * e11, l.lambda * tr + 2 * l.mu * e22, 2 * l.mu * e12,
                                        l.lambda * tr));
  }
  return vm_max;
}

TEST(RigidRotation, DiskKeepsCentripetalStressOverTenTurns) {
  Model model;
  model.materials = {LinearElastic{}};
  const GrainMesh mesh = mesh_round(4.516e-5, 1);  // the paper's 0.07 in^2 grain
  add_grain(model, mesh, 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "round");
  ASSERT_EQ(model.n_elements(), 64);
  const Real radius = mesh_bounding_radius(mesh);
  const Real omega = 1e4;  // [rad/s]: rim speed 38 m/s
  Nodes& nd = model.nodes;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    nd.vx[i] = -omega * nd.y0[i];
    nd.vy[i] = omega * nd.x0[i];
  }
  const Real turns = 10;
  SolverSettings settings;
  settings.threads = 1;
  settings.t_end = turns * 2 * pi / omega;
  ExplicitSolver solver(model, settings);
  const LinearElastic steel;
  const Real sigma_c = steel.rho * omega * omega * radius * radius;

  // Unwrapped rotation angle of a rim node, to check the disk really turned.
  Index rim = 0;
  for (Index i = 0; i < nd.n_nodes(); ++i)
    if (std::hypot(nd.x0[i], nd.y0[i]) > std::hypot(nd.x0[rim], nd.y0[rim])) rim = i;
  const Real angle0 = std::atan2(nd.y0[rim], nd.x0[rim]);
  Real angle = 0, last = angle0;

  const Step per_turn = static_cast<Step>(std::ceil(2 * pi / omega / solver.dt()));
  Real vm_first_turn = 0, vm_last_turn = 0, vm_max = 0, small_strain_quarter = 0;
  std::vector<Real> vm;
  while (solver.time() < settings.t_end) {
    solver.run(50);
    if (solver.step_count() % 50 != 0 && solver.time() < settings.t_end) continue;
    const Real a = std::atan2(nd.y[rim], nd.x[rim]);
    Real d = a - last;
    d -= 2 * pi * std::round(d / (2 * pi));
    angle += d;
    last = a;
    solver.von_mises(vm);
    const Real m = *std::max_element(vm.begin(), vm.end());
    vm_max = std::max(vm_max, m);
    if (solver.step_count() <= per_turn) vm_first_turn = std::max(vm_first_turn, m);
    if (solver.step_count() > static_cast<Step>((turns - 1) * per_turn)) vm_last_turn = std::max(vm_last_turn, m);
    if (small_strain_quarter == 0 && angle > pi / 2) small_strain_quarter = max_small_strain_von_mises(model);
  }
  // Validity: ten full turns, and the disk's rigid motion carried the rim with it.
  ASSERT_NEAR(angle / (2 * pi), turns, 0.02);
  ASSERT_GT(vm_first_turn, 0.05 * sigma_c);  // the centripetal stress did develop
  EXPECT_LT(vm_max, 1.5 * sigma_c) << "sigma_c = " << sigma_c;
  EXPECT_LT(vm_last_turn, 1.5 * vm_first_turn);
  // A non-objective kernel would have failed by orders of magnitude.
  EXPECT_GT(small_strain_quarter, 1000 * 1.5 * sigma_c);
  std::printf(
      "rotation: sigma_c %.3e Pa, max vm %.3e (first turn %.3e, last %.3e), "
      "small-strain alternative %.3e Pa; %.3f turns\n",
      sigma_c, vm_max, vm_first_turn, vm_last_turn, small_strain_quarter, angle / (2 * pi));
  // The ledger closes over the rotation too (objectivity in energy).
  solver.update_energy();
  EXPECT_LT(solver.energy().balance_error(), 1e-4);
}

}  // namespace
}  // namespace granfem
