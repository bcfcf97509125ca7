// Restitution as an input (solver/time/restitution_calibration.hpp): the
// damping ratio found for a target e gives that e in the binary impact of the
// paper's 64-quad steel disk, grain-wall and grain-grain, within 0.005, where
// the explicit contact dashpot can reach it (grain-wall 0.7, 0.9, 0.99;
// grain-grain 0.9, 0.99); below that the calibration says it is not reached.
// e falls with the damping ratio.
#include <gtest/gtest.h>

#include <cstdio>

#include "solver/mesh/grain_mesh.hpp"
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

TEST(RestitutionCalibration, DampingRatioHitsTheTargetWhereTheExplicitDashpotReachesIt) {
  for (const bool wall : {true, false}) {
    const ImpactSpec spec = paper_grain(wall, 1.0);
    const char* kind = wall ? "grain-wall" : "grain-grain";
    std::printf("%s: undamped e = %.5f\n", kind, measured_restitution(spec, 0));
    for (const Real target : {0.5, 0.7, 0.9, 0.99}) {
      const RestitutionCalibration c = calibrate_damping_ratio(spec, target, 1e-3);
      std::printf("%s: target %.3f -> zeta %.6f, e %.5f (%d impacts, %s)\n", kind, target, c.damping_ratio, c.e,
                  c.impacts, c.reached ? "reached" : "NOT reached");
      // The per-node dashpot is explicit: stable up to zeta ~ 4 grain-wall
      // (e = 0.548) and ~ 1-2 grain-grain (e = 0.87 at 1), so e = 0.5 (both)
      // and 0.7 (grain-grain) are out of its reach: reported, not faked.
      const bool reachable = wall ? target >= 0.7 : target >= 0.9;
      EXPECT_EQ(c.reached, reachable) << kind << " target " << target;
      if (!reachable) {
        EXPECT_GT(c.e, target + 0.005) << kind;  // the nearest it gets, above the target
        continue;
      }
      // 0.005: the required accuracy (the bisection stops at 1e-3); checked
      // on a fresh impact at the calibrated ratio.
      EXPECT_NEAR(measured_restitution(spec, c.damping_ratio), target, 0.005) << kind << " target " << target;
    }
  }
}

TEST(RestitutionCalibration, RestitutionFallsWithTheDampingRatio) {
  const ImpactSpec spec = paper_grain(true, 1.0);
  Real prev = 2;
  // Up to 4: the explicit dashpot is stable there (at 8 it is not, e > 1).
  for (const Real z : {0.0, 0.05, 0.1, 0.2, 0.4, 1.0, 2.0, 4.0}) {
    const Real e = measured_restitution(spec, z);
    std::printf("zeta %.2f: e = %.5f\n", z, e);
    EXPECT_LT(e, prev) << "zeta " << z;
    prev = e;
  }
}

}  // namespace
}  // namespace granfem
