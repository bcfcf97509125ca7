// Rigid-body motion of one grain: the mass-weighted best rigid fit of its
// nodes (2D Kabsch / Procrustes), its rigid velocity field, the energy of its
// motion relative to that field, and exact free-flight placement.
//
// A grain that touches nothing moves as a rigid body exactly (no forces act:
// linear and angular momentum are constant, so c(t) = c0 + V t and
// theta(t) = theta0 + omega t). solver/activity/ uses this to advance
// quiescent grains without any element kernel.
#pragma once
#include <span>

#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// Rigid state of one body. The rigid placement of node i is
//   x_i = cx + R(theta) (X_i - CX0),   v_i = V + omega e_z x (x_i - c)
// with X_i the reference coordinates and CX0 the reference mass centre.
struct RigidState {
  Real cx = 0, cy = 0;    // mass centre now [m]
  Real cx0 = 0, cy0 = 0;  // mass centre of the reference configuration [m]
  Real theta = 0;         // rotation from the reference configuration [rad]
  Real vx = 0, vy = 0;    // mass-centre velocity [m/s]
  Real omega = 0;         // angular velocity [rad/s]
  Real mass = 0;          // [kg/m]
  Real inertia = 0;       // polar moment about the mass centre, sum m |X - CX0|^2 [kg m^2/m]
  Real radius = 0;        // bounding radius about the mass centre [m]
};

// Best rigid fit of body `b` at positions x (time t_n) and velocities v
// (any time level: the fit is of the field given). Conserves the body's linear
// momentum exactly and its angular momentum about the mass centre: omega =
// L / I with I the (rotation-invariant) reference polar moment.
// [in] model: nodes' masses must be assembled.
RigidState fit_rigid_motion(const Model& model, Index b);

// Kinetic energy of the rigid field, (1/2) M |V|^2 + (1/2) I omega^2 [J/m].
Real rigid_kinetic_energy(const RigidState& s);

// Kinetic energy of the body's nodes minus that of its rigid fit: the energy of
// the motion relative to the rigid-body motion (vibration) [J/m]. >= 0 up to
// round-off (the rigid field is the mass-weighted projection).
Real relative_kinetic_energy(const Model& model, Index b, const RigidState& s);

// Writes the rigid placement of body b: positions at the state's time, and
// node velocities rotated back by half a step (central differences hold
// velocities at t - dt/2): v_i = V + omega e_z x R(-omega dt/2) r_i.
// [out] model.nodes.x, y, vx, vy of body b.
void place_rigid_body(Model& model, Index b, const RigidState& s, Real dt_half_back);

// Advances a free rigid body by dt exactly.
inline void advance_free_flight(RigidState& s, Real dt) {
  s.cx += s.vx * dt;
  s.cy += s.vy * dt;
  s.theta += s.omega * dt;
}

}  // namespace granfem
