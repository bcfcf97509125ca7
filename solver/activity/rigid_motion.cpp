#include "solver/activity/rigid_motion.hpp"

#include <algorithm>
#include <cmath>

namespace granfem {

RigidState fit_rigid_motion(const Model& model, Index b) {
  const Nodes& n = model.nodes;
  const Body& body = model.bodies[b];
  RigidState s;
  Real mx0 = 0, my0 = 0, mx = 0, my = 0, px = 0, py = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real m = n.mass[i];
    s.mass += m;
    mx0 += m * n.x0[i];
    my0 += m * n.y0[i];
    mx += m * n.x[i];
    my += m * n.y[i];
    px += m * n.vx[i];
    py += m * n.vy[i];
  }
  s.cx0 = mx0 / s.mass;
  s.cy0 = my0 / s.mass;
  s.cx = mx / s.mass;
  s.cy = my / s.mass;
  s.vx = px / s.mass;
  s.vy = py / s.mass;
  // 2D Kabsch: the rotation minimising sum m |q - R P|^2 has
  // tan(theta) = sum m (P x q) / sum m (P . q)  (P reference, q current arms).
  Real dot = 0, cross = 0, ang = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real m = n.mass[i];
    const Real Px = n.x0[i] - s.cx0, Py = n.y0[i] - s.cy0;
    const Real qx = n.x[i] - s.cx, qy = n.y[i] - s.cy;
    dot += m * (Px * qx + Py * qy);
    cross += m * (Px * qy - Py * qx);
    s.inertia += m * (Px * Px + Py * Py);
    s.radius = std::max(s.radius, std::hypot(Px, Py));
    // angular momentum about the mass centre
    ang += m * (qx * (n.vy[i] - s.vy) - qy * (n.vx[i] - s.vx));
  }
  s.theta = std::atan2(cross, dot);
  s.omega = s.inertia > 0 ? ang / s.inertia : 0;
  return s;
}

Real rigid_kinetic_energy(const RigidState& s) {
  return 0.5 * s.mass * (s.vx * s.vx + s.vy * s.vy) + 0.5 * s.inertia * s.omega * s.omega;
}

Real relative_kinetic_energy(const Model& model, Index b, const RigidState& s) {
  const Nodes& n = model.nodes;
  const Body& body = model.bodies[b];
  Real e = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real qx = n.x[i] - s.cx, qy = n.y[i] - s.cy;
    const Real dvx = n.vx[i] - (s.vx - s.omega * qy);
    const Real dvy = n.vy[i] - (s.vy + s.omega * qx);
    e += 0.5 * n.mass[i] * (dvx * dvx + dvy * dvy);
  }
  return e;
}

void place_rigid_body(Model& model, Index b, const RigidState& s, Real dt_half_back) {
  Nodes& n = model.nodes;
  const Body& body = model.bodies[b];
  const Real c = std::cos(s.theta), sn = std::sin(s.theta);
  // Velocity arms at t - dt/2: the body was rotated by omega dt/2 less.
  const Real back = -s.omega * dt_half_back;
  const Real cb = std::cos(s.theta + back), sb = std::sin(s.theta + back);
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real Px = n.x0[i] - s.cx0, Py = n.y0[i] - s.cy0;
    n.x[i] = s.cx + c * Px - sn * Py;
    n.y[i] = s.cy + sn * Px + c * Py;
    const Real rx = cb * Px - sb * Py, ry = sb * Px + cb * Py;
    n.vx[i] = s.vx - s.omega * ry;
    n.vy[i] = s.vy + s.omega * rx;
  }
}

}  // namespace granfem
