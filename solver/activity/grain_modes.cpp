// Normal modes of a grain and the closed-form central-difference vibration
// (see grain_modes.hpp).
#include "solver/activity/grain_modes.hpp"

// Serial Eigen: the modes must have the same bits at every thread count (and
// they are built between steps, once per grain shape).
#define EIGEN_DONT_PARALLELIZE
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "solver/activity/coupled_modal_damping.hpp"
#include "solver/core/errors.hpp"

namespace granfem {

GrainModes build_grain_modes(const Model& model, Index b, const BodyForceFunction& force) {
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  GrainModes g;
  g.n_nodes = body.node_end - body.node_begin;
  const Index n = g.n_dof();
  g.sqrt_mass.resize(n);
  Real cx = 0, cy = 0, m = 0;
  for (Index i = 0; i < g.n_nodes; ++i) {
    const Index k = body.node_begin + i;
    g.sqrt_mass[2 * i] = g.sqrt_mass[2 * i + 1] = std::sqrt(nd.mass[k]);
    m += nd.mass[k];
    cx += nd.mass[k] * nd.x0[k];
    cy += nd.mass[k] * nd.y0[k];
  }
  cx /= m;
  cy /= m;
  Real size = 0;
  for (Index k = body.node_begin; k < body.node_end; ++k)
    size = std::max(size, std::hypot(nd.x0[k] - cx, nd.y0[k] - cy));
  const Real h = 1e-7 * size;

  // K by central differences about the reference (stress-free) positions.
  std::vector<Real> x = nd.x0, y = nd.y0, fxp(nd.n_nodes()), fyp(nd.n_nodes()), fxm(nd.n_nodes()), fym(nd.n_nodes());
  Eigen::MatrixXd K(n, n);
  for (Index j = 0; j < n; ++j) {
    const Index node = body.node_begin + j / 2;
    Real& coord = (j % 2 == 0) ? x[node] : y[node];
    const Real c0 = coord;
    coord = c0 + h;
    force(b, x.data(), y.data(), fxp.data(), fyp.data());
    coord = c0 - h;
    force(b, x.data(), y.data(), fxm.data(), fym.data());
    coord = c0;
    for (Index i = 0; i < g.n_nodes; ++i) {
      const Index k = body.node_begin + i;
      K(2 * i, j) = -(fxp[k] - fxm[k]) / (2 * h);
      K(2 * i + 1, j) = -(fyp[k] - fym[k]) / (2 * h);
    }
  }
  // M^-1/2 K M^-1/2, symmetrised (the tangent of a hyperelastic element is
  // symmetric; the difference quotient is so to O(h^2) and round-off).
  Eigen::MatrixXd A(n, n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) A(i, j) = 0.5 * (K(i, j) + K(j, i)) / (g.sqrt_mass[i] * g.sqrt_mass[j]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  if (es.info() != Eigen::Success)
    throw Error("grain modes: eigen-decomposition of body " + std::to_string(b) + " failed");
  const Eigen::VectorXd lam = es.eigenvalues();
  const Real lam_max = lam.maxCoeff();
  g.omega.resize(n);
  g.omega_min = 0;
  for (Index j = 0; j < n; ++j) {
    // Rigid modes: eigenvalues at the difference quotient's noise, ~1e-9 of
    // the largest; the lowest elastic mode of a disk sits near 1e-2 of it.
    g.omega[j] = lam[j] > 1e-12 * lam_max ? std::sqrt(lam[j]) : 0;
    if (g.omega[j] > 0 && (g.omega_min == 0 || g.omega[j] < g.omega_min)) g.omega_min = g.omega[j];
  }
  g.psi.assign(es.eigenvectors().data(), es.eigenvectors().data() + static_cast<size_t>(n) * n);
  // Degenerate pairs: neighbours in the (ascending) spectrum equal to 1e-8
  // (symmetric meshes give pairs equal to round-off, ~1e-12; a pair split by
  // the mesh by more than the Coriolis coupling ~ Omega is not coupled to
  // first order and is left alone).
  g.partner.assign(n, -1);
  g.gyro.assign(n, 0);
  for (Index j = 0; j + 1 < n; ++j) {
    if (g.omega[j] == 0 || g.partner[j] >= 0) continue;
    if (std::abs(g.omega[j + 1] - g.omega[j]) > 1e-8 * g.omega[j]) continue;
    const Real* a = g.psi.data() + static_cast<size_t>(j) * n;
    const Real* b = g.psi.data() + static_cast<size_t>(j + 1) * n;
    Real jab = 0;  // a^T J b, J (x, y) = (-y, x) per node
    for (Index i = 0; i < g.n_nodes; ++i) jab += a[2 * i] * -b[2 * i + 1] + a[2 * i + 1] * b[2 * i];
    g.partner[j] = j + 1;
    g.partner[j + 1] = j;
    g.gyro[j] = jab;
    g.gyro[j + 1] = -jab;
  }
  return g;
}

namespace {

// Turns each degenerate pair (j, k = partner, j < k) of amplitudes q by the
// angle spin gyro_j tau (Bryan precession, grain_modes.hpp).
void precess_pairs(const GrainModes& modes, Real spin, Real tau, std::vector<Real>& q) {
  for (Index j = 0; j < modes.n_dof(); ++j) {
    const Index k = modes.partner[j];
    if (k <= j) continue;
    const Real phi = spin * modes.gyro[j] * tau, cp = std::cos(phi), sp = std::sin(phi);
    const Real qj = q[j], qk = q[k];
    q[j] = cp * qj - sp * qk;
    q[k] = sp * qj + cp * qk;
  }
}

// Modal amplitudes at time tau: each mode's central-difference solution (the
// coupled ones' together), then the pairs' precession.
void amplitudes_at(const GrainModes& modes, const ModalState& q, Real tau, std::vector<Real>& out,
                   const CoupledModalDamping* coupled) {
  const Index n = modes.n_dof();
  out.resize(n);
  for (Index j = 0; j < n; ++j)
    out[j] = q.w[j] == 0 ? q.a[j] : q.a[j] * std::cos(q.w[j] * tau) + q.c[j] * std::sin(q.w[j] * tau);
  if (!q.decay.empty())
    for (Index j = 0; j < n; ++j)
      if (q.decay[j] != 0) out[j] *= std::exp(q.decay[j] * tau);
  if (!q.coupled_y.empty()) {
    if (!coupled || coupled->empty() || coupled->dt != q.dt)
      throw Error("grain modes: a coupled vibration evaluated without its damping decomposition");
    coupled_amplitudes(*coupled, q.coupled_y, tau, out);
  }
  precess_pairs(modes, q.spin, tau, out);
}

}  // namespace

namespace {

// W dt of central differences for a mode of frequency omega (Hughes, The
// Finite Element Method, 9.1.3): 2 asin(omega dt / 2).
inline Real discrete_phase_per_step(Real omega, Real dt) { return 2 * std::asin(std::min<Real>(1, 0.5 * omega * dt)); }

// Body-frame arm P_i = X_i - CX0 of node k.
inline void arm(const Nodes& nd, const RigidState& s, Index k, Real& px, Real& py) {
  px = nd.x0[k] - s.cx0;
  py = nd.y0[k] - s.cy0;
}

}  // namespace

ModalState project_vibration(const Model& model, Index b, const RigidState& s, const GrainModes& modes, Real dt,
                             Real omega_cap, const CoupledModalDamping* coupled) {
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  const Index n = modes.n_dof();
  // Body-frame displacement u = R(-theta)(x - c) - P at t, and velocity
  // relative to the rigid field at t - dt/2, rotated back by theta - omega dt/2
  // (the inverse of place_vibrating_body), both scaled by sqrt(m).
  const Real c = std::cos(s.theta), sn = std::sin(s.theta);
  const Real th_v = s.theta - 0.5 * s.omega * dt;
  const Real cv = std::cos(th_v), sv = std::sin(th_v);
  std::vector<Real> wd(n), wv(n);
  for (Index i = 0; i < modes.n_nodes; ++i) {
    const Index k = body.node_begin + i;
    Real px, py;
    arm(nd, s, k, px, py);
    const Real rx = nd.x[k] - s.cx, ry = nd.y[k] - s.cy;
    const Real ux = c * rx + sn * ry - px, uy = -sn * rx + c * ry - py;
    const Real ax = cv * px - sv * py, ay = sv * px + cv * py;  // rotated arm at t - dt/2
    const Real dvx = nd.vx[k] - (s.vx - s.omega * ay), dvy = nd.vy[k] - (s.vy + s.omega * ax);
    const Real vbx = cv * dvx + sv * dvy, vby = -sv * dvx + cv * dvy;
    wd[2 * i] = modes.sqrt_mass[2 * i] * ux;
    wd[2 * i + 1] = modes.sqrt_mass[2 * i + 1] * uy;
    wv[2 * i] = modes.sqrt_mass[2 * i] * vbx;
    wv[2 * i + 1] = modes.sqrt_mass[2 * i + 1] * vby;
  }
  ModalState q;
  q.a.resize(n);
  q.c.resize(n);
  q.w.resize(n);
  q.dt = dt;
  q.spin = s.omega;
  // q at t and at t - dt (= q0 - dt p0), per mode.
  std::vector<Real> qm(n);
  for (Index j = 0; j < n; ++j) {
    const Real* psi = modes.psi.data() + static_cast<size_t>(j) * n;
    Real q0 = 0, p0 = 0;
    for (Index i = 0; i < n; ++i) {
      q0 += psi[i] * wd[i];
      p0 += psi[i] * wv[i];
    }
    q.a[j] = q0;
    qm[j] = q0 - dt * p0;
  }
  // The uncoupled solution's value at -dt: the pair's actual one turned back
  // by -Omega gyro dt (amplitudes_at turns it forward).
  precess_pairs(modes, s.omega, dt, qm);
  Real amp2 = 0, coupled_bound = 0;
  if (!modes.damping.empty()) q.decay.assign(n, 0);
  // The coupled closed form carries every vibration mode below the step's
  // limit: not for a reduced-order grain's capped set.
  std::vector<std::uint8_t> in_coupled(n, 0);
  if (coupled && !coupled->empty() && coupled->dt == dt && std::isinf(omega_cap)) {
    q.coupled_y = coupled_coordinates(*coupled, q.a, qm);
    coupled_bound = coupled_amplitude_bound(*coupled, q.coupled_y);
    for (const Index j : coupled->modes) in_coupled[j] = 1;
  }
  for (Index j = 0; j < n; ++j) {
    const Real q0 = q.a[j];
    if (in_coupled[j]) {
      // Coupled: amplitudes from q.coupled_y; w marks it as vibrating.
      q.w[j] = discrete_phase_per_step(modes.omega[j], dt) / dt;
      q.a[j] = q.c[j] = 0;
      continue;
    }
    if (modes.omega[j] > 0 && (modes.omega[j] * dt >= 2 || modes.omega[j] > omega_cap * (1 + 1e-9))) {
      // A mode the grain does not carry (a reduced-order grain: above its
      // retained ones, and above its step's stability limit, which exceeds its
      // elements' 2 / omega_max): what the projection finds there is
      // round-off, which the closed form (sin(W dt) -> 0 near the limit) would
      // turn into an unbounded amplitude. Dropped.
      q.a[j] = q.c[j] = q.w[j] = 0;
    } else if (modes.omega[j] > 0 && !modes.damping.empty() && modes.damping[j] > 0) {
      // Damped recurrence (ModalState): roots r e^(+-i W dt), and c from
      // q(-dt) = e^(-decay dt) (a cos(W dt) - c sin(W dt)) = qm.
      const Real cdt = modes.damping[j] * dt, odt = modes.omega[j] * dt;
      const Real r = std::sqrt(1 - cdt);
      const Real wdt = std::acos(std::clamp<Real>((2 - cdt - odt * odt) / (2 * r), -1, 1));
      q.w[j] = wdt / dt;
      q.decay[j] = std::log(r) / dt;
      q.c[j] = (q0 * std::cos(wdt) - qm[j] * r) / std::sin(wdt);
    } else if (modes.omega[j] > 0) {
      // Discrete frequency of central differences, and c from q(-dt) = qm.
      const Real wdt = discrete_phase_per_step(modes.omega[j], dt);
      q.w[j] = wdt / dt;
      q.c[j] = (q0 * std::cos(wdt) - qm[j]) / std::sin(wdt);
    } else {
      // Rigid mode: what the rigid fit left (round-off and second-order
      // terms) stays put; its velocity, of the same order, is dropped.
      q.w[j] = 0;
      q.c[j] = 0;
    }
    amp2 += q.a[j] * q.a[j] + q.c[j] * q.c[j];
  }
  Real sm_min = modes.sqrt_mass.empty() ? 1 : modes.sqrt_mass[0];
  for (Real v : modes.sqrt_mass) sm_min = std::min(sm_min, v);
  // |u_node| <= |w| / sqrt(m_node), |w| <= |w_uncoupled| + |w_coupled| and
  // |w_uncoupled|^2 = sum q_j^2 <= sum (a_j^2 + c_j^2).
  q.displacement_bound = (std::sqrt(amp2) + coupled_bound) / sm_min;
  return q;
}

Real vibration_energy(const GrainModes& modes, const ModalState& q, const CoupledModalDamping* coupled) {
  const Real dt = q.dt;
  std::vector<Real> before, now, after;
  amplitudes_at(modes, q, q.tau - dt, before, coupled);
  amplitudes_at(modes, q, q.tau, now, coupled);
  amplitudes_at(modes, q, q.tau + dt, after, coupled);
  Real e = 0;
  for (Index j = 0; j < modes.n_dof(); ++j) {
    if (q.w[j] == 0) continue;
    const Real om = modes.omega[j];
    e += 0.5 * ((now[j] - before[j]) / dt) * ((after[j] - now[j]) / dt) + 0.5 * om * om * now[j] * now[j];
  }
  return e;
}

void place_vibrating_body(Model& model, Index b, const RigidState& s, const GrainModes& modes, const ModalState& q,
                          Real dt, const CoupledModalDamping* coupled) {
  Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  const Index n = modes.n_dof();
  std::vector<Real> qn, qb, pn(n);
  amplitudes_at(modes, q, q.tau, qn, coupled);
  amplitudes_at(modes, q, q.tau - dt, qb, coupled);
  for (Index j = 0; j < n; ++j) pn[j] = q.w[j] == 0 ? 0 : (qn[j] - qb[j]) / dt;  // v^{n-1/2}
  std::vector<Real> wd(n, 0.0), wv(n, 0.0);
  for (Index j = 0; j < n; ++j) {
    const Real* psi = modes.psi.data() + static_cast<size_t>(j) * n;
    const Real qj = qn[j], pj = pn[j];
    if (qj == 0 && pj == 0) continue;  // not carried, or decayed away
    for (Index i = 0; i < n; ++i) {
      wd[i] += psi[i] * qj;
      wv[i] += psi[i] * pj;
    }
  }
  const Real c = std::cos(s.theta), sn = std::sin(s.theta);
  const Real th_v = s.theta - 0.5 * s.omega * dt;
  const Real cv = std::cos(th_v), sv = std::sin(th_v);
  for (Index i = 0; i < modes.n_nodes; ++i) {
    const Index k = body.node_begin + i;
    Real px, py;
    arm(nd, s, k, px, py);
    const Real ux = wd[2 * i] / modes.sqrt_mass[2 * i], uy = wd[2 * i + 1] / modes.sqrt_mass[2 * i + 1];
    const Real vbx = wv[2 * i] / modes.sqrt_mass[2 * i], vby = wv[2 * i + 1] / modes.sqrt_mass[2 * i + 1];
    const Real bx = px + ux, by = py + uy;
    nd.x[k] = s.cx + c * bx - sn * by;
    nd.y[k] = s.cy + sn * bx + c * by;
    const Real ax = cv * px - sv * py, ay = sv * px + cv * py;
    nd.vx[k] = s.vx - s.omega * ay + (cv * vbx - sv * vby);
    nd.vy[k] = s.vy + s.omega * ax + (sv * vbx + cv * vby);
  }
}

void add_modal_damping(const Model& model, Index b, GrainModes& modes, const BodyForceFunction& damping) {
  const Body& body = model.bodies[b];
  const Index n = modes.n_dof(), nn = model.nodes.n_nodes();
  std::vector<Real> vx(nn, 0.0), vy(nn, 0.0), gx(nn, 0.0), gy(nn, 0.0);
  modes.damping.assign(n, 0);
  Index vibration_modes = 0;
  for (Index j = 0; j < n; ++j) vibration_modes += modes.omega[j] > 0;
  const bool whole = vibration_modes <= kMaxCoupledModes;
  // M^-1/2 g_j as a mode-space vector: D_ij = -psi_i . (M^-1/2 g_j).
  std::vector<Real> mg(whole ? n : 0);
  modes.damping_matrix.assign(whole ? static_cast<size_t>(n) * n : 0, 0.0);
  for (Index j = 0; j < n; ++j) {
    if (modes.omega[j] == 0) continue;  // rigid modes: no volume change, no damping
    const Real* psi = modes.psi.data() + static_cast<size_t>(j) * n;
    for (Index i = 0; i < modes.n_nodes; ++i) {  // phi_j = M^-1/2 psi_j
      vx[body.node_begin + i] = psi[2 * i] / modes.sqrt_mass[2 * i];
      vy[body.node_begin + i] = psi[2 * i + 1] / modes.sqrt_mass[2 * i + 1];
    }
    damping(b, vx.data(), vy.data(), gx.data(), gy.data());
    Real c = 0;
    for (Index i = body.node_begin; i < body.node_end; ++i) c -= vx[i] * gx[i] + vy[i] * gy[i];
    modes.damping[j] = std::max<Real>(c, 0);
    if (!whole) continue;
    for (Index i = 0; i < modes.n_nodes; ++i) {
      mg[2 * i] = gx[body.node_begin + i] / modes.sqrt_mass[2 * i];
      mg[2 * i + 1] = gy[body.node_begin + i] / modes.sqrt_mass[2 * i + 1];
    }
    Real* col = modes.damping_matrix.data() + static_cast<size_t>(j) * n;
    for (Index i = 0; i < n; ++i) {
      if (modes.omega[i] == 0) continue;
      const Real* psi_i = modes.psi.data() + static_cast<size_t>(i) * n;
      Real d = 0;
      for (Index r = 0; r < n; ++r) d -= psi_i[r] * mg[r];
      col[i] = d;
    }
  }
  // Symmetrised (C is symmetric; the products differ by round-off).
  if (whole)
    for (Index j = 0; j < n; ++j)
      for (Index i = j + 1; i < n; ++i) {
        Real& a = modes.damping_matrix[static_cast<size_t>(j) * n + i];
        Real& b2 = modes.damping_matrix[static_cast<size_t>(i) * n + j];
        a = b2 = 0.5 * (a + b2);
      }
}

std::vector<Real> grain_mode_key(const Model& model, Index b) {
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  const RigidState s = fit_rigid_motion(model, b);
  std::vector<Real> key;
  key.reserve(3 * static_cast<size_t>(body.node_end - body.node_begin) + 2);
  key.push_back(static_cast<Real>(body.block));
  key.push_back(s.radius);
  for (Index k = body.node_begin; k < body.node_end; ++k) {
    key.push_back(nd.x0[k] - s.cx0);
    key.push_back(nd.y0[k] - s.cy0);
    key.push_back(nd.mass[k]);
  }
  return key;
}

bool same_grain_mode_key(const std::vector<Real>& a, const std::vector<Real>& b) {
  if (a.size() != b.size() || a.size() < 2 || a[0] != b[0]) return false;
  const Real tol = 1e-12 * b[1];
  if (std::abs(a[1] - b[1]) > tol) return false;
  for (size_t i = 2; i < b.size(); ++i) {
    const bool is_mass = (i - 2) % 3 == 2;
    if (std::abs(a[i] - b[i]) > (is_mass ? 1e-12 * std::abs(b[i]) : tol)) return false;
  }
  return true;
}

}  // namespace granfem
