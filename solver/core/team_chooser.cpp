// TeamChooser (team_chooser.hpp): the team or the calling thread, by recent cost.
#include "solver/core/team_chooser.hpp"

#include <algorithm>

namespace granfem {

namespace {
constexpr std::int64_t kFirstInterval = 8, kLongestInterval = 4096;
constexpr double kWeight = 0.25;  // of the newest call in the recent cost (a few calls' memory)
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
  const int preferred = cost_[0] < 0 ? 0 : cost_[1] < 0 ? 1 : (cost_[1] < cost_[0] ? 1 : 0);
  int way = preferred;
  if (cost_[0] >= 0 && cost_[1] >= 0 && ++calls_ >= next_probe_ && now_seconds() >= quiet_until_) {
    way = 1 - preferred;
    probing_ = true;
  }
  ++(way ? team_calls_ : serial_calls_);
  return way ? threads : 1;
}

void TeamChooser::record(int team, Index items, double seconds) {
  const int way = team > 1 ? 1 : 0;
  const Index n = std::max<Index>(1, items);
  const double c = seconds / n;
  // A probe says what the other way costs now: it replaces the old estimate
  // (kept from before a change of load, it would take many probes to fade).
  cost_[way] = cost_[way] < 0 || probing_ ? c : (1 - kWeight) * cost_[way] + kWeight * c;
  if (!probing_) return;
  const bool still_worse = cost_[way] >= cost_[1 - way];
  interval_ = still_worse ? std::min(2 * interval_, kLongestInterval) : kFirstInterval;
  next_probe_ = calls_ + interval_;
  quiet_until_ = still_worse ? now_seconds() + kQuiet * (seconds - cost_[1 - way] * n) : 0;
}

}  // namespace granfem
