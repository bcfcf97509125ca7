// A meshed deformable wall (solver level): an elastic strip
// whose outer face has prescribed nodal velocities (here: fixed) and whose
// inner face meets grains through the ordinary body-to-body contact. A grain
// dropped onto it must (1) bounce as from the rigid wall in the stiff-strip
// limit, (2) transmit its momentum change through the strip to the fixed face
// (the fixed face's reaction impulse equals the contact impulse, up to the
// momentum left in the strip's vibration), (3) not penetrate beyond what the
// contact reports. The same checks then run on strips built by the scene
// builder (WallSpec kind deformable, solver/scene/deformable_wall.hpp),
// including impacts on the periodic seam (the strip's cut) and on a strip
// that the solver has wrapped across the period.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/mesh/structured_mesh.hpp"
#include "solver/scene/scene_spec.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

struct Bounce {
  Real restitution = 0;      // -v_after / v_before of the grain's mean vy [-]
  Real duration = 0;         // contact duration [s]
  Real grain_impulse = 0;    // grain momentum change, y [kg m/s per m]
  Real strip_momentum = 0;   // strip momentum left at the end, y [kg m/s per m]
  Real total_change = 0;     // whole-model momentum change = reaction impulse at the fixed face, y
  Real max_penetration = 0;  // [m]
  Index pass_through = 0;
  Real balance = 0;             // energy balance error at the end [-]
  Real tangential = 0;          // grain x momentum after / before (1 when frictionless; 0 when it had none)
  Real tangential_impulse = 0;  // grain momentum change, x [kg m/s per m]
  Real first_contact = 0;       // time of the first contact [s]
};

// Advances m until grain g has touched something and separated (apart for
// twice as long as in contact), and measures the bounce. [in] strip: the
// strip's body id (-1: none).
Bounce bounce(Model& m, Index g, Index strip) {
  SolverSettings ss;
  ss.threads = 1;
  ss.damping_alpha = 0;
  ExplicitSolver solver(m, ss, ContactSettings{});
  Real px0, py0;
  total_momentum(m, px0, py0);
  auto grain_p = [&](bool y) {
    Real s = 0;
    for (Index i = m.bodies[g].node_begin; i < m.bodies[g].node_end; ++i)
      s += m.nodes.mass[i] * (y ? m.nodes.vy[i] : m.nodes.vx[i]);
    return s;
  };
  const Real pg0 = grain_p(true), qg0 = grain_p(false);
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
  const Real pg1 = grain_p(true), qg1 = grain_p(false);
  b.restitution = -pg1 / pg0;
  b.tangential = qg0 != 0 ? qg1 / qg0 : 0;
  b.tangential_impulse = qg1 - qg0;
  b.duration = (last - first) * solver.dt();
  b.first_contact = first * solver.dt();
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
    rs.x0 = -10e-3;
    rs.y0 = -2e-3;
    rs.lx = 20e-3;
    rs.ly = 2e-3;
    rs.nx = 24;
    rs.ny = 3;  // 0.83 x 0.67 mm elements, the grain's element size
    rs.material = 1;
    rs.group = 1;  // the wall group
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
  return bounce(m, g, strip);
}

// The checks of a strip against the rigid wall (every strip test uses them,
// with these tolerances and reasons). [in] the rigid wall's, the steel
// strip's and the 100x strip's bounces; the strip's element size [m].
void expect_strip_bounces_like_the_rigid_wall(const Bounce& rigid, const Bounce& steel, const Bounce& stiff,
                                              Real element_size) {
  // Validity: every drop bounced (touched and separated).
  for (const Bounce* b : {&rigid, &steel, &stiff}) {
    EXPECT_GT(b->duration, 0);
    EXPECT_GT(b->restitution, 0.5);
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
  // Penetration: far below the strip's element size: the default
  // penalty keeps it ~1e-3 of an element at 0.1 m/s (head-on impact figures).
  for (const Bounce* b : {&steel, &stiff}) EXPECT_LT(b->max_penetration, 1e-3 * element_size);
}

TEST(DeformableWall, StiffStripLimitMatchesRigidWallAndMomentumReachesTheFixedFace) {
  const Real v = 0.1;
  const Bounce rigid = drop(0, v);
  const Bounce steel = drop(1, v);
  const Bounce stiff = drop(100, v);
  for (const auto& [name, b] :
       {std::pair{"rigid", rigid}, std::pair{"steel strip", steel}, std::pair{"100x strip", stiff}})
    std::printf(
        "%-11s: restitution %.4f, duration %.3e s, grain impulse %.4e, strip momentum %.3e, max penetration "
        "%.3e m, balance error %.2e\n",
        name, b.restitution, b.duration, b.grain_impulse, b.strip_momentum, b.max_penetration, b.balance);
  expect_strip_bounces_like_the_rigid_wall(rigid, steel, stiff, 0.67e-3);
}

// ---- strips built by the scene builder --------------------------------------

// A periodic cell 8 grain diameters long with one round grain (unrotated:
// vertex down, as drop()'s) and a deformable bottom wall of E = factor x
// 210 GPa; no top wall. The grain is moved so that its centroid is at x =
// x_impact and its lowest node 1e-7 m above the wall line, with velocity
// (vx, vy). The strip moves at strip_vx [m/s] and is shifted along x by
// strip_shift [m] (the state after a run at strip_vx; the solver wraps it).
struct SceneDrop {
  Model model;
  SceneReport report;
  Index grain = 0, strip = -1;
};

// roughness > 0: rough_wall.hpp's asperities (R = roughness), meshed into the
// strip (or, with rigid = true, a rigid rough wall), and the grain's lowest
// node 1e-7 m above the height y_floor [m] instead of the wall line.
SceneDrop scene_drop(Real factor, Real x_impact, Real vx, Real vy, Real strip_vx = 0, Real strip_shift = 0,
                     Real roughness = 0, Real y_floor = 0, bool rigid = false) {
  SceneSpec spec;
  const Real d = std::sqrt(4 * grain_area / pi);
  spec.grain_area = grain_area;
  spec.cell.length = 8 * d;
  spec.cell.gap = 3 * d;
  spec.cell.top.present = false;
  spec.cell.bottom.kind = rigid ? WallKind::rigid : WallKind::deformable;
  spec.cell.bottom.roughness = roughness;
  spec.cell.bottom.vx = strip_vx;
  spec.materials = {LinearElastic{}, LinearElastic{210e9 * factor, 0.294, 7850.0}};
  spec.cell.bottom.material = 1;
  spec.packing.count = 1;
  spec.packing.random_orientation = false;
  SceneDrop s;
  s.model = build_scene(spec, &s.report);
  Model& m = s.model;
  s.strip = rigid ? -1 : s.report.deformable_walls.at(0).body;
  const Body& g = m.bodies[s.grain];
  Real cx = 0, ymin = 1e300;
  for (Index i = g.node_begin; i < g.node_end; ++i) {
    cx += m.nodes.x[i] / (g.node_end - g.node_begin);
    ymin = std::min(ymin, m.nodes.y[i]);
  }
  for (Index i = g.node_begin; i < g.node_end; ++i) {
    m.nodes.x[i] += x_impact - cx;
    m.nodes.y[i] += y_floor + 1e-7 - ymin;
    m.nodes.x0[i] = m.nodes.x[i];
    m.nodes.y0[i] = m.nodes.y[i];
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
  if (s.strip >= 0)
    for (Index i = m.bodies[s.strip].node_begin; i < m.bodies[s.strip].node_end; ++i) m.nodes.x[i] += strip_shift;
  return s;
}

void print(const char* name, const Bounce& b) {
  std::printf(
      "%-22s: restitution %.4f, x/normal impulse %.2e, duration %.3e s, strip momentum left %.2e of the "
      "impulse, max penetration %.3e m, balance error %.2e, first contact %.2e s\n",
      name, b.restitution, b.tangential_impulse / b.grain_impulse, b.duration, b.strip_momentum / b.grain_impulse,
      b.max_penetration, b.balance, b.first_contact);
}

TEST(DeformableWallSceneBounce, SceneBuiltStripBouncesLikeTheSolverLevelStrip) {
  const Real v = 0.1;
  const Bounce rigid = drop(0, v);
  const Real L = 8 * std::sqrt(4 * grain_area / pi);  // scene_drop's cell length [m]
  SceneDrop steel_s = scene_drop(1, L / 2, 0, -v);
  const Bounce steel = bounce(steel_s.model, steel_s.grain, steel_s.strip);
  SceneDrop stiff_s = scene_drop(100, L / 2, 0, -v);
  const Bounce stiff = bounce(stiff_s.model, stiff_s.grain, stiff_s.strip);
  print("rigid wall", rigid);
  print("scene steel strip", steel);
  print("scene 100x strip", stiff);
  // The solver-level test's checks (expect_strip_bounces_like_the_rigid_wall),
  // with the strip's element size here (1.26 mm through the thickness, 1.5 mm along).
  expect_strip_bounces_like_the_rigid_wall(rigid, steel, stiff, 1.26e-3);
}

// The periodic seam: the strip is one period long and cut at x = 0 = L
// (deformable_wall.hpp). A grain sliding along the wall at 0.5 m/s while it
// bounces (0.1 m/s normal) is dropped on the cut and at fractions of an
// element h from it, and compared with the same impact mid-strip.
TEST(DeformableWallSeam, GrainCrossingTheCutBouncesAndSlidesOnAsMidStrip) {
  const Real L = 8 * std::sqrt(4 * grain_area / pi);  // scene_drop's cell length [m]
  const Real vx = 0.5, vy = -0.1;
  SceneDrop mid_s = scene_drop(1, L / 2, vx, vy);
  const Real h = mid_s.report.deformable_walls[0].element_size;
  const Bounce mid = bounce(mid_s.model, mid_s.grain, mid_s.strip);
  print("mid-strip", mid);
  ASSERT_GT(mid.duration, 0);
  for (const Real off : {-1.0, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0}) {
    SceneDrop s = scene_drop(1, L + off * h, vx, vy);  // x = L: the solver wraps the grain to x = 0
    const Bounce b = bounce(s.model, s.grain, s.strip);
    char name[64];
    std::snprintf(name, sizeof name, "cut %+.2f h", off);
    print(name, b);
    ASSERT_GT(b.duration, 0) << name;  // validity: it touched and separated
    EXPECT_EQ(b.pass_through, 0) << name;
    // The normal bounce: the cut is a free edge of the strip, locally softer
    // than mid-strip (a longer contact: 1.67e-5 s on the cut against
    // 1.43e-5 s) and it keeps a little more energy ringing: restitution
    // measured within 0.3 % of mid-strip; 1 % bound.
    EXPECT_NEAR(b.restitution / mid.restitution, 1.0, 0.01) << name;
    EXPECT_GE(b.duration, mid.duration * (1 - 0.01)) << name;  // never stiffer than mid-strip
    // Frictionless: the slide goes on. The free corners at the cut deflect
    // and tilt the contact normal, which gives the grain a small x impulse;
    // no end face catches it (that would take a good part of its x momentum
    // of 2.5x the normal impulse). Bound: |x impulse| < 1e-3 of the normal
    // impulse (a 1 mrad tilt); measured 1.1e-4 on the cut, 0 at +-h.
    EXPECT_LT(std::abs(b.tangential_impulse), 1e-3 * std::abs(b.grain_impulse)) << name;
    EXPECT_GT(b.tangential, 0.999) << name;
    // The checks of the impacts above: energy balance < 1e-3, penetration
    // < 1e-3 of an element. The strip's momentum left after release: the
    // free end rings longer than mid-strip (measured 1.0 % of the grain's
    // impulse 0.25 h from the cut, 0.5 % mid-strip): 2 % bound.
    EXPECT_LT(std::abs(b.strip_momentum), 0.02 * std::abs(b.grain_impulse)) << name;
    EXPECT_LT(b.balance, 1e-3) << name;
    EXPECT_LT(b.max_penetration, 1e-3 * 1.26e-3) << name;
  }
}

// A strip moving at U translates by U t; the solver's whole-body wrap shifts
// it by -L once its centroid passes x_max (after L / (2 U) = 4.3 s in the
// paper's cell). Here the strip starts shifted by L / 2 - 1 nm (the state
// just before that wrap) and moves at 0.01 m/s: the wrap happens in the first
// steps; then a grain hits the cut (now at x = L / 2) and the strip's middle
// (now at x = 0, the cell's seam): both bounce as mid-strip.
TEST(DeformableWallSeam, StripWrappedAcrossThePeriodStillCarriesGrains) {
  const Real L = 8 * std::sqrt(4 * grain_area / pi);
  const Real vx = 0.5, vy = -0.1, U = 0.01;
  SceneDrop ref_s = scene_drop(1, L / 2, vx, vy, U);
  const Bounce ref = bounce(ref_s.model, ref_s.grain, ref_s.strip);
  print("unshifted mid-strip", ref);
  for (const Real x : {L / 2, 0.0}) {
    SceneDrop s = scene_drop(1, x, vx, vy, U, L / 2 - 1e-9);
    const Bounce b = bounce(s.model, s.grain, s.strip);
    print(x == 0 ? "wrapped, strip middle" : "wrapped, cut", b);
    // Validity: the solver wrapped the strip (centroid back in [0, L)).
    const Body& st = s.model.bodies[s.strip];
    Real cx = 0, xmin = 1e300;
    for (Index i = st.node_begin; i < st.node_end; ++i) {
      cx += s.model.nodes.x[i] / (st.node_end - st.node_begin);
      xmin = std::min(xmin, s.model.nodes.x[i]);
    }
    ASSERT_LT(cx, L);
    ASSERT_LT(xmin, -0.4 * L);
    ASSERT_GT(b.duration, 0);
    EXPECT_EQ(b.pass_through, 0);
    // As in GrainCrossingTheCutBouncesAndSlidesOnAsMidStrip (same bounds and reasons).
    EXPECT_NEAR(b.restitution / ref.restitution, 1.0, 0.01);
    EXPECT_LT(std::abs(b.tangential_impulse), 1e-3 * std::abs(b.grain_impulse));
    EXPECT_LT(std::abs(b.strip_momentum), 0.02 * std::abs(b.grain_impulse));
    EXPECT_LT(b.balance, 1e-3);
    // On the strip's middle the wrapped strip is the unshifted one moved
    // rigidly by -L / 2 + 1 nm: the same bounce to round-off (1e-9 relative).
    if (x == 0.0) {
      EXPECT_NEAR(b.restitution, ref.restitution, 1e-9 * ref.restitution);
    }
  }
}

// A rough deformable wall (the rigid rough wall's half-disks meshed into the
// strip by Gmsh): a grain dropped on an asperity's top bounces as from the
// rigid rough wall's asperity in the stiff-strip limit.
TEST(DeformableWallSceneBounce, RoughStripsAsperityBouncesLikeTheRigidAsperity) {
  const Real d = std::sqrt(4 * grain_area / pi), r = d / 2, v = 0.1;
  // R = 1 in 8 d: pitch 2 d, asperities centred at d, 3 d, 5 d, 7 d. The
  // meshed half-disk's top corner is at r when its chord count is even.
  SceneDrop rigid_s = scene_drop(1, 3 * d, 0, -v, 0, 0, 1, r, true);
  const Bounce rigid = bounce(rigid_s.model, rigid_s.grain, -1);
  SceneDrop steel_s = scene_drop(1, 3 * d, 0, -v, 0, 0, 1, r);
  const Bounce steel = bounce(steel_s.model, steel_s.grain, steel_s.strip);
  SceneDrop stiff_s = scene_drop(100, 3 * d, 0, -v, 0, 0, 1, r);
  const Bounce stiff = bounce(stiff_s.model, stiff_s.grain, stiff_s.strip);
  std::printf("rough strip: %d elements, %d nodes\n", steel_s.report.deformable_walls[0].elements,
              steel_s.report.deformable_walls[0].nodes);
  print("rigid rough wall", rigid);
  print("rough steel strip", steel);
  print("rough 100x strip", stiff);
  // Where the grain's vertex meets the meshed asperity: the contact's master
  // surface is smooth and lies |D| / 12 inside a boundary vertex, D = P_l -
  // 2 P + P_r the second difference at it (smooth_segment.hpp), here the
  // top corner and its two boundary neighbours (the boundary nodes nearest
  // to it on the half-disk's outline, between chord and circle). The rigid
  // asperity is an exact half-disk: contact after the 1e-7 m gap.
  const Model& ms = steel_s.model;
  const Body& sb = ms.bodies[steel_s.strip];
  // Reference positions (the strip has moved since); the outline's chords
  // (ceil(pi r / h) per half-disk, deformable_wall.hpp) stay at least
  // r cos(pi / (2 n_arc)) from the centre.
  const int n_arc = static_cast<int>(std::ceil(pi * r / steel_s.report.deformable_walls[0].element_size));
  const std::vector<Real>& X0 = ms.nodes.x0;
  const std::vector<Real>& Y0 = ms.nodes.y0;
  Index top = -1, left = -1, right = -1;
  for (Index i = sb.node_begin; i < sb.node_end; ++i) {
    const Real dx = X0[i] - 3 * d, dy = Y0[i];
    if (std::hypot(dx, dy) < r * std::cos(pi / (2 * n_arc)) * (1 - 1e-9) || dy <= 0) continue;  // not on the outline
    if (std::abs(dx) < 1e-12)
      top = i;
    else if (dx < 0 && (left < 0 || dx > X0[left] - 3 * d))
      left = i;
    else if (dx > 0 && (right < 0 || dx < X0[right] - 3 * d))
      right = i;
  }
  ASSERT_TRUE(top >= 0 && left >= 0 && right >= 0);
  const Real D = std::hypot(X0[left] - 2 * X0[top] + X0[right], Y0[left] - 2 * Y0[top] + Y0[right]);
  const Real t_meshed = (1e-7 + D / 12) / v, t_rigid = 1e-7 / v;
  std::printf("meshed asperity: smooth surface %.3e m below its top corner; first contact expected at %.4e s\n", D / 12,
              t_meshed);
  for (const Bounce* b : {&rigid, &steel, &stiff}) {
    // Validity: each touched and separated, and touched the asperity top
    // where expected, not after a fall of r onto the flat part: to 1 % plus
    // 2e-7 s (2.6 steps of 7.7e-8 s: the step counting of first contact).
    ASSERT_GT(b->duration, 0);
    ASSERT_GT(b->restitution, 0.5);
    const Real expected = b == &rigid ? t_rigid : t_meshed;
    ASSERT_NEAR(b->first_contact, expected, 0.01 * expected + 2e-7);
    EXPECT_EQ(b->pass_through, 0);
    EXPECT_LT(b->balance, 1e-3);  // the impact tests' bound
  }
  // The stiff limit (3 %, as for the smooth strip) and a steel asperity
  // never stiffer than the rigid one.
  EXPECT_NEAR(stiff.restitution / rigid.restitution, 1.0, 0.03);
  EXPECT_NEAR(stiff.duration / rigid.duration, 1.0, 0.03);
  EXPECT_GT(steel.duration, rigid.duration * (1 - 0.01));
  // Momentum left in the strip after release: the steel asperity rings as a
  // half-disk standing on the strip (measured 1.7 % of the impulse, 0.5 % for
  // the smooth strip): 3 % bound; the 100x strip 0.04 %.
  for (const Bounce* b : {&steel, &stiff}) EXPECT_LT(std::abs(b->strip_momentum), 0.03 * std::abs(b->grain_impulse));
}

}  // namespace
}  // namespace granfem
