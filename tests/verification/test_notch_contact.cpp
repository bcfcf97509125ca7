// A concave outline grain's notch catching another grain's corner: a
// five-notch star (shape outline, its default Gmsh mesh) at rest, struck in
// one notch by a diamond's 60 deg corner at 1 m/s beside or along the notch's
// bisector, frictionless. Node-to-segment contact runs both ways (each grain's nodes
// against the other's segments), so a corner inside a reflex notch is held by
// the notch's two flanks. Required: the energy ledger closes as for a convex
// impact, the corner never passes through a flank (no pass-through event, and
// no diamond node inside the star's outline deeper than the penalty's
// penetration), and the diamond comes back out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/mesh/outline_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

Outline star_outline() {
  Outline p;
  for (int k = 0; k < 10; ++k) {
    const Real r = k % 2 ? 0.55 : 1.0;
    p.push_back({r * std::cos(pi / 2 + pi * k / 5), r * std::sin(pi / 2 + pi * k / 5)});
  }
  return p;
}

// Whether (x, y) lies inside the closed polygon (even-odd rule).
bool inside(const std::vector<Real>& px, const std::vector<Real>& py, Real x, Real y) {
  bool in = false;
  for (std::size_t i = 0, j = px.size() - 1; i < px.size(); j = i++)
    if ((py[i] > y) != (py[j] > y) && x < (px[j] - px[i]) * (y - py[i]) / (py[j] - py[i]) + px[i]) in = !in;
  return in;
}

// Distance from (x, y) to the closed polygon's boundary [m].
Real distance_to_boundary(const std::vector<Real>& px, const std::vector<Real>& py, Real x, Real y) {
  Real d = 1e30;
  for (std::size_t i = 0, j = px.size() - 1; i < px.size(); j = i++) {
    const Real ex = px[i] - px[j], ey = py[i] - py[j];
    const Real t = std::clamp(((x - px[j]) * ex + (y - py[j]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    d = std::min(d, std::hypot(x - px[j] - t * ex, y - py[j] - t * ey));
  }
  return d;
}

// One impact of the diamond's corner into the star's notch, `off` [m] beside
// the notch's bisector; what the checks below read.
struct NotchHit {
  Step first = -1, last = -1;  // contact steps
  Real deepest = 0;            // deepest diamond node inside the star [m]
  Real balance = 0, outward = 0;
  ContactStats stats;
};

NotchHit hit_notch(Real off) {
  Model m = steel_model();
  GrainKindSpec star;
  star.shape = GrainShape::outline;
  star.outline = star_outline();
  const GrainMesh star_mesh = make_grain_mesh(star, grain_area, 0, MeshQualityLimits{});
  const Index a = add_grain(m, star_mesh, 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "outline");
  // The notch at 342 deg (corner 9 of the normalised outline: kept as a mesh
  // node, its bend is far above coarsening's 40 deg).
  const Outline sn = normalise_outline(star.outline, grain_area);
  const Real nx = sn[9][0], ny = sn[9][1];
  const Real dir = std::atan2(ny, nx);  // the notch's bisector, outward
  const Real dx = std::cos(dir), dy = std::sin(dir);
  // The diamond's acute corner at local (-p, 0): rotated by `dir` it points
  // into the notch; 0.2 mm of gap before contact.
  const GrainMesh diamond = mesh_diamond(grain_area, pi / 3, 1, false);
  Real p = 0;
  for (Index i = 0; i < diamond.n_nodes(); ++i) p = std::max(p, -diamond.x[i]);
  const Real gap = 2e-4, speed = 1.0;
  const Index b = add_grain(m, diamond, nx + dx * (p + gap) - dy * off, ny + dy * (p + gap) + dx * off, dir,
                            ElementKind::quad4_1pt, 0, 0, "diamond");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = -speed * dx;
    m.nodes.vy[i] = -speed * dy;
  }
  SolverSettings ss;
  ss.threads = 1;
  ss.damping_alpha = 0;
  ContactSettings cs;  // frictionless, undamped, default penalty
  ExplicitSolver solver(m, ss, cs);

  // The star's boundary loop in model node ids.
  std::vector<Index> loop = mesh_boundary_loop(star_mesh);
  for (Index& i : loop) i += m.bodies[a].node_begin;
  std::vector<Real> px(loop.size()), py(loop.size());
  NotchHit h;
  const Real t_end = 4e-4 + gap / speed;
  while (solver.time() < t_end) {
    solver.step();
    if (solver.contact()->stats().active_contacts > 0) {
      if (h.first < 0) h.first = solver.step_count();
      h.last = solver.step_count();
    }
    if (h.first < 0 || solver.step_count() % 10 != 0) continue;
    const Nodes& nd = solver.current_nodes();
    for (std::size_t k = 0; k < loop.size(); ++k) {
      px[k] = nd.x[loop[k]];
      py[k] = nd.y[loop[k]];
    }
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i)
      if (inside(px, py, nd.x[i], nd.y[i]))
        h.deepest = std::max(h.deepest, distance_to_boundary(px, py, nd.x[i], nd.y[i]));
  }
  solver.update_energy();
  h.stats = solver.contact()->stats();
  Real vx_a, vy_a, vx_b, vy_b;
  solver.body_mean_velocity(a, vx_a, vy_a);
  solver.body_mean_velocity(b, vx_b, vy_b);
  h.balance = solver.energy().balance_error();
  // Separation speed along the bisector: equal masses, so a head-on elastic
  // hit leaves the diamond nearly at rest and the star moving off.
  h.outward = (vx_b - vx_a) * dx + (vy_b - vy_a) * dy;
  std::printf(
      "notch contact %.0e m off the bisector: %lld contact steps, max penetration %.3e m (%.3f of the element), "
      "deepest node inside %.3e m, balance error %.3e, separation speed after %.3f m/s\n",
      off, static_cast<long long>(h.last - h.first), h.stats.max_penetration, h.stats.max_penetration_rel, h.deepest,
      h.balance, h.outward);
  return h;
}

// Validity and the requirements of one hit; balance_bound as measured.
void expect_held(const NotchHit& h, Real balance_bound) {
  // Validity: the corner met the notch, over enough steps to resolve it, and
  // the contact ended.
  ASSERT_GE(h.first, 0) << "the diamond never touched the star";
  ASSERT_GT(h.last - h.first, 20);
  ASSERT_EQ(h.stats.active_contacts, 0) << "still in contact at the end";
  EXPECT_EQ(h.stats.pass_through_events, 0) << h.stats.last_pass_through;
  // No diamond node inside the star deeper than the penalty's penetration
  // (measured: equal to it, 1.5-2.0 um, 0.3 % of the element); a node
  // through a flank would be a whole element deep.
  EXPECT_LE(h.deepest, 1.01 * h.stats.max_penetration);
  EXPECT_LT(h.stats.max_penetration_rel, 0.01);
  // They separate: frictionless and elastic, the grains part at nearly the
  // approach speed (measured 0.94-0.99 m/s; the rest stays in vibration and
  // spin).
  EXPECT_GT(h.outward, 0.9);
  EXPECT_LT(h.balance, balance_bound);
}

// 0.3 mm off the bisector: the corner lands on a flank 0.3 mm from the
// notch's vertex and slides into the vertex (frictionless).
TEST(NotchContact, StarNotchCatchesADiamondCornerConservingEnergyWithoutPassThrough) {
  // The energy ledger: measured 1.7e-5; the convex impacts' bound is 1e-3
  // (test_oblique_impact), here 1e-4.
  expect_held(hit_notch(3e-4), 1e-4);
}

// Exactly on the bisector the corner node is driven onto the notch's vertex
// node, and just beside it into the cone behind the vertex where the node's
// foot on either flank lies beyond the vertex: there the vertex itself is the
// closest boundary point (segment_slots.cpp, reflex_vertex). Without it the
// corner went unresisted into that cone and the energy alarm tripped at onset
// (imbalance 0.66 of the energy scale, at 0 and 1 um off).
TEST(NotchContact, ACornerDrivenOntoTheNotchsVertexIsHeldByTheVertex) {
  // Measured 4.9e-6 on the bisector, 1.4e-5 at -1 um, 1.7e-4 at 1 um, 6.3e-4
  // at 3 um (the corner's force turns around the vertex within a few steps):
  // the convex impacts' bound, 1e-3 (test_oblique_impact).
  for (const Real off : {0.0, -1e-6, 1e-6, 3e-6}) expect_held(hit_notch(off), 1e-3);
}

}  // namespace
}  // namespace granfem
