// The friction terms of the energy ledger when the normal force changes under
// a held tangential force: two of the paper's diamond grains (60 degrees,
// 0.07 in^2, the scene builder's 9-quad mesh) closing face on face at 1 m/s
// with mu = 1. The faces ring normally while their nodes stick and slip, so
// the cap mu f_n falls under held forces at many nodes every step, and every
// contact opens with a spring still loaded. Booking only the cap's plastic
// slip lost the energy both release (the stability battery's
// shape_edge_on_edge, diamond, v = 1 m/s, mu = 1 stopped on the balance
// alarm in its contact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/scene/grain_shapes.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using contact_test::grain_area;
using contact_test::steel_model;

constexpr Real pi = 3.14159265358979323846;

struct DiamondPair {
  Model m;
  Index a = 0, b = 0;
};

// Diamond A on the left and B on the right, the face from vertex (p, 0) to
// (0, q) of each turned towards the other, its midpoints level, a gap of
// 1 um, closing at v [m/s].
DiamondPair face_on_face(Real v) {
  DiamondPair d{steel_model()};
  const Real alpha = pi / 3;
  const GrainMesh mesh = mesh_diamond(grain_area, alpha, 1, false);
  const Real s = std::sqrt(grain_area / std::sin(alpha));
  const Real p = s * std::cos(alpha / 2), q = s * std::sin(alpha / 2);
  const Real normal = std::atan2(p, q);  // the face's outward normal (q, p)/s, local frame
  const Real ta = -normal, tb = pi - normal;
  // The face's midpoint (p/2, q/2) after each rotation; the face lies p q / s
  // from the centre along its normal.
  const auto mid_y = [&](Real t) { return std::sin(t) * p / 2 + std::cos(t) * q / 2; };
  const Real h = p * q / s, gap = 1e-6;
  d.a = add_grain(d.m, mesh, 0, 0, ta, ElementKind::quad4_1pt, 0, 0, "diamond");
  d.b = add_grain(d.m, mesh, 2 * h + gap, mid_y(ta) - mid_y(tb), tb, ElementKind::quad4_1pt, 0, 0, "diamond");
  for (Index body : {d.a, d.b})
    for (Index i = d.m.bodies[body].node_begin; i < d.m.bodies[body].node_end; ++i)
      d.m.nodes.vx[i] = body == d.a ? v / 2 : -v / 2;
  return d;
}

TEST(FrictionLedger, DiamondFacesClosingWithFrictionBalance) {
  const Real v = 1.0, mu = 1.0;
  DiamondPair d = face_on_face(v);
  SolverSettings ss;
  ss.threads = 1;
  ContactSettings cs;
  cs.friction.push_back({0, 0, {mu, mu, 0}});
  ExplicitSolver solver(d.m, ss, cs);
  // The approach (1 um at 1 m/s) and a contact of ~5 us, then 40 us apart.
  bool touched = false;
  Index last_active = 0;
  while (solver.time() < 6e-5) {
    ASSERT_NO_THROW(solver.step()) << "stopped at step " << solver.step_count();
    if (solver.contact()->stats().active_contacts > 0) {
      touched = true;
      last_active = solver.step_count();
    }
  }
  solver.update_energy();
  const EnergyLedger& e = solver.energy();
  Real vax, vay, vbx, vby;
  solver.body_mean_velocity(d.a, vax, vay);
  solver.body_mean_velocity(d.b, vbx, vby);
  std::printf(
      "diamond faces, mu = 1: balance error %.3e, friction %.3e J/m of %.3e, rebound %.3f, last contact step %d\n",
      e.balance_error(), e.friction_dissipated, e.max_energy_seen, (vbx - vax) / v, int(last_active));
  ASSERT_TRUE(touched);
  EXPECT_EQ(solver.contact()->stats().active_contacts, 0) << "still in contact: the case must end apart";
  EXPECT_GT(vbx - vax, 0) << "the grains must rebound";
  EXPECT_GT(e.friction_dissipated, 0);
  // Measured 1.34e-3 (with the cap-only friction ledger: 3.9e-2); the bound
  // leaves 20 % for other compilers' round-off in a contact of ~25 steps.
  EXPECT_LT(e.balance_error(), 1.6e-3);
}

}  // namespace
}  // namespace granfem
