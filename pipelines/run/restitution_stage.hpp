// The restitution stage of a run (contact.restitution): for each listed pair
// of contact groups, the normal damping ratio (body dashpot,
// solver/contact/contact_settings.hpp) that gives the target coefficient of
// restitution in a head-on impact of the scene's own grains, grain-grain or
// grain-wall, at the scene's reference speed (solver/time/restitution_calibration.hpp),
// and the e that ratio gives at a tenth of that speed.
//
// The impacts are short solver runs (tens of them per pair), so each pair's
// result is cached in the run folder (restitution.json) under a key: the
// FNV-1a hash of granfem's version, the pair, the target, the speed and the
// config text that changes e (scene.grain_area, scene.grains, scene.materials,
// scene.plane, contact.penalty_scale, and /solver but for its run length,
// threads, alarms and activity). A re-solve with the same key runs no impact.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "pipelines/config/run_config.hpp"
#include "solver/contact/contact_settings.hpp"

namespace granfem::run {

struct RestitutionOutcome {
  nlohmann::json pairs = nlohmann::json::array();  // per pair, for report.json (contact.restitution)
  int impacts = 0;                                 // impacts run now (0: every pair from the cache)
};

// [in] c: the run's config; doc: its document; dir: the run folder (existing).
// [out] cs: one DampingPair per target appended; restitution.json written
// after each pair calibrated now. Throws config::ConfigError naming the pair's JSON
// path, the target and the reachable range when the target is out of reach.
RestitutionOutcome calibrate_restitution(const config::RunConfig& c, const nlohmann::json& doc,
                                         const std::filesystem::path& dir, ContactSettings& cs);

// The speed the targets refer to [m/s]: the fastest wall's speed, 1 m/s when
// every wall is at rest.
Real restitution_reference_speed(const SceneSpec& scene);

}  // namespace granfem::run
