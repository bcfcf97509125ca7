// Patch test (Irons; Hughes, The FEM, sec. 4.6): a distorted mesh under a
// linear displacement field x = X + A X + b must give the exact uniform stress
// at every integration point and zero internal force at every interior node,
// to round-off, for quad4_1pt (with hourglass control on), quad4_full and tri3.
//
// Expected stress, computed here independently of the kernel (atan2 and
// explicit matrix products instead of the kernel's sqrt form): F = I + A,
// R = R(atan2(F21 - F12, F11 + F22)), eps = R^T F - I, S = lambda tr(eps) I + 2 mu eps.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

struct Expected {
  Real sxx, syy, sxy, szz;
};

Expected exact_stress(Real a11, Real a12, Real a21, Real a22, const LinearElastic& m, PlaneMode mode) {
  const Real f11 = 1 + a11, f12 = a12, f21 = a21, f22 = 1 + a22;
  const Real th = std::atan2(f21 - f12, f11 + f22);
  const Real c = std::cos(th), s = std::sin(th);
  // U = R^T F
  const Real u11 = c * f11 + s * f21, u12 = c * f12 + s * f22;
  const Real u21 = -s * f11 + c * f21, u22 = -s * f12 + c * f22;
  const Real e11 = u11 - 1, e22 = u22 - 1, e12 = 0.5 * (u12 + u21);
  const PlaneLame l = plane_lame(m, mode);
  const Real tr = e11 + e22;
  return {l.lambda * tr + 2 * l.mu * e11, l.lambda * tr + 2 * l.mu * e22, 2 * l.mu * e12,
          mode == PlaneMode::plane_strain ? l.lambda * tr : 0.0};
}

void run_patch(ElementKind kind, PlaneMode mode, Real rotation) {
  Model model;
  model.plane = mode;
  model.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = 0.01;
  spec.ly = 0.008;
  spec.nx = 5;
  spec.ny = 4;
  spec.kind = kind;
  spec.distortion = 0.2;  // interior nodes moved by up to 20 % of a cell: a genuinely distorted patch
  spec.seed = 7;
  add_rectangle_body(model, spec);
  // Linear field: a general small strain (1e-3 scale) composed with a finite rotation.
  const Real b11 = 1.2e-3, b12 = -0.4e-3, b21 = 0.7e-3, b22 = -0.9e-3;
  const Real c = std::cos(rotation), s = std::sin(rotation);
  // F = R (I + B) -> A = F - I
  const Real f11 = c * (1 + b11) - s * b21, f12 = c * b12 - s * (1 + b22);
  const Real f21 = s * (1 + b11) + c * b21, f22 = s * b12 + c * (1 + b22);
  const Real a11 = f11 - 1, a12 = f12, a21 = f21, a22 = f22 - 1;
  Nodes& nd = model.nodes;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    nd.x[i] = nd.x0[i] + a11 * nd.x0[i] + a12 * nd.y0[i] + 3e-4;
    nd.y[i] = nd.y0[i] + a21 * nd.x0[i] + a22 * nd.y0[i] - 2e-4;
  }
  SolverSettings settings;
  settings.threads = 1;
  ExplicitSolver solver(model, settings);
  solver.update_stresses();
  solver.update_energy();  // leaves the internal forces of the current state in nodes.fx/fy

  const LinearElastic steel;
  const Expected ex = exact_stress(a11, a12, a21, a22, steel, mode);
  const Real scale = std::abs(ex.sxx) + std::abs(ex.syy) + std::abs(ex.sxy);
  ASSERT_GT(scale, 1e8);  // precondition: a stress well above round-off (~1e-3 E)
  // Round-off: F carries ~1e-16 relative error per term (|X| |grad N| ~ 10 terms),
  // so strain errors ~1e-15 against strains of 1e-3: 1e-10 of the stress scale
  // leaves three decades of margin and fails for any real inconsistency.
  const Real tol = 1e-10 * scale;
  const ElementBlock& blk = model.blocks[0];
  for (size_t k = 0; k < blk.sxx.size(); ++k) {
    ASSERT_NEAR(blk.sxx[k], ex.sxx, tol) << "point " << k;
    ASSERT_NEAR(blk.syy[k], ex.syy, tol) << "point " << k;
    ASSERT_NEAR(blk.sxy[k], ex.sxy, tol) << "point " << k;
    ASSERT_NEAR(blk.szz[k], ex.szz, tol) << "point " << k;
  }
  // Interior nodes: the uniform stress is in equilibrium, so each interior node's
  // gathered force vanishes. Scale: one element's force ~ stress x cell size x thickness.
  const Real f_scale = scale * (spec.lx / spec.nx) * model.thickness;
  int interior = 0;
  for (Index j = 1; j < spec.ny; ++j)
    for (Index i = 1; i < spec.nx; ++i) {
      const Index node = j * (spec.nx + 1) + i;
      EXPECT_NEAR(nd.fx[node], 0.0, 1e-10 * f_scale) << "node " << node;
      EXPECT_NEAR(nd.fy[node], 0.0, 1e-10 * f_scale) << "node " << node;
      ++interior;
    }
  ASSERT_EQ(interior, (spec.nx - 1) * (spec.ny - 1));
  // The hourglass control must see nothing in a linear field.
  EXPECT_LT(solver.energy().hourglass, 1e-20 + 1e-12 * solver.energy().internal);
  // And the boundary forces are not zero (the check above is not vacuous).
  EXPECT_GT(std::abs(nd.fx[0]) + std::abs(nd.fy[0]), 1e-3 * f_scale);
}

TEST(PatchTest, Quad4OnePointUniformStressPlaneStrain) {
  run_patch(ElementKind::quad4_1pt, PlaneMode::plane_strain, 0.0);
}
TEST(PatchTest, Quad4FullUniformStressPlaneStrain) { run_patch(ElementKind::quad4_full, PlaneMode::plane_strain, 0.0); }
TEST(PatchTest, Tri3UniformStressPlaneStrain) { run_patch(ElementKind::tri3, PlaneMode::plane_strain, 0.0); }
TEST(PatchTest, Quad4OnePointUniformStressPlaneStress) {
  run_patch(ElementKind::quad4_1pt, PlaneMode::plane_stress, 0.0);
}
TEST(PatchTest, Quad4FullUniformStressPlaneStress) { run_patch(ElementKind::quad4_full, PlaneMode::plane_stress, 0.0); }
TEST(PatchTest, Tri3UniformStressPlaneStress) { run_patch(ElementKind::tri3, PlaneMode::plane_stress, 0.0); }
// The same patch turned by 2 rad: the co-rotated stress is unchanged (objectivity).
TEST(PatchTest, Quad4OnePointRotatedPatch) { run_patch(ElementKind::quad4_1pt, PlaneMode::plane_strain, 2.0); }
TEST(PatchTest, Quad4FullRotatedPatch) { run_patch(ElementKind::quad4_full, PlaneMode::plane_strain, 2.0); }
TEST(PatchTest, Tri3RotatedPatch) { run_patch(ElementKind::tri3, PlaneMode::plane_strain, 2.0); }

}  // namespace
}  // namespace granfem
