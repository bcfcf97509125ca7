// Reduced-order grains (reduced_grains.hpp): the models chosen per body, the
// modal bases, the projection of a node state onto a grain's reduced
// coordinates, and checkpoints. The step is in reduced_step.cpp.
#include "solver/fidelity/reduced_grains.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "solver/activity/rigid_motion.hpp"
#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/errors.hpp"
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {

// Largest grain (degrees of freedom) a basis is built for: the dense
// eigen-decomposition is O(n^3), about a second at 1,500 dofs.
constexpr Index kMaxBasisDofs = 1500;

// psi -= (psi . r) r for the unit vector r.
void remove_component(std::vector<Real>& psi, const std::vector<Real>& r) {
  Real d = 0;
  for (size_t i = 0; i < psi.size(); ++i) d += psi[i] * r[i];
  for (size_t i = 0; i < psi.size(); ++i) psi[i] -= d * r[i];
}

void normalise(std::vector<Real>& v) {
  Real n = 0;
  for (const Real x : v) n += x * x;
  n = std::sqrt(n);
  for (Real& x : v) x /= n;
}

// The exact rigid modes of the lumped mass in the psi (M^1/2-scaled) form,
// orthonormal: x and y translation and the rotation about the mass centre.
std::vector<std::vector<Real>> rigid_modes(const GrainModes& g, const std::vector<Real>& ax,
                                           const std::vector<Real>& ay) {
  const Index n = g.n_dof();
  std::vector<std::vector<Real>> r(3, std::vector<Real>(n, 0.0));
  for (Index i = 0; i < g.n_nodes; ++i) {
    r[0][2 * i] = g.sqrt_mass[2 * i];
    r[1][2 * i + 1] = g.sqrt_mass[2 * i + 1];
    r[2][2 * i] = -g.sqrt_mass[2 * i] * ay[i];
    r[2][2 * i + 1] = g.sqrt_mass[2 * i + 1] * ax[i];
  }
  for (int k = 0; k < 3; ++k) {
    for (int l = 0; l < k; ++l) remove_component(r[k], r[l]);
    normalise(r[k]);
  }
  return r;
}

// How many of the lowest elastic modes to keep so that no degenerate pair is
// split (a disk's modes of one angular order come in pairs: keeping one of
// them would make the grain stiffer in one direction than in the other).
Index modes_without_split_pair(const GrainModes& g, const std::vector<Index>& elastic, Index k) {
  k = std::min<Index>(k, static_cast<Index>(elastic.size()));
  if (k == 0 || k == static_cast<Index>(elastic.size())) return k;
  const Index last = elastic[k - 1], next = elastic[k];
  if (g.partner.size() > static_cast<size_t>(last) && g.partner[last] == next) ++k;
  return k;
}

// (1/2)(M |V|^2 + I omega^2 + |p|^2) of one grain's state at v^{n-1/2} [J/m].
Real state_kinetic_energy(const ReducedBasis& B, const ReducedState& S) {
  Real e = 0.5 * (B.mass * (S.vx * S.vx + S.vy * S.vy) + B.inertia * S.omega * S.omega);
  for (const Real pj : S.p) e += 0.5 * pj * pj;
  return e;
}

// The retained modes' block of the modal damping matrix (K x K, column-major;
// the diagonal alone where the mode set keeps no whole matrix; empty:
// undamped).
std::vector<Real> retained_damping(const GrainModes& g, const std::vector<Index>& elastic, Index K) {
  if (g.damping.empty()) return {};
  const Index n = g.n_dof();
  std::vector<Real> d(static_cast<size_t>(K) * K, 0.0);
  for (Index c = 0; c < K; ++c)
    for (Index r = 0; r < K; ++r)
      d[static_cast<size_t>(c) * K + r] = g.damping_matrix.empty()
                                              ? (r == c ? g.damping[elastic[r]] : 0.0)
                                              : g.damping_matrix[static_cast<size_t>(elastic[c]) * n + elastic[r]];
  return d;
}

// Per boundary node of body b (surf's order): n . R n from the residual
// flexibility R, n the node's reference outward normal (the mean of its two
// boundary edges' normals) [m per N/m] (ReducedBasis::boundary_compliance).
std::vector<Real> residual_compliance(const Model& model, const BoundarySurface& surf, Index b,
                                      const ResidualFlexibility& R) {
  const Nodes& nd = model.nodes;
  std::vector<Real> c;
  for (Index bn = surf.body_node_begin[b]; bn < surf.body_node_end[b]; ++bn) {
    Real nx = 0, ny = 0;
    for (const Index sg : {surf.node_seg_in[bn], surf.node_seg_out[bn]}) {
      if (sg < 0) continue;
      const Real tx = nd.x0[surf.seg_b[sg]] - nd.x0[surf.seg_a[sg]], ty = nd.y0[surf.seg_b[sg]] - nd.y0[surf.seg_a[sg]];
      const Real len = std::hypot(tx, ty);
      nx += ty / len;  // outward: the right-hand perpendicular (boundary_extraction.hpp)
      ny -= tx / len;
    }
    const Real nn = std::hypot(nx, ny);
    c.push_back(normal_compliance(R, bn - surf.body_node_begin[b], nx / nn, ny / nn));
  }
  return c;
}

}  // namespace

ReducedGrains::ReducedGrains(const Model& model, const FidelitySettings& settings,
                             const std::vector<std::uint8_t>& pinned, const BodyForceFunction& force,
                             const BodyForceFunction& damping)
    : model_(model) {
  const Index nb = model.n_bodies();
  basis_of_.assign(nb, -1);
  kind_.assign(nb, GrainModelKind::fem);
  state_.assign(nb, {});
  live_.assign(nb, 0);
  std::vector<std::vector<Real>> keys;
  const BoundarySurface surf = extract_boundary(model, 1.0);  // the boundary nodes and their normals
  for (Index b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const GrainModelChoice& c = settings.choice_for(body.shape);
    if (c.model == GrainModelKind::fem || (b < static_cast<Index>(pinned.size()) && pinned[b])) continue;
    if (2 * (body.node_end - body.node_begin) > kMaxBasisDofs)
      throw Error("fidelity: body " + std::to_string(b) + " (" + body.shape + ") has " +
                  std::to_string(2 * (body.node_end - body.node_begin)) + " degrees of freedom, above the " +
                  std::to_string(kMaxBasisDofs) + " a reduced basis is built for; use the fem model for it");
    if (c.model == GrainModelKind::modal && !(c.modes >= 1 && c.modes <= kMaxReducedModes - 1))
      throw Error("fidelity: a modal grain keeps 1 to " + std::to_string(kMaxReducedModes - 1) + " modes, not " +
                  std::to_string(c.modes));
    kind_[b] = c.model;
    basis_of_[b] =
        basis_for(model, b, force, damping, c.model == GrainModelKind::rigid ? 0 : c.modes, keys, surf, settings);
    static_stress_ = static_stress_ || !bases_[basis_of_[b]].residual.empty();
    ++n_reduced_;
  }
}

Index ReducedGrains::basis_for(const Model& model, Index b, const BodyForceFunction& force,
                               const BodyForceFunction& damping, Index modes, std::vector<std::vector<Real>>& keys,
                               const BoundarySurface& surf, const FidelitySettings& settings) {
  std::vector<Real> key = grain_mode_key(model, b);
  key.push_back(static_cast<Real>(modes));
  for (size_t k = 0; k < keys.size(); ++k)
    if (same_grain_mode_key(keys[k], key)) return static_cast<Index>(k);
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  const RigidState s = fit_rigid_motion(model, b);
  ReducedBasis B;
  B.n_nodes = body.node_end - body.node_begin;
  B.arm_x.resize(B.n_nodes);
  B.arm_y.resize(B.n_nodes);
  for (Index i = 0; i < B.n_nodes; ++i) {
    const Index k = body.node_begin + i;
    B.arm_x[i] = nd.x0[k] - s.cx0;
    B.arm_y[i] = nd.y0[k] - s.cy0;
    B.mass += nd.mass[k];
    B.inertia += nd.mass[k] * (B.arm_x[i] * B.arm_x[i] + B.arm_y[i] * B.arm_y[i]);
  }
  for (Index i = surf.body_node_begin[b]; i < surf.body_node_end[b]; ++i)
    B.boundary.push_back(surf.node[i] - body.node_begin);
  const bool compliance = settings.contact_compliance;
  const bool recovery = settings.stress_recovery == StressRecovery::static_correction;
  if (modes > 0 || compliance || recovery) {
    GrainModes g = build_grain_modes(model, b, force);
    if (damping && modes > 0) add_modal_damping(model, b, g, damping);  // a rigid grain has no modes to damp
    std::vector<Index> elastic;  // ascending frequency (the eigen-solver's order)
    for (Index j = 0; j < g.n_dof(); ++j)
      if (g.omega[j] > 0) elastic.push_back(j);
    B.n_modes = modes > 0 ? modes_without_split_pair(g, elastic, modes) : 0;
    if (compliance || recovery) {
      ResidualFlexibility R = residual_flexibility(g, elastic, B.n_modes, B.boundary);
      if (compliance) B.boundary_compliance = residual_compliance(model, surf, b, R);
      if (recovery) B.residual = std::move(R);
    }
    const std::vector<std::vector<Real>> rigid = rigid_modes(g, B.arm_x, B.arm_y);
    const Index n = g.n_dof();
    std::vector<std::vector<Real>> kept;
    B.phi.assign(2 * static_cast<size_t>(B.n_nodes) * B.n_modes, 0.0);
    for (Index m = 0; m < B.n_modes; ++m) {
      const Index j = elastic[m];
      std::vector<Real> psi(g.psi.begin() + static_cast<std::ptrdiff_t>(j) * n,
                            g.psi.begin() + static_cast<std::ptrdiff_t>(j + 1) * n);
      // Exactly M-orthogonal to the rigid modes (the eigen-solver's are so to
      // its round-off and the difference quotient's O(h^2)), and to the modes
      // kept before it: the modal motion then carries no momentum.
      for (const auto& r : rigid) remove_component(psi, r);
      for (const auto& o : kept) remove_component(psi, o);
      normalise(psi);
      kept.push_back(psi);
      for (Index r = 0; r < n; ++r)
        B.phi[2 * (static_cast<size_t>(r / 2) * B.n_modes + m) + r % 2] = psi[r] / g.sqrt_mass[r];
      B.omega2.push_back(g.omega[j] * g.omega[j]);
      B.omega_max = std::max(B.omega_max, g.omega[j]);
    }
    B.damping_matrix = retained_damping(g, elastic, B.n_modes);
  }
  B.inv_mass_eff.assign(B.n_nodes, 0.0);
  for (Index i = 0; i < B.n_nodes; ++i) {
    Real e = 1 / B.mass + (B.arm_x[i] * B.arm_x[i] + B.arm_y[i] * B.arm_y[i]) / B.inertia;
    const Real* ph = B.phi.data() + 2 * static_cast<size_t>(i) * B.n_modes;
    for (Index j = 0; j < B.n_modes; ++j) e += ph[2 * j] * ph[2 * j] + ph[2 * j + 1] * ph[2 * j + 1];
    B.inv_mass_eff[i] = e;
  }
  bases_.push_back(std::move(B));
  keys.push_back(std::move(key));
  return static_cast<Index>(bases_.size()) - 1;
}

Real ReducedGrains::modes_stable_dt() const {
  Real dt = std::numeric_limits<Real>::infinity();
  for (const ReducedBasis& B : bases_) {
    if (B.omega_max > 0) dt = std::min(dt, 2 / B.omega_max);
    if (B.damping_matrix.empty()) continue;
    const Index K = B.n_modes;
    for (Index j = 0; j < K; ++j) {
      Real row = 0;
      for (Index k = 0; k < K; ++k) row += std::abs(B.damping_matrix[static_cast<size_t>(k) * K + j]);
      const Real om = std::sqrt(B.omega2[j]), xi = row / (2 * om);
      dt = std::min(dt, 2 / om * (std::sqrt(1 + xi * xi) - xi));
    }
  }
  return dt;
}

void ReducedGrains::contact_bound_inputs(Index n_nodes, Real engaged_nodes, std::vector<Real>& mass,
                                         std::vector<Real>& omega) const {
  mass.assign(n_nodes, 0.0);
  omega.assign(n_nodes, 0.0);
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0) continue;
    const ReducedBasis& B = bases_[basis_of_[b]];
    const Index base = model_.bodies[b].node_begin;
    for (Index i = 0; i < B.n_nodes; ++i) {
      mass[base + i] = 1 / (engaged_nodes * B.inv_mass_eff[i]);
      omega[base + i] = B.omega_max;
    }
  }
}

std::vector<Real> ReducedGrains::contact_compliance(Index n_nodes) const {
  std::vector<Real> c(static_cast<size_t>(n_nodes), 0.0);
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0) continue;
    const ReducedBasis& B = bases_[basis_of_[b]];
    const Index base = model_.bodies[b].node_begin;
    for (size_t k = 0; k < B.boundary_compliance.size(); ++k) c[base + B.boundary[k]] = B.boundary_compliance[k];
  }
  return c;
}

void ReducedGrains::project(Model& model, Index b, Real dt) {
  const ReducedBasis& B = bases_[basis_of_[b]];
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  const RigidState s = fit_rigid_motion(model, b);
  ReducedState& S = state_[b];
  S.cx = s.cx;
  S.cy = s.cy;
  S.theta = s.theta;
  S.vx = s.vx;
  S.vy = s.vy;
  S.omega = s.omega;
  S.q.assign(B.n_modes, 0.0);
  S.p.assign(B.n_modes, 0.0);
  // Body-frame displacement at t and velocity relative to the rigid field at
  // t - dt/2, in the frame of the half step (the inverse of place()).
  const Real c = std::cos(s.theta), sn = std::sin(s.theta);
  const Real th = s.theta - 0.5 * s.omega * dt;
  const Real ch = std::cos(th), sh = std::sin(th);
  Real ke_nodes = 0;
  for (Index i = 0; i < B.n_nodes; ++i) {
    const Index k = body.node_begin + i;
    const Real m = nd.mass[k];
    ke_nodes += 0.5 * m * (nd.vx[k] * nd.vx[k] + nd.vy[k] * nd.vy[k]);
    const Real rx = nd.x[k] - s.cx, ry = nd.y[k] - s.cy;
    const Real ux = c * rx + sn * ry - B.arm_x[i], uy = -sn * rx + c * ry - B.arm_y[i];
    const Real ax = ch * B.arm_x[i] - sh * B.arm_y[i], ay = sh * B.arm_x[i] + ch * B.arm_y[i];
    const Real dvx = nd.vx[k] - (s.vx - s.omega * ay), dvy = nd.vy[k] - (s.vy + s.omega * ax);
    const Real wx = ch * dvx + sh * dvy, wy = -sh * dvx + ch * dvy;
    const Real* ph = B.phi.data() + 2 * static_cast<size_t>(i) * B.n_modes;
    for (Index j = 0; j < B.n_modes; ++j) {
      S.q[j] += m * (ph[2 * j] * ux + ph[2 * j + 1] * uy);
      S.p[j] += m * (ph[2 * j] * wx + ph[2 * j + 1] * wy);
    }
  }
  dropped_ += std::max<Real>(ke_nodes - state_kinetic_energy(B, S), 0);
  live_[b] = 1;
  place(model, b, false, dt);
}

void ReducedGrains::set_live(Model& model, const std::vector<std::uint8_t>* active, Real dt) {
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0) continue;
    const bool on = active == nullptr || (*active)[b] != 0;
    if (on && !live_[b]) project(model, b, dt);
    live_[b] = on ? 1 : 0;
  }
}

Real ReducedGrains::kinetic_energy() const {
  Real e = 0;
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] >= 0 && live_[b]) e += state_kinetic_energy(bases_[basis_of_[b]], state_[b]);
  }
  return e;
}

// ---- checkpoints ------------------------------------------------------------
namespace {
constexpr char kReducedMagic[9] = "GFREDUC1";
constexpr std::uint32_t kReducedVersion = 1;
}  // namespace

void ReducedGrains::save_state(std::vector<char>& out) const {
  StateWriter w(out, kReducedMagic, kReducedVersion);
  w.put_vector(basis_of_);
  w.put_vector(live_);
  for (Index b = 0; b < static_cast<Index>(basis_of_.size()); ++b) {
    if (basis_of_[b] < 0) continue;
    const ReducedState& S = state_[b];
    for (const Real v : {S.cx, S.cy, S.theta, S.vx, S.vy, S.omega}) w.put(v);
    w.put_vector(S.q);
    w.put_vector(S.p);
  }
  w.put(interior_stale_);
  w.put(dt_);
  for (const Step s : grain_steps_) w.put(s);
  w.put(dropped_);
  w.put(max_engaged_);
}

void ReducedGrains::restore_state(const std::vector<char>& in) {
  StateReader r(in, kReducedMagic, 1, kReducedVersion, "reduced-grain state");
  const auto nb = static_cast<std::int64_t>(basis_of_.size());
  std::vector<Index> basis_of;
  r.get_vector(basis_of, "basis of each body", nb);
  if (basis_of != basis_of_)
    throw Error("reduced-grain state: the grains' models (fem, modal, rigid and K) differ from this run's");
  r.get_vector(live_, "live flags", nb);
  for (Index b = 0; b < nb; ++b) {
    if (basis_of_[b] < 0) continue;
    ReducedState& S = state_[b];
    for (Real* v : {&S.cx, &S.cy, &S.theta, &S.vx, &S.vy, &S.omega}) r.get(*v);
    const auto k = static_cast<std::int64_t>(bases_[basis_of_[b]].n_modes);
    r.get_vector(S.q, "modal amplitudes", k);
    r.get_vector(S.p, "modal velocities", k);
  }
  r.get(interior_stale_);
  r.get(dt_);
  for (Step& s : grain_steps_) r.get(s);
  r.get(dropped_);
  r.get(max_engaged_);
}

}  // namespace granfem
