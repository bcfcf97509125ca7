// Uniform mass scaling: the step reaches the target, the mass added
// is reported, and the dynamics are slowed exactly as the scaling says.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

Model disk() {
  Model m;
  m.materials = {LinearElastic{}};
  add_grain(m, mesh_round(4.516e-5, 1), 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "round");
  return m;
}

Real total_mass(const Model& m) {
  Real s = 0;
  for (Real x : m.nodes.mass) s += x;
  return s;
}

TEST(MassScaling, StepReachesTargetAndAddedMassIsReported) {
  Model a = disk(), b = disk();
  SolverSettings plain;
  ExplicitSolver ref(a, plain);
  SolverSettings scaled;
  scaled.mass_scaling_dt = 4 * ref.dt();  // 16x the mass
  ExplicitSolver s(b, scaled);
  // The step is the target to round-off (a square and a square root).
  EXPECT_NEAR(s.dt() / scaled.mass_scaling_dt, 1.0, 1e-12);
  EXPECT_NEAR(s.added_mass_fraction(), 15.0, 1e-9);
  EXPECT_NEAR(total_mass(b) / total_mass(a), 16.0, 1e-9);
  // A target below the natural step scales nothing.
  Model c = disk();
  SolverSettings small;
  small.mass_scaling_dt = 0.5 * ref.dt();
  ExplicitSolver t(c, small);
  EXPECT_EQ(t.added_mass_fraction(), 0.0);
  EXPECT_EQ(t.dt(), ref.dt());
}

// Mass x f slows every frequency by sqrt(f): the scaled disk's vibration at
// time sqrt(f) t matches the unscaled one at t. Both runs take the same
// number of steps (the scaled step is sqrt(f) longer), so with the same
// initial displacement the node positions agree to round-off.
TEST(MassScaling, VibrationIsSlowedBySqrtOfTheMassFactor) {
  Model a = disk(), b = disk();
  for (Model* m : {&a, &b})
    for (Index i = 0; i < m->nodes.n_nodes(); ++i) m->nodes.x[i] *= 1.0 + 1e-5;  // breathing start
  SolverSettings plain;
  ExplicitSolver ra(a, plain);
  SolverSettings scaled;
  scaled.mass_scaling_dt = 3 * ra.dt();
  ExplicitSolver rb(b, scaled);
  for (int k = 0; k < 2000; ++k) {
    ra.step();
    rb.step();
  }
  Real worst = 0;
  for (Index i = 0; i < a.nodes.n_nodes(); ++i) worst = std::max(worst, std::abs(a.nodes.x[i] - b.nodes.x[i]));
  // Positions ~4e-3 m, displacements ~4e-8 m: the two runs are the same
  // difference equation up to the rounding of f and sqrt(f) (~1e-16 relative),
  // amplified over 2,000 steps to well under 1e-15 m.
  EXPECT_LT(worst, 1e-15);
  EXPECT_NEAR(rb.time() / ra.time(), 3.0, 1e-12);
}

}  // namespace
}  // namespace granfem
