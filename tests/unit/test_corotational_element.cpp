// The co-rotational element kernels: a rigid motion (any angle) gives zero
// force and zero energy; the forces are exactly minus the gradient of the
// ledger's strain + hourglass energy (checked by central differences), so the
// internal forces are conservative; the 1-point quad's hourglass mode carries
// the energy (1/2) k_hg q^2 and no 1-point strain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solver/elements/element_kernels.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

struct KernelCase {
  Model m;
  ElementReference r;
  std::vector<Real> cf;  // (fx, fy) per corner slot
};

KernelCase make(ElementKind kind) {
  KernelCase s;
  s.m.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = 2e-3;
  spec.ly = 1.5e-3;
  spec.nx = 4;
  spec.ny = 3;
  spec.kind = kind;
  spec.distortion = 0.2;
  add_rectangle_body(s.m, spec);
  s.r = build_element_reference(s.m.blocks[0], s.m.nodes, LinearElastic{}, s.m.plane, s.m.thickness, 0.1);
  s.cf.assign(2 * static_cast<size_t>(s.r.npe) * s.r.n, 0);
  return s;
}

corotational::Energies eval(KernelCase& s) {
  corotational::Energies en;
  const int bad = element_forces(s.r, s.m.nodes.x.data(), s.m.nodes.y.data(), 0, s.r.n, s.cf.data(), &en);
  EXPECT_EQ(bad, 0);
  return en;
}

class CorotationalTest : public ::testing::TestWithParam<ElementKind> {};

TEST_P(CorotationalTest, RigidMotionAtAnyAngleIsStressFree) {
  KernelCase s = make(GetParam());
  for (Real angle : {0.3, 1.7, 3.1, -2.5, 12.0}) {
    const Real c = std::cos(angle), sn = std::sin(angle);
    for (Index i = 0; i < s.m.nodes.n_nodes(); ++i) {
      s.m.nodes.x[i] = 0.01 + c * s.m.nodes.x0[i] - sn * s.m.nodes.y0[i];
      s.m.nodes.y[i] = -0.02 + sn * s.m.nodes.x0[i] + c * s.m.nodes.y0[i];
    }
    const corotational::Energies en = eval(s);
    // Round-off: coordinates ~1e-2 m carry ~1e-18 m error, so strains ~1e-15,
    // stresses ~E 1e-15 = 2e-4 Pa and corner forces ~stress |grad N| A t ~1e-7 N.
    // A strain of 1e-3 would give ~1e2 N: the 1e-3 N bound sits between both.
    for (size_t k = 0; k < s.cf.size(); ++k) EXPECT_NEAR(s.cf[k], 0, 1e-3) << "angle " << angle;
    EXPECT_LT(en.internal, 1e-15);
    EXPECT_LT(en.hourglass, 1e-15);
  }
}

TEST_P(CorotationalTest, ForcesAreMinusTheEnergyGradient) {
  KernelCase s = make(GetParam());
  std::mt19937_64 rng(5);
  auto u = [&rng] { return static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  // A finite rotation and a random deformation of ~1e-3 strain (node jitter
  // 2e-3 of a 0.5 mm cell), so that hourglass and rotation both matter.
  const Real c = std::cos(0.8), sn = std::sin(0.8);
  for (Index i = 0; i < s.m.nodes.n_nodes(); ++i) {
    const Real X = s.m.nodes.x0[i] + 1e-6 * u(), Y = s.m.nodes.y0[i] + 1e-6 * u();
    s.m.nodes.x[i] = c * X - sn * Y;
    s.m.nodes.y[i] = sn * X + c * Y;
  }
  eval(s);
  // Gathered nodal forces.
  const Index nn = s.m.nodes.n_nodes();
  std::vector<Real> fx(nn, 0), fy(nn, 0);
  for (int a = 0; a < s.r.npe; ++a)
    for (Index e = 0; e < s.r.n; ++e) {
      fx[s.r.conn[a * s.r.n + e]] += s.cf[2 * (a * s.r.n + e)];
      fy[s.r.conn[a * s.r.n + e]] += s.cf[2 * (a * s.r.n + e) + 1];
    }
  Real fmax = 0;
  for (Index i = 0; i < nn; ++i) fmax = std::max(fmax, std::hypot(fx[i], fy[i]));
  ASSERT_GT(fmax, 1.0);  // a real deformation
  const Real h = 1e-10;  // [m]: central difference error ~ h^2 W''' ~ 1e-8 relative
  for (Index i = 0; i < nn; i += 3) {
    for (int comp = 0; comp < 2; ++comp) {
      Real& q = comp == 0 ? s.m.nodes.x[i] : s.m.nodes.y[i];
      const Real q0 = q;
      q = q0 + h;
      const corotational::Energies ep = eval(s);
      q = q0 - h;
      const corotational::Energies em = eval(s);
      q = q0;
      const Real dw = ((ep.internal + ep.hourglass) - (em.internal + em.hourglass)) / (2 * h);
      const Real f = comp == 0 ? fx[i] : fy[i];
      // Tolerance: energy round-off (1e-16 x W / h with W ~ 1e-4 J) ~ 1e-10 N plus the
      // O(h^2) term; 1e-6 of the largest nodal force covers both with margin.
      EXPECT_NEAR(f, -dw, 1e-6 * fmax) << "node " << i << " comp " << comp;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, CorotationalTest,
                         ::testing::Values(ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3));

TEST(HourglassControl, HourglassModeCarriesItsEnergyOnly) {
  // One square quad; the pattern u = q (1, -1, 1, -1) in x is invisible to the
  // centre point (zero 1-point strain) and carries (1/2) k_hg q^2 (gamma . h = 1).
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = spec.ly = 1e-3;
  add_rectangle_body(m, spec);
  ElementReference r = build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
  const Real q = 1e-7, h[4] = {1, -1, 1, -1};
  for (int a = 0; a < 4; ++a) m.nodes.x[r.conn[a]] += q * h[a];
  std::vector<Real> cf(8);  // (fx, fy) per corner
  corotational::Energies en;
  element_forces(r, m.nodes.x.data(), m.nodes.y.data(), 0, 1, cf.data(), &en);
  EXPECT_NEAR(en.hourglass, 0.5 * r.k_hg[0] * q * q, 1e-9 * en.hourglass);
  EXPECT_LT(en.internal, 1e-12 * en.hourglass);
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(cf[2 * a], -r.k_hg[0] * q * r.gamma[a], 1e-9 * r.k_hg[0] * q);
}

}  // namespace
}  // namespace granfem
