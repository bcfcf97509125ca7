// contact.restitution (see read_restitution.hpp).
#include "pipelines/config/read_restitution.hpp"

#include <algorithm>

namespace granfem::config {

using nlohmann::json;

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

// {"<group>-<group>": e}. A pair needs a grain group on
// at least one side (its impact is grain-grain or grain-wall); the
// reachable range is checked by the calibration (restitution_stage.cpp).
void read_restitution(const JsonReader& k, RunConfig& c, const std::vector<std::string>& groups) {
  const JsonReader r = k.object("restitution",
                                "coefficient of restitution per pair of contact groups \"a-b\": the pair's normal "
                                "damping is calibrated on a head-on impact of the scene's own grains (README, "
                                "Restitution)");
  if (r.documenting()) {
    Real e = 1;
    r.number("<group>-<group>", e, Quantity::none, in_left_open(0, 1),
             "target e of a head-on impact at the scene's speed; pairs not listed keep damping_ratio");
    return;
  }
  const json* rj = k.raw("restitution");
  if (!rj) return;
  std::vector<char> grain_group(groups.size(), 0);
  for (const GrainKindSpec& g : c.scene.grains)
    if (g.group >= 0 && g.group < static_cast<Index>(groups.size())) grain_group[g.group] = 1;
  for (const auto& [pair, v] : rj->items()) {
    RestitutionTarget t;
    t.pair = pair;
    r.number(pair, t.e, Quantity::none, in_left_open(0, 1), "");
    const auto dash = pair.find('-');
    const std::string a = pair.substr(0, dash), b = dash == std::string::npos ? "" : pair.substr(dash + 1);
    const auto ia = std::find(groups.begin(), groups.end(), a), ib = std::find(groups.begin(), groups.end(), b);
    if (dash == std::string::npos || ia == groups.end() || ib == groups.end())
      r.fail(pair, "the key must be \"<group>-<group>\" with groups from: " + joined(groups));
    t.group_a = static_cast<Index>(ia - groups.begin());
    t.group_b = static_cast<Index>(ib - groups.begin());
    if (!grain_group[t.group_a] && !grain_group[t.group_b])
      r.fail(pair, "no grain kind is in group \"" + a + "\" or \"" + b +
                       "\": restitution is calibrated on an impact of grains (grain-grain or grain-wall)");
    c.restitution.push_back(t);
  }
}

}  // namespace granfem::config
