// Selective mass scaling (solver/time/selective_mass_scaling.hpp):
// the step reaches the target, the rigid modes (translation, rotation and the
// centripetal acceleration of a spin) are untouched, every deformation
// frequency drops by sqrt(beta), momentum is exact, and the energy ledger
// booked with the scaled mass closes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "solver/contact/contact_system.hpp"
#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/time/explicit_solver.hpp"
#include "solver/time/selective_mass_scaling.hpp"

namespace granfem {
namespace {

constexpr Real grain_area = 4.516e-5;  // the paper's 0.07 in^2 [m^2]

Model disk(int refine = 1) {
  Model m;
  m.materials = {LinearElastic{210e9, 0.294, 7850.0}};
  add_grain(m, mesh_round(grain_area, refine), 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "round");
  return m;
}

SolverSettings selective(Real dt_target) {
  SolverSettings s;
  s.mass_scaling.kind = MassScalingKind::selective;
  s.mass_scaling.dt_target = dt_target;
  return s;
}

// Rigid motion (vx, vy) + w x r about the origin (the disk's centroid) [m/s, rad/s].
void set_rigid_velocity(Model& m, Real vx, Real vy, Real w) {
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    m.nodes.vx[i] = vx - w * m.nodes.y[i];
    m.nodes.vy[i] = vy + w * m.nodes.x[i];
  }
}

struct RigidState {
  Real m = 0, xc = 0, yc = 0, px = 0, py = 0, l = 0, j = 0;  // mass, centroid, momentum, L about 0, J about centroid
};
RigidState rigid_state(const Model& md) {
  const Nodes& n = md.nodes;
  RigidState s;
  for (Index i = 0; i < n.n_nodes(); ++i) {
    s.m += n.mass[i];
    s.xc += n.mass[i] * n.x[i];
    s.yc += n.mass[i] * n.y[i];
    s.px += n.mass[i] * n.vx[i];
    s.py += n.mass[i] * n.vy[i];
    s.l += n.mass[i] * (n.x[i] * n.vy[i] - n.y[i] * n.vx[i]);
  }
  s.xc /= s.m;
  s.yc /= s.m;
  for (Index i = 0; i < n.n_nodes(); ++i)
    s.j += n.mass[i] * ((n.x[i] - s.xc) * (n.x[i] - s.xc) + (n.y[i] - s.yc) * (n.y[i] - s.yc));
  return s;
}

TEST(SelectiveMassScaling, StepReachesTargetAndAddedMassIsReported) {
  Model a = disk(), b = disk();
  ExplicitSolver ref(a, SolverSettings{});
  ExplicitSolver s(b, selective(2 * ref.dt()));      // beta = 4
  EXPECT_NEAR(s.dt() / (2 * ref.dt()), 1.0, 1e-12);  // a square and a square root
  // The physical lumped masses are not changed (the added mass lives in the
  // deformation modes only); bitwise equal, the same assembly.
  EXPECT_EQ(a.nodes.mass, b.nodes.mass);
  // trace(dM)/trace(M) = 3 (1 - trace(M P)/trace(M)): below beta - 1 = 3 by the
  // three rigid modes' share, which for 81 nodes is a few percent.
  EXPECT_LT(s.added_mass_fraction(), 3.0);
  EXPECT_GT(s.added_mass_fraction(), 3.0 * (1 - 0.1));
  // A target below the natural step adds nothing.
  Model c = disk();
  ExplicitSolver t(c, selective(0.5 * ref.dt()));
  EXPECT_EQ(t.added_mass_fraction(), 0.0);
  EXPECT_EQ(t.dt(), ref.dt());
}

TEST(SelectiveMassScaling, InvalidSettingsAreRefused) {
  Model a = disk();
  SolverSettings both = selective(1e-6);
  both.mass_scaling_dt = 1e-6;
  EXPECT_THROW(ExplicitSolver(a, both), Error);
  Model b = disk();
  EXPECT_THROW(ExplicitSolver(b, selective(0)), Error);
  Model c = disk();
  c.prescribed.push_back({0, true, true, 0, 0});
  EXPECT_THROW(ExplicitSolver(c, selective(1.0)), Error);  // prescribed nodes: uniform only
  Model d = disk();
  SolverSettings act = selective(1.0);
  act.activity.enabled = true;
  EXPECT_THROW(ExplicitSolver(d, act), Error);
}

// The operator itself, on an arbitrary force field: the total force and the
// torque are unchanged, a rigid acceleration field passes unscaled, and the
// rest is divided by beta. A scaling of the whole acceleration (uniform) fails
// the first check by the factor beta.
TEST(SelectiveMassScaling, EffectiveForcesKeepForceAndTorqueAndScaleTheRest) {
  Model m = disk();
  ExplicitSolver solver(m, SolverSettings{});  // assembles the lumped masses
  const Real beta = 4;
  SelectiveMassScaling sms(m, beta);
  const Index n = m.nodes.n_nodes();
  std::vector<Real> fx(n), fy(n), ex, ey;
  for (Index i = 0; i < n; ++i) {  // deterministic "random" forces [N]
    fx[i] = std::sin(1.3 * i + 0.2) + 0.3;
    fy[i] = std::cos(0.7 * i * i) - 0.1;
  }
  sms.effective_forces(m, 1e-7, fx.data(), fy.data(), ex, ey, 1);  // at rest: no centripetal part
  Real fsx = 0, fsy = 0, esx = 0, esy = 0, tf = 0, te = 0, scale = 0;
  for (Index i = 0; i < n; ++i) {
    fsx += fx[i];
    fsy += fy[i];
    esx += ex[i];
    esy += ey[i];
    tf += m.nodes.x[i] * fy[i] - m.nodes.y[i] * fx[i];
    te += m.nodes.x[i] * ey[i] - m.nodes.y[i] * ex[i];
    scale += std::abs(fx[i]) + std::abs(fy[i]);
  }
  const Real R = 4e-3;  // torque arm scale [m]
  // Round-off of sums of ~160 terms of O(1): 1e-13 of the force scale.
  EXPECT_NEAR(esx, fsx, 1e-13 * scale);
  EXPECT_NEAR(esy, fsy, 1e-13 * scale);
  EXPECT_NEAR(te, tf, 1e-13 * scale * R);
  // A rigid field f = M (a + alpha x r) passes unchanged (to round-off).
  for (Index i = 0; i < n; ++i) {
    fx[i] = m.nodes.mass[i] * (2.0 - 300.0 * m.nodes.y[i]);
    fy[i] = m.nodes.mass[i] * (-1.0 + 300.0 * m.nodes.x[i]);
  }
  sms.effective_forces(m, 1e-7, fx.data(), fy.data(), ex, ey, 1);
  // Round-off relative to the field's largest entry (the centroid, ~1e-19 m
  // from the origin, rounds the small entries near it).
  auto field_max = [&]() {
    Real f = 0;
    for (Index i = 0; i < n; ++i) f = std::max({f, std::abs(fx[i]), std::abs(fy[i])});
    return f;
  };
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(ex[i], fx[i], 1e-12 * field_max());
    EXPECT_NEAR(ey[i], fy[i], 1e-12 * field_max());
  }
  // A pure deformation field (radial breathing, M-orthogonal to R) is divided by beta.
  for (Index i = 0; i < n; ++i) {
    fx[i] = m.nodes.mass[i] * m.nodes.x[i];
    fy[i] = m.nodes.mass[i] * m.nodes.y[i];
  }
  sms.effective_forces(m, 1e-7, fx.data(), fy.data(), ex, ey, 1);
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(ex[i], fx[i] / beta, 1e-12 * field_max());
    EXPECT_NEAR(ey[i], fy[i] / beta, 1e-12 * field_max());
  }
  // A spinning body (v = w x r) carrying exactly its centripetal force
  // f = -M w_d^2 r, w_d^2 = 2 (1 - cos(w dt)) / dt^2 with sin(w dt) = w_fit dt:
  // the force passes unscaled. Scaling the radial field (without the rigid
  // frame's centripetal term) would divide it by beta.
  const Real w = 5000, dt = 1e-7;
  set_rigid_velocity(m, 0, 0, w);
  const Real s = w * dt, wd2 = 2 * (1 - std::sqrt(1 - s * s)) / (dt * dt);
  for (Index i = 0; i < n; ++i) {
    fx[i] = -m.nodes.mass[i] * wd2 * m.nodes.x[i];
    fy[i] = -m.nodes.mass[i] * wd2 * m.nodes.y[i];
  }
  sms.effective_forces(m, dt, fx.data(), fy.data(), ex, ey, 1);
  // The naive 1 - sqrt(1 - s^2) here (s^2 = 2.5e-7) cancels ~7 digits: ~1e-9
  // relative; 1e-8 of the field is far below the factor 1/beta = 0.25 it guards.
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(ex[i], fx[i], 1e-8 * field_max());
    EXPECT_NEAR(ey[i], fy[i], 1e-8 * field_max());
  }
}

// A free grain translating and spinning fast: the scaled run's centroid
// path, momentum and angular momentum equal the unscaled run's (same step) to
// round-off over many steps (the centripetal part of the rigid motion is
// checked on the operator above). Its shape is not compared: the unscaled
// grain's J itself wanders by ~3e-6 relative at this spin (element response
// to ~1 turn), which the slowed deformation modes follow differently.
TEST(SelectiveMassScaling, FreeSpinningTranslatingGrainMovesAsWithoutScaling) {
  Model a = disk(), b = disk();
  const Real vx = 0.3, vy = -0.2, w = 3000;  // [m/s], [rad/s]: rim speed 12 m/s
  ExplicitSolver ra(a, SolverSettings{});
  SolverSettings ss = selective(2 * ra.stable_dt() * 0.9);  // beta = 4 at safety 0.9
  ss.dt_fixed = ra.dt();                                    // the same step as the unscaled run
  ExplicitSolver rb(b, ss);
  set_rigid_velocity(a, vx, vy, w);
  set_rigid_velocity(b, vx, vy, w);
  ra.invalidate_forces();
  rb.invalidate_forces();
  const RigidState a0 = rigid_state(a);
  const Step steps = 20000;  // ~0.4 turn, ~200 breathing periods of the unscaled grain
  Real worst_centroid = 0, worst_l = 0, worst_p = 0;
  for (Step k = 0; k < steps; ++k) {
    ra.step();
    rb.step();
    const RigidState sa = rigid_state(a), sb = rigid_state(b);
    worst_centroid = std::max({worst_centroid, std::abs(sa.xc - sb.xc), std::abs(sa.yc - sb.yc)});
    worst_l = std::max(worst_l, std::abs(sb.l - a0.l) / std::abs(a0.l));
    worst_p = std::max({worst_p, std::abs(sb.px - a0.px), std::abs(sb.py - a0.py)});
  }
  // Centroids ~1e-3 m apart from the origin after the run: round-off of ~1e-19 m
  // per step over 2e4 steps stays below 1e-14 m.
  EXPECT_LT(worst_centroid, 1e-14);
  // Angular momentum: central differences conserve it exactly when the
  // torque vanishes; round-off ~1e-16 per step, 1e-11 over 2e4 steps.
  EXPECT_LT(worst_l, 1e-11);
  EXPECT_LT(worst_p, 1e-11 * a0.m * 0.3);
  // The mean spin L/J agrees to the J wander above (1e-5 relative).
  const RigidState fa = rigid_state(a), fb = rigid_state(b);
  EXPECT_NEAR(fb.l / fb.j, fa.l / fa.j, 1e-5 * w);
}

// Elliptic start (excites the lowest, ovalisation mode) plus a translation.
// Scaled by beta with the step sqrt(beta) longer, the deformation obeys the
// same difference equation: after the same number of steps the shape relative
// to the centroid equals the unscaled run's, while the centroid went sqrt(beta)
// times farther (translation not slowed). So the lowest mode's frequency drops
// by exactly sqrt(beta), also measured from its zero crossings.
TEST(SelectiveMassScaling, LowestDeformationFrequencyDropsBySqrtBeta) {
  Model a = disk(), b = disk();
  for (Model* m : {&a, &b})
    for (Index i = 0; i < m->nodes.n_nodes(); ++i) {
      m->nodes.x[i] *= 1.0 + 1e-5;
      m->nodes.y[i] *= 1.0 - 1e-5;
    }
  ExplicitSolver ra(a, SolverSettings{});
  const Real sqrt_beta = 2.5;
  ExplicitSolver rb(b, selective(sqrt_beta * ra.dt()));
  ASSERT_NEAR(rb.dt() / ra.dt(), sqrt_beta, 1e-12);
  const Real v = 0.05;  // [m/s]
  set_rigid_velocity(a, v, 0, 0);
  set_rigid_velocity(b, v, 0, 0);
  ra.invalidate_forces();
  rb.invalidate_forces();
  // Ovalisation measure sum m (x'^2 - y'^2) about the centroid, and its sign changes.
  auto oval = [](const Model& m) {
    const RigidState s = rigid_state(m);
    Real q = 0;
    for (Index i = 0; i < m.nodes.n_nodes(); ++i)
      q += m.nodes.mass[i] *
           ((m.nodes.x[i] - s.xc) * (m.nodes.x[i] - s.xc) - (m.nodes.y[i] - s.yc) * (m.nodes.y[i] - s.yc));
    return q;
  };
  std::vector<Real> cross_a, cross_b;  // zero-crossing times [s]
  Real qa_prev = oval(a), qb_prev = oval(b);
  Real worst_shape = 0;
  for (int k = 0; k < 3000; ++k) {
    ra.step();
    rb.step();
    const Real qa = oval(a), qb = oval(b);
    if ((qa > 0) != (qa_prev > 0)) cross_a.push_back(ra.time() - ra.dt() * qa / (qa - qa_prev));
    if ((qb > 0) != (qb_prev > 0)) cross_b.push_back(rb.time() - rb.dt() * qb / (qb - qb_prev));
    qa_prev = qa;
    qb_prev = qb;
    const RigidState sa = rigid_state(a), sb = rigid_state(b);
    for (Index i = 0; i < a.nodes.n_nodes(); ++i)
      worst_shape = std::max({worst_shape, std::abs((a.nodes.x[i] - sa.xc) - (b.nodes.x[i] - sb.xc)),
                              std::abs((a.nodes.y[i] - sa.yc) - (b.nodes.y[i] - sb.yc))});
  }
  // Displacements ~4e-8 m; the rigid split's sums round at ~1e-16 of the
  // positions (4e-3 m) per step: 1e-15 m bounds 3,000 steps' drift.
  EXPECT_LT(worst_shape, 1e-15);
  const RigidState sa = rigid_state(a), sb = rigid_state(b);
  EXPECT_NEAR(sb.xc / sa.xc, sqrt_beta, 1e-9);  // same steps, sqrt(beta) longer each
  // Periods from the first and last crossings (>= 5 half periods each).
  ASSERT_GE(cross_a.size(), 6u);
  ASSERT_GE(cross_b.size(), 6u);
  const Real period_a = 2 * (cross_a.back() - cross_a.front()) / (cross_a.size() - 1);
  const Real period_b = 2 * (cross_b.back() - cross_b.front()) / (cross_b.size() - 1);
  // The crossings are linearly interpolated within a step (<< 1 % of a period
  // of ~40 steps); the ratio is exact up to that: 0.5 %.
  EXPECT_NEAR(period_b / period_a, sqrt_beta, 0.005 * sqrt_beta);
}

// The ledger books the kinetic energy with the scaled mass: for a grain that
// spins, translates and vibrates, undamped and damped, the balance error stays
// at the level of the unscaled run's (both are the O(dt^2) closure of the
// co-rotational forces).
TEST(SelectiveMassScaling, EnergyLedgerClosesWithTheScaledKineticEnergy) {
  for (Real alpha : {0.0, 2e4}) {
    Model a = disk(), b = disk();
    for (Model* m : {&a, &b})
      for (Index i = 0; i < m->nodes.n_nodes(); ++i) m->nodes.x[i] *= 1.0 + 2e-5;
    SolverSettings plain;
    plain.damping_alpha = alpha;
    plain.energy_check_interval = 50;
    ExplicitSolver ra(a, plain);
    SolverSettings ss = selective(2 * ra.dt());
    ss.damping_alpha = alpha;
    ss.energy_check_interval = 50;
    ExplicitSolver rb(b, ss);
    set_rigid_velocity(a, 0.2, 0.1, 500);
    set_rigid_velocity(b, 0.2, 0.1, 500);
    ra.invalidate_forces();
    rb.invalidate_forces();
    Real worst_a = 0, worst_b = 0;
    for (int k = 0; k < 4000; ++k) {
      ra.step();
      rb.step();
      if (k % 50 == 0) {
        ra.update_energy();
        rb.update_energy();
        worst_a = std::max(worst_a, ra.energy().balance_error());
        worst_b = std::max(worst_b, rb.energy().balance_error());
      }
    }
    // The vibration (strain energy ~4e-3 J) is ~1e-2 of the total (spin
    // ~0.3 J); a ledger that booked the scaled modes' kinetic energy with the
    // physical mass would be off by (beta - 1) x the vibration's kinetic
    // share, ~4e-2. The closure is the O(dt^2) level of the co-rotational
    // forces: measured 7e-7 unscaled and 2.9e-6 selective at a step 2x as
    // long (4x, as O(dt^2) says). Bound: beta = 4 x 1.5 x the unscaled run's.
    EXPECT_LT(worst_b, 6 * worst_a) << "alpha " << alpha;
    EXPECT_LT(worst_b, 1e-5);
    EXPECT_LT(worst_a, 2e-6);
    std::printf("ledger alpha %g: balance unscaled %.2e, selective %.2e\n", alpha, worst_a, worst_b);
  }
}

// Two grains colliding head-on (contact on) with the step doubled: the
// contact's stable-step bound uses the nodes' effective masses, so the target
// is reached; pairwise equal and opposite penalty forces keep the total
// momentum (selective scaling changes no body's total force); the collision
// stays elastic and the ledger (penalty energy and scaled kinetic energy in
// it) closes.
TEST(SelectiveMassScaling, HeadOnImpactKeepsMomentumAndReachesTheTarget) {
  Model m;
  m.materials = {LinearElastic{210e9, 0.294, 7850.0}};
  const Real R = round_outer_radius(grain_area, 16), gap = 2e-7, v = 2 * 0.01778;
  for (int k = 0; k < 2; ++k) {
    const Index b = add_grain(m, mesh_round(grain_area, 1), (k == 0 ? -1 : 1) * (R + gap / 2), 0, 0,
                              ElementKind::quad4_1pt, 0, 0, "round");
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) m.nodes.vx[i] = k == 0 ? v : 0;
  }
  Model probe_model = m;
  ExplicitSolver probe(probe_model, SolverSettings{}, ContactSettings{});
  ExplicitSolver s(m, selective(2 * probe.dt()), ContactSettings{});
  EXPECT_NEAR(s.dt() / (2 * probe.dt()), 1.0, 1e-12);
  Real px0 = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) px0 += m.nodes.mass[i] * m.nodes.vx[i];
  Real worst = 0;
  Step first = -1, last = -1;
  for (Step n = 0; n < 20000; ++n) {
    s.step();
    Real px = 0, py = 0;
    for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
      px += m.nodes.mass[i] * m.nodes.vx[i];
      py += m.nodes.mass[i] * m.nodes.vy[i];
    }
    worst = std::max({worst, std::abs(px - px0) / px0, std::abs(py) / px0});
    if (s.contact()->stats().active_contacts > 0) {
      if (first < 0) first = n;
      last = n;
    }
    if (first >= 0 && n - last > (last - first) + 100) break;
  }
  ASSERT_GE(first, 0) << "the grains never touched";
  // 1e-10: round-off over ~1e3 steps (as tests/verification/test_impact.cpp).
  EXPECT_LT(worst, 1e-10);
  Real v0x, v0y, v1x, v1y;
  s.body_mean_velocity(0, v0x, v0y);
  s.body_mean_velocity(1, v1x, v1y);
  const Real e = (v1x - v0x) / v;
  // Elastic grains: nothing dissipates; at beta = 4 the slowed vibration
  // takes a larger share (measured 0.94 in granfem-bench accuracy); e > 1
  // would be energy created.
  EXPECT_GT(e, 0.85);
  EXPECT_LE(e, 1.0 + 1e-6);
  s.update_energy();
  // The penalty spring's O(dt^2) work mismatch, as in test_impact (bound 1e-3
  // there at the natural step, measured 2.7e-4; the step here is 2x, so 4x:
  // measured 9.6e-4).
  EXPECT_LT(s.energy().balance_error(), 4e-3);
  std::printf("selective impact: dt %.3e s, e %.4f, momentum %.2e, balance %.2e\n", s.dt(), e, worst,
              s.energy().balance_error());
}

// Determinism (docs/CONVENTIONS.md, Deterministic assembly): the per-body split runs bodies in parallel with
// serial sums inside each body, so two runs at 2 threads agree bit for bit.
TEST(SelectiveMassScaling, TwoRunsAtTwoThreadsAgreeBitwise) {
  auto run = [] {
    Model m;
    m.materials = {LinearElastic{210e9, 0.294, 7850.0}};
    const Real R = round_outer_radius(grain_area, 16);
    for (int k = 0; k < 4; ++k) {
      const Index b = add_grain(m, mesh_round(grain_area, 1), k * (2 * R + 1e-7), 0.3 * R * (k % 2), 0,
                                ElementKind::quad4_1pt, 0, 0, "round");
      for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) m.nodes.vx[i] = k == 0 ? 0.5 : -0.1 * k;
    }
    SolverSettings ss = selective(1.5e-7);
    ss.threads = 2;
    ExplicitSolver s(m, ss, ContactSettings{});
    s.set_threads(2);
    s.run(200);  // grain 0 meets grain 1 within a few steps (1e-7 m clearance at 0.6 m/s)
    return m.nodes.x;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace granfem
