// The contact system's active set (solver/contact/contact_active_set.cpp): a
// grain that falls asleep or wakes changes which candidate slots are walked,
// and the lists are filtered again from those of the last build instead of
// being rebuilt.
//
// Checks, on three disks over a floor with an asperity (grain-grain,
// grain-wall and grain-asperity contact, with friction), moved by prescribed
// motions for 800 steps while the third disk sleeps and wakes every 40 steps:
//  - the forces, stored energy, dissipation and wall work of every step are
//    bitwise those of a contact system that rebuilds at every change of the
//    active set (the behaviour the filter replaces);
//  - it rebuilds far less often, and a grain that moved beyond the rebuild
//    travel while asleep does cause a rebuild when it wakes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "solver/contact/contact_system.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

// Rigid translation of body b by (vx, vy) over dt, velocities set to it.
void move_body(Model& m, Index b, Real vx, Real vy, Real dt) {
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.x[i] += vx * dt;
    m.nodes.y[i] += vy * dt;
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
}

TEST(ContactActiveSet, SleepAndWakeFilterTheListsWithTheForcesOfARebuild) {
  Model base = steel_model();
  for (int k = 0; k < 3; ++k) add_disk(base, 0, 0, 0, 0);
  // The mesh's outer radius (its boundary polygon has the grain's area, so
  // its vertices lie a little outside the equal-area radius).
  Real R = 0;
  for (Index i = base.bodies[0].node_begin; i < base.bodies[0].node_end; ++i)
    R = std::max(R, std::hypot(base.nodes.x[i], base.nodes.y[i]));
  const Real ra = 1e-3;                                                 // asperity radius [m]
  const Real y0 = ra + R - 1e-6;                                        // A on the asperity's top, 1 um into it
  const Real at[3][2] = {{0, y0}, {2 * R + 2e-6, y0}, {8 * R, 4 * R}};  // B 2 um beside A, C far away
  for (Index b = 0; b < 3; ++b) {
    const Real mass = 7850.0 * grain_area / (base.bodies[b].node_end - base.bodies[b].node_begin);
    for (Index i = base.bodies[b].node_begin; i < base.bodies[b].node_end; ++i) {
      base.nodes.x[i] = base.nodes.x0[i] += at[b][0];  // current and reference positions
      base.nodes.y[i] = base.nodes.y0[i] += at[b][1];
      base.nodes.mass[i] = mass;  // lumped masses (the dashpot's effective mass)
    }
  }
  RigidWall floor = floor_wall();
  floor.asperity_radius = ra;
  floor.asperity_s = {0.0};
  floor.length = 0.1;
  base.walls.push_back(floor);
  ContactSettings cs;
  cs.damping_ratio = 0.3;
  cs.friction.push_back({0, 0, {0.3, 0.3, 0}});  // grain-grain
  cs.friction.push_back({0, 1, {0.3, 0.3, 0}});  // grain-wall
  Model mf = base, mr = base;
  ContactSystem filtered(mf, cs), rebuilt(mr, cs);
  std::vector<std::uint8_t> on_f(3, 1), on_r(3, 1);
  filtered.set_active_bodies(&on_f);
  rebuilt.set_active_bodies(&on_r);
  const Real dt = 5e-8;
  Index touching = 0, wake_rebuilds = 0;
  Real dissipated = 0;
  for (int n = 0; n < 800; ++n) {
    if (n > 0 && n % 40 == 0) {  // C falls asleep or wakes
      on_f[2] = on_r[2] = static_cast<std::uint8_t>(1 - on_f[2]);
      filtered.set_active_bodies(&on_f);
      rebuilt.set_active_bodies(nullptr);  // drops the lists: the next call rebuilds
      rebuilt.set_active_bodies(&on_r);
    }
    for (Model* m : {&mf, &mr}) {
      move_body(*m, 0, 0.05, -0.01, dt);  // A slides over the asperity
      move_body(*m, 1, -2.0, 0, dt);      // B closes on A (80 um over the run, beyond the chords' sag)
      // C flies while asleep: 200 m/s x 40 steps = 0.4 mm a nap, beyond the
      // rebuild travel (half the skin, ~0.19 mm), so each wake must rebuild.
      if (!on_f[2]) move_body(*m, 2, 200, 0, dt);
      std::fill(m->nodes.fx.begin(), m->nodes.fx.end(), 0.0);
      std::fill(m->nodes.fy.begin(), m->nodes.fy.end(), 0.0);
    }
    const Index before = filtered.stats().broad_phase_rebuilds;
    Real ef[4] = {0, 0, 0, 0}, er[4] = {0, 0, 0, 0};
    filtered.add_forces(mf, dt, ef[0], ef[1], ef[2], ef[3]);
    rebuilt.add_forces(mr, dt, er[0], er[1], er[2], er[3]);
    if (n > 0 && n % 80 == 0) wake_rebuilds += filtered.stats().broad_phase_rebuilds - before;  // C woke
    // Bitwise: the same slots touch and are summed in the same order.
    ASSERT_EQ(std::memcmp(mf.nodes.fx.data(), mr.nodes.fx.data(), mf.nodes.fx.size() * sizeof(Real)), 0)
        << "step " << n;
    ASSERT_EQ(std::memcmp(mf.nodes.fy.data(), mr.nodes.fy.data(), mf.nodes.fy.size() * sizeof(Real)), 0)
        << "step " << n;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(ef[k], er[k]) << "step " << n << " energy " << k;
    touching = std::max(touching, filtered.stats().active_contacts);
    dissipated += ef[1];
  }
  const ContactStats& f = filtered.stats();
  const ContactStats& r = rebuilt.stats();
  std::printf(
      "active set: %ld rebuilds and %ld filters against %ld rebuilds; %ld rebuilds at the 10 wakes; "
      "%ld contacts at most, %.3e J/m dissipated by friction\n",
      static_cast<long>(f.broad_phase_rebuilds), static_cast<long>(f.active_set_updates),
      static_cast<long>(r.broad_phase_rebuilds), static_cast<long>(wake_rebuilds), static_cast<long>(touching),
      dissipated);
  // Validity: contact with friction happened (A on the asperity, B on A).
  ASSERT_GT(touching, 1);
  ASSERT_GT(dissipated, 0);
  // The rebuilding system rebuilt at each of the 19 changes; the filtering one
  // filtered at the 9 sleeps and the wakes that needed no rebuild.
  EXPECT_GE(r.broad_phase_rebuilds, 20);
  EXPECT_GT(f.active_set_updates, 0);
  EXPECT_LT(f.broad_phase_rebuilds, r.broad_phase_rebuilds);
  // Every wake after a 0.4 mm flight rebuilt (10 wakes at steps 80, 160, ... 800 - 80).
  EXPECT_EQ(wake_rebuilds, 9);
}

}  // namespace
}  // namespace granfem
