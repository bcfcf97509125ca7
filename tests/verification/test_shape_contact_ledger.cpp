// The energy ledger through contacts of the paper's cornered grains (0.07 in^2,
// the scene builder's meshes), face on face at 1 m/s, each the small-scale
// case of a mechanism the stability battery's shape cases found:
// - two diamonds (60 degrees, 9 quads) with mu = 1: the faces ring normally
//   while their nodes stick and slip, so the cap mu f_n falls under held
//   forces at many nodes every step, and every contact opens with a spring
//   still loaded. Booking only the cap's plastic slip lost the energy both
//   release (shape_edge_on_edge, diamond, v = 1 m/s, mu = 1 stopped on the
//   balance alarm).
// - two triangles (12 quads), frictionless: a node pressed at the vertex
//   between two boundary segments of different penalty moved from one to the
//   other at unchanged depth, and the booked (1/2) k p^2 jumped (the
//   battery's triangle face-on-face cases: 1.5-2.9e-2).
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

struct GrainPair {
  Model m;
  Index a = 0, b = 0;
};

// Two grains of one mesh face on face: the face with outward normal angle
// `normal` (local frame), midpoint (mx, my) and distance h from the centroid
// turned towards the other grain, A on the left, B on the right, the
// midpoints level, a gap of 1 um, closing at v [m/s].
GrainPair face_on_face(const GrainMesh& mesh, Real normal, Real mx, Real my, Real h, Real v, const char* kind) {
  GrainPair d{steel_model()};
  const Real ta = -normal, tb = pi - normal;
  const auto mid_y = [&](Real t) { return std::sin(t) * mx + std::cos(t) * my; };
  const Real gap = 1e-6;
  d.a = add_grain(d.m, mesh, 0, 0, ta, ElementKind::quad4_1pt, 0, 0, kind);
  d.b = add_grain(d.m, mesh, 2 * h + gap, mid_y(ta) - mid_y(tb), tb, ElementKind::quad4_1pt, 0, 0, kind);
  for (Index body : {d.a, d.b})
    for (Index i = d.m.bodies[body].node_begin; i < d.m.bodies[body].node_end; ++i)
      d.m.nodes.vx[i] = body == d.a ? v / 2 : -v / 2;
  return d;
}

// The diamond's face from vertex (p, 0) to (0, q) (mesh_diamond's rhombus).
GrainPair diamonds_face_on_face(Real v) {
  const Real alpha = pi / 3;
  const Real s = std::sqrt(grain_area / std::sin(alpha));
  const Real p = s * std::cos(alpha / 2), q = s * std::sin(alpha / 2);
  return face_on_face(mesh_diamond(grain_area, alpha, 1, false), std::atan2(p, q), p / 2, q / 2, p * q / s, v,
                      "diamond");
}

// The equilateral triangle's bottom face (mesh_triangle: vertex 0 on +y), two
// boundary segments of unequal penalty in the builder's 12-quad mesh.
GrainPair triangles_face_on_face(Real v) {
  const Real a = std::sqrt(4 * grain_area / std::sqrt(3.0)), rc = a / std::sqrt(3.0);
  return face_on_face(mesh_triangle(grain_area, 1, false), -pi / 2, 0, -rc / 2, rc / 2, v, "triangle");
}

// Runs the pair through its contact (60 us: the approach, a contact of a
// few us, then apart) and returns the solver's ledger; [out] rebound: the
// separation speed over v.
struct PairRun {
  EnergyLedger e;
  Real rebound = 0;
  bool touched = false;
  Index active_at_end = 0;
};
PairRun run_pair(GrainPair& d, Real v, Real mu) {
  SolverSettings ss;
  ss.threads = 1;
  ContactSettings cs;
  if (mu > 0) cs.friction.push_back({0, 0, {mu, mu, 0}});
  ExplicitSolver solver(d.m, ss, cs);
  PairRun r;
  while (solver.time() < 6e-5) {
    solver.step();
    r.touched = r.touched || solver.contact()->stats().active_contacts > 0;
  }
  solver.update_energy();
  r.e = solver.energy();
  r.active_at_end = solver.contact()->stats().active_contacts;
  Real vax, vay, vbx, vby;
  solver.body_mean_velocity(d.a, vax, vay);
  solver.body_mean_velocity(d.b, vbx, vby);
  r.rebound = (vbx - vax) / v;
  return r;
}

TEST(ShapeContactLedger, DiamondFacesClosingWithFrictionBalance) {
  const Real v = 1.0;
  GrainPair d = diamonds_face_on_face(v);
  PairRun r;
  ASSERT_NO_THROW(r = run_pair(d, v, 1.0));
  std::printf("diamond faces, mu = 1: balance error %.3e, friction %.3e J/m of %.3e, rebound %.3f\n",
              r.e.balance_error(), r.e.friction_dissipated, r.e.max_energy_seen, r.rebound);
  ASSERT_TRUE(r.touched);
  EXPECT_EQ(r.active_at_end, 0) << "still in contact: the case must end apart";
  EXPECT_GT(r.rebound, 0) << "the grains must rebound";
  EXPECT_GT(r.e.friction_dissipated, 0);
  // Measured 1.34e-3 (with the cap-only friction ledger: 3.9e-2); the bound
  // leaves 20 % for other compilers' round-off in a contact of ~25 steps.
  EXPECT_LT(r.e.balance_error(), 1.6e-3);
}

TEST(ShapeContactLedger, TriangleFacesClosingAcrossUnequalSegmentsBalance) {
  // Frictionless: only the penalty's energy. Nodes pressed at the vertex
  // between the face's two segments move from one to the other during the
  // contact; with the penalty of whichever face was nearest, the booked
  // energy jumped there. A contact now keeps its onset's penalty.
  const Real v = 1.0;
  GrainPair d = triangles_face_on_face(v);
  PairRun r;
  ASSERT_NO_THROW(r = run_pair(d, v, 0.0));
  std::printf("triangle faces, mu = 0: balance error %.3e of %.3e J/m, rebound %.3f\n", r.e.balance_error(),
              r.e.max_energy_seen, r.rebound);
  ASSERT_TRUE(r.touched);
  EXPECT_EQ(r.active_at_end, 0);
  EXPECT_GT(r.rebound, 0);
  // Measured 6.8e-4 (1.19e-2 with the nearest face's penalty); 8.2e-4
  // leaves 20 % for round-off. What remains is mostly the penalty's onset
  // cost (up to k (v dt)^2 / 8 per node, test_wall_work_ledger).
  EXPECT_LT(r.e.balance_error(), 8.2e-4);
}

}  // namespace
}  // namespace granfem
