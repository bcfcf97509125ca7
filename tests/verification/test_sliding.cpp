// Sliding friction: a steel block pressed onto a rigid flat by a constant
// normal load N and dragged along it (Coulomb's law with the LS-DYNA
// static/dynamic decay, mu(v) = mu_d + (mu_s - mu_d) exp(-decay v)).
//
// The block is moved as a rigid body (one translation for all its nodes, no
// element forces): the law under test is the contact's, and a rigid block
// makes N, the slip and the drag exact inputs. Every contact force comes from
// ContactSystem::add_forces, integrated by central differences here.
//
// Checks: while sliding the tangential force is mu(V) N within 2 % and the
// friction dissipation is mu N x slip within 2 %; below the static threshold
// (T = 0.8 mu_s N) the block sticks (no dissipation, bounded elastic slip);
// above it (T = 1.2 mu_s N) it slides.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

constexpr Real block_lx = 4e-3, block_ly = 1e-3;  // [m]
constexpr Real load_n = 1e4;                      // normal load [N/m]

struct RigidBlockRig {
  Model model;
  std::unique_ptr<ContactSystem> contact;
  Real mass = 0;                                         // block mass [kg/m]
  Real dt = 2e-8;                                        // [s]: ~1/300 of the block-on-contact period (3.5e-6 s)
  Real vx = 0, vy = 0;                                   // block velocity at t - dt/2 [m/s]
  Real x_disp = 0;                                       // block displacement along x [m]
  Real stored = 0, friction = 0, damping = 0, work = 0;  // contact ledger terms [J/m]
  Real fcx = 0, fcy = 0;                                 // total contact force on the block at the last step [N/m]

  explicit RigidBlockRig(const FrictionLaw& law) : model(contact_test::steel_model()) {
    RectangleMeshSpec r;
    r.x0 = 0;
    r.y0 = 0;
    r.lx = block_lx;
    r.ly = block_ly;
    r.nx = 4;
    r.ny = 1;
    add_rectangle_body(model, r);
    const Index nn = model.nodes.n_nodes();
    mass = 7850.0 * block_lx * block_ly;
    for (Index i = 0; i < nn; ++i) model.nodes.mass[i] = mass / nn;
    RigidWall floor;
    floor.name = "bottom";
    floor.px = 0;
    floor.py = 0;
    floor.nx = 0;
    floor.ny = 1;
    floor.group = 1;
    model.walls.push_back(floor);
    ContactSettings cs;
    cs.damping_ratio = 0.5;  // settles the normal bounce of the pressed block
    cs.friction.push_back({0, 1, law});
    contact = std::make_unique<ContactSystem>(model, cs);
  }

  // One step with external force (fx_ext, fy_ext) [N/m]; drag >= 0 imposes
  // vx = drag [m/s] instead of integrating x.
  void step(Real fx_ext, Real fy_ext, Real drag = -1) {
    Nodes& nd = model.nodes;
    std::fill(nd.fx.begin(), nd.fx.end(), 0.0);
    std::fill(nd.fy.begin(), nd.fy.end(), 0.0);
    contact->add_forces(model, dt, stored, friction, damping, work);
    fcx = fcy = 0;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      fcx += nd.fx[i];
      fcy += nd.fy[i];
    }
    vx = drag >= 0 ? drag : vx + dt * (fcx + fx_ext) / mass;
    vy += dt * (fcy + fy_ext) / mass;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      nd.x[i] += dt * vx;
      nd.y[i] += dt * vy;
      nd.vx[i] = vx;
      nd.vy[i] = vy;
    }
    x_disp += dt * vx;
  }
  // Press with the normal load until the bounce has died out.
  void press() {
    for (int n = 0; n < 3000; ++n) step(0, -load_n, vx_hold());
  }
  static Real vx_hold() { return 0.0; }
};

TEST(Sliding, TangentialForceIsMuNAndDissipationIsMuNSlip) {
  const Real mu = 0.4;
  RigidBlockRig rig({mu, mu, 0});
  rig.press();
  // Validity: pressed and at rest, the contact carries the load.
  ASSERT_NEAR(rig.fcy, load_n, 1e-3 * load_n);
  const Real V = 0.01778;  // the shear cell's wall speed [m/s]
  // Build-up of the elastic slip: mu N / k_t ~ 4e-8 m, ~2e-6 s at V; skip 5e-6 s.
  for (int n = 0; n < 250; ++n) rig.step(0, -load_n, V);
  const Real fric0 = rig.friction, x0 = rig.x_disp;
  Real worst = 0;
  for (int n = 0; n < 10000; ++n) {
    rig.step(0, -load_n, V);
    // 2 % (the required tolerance); the cap makes it exact up to the normal
    // force's residual bounce.
    worst = std::max(worst, std::abs(-rig.fcx / (mu * load_n) - 1));
  }
  EXPECT_LT(worst, 0.02) << "tangential force off mu N by " << worst;
  std::printf("sliding: worst |ft/(mu N) - 1| = %.2e, dissipated / (mu N slip) = %.6f, slip %.3e m\n", worst,
              (rig.friction - fric0) / (mu * load_n * (rig.x_disp - x0)), rig.x_disp - x0);
  const Real slip = rig.x_disp - x0;
  const Real dissipated = rig.friction - fric0;
  EXPECT_NEAR(dissipated / (mu * load_n * slip), 1.0, 0.02);
  // The tangential force opposes the slip (drag along +x).
  EXPECT_LT(rig.fcx, 0);
}

TEST(Sliding, DynamicCoefficientDecaysWithSlipSpeed) {
  const FrictionLaw law{0.5, 0.3, 20.0};  // mu_s, mu_d, decay [s/m]
  for (Real V : {0.005, 0.02, 0.1}) {
    RigidBlockRig rig(law);
    rig.press();
    for (int n = 0; n < 4000; ++n) rig.step(0, -load_n, V);
    const Real mu_v = law.mu_dynamic + (law.mu_static - law.mu_dynamic) * std::exp(-law.decay * V);
    EXPECT_NEAR(-rig.fcx / (mu_v * load_n), 1.0, 0.02) << "V = " << V;
  }
}

TEST(Sliding, SticksBelowStaticThresholdAndSlidesAbove) {
  const FrictionLaw law{0.5, 0.3, 20.0};
  const Real ramp_steps = 2000;  // ~10 tangential periods: a slow ramp, little overshoot
  {
    RigidBlockRig rig(law);
    rig.press();
    const Real T = 0.8 * law.mu_static * load_n;
    for (int n = 0; n < 6000; ++n) rig.step(T * std::min(1.0, n / ramp_steps), -load_n);
    // Stuck: no plastic slip at all, and the displacement is the elastic slip
    // T / k_t (~1e-7 m), far below a micrometre.
    EXPECT_EQ(rig.friction, 0.0);
    EXPECT_LT(std::abs(rig.x_disp), 1e-6);
    EXPECT_GT(rig.x_disp, 0.0);
    std::printf("stick: x = %.3e m (T = 0.8 mu_s N)\n", rig.x_disp);
  }
  {
    RigidBlockRig rig(law);
    rig.press();
    const Real T = 1.2 * law.mu_static * load_n;
    for (int n = 0; n < 6000; ++n) rig.step(T * std::min(1.0, n / ramp_steps), -load_n);
    EXPECT_GT(rig.friction, 0.0);
    std::printf("slide: x = %.3e m (T = 1.2 mu_s N)\n", rig.x_disp);
    EXPECT_GT(rig.x_disp, 1e-5);  // accelerating under T - mu_d N: ~100x the elastic slip
  }
}

}  // namespace
}  // namespace granfem
