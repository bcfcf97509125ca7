// A sharp grain corner above a rough wall's passing asperity: the mechanism
// that stopped the paper's mixed-shape scene (configs/paper/fig3b_mixed.json
// at t = 0.258 s all-active, 0.46 s with quiescent grains): a triangle at
// rest, its 60 degree corner pointing down 2 mm above the asperity tops of
// the moving bottom wall, touched by nothing, blew up in about 250 steps
// (body 15's corner node at 4e3 m/s, forces of 4e7 N/m on its neighbours).
// The asperity-to-chord contact signed the centre's distance to a clamped
// closest point (a vertex) by the side of that chord's line; at an acute
// vertex the centres closest to the vertex reach behind the extension of the
// chord, so a centre still clear of the grain counted as inside it by
// |P - C| + r_a and the penalty threw the corner node. The vertex's
// pseudo-normal gives the right side (rigid_wall_contact.hpp).
//
// Measured before the fix (this test): the triangle 2 mm clear took contact
// forces as the asperity came near and was stopped at step 18,900 by the
// same "unstable growth" alarm as the paper scene (7e5 J/m in body 0); the
// diamond likewise at step 13,800. After it: no contact at all, the grain
// stays at rest (kinetic energy 6e-20 J/m, round-off).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solver/core/errors.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

constexpr Real kPi = 3.14159265358979323846;

struct PassResult {
  Index steps_touching = 0;    // steps with any active contact
  Real max_ke = 0;             // largest kinetic energy of the grain [J/m]
  Real min_clearance = 1e300;  // smallest true clearance corner node - asperity circle [m]
};

// A grain of mesh `mesh`, rotated by `angle`, whose lowest node is
// `clearance` above the top of an asperity (radius r) that the bottom wall
// carries at 1 m/s from 2.5 r on one side to 2.5 r on the other.
PassResult asperity_passes_under(const GrainMesh& mesh, Real angle, Real clearance) {
  Model m = steel_model();
  const Real r = std::sqrt(grain_area / kPi);
  const Index b = add_grain(m, mesh, 0.0, 0.0, angle, ElementKind::quad4_1pt, 0, 0, "corner");
  Real ymin = 1e300, xmin = 0;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i)
    if (m.nodes.y[i] < ymin) {
      ymin = m.nodes.y[i];
      xmin = m.nodes.x[i];
    }
  // Lift the grain so its lowest node is `clearance` above the asperity top.
  const Real lift = r + clearance - ymin;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.y[i] += lift;
    m.nodes.y0[i] += lift;
  }
  RigidWall bottom = floor_wall(1.0);
  bottom.asperity_radius = r;
  bottom.asperity_s = {-(xmin - 2.5 * r)};  // tangent (-1, 0): s = -x; starts 2.5 r to the left
  m.walls = {bottom};
  SolverSettings ss;
  ss.threads = 1;
  ExplicitSolver solver(m, ss, ContactSettings{});
  PassResult out;
  const Index corner = [&] {
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i)
      if (m.nodes.y[i] == ymin + lift) return i;
    return m.bodies[b].node_begin;
  }();
  try {
    while (solver.time() < 5 * r / 1.0) {
      solver.step();
      if (solver.contact()->stats().active_contacts > 0) ++out.steps_touching;
      out.max_ke = std::max(out.max_ke, solver.body_kinetic_energy(b));
      const Real cx = -bottom.asperity_s[0] + m.walls[0].ux;  // asperity centre x (s = -x)
      out.min_clearance = std::min(out.min_clearance, std::hypot(m.nodes.x[corner] - cx, m.nodes.y[corner]) - r);
    }
  } catch (const Error& e) {
    std::printf("stopped: %s\n", e.what());
    out.max_ke = std::max(out.max_ke, 1e300);
  }
  return out;
}

// The paper's triangle (corners of 60 degrees) and diamond (60 and 120), with
// the sharpest corner pointing down, 2 mm above the asperity row: nothing
// touches, so nothing may move. Tolerance: the grain starts at rest and no
// force acts, so its kinetic energy stays at round-off of a node's motion
// (~1e-20 J/m measured); 1e-12 J/m is far below any contact (a 1 um
// penetration stores ~1e-2 J/m) and far above round-off.
TEST(CornerAsperity, AcuteCornerAboveAPassingAsperityIsNotTouched) {
  struct Case {
    const char* name;
    GrainMesh mesh;
    Real angle;
  };
  const Case cases[] = {
      {"triangle, vertex down", mesh_triangle(grain_area, 1, false), kPi},
      {"triangle, vertex down, tilted 10 deg", mesh_triangle(grain_area, 1, false), kPi + 10 * kPi / 180},
      {"diamond, acute vertex down", mesh_diamond(grain_area, kPi / 3, 1, false), kPi / 2},
  };
  for (const Case& c : cases) {
    const PassResult r = asperity_passes_under(c.mesh, c.angle, 2e-3);
    std::printf("%s: steps touching %d, max kinetic energy %.3e J/m, closest true clearance %.3e m\n", c.name,
                static_cast<int>(r.steps_touching), r.max_ke, r.min_clearance);
    ASSERT_GT(r.min_clearance, 1e-3) << c.name << ": precondition, the asperity never reaches the corner";
    EXPECT_EQ(r.steps_touching, 0) << c.name;
    EXPECT_LT(r.max_ke, 1e-12) << c.name;
  }
}

// The same corners pressed onto the asperity (0.1 mm clear, then hit by the
// wall's asperity at 1 m/s): a real contact, which must be found and stay
// stable (the corner is pushed away, no blow-up). Bound: the grain can take
// at most the energy of being carried at the wall speed, (1/2) m U^2 (it is
// 0.35 kg/m: 0.18 J/m); measured 1e-2 - 5e-2 J/m.
TEST(CornerAsperity, AcuteCornerHitByAnAsperityIsPushedStably) {
  const Real m_grain = 7850 * grain_area;
  const GrainMesh tri = mesh_triangle(grain_area, 1, false);
  const GrainMesh dia = mesh_diamond(grain_area, kPi / 3, 1, false);
  for (const auto* mesh : {&tri, &dia}) {
    const PassResult r = asperity_passes_under(*mesh, mesh == &tri ? kPi : kPi / 2, -1e-4);
    std::printf("corner hit: steps touching %d, max kinetic energy %.3e J/m\n", static_cast<int>(r.steps_touching),
                r.max_ke);
    EXPECT_GT(r.steps_touching, 0);
    EXPECT_LT(r.max_ke, 0.5 * m_grain * 1.0 * 1.0);
  }
}

}  // namespace
}  // namespace granfem
