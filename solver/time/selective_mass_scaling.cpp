// Selective mass scaling per body (see selective_mass_scaling.hpp for the
// added mass matrix and why the rigid modes, centripetal part included, are
// left untouched).
#include "solver/time/selective_mass_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "solver/core/errors.hpp"

namespace granfem {
namespace {

// Mass-weighted rigid fit of one body: mass, centroid, polar inertia about it.
struct BodyFrame {
  Real m = 0, xc = 0, yc = 0, j = 0;  // [kg], [m], [m], [kg m^2]
};

BodyFrame body_frame(const Nodes& nd, const Body& b) {
  BodyFrame f;
  Real mx = 0, my = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    f.m += nd.mass[i];
    mx += nd.mass[i] * nd.x[i];
    my += nd.mass[i] * nd.y[i];
  }
  f.xc = mx / f.m;
  f.yc = my / f.m;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
    f.j += nd.mass[i] * (rx * rx + ry * ry);
  }
  return f;
}

// Rigid fit of a velocity field on a body: v_c = sum m v / m, w = sum m r x v / J.
void rigid_velocity(const Nodes& nd, const Body& b, const BodyFrame& f, const Real* vx, const Real* vy, Real& vcx,
                    Real& vcy, Real& w) {
  Real px = 0, py = 0, l = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
    px += nd.mass[i] * vx[i];
    py += nd.mass[i] * vy[i];
    l += nd.mass[i] * (rx * vy[i] - ry * vx[i]);
  }
  vcx = px / f.m;
  vcy = py / f.m;
  w = l / f.j;
}

}  // namespace

SelectiveMassScaling::SelectiveMassScaling(const Model& model, Real beta) : beta_(beta) {
  if (!(beta >= 1) || !std::isfinite(beta)) throw Error("selective mass scaling: beta must be finite and >= 1 [-]");
  const Nodes& nd = model.nodes;
  if (model.n_bodies() == 0) throw Error("selective mass scaling: the model has no bodies");
  for (const PrescribedVelocity& p : model.prescribed)
    throw Error("selective mass scaling: node " + std::to_string(p.node) + " (body " +
                std::to_string(nd.body.empty() ? -1 : nd.body[p.node]) +
                ") has a prescribed velocity; use uniform mass scaling for such models");
  Real trace_m = 0, trace_mp = 0;
  for (Index id = 0; id < model.n_bodies(); ++id) {
    const Body& b = model.bodies[id];
    if (b.node_end - b.node_begin < 3)
      throw Error("selective mass scaling: body " + std::to_string(id) +
                  " has fewer than 3 nodes (no rigid rotation fit)");
    const BodyFrame f = body_frame(nd, b);
    for (Index i = b.node_begin; i < b.node_end; ++i) {
      const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
      // diag(M P) over the x and y dofs of node i: m_i^2 (2/m + r_i^2/J).
      trace_mp += nd.mass[i] * nd.mass[i] * (2 / f.m + (rx * rx + ry * ry) / f.j);
      trace_m += 2 * nd.mass[i];
    }
  }
  added_fraction_ = (beta - 1) * (trace_m - trace_mp) / trace_m;
}

void SelectiveMassScaling::effective_forces(const Model& model, Real dt, const Real* fx, const Real* fy,
                                            std::vector<Real>& ex, std::vector<Real>& ey, int threads) const {
  const Nodes& nd = model.nodes;
  ex.resize(nd.mass.size());
  ey.resize(nd.mass.size());
  const Real inv_beta = 1 / beta_;
  const Index nb = model.n_bodies();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (Index id = 0; id < nb; ++id) {
    const Body& b = model.bodies[id];
    const BodyFrame f = body_frame(nd, b);
    Real vcx, vcy, w;
    rigid_velocity(nd, b, f, nd.vx.data(), nd.vy.data(), vcx, vcy, w);
    // Central differences turn an exact rotation by theta per step into
    // v^{n-1/2} with a fitted w = sin(theta)/dt and the radial acceleration
    // 2 (1 - cos theta) / dt^2 = 2 s^2 / ((1 + sqrt(1 - s^2)) dt^2), s = w dt.
    const Real s = std::clamp(w * dt, Real(-1), Real(1));
    const Real wd2 = 2 * s * s / ((1 + std::sqrt(1 - s * s)) * dt * dt);
    Real fsx = 0, fsy = 0, torque = 0;
    for (Index i = b.node_begin; i < b.node_end; ++i) {
      const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
      fsx += fx[i];
      fsy += fy[i];
      torque += rx * fy[i] - ry * fx[i];
    }
    const Real acx = fsx / f.m, acy = fsy / f.m, alpha = torque / f.j;
    for (Index i = b.node_begin; i < b.node_end; ++i) {
      const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
      // Rigid acceleration field a_c + alpha x r - w_d^2 r at node i [m/s^2].
      const Real arx = acx - alpha * ry - wd2 * rx;
      const Real ary = acy + alpha * rx - wd2 * ry;
      const Real m = nd.mass[i];
      // a = a_rigid + (f/m - a_rigid)/beta, stored as the force m a [N].
      ex[i] = m * arx + (fx[i] - m * arx) * inv_beta;
      ey[i] = m * ary + (fy[i] - m * ary) * inv_beta;
    }
  }
}

Real SelectiveMassScaling::added_kinetic_energy(const Model& model, const Real* vax, const Real* vay, const Real* vbx,
                                                const Real* vby) const {
  const Nodes& nd = model.nodes;
  Real sum = 0;
  for (Index id = 0; id < model.n_bodies(); ++id) {  // serial, body order: deterministic
    const Body& b = model.bodies[id];
    const BodyFrame f = body_frame(nd, b);
    Real ax, ay, aw, bx, by, bw;
    rigid_velocity(nd, b, f, vax, vay, ax, ay, aw);
    rigid_velocity(nd, b, f, vbx, vby, bx, by, bw);
    Real vmv = 0;
    for (Index i = b.node_begin; i < b.node_end; ++i) vmv += nd.mass[i] * (vax[i] * vbx[i] + vay[i] * vby[i]);
    // (P v_a)^T M (P v_b) = m v_ca . v_cb + J w_a w_b (translation and rotation
    // about the centroid are M-orthogonal).
    sum += vmv - f.m * (ax * bx + ay * by) - f.j * aw * bw;
  }
  return 0.5 * (beta_ - 1) * sum;
}

void SelectiveMassScaling::effective_nodal_mass(const Model& model, std::vector<Real>& mass) const {
  const Nodes& nd = model.nodes;
  mass = nd.mass;
  for (const Body& b : model.bodies) {
    const BodyFrame f = body_frame(nd, b);
    for (Index i = b.node_begin; i < b.node_end; ++i) {
      const Real rx = nd.x[i] - f.xc, ry = nd.y[i] - f.yc;
      // Diagonal of M_s^-1 = [P + (I - P)/beta] M^-1 at node i, with the larger
      // of the two directions' rigid mobility 1/m + r^2/J (a bound) [1/kg].
      const Real mobility = 1 / (beta_ * nd.mass[i]) + (1 - 1 / beta_) * (1 / f.m + (rx * rx + ry * ry) / f.j);
      mass[i] = 1 / mobility;
    }
  }
}

}  // namespace granfem
