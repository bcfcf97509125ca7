// The night's end, wherever its runs ran: reads every task's result
// (OUT/.nightly/tasks/<index>.json), writes the sweeps' overlay figures and
// sweep.json, OUT/nightly.json and the report page, and names the failed runs.
#pragma once
#include <cstddef>
#include <map>
#include <set>
#include <string>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

// [in] plan; unfinished: runs that did not finish, with why (e.g. "Slurm
// state NODE_FAIL, retried once"): failed, also when a task left an
// "interrupted" result (a time limit's SIGTERM) and the night itself was not
// interrupted; a run with no result file and no entry here is "not run". Returns the night's exit code: 0, 1 (a run failed) or 2
// (a config error).
// stop: a signal (SIGTERM, SIGINT) that ended the night early, and the runs
// it kept from starting; a config none of whose runs started is listed, not
// collected; a run not started in a config that did start is "not started";
// the exit code is run::exit_interrupted.
struct NightStop {
  int signal = 0;                     // 0: the night ran to its end
  std::set<std::size_t> not_started;  // indices into plan.runs
};
int collect_night(const NightlyPlan& plan, const std::map<std::size_t, std::string>& unfinished,
                  const NightStop& stop = {});

}  // namespace granfem::nightly
