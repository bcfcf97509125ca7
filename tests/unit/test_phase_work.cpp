// The parallel phases' pieces and their team decision (solver/time/phase_work.hpp):
// the split over threads is contiguous and balanced, and a run whose awake work
// crosses the team threshold both ways (grains waking and falling asleep) has
// the same bits at one and two threads, the energy ledger included.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "solver/activity/activity_manager.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"
#include "solver/time/phase_work.hpp"

namespace granfem {
namespace {

TEST(PhaseWork, PiecesDoNotDependOnTheThreadCountAndSplitContiguously) {
  PhaseWork w;
  w.add_range(0, 0, 1000, 256);  // 256, 256, 256, 232
  w.add_range(1, 2000, 2064, 256);
  w.add_range(1, 3000, 3001, 256);
  ASSERT_EQ(w.n_pieces(), 6u);
  EXPECT_EQ(w.n_items(), 1000 + 64 + 1);
  EXPECT_EQ(w.piece(3).begin, 768);
  EXPECT_EQ(w.piece(3).end, 1000);
  EXPECT_EQ(w.piece(4).group, 1);
  for (int T = 1; T <= 8; ++T) {
    EXPECT_EQ(w.first_piece(0, T), 0u);
    EXPECT_EQ(w.first_piece(T, T), w.n_pieces());
    for (int t = 0; t < T; ++t) EXPECT_LE(w.first_piece(t, T), w.first_piece(t + 1, T));
  }
  // Two threads: the first piece starting at or past half the items (532.5)
  // is piece 3 (item 768): pieces 0-2 (768 items) to thread 0.
  EXPECT_EQ(w.first_piece(1, 2), 3u);
}

// The paper's cell at the solid fraction it states (0.55, about 160 round
// grains of 64 elements and 81 nodes) with quiescent grains and random grain
// velocities: every grain is free at the start and falls asleep at the first
// check (step 50), then collisions wake them, and the awake count climbs
// through the threshold with grains waking and sleeping around it (17 <-> 19
// near step 4,300). The team thresholds are set at 18 grains.
struct CellRun {
  std::vector<Real> state;     // x, y, vx, vy, fx, fy of every node
  std::vector<Real> energies;  // kinetic, internal, bulk viscosity's of every ledger pass (each 100 steps)
  EnergyLedger ledger;
  ExplicitSolver::TeamCounts teams;
  int rises = 0, falls = 0;  // crossings of the element threshold by the awake elements
};

constexpr Index kGrains = 18;
constexpr Index kElementThreshold = kGrains * 64, kNodeThreshold = kGrains * 81;

CellRun run_cell(int threads, Real t_end) {
  SceneSpec spec;
  spec.packing.count = 0;
  spec.packing.solid_fraction = 0.55;
  spec.packing.seed = 1;
  spec.cell.bottom.roughness = 1.0;
  spec.cell.bottom.vx = 0.01778;
  spec.initial.mode = InitialVelocitySpec::Mode::gaussian;
  spec.initial.sigma = 0.3;  // [m/s]: a collision every few hundred microseconds
  Model m = build_scene(spec);
  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.threads = threads;
  ss.activity.enabled = true;
  ss.energy_check_interval = 100;
  ss.bulk_viscosity = bulk_viscosity_lsdyna;  // its power is a per-piece sum too
  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.25, 0.25, 0}});
  cs.friction.push_back({0, 1, {0.25, 0.25, 0}});
  ExplicitSolver s(m, ss, cs);
  s.set_team_thresholds(kElementThreshold, kNodeThreshold, false);  // the team whenever above
  CellRun r;
  bool above = s.activity()->n_active() * 64 >= kElementThreshold;
  while (s.time() < t_end) {
    s.step();
    const bool now = s.activity()->n_active() * 64 >= kElementThreshold;
    if (s.step_count() % 100 == 1)
      r.energies.insert(r.energies.end(),
                        {s.energy().kinetic, s.energy().internal, s.energy().bulk_viscosity_dissipated});
    r.rises += now && !above;
    r.falls += above && !now;
    above = now;
  }
  s.update_energy();
  const Nodes& nd = s.current_nodes();
  for (const std::vector<Real>* v : {&nd.x, &nd.y, &nd.vx, &nd.vy, &nd.fx, &nd.fy})
    r.state.insert(r.state.end(), v->begin(), v->end());
  r.ledger = s.energy();
  r.teams = s.team_counts();
  return r;
}

bool same_bits(const void* a, const void* b, size_t n) { return std::memcmp(a, b, n) == 0; }

TEST(PhaseWork, RunCrossingTheTeamThresholdBothWaysHasTheSameBitsAtOneAndTwoThreads) {
  const Real t_end = 4e-4;  // 5,700 steps
  const CellRun one = run_cell(1, t_end), two = run_cell(2, t_end);
  // Preconditions: the awake work crossed the threshold both ways, and the
  // two-thread run used a team for some phases and ran others serially.
  ASSERT_GT(two.rises, 1);
  ASSERT_GT(two.falls, 1);
  ASSERT_GT(two.teams.team_phases, 0);
  ASSERT_GT(two.teams.serial_phases, 0);
  EXPECT_EQ(one.teams.team_phases, 0);
  ASSERT_EQ(one.state.size(), two.state.size());
  EXPECT_TRUE(same_bits(one.state.data(), two.state.data(), one.state.size() * sizeof(Real)));
  // Every ledger term: the per-piece sums are added in piece order at any thread count.
  ASSERT_EQ(one.energies.size(), two.energies.size());
  for (size_t i = 0; i < one.energies.size(); ++i)
    ASSERT_EQ(one.energies[i], two.energies[i]) << "ledger pass " << i / 3 << ", term " << i % 3;
  EXPECT_EQ(one.ledger.kinetic, two.ledger.kinetic);
  EXPECT_EQ(one.ledger.internal, two.ledger.internal);
  EXPECT_EQ(one.ledger.hourglass, two.ledger.hourglass);
  EXPECT_EQ(one.ledger.bulk_viscosity_dissipated, two.ledger.bulk_viscosity_dissipated);
  EXPECT_EQ(one.ledger.friction_dissipated, two.ledger.friction_dissipated);
  EXPECT_EQ(one.ledger.balance_error(), two.ledger.balance_error());
  std::printf("awake-work crossings: %d up, %d down; 2 threads: %lld team phases, %lld serial\n", two.rises, two.falls,
              static_cast<long long>(two.teams.team_phases), static_cast<long long>(two.teams.serial_phases));
}

}  // namespace
}  // namespace granfem
