// The fidelity ladder's reduced grains (solver/fidelity/reduced_grains.hpp)
// against full FEM in impacts of two of the paper's steel disks (0.07 in^2,
// 64 quads), frictionless and undamped, each model at its own stable step
// (dt_safety 0.9), closing at 1 m/s, head-on and with the line of centres
// offset by R/2 (oblique). Measured on this build, with the truncated modes'
// static compliance in series with the contact springs (the default,
// solver.fidelity.contact_compliance):
//
//   head-on      e       duration [us]  peak [N/m]  vm at peak [MPa]  step [s]
//   fem          0.9909  7.13           8.03e4      35.0              7.67e-8
//   rigid        0.9974  5.95           8.96e4      39.2              4.96e-7
//   modal K=4    0.9893  6.42           8.86e4      38.6              2.67e-7
//   modal K=8    0.9885  6.63           8.33e4      36.8              2.01e-7
//   modal K=16   0.9926  6.88           8.62e4      37.0              1.32e-7
//   modal K=32   0.9901  6.98           8.09e4      35.0              1.07e-7
//   oblique
//   fem          0.9450  6.13           8.67e4      28.9              7.67e-8
//   rigid        0.9654  5.95           8.72e4      30.0              4.96e-7
//   modal K=4    0.9497  6.42           8.62e4      29.3              2.67e-7
//   modal K=8    0.9469  6.43           8.50e4      29.3              2.01e-7
//   modal K=16   0.9456  6.09           8.66e4      29.1              1.32e-7
//   modal K=32   0.9449  6.02           8.69e4      29.9              1.07e-7
//
// and with the penalty springs alone (contact_compliance false):
//
//   head-on      e       duration [us]  peak [N/m]
//   rigid        0.9999  4.46           1.21e5
//   modal K=4    0.9672  5.08           1.05e5
//   modal K=8    0.9630  5.62           9.71e4
//   modal K=16   0.9869  6.49           9.39e4
//   modal K=32   0.9865  6.66           8.45e4
//   oblique
//   rigid        0.9662  4.46           1.18e5
//   modal K=4    0.9370  4.81           1.02e5
//   modal K=8    0.9448  5.22           9.94e4
//   modal K=16   0.9458  5.69           9.21e4
//   modal K=32   0.9437  5.69           9.07e4
//
// (K counts the modes asked for; K = 4 keeps 5, the fifth completing a pair
// of equal frequency.) A truncated grain is stiffer than the element grain
// where it is struck: the local deformation under a contact lies in the modes
// it drops. Alone, the penalty spring then meets a stiffer grain, the contact
// is short and hard and rings the kept modes (e 0.963 at K = 8 head-on); with
// the dropped modes' static compliance n . sum phi phi^T / omega^2 in series
// at each boundary node (residual flexibility, Craig & Chang's static
// correction of component modes) every model lasts, loads and restitutes
// close to fem. The stress at the peak (vm, the largest element von Mises)
// is recovered with the truncated modes' static response to the contact
// loads (mode acceleration, solver.fidelity.stress_recovery's default): it
// follows the peak force, within 12 % of fem's for every model, the rigid
// one included. With the kept modes alone it missed the local contact stress
// (it lies in the truncated modes): 11.8 MPa at K = 4 (0.34 of fem's), 18.8
// at K = 8, 28.8 at K = 32 head-on, and a rigid grain had none.
//
// Checks: the nodes' momentum is conserved to round-off (the modes carry no
// momentum, and contact forces are equal and opposite); the ledger closes;
// every reduced model takes a larger step than fem; with the compliance every
// modal model's restitution, duration and peak force are within the bounds
// below of fem's, and at K = 8 without it the restitution is not; the
// recovered peak stress is within its bound of fem's, and with the kept modes
// alone it is not (the motion being the same bits).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/contact/contact_system.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

struct ImpactResult {
  Real restitution = 0;  // -(normal relative velocity after) / (before) [-]
  Real duration = 0;     // time with an active contact [s]
  Real peak_force = 0;   // largest |M dV/dt| of disk 1 [N/m]
  Real dt = 0;
  Real momentum_error = 0;  // worst |P - P0| / |P0| over the run, nodes' momentum [-]
  Real balance_error = 0;
  Real peak_von_mises = 0;           // largest element von Mises at the peak force [Pa]
  Real single_element_mismatch = 0;  // largest |von_mises_of(e) - von_mises()[e]| at the peaks [Pa]
};

// Two disks closing at v_close along x; disk 1 offset by `offset` in y
// (0: head-on). model: fem, modal (K) or rigid.
ImpactResult impact(GrainModelKind model, Index K, Real v_close, Real offset, bool compliance = true,
                    StressRecovery recovery = StressRecovery::static_correction) {
  Model m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  const Real gap = 1e-6;
  add_disk(m, -R - gap / 2, 0, v_close / 2, 0);
  add_disk(m, R + gap / 2, offset, -v_close / 2, 0);
  SolverSettings ss;
  ss.fidelity.grains = {model, K};
  ss.fidelity.contact_compliance = compliance;
  ss.fidelity.stress_recovery = recovery;
  ContactSettings cs;
  ExplicitSolver solver(m, ss, cs);
  ImpactResult r;
  r.dt = solver.dt();
  const Real M = body_mass(m, 1);
  const auto momentum = [&](Real& px, Real& py) {
    const Nodes& nd = solver.current_nodes();
    px = py = 0;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      px += nd.mass[i] * nd.vx[i];
      py += nd.mass[i] * nd.vy[i];
    }
  };
  Real px0, py0, vx0, vy0, ux0, uy0;
  momentum(px0, py0);
  const Real p_scale = M * v_close / 2;
  solver.body_mean_velocity(1, vx0, vy0);
  solver.body_mean_velocity(0, ux0, uy0);
  Real vprev_x = vx0, vprev_y = vy0;
  bool started = false;
  Step n_touch = 0, after = 0;
  for (Step n = 0; n < 400000 && after < 200; ++n) {
    solver.step();
    Real vx, vy;
    solver.body_mean_velocity(1, vx, vy);
    const Real f = M * std::hypot(vx - vprev_x, vy - vprev_y) / r.dt;
    vprev_x = vx;
    vprev_y = vy;
    const bool touching = solver.contact()->stats().active_contacts > 0;
    if (touching) {
      started = true;
      ++n_touch;
      if (f > r.peak_force) {
        r.peak_force = f;
        std::vector<Real> vm;
        solver.von_mises(vm);
        r.peak_von_mises = 0;
        for (const Real s : vm) r.peak_von_mises = std::max(r.peak_von_mises, s);
        // One element at a time (the histories' path: only its grain's
        // positions corrected) gives the whole field's values bit for bit.
        for (Index e = 0; e < static_cast<Index>(vm.size()); ++e)
          r.single_element_mismatch = std::max(r.single_element_mismatch, std::abs(solver.von_mises_of(0, e) - vm[e]));
      }
    } else if (started) {
      ++after;
    }
    if (n % 50 == 0) {
      Real px, py;
      momentum(px, py);
      r.momentum_error = std::max(r.momentum_error, std::hypot(px - px0, py - py0) / p_scale);
    }
  }
  EXPECT_TRUE(started) << "the disks never met";
  r.duration = static_cast<Real>(n_touch) * r.dt;
  // Normal: the line of centres at the end (disks nearly at their first
  // contact's position; the rotation of the line over the impact is O(v t / R)).
  Real ax, ay, bx, by;
  solver.body_centroid(0, ax, ay);
  solver.body_centroid(1, bx, by);
  const Real nx = (bx - ax) / std::hypot(bx - ax, by - ay), ny = (by - ay) / std::hypot(bx - ax, by - ay);
  Real v1x, v1y, v0x, v0y;
  solver.body_mean_velocity(1, v1x, v1y);
  solver.body_mean_velocity(0, v0x, v0y);
  const Real before = (vx0 - ux0) * nx + (vy0 - uy0) * ny;
  const Real after_n = (v1x - v0x) * nx + (v1y - v0y) * ny;
  r.restitution = -after_n / before;
  solver.update_energy();
  r.balance_error = solver.energy().balance_error();
  return r;
}

TEST(FidelityImpact, ReducedGrainsAgainstFem) {
  const Real v = 1.0;  // closing speed [m/s]
  const Real R = round_outer_radius(grain_area, 16);
  for (const Real offset : {0.0, 0.5 * R}) {
    const ImpactResult fem = impact(GrainModelKind::fem, 0, v, offset);
    std::printf(
        "offset %.2f R  %-6s K=%2d  e %.4f  duration %.3e s  peak %.4e N/m  vm %.4e Pa  dt %.3e s  "
        "momentum %.1e  balance %.1e\n",
        offset / R, "fem", 0, fem.restitution, fem.duration, fem.peak_force, fem.peak_von_mises, fem.dt,
        fem.momentum_error, fem.balance_error);
    for (const Index K : {0, 4, 8, 16, 32}) {
      const GrainModelKind kind = K == 0 ? GrainModelKind::rigid : GrainModelKind::modal;
      const ImpactResult r = impact(kind, K, v, offset);
      std::printf(
          "offset %.2f R  %-6s K=%2d  e %.4f  duration %.3e s  peak %.4e N/m  vm %.4e Pa  dt %.3e s  "
          "momentum %.1e  balance %.1e\n",
          offset / R, grain_model_name(kind), static_cast<int>(K), r.restitution, r.duration, r.peak_force,
          r.peak_von_mises, r.dt, r.momentum_error, r.balance_error);
      // Momentum: measured <= 2.1e-15 of one disk's momentum; 1e-14 leaves
      // round-off over 1e5 steps of sums of 162 nodes.
      EXPECT_LT(r.momentum_error, 1e-14);
      EXPECT_EQ(r.single_element_mismatch, 0.0);
      // Ledger: measured <= 5.2e-3 (rigid head-on); each contact onset costs
      // O(k (v dt)^2), and the reduced steps are up to 6.5x fem's (fem: 5e-4).
      EXPECT_LT(r.balance_error, 1e-2);
      EXPECT_GT(r.dt, 1.3 * fem.dt);  // measured >= 1.40x (K = 32)
      // The stress at the peak with the static correction (every model, the
      // rigid one included): within 12 % of fem's (measured +11.8 % rigid
      // head-on, +10.2 % K = 4; it follows the peak force, as a quasi-static
      // local field does), within 1 % at K = 32 (measured 0.0 %, +3.4 %
      // oblique: 4 %).
      EXPECT_NEAR(r.peak_von_mises / fem.peak_von_mises, 1.0, 0.12) << "K = " << K;
      if (K == 32) {
        EXPECT_NEAR(r.peak_von_mises / fem.peak_von_mises, 1.0, 0.04);
      }
      if (kind == GrainModelKind::rigid) continue;
      // Every K: e within 0.006 of fem's (measured <= 0.0047, K = 4
      // oblique), the duration within 12 % (measured -10.0 %, K = 4 head-on)
      // and the peak force within 12 % (+10.3 %, K = 4 head-on).
      EXPECT_NEAR(r.restitution, fem.restitution, 0.006) << "K = " << K;
      EXPECT_NEAR(r.duration / fem.duration, 1.0, 0.12) << "K = " << K;
      EXPECT_NEAR(r.peak_force / fem.peak_force, 1.0, 0.12) << "K = " << K;
      if (K == 32) {
        // Measured: e within 0.0008 and 0.0001; duration 2.1 % and 1.9 %
        // short; peak force 0.8 % and 0.2 % high.
        EXPECT_NEAR(r.restitution, fem.restitution, 0.002);
        EXPECT_NEAR(r.duration / fem.duration, 1.0, 0.04);
        EXPECT_NEAR(r.peak_force / fem.peak_force, 1.0, 0.02);
      }
    }
    // The kept modes alone miss the local contact stress (it lies in the
    // truncated modes): K = 4 measured 0.34 (head-on) and 0.39 (oblique) of
    // fem's peak; a rigid grain is then stress-free.
    const ImpactResult kept4 = impact(GrainModelKind::modal, 4, v, offset, true, StressRecovery::kept_modes);
    const ImpactResult kept0 = impact(GrainModelKind::rigid, 0, v, offset, true, StressRecovery::kept_modes);
    std::printf("offset %.2f R  kept modes alone: K = 4 vm %.4e Pa (%.2f of fem), rigid %.1e Pa\n", offset / R,
                kept4.peak_von_mises, kept4.peak_von_mises / fem.peak_von_mises, kept0.peak_von_mises);
    EXPECT_LT(kept4.peak_von_mises, 0.5 * fem.peak_von_mises);
    EXPECT_EQ(kept4.restitution, impact(GrainModelKind::modal, 4, v, offset).restitution);  // the motion is the same
    EXPECT_EQ(kept0.peak_von_mises, 0.0);
    if (offset == 0) {
      // Without the compliance, K = 8 head-on: measured e 0.9630 (0.028 below
      // fem's), 5.62 us.
      const ImpactResult bare = impact(GrainModelKind::modal, 8, v, offset, false);
      std::printf("offset 0.00 R  modal  K= 8  penalty alone: e %.4f  duration %.3e s  peak %.4e N/m\n",
                  bare.restitution, bare.duration, bare.peak_force);
      EXPECT_GT(std::abs(bare.restitution - fem.restitution), 0.02);
      EXPECT_LT(bare.duration / fem.duration, 0.85);
    }
  }
}

}  // namespace
}  // namespace granfem
