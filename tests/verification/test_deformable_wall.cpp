// A meshed deformable wall (issue 3, item 2, solver level): an elastic strip
// whose outer face has prescribed nodal velocities (here: fixed) and whose
// inner face meets grains through the ordinary body-to-body contact. A grain
// dropped onto it must (1) bounce as from the rigid wall in the stiff-strip
// limit, (2) transmit its momentum change through the strip to the fixed face
// (the fixed face's reaction impulse equals the contact impulse, up to the
// momentum left in the strip's vibration), (3) not penetrate beyond what the
// contact reports. (The scene option and config keys are not built yet.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/mesh/structured_mesh.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

struct Bounce {
  Real restitution = 0;     // -v_after / v_before of the grain's mean vy [-]
  Real duration = 0;        // contact duration [s]
  Real grain_impulse = 0;   // grain momentum change, y [kg m/s per m]
  Real strip_momentum = 0;  // strip momentum left at the end, y [kg m/s per m]
  Real total_change = 0;    // whole-model momentum change = reaction impulse at the fixed face, y
  Real max_penetration = 0; // [m]
  Index pass_through = 0;
  Real balance = 0;         // energy balance error at the end [-]
};

// Grain (vertex down) dropped at v [m/s] onto a fixed rigid wall (stiffness
// factor 0) or onto a 20 x 2 mm strip of E = factor x 210 GPa fixed at its
// bottom face, top face at y = 0.
Bounce drop(Real stiffness_factor, Real v) {
  Model m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  const Index g = add_disk(m, 0, R + 1e-7, 0, -v);
  Index strip = -1;
  if (stiffness_factor > 0) {
    m.materials.push_back(LinearElastic{210e9 * stiffness_factor, 0.294, 7850.0});
    RectangleMeshSpec rs;
    rs.x0 = -10e-3; rs.y0 = -2e-3; rs.lx = 20e-3; rs.ly = 2e-3;
    rs.nx = 24; rs.ny = 3;  // 0.83 x 0.67 mm elements, the grain's element size
    rs.material = 1;
    rs.group = 1;           // the wall group
    strip = add_rectangle_body(m, rs);
    for (Index i = 0; i <= rs.nx; ++i) {  // bottom row: prescribed (fixed) outer face
      PrescribedVelocity p;
      p.node = m.bodies[strip].node_begin + i;
      p.fix_x = p.fix_y = true;
      m.prescribed.push_back(p);
    }
  } else {
    RigidWall w;
    w.name = "bottom";
    m.walls = {w};
  }
  SolverSettings ss;
  ss.threads = 1;
  ss.damping_alpha = 0;
  ExplicitSolver solver(m, ss, ContactSettings{});
  Real px0, py0;
  total_momentum(m, px0, py0);
  auto grain_vy = [&]() {
    Real s = 0;
    for (Index i = m.bodies[g].node_begin; i < m.bodies[g].node_end; ++i) s += m.nodes.mass[i] * m.nodes.vy[i];
    return s;
  };
  const Real pg0 = grain_vy();
  Step first = -1, last = -1;
  for (Step n = 0; n < 400000; ++n) {
    solver.step();
    if (solver.contact()->stats().active_contacts > 0) {
      if (first < 0) first = n;
      last = n;
    }
    if (first >= 0 && n - last > 2 * (last - first) + 100) break;  // apart for twice as long as in contact
  }
  Bounce b;
  const Real pg1 = grain_vy();
  b.restitution = -pg1 / pg0;
  b.duration = (last - first) * solver.dt();
  b.grain_impulse = pg1 - pg0;
  Real px1, py1;
  total_momentum(m, px1, py1);
  b.total_change = py1 - py0;
  if (strip >= 0)
    for (Index i = m.bodies[strip].node_begin; i < m.bodies[strip].node_end; ++i)
      b.strip_momentum += m.nodes.mass[i] * m.nodes.vy[i];
  b.max_penetration = solver.contact()->stats().max_penetration;
  b.pass_through = solver.contact()->stats().pass_through_events;
  solver.update_energy();
  b.balance = solver.energy().balance_error();
  return b;
}

TEST(DeformableWall, StiffStripLimitMatchesRigidWallAndMomentumReachesTheFixedFace) {
  const Real v = 0.1;
  const Bounce rigid = drop(0, v);
  const Bounce steel = drop(1, v);
  const Bounce stiff = drop(100, v);
  for (const auto& [name, b] : {std::pair{"rigid", rigid}, std::pair{"steel strip", steel}, std::pair{"100x strip", stiff}})
    std::printf("%-11s: restitution %.4f, duration %.3e s, grain impulse %.4e, strip momentum %.3e, max penetration "
                "%.3e m, balance error %.2e\n",
                name, b.restitution, b.duration, b.grain_impulse, b.strip_momentum, b.max_penetration, b.balance);
  // Validity: every drop bounced (touched and separated).
  for (const Bounce* b : {&rigid, &steel, &stiff}) {
    ASSERT_GT(b->duration, 0);
    ASSERT_GT(b->restitution, 0.5);
    EXPECT_EQ(b->pass_through, 0);
  }
  // (1) Stiff limit: a strip 100x stiffer than steel adds ~1/100 of the
  // strip's compliance to the grain's, so restitution and duration approach
  // the rigid wall's; 3 % covers the rest (the strip's vibration takes a
  // little energy; the duration is resolved to one step in ~100).
  EXPECT_NEAR(stiff.restitution / rigid.restitution, 1.0, 0.03);
  EXPECT_NEAR(stiff.duration / rigid.duration, 1.0, 0.03);
  // A steel strip is softer: a longer contact (the compliance adds), never a
  // shorter one.
  EXPECT_GT(steel.duration, rigid.duration * (1 - 0.01));
  // (2) Force balance: the only external force on grain + strip is the
  // fixed face's reaction, so its impulse = grain impulse + the momentum the
  // strip still carries. The contact (1.4e-5 s) lasts many periods of the
  // strip's through-thickness mode (2 mm of steel: ~0.7 us), so the strip
  // follows quasi-statically and keeps only a vibration residue: the reaction
  // impulse equals the contact impulse within 1 % (measured 0.06 %).
  for (const Bounce* b : {&steel, &stiff}) {
    EXPECT_NEAR(b->total_change / b->grain_impulse, 1.0, 0.01);
    EXPECT_LT(std::abs(b->strip_momentum), 0.01 * std::abs(b->grain_impulse));
  }
  // (3) Energy: frictionless, undamped: conserved up to the integrator's
  // error at contact onset and release (the head-on impact's 1e-3 bound,
  // test_impact.cpp), with the strip's elastic energy booked like a grain's.
  for (const Bounce* b : {&rigid, &steel, &stiff}) EXPECT_LT(b->balance, 1e-3);
  // Penetration: far below the strip's element size (0.67 mm): the default
  // penalty keeps it ~1e-3 of an element at 0.1 m/s (head-on impact figures).
  for (const Bounce* b : {&steel, &stiff}) EXPECT_LT(b->max_penetration, 1e-3 * 0.67e-3);
}

}  // namespace
}  // namespace granfem
