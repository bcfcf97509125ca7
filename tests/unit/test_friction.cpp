// Coulomb friction parts: the static/dynamic decay law, the elastic-slip
// return map and its energy bookkeeping, and friction per pair of groups.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/contact/contact_system.hpp"
#include "solver/contact/friction_coulomb.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

TEST(FrictionLaw, DecaysFromStaticToDynamicWithSlipSpeed) {
  const FrictionLaw law{0.6, 0.2, 10.0};
  EXPECT_DOUBLE_EQ(friction_coefficient(law, 0.0), 0.6);
  EXPECT_NEAR(friction_coefficient(law, 0.1), 0.2 + 0.4 * std::exp(-1.0), 1e-15);
  EXPECT_NEAR(friction_coefficient(law, -0.1), friction_coefficient(law, 0.1), 1e-15);  // |v|
  EXPECT_NEAR(friction_coefficient(law, 100.0), 0.2, 1e-15);
  // No decay: a single coefficient (LS-DYNA: FS when DC = 0).
  EXPECT_DOUBLE_EQ(friction_coefficient({0.4, 0.4, 0}, 3.0), 0.4);
}

TEST(CoulombElasticSlip, SticksBelowCapAndSlidesAtCap) {
  // Stick: |trial| < mu fn, nothing dissipated (exactly: trial = ft).
  TangentialResponse r = coulomb_elastic_slip({0.0, 1e6}, 1e6, 0.1, 1e-6, 0.5, 10.0);
  EXPECT_DOUBLE_EQ(r.ft, -0.1);  // -k_t v dt
  EXPECT_FALSE(r.slipping);
  EXPECT_EQ(r.dissipated, 0.0);
  EXPECT_DOUBLE_EQ(r.stored, 0.01 / 2e6);
  // Slide: the trial -6 exceeds the cap 5. The step's slip work is the
  // trapezoid (1/2)(4 + 5) x 2 um = 9 uJ, the spring went from 8 to 12.5 uJ:
  // 4.5 uJ dissipated, (1/2)(ft_old + ft)(trial - ft) / k_t.
  r = coulomb_elastic_slip({-4.0, 1e6}, 1e6, 2.0, 1e-6, 0.5, 10.0);
  EXPECT_DOUBLE_EQ(r.ft, -5.0);
  EXPECT_TRUE(r.slipping);
  EXPECT_DOUBLE_EQ(r.dissipated, 4.5e-6);
}

TEST(CoulombElasticSlip, FallingCapAndNewSpringAreBooked) {
  // Sliding at the cap while the normal force halves (cap 5 -> 2.5) over a
  // 1 nm slip: the spring's energy falls from 12.5 to 3.125 uJ for 3.75 nJ
  // of slip work, so 9.38 uJ are dissipated (the cap law alone,
  // mu fn (|trial| - mu fn) / k_t, booked 6.25 uJ and lost 3.1 uJ).
  const SlipHistory old{-5.0, 1e6};
  const Real v = 1e-3, dt = 1e-6;  // slip 1 nm
  TangentialResponse r = coulomb_elastic_slip(old, 1e6, v, dt, 0.5, 5.0);
  EXPECT_DOUBLE_EQ(r.ft, -2.5);
  const Real work = -0.5 * (old.ft + r.ft) * v * dt;
  EXPECT_NEAR(work, (r.stored - slip_energy(old)) + r.dissipated, 1e-15 * slip_energy(old));
  // The same force held by a spring twice as stiff (a new master face):
  // stored halves with no work; the difference is booked.
  r = coulomb_elastic_slip(old, 2e6, 0.0, dt, 0.5, 100.0);
  EXPECT_DOUBLE_EQ(r.ft, -5.0);
  EXPECT_NEAR(r.dissipated, slip_energy(old) - r.stored, 1e-15 * slip_energy(old));
}

TEST(CoulombElasticSlip, WorkEqualsStoredPlusDissipatedStepByStep) {
  // A back-and-forth slip under a normal force that rises and falls: the
  // friction force's work on the slip, as central differences see it (the
  // trapezoid of consecutive force values), equals the spring's stored energy
  // change plus the dissipation, every step and over the whole history.
  const Real kt = 2e5, mu = 0.3, dt = 1e-6;
  SlipHistory h;
  Real work = 0, dissipated = 0, stored = 0;
  for (int n = 0; n < 4000; ++n) {
    const Real v = 0.5 * std::sin(2 * pi * n / 1000.0);          // [m/s]
    const Real fn = 100 * (1.2 + std::sin(2 * pi * n / 333.0));  // [N/m]
    const TangentialResponse r = coulomb_elastic_slip(h, kt, v, dt, mu, fn);
    work += -0.5 * (h.ft + r.ft) * v * dt;
    dissipated += r.dissipated;
    stored = r.stored;
    h = {r.ft, kt};
  }
  ASSERT_GT(dissipated, 0);
  // Round-off of 4000 sums of terms of the size of the total: 1e-12 relative.
  EXPECT_NEAR(work, stored + dissipated, 1e-12 * (stored + dissipated));
}

TEST(FrictionPairs, CoefficientsApplyPerPairOfGroups) {
  // A block of group 0 sliding on a wall of group 1: friction between
  // groups 0 and 0 only must leave it frictionless.
  auto tangential = [](const std::vector<FrictionPair>& table) {
    Model m;
    m.materials = {LinearElastic{}};
    RectangleMeshSpec r;
    r.lx = 2e-3;
    r.ly = 1e-3;
    r.nx = 2;
    r.ny = 1;
    r.y0 = -1e-6;  // pressed 1 um into the wall
    add_rectangle_body(m, r);
    m.nodes.mass.assign(m.nodes.n_nodes(), 1e-3);
    m.nodes.vx.assign(m.nodes.n_nodes(), 0.1);
    RigidWall w;
    w.name = "bottom";
    w.group = 1;
    m.walls.push_back(w);
    ContactSettings cs;
    cs.friction = table;
    ContactSystem c(m, cs);
    Real e = 0, f = 0, d = 0, wk = 0;
    c.add_forces(m, 1e-6, e, f, d, wk);
    Real fx = 0;
    for (Real v : m.nodes.fx) fx += v;
    return fx;
  };
  EXPECT_EQ(tangential({{0, 0, {0.5, 0.5, 0}}}), 0.0);
  EXPECT_LT(tangential({{0, 1, {0.5, 0.5, 0}}}), 0.0);  // opposes the +x slip
  EXPECT_LT(tangential({{1, 0, {0.5, 0.5, 0}}}), 0.0);  // symmetric in the groups
}

}  // namespace
}  // namespace granfem
