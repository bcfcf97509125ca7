// The restitution stage (see restitution_stage.hpp).
#include "pipelines/run/restitution_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "pipelines/config/config_error.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/cache_key.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/time/restitution_calibration.hpp"

namespace granfem::run {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The calibration's accuracy on e: the bisection stops within it [-].
constexpr Real tolerance = 1e-3;

// The first grain kind of a contact group, -1 if none.
Index first_kind_of(const SceneSpec& scene, Index group) {
  for (Index k = 0; k < static_cast<Index>(scene.grains.size()); ++k)
    if (scene.grains[k].group == group) return k;
  return -1;
}

// The impact of one pair: grain-grain when both groups hold grain kinds
// (their first kinds), else the grain group's first kind against a rigid wall.
ImpactSpec impact_of(const config::RunConfig& c, const config::RestitutionTarget& t, Real speed, bool& grain_grain) {
  const SceneSpec& scene = c.scene;
  const Index ka = first_kind_of(scene, t.group_a), kb = first_kind_of(scene, t.group_b);
  grain_grain = ka >= 0 && kb >= 0;
  const Index k = ka >= 0 ? ka : kb;
  const GrainKindSpec& kind = scene.grains[k];
  ImpactSpec s;
  s.mesh = make_grain_mesh(kind, scene.grain_area, k, scene.mesh_quality);
  s.material = scene.materials[kind.material];
  if (grain_grain && kb != ka) {
    s.mesh_b = make_grain_mesh(scene.grains[kb], scene.grain_area, kb, scene.mesh_quality);
    s.material_b = scene.materials[scene.grains[kb].material];
  }
  s.element = kind.element;
  s.plane = scene.plane;
  s.speed = speed;
  s.against_wall = !grain_grain;
  s.penalty_scale = c.contact.penalty_scale;
  s.solver = c.solver;
  s.solver.fidelity.grains = c.solver.fidelity.choice_for(grain_shape_name(kind.shape));
  s.solver.fidelity.shapes.clear();
  return s;
}

// The cache key of one pair (restitution_stage.hpp).
std::string pair_key(const json& doc, const config::RestitutionTarget& t, Real speed) {
  const auto at = [&](const char* p) {
    return doc.contains(json::json_pointer(p)) ? doc.at(json::json_pointer(p)) : json();
  };
  json solver = at("/solver");
  if (solver.is_object())
    for (const char* k :
         {"t_end", "threads", "energy_alarm", "energy_check_interval", "energy_growth_alarm", "activity"})
      solver.erase(k);
  const json inputs = {{"grain_area", at("/scene/grain_area")},
                       {"grains", at("/scene/grains")},
                       {"materials", at("/materials")},
                       {"plane", at("/scene/plane")},
                       {"penalty_scale", at("/contact/penalty_scale")},
                       {"solver", solver}};
  char head[160];
  std::snprintf(head, sizeof head, "granfem %s restitution %s e %.17g speed %.17g tolerance %.17g\n", GRANFEM_VERSION,
                t.pair.c_str(), t.e, speed, tolerance);
  return fnv1a_hex(head + inputs.dump());
}

json read_cache(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json::object();
  try {
    json j = json::parse(in);
    if (j.is_object()) return j;
  } catch (const json::exception&) {
    // a damaged cache is a miss: the pairs are calibrated again
  }
  return json::object();
}

// Calibrates one pair (impacts counted into `impacts`); throws ConfigError
// when the target is out of reach.
json calibrate_pair(const config::RunConfig& c, const config::RestitutionTarget& t, Real speed, int& impacts) {
  bool grain_grain = false;
  ImpactSpec spec = impact_of(c, t, speed, grain_grain);
  const RestitutionCalibration cal = calibrate_damping_ratio(spec, t.e, tolerance);
  impacts += cal.impacts;
  const char* kind = grain_grain ? "grain-grain" : "grain-wall";
  if (!cal.reached) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "/contact/restitution/%s = %g: not reachable by a head-on %s impact of these grains at %g m/s: "
                  "the reachable range is [%.4f, %.4f] (the undamped grains' e at the top)",
                  t.pair.c_str(), t.e, kind, speed, cal.e_lowest, cal.e_undamped);
    throw config::ConfigError(msg);
  }
  ImpactSpec slow = spec;
  slow.speed = speed / 10;
  const Real e_slow = measured_restitution(slow, cal.damping_ratio);
  ++impacts;
  return {{"pair", t.pair},
          {"impact", kind},
          {"target", t.e},
          {"damping_ratio", cal.damping_ratio},
          {"dashpot", "body"},
          {"speed", speed},
          {"e", cal.e},
          {"speed_low", speed / 10},
          {"e_low", e_slow},
          {"e_undamped", cal.e_undamped},
          {"impacts", cal.impacts + 1}};
}

}  // namespace

Real restitution_reference_speed(const SceneSpec& scene) {
  Real v = 0;
  for (const WallSpec* w : {&scene.cell.bottom, &scene.cell.top})
    if (w->present) v = std::max(v, std::hypot(w->vx, w->vy));
  return v > 0 ? v : 1.0;
}

RestitutionOutcome calibrate_restitution(const config::RunConfig& c, const json& doc, const fs::path& dir,
                                         ContactSettings& cs) {
  RestitutionOutcome out;
  if (c.restitution.empty()) return out;
  const Real speed = restitution_reference_speed(c.scene);
  const fs::path file = dir / "restitution.json";
  json cache = read_cache(file);
  if (!cache.contains("pairs") || !cache["pairs"].is_object()) cache["pairs"] = json::object();
  for (const config::RestitutionTarget& t : c.restitution) {
    const std::string key = pair_key(doc, t, speed);
    json r;
    const json& hit = cache["pairs"].contains(key) ? cache["pairs"][key] : json();
    if (hit.is_object() && hit.contains("damping_ratio") && hit["damping_ratio"].is_number()) {
      r = hit;
      r["cached"] = true;
    } else {
      r = calibrate_pair(c, t, speed, out.impacts);
      cache["pairs"][key] = r;
      // Written at once: a later pair's refusal keeps this one's impacts.
      output::write_file_atomic(file, cache.dump(2) + "\n");
      r["cached"] = false;
    }
    r["key"] = key;
    cs.damping.push_back({t.group_a, t.group_b, r["damping_ratio"].get<Real>(), DashpotVelocity::body});
    out.pairs.push_back(r);
  }
  return out;
}

}  // namespace granfem::run
