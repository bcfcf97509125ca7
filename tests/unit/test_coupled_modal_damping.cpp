// The coupled damped recurrence in closed form (coupled_modal_damping.hpp):
// against the recurrence stepped one step at a time, for a system whose
// damping matrix couples every mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "solver/activity/coupled_modal_damping.hpp"

namespace granfem {
namespace {

// n modes: two rigid (omega 0), the rest spread over a decade up to near the
// step's limit, with a full symmetric positive semi-definite D (B B^T, B
// random) scaled so that the most damped mode has c dt ~ 0.15 (a grain's
// highest modes under bulk viscosity's linear term).
GrainModes coupled_system(Index n, Real dt, unsigned seed) {
  GrainModes g;
  g.n_nodes = n / 2;
  g.omega.assign(n, 0);
  for (Index j = 2; j < n; ++j) g.omega[j] = (0.15 + 1.7 * (j - 2) / (n - 3)) / dt;
  std::mt19937 rng(seed);
  std::normal_distribution<Real> normal;
  std::vector<Real> B(static_cast<size_t>(n) * n, 0.0);
  for (Index i = 2; i < n; ++i)
    for (Index k = 0; k < n; ++k) B[static_cast<size_t>(i) * n + k] = normal(rng);
  g.damping_matrix.assign(static_cast<size_t>(n) * n, 0.0);
  Real dmax = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) {
      Real s = 0;
      for (Index k = 0; k < n; ++k) s += B[static_cast<size_t>(i) * n + k] * B[static_cast<size_t>(j) * n + k];
      g.damping_matrix[static_cast<size_t>(j) * n + i] = s;
      if (i == j) dmax = std::max(dmax, s);
    }
  for (Real& d : g.damping_matrix) d *= 0.15 / (dt * dmax);
  return g;
}

TEST(CoupledModalDamping, ClosedFormIsTheSteppedRecurrence) {
  const Index n = 24;
  const Real dt = 7e-8;
  const GrainModes g = coupled_system(n, dt, 7);
  const CoupledModalDamping d = build_coupled_damping(g, dt);
  ASSERT_EQ(static_cast<Index>(d.modes.size()), n - 2);  // every vibration mode, no rigid one
  // Underdamped modes: conjugate pairs, each evaluated once (weight 2 and 0).
  const auto pairs = std::count(d.weight.begin(), d.weight.end(), 0.0);
  std::printf("%lld conjugate pairs of %zu eigenvalues\n", static_cast<long long>(pairs), d.weight.size());
  EXPECT_EQ(pairs, std::count(d.weight.begin(), d.weight.end(), 2.0));
  EXPECT_GT(pairs, 0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<Real> q(n, 0.0), qm(n, 0.0);
  for (const Index j : d.modes) {
    q[j] = u(rng);
    qm[j] = u(rng);
  }
  const std::vector<Real> y = coupled_coordinates(d, q, qm);
  const Real bound = coupled_amplitude_bound(d, y);
  // The closed form at k = -1 and 0 gives the state it was made from.
  std::vector<Real> out(n, 0.0);
  coupled_amplitudes(d, y, 0, out);
  for (const Index j : d.modes) EXPECT_NEAR(out[j], q[j], 1e-12);
  coupled_amplitudes(d, y, -dt, out);
  for (const Index j : d.modes) EXPECT_NEAR(out[j], qm[j], 1e-12);
  // Stepped: q_{k+1} = (2 - dt^2 omega^2) q_k - q_{k-1} - dt D (q_k - q_{k-1}).
  Real worst = 0, peak = 0, norm0 = 0;
  for (const Index j : d.modes) norm0 += q[j] * q[j];
  for (Step k = 1; k <= 4000; ++k) {
    std::vector<Real> next(n, 0.0);
    for (const Index i : d.modes) {
      Real damp = 0;
      for (const Index j : d.modes) damp += g.damping_matrix[static_cast<size_t>(j) * n + i] * (q[j] - qm[j]);
      next[i] = (2 - dt * dt * g.omega[i] * g.omega[i]) * q[i] - qm[i] - dt * damp;
    }
    qm = q;
    q = next;
    if (k % 97 != 0 && k != 4000) continue;
    coupled_amplitudes(d, y, static_cast<Real>(k) * dt, out);
    Real e2 = 0, r2 = 0;
    for (const Index j : d.modes) {
      e2 += (out[j] - q[j]) * (out[j] - q[j]);
      r2 += q[j] * q[j];
    }
    worst = std::max(worst, std::sqrt(e2 / norm0));
    peak = std::max(peak, std::sqrt(r2));
  }
  // Round-off of 4,000 stepped products against one closed-form evaluation
  // (3.8e-14 of the initial amplitude with every component kept) plus the
  // components left out once decayed below 1e-13 of the bound (34 |q0| here):
  // 1e-10 (measured 1.8e-12). The state decays (the damping reaches every
  // mode through D), and never beyond the bound.
  Real r2 = 0;
  for (const Index j : d.modes) r2 += q[j] * q[j];
  std::printf(
      "coupled closed form vs stepped: worst %.3e of |q0|; peak %.4e, bound %.4e; |q| after 4000 steps %.3e of |q0|\n",
      worst, peak, bound, std::sqrt(r2 / norm0));
  EXPECT_LT(worst, 1e-10);
  EXPECT_LE(peak, bound);
  EXPECT_LT(std::sqrt(r2 / norm0), 0.5);
}

TEST(CoupledModalDamping, WithoutADampingMatrixTheDiagonalServes) {
  GrainModes g = coupled_system(12, 7e-8, 3);
  g.damping_matrix.clear();
  EXPECT_TRUE(build_coupled_damping(g, 7e-8).empty());
  // Modes at or above the step's limit are not carried, hence not coupled.
  GrainModes h = coupled_system(12, 7e-8, 3);
  h.omega[11] = 2.5 / 7e-8;
  EXPECT_EQ(build_coupled_damping(h, 7e-8).modes.size(), 9u);
}

}  // namespace
}  // namespace granfem
