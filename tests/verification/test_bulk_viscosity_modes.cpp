// Bulk viscosity's linear term as modal damping (solver/elements/bulk_viscosity.hpp,
// solver/activity/grain_modes.hpp): a free grain ringing in one of its normal
// modes decays in the element run at the rate c_j = phi_j^T C phi_j that the
// modal damping gives that mode (high modes within a few steps' worth of
// their periods, the lowest barely at all), and a sleeping grain that keeps
// its vibration in its modes rings down as the all-active run does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "solver/activity/activity_manager.hpp"
#include "solver/elements/element_kernels.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

constexpr BulkViscosity kLinear{0, 0.06};  // LS-DYNA's and Abaqus/Explicit's linear coefficient alone

// A steel disk at rest and its normal modes with the linear term's modal
// damping, from the element kernels (the solver's own set-up: masses from a
// constructed solver).
struct DiskModes {
  Model m = steel_model();
  ElementReference r;
  BulkViscosityBlock bulk;
  GrainModes modes;
  DiskModes() {
    add_disk(m, 0, 0, 0, 0);
    SolverSettings ss;
    ss.bulk_viscosity = kLinear;
    ExplicitSolver assemble(m, ss);  // lumped masses into m
    r = build_element_reference(m.blocks[0], m.nodes, std::get<LinearElastic>(m.materials[0]), m.plane, m.thickness,
                                ss.hourglass_coefficient);
    bulk.area0.assign(r.n, 0);
    for (Index e = 0; e < r.n; ++e) bulk.area0[e] = r.wt[e] / m.thickness;
    bulk.rho_q2c = r.rho * kLinear.linear * std::sqrt((r.lambda + 2 * r.mu) / r.rho);
    const BodyForceFunction force = block_force_function(r, m.nodes.n_nodes());
    const BodyForceFunction damping = [this](Index, const Real* vx, const Real* vy, Real* fx, Real* fy) {
      std::fill(fx, fx + m.nodes.n_nodes(), 0.0);
      std::fill(fy, fy + m.nodes.n_nodes(), 0.0);
      bulk_viscosity_reference_forces(r, bulk, 0, r.n, vx, vy, fx, fy);
    };
    modes = build_grain_modes(m, 0, force);
    add_modal_damping(m, 0, modes, damping);
  }
};

// The element run's energy decay rate [1/s] of the disk started in mode j
// (velocity field phi_j, peak node speed 1e-3 m/s) over `steps` steps.
Real element_decay_rate(const DiskModes& d, Index j, Step steps, Real& dt) {
  Model m = d.m;
  const Index n = d.modes.n_dof();
  const Real* psi = d.modes.psi.data() + static_cast<size_t>(j) * n;
  Real vmax = 0;
  for (Index i = 0; i < n; ++i) vmax = std::max(vmax, std::abs(psi[i] / d.modes.sqrt_mass[i]));
  for (Index i = 0; i < d.modes.n_nodes; ++i) {
    m.nodes.vx[i] = 1e-3 / vmax * psi[2 * i] / d.modes.sqrt_mass[2 * i];
    m.nodes.vy[i] = 1e-3 / vmax * psi[2 * i + 1] / d.modes.sqrt_mass[2 * i + 1];
  }
  SolverSettings ss;
  ss.bulk_viscosity = kLinear;
  ExplicitSolver s(m, ss);
  dt = s.dt();
  auto stored = [&] {
    s.update_energy();
    const EnergyLedger& l = s.energy();
    return l.kinetic + l.internal + l.hourglass;
  };
  const Real e0 = stored();
  s.run(steps);
  const Real e1 = stored();
  EXPECT_LT(s.energy().balance_error(), 1e-6);  // the ledger books what it took
  return std::log(e0 / e1) / (static_cast<Real>(steps) * dt);
}

TEST(BulkViscosityModes, RingingFreeGrainDecaysAtTheLinearTermsModalRates) {
  const DiskModes d;
  const Index n = d.modes.n_dof();
  // The lowest vibration mode, and of the ten highest the most damped.
  Index lo = -1, hi = -1;
  for (Index j = 0; j < n; ++j)
    if (d.modes.omega[j] > 0 && (lo < 0 || d.modes.omega[j] < d.modes.omega[lo])) lo = j;
  std::vector<Index> order(n);
  for (Index j = 0; j < n; ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return d.modes.omega[a] > d.modes.omega[b]; });
  for (int k = 0; k < 10; ++k)
    if (hi < 0 || d.modes.damping[order[k]] > d.modes.damping[hi]) hi = order[k];
  const Real zeta_hi = d.modes.damping[hi] / (2 * d.modes.omega[hi]);
  const Real zeta_lo = d.modes.damping[lo] / (2 * d.modes.omega[lo]);
  Real dt = 0;
  // High mode: over about two of its energy e-foldings.
  const Real rate_hi = element_decay_rate(d, hi, 40, dt);
  const Step steps_hi = static_cast<Step>(std::ceil(2 / (d.modes.damping[hi] * dt)));
  const Real rate_hi_long = element_decay_rate(d, hi, steps_hi, dt);
  // Lowest mode: 20,000 steps (1.5 ms, ~60 of its periods).
  const Real rate_lo = element_decay_rate(d, lo, 20000, dt);
  // The damped central-difference recurrence's own energy decay per unit
  // time, -ln(1 - c dt) / dt (grain_modes.hpp, ModalState): c (1 + c dt / 2 + ...),
  // 8 % above c for the high mode (c dt = 0.15), the same as c for the lowest.
  const auto discrete = [&](Real c) { return -std::log(1 - c * dt) / dt; };
  const Real pred_hi = discrete(d.modes.damping[hi]), pred_lo = discrete(d.modes.damping[lo]);
  std::printf(
      "modes: highest damped omega %.4e rad/s zeta %.4f (c %.4e 1/s), element run's rate %.4e (%lld steps), "
      "%.4e (40 steps); lowest omega %.4e rad/s zeta %.3e (c %.4e 1/s), element run's rate %.4e, energy lost "
      "per period %.3e (highest: %.3e); discrete predictions %.4e, %.4e (dt %.4e s)\n",
      d.modes.omega[hi], zeta_hi, d.modes.damping[hi], rate_hi_long, static_cast<long long>(steps_hi), rate_hi,
      d.modes.omega[lo], zeta_lo, d.modes.damping[lo], rate_lo,
      1 - std::exp(-rate_lo * 2 * 3.141592653589793 / d.modes.omega[lo]),
      1 - std::exp(-rate_hi_long * 2 * 3.141592653589793 / d.modes.omega[hi]), pred_hi, pred_lo, dt);
  // The highest modes are damped at about Q2 = 0.06 (the element's
  // dilatational mode has exactly Q2; measured 0.069), the lowest at 1e-2 of
  // that or less (measured 1.4e-4, 2e-3 of it): the linear term's ratio grows
  // with the frequency.
  EXPECT_GT(zeta_hi, 0.03);
  EXPECT_LT(zeta_lo, 1e-2 * zeta_hi);
  // The element run follows the predicted rate of the high mode: 2 % over
  // six e-foldings (measured -0.6 %, 40 steps), 8 % over its first two
  // (+5.2 %, 14 steps). The modal rate is the diagonal of the damping matrix;
  // its off-diagonal terms hand part of the energy to neighbouring modes,
  // which decay at their own rates, most visibly at the start.
  EXPECT_NEAR(rate_hi_long / pred_hi, 1.0, 0.08);
  EXPECT_NEAR(rate_hi / pred_hi, 1.0, 0.02);
  // The lowest mode to 1 % (measured -0.5 %), and it is barely touched: it
  // loses under 1 % of its energy per period (measured 0.18 %; the high
  // mode: 63 % per period).
  EXPECT_NEAR(rate_lo / pred_lo, 1.0, 0.01);
  const Real period_lo = 2 * 3.141592653589793 / d.modes.omega[lo];
  EXPECT_LT(1 - std::exp(-rate_lo * period_lo), 1e-2);
}

// The grain's largest von Mises every `every` steps up to `steps`.
std::vector<Real> vm_history(const BulkViscosity& bv, bool asleep, Step steps, Step every) {
  Model m = steel_model();
  ringing_disk(m, 1e-3);  // contact_test_support.hpp (as test_modal_sleep)
  SolverSettings ss;
  ss.bulk_viscosity = bv;
  ss.activity.enabled = asleep;
  ss.activity.vibration = ActivitySettings::Vibration::modal;
  ExplicitSolver s(m, ss, ContactSettings{});
  std::vector<Real> h, vm;
  for (Step k = s.step_count(); k < steps; k = s.step_count()) {
    if (k % every == 0) {
      s.von_mises(vm);
      h.push_back(*std::max_element(vm.begin(), vm.end()));
    }
    const Step next = std::min(steps, (k / every + 1) * every);
    s.set_next_stop(s.time() + static_cast<Real>(next - k) * s.dt());
    s.step();
  }
  if (asleep) {
    EXPECT_EQ(s.activity()->n_vibrating(), 1);
    EXPECT_LT(s.counters().element_updates, 100000);  // it slept: 1.28e6 all-active
  }
  return h;
}

Real relative_rms(const std::vector<Real>& a, const std::vector<Real>& ref, size_t from = 0) {
  Real e2 = 0, r2 = 0;
  for (size_t k = from; k < ref.size(); ++k) {
    e2 += (a[k] - ref[k]) * (a[k] - ref[k]);
    r2 += ref[k] * ref[k];
  }
  return std::sqrt(e2 / r2);
}

TEST(BulkViscosityModes, SleepingGrainWithKeptModesRingsDownAsTheAllActiveRun) {
  const Step steps = 20000, every = 97;  // 1.5 ms, samples off any mode's step grid
  const std::vector<Real> active = vm_history(bulk_viscosity_lsdyna, false, steps, every);
  const std::vector<Real> asleep = vm_history(bulk_viscosity_lsdyna, true, steps, every);
  const std::vector<Real> undamped_asleep = vm_history({}, true, steps, every);
  const size_t q = active.size() / 4;
  Real first = 0, last = 0;
  for (size_t k = 0; k < q; ++k) first += active[k] * active[k];
  for (size_t k = active.size() - q; k < active.size(); ++k) last += active[k] * active[k];
  const Real ring_down = std::sqrt(last / first);
  const Real err = relative_rms(asleep, active), err_undamped = relative_rms(undamped_asleep, active);
  const Real err_late = relative_rms(asleep, active, q);
  std::printf(
      "sleeping ringing grain, lsdyna, 20000 steps: all-active von Mises last/first quarter rms %.3f; "
      "modal history error %.3e (%.3e after the first quarter; undamped modes: %.3e)\n",
      ring_down, err, err_late, err_undamped);
  // Precondition: bulk viscosity visibly rings the grain down (0.32).
  ASSERT_LT(ring_down, 0.5);
  // The damped modes follow it: 1.5e-4 over the whole history and after its
  // first quarter (measured 7.3e-5 and 1.0e-4: what is left is the
  // linearisation and the spin's coupling of the modes). That needs the
  // whole modal damping matrix (coupled_modal_damping.hpp): with its diagonal
  // alone the error was 0.047 and 0.026, the coupling it leaves out moving
  // energy between the highest modes in their first few periods (the +5 %
  // rate of a single high mode over its first two e-foldings above). The
  // quadratic term is left out (1e-3 of the linear one at these rates). Kept
  // undamped, the sleeping grain misses by 4.2.
  EXPECT_LT(err, 1.5e-4);
  EXPECT_LT(err_late, 1.5e-4);
  EXPECT_GT(err_undamped, 1.0);
}

}  // namespace
}  // namespace granfem
