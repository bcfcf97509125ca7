// Whether one call of a parallel loop takes a team of threads or runs on the
// calling thread, chosen from its work and from what the two ways cost on
// this machine a moment ago.
//
// A team costs a wake-up and a barrier per region: a few microseconds on an
// idle machine (bench/results/kernel.md: at 1,024 elements a two-thread step
// costs twice the one-thread step), but hundreds of microseconds to
// milliseconds when other processes hold the cores, because the thread the
// barrier waits for is descheduled (bench/results/history.md, measured at load
// 8-9 on two cores: 2 threads slower than 1 at every plate size up to 33,000
// elements). No fixed threshold is right on a shared machine, so above a
// fixed floor (below which a team never pays, even idle) each loop times its
// calls: the way it takes is the one whose recent cost per item is lower, and
// the other way is retried now and then, less often each time it loses
// (probe interval doubling from 8 to 4,096 calls, and never sooner than 1,000
// times the time a losing probe lost: a loop's probes cost at most 0.1 % of
// the wall time), to follow a change of load. A probe is a burst of four
// calls judged by its cheapest, and the first team call after serial ones is
// left out of the team's running cost: it wakes a sleeping thread, and judged
// on that call the team lost to the calling thread where it was much faster
// (bench/results/history.md, "Threads on the idle VM"). The team is taken
// only below 0.8 of the calling thread's cost (team_chooser.cpp).
//
// Results never depend on the choice: the loops that use a chooser split
// their work in pieces that do not depend on the team (solver/time/phase_work.hpp,
// the contact slots), so the bits are the same whichever way a call went.
// The choice is therefore free to follow the wall clock; tests that need a
// team on every call above the floor switch the timing off (set_adaptive).
#pragma once
#include <chrono>
#include <cstdint>

#include "solver/core/types.hpp"

namespace granfem {

class TeamChooser {
 public:
  // The team for a call of `items` items: 1 below `floor` or with threads
  // <= 1, else threads or 1 as above.
  int choose(int threads, Index items, Index floor);
  // After a call that choose() sent to a team or timed (timing() true): its
  // wall time [s].
  void record(int team, Index items, double seconds);
  // Whether the call just chosen must be timed.
  bool timing() const { return timing_; }
  // false: every call at or above the floor takes the team (no timing).
  void set_adaptive(bool on) { adaptive_ = on; }

  std::int64_t team_calls() const { return team_calls_; }
  std::int64_t serial_calls() const { return serial_calls_; }

 private:
  double cost_[2] = {-1, -1};  // recent seconds per item: [0] serial, [1] team; -1 not measured
  std::int64_t calls_ = 0, next_probe_ = 0, interval_ = 8;
  double quiet_until_ = 0;  // no probe before this steady-clock time [s]
  bool probing_ = false, timing_ = false, adaptive_ = true;
  // The probe in progress: its way, calls left, cheapest cost per item so
  // far (-1 none), and what it lost against the other way [s].
  void start_burst(int way);
  int burst_way_ = 0, burst_left_ = 0, last_way_ = -1;  // last_way_: of the last timed call
  double burst_best_ = -1, burst_loss_ = 0;
  std::int64_t team_calls_ = 0, serial_calls_ = 0;
};

// Runs loop(T) with the team chooser's T, timing it when the chooser asks.
template <class Loop>
void run_chosen(TeamChooser& c, int threads, Index items, Index floor, Loop&& loop) {
  const int T = c.choose(threads, items, floor);
  if (!c.timing()) {
    loop(T);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  loop(T);
  c.record(T, items, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace granfem
