// Plane-strain dilatational wave in a steel strip: the arrival time at the far
// end matches c = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) = 5,952 m/s within 1 %.
//
// Set-up: a strip 0.1 m x 1 mm of 400 x 2 quads, every node held at vy = 0
// (uniaxial strain: the lateral confinement that makes the wave a P-wave and not a
// bar wave), the left end driven at vx = v0 from t = 0, the right end free.
// Arrival detection: at a free end the particle velocity jumps from 0 to 2 v0
// when the front arrives (reflection doubles it); the front is smeared over a
// few elements by dispersion, symmetric about its centre to first order, so the
// arrival time is the first time the end's velocity reaches v0, half the jump,
// linearly interpolated between steps. Expected: t = L / c.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

void run_wave(ElementKind kind) {
  Model model;
  model.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = 0.1;
  spec.ly = 1e-3;
  spec.nx = 400;
  spec.ny = 2;
  spec.kind = kind;
  add_rectangle_body(model, spec);
  const Real v0 = 1.0;  // [m/s]: strain v0 / c ~ 1.7e-4, linear
  for (Index j = 0; j <= spec.ny; ++j)
    for (Index i = 0; i <= spec.nx; ++i) {
      const Index node = j * (spec.nx + 1) + i;
      PrescribedVelocity p;
      p.node = node;
      p.fix_y = true;
      if (i == 0) {
        p.fix_x = true;
        p.vx = v0;
      }
      model.prescribed.push_back(p);
    }
  SolverSettings settings;
  settings.threads = 1;
  ExplicitSolver solver(model, settings);

  const LinearElastic steel;
  const Real c = std::sqrt(steel.E * (1 - steel.nu) / ((1 + steel.nu) * (1 - 2 * steel.nu) * steel.rho));
  ASSERT_NEAR(c, 5952, 1);  // docs/ARCHITECTURE.md reference table
  ASSERT_NEAR(dilatational_wave_speed(steel, PlaneMode::plane_strain), c, 1e-9 * c);
  const Real t_expected = spec.lx / c;
  const Index probe = spec.nx;  // bottom-right node, free end
  Real v_prev = 0, t_prev = 0, t_arrival = -1;
  while (solver.time() < 1.5 * t_expected) {
    solver.step();
    const Real v = model.nodes.vx[probe];
    if (v >= v0 && t_arrival < 0) {
      // v is the velocity at t - dt/2: interpolate between the two half-step times.
      const Real t = solver.time() - 0.5 * solver.dt();
      t_arrival = t_prev + (t - t_prev) * (v0 - v_prev) / (v - v_prev);
      break;
    }
    v_prev = v;
    t_prev = solver.time() - 0.5 * solver.dt();
  }
  ASSERT_GT(t_arrival, 0) << "front never reached the far end";
  // Validity: the step resolves the front (>= 100 steps of travel) and the
  // driven end really moved at v0 (the prescribed velocity held).
  ASSERT_GT(t_expected / solver.dt(), 100);
  ASSERT_DOUBLE_EQ(model.nodes.vx[0], v0);
  // 1 %: the required tolerance; dispersion of 400 elements shifts the half-level
  // crossing by well under one element (0.25 % of the length).
  EXPECT_NEAR(t_arrival / t_expected, 1.0, 0.01) << "arrival " << t_arrival << " s, expected " << t_expected << " s";
  ::testing::Test::RecordProperty("arrival_ratio", std::to_string(t_arrival / t_expected));
  std::printf("wave (%d): arrival %.6e s, L/c %.6e s, ratio %.5f\n", static_cast<int>(kind), t_arrival, t_expected,
              t_arrival / t_expected);
}

TEST(DilatationalWave, ArrivalMatchesPlaneStrainSpeedQuad4OnePoint) { run_wave(ElementKind::quad4_1pt); }
TEST(DilatationalWave, ArrivalMatchesPlaneStrainSpeedQuad4Full) { run_wave(ElementKind::quad4_full); }
TEST(DilatationalWave, ArrivalMatchesPlaneStrainSpeedTri3) { run_wave(ElementKind::tri3); }

}  // namespace
}  // namespace granfem
