// The step of the reduced-order grains (reduced_grains.hpp): generalized
// forces, the damped central-difference update of each coordinate, the
// ledger's terms and the placement of the nodes.
#include <algorithm>
#include <cmath>

#include "solver/fidelity/reduced_grains.hpp"

namespace granfem {
namespace {

// Generalized forces of body b's boundary-node forces at x^n: F, the torque T
// about the mass centre and Q_j = sum phi_j,i . R(theta)^T f_i.
struct GeneralizedForces {
  Real fx = 0, fy = 0, torque = 0;
  Index engaged = 0;             // boundary nodes that carry a force
  Real q[kMaxReducedModes + 1];  // Q_j, j < K
};

void generalized_forces(const Model& model, Index b, const ReducedBasis& B, const ReducedState& S,
                        GeneralizedForces& g) {
  const Nodes& nd = model.nodes;
  const Index base = model.bodies[b].node_begin;
  const Real c = std::cos(S.theta), s = std::sin(S.theta);
  g = {};
  for (Index j = 0; j < B.n_modes; ++j) g.q[j] = 0;
  for (const Index i : B.boundary) {
    const Index k = base + i;
    const Real fx = nd.fx[k], fy = nd.fy[k];
    if (fx == 0 && fy == 0) continue;  // not in contact: nothing to project
    ++g.engaged;
    g.fx += fx;
    g.fy += fy;
    g.torque += (nd.x[k] - S.cx) * fy - (nd.y[k] - S.cy) * fx;
    const Real bx = c * fx + s * fy, by = -s * fx + c * fy;
    const Real* ph = B.phi.data() + 2 * static_cast<size_t>(i) * B.n_modes;
    for (Index j = 0; j < B.n_modes; ++j) g.q[j] += ph[2 * j] * bx + ph[2 * j + 1] * by;
  }
}

// The half-step rates of every coordinate of one grain after the step, rigid
// (V, omega) and modal, and the viscous modal force's rates dp = D q'^{n-1/2}.
struct Rates {
  Real vx, vy, omega;
  Real p[kMaxReducedModes + 1];
  Real dp[kMaxReducedModes + 1];
};

// alpha (in cd) averaged over the half steps, as the node update's; the
// viscous modal force -D q'^{n-1/2} explicit, as the element kernel's bulk
// viscosity.
void predict_rates(const ReducedBasis& B, const ReducedState& S, const GeneralizedForces& g,
                   const CentralDifferenceCoefficients& cd, Rates& r) {
  r.vx = next_velocity(cd, S.vx, g.fx, 1 / B.mass);
  r.vy = next_velocity(cd, S.vy, g.fy, 1 / B.mass);
  r.omega = next_velocity(cd, S.omega, g.torque, 1 / B.inertia);
  const Index K = B.n_modes;
  for (Index j = 0; j < K; ++j) r.dp[j] = 0;
  if (!B.damping_matrix.empty())
    for (Index k = 0; k < K; ++k) {
      const Real* col = B.damping_matrix.data() + static_cast<size_t>(k) * K;
      const Real pk = S.p[k];
      for (Index j = 0; j < K; ++j) r.dp[j] += col[j] * pk;
    }
  for (Index j = 0; j < K; ++j) {
    const Real f = g.q[j] - B.omega2[j] * S.q[j] - r.dp[j];
    r.p[j] = next_velocity(cd, S.p[j], f, Real(1));
  }
}

}  // namespace

ReducedStepWork ReducedGrains::advance(Model& model, const CentralDifferenceCoefficients& cd, Real alpha) {
  ReducedStepWork w;
  const Real dt = cd.dt;
  dt_ = dt;
  GeneralizedForces g;
  Rates r;
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0 || !live_[b]) continue;
    const ReducedBasis& B = bases_[basis_of_[b]];
    ReducedState& S = state_[b];
    generalized_forces(model, b, B, S, g);
    max_engaged_ = std::max(max_engaged_, g.engaged);
    predict_rates(B, S, g, cd, r);
    // Damping work of the step, alpha dt m_z |z_bar|^2 per coordinate
    // (explicit_step.cpp's form), and the viscous modal force's dt p_bar . D p^{n-1/2}.
    const Real bvx = 0.5 * (S.vx + r.vx), bvy = 0.5 * (S.vy + r.vy), bw = 0.5 * (S.omega + r.omega);
    Real zz = B.mass * (bvx * bvx + bvy * bvy) + B.inertia * bw * bw;
    for (Index j = 0; j < B.n_modes; ++j) {
      const Real bp = 0.5 * (S.p[j] + r.p[j]);
      zz += bp * bp;
      w.modal += dt * r.dp[j] * bp;
    }
    w.damping += alpha * dt * zz;
    S.vx = r.vx;
    S.vy = r.vy;
    S.omega = r.omega;
    S.cx += dt * S.vx;
    S.cy += dt * S.vy;
    S.theta += dt * S.omega;
    for (Index j = 0; j < B.n_modes; ++j) {
      S.p[j] = r.p[j];
      S.q[j] += dt * S.p[j];
    }
    if (w.bad_body < 0 && !(std::isfinite(S.cx + S.cy + S.theta) && std::isfinite(S.vx + S.vy + S.omega)))
      w.bad_body = b;
    place(model, b, true, dt);
    ++grain_steps_[static_cast<int>(kind_[b])];
  }
  interior_stale_ = n_reduced_ > 0;
  return w;
}

ReducedLedgerTerms ReducedGrains::ledger_terms(const Model& model, const CentralDifferenceCoefficients& cd,
                                               Real alpha) const {
  ReducedLedgerTerms t;
  const Real dt = cd.dt;
  GeneralizedForces g;
  Rates r;
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0 || !live_[b]) continue;
    const ReducedBasis& B = bases_[basis_of_[b]];
    const ReducedState& S = state_[b];
    generalized_forces(model, b, B, S, g);
    predict_rates(B, S, g, cd, r);
    const Real bvx = 0.5 * (S.vx + r.vx), bvy = 0.5 * (S.vy + r.vy), bw = 0.5 * (S.omega + r.omega);
    t.kinetic += 0.5 * (B.mass * (S.vx * r.vx + S.vy * r.vy) + B.inertia * S.omega * r.omega);
    t.kinetic_mean += 0.5 * (B.mass * (bvx * bvx + bvy * bvy) + B.inertia * bw * bw);
    Real tail = B.mass * (bvx * S.vx + bvy * S.vy) + B.inertia * bw * S.omega;
    for (Index j = 0; j < B.n_modes; ++j) {
      const Real bp = 0.5 * (S.p[j] + r.p[j]);
      t.kinetic += 0.5 * S.p[j] * r.p[j];
      t.kinetic_mean += 0.5 * bp * bp;
      t.strain += 0.5 * B.omega2[j] * S.q[j] * S.q[j];
      tail += bp * S.p[j];
      t.modal_tail += 0.5 * dt * r.dp[j] * S.p[j];
    }
    t.damping_tail += 0.5 * dt * alpha * tail;
  }
  return t;
}

// Nodes at x^n = c + R(theta)(a + u) and v^{n-1/2} = V + omega e_z x R(theta_h)(a + u_h)
// + R(theta_h) sum p_j phi_j, theta_h and u_h half a step back: the state the
// node update would hold. Its momentum is M V exactly (sum m a = 0, sum m phi = 0).
void ReducedGrains::place(Model& model, Index b, bool boundary_only, Real dt) const {
  const ReducedBasis& B = bases_[basis_of_[b]];
  const ReducedState& S = state_[b];
  Nodes& nd = model.nodes;
  const Index base = model.bodies[b].node_begin;
  const Real c = std::cos(S.theta), s = std::sin(S.theta);
  const Real th = S.theta - 0.5 * dt * S.omega;
  const Real ch = std::cos(th), sh = std::sin(th);
  const Real* q = S.q.data();
  const Real* p = S.p.data();
  const auto one = [&](Index i) {
    Real ux = 0, uy = 0, wx = 0, wy = 0;
    const Real* ph = B.phi.data() + 2 * static_cast<size_t>(i) * B.n_modes;
    for (Index j = 0; j < B.n_modes; ++j) {
      ux += q[j] * ph[2 * j];
      uy += q[j] * ph[2 * j + 1];
      wx += p[j] * ph[2 * j];
      wy += p[j] * ph[2 * j + 1];
    }
    const Index k = base + i;
    const Real bx = B.arm_x[i] + ux, by = B.arm_y[i] + uy;
    nd.x[k] = S.cx + c * bx - s * by;
    nd.y[k] = S.cy + s * bx + c * by;
    const Real hx = bx - 0.5 * dt * wx, hy = by - 0.5 * dt * wy;  // a + u at the half step
    const Real rx = ch * hx - sh * hy, ry = sh * hx + ch * hy;
    nd.vx[k] = S.vx - S.omega * ry + ch * wx - sh * wy;
    nd.vy[k] = S.vy + S.omega * rx + sh * wx + ch * wy;
  };
  if (boundary_only)
    for (const Index i : B.boundary) one(i);
  else
    for (Index i = 0; i < B.n_nodes; ++i) one(i);
}

void ReducedGrains::place_all(Model& model, Real dt) {
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b)
    if (basis_of_[b] >= 0 && live_[b]) place(model, b, false, dt);
  interior_stale_ = false;
}

bool ReducedGrains::add_static_correction(const Model& model, Index b, Real* x, Real* y) const {
  if (basis_of_[b] < 0 || !live_[b]) return false;
  const ReducedBasis& B = bases_[basis_of_[b]];
  if (B.residual.empty()) return false;
  const Nodes& nd = model.nodes;
  const Index base = model.bodies[b].node_begin;
  const ReducedState& S = state_[b];
  const Real c = std::cos(S.theta), s = std::sin(S.theta);
  std::vector<Real> u;
  for (size_t k = 0; k < B.boundary.size(); ++k) {
    const Index i = base + B.boundary[k];
    const Real fx = nd.fx[i], fy = nd.fy[i];
    if (fx == 0 && fy == 0) continue;
    if (u.empty()) u.assign(2 * static_cast<size_t>(B.n_nodes), 0.0);
    add_static_response(B.residual, static_cast<Index>(k), c * fx + s * fy, -s * fx + c * fy, u.data());
  }
  if (u.empty()) return false;
  for (Index i = 0; i < B.n_nodes; ++i) {
    x[base + i] += c * u[2 * i] - s * u[2 * i + 1];
    y[base + i] += s * u[2 * i] + c * u[2 * i + 1];
  }
  return true;
}

void ReducedGrains::wrap_periodic(Model& model) {
  if (!model.periodic_x) return;
  const Real len = model.x_max - model.x_min;
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0 || !live_[b]) continue;
    ReducedState& S = state_[b];
    Real shift = 0;
    if (S.cx >= model.x_max)
      shift = -len;
    else if (S.cx < model.x_min)
      shift = len;
    if (shift == 0) continue;
    S.cx += shift;
    const Body& body = model.bodies[b];
    for (Index k = body.node_begin; k < body.node_end; ++k) model.nodes.x[k] += shift;
  }
}

}  // namespace granfem
