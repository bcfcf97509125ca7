// Reference data of the element kernels: the gradients reproduce constant and
// linear fields exactly, the weights integrate the area exactly, the
// Flanagan-Belytschko gamma vectors are blind to rigid and linear fields, and
// the lumped masses add up to rho A t. Degenerate elements are refused by id.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/elements/lumped_mass.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

Model distorted(ElementKind kind) {
  Model m;
  m.materials = {LinearElastic{}};
  m.thickness = 0.02;
  RectangleMeshSpec s;
  s.lx = 3e-3;
  s.ly = 2e-3;
  s.nx = 6;
  s.ny = 4;
  s.kind = kind;
  s.distortion = 0.2;
  add_rectangle_body(m, s);
  return m;
}

class ElementReferenceTest : public ::testing::TestWithParam<ElementKind> {};

TEST_P(ElementReferenceTest, GradientsReproduceConstantAndLinearFields) {
  Model m = distorted(GetParam());
  const ElementReference r = build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
  // sum_a grad N_a = 0 (constants) and sum_a X_a (x) grad N_a = I (linear fields),
  // to round-off: 1e-12 relative to |grad N| ~ 1/h ~ 2e3 1/m.
  for (int p = 0; p < r.npt; ++p)
    for (Index e = 0; e < r.n; ++e) {
      Real sx = 0, sy = 0, xx = 0, xy = 0, yx = 0, yy = 0, scale = 0;
      for (int a = 0; a < r.npe; ++a) {
        const Real gx = r.gx[(p * r.npe + a) * r.n + e], gy = r.gy[(p * r.npe + a) * r.n + e];
        const Index node = r.conn[a * r.n + e];
        sx += gx;
        sy += gy;
        xx += m.nodes.x0[node] * gx;
        xy += m.nodes.x0[node] * gy;
        yx += m.nodes.y0[node] * gx;
        yy += m.nodes.y0[node] * gy;
        scale = std::max(scale, std::abs(gx) + std::abs(gy));
      }
      EXPECT_NEAR(sx, 0, 1e-12 * scale);
      EXPECT_NEAR(sy, 0, 1e-12 * scale);
      EXPECT_NEAR(xx, 1, 1e-12);
      EXPECT_NEAR(xy, 0, 1e-12);
      EXPECT_NEAR(yx, 0, 1e-12);
      EXPECT_NEAR(yy, 1, 1e-12);
    }
}

TEST_P(ElementReferenceTest, WeightsIntegrateTheAreaAndMassesAddUp) {
  Model m = distorted(GetParam());
  const ElementReference r = build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
  Real area = 0;
  for (Real w : r.wt) area += w;
  // Interior nodes moved inside the rectangle: the total area is unchanged.
  EXPECT_NEAR(area, 3e-3 * 2e-3 * m.thickness, 1e-12 * area);
  assemble_lumped_mass(m, {r});
  Real mass = 0;
  for (Real mi : m.nodes.mass) {
    EXPECT_GT(mi, 0);
    mass += mi;
  }
  EXPECT_NEAR(mass, 7850 * 3e-3 * 2e-3 * m.thickness, 1e-12 * mass);
}

TEST_P(ElementReferenceTest, DegenerateElementRefusedById) {
  Model m = distorted(GetParam());
  // Fold the last element: reflect its top-right corner (node 2 of the last cell,
  // the mesh corner) through its bottom-left one. Quads: that corner belongs to
  // the last element (23) only; tri3: to both triangles of the last cell, of
  // which 46 is checked first.
  const ElementBlock& b = m.blocks[0];
  const int npe = nodes_per_element(b.kind);
  const Index last = b.kind == ElementKind::tri3 ? b.n_elements() - 2 : b.n_elements() - 1;
  const Index n0 = b.conn[last * npe + 0], n2 = b.conn[last * npe + 2];
  m.nodes.x0[n2] = 2 * m.nodes.x0[n0] - m.nodes.x0[n2];
  m.nodes.y0[n2] = 2 * m.nodes.y0[n0] - m.nodes.y0[n2];
  try {
    build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
    FAIL() << "inverted element accepted";
  } catch (const SceneError& e) {
    const std::string expect = "element " + std::to_string(last) + " (body 0)";
    EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ElementReferenceTest,
                         ::testing::Values(ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3));

TEST(HourglassBaseVectors, OrthogonalToRigidAndLinearFields) {
  Model m = distorted(ElementKind::quad4_1pt);
  const ElementReference r = build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
  for (Index e = 0; e < r.n; ++e) {
    Real g1 = 0, gx = 0, gy = 0, gh = 0;
    const Real h[4] = {1, -1, 1, -1};
    for (int a = 0; a < 4; ++a) {
      const Real g = r.gamma[a * r.n + e];
      const Index node = r.conn[a * r.n + e];
      g1 += g;
      gx += g * m.nodes.x0[node];
      gy += g * m.nodes.y0[node];
      gh += g * h[a];
    }
    EXPECT_NEAR(g1, 0, 1e-14);
    EXPECT_NEAR(gx, 0, 1e-17);  // |gamma| ~ 1/4, |X| ~ 3e-3 m: round-off ~1e-19
    EXPECT_NEAR(gy, 0, 1e-17);
    EXPECT_GT(gh, 0.5);  // and it does see the hourglass pattern (= 1 for parallelograms)
    EXPECT_GT(r.k_hg[e], 0);
  }
}

TEST(StableStep, SquareQuadOnePointMatchesClosedForm) {
  // A square 1-point quad with lumped masses rho h^2 t / 4: the largest
  // frequency of its 1-point stiffness is the dilatation mode,
  // omega^2 = 8 (lambda + mu) / (rho h^2), plus the hourglass part
  // k |gamma|^2 / m = 0.05 (lambda + 2 mu) 4 / (rho h^2) (c_hg = 0.1), by Weyl's bound.
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.lx = s.ly = 1e-3;
  add_rectangle_body(m, s);
  const ElementReference r = build_element_reference(m.blocks[0], m.nodes, LinearElastic{}, m.plane, m.thickness, 0.1);
  const PlaneLame l = plane_lame(LinearElastic{}, m.plane);
  const Real h = 1e-3, rho = 7850;
  const Real w2 = (8 * (l.lambda + l.mu) + 0.2 * (l.lambda + 2 * l.mu)) / (rho * h * h);
  EXPECT_NEAR(r.omega_max[0], std::sqrt(w2), 1e-12 * std::sqrt(w2));
}

}  // namespace
}  // namespace granfem
