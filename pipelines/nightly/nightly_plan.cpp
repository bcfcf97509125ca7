#include "pipelines/nightly/nightly_plan.hpp"

#include <algorithm>
#include <fstream>

#include "pipelines/config/config_error.hpp"
#include "pipelines/run/prepare.hpp"
#include "solver/core/errors.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path state_dir(const fs::path& out) { return out / ".nightly"; }
fs::path plan_file(const fs::path& out) { return state_dir(out) / "plan.json"; }
fs::path task_result_file(const fs::path& out, std::size_t index) {
  return state_dir(out) / "tasks" / (std::to_string(index) + ".json");
}

NightlyPlan make_nightly_plan(const fs::path& config_dir, const run::RunOptions& opt) {
  NightlyPlan plan;
  plan.out = opt.out;
  plan.threads = opt.threads;
  plan.max_steps = opt.max_steps;
  plan.force = opt.force;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(config_dir))
    if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename().string()[0] != '_')
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& cfg : files) {
    fs::path relp = fs::relative(cfg, config_dir);
    relp.replace_extension();
    PlannedConfig pc{cfg.string(), relp.generic_string(), opt.out / relp, "", false, {}};
    try {
      const auto runs = run::prepare_runs(cfg, opt.sets);
      pc.sweep = runs.size() > 1 || !runs.front().document.folder.empty();
      for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& d = runs[i].document;
        std::string legend;
        for (const auto& l : d.labels) legend += (legend.empty() ? "" : ", ") + l;
        const int t = opt.threads > 0 ? opt.threads : std::max(1, runs[i].config.solver.threads);
        pc.runs.push_back(plan.runs.size());
        plan.runs.push_back({cfg.string(), i, d.folder.empty() ? pc.name : pc.name + "/" + d.folder, legend,
                             d.folder.empty() ? pc.out : pc.out / d.folder, t});
      }
    } catch (const config::ConfigError& e) {
      pc.error = e.what();
    }
    plan.configs.push_back(std::move(pc));
  }
  return plan;
}

json to_json(const NightlyPlan& plan) {
  json j = {{"out", plan.out.string()}, {"threads", plan.threads},  {"max_steps", plan.max_steps},
            {"force", plan.force},      {"configs", json::array()}, {"runs", json::array()}};
  for (const auto& c : plan.configs)
    j["configs"].push_back({{"config", c.config},
                            {"name", c.name},
                            {"out", c.out.string()},
                            {"error", c.error},
                            {"sweep", c.sweep},
                            {"runs", c.runs}});
  for (const auto& r : plan.runs)
    j["runs"].push_back({{"config", r.config},
                         {"sweep_index", r.sweep_index},
                         {"label", r.label},
                         {"legend", r.legend},
                         {"dir", r.dir.string()},
                         {"threads", r.threads}});
  return j;
}

NightlyPlan plan_from_json(const json& j) {
  NightlyPlan p;
  p.out = j.at("out").get<std::string>();
  p.threads = j.at("threads");
  p.max_steps = j.at("max_steps");
  p.force = j.at("force");
  for (const auto& c : j.at("configs"))
    p.configs.push_back({c.at("config"), c.at("name"), c.at("out").get<std::string>(), c.at("error"), c.at("sweep"),
                         c.at("runs").get<std::vector<std::size_t>>()});
  for (const auto& r : j.at("runs"))
    p.runs.push_back({r.at("config"), r.at("sweep_index"), r.at("label"), r.at("legend"),
                      r.at("dir").get<std::string>(), r.at("threads")});
  return p;
}

NightlyPlan read_plan(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read the nightly plan " + file.string());
  try {
    return plan_from_json(json::parse(in));
  } catch (const json::exception& e) {
    throw Error("damaged nightly plan " + file.string() + ": " + e.what());
  }
}

run::RunOptions task_options(const NightlyPlan& plan) {
  run::RunOptions o;
  o.out = plan.out;
  o.threads = plan.threads;
  o.max_steps = plan.max_steps;
  o.force = plan.force;
  o.quiet = true;  // a task's log is a file; the outcome line is always printed
  return o;
}

}  // namespace granfem::nightly
