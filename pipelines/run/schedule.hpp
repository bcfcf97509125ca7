// When a recording happens: every `interval` steps inside a window, at chosen
// steps, and/or at the last step. Stored as a rule, not a list, since 5 s of
// flow is ~5e7 steps.
#pragma once
#include <set>

#include "solver/core/types.hpp"

namespace granfem::run {

struct Schedule {
  bool active = false;
  Step interval = 0;     // 0 = no periodic samples
  Step from = 0;         // window [from, to] in steps
  Step to = -1;          // -1 = up to the last step
  std::set<Step> steps;  // explicitly chosen steps
  bool at_end = false;   // also the last step of the run

  // [in] s: step index (0 = initial state); last: the run's last step.
  bool due(Step s, Step last) const {
    if (!active) return false;
    if (at_end && s == last) return true;
    if (steps.count(s)) return true;
    const Step hi = to < 0 ? last : to;
    return interval > 0 && s >= from && s <= hi && (s - from) % interval == 0;
  }

  // The first step after s at which due() holds, or -1 when none up to last.
  Step next_due(Step s, Step last) const {
    if (!active) return -1;
    Step best = -1;
    const auto take = [&](Step k) {
      if (k > s && k <= last && (best < 0 || k < best)) best = k;
    };
    if (at_end) take(last);
    if (const auto it = steps.upper_bound(s); it != steps.end()) take(*it);
    const Step hi = to < 0 ? last : to;
    if (interval > 0) {
      const Step k = s < from ? from : from + ((s - from) / interval + 1) * interval;
      if (k <= hi) take(k);
    }
    return best;
  }
};

}  // namespace granfem::run
