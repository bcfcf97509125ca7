#include "pipelines/nightly/run_numbers.hpp"

#include <algorithm>
#include <cmath>

#include "pipelines/output/csv_table.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The number at a JSON pointer ("/energy/kinetic"), if there is one.
std::optional<double> at(const json& j, const std::string& pointer) {
  if (!j.is_object()) return std::nullopt;
  const json::json_pointer p(pointer);
  if (!j.contains(p) || !j[p].is_number()) return std::nullopt;
  return j[p].get<double>();
}

void flatten(const json& j, const std::string& prefix, std::vector<RunFigure>& out) {
  if (j.is_number()) {
    out.push_back({prefix, "", j.get<double>(), std::nullopt});
  } else if (j.is_boolean()) {
    out.push_back({prefix, "", j.get<bool>() ? 1.0 : 0.0, std::nullopt});
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix + "." + k, out);
  } else if (j.is_array()) {
    out.push_back({prefix + " (entries)", "", static_cast<double>(j.size()), std::nullopt});
  }
}

// The wall's entry of report walls.walls, by name.
const json* wall(const json& report, const std::string& name) {
  const json::json_pointer p("/walls/walls");
  if (!report.is_object() || !report.contains(p) || !report[p].is_array()) return nullptr;
  for (const auto& w : report[p])
    if (w.value("wall", "") == name) return &w;
  return nullptr;
}

// max over the bins of |u/U - u/U previous| (column 2 of profiles.csv,
// pipelines/run/profile_sampler.hpp); absent when a night has no profile or
// the bin counts differ. An empty bin (NaN) is compared only with an empty one.
std::optional<double> profile_change(const fs::path& now, const fs::path& before) {
  std::error_code ec;
  if (!fs::exists(now, ec) || !fs::exists(before, ec)) return std::nullopt;
  try {
    const output::CsvTable a = output::read_csv(now), b = output::read_csv(before);
    if (a.n_rows() != b.n_rows() || a.columns().size() < 3 || b.columns().size() < 3) return std::nullopt;
    double d = 0;
    for (std::size_t r = 0; r < a.n_rows(); ++r) {
      const double x = a.at(r, 2), y = b.at(r, 2);
      if (std::isnan(x) != std::isnan(y)) return std::nullopt;
      if (!std::isnan(x)) d = std::max(d, std::abs(x - y));
    }
    return d;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::vector<RunFigure> fidelity_and_skipping(const json& report) {
  std::vector<RunFigure> f;
  if (!report.is_object()) return f;
  const auto done = at(report, "/counters/element_updates"), skipped = at(report, "/counters/element_updates_skipped");
  if (done) f.push_back({"element updates", "", done, std::nullopt});
  if (skipped) {
    f.push_back({"element updates skipped (quiescent grains)", "", skipped, std::nullopt});
    if (done && *done + *skipped > 0)
      f.push_back({"fraction of element updates skipped", "-", *skipped / (*done + *skipped), std::nullopt});
  }
  const std::pair<const char*, const char*> counters[] = {
      {"steps_taken", "steps taken (a jump is one)"},
      {"jumps", "jumps between contacts"},
      {"deactivations", "grain deactivations"},
      {"wakes", "grain wakes"},
      {"vibrating_sleepers_at_end", "vibrating sleepers at the end"},
      {"grain_mode_sets", "grain mode sets (modal sleep)"}};
  for (const auto& [key, label] : counters)
    if (const auto v = at(report, std::string("/counters/") + key)) f.push_back({label, "", v, std::nullopt});
  // The grain models (report solver.fidelity, pipelines/run/solve_report.cpp).
  const json::json_pointer fidelity("/solver/fidelity");
  if (report.contains(fidelity) && report[fidelity].is_object()) flatten(report[fidelity], "fidelity", f);
  return f;
}

std::vector<RunFigure> key_numbers(const json& report, const json& previous, const fs::path& run_dir,
                                   const fs::path& previous_run_dir) {
  std::vector<RunFigure> k;
  k.push_back({"kinetic energy at the end", "J/m", at(report, "/energy/kinetic"), at(previous, "/energy/kinetic")});
  k.push_back(
      {"energy balance error", "J/m", at(report, "/energy/balance_error"), at(previous, "/energy/balance_error")});
  const auto ke = at(report, "/steadiness/kinetic_energy/mean"), ke0 = at(previous, "/steadiness/kinetic_energy/mean");
  if (ke || ke0) k.push_back({"kinetic energy, window mean", "J/m", ke, ke0});
  if (report.is_object() && report.contains("walls") && report["walls"].is_object())
    for (const auto& w : report["walls"].value("walls", json::array())) {
      const std::string name = w.value("wall", "?");
      const json* p = wall(previous, name);
      for (const char* q : {"sigma", "tau"}) {
        const std::string ptr = std::string("/") + q + "/mean";
        k.push_back({"wall " + name + (q[0] == 's' ? ": normal stress sigma" : ": shear stress tau"), "Pa", at(w, ptr),
                     p ? at(*p, ptr) : std::nullopt});
      }
    }
  const std::string csv = profiles_csv(report);
  if (!csv.empty()) {
    RunFigure pf{"velocity profile u/U: max change over the bins", "-", std::nullopt, std::nullopt, std::nullopt};
    pf.change = profile_change(run_dir / csv, previous_run_dir / csv);
    k.push_back(pf);
  }
  return k;
}

std::vector<RunFigure> other_numbers(const json& report, const json& previous) {
  std::vector<RunFigure> k;
  if (!report.is_object()) return k;
  for (const char* sec : {"energy", "contact"})
    if (report.contains(sec) && report[sec].is_object())
      for (const auto& [name, v] : report[sec].items()) {
        if (!v.is_number()) continue;
        const std::string key = std::string(sec) + "." + name;
        std::string pointer = key;
        pointer[pointer.find('.')] = '/';
        k.push_back({key, "", v.get<double>(), at(previous, "/" + pointer)});
      }
  k.push_back({"solver.steps", "", at(report, "/solver/steps"), at(previous, "/solver/steps")});
  return k;
}

std::string profiles_csv(const json& report) {
  if (!report.is_object()) return "";
  for (const auto& o : report.value("outputs", json::array()))
    if (o.is_string() && fs::path(o.get<std::string>()).filename() == "profiles.csv") return o.get<std::string>();
  return "";
}

}  // namespace granfem::nightly
