// Shared set-up for the contact verification tests: steel models, disks from
// the scene helper's mesh_round, body momentum. Header only (each test file is
// its own executable).
#pragma once
#include <cmath>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/model/model.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::contact_test {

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

}  // namespace granfem::contact_test
