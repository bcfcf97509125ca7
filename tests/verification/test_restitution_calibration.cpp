// Restitution as an input (solver/time/restitution_calibration.hpp): the
// damping ratio found for a target e gives that e in the binary impact of the
// paper's 64-quad steel disk, grain-wall and grain-grain, within 0.005, for
// e = 0.5, 0.7, 0.9, 0.99 (the body dashpot, contact_settings.hpp); the
// ledger closes in a damped impact at e = 0.5; e falls with the damping
// ratio; and the node dashpot's limit is its explicit stability bound, not
// the contact law (stable at half the step where it is not at 0.9).
#include <gtest/gtest.h>

#include <cstdio>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/time/restitution_calibration.hpp"

namespace granfem {
namespace {

ImpactSpec paper_grain(bool against_wall, Real speed) {
  ImpactSpec s;
  s.mesh = mesh_round(4.516e-5);  // 0.07 in^2
  s.material = LinearElastic{210e9, 0.294, 7850.0};
  s.against_wall = against_wall;
  s.speed = speed;
  return s;
}

TEST(RestitutionCalibration, BodyDashpotHitsTheTargetFromHalfToNearlyOne) {
  for (const bool wall : {true, false}) {
    const ImpactSpec spec = paper_grain(wall, 1.0);
    const char* kind = wall ? "grain-wall" : "grain-grain";
    for (const Real target : {0.5, 0.7, 0.9, 0.99}) {
      const RestitutionCalibration c = calibrate_damping_ratio(spec, target, 1e-3);
      std::printf("%s: target %.3f -> zeta %.6f, e %.5f (%d impacts, %s)\n", kind, target, c.damping_ratio, c.e,
                  c.impacts, c.reached ? "reached" : "NOT reached");
      EXPECT_TRUE(c.reached) << kind << " target " << target;
      // 0.005: the required accuracy (the bisection stops at 1e-3); checked
      // on a fresh impact at the calibrated ratio.
      EXPECT_NEAR(measured_restitution(spec, c.damping_ratio), target, 0.005) << kind << " target " << target;
    }
  }
}

// Polygons meet face-on (ImpactSpec::face_on): the paper's 60-degree
// diamonds as meshed meet corner on corner along their long axis and glance
// off each other, so the head-on e of their centres says nothing of the
// contact law; face-on the undamped impact restitutes as a disk's does, less
// what the coarse 9-quad mesh keeps ringing, and a target is reached.
TEST(RestitutionCalibration, PolygonsMeetFaceOn) {
  ImpactSpec spec = paper_grain(false, 1.0);
  spec.mesh = mesh_diamond(4.516e-5, 3.141592653589793 / 3, 1, false);
  const Real corner = measured_restitution(spec, 0);
  spec.face_on = true;
  const Real face = measured_restitution(spec, 0);
  const RestitutionCalibration c = calibrate_damping_ratio(spec, 0.8, 1e-3);
  std::printf(
      "diamond - diamond, undamped: corner on corner e %.4f, face on face %.4f; target 0.8 -> zeta %.4f, e %.5f\n",
      corner, face, c.damping_ratio, c.e);
  // Measured 0.13 (corner) and 0.91 (face): the glance loses most of the
  // approach velocity; face-on, the ringing of the coarse mesh keeps 17 %
  // of the energy (the 64-quad disk: 2 %).
  EXPECT_LT(corner, 0.5);
  EXPECT_GT(face, 0.85);
  EXPECT_TRUE(c.reached);
  EXPECT_NEAR(measured_restitution(spec, c.damping_ratio), 0.8, 0.005);
}

// The calibration runs the scene's grain model (solver.fidelity): modal
// (K = 8) and rigid grains reach the targets too, with ratios of their own
// (a reduced grain's boundary node has the grain's inertia behind it).
TEST(RestitutionCalibration, ReducedGrainModelsHitTheTarget) {
  for (const GrainModelKind model : {GrainModelKind::modal, GrainModelKind::rigid})
    for (const bool wall : {true, false}) {
      ImpactSpec spec = paper_grain(wall, 1.0);
      spec.solver.fidelity.grains = {model, 8};
      for (const Real target : {0.5, 0.9}) {
        const RestitutionCalibration c = calibrate_damping_ratio(spec, target, 1e-3);
        std::printf("%s %s: target %.3f -> zeta %.6f, e %.5f (undamped %.5f, %d impacts, %s)\n",
                    grain_model_name(model), wall ? "grain-wall" : "grain-grain", target, c.damping_ratio, c.e,
                    c.e_undamped, c.impacts, c.reached ? "reached" : "NOT reached");
        EXPECT_TRUE(c.reached);
        EXPECT_NEAR(measured_restitution(spec, c.damping_ratio), target, 0.005);  // as for fem
      }
    }
}

TEST(RestitutionCalibration, LedgerClosesInADampedImpactAtHalf) {
  for (const bool wall : {true, false}) {
    ImpactSpec spec = paper_grain(wall, 1.0);
    const RestitutionCalibration c = calibrate_damping_ratio(spec, 0.5, 1e-3);
    const ImpactOutcome o = impact_outcome(spec, c.damping_ratio);
    spec.solver.dt_safety = 0.45;
    const ImpactOutcome half = impact_outcome(spec, c.damping_ratio);
    std::printf(
        "%s e = 0.5: zeta %.4f, e %.5f, balance %.2e (%.2e at half the step), damping dissipated %.4f of the "
        "kinetic energy, %lld contact steps\n",
        wall ? "grain-wall" : "grain-grain", c.damping_ratio, o.e, o.balance_error, half.balance_error, o.damping_share,
        static_cast<long long>(o.contact_steps));
    // The dashpot carries most of the loss 1 - e^2 = 0.75 (the rest stays
    // in the grains' vibration): measured 0.70 grain-wall, 0.57 grain-grain.
    EXPECT_GT(o.damping_share, 0.5);
    // Booked at v^{n-1/2} alone (the node dashpot's form) the balance was
    // 6.1e-2 grain-wall and 0.65 grain-grain here; in halves
    // (body_dashpot.hpp) 9.1e-6 and 8.0e-3. What is left between grains is
    // the contact onsets' discretisation error (the dashpot's force at
    // first touch bounces boundary nodes, each re-touch costs up to
    // k (v dt)^2 / 8): it falls tenfold at half the step (7.4e-4).
    // The node dashpot's own at e = 0.87 in this impact is 1.9e-2.
    EXPECT_LE(o.balance_error, wall ? 1e-4 : 1e-2);
    EXPECT_LE(half.balance_error, wall ? 1e-4 : 1e-3);
  }
}

TEST(RestitutionCalibration, RestitutionFallsWithTheDampingRatio) {
  for (const DashpotVelocity d : {DashpotVelocity::node, DashpotVelocity::body}) {
    ImpactSpec spec = paper_grain(true, 1.0);
    spec.dashpot = d;
    Real prev = 2;
    // The node dashpot up to 4: it is stable there (at 8 it is not).
    for (const Real z : {0.0, 0.05, 0.1, 0.2, 0.4, 1.0, 2.0, 4.0}) {
      const Real e = measured_restitution(spec, z);
      std::printf("%s dashpot zeta %.2f: e = %.5f\n", d == DashpotVelocity::node ? "node" : "body", z, e);
      EXPECT_LT(e, prev) << "zeta " << z;
      prev = e;
    }
  }
}

// The node dashpot's end of range is its explicit stability bound
// (omega dt)^2 + 2 c dt / m <= 4 (contact_settings.hpp): at zeta = 8 it blows
// up at 0.9 of the stable step (e > 1) and is stable at half that step,
// where zeta = 16 blows up again (c dt / m doubles with zeta and halves with
// dt). The body dashpot at zeta = 8 and 16 stays stable at 0.9.
TEST(RestitutionCalibration, NodeDashpotLimitIsItsExplicitStabilityBound) {
  ImpactSpec spec = paper_grain(true, 1.0);
  spec.dashpot = DashpotVelocity::node;
  const Real e8 = measured_restitution(spec, 8);
  spec.solver.dt_safety = 0.45;
  const Real e8_half = measured_restitution(spec, 8), e16_half = measured_restitution(spec, 16);
  spec.dashpot = DashpotVelocity::body;
  spec.solver.dt_safety = 0.9;
  const Real b8 = measured_restitution(spec, 8), b16 = measured_restitution(spec, 16);
  std::printf(
      "node dashpot: e(8) = %.4f at 0.9, %.4f at 0.45, e(16) = %.4f at 0.45; body dashpot at 0.9: e(8) = "
      "%.4f, e(16) = %.4f\n",
      e8, e8_half, e16_half, b8, b16);
  EXPECT_GT(e8, 1.0);        // measured 1.82: energy from nowhere
  EXPECT_LT(e8_half, 0.5);   // 0.478
  EXPECT_GT(e16_half, 1.0);  // 2.13
  EXPECT_LT(b8, 0.5);
  EXPECT_LT(b16, b8);
}

}  // namespace
}  // namespace granfem
