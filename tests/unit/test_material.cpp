// Linear elastic material in the plane modes, and the von Mises measure:
// closed-form checks (Hughes, The FEM, sec. 2.7; any strength-of-materials text).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/materials/linear_elastic.hpp"
#include "solver/materials/von_mises.hpp"

namespace granfem {
namespace {

TEST(LinearElastic, PlaneStressUniaxialStiffnessIsYoungsModulus) {
  // Plane stress, uniaxial stress sxx: eps_yy = -nu eps_xx, so
  // sxx = (lambda + 2 mu) eps_xx + lambda eps_yy must equal E eps_xx.
  const LinearElastic m;
  const PlaneLame l = plane_lame(m, PlaneMode::plane_stress);
  const Real exx = 1e-3, eyy = -m.nu * exx;
  EXPECT_NEAR((l.lambda + 2 * l.mu) * exx + l.lambda * eyy, m.E * exx, 1e-12 * m.E * exx);
  EXPECT_NEAR(l.lambda * exx + (l.lambda + 2 * l.mu) * eyy, 0.0, 1e-12 * m.E * exx);
}

TEST(LinearElastic, PlaneStrainWaveSpeedOfSteel) {
  // c = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) = 5,952 m/s (docs/ARCHITECTURE.md table),
  // and the plane-stress one is the plate speed sqrt(E / (rho (1 - nu^2))).
  const LinearElastic steel;
  EXPECT_NEAR(dilatational_wave_speed(steel, PlaneMode::plane_strain), 5952.0, 1.0);
  EXPECT_NEAR(dilatational_wave_speed(steel, PlaneMode::plane_stress),
              std::sqrt(steel.E / (steel.rho * (1 - steel.nu * steel.nu))), 1e-9);
}

TEST(VonMises, UniaxialShearAndHydrostatic) {
  EXPECT_DOUBLE_EQ(von_mises(2e8, 0, 0, 0), 2e8);                    // uniaxial: |s|
  EXPECT_NEAR(von_mises(0, 0, 1e8, 0), std::sqrt(3.0) * 1e8, 1e-6);  // shear: sqrt(3) tau
  EXPECT_EQ(von_mises(-5e7, -5e7, 0, -5e7), 0.0);                    // hydrostatic: 0
  // Invariant under in-plane rotation (szz fixed): rotate (sxx, syy, sxy) by 0.7 rad.
  const Real a = 0.7, c = std::cos(a), s = std::sin(a);
  const Real sxx = 3e7, syy = -1e7, sxy = 2e7, szz = 5e6;
  const Real rxx = c * c * sxx + s * s * syy + 2 * c * s * sxy;
  const Real ryy = s * s * sxx + c * c * syy - 2 * c * s * sxy;
  const Real rxy = -c * s * sxx + c * s * syy + (c * c - s * s) * sxy;
  EXPECT_NEAR(von_mises(rxx, ryy, rxy, szz), von_mises(sxx, syy, sxy, szz), 1e-7);
}

}  // namespace
}  // namespace granfem
