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
  // Stick: |trial| < mu fn.
  TangentialResponse r = coulomb_elastic_slip(0.0, 1e6, 0.1, 1e-6, 0.5, 10.0);
  EXPECT_DOUBLE_EQ(r.ft, -0.1);  // -k_t v dt
  EXPECT_FALSE(r.slipping);
  EXPECT_EQ(r.dissipated, 0.0);
  EXPECT_DOUBLE_EQ(r.stored, 0.01 / 2e6);
  // Slide: the trial -6 exceeds the cap 5; the plastic slip is (6 - 5) / k_t.
  r = coulomb_elastic_slip(-4.0, 1e6, 2.0, 1e-6, 0.5, 10.0);
  EXPECT_DOUBLE_EQ(r.ft, -5.0);
  EXPECT_TRUE(r.slipping);
  EXPECT_DOUBLE_EQ(r.dissipated, 5.0 * 1.0 / 1e6);
}

TEST(CoulombElasticSlip, WorkEqualsStoredPlusDissipatedOverACycle) {
  // Impose a back-and-forth slip history; the friction force's work on the
  // slip (trapezoidal per step, exact for the linear spring) equals the
  // spring's stored energy change plus what the cap dissipated.
  const Real kt = 2e5, mu = 0.3, fn = 100, dt = 1e-6;
  Real ft = 0, work = 0, dissipated = 0, stored = 0;
  for (int n = 0; n < 4000; ++n) {
    const Real v = 0.5 * std::sin(2 * pi * n / 1000.0);  // [m/s]
    const TangentialResponse r = coulomb_elastic_slip(ft, kt, v, dt, mu, fn);
    // Work done on the spring-slider by the imposed slip v dt: the force on
    // the slip is -ft; along the elastic part it is the trapezoid of the
    // spring force, along the capped part the cap.
    if (!r.slipping) {
      work += -0.5 * (ft + r.ft) * v * dt;
    } else {
      const Real elastic = (r.ft - ft) / (-kt);  // slip taken elastically
      work += -0.5 * (ft + r.ft) * elastic + std::abs(r.ft) * std::abs(v * dt - elastic);
    }
    dissipated += r.dissipated;
    stored = r.stored;
    ft = r.ft;
  }
  ASSERT_GT(dissipated, 0);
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
