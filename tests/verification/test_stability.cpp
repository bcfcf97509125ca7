// Stability guards: a step 1.2 x the stable one is caught before any
// non-finite value appears (refused up front when requested as dt_fixed; and,
// with the refusal switched off, the blow-up itself is stopped by the energy
// alarm while every state value is still finite); an inverted element is
// reported by its id and body; a non-finite velocity is reported by node.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "solver/core/errors.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

// A free square steel plate of 16 x 16 cells (0.6 mm) with small random
// velocities: every mode, the highest included, is excited from the start.
Model plate(ElementKind kind) {
  Model model;
  model.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.nx = spec.ny = 16;
  spec.lx = spec.ly = 16 * 0.6e-3;
  spec.kind = kind;
  add_rectangle_body(model, spec);
  std::mt19937_64 rng(3);
  for (Index i = 0; i < model.nodes.n_nodes(); ++i) {
    model.nodes.vx[i] = 1e-3 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5);
    model.nodes.vy[i] = 1e-3 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5);
  }
  return model;
}

bool all_finite(const Model& m) {
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    if (!std::isfinite(m.nodes.x[i]) || !std::isfinite(m.nodes.y[i]) || !std::isfinite(m.nodes.vx[i]) ||
        !std::isfinite(m.nodes.vy[i]))
      return false;
  return true;
}

Real stable_dt_of(ElementKind kind) {
  Model m = plate(kind);
  SolverSettings s;
  s.threads = 1;
  return ExplicitSolver(m, s).stable_dt();
}

TEST(Stability, FixedStepAboveStableIsRefused) {
  for (ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3}) {
    const Real dt_stable = stable_dt_of(kind);
    Model m = plate(kind);
    SolverSettings s;
    s.threads = 1;
    s.dt_fixed = 1.2 * dt_stable;
    try {
      ExplicitSolver solver(m, s);
      FAIL() << "a dt_fixed of 1.2 x the stable step was accepted";
    } catch (const StabilityError& e) {
      EXPECT_NE(std::string(e.what()).find("exceeds the stable step"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("element"), std::string::npos) << e.what();
    }
    s.dt_fixed = dt_stable;  // exactly the stable step is allowed
    EXPECT_NO_THROW(ExplicitSolver(m, s));
  }
}

// The true critical step 2 / omega_max of the assembled plate, by power
// iteration on M^-1 K, with K v from the solver's own internal forces at
// x = X + eps v (linear to O(eps^2); eps gives strains ~1e-6, far above
// round-off). 400 iterations converge the Rayleigh quotient to < 0.1 % here
// (checked by the change over the last 100 iterations).
Real true_critical_dt(ElementKind kind) {
  Model m = plate(kind);
  SolverSettings s;
  s.threads = 1;
  s.energy_alarm = 0;
  ExplicitSolver solver(m, s);
  Nodes& nd = m.nodes;
  const Index nn = nd.n_nodes();
  std::vector<Real> vx(nn), vy(nn);
  std::mt19937_64 rng(11);
  for (Index i = 0; i < nn; ++i) {
    vx[i] = static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5;
    vy[i] = static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5;
  }
  const Real eps = 1e-9;  // [m] against 0.6 mm elements
  Real omega2 = 0, omega2_at_300 = 0;
  for (int it = 0; it < 400; ++it) {
    Real norm = 0;
    for (Index i = 0; i < nn; ++i) norm += nd.mass[i] * (vx[i] * vx[i] + vy[i] * vy[i]);
    norm = std::sqrt(norm);
    for (Index i = 0; i < nn; ++i) {
      vx[i] /= norm;
      vy[i] /= norm;
      nd.x[i] = nd.x0[i] + eps * vx[i];
      nd.y[i] = nd.y0[i] + eps * vy[i];
    }
    solver.invalidate_forces();
    solver.update_energy();  // forces f = -K (eps v) into nodes.fx, fy
    Real vkv = 0;
    for (Index i = 0; i < nn; ++i) {
      vkv += -(vx[i] * nd.fx[i] + vy[i] * nd.fy[i]) / eps;
      vx[i] = -nd.fx[i] / (eps * nd.mass[i]);  // M^-1 K v
      vy[i] = -nd.fy[i] / (eps * nd.mass[i]);
    }
    omega2 = vkv;  // Rayleigh quotient with v^T M v = 1
    if (it == 300) omega2_at_300 = omega2;
  }
  EXPECT_NEAR(omega2 / omega2_at_300, 1.0, 1e-3) << "power iteration not converged";
  return 2.0 / std::sqrt(omega2);
}

// The element-based stable step is safe (below the assembled system's true
// critical step) and not wastefully small (above 70 % of it).
TEST(Stability, StableStepEstimateIsSafeAndTight) {
  for (ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3}) {
    const Real ratio = stable_dt_of(kind) / true_critical_dt(kind);
    std::printf("kind %d: stable_dt / true critical dt = %.4f\n", static_cast<int>(kind), ratio);
    EXPECT_LE(ratio, 1.0);  // element eigenvalue inequality: never above the true limit
    EXPECT_GE(ratio, 0.7);
  }
}

// Runs `steps` steps at `factor` x the true critical step. Returns the error text or "".
std::string run_at(ElementKind kind, Real factor, Step steps, Step check_interval, bool& finite_at_stop) {
  const Real dt = factor * true_critical_dt(kind);
  Model m = plate(kind);
  SolverSettings s;
  s.threads = 1;
  s.dt_fixed = dt;
  s.allow_step_above_stable = true;
  s.energy_check_interval = check_interval;
  ExplicitSolver solver(m, s);
  std::string what;
  try {
    for (Step k = 0; k < steps; ++k) solver.step();
  } catch (const StabilityError& e) {
    what = e.what();
  }
  finite_at_stop = all_finite(m);
  return what;
}

void check_blow_up_caught(ElementKind kind) {
  bool finite = false;
  // Validity: at 0.98 x the true critical step the same run is quiet for the
  // same steps, so what stops the 1.2 x run is the step, not the set-up.
  ASSERT_EQ(run_at(kind, 0.98, 2000, 100, finite), "");
  ASSERT_TRUE(finite);
  // Default check interval: some guard (energy alarm or inverted element) stops
  // the run while every value is still finite.
  std::string what = run_at(kind, 1.2, 2000, 100, finite);
  ASSERT_NE(what, "") << "1.2 x the critical step ran 2000 steps without being stopped";
  EXPECT_TRUE(what.find("energy balance") != std::string::npos || what.find("inverted") != std::string::npos) << what;
  EXPECT_TRUE(finite) << "stopped only after a non-finite value: " << what;
  std::printf("kind %d at 1.2 x, check every 100: %s\n", static_cast<int>(kind), what.c_str());
  // Checking every step, the energy alarm itself sees the growth first.
  what = run_at(kind, 1.2, 2000, 1, finite);
  EXPECT_NE(what.find("energy balance"), std::string::npos) << what;
  EXPECT_TRUE(finite) << what;
}

TEST(Stability, StepAboveCriticalCaughtBeforeNonFiniteQuad4OnePoint) { check_blow_up_caught(ElementKind::quad4_1pt); }
TEST(Stability, StepAboveCriticalCaughtBeforeNonFiniteQuad4Full) { check_blow_up_caught(ElementKind::quad4_full); }
TEST(Stability, StepAboveCriticalCaughtBeforeNonFiniteTri3) { check_blow_up_caught(ElementKind::tri3); }

TEST(Stability, InvertedElementReportedById) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.nx = 3;
  spec.ny = 3;
  spec.lx = spec.ly = 3e-3;
  add_rectangle_body(m, spec);
  SolverSettings s;
  s.threads = 1;
  ExplicitSolver solver(m, s);
  solver.step();
  // Element 2 (bottom-right cell: nodes 2, 3, 7, 6). Node 3 belongs to it alone;
  // moving it across the diagonal 2-7 folds the element (det F < 0 at the centre).
  const Real h = 1e-3;
  m.nodes.x[3] = 1.5 * h;
  m.nodes.y[3] = 1.5 * h;
  solver.invalidate_forces();
  try {
    solver.step();
    FAIL() << "inverted element not reported";
  } catch (const StabilityError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("element 2 of block 0 (body 0)"), std::string::npos) << w;
    EXPECT_NE(w.find("inverted"), std::string::npos) << w;
    EXPECT_NE(w.find("det F = -"), std::string::npos) << w;
    EXPECT_EQ(e.step(), 1);
  }
}

TEST(Stability, NonFiniteVelocityReportedByNode) {
  Model m = plate(ElementKind::quad4_1pt);
  SolverSettings s;
  s.threads = 1;
  ExplicitSolver solver(m, s);
  solver.step();
  m.nodes.vx[17] = std::numeric_limits<Real>::quiet_NaN();
  try {
    solver.step();
    FAIL() << "NaN velocity not reported";
  } catch (const StabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("node 17 (body 0): vx is not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granfem
