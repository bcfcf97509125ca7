// The team chooser's decisions (solver/core/team_chooser.hpp), fed synthetic
// call times (record() is told what a call cost; nothing here reads the
// clock's speed): the way that costs less per item wins, a probe is judged by
// the cheapest call of its burst, a way that keeps losing is probed less and
// less often, and the floor and a single thread are never overruled.
#include <gtest/gtest.h>

#include <vector>

#include "solver/core/team_chooser.hpp"

namespace granfem {
namespace {

constexpr Index kItems = 10000, kFloor = 2048;

// One call: the chooser's way (the team of 2, or 1), recorded at the cost
// per item of that way [s].
int call(TeamChooser& c, double serial_cost, double team_cost) {
  const int T = c.choose(2, kItems, kFloor);
  if (c.timing()) c.record(T, kItems, (T > 1 ? team_cost : serial_cost) * kItems);
  return T;
}

TEST(TeamChooser, BelowTheFloorOrOnOneThreadNoTeamIsTaken) {
  TeamChooser c;
  EXPECT_EQ(c.choose(2, kFloor - 1, kFloor), 1);
  EXPECT_FALSE(c.timing());
  EXPECT_EQ(c.choose(1, 10 * kFloor, kFloor), 1);
  EXPECT_FALSE(c.timing());
  c.set_adaptive(false);
  EXPECT_EQ(c.choose(2, kFloor, kFloor), 2);  // not adaptive: the team at the floor
  EXPECT_FALSE(c.timing());
}

// The case the burst exists for: the first team call after a serial one pays
// a sleeping thread's wake-up (here 20x the work), the others run at 0.6 of
// the serial cost. Judged by single calls the team always lost; judged by a
// burst's cheapest call, and with the wake-up call kept out of the team's
// running cost, the team keeps the loop but for the serial probes.
TEST(TeamChooser, ATeamWhoseFirstCallPaysTheWakeUpIsJudgedByItsWarmCalls) {
  TeamChooser c;
  const double serial = 10e-9, warm_team = 6e-9, cold_team = 200e-9;
  int team = 0, last = 1;
  for (int k = 0; k < 1000; ++k) {
    const int T = c.choose(2, kItems, kFloor);
    ASSERT_TRUE(c.timing());
    c.record(T, kItems, (T > 1 ? (last == 1 ? cold_team : warm_team) : serial) * kItems);
    team += T > 1;
    last = T;
  }
  // 4 measuring serial, then the team; each serial probe burst (4 calls,
  // never cheaper) followed by a cold team call: at most a few percent
  // serial over 1,000 calls.
  EXPECT_GE(team, 950);
}

// Under load the team is slower on every call, warm or not: the calling
// thread keeps the loop, and the probes get rarer (interval doubling), so the
// team's share of 10,000 calls stays below 1 %.
TEST(TeamChooser, ATeamSlowerOnEveryCallIsProbedLessAndLessOften) {
  TeamChooser c;
  int team = 0;
  std::vector<int> team_calls_at;
  for (int k = 0; k < 10000; ++k)
    if (call(c, 10e-9, 10.000001e-9) > 1) {
      ++team;
      team_calls_at.push_back(k);
    }
  EXPECT_LT(team, 100);
  // The gaps between probe bursts grow: the last gap is longer than the first.
  ASSERT_GE(team_calls_at.size(), 12u);
  const int first_gap = team_calls_at[8] - team_calls_at[7];  // after the measuring burst and one probe
  const int last_gap = team_calls_at.back() - team_calls_at[team_calls_at.size() - 5];
  EXPECT_GT(last_gap, 4 * first_gap);
}

// When the load changes, the choice follows: a team that was slower becomes
// faster and is taken after its next probe, and the reverse within a few
// calls of the running cost. (The slower team here loses by 1e-7 of a call:
// the quiet time after a losing probe, 1,000 times its loss in wall-clock
// seconds, is then nanoseconds, and the test never waits on the clock.)
TEST(TeamChooser, TheChoiceFollowsAChangeOfCost) {
  TeamChooser c;
  const auto team_calls = [&](int n, double serial, double team) {
    int k = 0;
    for (int i = 0; i < n; ++i) k += call(c, serial, team) > 1;
    return k;
  };
  EXPECT_LT(team_calls(200, 10e-9, 10.000001e-9), 40);  // loaded: serial but for the probes
  // Idle again: the team from its next probe on (the interval the loaded
  // phase reached, 256 calls at most after 200, then a few serial probes).
  EXPECT_GT(team_calls(2000, 10e-9, 5e-9), 1600);
  team_calls(50, 10e-9, 30e-9);                         // loaded again
  // The running cost has turned: serial, but for at most one probe burst
  // (whether one falls here depends on the probe interval and on the quiet
  // time after the last losing probe, which is wall-clock).
  EXPECT_LE(team_calls(20, 10e-9, 30e-9), 4);
}

}  // namespace
}  // namespace granfem
