// Prescribed velocities (see prescribed_velocities.hpp).
#include "solver/time/prescribed_velocities.hpp"

#include <algorithm>
#include <string>

#include "solver/core/errors.hpp"

namespace granfem {

void PrescribedVelocities::merge(const Model& model) {
  for (const PrescribedVelocity& p : model.prescribed) {
    if (p.node < 0 || p.node >= model.nodes.n_nodes())
      throw SceneError("prescribed velocity on node " + std::to_string(p.node) + ", which does not exist");
    auto it = std::find_if(fixes_.begin(), fixes_.end(), [&](const Fix& f) { return f.node == p.node; });
    if (it == fixes_.end()) {
      fixes_.push_back({p.node, false, false, 0, 0});
      it = fixes_.end() - 1;
    }
    if (p.fix_x) {
      it->fx = true;
      it->vx = p.vx;
    }
    if (p.fix_y) {
      it->fy = true;
      it->vy = p.vy;
    }
  }
}

void PrescribedVelocities::start(Nodes& nodes) const {
  for (const Fix& f : fixes_) {
    if (f.fx) nodes.vx[f.node] = f.vx;
    if (f.fy) nodes.vy[f.node] = f.vy;
  }
}

void PrescribedVelocities::save(const Nodes& nd) {
  saved_.resize(fixes_.size());
  for (std::size_t k = 0; k < fixes_.size(); ++k) {
    const Index i = fixes_[k].node;
    saved_[k] = {nd.x[i], nd.y[i], nd.vx[i], nd.vy[i]};
  }
}

void PrescribedVelocities::apply(Nodes& nd, Real dt, Real alpha, CoordinateMirror* mirror, Real& mvv,
                                 Real& reaction_work) {
  const bool damped = alpha != 0;
  reaction_xy_.assign(2 * fixes_.size(), 0.0);
  // One prescribed component: saved v^{n-1/2} and x^n, the prescribed value,
  // the force f^n; the update's v, x are overridden.
  const auto component = [&](Real m, Real v_old, Real x_old, Real v_fix, Real f, Real& v, Real& x, Real& r) {
    if (damped) {
      const Real b_free = 0.5 * (v_old + v), b_fix = 0.5 * (v_old + v_fix);
      mvv += m * (b_fix * b_fix - b_free * b_free);
    }
    r = reaction(m, v_old, v_fix, f, dt, alpha);
    reaction_work += r * 0.5 * (v_old + v_fix) * dt;
    v = v_fix;
    x = x_old + dt * v_fix;
  };
  for (std::size_t k = 0; k < fixes_.size(); ++k) {
    const Fix& f = fixes_[k];
    const Index i = f.node;
    const Saved& s = saved_[k];
    const Real m = nd.mass[i];
    if (f.fx) {
      component(m, s.vx, s.x, f.vx, nd.fx[i], nd.vx[i], nd.x[i], reaction_xy_[2 * k]);
      if (mirror) mirror->set_x(i, nd.x[i]);
    }
    if (f.fy) {
      component(m, s.vy, s.y, f.vy, nd.fy[i], nd.vy[i], nd.y[i], reaction_xy_[2 * k + 1]);
      if (mirror) mirror->set_y(i, nd.y[i]);
    }
  }
}

void PrescribedVelocities::body_reaction(const Nodes& nd, Index body, Real& rx, Real& ry) const {
  rx = ry = 0;
  if (reaction_xy_.size() != 2 * fixes_.size()) return;  // no step yet
  for (std::size_t k = 0; k < fixes_.size(); ++k) {
    if (nd.body[fixes_[k].node] != body) continue;
    rx += reaction_xy_[2 * k];
    ry += reaction_xy_[2 * k + 1];
  }
}

void PrescribedVelocities::ledger_terms(const Nodes& nd, const CentralDifferenceCoefficients& cd,
                                        const std::vector<Real>& inv_mass, Real alpha, Real& kinetic,
                                        Real& damping_tail, Real& reaction_tail) const {
  const Real dt = cd.dt;
  for (const Fix& f : fixes_) {
    const Index i = f.node;
    const Real m = nd.mass[i];
    const Real vp[2] = {next_velocity(cd, nd.vx[i], nd.fx[i], inv_mass[i]),
                        next_velocity(cd, nd.vy[i], nd.fy[i], inv_mass[i])};
    const Real vm[2] = {nd.vx[i], nd.vy[i]};
    const Real fo[2] = {nd.fx[i], nd.fy[i]};
    const bool fixed[2] = {f.fx, f.fy};
    const Real pv[2] = {f.vx, f.vy};
    for (int c = 0; c < 2; ++c) {
      if (!fixed[c]) continue;
      kinetic += 0.5 * m * vm[c] * (pv[c] - vp[c]);
      damping_tail += 0.5 * dt * alpha * m * 0.5 * vm[c] * (pv[c] - vp[c]);
      reaction_tail += 0.5 * dt * reaction(m, vm[c], pv[c], fo[c], dt, alpha) * vm[c];
    }
  }
}

}  // namespace granfem
