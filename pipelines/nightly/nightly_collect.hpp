// The night's end, wherever its runs ran: reads every task's result
// (OUT/.nightly/tasks/<index>.json), writes the sweeps' overlay figures and
// sweep.json, OUT/nightly.json and the report page, and names the failed runs.
#pragma once
#include <cstddef>
#include <map>
#include <string>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

// [in] plan; unfinished: runs known to have no result, with why (e.g. "Slurm
// state NODE_FAIL, retried once"); a run with no result file and no entry
// here is "not run". Returns the night's exit code: 0, 1 (a run failed) or 2
// (a config error).
// stop: a signal (SIGTERM, SIGINT) that ended the night early, and the first
// run it kept from starting; configs not started are listed, not collected,
// and the exit code is run::exit_interrupted.
struct NightStop {
  int signal = 0;  // 0: the night ran to its end
  std::size_t first_not_started = 0;
};
int collect_night(const NightlyPlan& plan, const std::map<std::size_t, std::string>& unfinished,
                  const NightStop& stop = {});

}  // namespace granfem::nightly
