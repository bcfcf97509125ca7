// A plane-strain dilatational wave through an unstructured Gmsh quad mesh
// (mesh_outline, Blossom-recombined, nodes of 3 to 5 corners: the outline
// grains' mesh and the wide padded gather) arrives at the plane-strain wave
// speed c = 5,952 m/s within the structured mesh's tolerance, and within half
// an element's travel of the structured mesh of the same element size in the
// same set-up.
//
// Set-up as test_dilatational_wave: a steel strip 0.1 m x 1 mm, every node
// held at vy = 0 (uniaxial strain: a P-wave), the left end driven at vx = v0,
// the right end free; the arrival is the first time the free end's velocity
// (mean over its nodes) reaches v0, half the reflected jump to 2 v0,
// interpolated between half steps. Expected L / c. Both meshes have elements
// of 0.25 mm (400 along the strip): the structured one 400 x 4 quads, the
// unstructured one Gmsh's at size 0.25 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {
namespace {

constexpr Real kLx = 0.1, kLy = 1e-3, kH = 2.5e-4, kV0 = 1.0;  // [m], [m], [m], [m/s]

// Holds every node at vy = 0 and drives the nodes at x = x_min at v0; returns
// the nodes at x = x_max.
std::vector<Index> confine_and_drive(Model& model) {
  Nodes& nd = model.nodes;
  Real x_min = nd.x0[0], x_max = nd.x0[0];
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    x_min = std::min(x_min, nd.x0[i]);
    x_max = std::max(x_max, nd.x0[i]);
  }
  const Real tol = 1e-9 * kLx;  // Gmsh's nodes on an edge lie on it to rounding
  std::vector<Index> far;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    PrescribedVelocity p;
    p.node = i;
    p.fix_y = true;
    if (nd.x0[i] < x_min + tol) {
      p.fix_x = true;
      p.vx = kV0;
    }
    model.prescribed.push_back(p);
    if (nd.x0[i] > x_max - tol) far.push_back(i);
  }
  return far;
}

// Arrival time / (L / c) of the front at the free end.
Real arrival_ratio(Model& model) {
  const std::vector<Index> far = confine_and_drive(model);
  SolverSettings settings;
  settings.threads = 1;
  ExplicitSolver solver(model, settings);
  const Real t_expected = kLx / dilatational_wave_speed(LinearElastic{}, PlaneMode::plane_strain);
  EXPECT_GT(t_expected / solver.dt(), 100);  // validity: the step resolves the travel
  Real v_prev = 0, t_prev = 0;
  while (solver.time() < 1.5 * t_expected) {
    solver.step();
    Real v = 0;
    for (Index i : far) v += model.nodes.vx[i];
    v /= static_cast<Real>(far.size());
    const Real t = solver.time() - 0.5 * solver.dt();  // v is the velocity at t - dt/2
    if (v >= kV0) return (t_prev + (t - t_prev) * (kV0 - v_prev) / (v - v_prev)) / t_expected;
    v_prev = v;
    t_prev = t;
  }
  ADD_FAILURE() << "front never reached the far end";
  return 0;
}

TEST(UnstructuredWave, GmshQuadMeshArrivesAtThePlaneStrainSpeedWithinTheStructuredMeshsError) {
  Model structured;
  structured.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = kLx;
  spec.ly = kLy;
  spec.nx = static_cast<int>(std::lround(kLx / kH));
  spec.ny = static_cast<int>(std::lround(kLy / kH));
  add_rectangle_body(structured, spec);
  const Real r_structured = arrival_ratio(structured);

  const Outline strip = {{-kLx / 2, -kLy / 2}, {kLx / 2, -kLy / 2}, {kLx / 2, kLy / 2}, {-kLx / 2, kLy / 2}};
  const GrainMesh mesh = mesh_outline(strip, kH, true, "strip");
  Model unstructured;
  unstructured.materials = {LinearElastic{}};
  add_grain(unstructured, mesh, 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "outline");
  // Validity: the mesh is unstructured (some node with other than 4 corners
  // inside), of about the structured one's count.
  std::vector<int> corners(mesh.n_nodes(), 0);
  for (Index k : mesh.conn) ++corners[k];
  int irregular = 0;
  for (Index i = 0; i < mesh.n_nodes(); ++i) {
    const bool inside = std::abs(mesh.x[i]) < kLx / 2 - 1e-9 && std::abs(mesh.y[i]) < kLy / 2 - 1e-9;
    irregular += inside && corners[i] != 4;
  }
  ASSERT_GT(irregular, 0);
  const Real r_unstructured = arrival_ratio(unstructured);
  std::printf("wave: structured %d quads, ratio %.5f; unstructured %d quads (%d irregular nodes), ratio %.5f\n",
              static_cast<int>(structured.n_elements()), r_structured, static_cast<int>(mesh.n_elements()), irregular,
              r_unstructured);
  // Both within the 1 % the structured strip is held to (test_dilatational_wave;
  // measured 1.0029 structured, 1.0036 unstructured), and the two arrivals
  // within half an element's travel of each other (kH / 2 / kLx = 0.125 % of
  // the travel time; measured 0.076 %): the unstructured mesh's irregular
  // nodes and its finer elements near them shift the front by less than one
  // element.
  EXPECT_NEAR(r_structured, 1, 0.01);
  EXPECT_NEAR(r_unstructured, 1, 0.01);
  EXPECT_NEAR(r_unstructured, r_structured, kH / 2 / kLx);
}

}  // namespace
}  // namespace granfem
