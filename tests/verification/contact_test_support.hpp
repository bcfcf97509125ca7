// Shared set-up for the contact verification tests: steel models, disks from
// the scene helper's mesh_round, body momentum. Header only (each test file is
// its own executable).
#pragma once
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "solver/activity/grain_modes.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/model/model.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::contact_test {

// The internal forces of one block's elements (reference r, quad4 corners) at
// positions x, y, gathered to n_nodes nodes: a one-block model's stiffness
// probe for build_grain_modes. r is read when called: it must outlive the
// function.
inline BodyForceFunction block_force_function(const ElementReference& r, Index n_nodes) {
  return [&r, n_nodes](Index, const Real* x, const Real* y, Real* fx, Real* fy) {
    std::vector<Real> cf(2 * 4 * r.n, 0.0);
    element_forces(r, x, y, 0, r.n, cf.data(), nullptr);
    std::fill(fx, fx + n_nodes, 0.0);
    std::fill(fy, fy + n_nodes, 0.0);
    for (int a = 0; a < 4; ++a)
      for (Index e = 0; e < r.n; ++e) {
        fx[r.conn[a * r.n + e]] += cf[2 * (a * r.n + e)];
        fy[r.conn[a * r.n + e]] += cf[2 * (a * r.n + e) + 1];
      }
  };
}

// The paper's steel (Kabir & Lovell 2008): E 210 GPa, nu 0.294, rho 7850.
inline Model steel_model(Real nu = 0.294) {
  Model m;
  m.plane = PlaneMode::plane_strain;
  m.materials = {LinearElastic{210e9, nu, 7850.0}};
  return m;
}

// The paper's grain area 0.07 in^2 [m^2].
constexpr Real grain_area = 4.516e-5;

// Adds a round grain with body velocity (vx, vy) [m/s]; returns the body id.
inline Index add_disk(Model& m, Real cx, Real cy, Real vx, Real vy, int refine = 1, Index group = 0) {
  const GrainMesh mesh = mesh_round(grain_area, refine);
  const Index b = add_grain(m, mesh, cx, cy, 0.0, ElementKind::quad4_1pt, 0, group, "round");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
  return b;
}

// Sum of m v over all nodes [kg m/s per m] ([out] px, py).
inline void total_momentum(const Model& m, Real& px, Real& py) {
  px = py = 0;
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    px += m.nodes.mass[i] * m.nodes.vx[i];
    py += m.nodes.mass[i] * m.nodes.vy[i];
  }
}

// The rigid floor y = 0 (normal +y), "bottom", sliding along x at vx [m/s].
inline RigidWall floor_wall(Real vx = 0) {
  RigidWall w;
  w.name = "bottom";
  w.px = 0;
  w.py = 0;
  w.nx = 0;
  w.ny = 1;
  w.vx = vx;
  return w;
}

inline Real body_mass(const Model& m, Index b) {
  Real s = 0;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) s += m.nodes.mass[i];
  return s;
}

// A 64-element steel disk moving at the paper's wall speed, spinning at `spin`
// (5 rad/s: the paper cell's U / R), with a random elastic velocity field of
// `amplitude` m/s on top (the ringing a collision leaves: a 1.8 cm/s impact
// with restitution 0.99 leaves vibration velocities of order 1e-3 m/s).
inline void ringing_disk(Model& m, Real amplitude, Real spin = 5.0) {
  add_disk(m, 0, 0, 0.01778, 0);
  const Body& b = m.bodies[0];
  Real cx = 0, cy = 0, n = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    cx += m.nodes.x[i];
    cy += m.nodes.y[i];
    n += 1;
  }
  cx /= n;
  cy /= n;
  std::mt19937_64 rng(5);
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    const Real rx = static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5;
    const Real ry = static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5;
    m.nodes.vx[i] += -spin * (m.nodes.y[i] - cy) + amplitude * rx;
    m.nodes.vy[i] += spin * (m.nodes.x[i] - cx) + amplitude * ry;
  }
}

}  // namespace granfem::contact_test
