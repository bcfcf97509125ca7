// build/granfem-bench paper-fidelity: the fidelity ladder on a paper scene run
// end to end, over an ensemble of packings.
//
// A granular flow is chaotic: two runs of one scene that differ in anything
// (the model, or only the step) part ways within a second or two, so one run
// of each model says little of a model's error. An ensemble does: each model
// runs the config in full (`granfem run`, images and movie included, one
// thread) at packing seeds 1..N (scene.packing.seed), the models alternated
// per seed. Per run: wall time, the solve and render stages; after the first
// --from seconds, the cell's mean kinetic energy and each von Mises history's
// mean and largest value; the velocity and solid-fraction profiles (the
// config's window). Each statistic's ensemble mean and standard error over the
// seeds; each model's difference from fem's ensemble with the combined
// standard error, the profiles' worst bin and the largest |difference| / SE
// over the bins (for 20 independent bins about 2 arises by chance).
//
//   granfem-bench paper-fidelity [--config PATH] [--seeds N] [--from S]
//                                [--models fem,modal:8,rigid] [--granfem PATH]
//                                [--work DIR] [--set KEY=VALUE]... [--out DIR]
// --out DIR writes DIR/paper_fidelity.json and DIR/paper_fidelity.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"

namespace granfem::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Options {
  std::string config = "configs/paper/fig6_round.json";
  int seeds = 4;
  double from = 1.0;  // [s]
  std::vector<std::string> models = {"fem", "modal:8", "rigid"};
  std::string granfem = "build/granfem", work = "out/bench_paper_fidelity", out;
  std::vector<std::string> sets;  // further --set overrides of every run
};

// A CSV file's columns by header name (the first line); empty when unreadable.
std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream f(p);
  std::string line, cell;
  if (!std::getline(f, line)) return cols;
  std::vector<std::string> names;
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) names.push_back(cell);
  while (std::getline(f, line)) {
    std::stringstream r(line);
    for (size_t k = 0; k < names.size() && std::getline(r, cell, ','); ++k) cols[names[k]].push_back(std::stod(cell));
  }
  return cols;
}

// One run's statistics: named scalars, and the two profiles per bin.
struct RunResult {
  std::string model;
  int seed = 0;
  double wall_s = 0, solve_s = 0, render_s = 0;
  int exit_code = 0;
  std::map<std::string, double> scalars;
  std::vector<double> u, solid;
};

void history_stats(const fs::path& dir, double from, RunResult& r) {
  const auto ke = read_csv(dir / "histories" / "cell_kinetic_energy.csv");
  const auto vm = read_csv(dir / "histories" / "von_mises.csv");
  const auto mean_max = [&](const std::vector<double>& t, const std::vector<double>& v, const std::string& name) {
    double s = 0, mx = 0;
    size_t n = 0;
    for (size_t i = 0; i < t.size() && i < v.size(); ++i)
      if (t[i] >= from) {
        s += v[i];
        mx = std::max(mx, v[i]);
        ++n;
      }
    r.scalars[name + " mean"] = n ? s / static_cast<double>(n) : 0;
    if (name != "kinetic energy") r.scalars[name + " max"] = mx;
  };
  for (const auto& [name, v] : ke)
    if (name.rfind("time", 0) != 0) mean_max(ke.at("time [s]"), v, "kinetic energy");
  for (const auto& [name, v] : vm)
    if (name.rfind("time", 0) != 0) mean_max(vm.at("time [s]"), v, name.substr(0, name.find(" [")));
  const auto prof = read_csv(dir / "profiles" / "profiles.csv");
  if (prof.count("u_over_U [-]")) r.u = prof.at("u_over_U [-]");
  if (prof.count("solid_fraction [-]")) r.solid = prof.at("solid_fraction [-]");
}

RunResult run_once(const Options& o, const std::string& model, int seed) {
  RunResult r;
  r.model = model;
  r.seed = seed;
  std::string tag = model;
  std::replace(tag.begin(), tag.end(), ':', '_');
  const fs::path dir = fs::path(o.work) / (tag + "_seed" + std::to_string(seed));
  std::vector<std::string> argv = {o.granfem,
                                   "run",
                                   o.config,
                                   "--out",
                                   dir.string(),
                                   "--force",
                                   "--quiet",
                                   "--threads",
                                   "1",
                                   "--set",
                                   "scene.packing.seed=" + std::to_string(seed)};
  for (const std::string& set : o.sets) argv.insert(argv.end(), {"--set", set});
  const size_t colon = model.find(':');
  argv.insert(argv.end(), {"--set", "solver.fidelity.model=" + model.substr(0, colon)});
  if (colon != std::string::npos)
    argv.insert(argv.end(), {"--set", "solver.fidelity.modes=" + model.substr(colon + 1)});
  double cpu = 0;
  const auto t0 = Clock::now();
  r.exit_code = spawn_wait(argv, cpu);
  r.wall_s = seconds_since(t0);
  std::ifstream in(dir / "report.json");
  const json rep = in ? json::parse(in, nullptr, false) : json();
  if (rep.is_object() && rep.contains("stages")) {
    r.solve_s = rep["stages"].value("solve_seconds", 0.0);
    r.render_s = rep["stages"].value("render_seconds", 0.0);
  }
  history_stats(dir, o.from, r);
  return r;
}

struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  if (v.empty()) return m;
  for (const double x : v) m.mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double var = 0;
  for (const double x : v) var += (x - m.mean) * (x - m.mean) / static_cast<double>(v.size() - 1);
  m.se = std::sqrt(var / static_cast<double>(v.size()));
  return m;
}

// A model's ensemble against fem's: per scalar the relative difference and
// its SE in units; per profile the worst bin and the largest |d| / SE.
json compare(const std::vector<RunResult>& runs, const std::vector<RunResult>& fem) {
  json j = json::object();
  const auto values = [](const std::vector<RunResult>& rs, const std::string& k) {
    std::vector<double> v;
    for (const RunResult& r : rs) v.push_back(r.scalars.count(k) ? r.scalars.at(k) : 0.0);
    return v;
  };
  for (const auto& [k, unused] : fem.front().scalars) {
    const MeanSe a = mean_se(values(runs, k)), f = mean_se(values(fem, k));
    const double se = std::hypot(a.se, f.se);
    j[k] = {{"mean", a.mean},
            {"se", a.se},
            {"relative_difference", f.mean != 0 ? a.mean / f.mean - 1 : 0.0},
            {"difference_in_se", se > 0 ? (a.mean - f.mean) / se : 0.0}};
  }
  for (const std::string name : {"u_over_U", "solid_fraction"}) {
    const bool u = name == "u_over_U";
    const size_t bins = u ? fem.front().u.size() : fem.front().solid.size();
    double worst = 0, worst_se = 0, z = 0, fem_se = 0;
    for (size_t b = 0; b < bins; ++b) {
      std::vector<double> a, f;
      for (const RunResult& r : runs) a.push_back(u ? r.u.at(b) : r.solid.at(b));
      for (const RunResult& r : fem) f.push_back(u ? r.u.at(b) : r.solid.at(b));
      const MeanSe ma = mean_se(a), mf = mean_se(f);
      const double d = ma.mean - mf.mean, se = std::hypot(ma.se, mf.se);
      if (std::abs(d) >= std::abs(worst)) {
        worst = d;
        worst_se = se;
      }
      if (se > 0) z = std::max(z, std::abs(d) / se);
      fem_se = std::max(fem_se, mf.se);
    }
    j[name] = {{"worst_bin_difference", worst},
               {"its_se", worst_se},
               {"largest_difference_in_se", z},
               {"fem_largest_bin_se", fem_se}};
  }
  return j;
}

void write_markdown(const std::string& path, const Options& o, const std::vector<std::string>& models,
                    const json& summary) {
  std::ofstream f(path);
  f << "# Fidelity ladder on a paper scene, end to end, over an ensemble of packings (granfem-bench "
       "paper-fidelity)\n\n"
    << "Config `" << o.config << "`, packing seeds 1.." << o.seeds << ", each model run in full (images and "
    << "movie) on one thread, the models alternated per seed; " << cpu_model() << ", " << utc_date()
    << ". Statistics after " << o.from
    << " s; each is the ensemble mean over the seeds, compared with fem's: relative difference and the "
       "difference in units of the combined standard error (SE). Profiles: the worst bin's difference +- "
       "its SE, and the largest |difference| / SE over the bins (about 2 arises by chance over 20 bins).\n\n"
    << "| model | wall s (mean) | solve s | speed-up (solve) | kinetic energy | von Mises histories (mean; max) | "
       "u/U worst bin | largest /SE | solid fraction worst bin | largest /SE |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  char b[256];
  for (const std::string& m : models) {
    const json& s = summary[m];
    const json& c = s["compare"];
    std::string vm;
    for (const auto& [k, v] : c.items()) {
      if (k.rfind("von_mises", 0) != 0 || k.find(" mean") == std::string::npos) continue;
      const std::string base = k.substr(0, k.size() - 5);
      std::snprintf(b, sizeof b, "%s%s %+.2f (%+.1f SE); %+.2f (%+.1f SE)", vm.empty() ? "" : "<br>", base.c_str(),
                    v["relative_difference"].get<double>(), v["difference_in_se"].get<double>(),
                    c[base + " max"]["relative_difference"].get<double>(),
                    c[base + " max"]["difference_in_se"].get<double>());
      vm += b;
    }
    const json& ke = c["kinetic energy mean"];
    const json& u = c["u_over_U"];
    const json& sf = c["solid_fraction"];
    std::snprintf(b, sizeof b, "| %s | %.1f | %.1f | %.2f | %+.3f (%+.1f SE) | ", m.c_str(), s["wall_s"].get<double>(),
                  s["solve_s"].get<double>(), s["speedup_solve"].get<double>(), ke["relative_difference"].get<double>(),
                  ke["difference_in_se"].get<double>());
    f << b << vm;
    std::snprintf(b, sizeof b, " | %+.3f +- %.3f | %.1f | %+.3f +- %.3f | %.1f |\n",
                  u["worst_bin_difference"].get<double>(), u["its_se"].get<double>(),
                  u["largest_difference_in_se"].get<double>(), sf["worst_bin_difference"].get<double>(),
                  sf["its_se"].get<double>(), sf["largest_difference_in_se"].get<double>());
    f << b;
  }
  std::snprintf(b, sizeof b,
                "\nfem's own ensemble: the largest standard error of a bin's mean is %.3f in u/U and %.3f in the "
                "solid fraction: differences below about twice these are not resolved by %d seeds.\n",
                summary[models.front()]["compare"]["u_over_U"]["fem_largest_bin_se"].get<double>(),
                summary[models.front()]["compare"]["solid_fraction"]["fem_largest_bin_se"].get<double>(), o.seeds);
  f << b;
}

bool parse(const std::vector<std::string>& args, Options& o) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& k = args[i];
    if (k == "--default-suite") continue;  // `make bench`: the defaults above are the suite
    if (i + 1 >= args.size()) return false;
    const std::string& v = args[++i];
    if (k == "--config")
      o.config = v;
    else if (k == "--seeds")
      o.seeds = std::stoi(v);
    else if (k == "--from")
      o.from = std::stod(v);
    else if (k == "--granfem")
      o.granfem = v;
    else if (k == "--work")
      o.work = v;
    else if (k == "--out")
      o.out = v;
    else if (k == "--set")
      o.sets.push_back(v);
    else if (k == "--models") {
      o.models.clear();
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) o.models.push_back(item);
      if (o.models.empty() || o.models.front() != "fem") return false;  // fem is the reference
    } else
      return false;
  }
  return o.seeds >= 2;
}

int run_paper_fidelity(const std::vector<std::string>& args) {
  Options o;
  if (!parse(args, o)) {
    std::fprintf(stderr,
                 "paper-fidelity: usage: paper-fidelity [--config PATH] [--seeds N >= 2] [--from S] "
                 "[--models fem,modal:K,...,rigid (fem first)] [--granfem PATH] [--work DIR] [--set KEY=VALUE]... "
                 "[--out DIR]\n");
    return 2;
  }
  std::map<std::string, std::vector<RunResult>> by_model;
  json runs = json::array();
  int rc = 0;
  for (int seed = 1; seed <= o.seeds; ++seed)
    for (size_t k = 0; k < o.models.size(); ++k) {
      // Rotate the order per seed so that no model always runs first.
      const std::string& m = o.models[(k + static_cast<size_t>(seed)) % o.models.size()];
      const double load = load_average();
      RunResult r = run_once(o, m, seed);
      rc |= r.exit_code != 0;
      json j = {{"bench", "paper-fidelity"},
                {"config", o.config},
                {"model", m},
                {"seed", seed},
                {"wall_s", r.wall_s},
                {"solve_s", r.solve_s},
                {"render_s", r.render_s},
                {"exit_code", r.exit_code},
                {"load_average_before", load},
                {"statistics", r.scalars}};
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
      runs.push_back(j);
      by_model[m].push_back(std::move(r));
    }
  if (rc) {
    std::fprintf(stderr, "paper-fidelity: a run failed (exit codes above)\n");
    return 1;
  }
  json summary = json::object();
  double fem_solve = 0;  // fem runs first (parse)
  for (const std::string& m : o.models) {
    std::vector<double> wall, solve;
    for (const RunResult& r : by_model[m]) {
      wall.push_back(r.wall_s);
      solve.push_back(r.solve_s);
    }
    const double s = mean_se(solve).mean;
    if (m == o.models.front()) fem_solve = s;
    summary[m] = {{"runs", by_model[m].size()},
                  {"wall_s", mean_se(wall).mean},
                  {"solve_s", s},
                  {"speedup_solve", s > 0 ? fem_solve / s : 0.0},
                  {"compare", compare(by_model[m], by_model["fem"])}};
  }
  std::printf("%s\n", json({{"bench", "paper-fidelity"}, {"summary", summary}}).dump().c_str());
  if (!o.out.empty()) {
    fs::create_directories(o.out);
    std::ofstream(o.out + "/paper_fidelity.json") << json({{"machine", cpu_model()},
                                                           {"date", utc_date()},
                                                           {"build", build_kind()},
                                                           {"config", o.config},
                                                           {"seeds", o.seeds},
                                                           {"from_s", o.from},
                                                           {"runs", runs},
                                                           {"summary", summary}})
                                                         .dump(1)
                                                  << "\n";
    write_markdown(o.out + "/paper_fidelity.md", o, o.models, summary);
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("paper-fidelity", run_paper_fidelity,
              "fem, modal and rigid grains on a paper scene end to end over an ensemble of packings: wall time "
              "against the ensemble statistics' difference from fem (bench/results/paper_fidelity.md)");

}  // namespace granfem::bench
