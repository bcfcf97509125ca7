// A run's figures for its card on the night's page, and what changed in them
// since the previous night, read from its report.json (and the previous
// night's copy, night_snapshot):
//  - fidelity and skipping: what the quiescent-grain machinery skipped
//    (report counters: element updates skipped, jumps, deactivations, wakes,
//    modal sleepers) and, when the report has one, its "fidelity" section
//    (a per-grain fidelity model), flattened;
//  - the key numbers of "what changed": the kinetic energy and the energy
//    balance error at the end (report energy), the window mean of the cell's
//    kinetic energy (report steadiness), each wall's normal and shear stress
//    over the window (report walls), and the velocity profile's largest
//    change over the bins, max |u/U - u/U previous| (profiles.csv);
//  - the rest of the energy ledger and contact summary, for the curious.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace granfem::nightly {

struct RunFigure {
  RunFigure(std::string n, std::string u, std::optional<double> v, std::optional<double> p = std::nullopt,
            std::optional<double> c = std::nullopt)
      : name(std::move(n)), unit(std::move(u)), value(v), previous(p), change(c) {}
  std::string name;                // "energy.kinetic", "walls.bottom.sigma", ...
  std::string unit;                // "J/m", "Pa", "-", "" (a count)
  std::optional<double> value;     // this night (absent: the run has none)
  std::optional<double> previous;  // the previous night (absent: none then)
  std::optional<double> change;    // a change measured directly (a profile's), not value - previous
  // The difference, when both nights have the number (or the change measured).
  std::optional<double> difference() const {
    if (change) return change;
    if (value && previous) return *value - *previous;
    return std::nullopt;
  }
};

// Fidelity and skipping: counters, and the fraction of element updates
// skipped (skipped / (done + skipped)); the "fidelity" section's numbers as
// "fidelity.<key>" (nested keys joined with '.').
std::vector<RunFigure> fidelity_and_skipping(const nlohmann::json& report);

// The key numbers of "what changed". [in] run_dir, previous_run_dir: the
// run's folder this night and in the previous night's snapshot (its
// profiles.csv is compared when both nights have one).
std::vector<RunFigure> key_numbers(const nlohmann::json& report, const nlohmann::json& previous,
                                   const std::filesystem::path& run_dir,
                                   const std::filesystem::path& previous_run_dir);

// Every other number of the energy ledger and the contact summary, and the
// steps, against the previous night.
std::vector<RunFigure> other_numbers(const nlohmann::json& report, const nlohmann::json& previous);

// The velocity profile's file (relative to the run folder) among the
// report's outputs; "" when the run wrote none.
std::string profiles_csv(const nlohmann::json& report);

}  // namespace granfem::nightly
