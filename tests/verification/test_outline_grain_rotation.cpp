// A free L-shaped grain (shape outline, the scene builder's default mesh: an
// unstructured Gmsh quad mesh with nodes of 5 corners, so the wide padded
// gather and the coordinate mirror run) spun at omega = 1e4 rad/s for three
// turns keeps its energy, its zero linear momentum and its angular momentum.
//
// Why: an unstructured, concave, non-symmetric grain is where a wrong corner
// gather (a corner dropped or counted twice at a node of 5 corners), a kernel
// that is not objective, or a lumped mass that is not the element row sum
// would show: each breaks the balance of internal forces (sum_a f_a = 0 and
// sum_a x_a x f_a = 0 per element), so momentum or angular momentum drifts,
// or the energy ledger no longer closes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

struct Momenta {
  Real px = 0, py = 0, lz = 0;
};

Momenta momenta(const Nodes& nd) {
  Momenta m;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    m.px += nd.mass[i] * nd.vx[i];
    m.py += nd.mass[i] * nd.vy[i];
    m.lz += nd.mass[i] * (nd.x[i] * nd.vy[i] - nd.y[i] * nd.vx[i]);
  }
  return m;
}

TEST(OutlineGrainRotation, LShapeSpinningFreelyKeepsEnergyAndMomenta) {
  GrainKindSpec kind;
  kind.shape = GrainShape::outline;
  kind.outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const GrainMesh mesh = make_grain_mesh(kind, 4.516e-5, 0, MeshQualityLimits{});
  Model model;
  model.materials = {LinearElastic{}};
  add_grain(model, mesh, 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "outline");
  const Real omega = 1e4;  // [rad/s]: the tip's speed ~50 m/s
  Nodes& nd = model.nodes;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    nd.vx[i] = -omega * nd.y0[i];
    nd.vy[i] = omega * nd.x0[i];
  }
  SolverSettings settings;
  settings.threads = 1;
  settings.t_end = 3 * 2 * pi / omega;
  ExplicitSolver solver(model, settings);
  const Momenta m0 = momenta(solver.current_nodes());
  const Real radius = mesh_bounding_radius(mesh);
  Real mass = 0;
  for (Index i = 0; i < nd.n_nodes(); ++i) mass += nd.mass[i];
  const Real p_scale = mass * omega * radius;  // the largest momentum any part carries

  Real worst_p = 0, worst_l = 0;
  while (solver.time() < settings.t_end) {
    solver.run(200);
    const Momenta m = momenta(solver.current_nodes());
    worst_p = std::max(worst_p, std::hypot(m.px, m.py) / p_scale);
    worst_l = std::max(worst_l, std::abs(m.lz - m0.lz) / std::abs(m0.lz));
  }
  solver.update_energy();
  const Real balance = solver.energy().balance_error();
  std::printf("L rotation: %d elements, |P| / (M omega R) <= %.2e, |dL| / L <= %.2e, balance error %.2e\n",
              static_cast<int>(model.n_elements()), worst_p, worst_l, balance);
  // Linear momentum: started at zero to rounding (the mesh centroid is at the
  // origin to rounding); internal forces cancel per element to rounding.
  // Measured 4.4e-16.
  EXPECT_LT(worst_p, 1e-14);
  // Angular momentum: central differences conserve it exactly for forces that
  // are internal and central; the co-rotational hourglass and stress forces
  // balance moments per element, so the drift is rounding over ~25,000
  // steps. Measured 1.9e-15.
  EXPECT_LT(worst_l, 1e-13);
  // The energy ledger closes to O(dt^2) for the non-linear co-rotational
  // forces (explicit_forces.cpp): measured 3.9e-7 (the round disk's bound in
  // test_rigid_rotation is 1e-4).
  EXPECT_LT(balance, 2e-6);
}

}  // namespace
}  // namespace granfem
