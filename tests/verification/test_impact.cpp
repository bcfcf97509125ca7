// Head-on impact of two equal steel disks (the paper's grain: 0.07 in^2, 64
// quads), frictionless and undamped, at the shear cell's closing speed
// 2 x 0.01778 m/s (Kabir & Lovell 2008: wall speed U = 0.7 in/s).
//
// Checks: momentum conserved to 1e-10 relative at every step (the penalty
// forces of every node-segment pair are equal and opposite); restitution
// >= 0.95 (elastic disks, no dissipation: what is lost goes into vibration);
// contact duration within 20 % of a quasi-static 2D Hertz estimate: Johnson,
// Contact Mechanics (1985), eq. (5.36), the approach of the centres of two
// elastic cylinders pressed by a line load P,
//   delta(P) = sum_i P (1 - nu_i^2) / (pi E_i) (2 ln(4 R_i / a) - 1),
//   a = sqrt(4 P R* / (pi E*)),  R* = R / 2,  1/E* = 2 (1 - nu^2) / E,
// used as the nonlinear spring of the one-degree-of-freedom impact
// m_eff delta'' = -P(delta), m_eff = m / 2, integrated numerically.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/support/hertz_reference.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

TEST(HeadOnImpact, MomentumRestitutionAndHertzContactDuration) {
  Model m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  const Real v_close = 2 * 0.01778;  // closing speed [m/s]
  // Disk 0 moves, disk 1 rests: the momentum is not zero, so "relative" has a scale.
  const Real gap = 2e-7;  // initial clearance [m]: ~6e-6 s of approach
  add_disk(m, -R - gap / 2, 0, v_close, 0);
  add_disk(m, R + gap / 2, 0, 0, 0);

  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.damping_alpha = 0;
  ContactSettings cs;  // frictionless, undamped, default penalty
  ExplicitSolver solver(m, ss, cs);
  const Real dt = solver.dt();
  const Real m_disk = body_mass(m, 0);
  Real px0, py0;
  total_momentum(m, px0, py0);
  ASSERT_GT(px0, 0);

  Step first = -1, last = -1;
  Real worst_momentum = 0;
  for (Step n = 0; n < 200000; ++n) {
    solver.step();
    Real px, py;
    total_momentum(m, px, py);
    worst_momentum = std::max({worst_momentum, std::abs(px - px0) / px0, std::abs(py - py0) / px0});
    const bool touching = solver.contact()->stats().active_contacts > 0;
    if (touching) {
      if (first < 0) first = n;
      last = n;
    }
    // Done once the disks have been apart for as long as they touched.
    if (first >= 0 && !touching && n - last > (last - first) + 100) break;
  }
  ASSERT_GE(first, 0) << "the disks never touched";
  ASSERT_GT(last - first, 20) << "contact resolved by too few steps for a duration check";

  // (i) Momentum: only pairwise equal and opposite forces act; 1e-10 leaves
  // room for round-off over ~1e3 steps (each step ~1e-16 relative).
  EXPECT_LT(worst_momentum, 1e-10);

  // (ii) Restitution from the bodies' mean velocities after separation.
  Real v0x, v0y, v1x, v1y;
  solver.body_mean_velocity(0, v0x, v0y);
  solver.body_mean_velocity(1, v1x, v1y);
  const Real e = (v1x - v0x) / v_close;
  EXPECT_GE(e, 0.95) << "restitution " << e;
  EXPECT_LE(e, 1.0 + 1e-6) << "energy created: restitution " << e;

  // (iii) Contact duration against Johnson's 2D estimate.
  const hertz::Cylinders hz{R, 210e9, 0.294};
  Real p_peak = 0;
  const Real t_hertz = hz.contact_duration(m_disk / 2, v_close, &p_peak);
  const Real t_fe = (last - first + 1) * dt;
  // Validity of the estimate: quasi-static (duration >> the disk's wave
  // transit 2R/c) and a half-width far below the radius.
  ASSERT_GT(t_hertz, 5 * 2 * R / 5952.0);
  ASSERT_LT(hz.half_width(p_peak), 0.05 * R);
  // 20 %: the required tolerance. The 16-sided disk cannot resolve the
  // microscopic Hertz zone (half-width ~1e-3 R), so the local compliance is
  // that of the penalty spring and the first ring of elements instead of the
  // log term; measured 12 % short (penalty_scale 0.1).
  EXPECT_NEAR(t_fe / t_hertz, 1.0, 0.20) << "FE " << t_fe << " s, Johnson 2D Hertz " << t_hertz << " s";

  // (iv) The ledger closes with the penalty energy in it; 1e-3 bounds the
  // O(dt^2) mismatch of the central-difference work of the stiff penalty
  // spring against its stored energy (measured 2.7e-4).
  solver.update_energy();
  EXPECT_LT(solver.energy().balance_error(), 1e-3);
  std::printf(
      "impact: dt %.3e s, contact steps %lld, t_FE %.4e s, t_Hertz %.4e s, e %.5f, momentum %.2e, "
      "max penetration %.3e m, balance %.2e\n",
      dt, static_cast<long long>(last - first + 1), t_fe, t_hertz, e, worst_momentum,
      solver.contact()->stats().max_penetration, solver.energy().balance_error());
}

}  // namespace
}  // namespace granfem
