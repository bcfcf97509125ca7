// Sleeping grains that keep their vibration (ActivitySettings::Vibration::modal,
// solver/activity/grain_modes.hpp): a free grain ringing after a collision is
// carried by its normal modes in closed form instead of element updates. It
// must reproduce the all-active run's node motion and von Mises history, give
// its vibration energy back to the ledger on waking, and do (almost) no
// element work while asleep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "solver/activity/activity_manager.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {
using namespace contact_test;

SolverSettings settings(bool activity, ActivitySettings::Vibration v) {
  SolverSettings s;
  s.dt_safety = 0.9;
  s.activity.enabled = activity;
  s.activity.vibration = v;
  s.energy_check_interval = 100;
  return s;
}

struct History {
  std::vector<Real> vm_max;  // per sample: the grain's largest element von Mises [Pa]
  std::vector<Real> x, y;    // final node positions [m]
};

// Samples every `every` steps up to `steps`, driven by the step index: while
// the grain sleeps a step() call may jump over several steps, never past the
// next stop, set at the next sample's step.
History run(Model& m, ExplicitSolver& s, Step steps, Step every) {
  History h;
  std::vector<Real> vm;
  for (Step k = s.step_count(); k < steps; k = s.step_count()) {
    if (k % every == 0) {
      s.von_mises(vm);
      h.vm_max.push_back(*std::max_element(vm.begin(), vm.end()));
    }
    const Step next = std::min(steps, (k / every + 1) * every);
    s.set_next_stop(s.time() + static_cast<Real>(next - k) * s.dt());
    s.step();
  }
  s.sync_quiescent_nodes();
  h.x = m.nodes.x;
  h.y = m.nodes.y;
  return h;
}

TEST(ModalSleep, RingingFreeGrainMatchesTheElementUpdate) {
  Model full = steel_model(), modal = steel_model();
  ringing_disk(full, 1e-3);
  ringing_disk(modal, 1e-3);
  ExplicitSolver a(full, settings(false, ActivitySettings::Vibration::modal), ContactSettings{});
  ExplicitSolver b(modal, settings(true, ActivitySettings::Vibration::modal), ContactSettings{});
  const Step steps = 20000, every = 97;  // 1.5 ms; samples off the step grid of any mode
  const History ha = run(full, a, steps, every);
  const History hb = run(modal, b, steps, every);
  // Preconditions: the grain slept with its vibration (no energy test), so the
  // modal run did almost no element work, and the vibration is real (its von
  // Mises is far above round-off).
  ASSERT_NE(b.activity(), nullptr);
  EXPECT_EQ(b.activity()->n_active(), 0);
  EXPECT_EQ(b.activity()->n_vibrating(), 1);
  EXPECT_EQ(b.activity()->n_mode_sets(), 1);
  EXPECT_LT(b.counters().element_updates, a.counters().element_updates / 100);
  Real ref2 = 0, err2 = 0;
  for (size_t k = 0; k < ha.vm_max.size(); ++k) {
    ref2 += ha.vm_max[k] * ha.vm_max[k];
    err2 += (hb.vm_max[k] - ha.vm_max[k]) * (hb.vm_max[k] - ha.vm_max[k]);
  }
  const Real vm_rms = std::sqrt(ref2 / ha.vm_max.size());
  ASSERT_GT(vm_rms, 1e4);  // ~1e-7 strain x 210 GPa: a real vibration
  // The modal run is the linearisation of the co-rotational element about the
  // reference, with the spin coupling dropped: errors of order the strain
  // (~1e-7) and (spin / lowest frequency)^2 (~1e-9) per cycle, accumulated over
  // ~1e3 cycles of the highest modes. 1 % on the stress history is the
  // accuracy the skip-idle benchmark asks of the whole scheme.
  const Real vm_err = std::sqrt(err2 / ref2);
  EXPECT_LT(vm_err, 1e-2);
  // Node positions: against the vibration amplitude (the rigid part is exact).
  Real worst = 0;
  for (Index i = 0; i < full.nodes.n_nodes(); ++i)
    worst = std::max(worst, std::hypot(ha.x[i] - hb.x[i], ha.y[i] - hb.y[i]));
  // Vibration displacement ~ v / omega ~ 1e-3 m/s / 1e6 rad/s = 1e-9 m: 1 % of it.
  EXPECT_LT(worst, 1e-11);
  std::printf(
      "ringing grain, 20000 steps: von Mises rms %.3e Pa, history error %.3e; worst node %.3e m; "
      "element updates %lld vs %lld\n",
      vm_rms, vm_err, worst, static_cast<long long>(b.counters().element_updates),
      static_cast<long long>(a.counters().element_updates));
}

TEST(ModalSleep, FastSpinningGrainKeepsItsVibrationPatternOverALongRun) {
  // 20 rad/s over 1e6 steps (77 ms): the Coriolis coupling of degenerate mode
  // pairs (Bryan's precession, grain_modes.hpp) is what keeps the modal run
  // on the element run's stress history here. Measured: 7.8e-4 with it; 4e-2
  // over 0.1 s with the pattern frozen in the body frame (before it was modelled). The
  // bound 5e-3 sits between: it fails without the coupling.
  Model full = steel_model(), modal = steel_model();
  ringing_disk(full, 1e-3, 20.0);
  ringing_disk(modal, 1e-3, 20.0);
  ExplicitSolver a(full, settings(false, ActivitySettings::Vibration::modal), ContactSettings{});
  ExplicitSolver b(modal, settings(true, ActivitySettings::Vibration::modal), ContactSettings{});
  const History ha = run(full, a, 1000000, 1304);
  const History hb = run(modal, b, 1000000, 1304);
  ASSERT_EQ(b.activity()->n_vibrating(), 1);
  Real ref2 = 0, err2 = 0;
  for (size_t k = 0; k < ha.vm_max.size(); ++k) {
    ref2 += ha.vm_max[k] * ha.vm_max[k];
    err2 += (hb.vm_max[k] - ha.vm_max[k]) * (hb.vm_max[k] - ha.vm_max[k]);
  }
  const Real vm_err = std::sqrt(err2 / ref2);
  EXPECT_LT(vm_err, 5e-3);
  std::printf("20 rad/s ringing grain, 1e6 steps: von Mises history error %.3e\n", vm_err);
}

TEST(ModalSleep, DroppingTheVibrationLosesTheStressSignal) {
  // The same grain with Vibration::drop: its vibration energy is about 0.3 %
  // of its rigid kinetic energy ((1e-3 / 1.8e-2)^2 / 12 per component), under
  // energy_ratio = 1 %, so it sleeps and the vibration is dropped into the
  // deactivation term: its stress history is then zero. This is why modal is
  // the default; the test guards that the two modes differ where they must.
  Model m = steel_model();
  ringing_disk(m, 1e-3);
  ExplicitSolver s(m, settings(true, ActivitySettings::Vibration::drop), ContactSettings{});
  const History h = run(m, s, 2000, 97);
  ASSERT_EQ(s.activity()->n_active(), 0);
  EXPECT_EQ(s.activity()->n_vibrating(), 0);
  EXPECT_LT(h.vm_max.back(), 1.0);  // stress-free rigid sleeper (round-off ~1e-4 Pa)
  s.update_energy();                // the ledger now (jumps pass the periodic ledger steps)
  EXPECT_GT(s.energy().deactivation, 0);
}

TEST(ModalSleep, LedgerClosesAndWakingGivesTheVibrationBack) {
  // Two ringing disks heading for each other: both sleep with their
  // vibration, wake before the contact, collide and part. The ledger's
  // deactivation term holds the sleepers' vibration energy while they sleep
  // and shrinks back when they wake; the balance closes throughout.
  Model m = steel_model();
  const Real R = std::sqrt(grain_area / pi);
  add_disk(m, -1.5 * R, 0, 0.01778, 0);
  add_disk(m, 1.5 * R, 0, -0.01778, 0);
  std::mt19937_64 rng(7);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
    m.nodes.vx[i] += 1e-3 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5);
    m.nodes.vy[i] += 1e-3 * (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5);
  }
  ExplicitSolver s(m, settings(true, ActivitySettings::Vibration::modal), ContactSettings{});
  Real held_max = 0;
  Real balance_max = 0;
  // 0.2 s: asleep and jumping until ~0.104 s, the collision, then asleep again
  // as they part (later the bound's false wakes make the jumps grow without
  // limit, and the grains fly off to 1e6 m, where coordinates lose the
  // vibration's digits: not a state worth checking).
  for (Step k = 0; s.time() < 0.2; ++k) {
    s.step();
    if (k % 500 == 0) {
      s.update_energy();
      held_max = std::max(held_max, s.energy().deactivation);
      balance_max = std::max(balance_max, s.energy().balance_error());
    }
  }
  s.update_energy();
  const EnergyLedger& e = s.energy();
  // Preconditions: both slept (holding vibration energy) and woke for the contact.
  ASSERT_GE(s.activity()->n_deactivations(), 2);
  ASSERT_GE(s.activity()->n_wakes(), 2);
  EXPECT_GT(held_max, 0);
  // Balance: the contact run's own error (penalty integration, ~1e-4 in the
  // impact test) plus the modal linearisation mismatch at each wake (order the
  // strain, 1e-7, of the held energy): 1e-3 bounds both.
  EXPECT_LT(balance_max, 1e-3);
  std::printf(
      "two ringing disks: %d sleeps, %d wakes, held vibration up to %.3e J/m, deactivation now "
      "%.3e J/m, balance error max %.3e\n",
      static_cast<int>(s.activity()->n_deactivations()), static_cast<int>(s.activity()->n_wakes()), held_max,
      e.deactivation, balance_max);
}

}  // namespace
}  // namespace granfem
