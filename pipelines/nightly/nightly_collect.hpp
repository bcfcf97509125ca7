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
int collect_night(const NightlyPlan& plan, const std::map<std::size_t, std::string>& unfinished);

}  // namespace granfem::nightly
