// Bulk viscosity (solver/elements/bulk_viscosity.hpp): the element kernels'
// pressure q = rho l (Q1^2 l min(eps_v_dot, 0)^2 - Q2 c eps_v_dot) against its
// closed form on one element of each kind at a known volumetric rate (the
// quadratic term absent in expansion, a spin giving none), the AVX-512 kernel
// against the portable one bit for bit, the ledger closing with the new term in
// a head-on impact, and a bitwise restart with its state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "solver/activity/activity_manager.hpp"
#include "solver/core/errors.hpp"
#include "solver/elements/bulk_viscosity_step.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

bool same_bits(const std::vector<Real>& a, const std::vector<Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0;
}

// Bulk viscosity's block state for reference r (as the solver builds it).
BulkViscosityBlock bulk_block(const ElementReference& r, const BulkViscosity& bv, Real thickness) {
  BulkViscosityBlock b;
  b.area0.assign(r.n, 0);
  for (int p = 0; p < r.npt; ++p)
    for (Index e = 0; e < r.n; ++e) b.area0[e] += r.wt[p * r.n + e] / thickness;
  b.prev.assign(static_cast<size_t>(4 * r.npt) * r.n, 0);
  b.cur = b.prev;
  const Real c = std::sqrt((r.lambda + 2 * r.mu) / r.rho);
  b.rho_q1sq = r.rho * bv.quadratic * bv.quadratic;
  b.rho_q2c = r.rho * bv.linear * c;
  return b;
}

// One 1 mm cell of `kind` (tri3: two triangles), deformed by F0 = R(0.3)
// diag(1.01, 0.995) and moving with v = L x, L = (rate / 2) I + spin [[0, -1],
// [1, 0]]: tr(F_dot F^-1) = tr L = rate exactly, and the spin changes no volume.
struct OneCell {
  Model m = steel_model();
  ElementReference r;
  std::vector<Real> x, y, vx, vy;
  OneCell(ElementKind kind, Real rate, Real spin) {
    RectangleMeshSpec s;
    s.lx = s.ly = 1e-3;
    s.kind = kind;
    add_rectangle_body(m, s);
    r = build_element_reference(m.blocks[0], m.nodes, std::get<LinearElastic>(m.materials[0]), m.plane, m.thickness,
                                0.1);
    const Real th = 0.3, c = std::cos(th), sn = std::sin(th);
    const Real f11 = 1.01 * c, f12 = -0.995 * sn, f21 = 1.01 * sn, f22 = 0.995 * c;
    for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
      const Real X = m.nodes.x0[i], Y = m.nodes.y0[i];
      x.push_back(f11 * X + f12 * Y);
      y.push_back(f21 * X + f22 * Y);
      vx.push_back(0.5 * rate * x.back() - spin * y.back());
      vy.push_back(spin * x.back() + 0.5 * rate * y.back());
    }
  }
  Real det() const { return 1.01 * 0.995; }
};

// q of every point of the cell from the kernel's W = w q cof(F): W_11 = w q F22.
// [out] power: the kernel's (W_n + 0) : F_dot [W]; cf: the corner forces.
std::vector<Real> kernel_q(OneCell& k, const BulkViscosity& bv, Real& power, std::vector<Real>* cf = nullptr) {
  BulkViscosityBlock b = bulk_block(k.r, bv, k.m.thickness);
  const corotational::BulkKernelView v{k.vx.data(),  k.vy.data(), b.area0.data(), b.prev.data(),
                                       b.cur.data(), b.rho_q1sq,  b.rho_q2c};
  std::vector<Real> corner(2 * k.r.npe * k.r.n, 0.0);
  power = 0;
  EXPECT_EQ(element_forces(k.r, k.x.data(), k.y.data(), 0, k.r.n, corner.data(), nullptr, &v, &power), 0);
  const Real f22 = 0.995 * std::cos(0.3);
  std::vector<Real> q;
  for (int p = 0; p < k.r.npt; ++p)
    for (Index e = 0; e < k.r.n; ++e) q.push_back(b.cur[(p * 4 + 0) * k.r.n + e] / (k.r.wt[p * k.r.n + e] * f22));
  if (cf) *cf = corner;
  return q;
}

TEST(BulkViscosity, SingleElementGetsTheAnalyticPressureOfBothTerms) {
  const Real rho = 7850, c = dilatational_wave_speed(LinearElastic{210e9, 0.294, 7850.0}, PlaneMode::plane_strain);
  Real worst = 0;
  for (const ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3})
    for (const Real rate : {-1e4, -50.0, 50.0, 1e4}) {  // [1/s]: compression and expansion, the quadratic term
      // from 0.6 % (50/s) to 56 % (1e4/s) of the linear one in compression
      OneCell k(kind, rate, 2e3);
      Real power = 0;
      const std::vector<Real> q = kernel_q(k, bulk_viscosity_lsdyna, power);
      Real expected_power = 0;
      for (size_t i = 0; i < q.size(); ++i) {
        const Index e = static_cast<Index>(i % k.r.n);
        const Real area0 = kind == ElementKind::tri3 ? 0.5e-6 : 1e-6;
        const Real l = std::sqrt(k.det() * area0);
        const Real m = std::min(rate, 0.0);
        const Real q_exact = rho * l * (1.5 * 1.5 * l * m * m - 0.06 * c * rate);
        // 1e-13: the rate is J_dot / J from positions and velocities whose
        // differences cancel (spin 2e3 rad/s against rates down to 50/s);
        // measured 1.1e-14 relative at worst.
        EXPECT_NEAR(q[i], q_exact, 1e-13 * std::abs(q_exact)) << "kind " << static_cast<int>(kind) << " rate " << rate;
        worst = std::max(worst, std::abs(q[i] - q_exact) / std::abs(q_exact));
        expected_power += k.r.wt[(i / k.r.n) * k.r.n + e] * q_exact * k.det() * rate;  // sum_a g_a . v_a = w q J rate
      }
      EXPECT_NEAR(power, expected_power, 1e-13 * std::abs(expected_power));  // as q
      EXPECT_LT(power, 0) << "the viscous forces work against the motion";
    }
  std::printf("single element: q off its closed form by %.2e relative at worst\n", worst);
  // Expansion with the quadratic term alone: no pressure at all (bitwise the
  // elastic forces), and in compression exactly rho Q1^2 l^2 rate^2.
  for (const ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3}) {
    OneCell k(kind, 1e4, 0);
    Real power = 0;
    std::vector<Real> cf_bulk, cf_plain(2 * k.r.npe * k.r.n, 0.0);
    for (const Real qv : kernel_q(k, {1.5, 0}, power, &cf_bulk)) EXPECT_EQ(qv, 0.0);
    element_forces(k.r, k.x.data(), k.y.data(), 0, k.r.n, cf_plain.data(), nullptr);
    EXPECT_TRUE(same_bits(cf_bulk, cf_plain));
    OneCell kc(kind, -1e4, 0);
    const Real area0 = kind == ElementKind::tri3 ? 0.5e-6 : 1e-6;
    for (const Real qv : kernel_q(kc, {1.5, 0}, power))
      EXPECT_NEAR(qv, rho * 2.25 * kc.det() * area0 * 1e8, 1e-13 * rho * 2.25 * area0 * 1e8);  // as above
  }
  // A spin alone: no volume change, no pressure (to the round-off of the
  // rate: |q| below 1e-9 of the pressure a 1/s rate would give).
  OneCell k(ElementKind::quad4_1pt, 0.0, 2e3);
  Real power = 0;
  for (const Real qv : kernel_q(k, bulk_viscosity_lsdyna, power)) EXPECT_LT(std::abs(qv), 1e-9 * rho * 1e-3 * 0.06 * c);
}

TEST(BulkViscosity, Avx512KernelHasThePortableBits) {
  // The distorted, non-affinely deformed 7 x 5 plate of
  // Quad4OnePoint.Avx512KernelHasThePortableBits, moving with a non-affine
  // velocity field that compresses some elements and expands others: corner
  // forces, W_n and the power sum of the AVX-512 kernel have the portable
  // kernel's bits, and so do those of the ledger's energy pass.
  Model m = steel_model();
  RectangleMeshSpec s;
  s.lx = 4.2e-3;
  s.ly = 3e-3;
  s.nx = 7;
  s.ny = 5;
  s.distortion = 0.2;
  add_rectangle_body(m, s);
  const ElementReference r =
      build_element_reference(m.blocks[0], m.nodes, std::get<LinearElastic>(m.materials[0]), m.plane, m.thickness, 0.1);
  const Index nn = m.nodes.n_nodes();
  std::vector<Real> x = m.nodes.x, y = m.nodes.y, xy(2 * nn), vx(nn), vy(nn);
  for (Index i = 0; i < nn; ++i) {
    x[i] += 1e-5 * std::sin(3e3 * m.nodes.y0[i]) + 2e-4 * m.nodes.y0[i];
    y[i] += 1e-5 * std::cos(2e3 * m.nodes.x0[i] * m.nodes.y0[i] * 1e3);
    xy[2 * i] = x[i];
    xy[2 * i + 1] = y[i];
    vx[i] = 0.3 * std::sin(2.1e3 * m.nodes.x0[i] + 1e3 * m.nodes.y0[i]);
    vy[i] = 0.2 * std::cos(1.7e3 * m.nodes.y0[i]);
  }
  for (Index begin : {0, 2}) {
    BulkViscosityBlock bp = bulk_block(r, bulk_viscosity_lsdyna, m.thickness), ba = bp, be = bp;
    for (size_t i = 0; i < bp.prev.size(); ++i) bp.prev[i] = ba.prev[i] = be.prev[i] = 1e-3 * std::sin(1.0 * i);
    auto view = [&](BulkViscosityBlock& b) {
      return corotational::BulkKernelView{vx.data(),    vy.data(),  b.area0.data(), b.prev.data(),
                                          b.cur.data(), b.rho_q1sq, b.rho_q2c};
    };
    const corotational::BulkKernelView vp = view(bp), va = view(ba), ve = view(be);
    std::vector<Real> portable(2 * 4 * r.n, 0.0), avx(portable.size(), 0.0), energy(portable.size(), 0.0);
    Real pp = 0, pa = 0, pe = 0;
    EXPECT_EQ(element_forces(r, x.data(), y.data(), begin, r.n, portable.data(), nullptr, &vp, &pp), 0);
    corotational::Energies en;
    EXPECT_EQ(element_forces(r, x.data(), y.data(), begin, r.n, energy.data(), &en, &ve, &pe), 0);
    EXPECT_TRUE(same_bits(portable, energy));
    EXPECT_TRUE(same_bits(bp.cur, be.cur));
    EXPECT_EQ(std::memcmp(&pp, &pe, sizeof pp), 0);
    const int bad = quad4_1pt_forces_from_pairs(r, xy.data(), begin, r.n, avx.data(), &va, &pa);
    if (bad < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
    EXPECT_EQ(bad, 0);
    EXPECT_TRUE(same_bits(portable, avx)) << "begin " << begin;
    EXPECT_TRUE(same_bits(bp.cur, ba.cur)) << "begin " << begin;
    EXPECT_EQ(std::memcmp(&pp, &pa, sizeof pp), 0) << pp << " vs " << pa;
    // The precondition: the velocity field compresses and expands (both
    // signs of W), and the pressure is a visible part of the forces.
    Real wmin = 0, wmax = 0;
    for (Index e = begin; e < r.n; ++e) {
      wmin = std::min(wmin, bp.cur[e]);
      wmax = std::max(wmax, bp.cur[e]);
    }
    EXPECT_LT(wmin, 0);
    EXPECT_GT(wmax, 0);
  }
}

// Two disks in a head-on impact at 1 m/s (the grains' ringing after it is
// what bulk viscosity damps); [out] restitution, contact steps.
struct Impact {
  Real restitution = 0, balance = 0, bulk = 0, imbalance = 0, scale = 0;
  Step contact_steps = 0, steps = 0;
  BulkStepCheck check;
  Real dt = 0;
  std::string stopped;  // a StabilityError's text ("" when the impact ran through)
};
Impact head_on(const BulkViscosity& bv, Real v_close) {
  Model m = steel_model();
  const Real R = round_outer_radius(grain_area, 16);
  const Real gap = 2e-7;
  add_disk(m, -R - gap / 2, 0, v_close, 0);
  add_disk(m, R + gap / 2, 0, 0, 0);
  SolverSettings ss;
  ss.bulk_viscosity = bv;
  ContactSettings cs;
  ExplicitSolver solver(m, ss, cs);
  Step first = -1, last = -1;
  Impact out;
  out.dt = solver.dt();
  for (Step n = 0; n < 200000; ++n) {
    try {
      solver.step();
    } catch (const StabilityError& e) {
      out.stopped = e.what();
      break;
    }
    const bool touching = solver.contact()->stats().active_contacts > 0;
    if (touching) {
      if (first < 0) first = n;
      last = n;
    }
    if (first >= 0 && !touching && n - last > 3 * (last - first) + 2000) break;
  }
  out.check = solver.bulk_step_check();
  out.steps = solver.step_count();
  if (!out.stopped.empty()) return out;
  Real v0x, v0y, v1x, v1y;
  solver.body_mean_velocity(0, v0x, v0y);
  solver.body_mean_velocity(1, v1x, v1y);
  out.restitution = (v1x - v0x) / v_close;
  out.contact_steps = last - first + 1;
  solver.update_energy();
  const EnergyLedger& l = solver.energy();
  out.balance = l.balance_error();
  out.bulk = l.bulk_viscosity_dissipated;
  out.imbalance = l.imbalance();
  out.scale = l.max_energy_seen;
  return out;
}

TEST(BulkViscosity, LedgerClosesWithItsDissipationInAHeadOnImpact) {
  const Impact off = head_on({}, 1.0), on = head_on(bulk_viscosity_lsdyna, 1.0);
  std::printf(
      "impact 1 m/s: restitution %.5f (off) %.5f (lsdyna), contact steps %lld / %lld, balance %.2e / %.2e, "
      "bulk viscosity dissipated %.3e of the largest energy\n",
      off.restitution, on.restitution, static_cast<long long>(off.contact_steps),
      static_cast<long long>(on.contact_steps), off.balance, on.balance, on.bulk / on.scale);
  EXPECT_EQ(off.bulk, 0.0);
  // 1e-3 as HeadOnImpact (the stiff penalty spring's O(dt^2) work mismatch);
  // with bulk viscosity its work is booked in the same central-difference form.
  EXPECT_LT(on.balance, 1e-3);
  // The bound can tell: leaving the term out would miss by its whole size,
  // over 5x the tolerance.
  EXPECT_GT(std::abs(on.imbalance - on.bulk) / on.scale, 5e-3);
  // It dissipates: restitution below the undamped run's.
  EXPECT_LT(on.restitution, off.restitution);
}

// The quadratic term's share of the stable step, checked at every ledger pass
// (solver/elements/bulk_viscosity_step.hpp). On one element at a known rate:
// the closed form LS-DYNA's step formula gives; none in expansion. In the
// head-on impact: checked all along, the paper's defaults far from the step,
// and a quadratic coefficient large enough to cross it stops the run naming it.
TEST(BulkViscosity, QuadraticTermsStepLimitIsCheckedAsTheRunGoes) {
  const Real c = dilatational_wave_speed(LinearElastic{210e9, 0.294, 7850.0}, PlaneMode::plane_strain);
  for (const ElementKind kind : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3})
    for (const Real rate : {-1e4, 1e4}) {
      OneCell k(kind, rate, 2e3);
      k.m.nodes.x = k.x, k.m.nodes.y = k.y, k.m.nodes.vx = k.vx, k.m.nodes.vy = k.vy;
      const BulkViscosityBlock b = bulk_block(k.r, bulk_viscosity_lsdyna, k.m.thickness);
      BulkStepCheck seen;
      check_bulk_viscosity_step(k.r, b, k.m.nodes, 0, 0, k.r.n, 7, seen);
      const Real area0 = kind == ElementKind::tri3 ? 0.5e-6 : 1e-6;
      const Real l = std::sqrt(k.det() * area0), xi_q = rate < 0 ? 2.25 * l * -rate / c : 0.0;
      // The element with the smallest limit: every element of the cell has
      // the same rate; its limit is (2 / omega_max) (sqrt(1 + xi^2) - xi).
      const Index e = seen.element;
      const Real xi = 0.06 * k.r.omega_max[e] * std::sqrt(area0) / (2 * c) + xi_q;
      // 1e-12: the rate from positions and velocities as in the pressure
      // test above (1e-13 there), through the square root of the factor.
      EXPECT_NEAR(seen.xi_quadratic, xi_q, 1e-12 * 2.25 * l * 1e4 / c) << static_cast<int>(kind);
      EXPECT_NEAR(seen.step, (std::sqrt(1 + xi * xi) - xi) * 2 / k.r.omega_max[e], 1e-12 * seen.step);
      EXPECT_NEAR(seen.rate, rate < 0 ? rate : 0.0, 1e-12 * 1e4);
      EXPECT_EQ(seen.step_seen, 7);
    }
  const Impact paper = head_on(bulk_viscosity_lsdyna, 1.0);
  std::printf("impact 1 m/s, LS-DYNA defaults: %lld checks, quadratic ratio at most %.3e, smallest limit %.4f dt\n",
              static_cast<long long>(paper.check.checks), paper.check.xi_quadratic, paper.check.step / paper.dt);
  EXPECT_TRUE(paper.stopped.empty()) << paper.stopped;
  EXPECT_EQ(paper.check.checks, paper.steps / 100 + 1);  // every ledger pass, steps 0, 100, ...
  EXPECT_GT(paper.check.xi_quadratic, 0.0);              // the impact compresses
  EXPECT_GT(paper.check.step, paper.dt);
  // A quadratic coefficient 67x LS-DYNA's (4,400x its term) at 4 m/s lowers an
  // element's limit below the step (dt_safety 0.9): the run stops and says so.
  const Impact big = head_on({100, 0.06}, 4.0);
  std::printf("impact 4 m/s, Q1 = 100: stopped at step %lld (%s)\n", static_cast<long long>(big.steps),
              big.stopped.c_str());
  EXPECT_NE(big.stopped.find("bulk viscosity"), std::string::npos) << big.stopped;
  EXPECT_NE(big.stopped.find("solver.bulk_viscosity.quadratic"), std::string::npos);
  EXPECT_LT(big.check.step, big.dt);
}

// N + M steps in one go against N steps, save, a new solver on a fresh model,
// restore, M steps: bit for bit with bulk viscosity's W arrays and running
// sums in the checkpoint (and, with activity, the sleeping grains' modal
// damping). A ringing grain hits another at 1 m/s; a third rings alone and
// sleeps with its kept, damped vibration.
void restart_is_bitwise(bool activity) {
  const Real R = round_outer_radius(grain_area, 16);
  auto scene = [&] {
    Model m = steel_model();
    add_disk(m, -R - 1e-6, 0, 1.0, 0);
    add_disk(m, R + 1e-6, 0, 0, 0);
    add_disk(m, 10 * R, 0, 0, 0.01);
    for (Index i = m.bodies[2].node_begin; i < m.bodies[2].node_end; ++i) m.nodes.vx[i] = 1e-3 * std::sin(1.0 * i);
    return m;
  };
  SolverSettings ss;
  ss.bulk_viscosity = bulk_viscosity_lsdyna;
  ss.threads = 1;
  ss.energy_check_interval = 37;  // the save lands between ledger passes
  ss.activity.enabled = activity;
  ss.activity.check_interval = 20;
  const Step N = 301, M = 400;
  Model a = scene();
  ExplicitSolver sa(a, ss, ContactSettings{});
  sa.run(N);
  std::vector<char> blob;
  sa.save_state(blob);
  const Model saved = a;  // the checkpoint's model copy
  sa.run(M);
  Model c = scene();
  ExplicitSolver sc(c, ss, ContactSettings{});
  c.nodes.x = saved.nodes.x;
  c.nodes.y = saved.nodes.y;
  c.nodes.vx = saved.nodes.vx;
  c.nodes.vy = saved.nodes.vy;
  c.nodes.fx = saved.nodes.fx;
  c.nodes.fy = saved.nodes.fy;
  sc.restore_state(blob);
  sc.run(M);
  sa.sync_quiescent_nodes();
  sc.sync_quiescent_nodes();
  EXPECT_TRUE(same_bits(a.nodes.x, c.nodes.x));
  EXPECT_TRUE(same_bits(a.nodes.vy, c.nodes.vy));
  sa.update_energy();
  sc.update_energy();
  EXPECT_EQ(sa.energy().bulk_viscosity_dissipated, sc.energy().bulk_viscosity_dissipated);
  EXPECT_GT(sa.energy().bulk_viscosity_dissipated, 0);  // the precondition: it worked
  if (activity) {
    EXPECT_GE(sa.activity()->n_deactivations(), 1);  // the ringing grain slept with its damped modes
  }
}

TEST(BulkViscosity, RestartWithItsStateIsBitwise) { restart_is_bitwise(false); }
TEST(BulkViscosity, RestartWithDampedSleepingModesIsBitwise) { restart_is_bitwise(true); }

}  // namespace
}  // namespace granfem
