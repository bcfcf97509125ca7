// The residual flexibility R = sum over the elastic modes j >= kept of
// phi_j phi_j^T / omega_j^2 (solver/fidelity/residual_flexibility.hpp), on the
// paper's 64-quad steel disk, checked against the stiffness it comes from:
//   - with every elastic mode (kept = 0), u = R f is the static deformation
//     under f balanced by the rigid-body inertia forces (inertia relief):
//     K u = f - M a, a the rigid acceleration of f (F / M and the angular
//     acceleration T / I about the mass centre), so the element forces at
//     x0 + u, -K u, balance f - M a;
//   - the truncated part plus the kept modes' static responses is the whole:
//     R_kept f + sum_{j < kept} phi_j (phi_j . f) / omega_j^2 = R_0 f.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/activity/grain_modes.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/fidelity/residual_flexibility.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

struct Disk {
  Model m = steel_model();
  ElementReference r;
  GrainModes modes;
  std::vector<Index> elastic;
  BodyForceFunction force;
  Disk() {
    add_disk(m, 0, 0, 0, 0);
    SolverSettings ss;
    ExplicitSolver assemble(m, ss);  // lumped masses into m
    r = build_element_reference(m.blocks[0], m.nodes, std::get<LinearElastic>(m.materials[0]), m.plane, m.thickness,
                                ss.hourglass_coefficient);
    force = block_force_function(r, m.nodes.n_nodes());
    modes = build_grain_modes(m, 0, force);
    for (Index j = 0; j < modes.n_dof(); ++j)
      if (modes.omega[j] > 0) elastic.push_back(j);
  }
  // The nodes of largest and smallest x (boundary nodes on the x axis).
  std::vector<Index> ends() const {
    const Nodes& nd = m.nodes;
    Index lo = 0, hi = 0;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      if (nd.x0[i] < nd.x0[lo]) lo = i;
      if (nd.x0[i] > nd.x0[hi]) hi = i;
    }
    return {hi, lo};
  }
};

// |force(x0 + u) + f - M a| / |f| over the nodes: the static residual of u
// under the loads f (fx, fy at the column nodes) with inertia relief.
Real static_residual(Disk& d, const std::vector<Index>& at, const std::vector<Real>& fx, const std::vector<Real>& fy,
                     const std::vector<Real>& u) {
  const Nodes& nd = d.m.nodes;
  const Index n = nd.n_nodes();
  Real M = 0, I = 0, cx = 0, cy = 0, F[2] = {0, 0}, T = 0;
  for (Index i = 0; i < n; ++i) {
    M += nd.mass[i];
    cx += nd.mass[i] * nd.x0[i];
    cy += nd.mass[i] * nd.y0[i];
  }
  cx /= M;
  cy /= M;
  for (Index i = 0; i < n; ++i) I += nd.mass[i] * (std::pow(nd.x0[i] - cx, 2) + std::pow(nd.y0[i] - cy, 2));
  std::vector<Real> ex(n, 0.0), ey(n, 0.0);
  for (size_t k = 0; k < at.size(); ++k) {
    ex[at[k]] += fx[k];
    ey[at[k]] += fy[k];
    F[0] += fx[k];
    F[1] += fy[k];
    T += (nd.x0[at[k]] - cx) * fy[k] - (nd.y0[at[k]] - cy) * fx[k];
  }
  std::vector<Real> x(n), y(n), gx(n), gy(n);
  for (Index i = 0; i < n; ++i) {
    x[i] = nd.x0[i] + u[2 * i];
    y[i] = nd.y0[i] + u[2 * i + 1];
  }
  d.force(0, x.data(), y.data(), gx.data(), gy.data());
  Real worst = 0, scale = 0;
  for (size_t k = 0; k < at.size(); ++k) scale = std::max(scale, std::hypot(fx[k], fy[k]));
  for (Index i = 0; i < n; ++i) {
    const Real ax = F[0] / M - T / I * (nd.y0[i] - cy), ay = F[1] / M + T / I * (nd.x0[i] - cx);
    worst = std::max(worst, std::hypot(gx[i] + ex[i] - nd.mass[i] * ax, gy[i] + ey[i] - nd.mass[i] * ay));
  }
  return worst / scale;
}

TEST(ResidualFlexibility, EveryElasticModeGivesTheStaticDeformationWithInertiaRelief) {
  Disk d;
  const std::vector<Index> at = d.ends();
  const ResidualFlexibility R = residual_flexibility(d.modes, d.elastic, 0, at);
  const Real f = 1e3;  // [N/m]: u ~ f / E ~ 5e-9 m, in the kernel's linear range
  // A squeeze (self-equilibrated: no rigid acceleration) and a single
  // oblique load (the inertia forces balance it).
  const std::vector<std::vector<Real>> loads_x = {{-f, f}, {-0.6 * f, 0}};
  const std::vector<std::vector<Real>> loads_y = {{0, 0}, {0.8 * f, 0}};
  for (size_t c = 0; c < loads_x.size(); ++c) {
    std::vector<Real> u(d.modes.n_dof(), 0.0);
    for (size_t k = 0; k < at.size(); ++k)
      add_static_response(R, static_cast<Index>(k), loads_x[c][k], loads_y[c][k], u.data());
    Real umax = 0;
    for (const Real v : u) umax = std::max(umax, std::abs(v));
    const Real res = static_residual(d, at, loads_x[c], loads_y[c], u);
    std::printf("load %zu: largest displacement %.3e m, static residual %.3e of the load\n", c, umax, res);
    EXPECT_GT(umax, 1e-10);
    // Measured 3.0e-6 and 3.6e-6 of the load: the stiffness the modes come
    // from is a difference quotient (O(h^2) and ~1e-9 relative round-off per
    // entry, weighted by 1 / omega^2 towards the lowest modes), and the
    // kernel is co-rotational; 1e-5 leaves a factor of 3. Without the
    // lowest 8 modes (R of a modal K = 8 grain alone) the residual is
    // 0.086 and 0.105 of the load (checked below against 1e-2), so the bound
    // tells them apart.
    EXPECT_LT(res, 1e-5);
    const ResidualFlexibility truncated = residual_flexibility(d.modes, d.elastic, 8, at);
    std::vector<Real> v(d.modes.n_dof(), 0.0);
    for (size_t k = 0; k < at.size(); ++k)
      add_static_response(truncated, static_cast<Index>(k), loads_x[c][k], loads_y[c][k], v.data());
    const Real res_truncated = static_residual(d, at, loads_x[c], loads_y[c], v);
    std::printf("load %zu: without the lowest 8 modes, static residual %.3e of the load\n", c, res_truncated);
    EXPECT_GT(res_truncated, 1e-2);
  }
}

TEST(ResidualFlexibility, TheTruncatedPartAndTheKeptModesMakeTheWhole) {
  Disk d;
  const std::vector<Index> at = d.ends();
  const Index kept = 8;
  const ResidualFlexibility all = residual_flexibility(d.modes, d.elastic, 0, at);
  const ResidualFlexibility rest = residual_flexibility(d.modes, d.elastic, kept, at);
  const Index n = d.modes.n_dof();
  const Real fx[2] = {-700, 300}, fy[2] = {200, -900};
  std::vector<Real> u_all(n, 0.0), u_split(n, 0.0);
  for (Index k = 0; k < 2; ++k) {
    add_static_response(all, k, fx[k], fy[k], u_all.data());
    add_static_response(rest, k, fx[k], fy[k], u_split.data());
  }
  for (Index m = 0; m < kept; ++m) {
    const Index j = d.elastic[m];
    const Real* psi = d.modes.psi.data() + static_cast<size_t>(j) * n;
    Real load = 0;  // phi_j . f
    for (Index k = 0; k < 2; ++k)
      load += psi[2 * at[k]] / d.modes.sqrt_mass[2 * at[k]] * fx[k] +
              psi[2 * at[k] + 1] / d.modes.sqrt_mass[2 * at[k] + 1] * fy[k];
    for (Index r = 0; r < n; ++r)
      u_split[r] += psi[r] / d.modes.sqrt_mass[r] * load / (d.modes.omega[j] * d.modes.omega[j]);
  }
  Real worst = 0, scale = 0;
  for (Index r = 0; r < n; ++r) {
    worst = std::max(worst, std::abs(u_split[r] - u_all[r]));
    scale = std::max(scale, std::abs(u_all[r]));
  }
  std::printf("split against whole: %.3e of the largest displacement\n", worst / scale);
  EXPECT_LT(worst / scale, 1e-12);  // sums of ~160 terms in another order: round-off
  // The compliance along a direction is positive (R is positive semi-definite).
  EXPECT_GT(normal_compliance(rest, 0, 1, 0), 0);
  EXPECT_GT(normal_compliance(all, 0, 1, 0), normal_compliance(rest, 0, 1, 0));  // keeping modes removes compliance
}

}  // namespace
}  // namespace granfem
