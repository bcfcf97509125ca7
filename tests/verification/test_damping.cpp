// Mass-proportional damping C = alpha M (Kabir & Lovell 2008, eq. (1)-(4)): a
// single vibration mode decays as exp(-alpha t / 2), for any mode frequency.
//
// A single exact mode: a strip of uniform rectangles with every node held at
// vy = 0 and both ends at vx = 0 is, for fields ux(X) constant across the
// strip, exactly a 1D chain with lumped masses (the 1-point hourglass
// projection of such a field is zero, and F = diag(1 + eps, 1) has no rotation,
// so the co-rotational update is linear). On a uniform chain sin(pi X / L) is an
// exact discrete eigenvector, so the run holds one mode only. Its amplitude is
// read from the peaks of |ux| at the mid node; ln(peak) against time is fitted
// by least squares; the slope must equal -alpha / 2 within 1 %. The discrete
// scheme's own decay is ln((1 + a)/(1 - a)) / (2 dt), a = alpha dt / 2, which
// differs from alpha / 2 by a^2 / 3 ~ 1e-6: the 1 % test measures the model,
// not the integrator's error.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

TEST(MassProportionalDamping, SingleModeDecaysAtHalfAlpha) {
  Model model;
  model.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = 0.05;
  spec.ly = 1e-3;
  spec.nx = 50;
  spec.ny = 1;
  add_rectangle_body(model, spec);
  const Real amp = 1e-7;  // [m]: strain ~ pi amp / L ~ 6e-6, linear regime
  Nodes& nd = model.nodes;
  for (Index j = 0; j <= spec.ny; ++j)
    for (Index i = 0; i <= spec.nx; ++i) {
      const Index node = j * (spec.nx + 1) + i;
      nd.x[node] = nd.x0[node] + amp * std::sin(pi * nd.x0[node] / spec.lx);
      PrescribedVelocity p;
      p.node = node;
      p.fix_y = true;
      p.fix_x = (i == 0 || i == spec.nx);
      model.prescribed.push_back(p);
    }
  const Real c = dilatational_wave_speed(LinearElastic{}, PlaneMode::plane_strain);
  const Real period = 2 * spec.lx / c;
  const Real t_end = 10 * period;
  SolverSettings settings;
  settings.threads = 1;
  settings.damping_alpha = 4.0 / t_end;  // amplitude falls by e^-2 over the run
  settings.t_end = t_end;
  ExplicitSolver solver(model, settings);

  const Index mid = spec.nx / 2;
  std::vector<Real> t_peak, ln_peak;
  Real u2 = 0, u1 = 0;  // |u| two and one step back
  while (solver.time() < t_end) {
    solver.step();
    const Real u = std::abs(nd.x[mid] - nd.x0[mid]);
    if (solver.step_count() > 2 && u1 > u2 && u1 >= u) {
      // Parabola through the three samples: peak time and value.
      const Real den = u2 - 2 * u1 + u;
      const Real s = den != 0 ? 0.5 * (u2 - u) / den : 0;
      t_peak.push_back(solver.time() - solver.dt() + s * solver.dt());
      ln_peak.push_back(std::log(u1 - 0.25 * (u2 - u) * s));
    }
    u2 = u1;
    u1 = u;
  }
  // Validity: about two peaks per period, and the mode is the fundamental
  // (peak spacing = half the period of the damped mode, within 2 %).
  ASSERT_GE(t_peak.size(), 18u);
  const Real spacing = (t_peak.back() - t_peak.front()) / (t_peak.size() - 1);
  ASSERT_NEAR(spacing / (0.5 * period), 1.0, 0.02);
  // Least-squares slope of ln(peak) over t.
  const Real n = static_cast<Real>(t_peak.size());
  Real st = 0, sl = 0, stt = 0, stl = 0;
  for (size_t k = 0; k < t_peak.size(); ++k) {
    st += t_peak[k];
    sl += ln_peak[k];
    stt += t_peak[k] * t_peak[k];
    stl += t_peak[k] * ln_peak[k];
  }
  const Real slope = (n * stl - st * sl) / (n * stt - st * st);
  const Real expected = -0.5 * settings.damping_alpha;
  EXPECT_NEAR(slope / expected, 1.0, 0.01) << "slope " << slope << " 1/s, expected " << expected;
  std::printf("damping: fitted decay %.6e 1/s, alpha/2 %.6e 1/s, ratio %.6f\n", -slope, -expected, slope / expected);
  // The ledger accounts for the dissipated energy: the balance still closes.
  solver.update_energy();
  EXPECT_GT(solver.energy().damping_dissipated, 0.5 * solver.energy().max_energy_seen);
  EXPECT_LT(solver.energy().balance_error(), 1e-4);
}

}  // namespace
}  // namespace granfem
