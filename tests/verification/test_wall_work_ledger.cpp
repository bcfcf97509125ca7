// A rough wall that starts moving under a grain at rest: every joule of the
// wall's work must be found in the ledger's terms. This is what stopped the
// paper's Couette validation (configs/paper/fig11_couette.json) at
// t = 0.018 s: the top wall's first asperity met a grain at rest and the
// balance error read 0.117 while every energy of the cell was below 2e-7 J/m.
//
// Two parts were found, both tested here:
//  - The walls' work was booked a half step ahead: the contact call at state
//    n adds F^n . v dt, the work of the step n -> n+1, while the ledger at n
//    holds the energies of state n. While a wall pushes a grain that has not
//    yet moved, the gap grows as (1/2) F^n . v dt, which is most of the
//    energy booked (measured: 9.5e-7 J/m of 2.5e-6 J/m at the paper's wall
//    speed). The ledger now counts only the first half of the step's work
//    (ExplicitSolver: wall_work_step, like the prescribed nodes' reaction
//    tail).
//  - What remains is the contact onset's own discretisation error: the
//    penalty force switches on between two steps, which costs up to
//    k (v dt)^2 / 8 for a node met at a constant closing speed v (k the
//    penalty, about 2.5e10 N/m per m: 5.8e-9 J/m at 0.7 in/s). Against the
//    energies of a cell that has just started from rest that is still several
//    percent, against the flow's energy scale it is nothing: the balance alarm
//    judges the imbalance against the larger of the largest energy seen and
//    (1/2) M U^2, so the alarm no longer stops such a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/errors.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

constexpr Real kPi = 3.14159265358979323846;

struct WallRun {
  Real worst_imbalance = 0;  // largest |imbalance| over the run, every 10 steps [J/m]
  Real end_imbalance = 0;    // at the end, after the grain was carried off [J/m]
  Real work = 0;             // the wall's work at the end [J/m]
  Real friction = 0;         // friction dissipated at the end [J/m]
  Real onset_bound = 0;      // k_max (U dt)^2 / 8 [J/m]
  bool stopped = false;      // an alarm stopped the run
};

// A round grain at rest on the line of a rough bottom wall (asperity radius
// = the grain's equal-area radius), an asperity 20 um from touching it; the
// wall moves at U along x from t = 0, with the default balance alarm on.
WallRun rough_wall_meets_grain(Real mu, Real U) {
  Model m = steel_model();
  const Real r = std::sqrt(grain_area / kPi);
  const Real R = round_outer_radius(grain_area, 16);
  const Real cy = R + 1e-7;
  add_disk(m, 0.0, cy, 0.0, 0.0);
  RigidWall bottom = floor_wall(U);
  bottom.asperity_radius = r;
  bottom.asperity_s = {std::sqrt((r + R) * (r + R) - cy * cy) + 2e-5};  // tangent (-1, 0): x = -s
  m.walls = {bottom};
  SolverSettings ss;
  ss.threads = 1;
  ContactSettings cs;
  if (mu > 0) cs.friction.push_back({0, bottom.group, {mu, mu, 0}});
  ExplicitSolver solver(m, ss, cs);
  WallRun out;
  Real k_max = 0;
  for (Real k : extract_boundary(m, cs.penalty_scale).seg_stiffness) k_max = std::max(k_max, k);
  out.onset_bound = k_max * (U * solver.dt()) * (U * solver.dt()) / 8;
  // Until the wall has moved 0.2 mm: the asperity meets the grain (after
  // 20 um) and carries it off.
  const Step steps = static_cast<Step>(2e-4 / U / solver.dt());
  try {
    for (Step n = 0; n < steps; ++n) {
      solver.step();
      if (n % 10 == 0) {
        solver.update_energy();
        out.worst_imbalance = std::max(out.worst_imbalance, std::abs(solver.energy().imbalance()));
      }
    }
  } catch (const Error& e) {
    std::printf("stopped: %s\n", e.what());
    out.stopped = true;
  }
  solver.update_energy();
  out.end_imbalance = std::abs(solver.energy().imbalance());
  out.work = solver.energy().external_work;
  out.friction = solver.energy().friction_dissipated;
  return out;
}

// At the paper's wall speed, 0.7 in/s, frictionless and at the Couette
// cell's mu = 0.35. Measured (worst |imbalance|, end |imbalance| / work):
//   before the half-step fix: 9.5e-7 J/m (87 x the onset bound), and 1.1e-6;
//   after it, mu = 0:    6.7e-9 J/m (0.61 x the bound), end 1.2e-5 of the work;
//   after it, mu = 0.35: 6.4e-8 J/m (5.8 x; the elastic-slip spring's onset
//                        comes on top), end 1.1e-4 of the work.
// Tolerances: the worst within 1 x (frictionless: the bound itself) and 8 x
// (friction, 40 % above the measured value) the onset bound, 11 x below what
// the half-step gap gave; at the end within 3e-4 of the work (the
// oblique-impact tests' friction scale).
TEST(WallWorkLedger, RoughWallStartingUnderAGrainAtRestBooksItsWork) {
  const Real U = 0.7 * 0.0254;
  for (const Real mu : {0.0, 0.35}) {
    const WallRun r = rough_wall_meets_grain(mu, U);
    std::printf(
        "mu %.2f: work %.4e J/m, friction %.3e J/m, worst |imbalance| %.3e J/m (%.2f x the onset bound "
        "%.3e), at the end %.3e of the work\n",
        mu, r.work, r.friction, r.worst_imbalance, r.worst_imbalance / r.onset_bound, r.onset_bound,
        r.end_imbalance / r.work);
    EXPECT_FALSE(r.stopped) << "mu " << mu;
    // Validity: the wall met the grain and carried it off (its work is the
    // grain's kinetic energy at U, (1/2) 0.354 kg/m U^2 = 5.6e-5 J/m, or more).
    ASSERT_GT(r.work, 5e-5) << "mu " << mu;
    if (mu > 0) {
      EXPECT_GT(r.friction, 0);
    }
    EXPECT_LT(r.worst_imbalance, (mu > 0 ? 8 : 1) * r.onset_bound) << "mu " << mu;
    EXPECT_LT(r.end_imbalance, 3e-4 * r.work) << "mu " << mu;
  }
}

// A fast wall (1 m/s) meeting the grain: the first onset step's error is
// most of all the energy booked so far (measured: balance error 0.76 at that
// step), which must not stop the run, while the imbalance stays within the
// onset bound and the ledger closes after the impact. Measured: worst
// 1.77e-5 J/m = 0.51 x the bound, 5.1e-6 of the work at the end.
TEST(WallWorkLedger, ContactOnsetDoesNotTripTheAlarm) {
  const WallRun r = rough_wall_meets_grain(0.0, 1.0);
  std::printf("U = 1 m/s: worst |imbalance| %.3e J/m (%.2f x the onset bound), at the end %.3e of the work\n",
              r.worst_imbalance, r.worst_imbalance / r.onset_bound, r.end_imbalance / r.work);
  EXPECT_FALSE(r.stopped);
  EXPECT_LT(r.worst_imbalance, r.onset_bound);
  EXPECT_LT(r.end_imbalance, 3e-4 * r.work);
}

}  // namespace
}  // namespace granfem
