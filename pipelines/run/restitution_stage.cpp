// The restitution stage (see restitution_stage.hpp).
#include "pipelines/run/restitution_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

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

// The grain kinds of a contact group, in the config's order (empty: a wall's
// group).
std::vector<Index> kinds_of(const SceneSpec& scene, Index group) {
  std::vector<Index> k;
  for (Index i = 0; i < static_cast<Index>(scene.grains.size()); ++i)
    if (scene.grains[i].group == group) k.push_back(i);
  return k;
}

// The head-on impact of grain kind ka against kind kb (grain-grain), or
// against a rigid wall (kb < 0).
ImpactSpec impact_of(const config::RunConfig& c, Index ka, Index kb, Real speed) {
  const SceneSpec& scene = c.scene;
  const GrainKindSpec& kind = scene.grains[ka];
  ImpactSpec s;
  s.mesh = make_grain_mesh(kind, scene.grain_area, ka, scene.mesh_quality);
  s.material = scene.materials[kind.material];
  if (kb >= 0 && kb != ka) {
    s.mesh_b = make_grain_mesh(scene.grains[kb], scene.grain_area, kb, scene.mesh_quality);
    s.material_b = scene.materials[scene.grains[kb].material];
  }
  s.face_on = kind.shape != GrainShape::round;
  s.face_on_b = kb >= 0 && scene.grains[kb].shape != GrainShape::round;
  s.element = kind.element;
  s.plane = scene.plane;
  s.speed = speed;
  s.against_wall = kb < 0;
  s.penalty_scale = c.contact.penalty_scale;
  s.solver = c.solver;
  s.solver.fidelity.grains = c.solver.fidelity.choice_for(grain_shape_name(kind.shape));
  s.solver.fidelity.shapes.clear();
  return s;
}

// The kind pairs a target covers: grain-grain, every pair of a kind of group a
// with a kind of group b (unordered within one group); grain-wall, every kind
// of the grain group against the wall (second = -1). The first is the one
// calibrated: the groups' first kinds.
std::vector<std::pair<Index, Index>> kind_pairs(const SceneSpec& scene, const config::RestitutionTarget& t) {
  const std::vector<Index> a = kinds_of(scene, t.group_a), b = kinds_of(scene, t.group_b);
  std::vector<std::pair<Index, Index>> pairs;
  if (a.empty() || b.empty()) {
    for (const Index k : a.empty() ? b : a) pairs.push_back({k, -1});
    return pairs;
  }
  for (const Index i : a)
    for (const Index j : b)
      if (t.group_a != t.group_b || i <= j) pairs.push_back({i, j});
  return pairs;
}

std::string kind_label(const SceneSpec& scene, Index k) {
  return k < 0 ? std::string("wall") : std::to_string(k) + ":" + grain_shape_name(scene.grains[k].shape);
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
  // "face-on": polygons meet face to face (ImpactSpec), not as meshed.
  std::snprintf(head, sizeof head, "granfem %s restitution face-on %s e %.17g speed %.17g tolerance %.17g\n",
                GRANFEM_VERSION, t.pair.c_str(), t.e, speed, tolerance);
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

// A kind pair's e may differ from the calibrated pair's by this much before
// the report warns (the calibration's own tolerance is 1e-3) [-].
constexpr Real kind_spread_warning = 0.02;

// Calibrates one pair on its groups' first kinds (impacts counted into
// `impacts`), then measures e at that damping ratio for every other kind pair
// the target covers (a ratio is per contact-group pair, and each shape's mesh
// restitutes differently: the report gives the spread, and warns past
// kind_spread_warning). Throws ConfigError when the target is out of reach.
json calibrate_pair(const config::RunConfig& c, const config::RestitutionTarget& t, Real speed, int& impacts) {
  const std::vector<std::pair<Index, Index>> pairs = kind_pairs(c.scene, t);
  const bool grain_grain = pairs.front().second >= 0;
  ImpactSpec spec = impact_of(c, pairs.front().first, pairs.front().second, speed);
  const RestitutionCalibration cal = calibrate_damping_ratio(spec, t.e, tolerance);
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
  int run = cal.impacts + 1;
  const auto label = [&](const std::pair<Index, Index>& k) {
    return kind_label(c.scene, k.first) + " - " + kind_label(c.scene, k.second);
  };
  json per_kind = json::array();
  per_kind.push_back({{"kinds", label(pairs.front())}, {"e", cal.e}, {"calibrated", true}});
  Real e_min = cal.e, e_max = cal.e;
  std::string worst;
  for (size_t i = 1; i < pairs.size(); ++i) {
    const Real e = measured_restitution(impact_of(c, pairs[i].first, pairs[i].second, speed), cal.damping_ratio);
    ++run;
    per_kind.push_back({{"kinds", label(pairs[i])}, {"e", e}, {"calibrated", false}});
    if (std::abs(e - t.e) > std::max(std::abs(e_min - t.e), std::abs(e_max - t.e))) worst = label(pairs[i]);
    e_min = std::min(e_min, e);
    e_max = std::max(e_max, e);
  }
  impacts += run;
  json r = {{"pair", t.pair},
            {"impact", kind},
            {"target", t.e},
            {"damping_ratio", cal.damping_ratio},
            {"dashpot", "body"},
            {"speed", speed},
            {"e", cal.e},
            {"calibrated_on", label(pairs.front())},
            {"speed_low", speed / 10},
            {"e_low", e_slow},
            {"e_undamped", cal.e_undamped},
            {"kinds", per_kind},
            {"e_range", {e_min, e_max}},
            {"impacts", run}};
  if (std::max(t.e - e_min, e_max - t.e) > kind_spread_warning) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "/contact/restitution/%s = %g is calibrated on %s; at its damping ratio the other grain kinds of "
                  "these groups give e in [%.4f, %.4f] (%s farthest): give kinds their own contact groups to "
                  "calibrate each",
                  t.pair.c_str(), t.e, label(pairs.front()).c_str(), e_min, e_max, worst.c_str());
    r["warning"] = msg;
  }
  return r;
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
