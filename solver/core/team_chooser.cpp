// TeamChooser (team_chooser.hpp): the team or the calling thread, by recent cost.
#include "solver/core/team_chooser.hpp"

#include <algorithm>

namespace granfem {

namespace {
constexpr std::int64_t kFirstInterval = 8, kLongestInterval = 4096;
constexpr double kWeight = 0.25;  // of the newest call in the recent cost (a few calls' memory)
constexpr int kBurst = 4;         // calls of the other way per probe
// The team is taken only when it costs less than this share of the calling
// thread's time: where the two are close, each switch moves the loop's data
// between the cores' caches, which the loop's own timing does not see (a free
// plate where the two ways cost about the same per step was slower when the
// choice followed the timing alone than either way kept: bench/results/history.md,
// "Threads on the idle VM").
constexpr double kTeamMargin = 0.8;
// A losing probe's loss (its time less what the preferred way would have
// taken) buys no probe for kQuiet times as long: the probes of a loop cost
// at most 1/kQuiet of the run's wall time, however bad the other way is (an
// empty two-thread region cost 0.2-10 ms at load 4-9 on two cores,
// bench/results/threads.md; at 1/200 the eight loops of a dense step
// together lost ~5 % to probes under load 5, bench/results/history.md).
constexpr double kQuiet = 1000;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int TeamChooser::choose(int threads, Index items, Index floor) {
  timing_ = false;
  probing_ = false;
  if (threads <= 1 || items < floor) {
    ++serial_calls_;
    return 1;
  }
  if (!adaptive_) {
    ++team_calls_;
    return threads;
  }
  timing_ = true;
  int way = burst_way_;
  if (burst_left_ == 0) {
    const int preferred = cost_[1] < kTeamMargin * cost_[0] ? 1 : 0;
    way = preferred;
    if (cost_[0] < 0 || cost_[1] < 0)  // a way not yet measured: a burst of it
      start_burst(way = cost_[0] < 0 ? 0 : 1);
    else if (++calls_ >= next_probe_ && now_seconds() >= quiet_until_)
      start_burst(way = 1 - preferred);
  }
  probing_ = burst_left_ > 0;
  ++(way ? team_calls_ : serial_calls_);
  return way ? threads : 1;
}

void TeamChooser::start_burst(int way) {
  burst_way_ = way;
  burst_left_ = kBurst;
  burst_best_ = -1;
  burst_loss_ = 0;
}

void TeamChooser::record(int team, Index items, double seconds) {
  const int way = team > 1 ? 1 : 0;
  const Index n = std::max<Index>(1, items);
  const double c = seconds / n;
  // The first team call after a serial one wakes the sleeping thread: it
  // says nothing of what the team costs while it is kept (under load every
  // call is slow, and the next ones say so).
  const bool wake_up = way == 1 && last_way_ == 0;
  last_way_ = way;
  if (!probing_) {
    if (!wake_up) cost_[way] = (1 - kWeight) * cost_[way] + kWeight * c;
    return;
  }
  // A probe's burst says what the other way costs now: its cheapest call
  // replaces the old estimate (kept from before a change of load, it would
  // take many probes to fade; the first call of a team after serial calls
  // pays the sleeping thread's wake-up, which a loop that keeps the team
  // does not pay on every call).
  burst_best_ = burst_best_ < 0 ? c : std::min(burst_best_, c);
  if (cost_[1 - way] >= 0) burst_loss_ += std::max(0.0, seconds - cost_[1 - way] * n);
  if (--burst_left_ > 0) return;
  cost_[way] = burst_best_;
  if (cost_[1 - way] < 0) return;  // the other way is measured next
  const bool still_worse = way == 1 ? cost_[1] >= kTeamMargin * cost_[0] : kTeamMargin * cost_[0] >= cost_[1];
  interval_ = still_worse ? std::min(2 * interval_, kLongestInterval) : kFirstInterval;
  next_probe_ = calls_ + interval_;
  quiet_until_ = still_worse ? now_seconds() + kQuiet * burst_loss_ : 0;
}

}  // namespace granfem
