// Window statistics of the histories for report.json: the wall stresses'
// means with standard errors and tau/sigma ("walls"), and the kinetic
// energy's block means and drift, with a warning when the window starts
// before it has levelled off ("steadiness"). Block averages as in
// block_statistics.hpp over the samples at t >= the window start.
#pragma once
#include <nlohmann/json.hpp>

#include "pipelines/config/outputs_spec.hpp"
#include "pipelines/run/history_sampler.hpp"
#include "solver/model/model.hpp"

namespace granfem::run {

// The window start [s]: spec.average_from, or half of t_reached when 0.
Real window_start(const config::HistoriesSpec& spec, Real t_reached);

// [in] h: the run's histories (their tables "walls" and "cell_kinetic_energy"
// when recorded); model: the walls' names, lengths and kinds; t_reached [s].
// Returns an object with "walls" and/or "steadiness" (empty when neither
// table was recorded).
nlohmann::json window_report(const HistorySampler& h, const config::HistoriesSpec& spec, const Model& model,
                             Real t_reached);

}  // namespace granfem::run
