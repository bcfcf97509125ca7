// What the solve stage reports (report.json's scene, solver, energy, contact
// and counters sections, cached in solve.json): built in one place from the
// scene builder's report, the solver after the run and the run's totals.
#pragma once
#include <nlohmann/json.hpp>

#include "pipelines/config/run_config.hpp"
#include "solver/energy/energy_ledger.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

// The run's own figures, besides what the solver holds.
struct SolveTotals {
  double wall_s = 0;        // the solve loop's wall time [s]
  Step updates0 = 0;        // element updates before the loop (a resumed run's)
  Step steps0 = 0;          // the step the loop started from
  Step resume_step = -1;    // the checkpoint's step, -1 = not resumed
  Step steps_replayed = 0;  // steps solved at or before the checkpoint (0)
  Step frames_recorded = 0;
  Step history_von_mises_cost = 0;  // element evaluations per history sample
};

nlohmann::json scene_report(const SceneReport& s);
// bulk: with the bulk viscosity term (runs that have it on; the others' reports
// keep their keys).
nlohmann::json ledger_json(const EnergyLedger& l, bool bulk = false);
// The solver, energy, contact and counters sections of a finished run.
void solver_report(ExplicitSolver& solver, const config::RunConfig& c, const SolveTotals& t, nlohmann::json& solver_out,
                   nlohmann::json& energy, nlohmann::json& contact, nlohmann::json& counters);

}  // namespace granfem::run
