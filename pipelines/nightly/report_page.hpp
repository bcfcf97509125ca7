// The night as a page: OUT/index.html, static (no server; opens from disk and
// from a CI artifact store, every link relative). A summary of the night on
// top (runs, solved, re-used, failed, time; non-determinism said first), then
// one card per run: status, timings, the skipping counters, what the plan
// skipped and why, thumbnails of every figure (a click opens the full size),
// the movie, the links to report.json and config.json, and what changed since
// the previous night (figure_changes; the key numbers' differences).
#pragma once
#include <nlohmann/json.hpp>

#include "pipelines/nightly/nightly_plan.hpp"

namespace granfem::nightly {

// [in] plan; summary: nightly.json's content. Writes OUT/index.html (and
// OUT/_page/: previous and difference images). Returns the page's own
// summary of changes: {"changed_figures": [...], "nondeterministic": [...]}.
nlohmann::json write_report_page(const NightlyPlan& plan, const nlohmann::json& summary);

}  // namespace granfem::nightly
