// 2D Hertz line contact: an elastic steel cylinder segment (radius R) pressed
// slowly onto a rigid flat, brought to static equilibrium by mass-proportional
// damping, against the classical plane-strain solution (Johnson, Contact
// Mechanics, 1985, ch. 4.2-4.3):
//   half-width a = sqrt(4 F R / (pi E*)),  peak pressure p0 = 2 F / (pi a),
//   E* = E / (1 - nu^2);  p(x) = p0 sqrt(1 - x^2/a^2);
// subsurface stresses on the axis (Johnson eq. 4.49, McEwen 1949):
//   sigma_x = -p0 [ (a^2 + 2 z^2) / (a sqrt(a^2 + z^2)) - 2 z / a ],
//   sigma_z = -p0 a / sqrt(a^2 + z^2),  sigma_y = nu (sigma_x + sigma_z),
// whose von Mises maximum for nu = 0.3 is 0.557 p0 at z = 0.70 a.
//
// Mesh: a steel grain's Hertz half-width is far below its elements, so this
// test builds a dedicated, locally refined mesh: the lower part of the
// cylinder (|x| <= W, up to height H) with a uniform fine zone of spacing h
// around the contact (the half-width spans >= 10 elements on the finest mesh,
// checked) graded geometrically outwards. The load is large (a = 0.02 R) so
// the fine zone stays small; strains ~ a / (2R) = 1 % stay in the linear
// range of the co-rotational elements.
//
// The contact force distribution is read from the contact system itself
// (nodal contact forces at equilibrium): a from the second moment of the
// pressure, a^2 = 4 sum(f x^2) / sum(f) (exact for the semi-ellipse), p0 from
// the centre node's force over its tributary length.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/contact/contact_system.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/support/hertz_reference.hpp"
#include "tests/support/hertz_segment.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

constexpr Real R = 0.01;             // cylinder radius [m]
constexpr Real E = 210e9;            // [Pa]
constexpr Real nu = 0.3;             // Johnson's tabulated case
constexpr Real a_design = 0.02 * R;  // half-width the load is designed for [m]

// Von Mises on the axis per p0 (Johnson eq. 4.49) and its maximum over
// depth ([out] depth / a), in steps of 1e-5 a.
Real axis_von_mises_max(Real& depth) { return hertz::axis_von_mises_max(nu, 1e-5, 300000, depth); }

struct HertzResult {
  Real h;                   // fine spacing [m]
  Real force;               // contact force [N/m]
  Real a_fe, a_hertz;       // [m]
  Real p0_fe, p0_hertz;     // [Pa]
  Real vm_fe, vm_depth_fe;  // largest element von Mises [Pa] and its depth [m]
  Real ke_over_ie;          // kinetic / internal energy at the end [-]
  Real steps;
};

HertzResult run_hertz(Real h) {
  // Block size 30 a_design (hertz_segment.hpp): the traction-free sides
  // perturb the half-space field by O(a / W) (measured: von Mises peak +6 % at
  // W = 0.3 R, +3 % at 0.6 R).
  hertz::Segment seg = hertz::cylinder_segment(R, nu, a_design, h, ElementKind::quad4_1pt);
  Model& m = seg.model;
  const Index nx = seg.nx;

  // Wall travel that gives a ~ a_design (calibrated once; the checks use the
  // measured force, so only the fine zone's coverage depends on it).
  const Real travel = 1.3e-5;
  const Real t_ramp = 3e-6, t_hold = 3e-6;  // [s]; the block's first period is ~2e-6 s
  SolverSettings ss;
  ss.damping_alpha = 3e6;  // ~0.5 of critical for the block's first mode (omega ~ 3e6 1/s)
  ss.energy_alarm = 0;     // the ledger is not under test here
  ContactSettings cs;
  // Penalty 10x the element stiffness: the penalty layer's compliance is that
  // of a 0.1 h thick layer of steel, ~1 % of the surface displacement over the
  // contact (a >= 10 h); it costs a smaller stable step, which is fine here.
  cs.penalty_scale = 10;
  cs.damping_ratio = 0.3;  // damps the contact-zone modes that alpha barely reaches
  ExplicitSolver solver(m, ss, cs);
  const Step n_ramp = static_cast<Step>(t_ramp / solver.dt());
  const Step n_hold = static_cast<Step>(t_hold / solver.dt());
  m.walls[0].vy = travel / (n_ramp * solver.dt());
  for (Step n = 0; n < n_ramp; ++n) solver.step();
  m.walls[0].vy = 0;
  for (Step n = 0; n < n_hold; ++n) solver.step();

  HertzResult r{};
  r.h = h;
  r.steps = static_cast<Real>(n_ramp + n_hold);
  solver.update_energy();
  r.ke_over_ie = solver.energy().kinetic / solver.energy().internal;

  // Nodal contact forces at equilibrium from a fresh, undamped contact system.
  Model probe = m;
  std::fill(probe.nodes.fx.begin(), probe.nodes.fx.end(), 0.0);
  std::fill(probe.nodes.fy.begin(), probe.nodes.fy.end(), 0.0);
  ContactSettings cs_probe = cs;
  cs_probe.damping_ratio = 0;
  ContactSystem probe_contact(probe, cs_probe);
  Real e0 = 0, e1 = 0, e2 = 0, e3 = 0;
  probe_contact.add_forces(probe, solver.dt(), e0, e1, e2, e3);
  Real f_sum = 0, fx2 = 0;
  for (Index i = 0; i < nx; ++i) {  // bottom row j = 0
    const Real f = probe.nodes.fy[i];
    const Real x = probe.nodes.x[i];
    f_sum += f;
    fx2 += f * x * x;
  }
  const Index centre = nx / 2;
  EXPECT_EQ(m.nodes.x0[centre], 0.0);
  r.force = f_sum;
  r.a_fe = 2 * std::sqrt(fx2 / f_sum);
  r.p0_fe = probe.nodes.fy[centre] / (0.5 * (m.nodes.x0[centre + 1] - m.nodes.x0[centre - 1]));
  const Real estar = E / (1 - nu * nu);
  r.a_hertz = std::sqrt(4 * f_sum * R / (pi * estar));
  r.p0_hertz = 2 * f_sum / (pi * r.a_hertz);

  // Largest element von Mises and its depth below the contact centre.
  std::vector<Real> vm;
  solver.von_mises(vm);
  const Real y_contact = m.nodes.y[centre];
  Index best = 0;
  for (Index e = 0; e < static_cast<Index>(vm.size()); ++e)
    if (vm[e] > vm[best]) best = e;
  Real cy = 0, cx = 0;
  for (int k = 0; k < 4; ++k) {
    cx += 0.25 * m.nodes.x[m.blocks[0].conn[4 * best + k]];
    cy += 0.25 * m.nodes.y[m.blocks[0].conn[4 * best + k]];
  }
  r.vm_fe = vm[best];
  r.vm_depth_fe = cy - y_contact;
  EXPECT_LT(std::abs(cx), r.a_hertz) << "the largest von Mises is not under the contact";
  std::printf(
      "hertz h = %.3e m: %zu elements, %.0f steps, F = %.4e N/m, a_FE/a = %.4f, p0_FE/p0 = %.4f, "
      "a/h = %.1f, vm_max = %.4f p0 at %.4f a (x = %.2f a), KE/IE = %.1e, max penetration %.2e m\n",
      h, vm.size(), r.steps, f_sum, r.a_fe / r.a_hertz, r.p0_fe / r.p0_hertz, r.a_hertz / h, r.vm_fe / r.p0_hertz,
      r.vm_depth_fe / r.a_hertz, cx / r.a_hertz, r.ke_over_ie, solver.contact()->stats().max_penetration);
  return r;
}

TEST(Hertz2D, ClosedFormVonMisesMaximumIsJohnsons) {
  // Self-check of the closed form used below: 0.557 p0 at 0.70 a for nu = 0.3
  // (Johnson fig. 4.6), to the 3 digits quoted.
  Real depth = 0;
  const Real vm = axis_von_mises_max(depth);
  EXPECT_NEAR(vm, 0.557, 0.0015);
  EXPECT_NEAR(depth, 0.70, 0.01);
}

TEST(Hertz2D, HalfWidthPeakPressureAndSubsurfaceStressConverge) {
  const HertzResult coarse = run_hertz(a_design / 4);
  const HertzResult fine = run_hertz(a_design / 8);
  for (const HertzResult* r : {&coarse, &fine}) {
    // Validity: static (kinetic energy negligible) and inside the fine zone.
    ASSERT_LT(r->ke_over_ie, 1e-3);
    ASSERT_LT(r->a_hertz, 1.6 * a_design);
  }
  // The finest mesh resolves the half-width by >= 10 elements.
  ASSERT_GE(fine.a_hertz / fine.h, 10.0);

  const Real ea_c = std::abs(coarse.a_fe / coarse.a_hertz - 1), ea_f = std::abs(fine.a_fe / fine.a_hertz - 1);
  const Real ep_c = std::abs(coarse.p0_fe / coarse.p0_hertz - 1), ep_f = std::abs(fine.p0_fe / fine.p0_hertz - 1);
  // 5 % at the finest mesh, and the error shrinks under refinement.
  EXPECT_LT(ea_f, 0.05);
  EXPECT_LT(ep_f, 0.05);
  EXPECT_LT(ea_f, ea_c);
  EXPECT_LT(ep_f, ep_c);

  // Subsurface von Mises maximum against the closed form, 10 %:
  // the one-point elements give element-centre values, so the depth carries
  // up to h/2 = 0.04 a of location error on the finest mesh.
  Real depth = 0;
  const Real vm_cf = axis_von_mises_max(depth);
  EXPECT_NEAR(fine.vm_fe / (vm_cf * fine.p0_hertz), 1.0, 0.10);
  EXPECT_NEAR(fine.vm_depth_fe / (depth * fine.a_hertz), 1.0, 0.10);
}

}  // namespace
}  // namespace granfem
