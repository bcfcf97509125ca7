// build/granfem-bench threads: what a second thread costs and earns.
//
// Part 1, the team's price (--phases): one free quad4_1pt plate of n x n
// elements (no contact, every element active), stepped at one thread, at two
// threads with a team forced on every phase, and at two threads with the
// solver's own choice per call (solver/core/team_chooser.hpp, floor 0), the
// three alternated in rounds; microseconds per step, the median round. Also
// the price of an empty two-thread OpenMP region, back to back and after a
// gap of serial work (the worker has gone to sleep or been descheduled).
//
// Part 2, the scenes (--scenes): `granfem run` end to end (solve, frames,
// render, movie) as child processes, over a short window of each scene, at
// --threads 1, --threads 2 and the default, alternated in rounds: wall time,
// the solve and render stages (report.json), the children's CPU time, the
// load average. The fig6_round window is 0.5 s of the dilute paper cell (its
// movie's frames in proportion: 25); the dense cell (fig3a_round_sf055, solid
// fraction 0.55) runs 10 ms all-active (its grains start apart and at rest:
// asleep over any short window, so `solver.activity.enabled=false` makes
// the window dense in work), the Couette cell 20 ms as shipped. The paper
// scenes run with element grains (solver.fidelity.model=fem; they ship with
// modal ones): the element passes are what a team shares.
//
//   granfem-bench threads [--phases] [--scenes] [--rounds R] [--granfem PATH]
//                         [--scene NAME=CONFIG@SECONDS]... [--out DIR]
// (neither --phases nor --scenes: both). --out DIR writes DIR/threads.json and
// DIR/threads.md.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---- part 1: the team's price

Model plate(Index n) {
  Model m;
  m.materials = {LinearElastic{}};
  RectangleMeshSpec s;
  s.nx = s.ny = n;
  s.lx = s.ly = n * 0.5e-3;
  s.kind = ElementKind::quad4_1pt;
  add_rectangle_body(m, s);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) m.nodes.vx[i] = 1e-3 * std::sin(0.37 * i);  // some strain
  return m;
}

// Microseconds per step of `steps` steps of the plate at `threads`: with
// forced, a team on every phase when threads > 1, else the solver's own
// choice (team_chooser.hpp) above a floor of 0.
double plate_us_per_step(Index n, int threads, Step steps, bool forced) {
  Model m = plate(n);
  SolverSettings s;
  s.threads = threads;
  s.energy_check_interval = 1000000;
  ExplicitSolver solver(m, s);
  solver.set_team_thresholds(0, 0, !forced);
  solver.run(100);  // warm the caches and the team
  const auto t0 = Clock::now();
  solver.run(steps);
  return seconds_since(t0) / static_cast<double>(steps) * 1e6;
}

// Microseconds per empty region of two threads, each after `gap_us` of
// serial work on the calling thread (0: back to back).
double region_us(double gap_us, int reps) {
  double total = 0;
  volatile double sink = 0;
  for (int r = 0; r < reps; ++r) {
    const auto g0 = Clock::now();
    while (seconds_since(g0) * 1e6 < gap_us) sink = sink + 1;
    const auto t0 = Clock::now();
#pragma omp parallel num_threads(2)
    { sink = sink + omp_get_thread_num(); }
    total += seconds_since(t0);
  }
  return total / reps * 1e6;
}

json phases(int rounds) {
  json rows = json::array();
  for (const double gap : {0.0, 50.0, 2000.0}) {
    const double us = region_us(gap, gap > 1000 ? 200 : 2000);
    json r = {{"bench", "threads"},
              {"part", "region"},
              {"gap_us", gap},
              {"us_per_region", us},
              {"load_average", load_average()}};
    std::printf("%s\n", r.dump().c_str());
    rows.push_back(r);
  }
  for (const Index n : {16, 32, 45, 64, 91, 128, 181}) {
    const Index elements = n * n;
    const Step steps = std::max<Step>(200, 4000000 / elements);
    std::vector<double> one, two, chosen;
    for (int k = 0; k < rounds; ++k) {
      one.push_back(plate_us_per_step(n, 1, steps, true));
      two.push_back(plate_us_per_step(n, 2, steps, true));
      chosen.push_back(plate_us_per_step(n, 2, steps, false));
    }
    const double a = median(one), b = median(two), c = median(chosen);
    json r = {{"bench", "threads"},
              {"part", "plate"},
              {"elements", elements},
              {"nodes", (n + 1) * (n + 1)},
              {"us_per_step_1", a},
              {"us_per_step_2", b},
              {"ratio_2_over_1", b / a},
              {"us_per_step_2_chosen", c},
              {"ratio_2_chosen_over_1", c / a},
              {"load_average", load_average()}};
    std::printf("%s\n", r.dump().c_str());
    rows.push_back(r);
  }
  return rows;
}

// ---- part 2: the scenes, end to end

struct Scene {
  std::string name, config;
  double window;                   // [s]
  std::vector<std::string> extra;  // further --set overrides
};

std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g s", s);
  return b;
}

// The config over [0, window]: the outputs timed past it (the paper's fringes
// at 1-4 s, its profiles over 4-5 s) moved into it; the movie's frames and
// the end-of-run fringe stay, so the render stage runs as in the full run.
std::vector<std::string> window_sets(double w) {
  return {"solver.t_end=" + seconds_text(w),        "outputs.fringes.times=[]",
          "outputs.force_chains.times=[]",          "outputs.profiles.from=" + seconds_text(0.8 * w),
          "outputs.profiles.to=" + seconds_text(w), "outputs.histories.average_from=" + seconds_text(0.5 * w)};
}

json run_scene_once(const std::string& granfem, const Scene& s, const std::string& mode, const fs::path& out) {
  std::vector<std::string> argv = {granfem, "run", s.config, "--out", out.string(), "--force", "--quiet"};
  std::vector<std::string> sets = window_sets(s.window);
  sets.insert(sets.end(), s.extra.begin(), s.extra.end());
  for (const std::string& set : sets) {
    argv.push_back("--set");
    argv.push_back(set);
  }
  if (mode != "default") {
    argv.push_back("--threads");
    argv.push_back(mode);
  }
  double cpu = 0;
  const double load = load_average();
  const auto t0 = Clock::now();
  const int rc = spawn_wait(argv, cpu);
  const double wall = seconds_since(t0);
  json r = {{"bench", "threads"},   {"part", "scene"},        {"scene", s.name},
            {"window_s", s.window}, {"threads_option", mode}, {"wall_s", wall},
            {"cpu_s", cpu},         {"exit_code", rc},        {"load_average_before", load}};
  std::ifstream in(out / "report.json");
  if (in) {
    const json rep = json::parse(in, nullptr, false);
    if (rep.is_object()) {
      r["solve_s"] = rep["stages"].value("solve_seconds", 0.0);
      r["render_s"] = rep["stages"].value("render_seconds", 0.0);
      r["threads"] = rep["solver"].value("threads", 0);
      r["steps"] = rep["solver"].value("steps", 0);
      const json& c = rep["counters"];
      const double steps = std::max(1.0, rep["solver"].value("steps", 1.0));
      r["awake_elements_per_step"] = c.value("element_updates", 0.0) / steps;
      const json& loops = rep["solver"].value("parallel_loops", json::object());
      const double team = loops.value("team_calls", 0.0), serial = loops.value("serial_calls", 0.0);
      r["team_call_fraction"] = team + serial > 0 ? team / (team + serial) : 0.0;
    }
  }
  std::printf("%s\n", r.dump().c_str());
  std::fflush(stdout);
  return r;
}

json scenes(const std::string& granfem, const std::vector<Scene>& list, int rounds, const fs::path& work) {
  json rows = json::array();
  const std::vector<std::string> modes = {"1", "2", "default"};
  for (const Scene& s : list)
    for (int k = 0; k < rounds; ++k)
      for (size_t m = 0; m < modes.size(); ++m) {
        // Alternate the order between rounds so that no mode always runs first.
        const std::string& mode = modes[(m + static_cast<size_t>(k)) % modes.size()];
        json r = run_scene_once(granfem, s, mode, work / (s.name + "_" + mode));
        r["round"] = k;
        rows.push_back(r);
      }
  return rows;
}

// The per-scene summary: median wall per mode, the ratios to one thread.
json summary(const json& rows) {
  json out = json::array();
  std::vector<std::string> names;
  for (const json& r : rows)
    if (r["part"] == "scene" && std::find(names.begin(), names.end(), r["scene"]) == names.end())
      names.push_back(r["scene"]);
  for (const std::string& n : names) {
    json s = {{"scene", n}};
    for (const std::string mode : {"1", "2", "default"}) {
      std::vector<double> w, solve;
      for (const json& r : rows)
        if (r["part"] == "scene" && r["scene"] == n && r["threads_option"] == mode) {
          w.push_back(r["wall_s"]);
          solve.push_back(r.value("solve_s", 0.0));
        }
      s["wall_s_" + mode] = median(w);
      s["walls_" + mode] = w;
      s["solve_s_" + mode] = median(solve);
    }
    const double one = s["wall_s_1"], solve_one = s["solve_s_1"];
    s["ratio_2"] = one > 0 ? s["wall_s_2"].get<double>() / one : 0;
    s["ratio_default"] = one > 0 ? s["wall_s_default"].get<double>() / one : 0;
    s["solve_ratio_2"] = solve_one > 0 ? s["solve_s_2"].get<double>() / solve_one : 0;
    s["solve_ratio_default"] = solve_one > 0 ? s["solve_s_default"].get<double>() / solve_one : 0;
    out.push_back(s);
  }
  return out;
}

void write_md(const fs::path& p, const json& j) {
  std::ofstream f(p);
  f << "# Threads benchmark\n\nCPU: " << j["cpu"].get<std::string>() << "  \nDate: " << j["date"].get<std::string>()
    << "  \nBuild: " << j["build"].get<std::string>() << "  \nCommand: `" << j["command"].get<std::string>() << "`\n\n";
  if (!j["phases"].empty()) {
    f << "## A team's price\n\nEmpty two-thread OpenMP region after a gap of serial work:\n\n"
         "| gap [us] | us per region | load |\n|---|---|---|\n";
    for (const json& r : j["phases"])
      if (r["part"] == "region")
        f << "| " << r["gap_us"].get<double>() << " | " << r["us_per_region"].get<double>() << " | "
          << r["load_average"].get<double>() << " |\n";
    f << "\nA free quad4_1pt plate (every element active, no contact): one thread, a two-thread team on every "
         "phase, and two threads with the solver's own choice per call (team_chooser.hpp, floor 0), alternated, "
         "median of the rounds:\n\n"
         "| elements | nodes | us/step 1T | us/step 2T team | 2T team / 1T | us/step 2T chosen | 2T chosen / 1T | "
         "load |\n|---|---|---|---|---|---|---|---|\n";
    for (const json& r : j["phases"])
      if (r["part"] == "plate")
        f << "| " << r["elements"] << " | " << r["nodes"] << " | " << r["us_per_step_1"].get<double>() << " | "
          << r["us_per_step_2"].get<double>() << " | " << r["ratio_2_over_1"].get<double>() << " | "
          << r["us_per_step_2_chosen"].get<double>() << " | " << r["ratio_2_chosen_over_1"].get<double>() << " | "
          << r["load_average"].get<double>() << " |\n";
  }
  if (!j["summary"].empty()) {
    f << "\n## Scenes end to end (`granfem run`, solve + render)\n\nMedian wall over the rounds (each round's "
         "walls in brackets), alternated 1 / 2 / default in each round:\n\n"
         "| scene | window | 1 thread [s] | 2 threads [s] | default [s] | 2T / 1T | default / 1T | solve 2T / 1T | "
         "solve default / 1T |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const json& s : j["summary"]) {
      double window = 0;
      for (const json& r : j["scenes"])
        if (r["scene"] == s["scene"]) window = r["window_s"];
      f << "| " << s["scene"].get<std::string>() << " | " << seconds_text(window);
      for (const std::string mode : {"1", "2", "default"}) {
        f << " | " << s["wall_s_" + mode].get<double>() << " (";
        for (size_t i = 0; i < s["walls_" + mode].size(); ++i)
          f << (i ? ", " : "") << s["walls_" + mode][i].get<double>();
        f << ")";
      }
      f << " | " << s["ratio_2"].get<double>() << " | " << s["ratio_default"].get<double>() << " | "
        << s["solve_ratio_2"].get<double>() << " | " << s["solve_ratio_default"].get<double>() << " |\n";
    }
    f << "\nEvery run: threads used, awake elements per step, the share of the parallel loops' calls that took a "
         "team, solve and render stages, children's CPU time, load average before it:\n\n| scene | option | threads "
         "| awake el/step | team calls | wall [s] | solve [s] | render [s] | cpu [s] | load |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const json& r : j["scenes"])
      f << "| " << r["scene"].get<std::string>() << " | " << r["threads_option"].get<std::string>() << " | "
        << r.value("threads", 0) << " | " << r.value("awake_elements_per_step", 0.0) << " | "
        << r.value("team_call_fraction", 0.0) << " | " << r["wall_s"].get<double>() << " | " << r.value("solve_s", 0.0)
        << " | " << r.value("render_s", 0.0) << " | " << r["cpu_s"].get<double>() << " | "
        << r["load_average_before"].get<double>() << " |\n";
  }
}

int threads_main(const std::vector<std::string>& args) {
  bool do_phases = false, do_scenes = false;
  int rounds = 3;
  std::string out, granfem = (fs::read_symlink("/proc/self/exe").parent_path() / "granfem").string();
  std::vector<Scene> list;
  std::string command = "granfem-bench threads";
  for (const std::string& a : args) command += " " + a;
  for (size_t i = 0; i < args.size(); ++i) {
    const auto next = [&] { return i + 1 < args.size() ? args[++i] : std::string(); };
    const std::string& a = args[i];
    if (a == "--phases")
      do_phases = true;
    else if (a == "--scenes")
      do_scenes = true;
    else if (a == "--rounds")
      rounds = std::stoi(next());
    else if (a == "--granfem")
      granfem = next();
    else if (a == "--out")
      out = next();
    else if (a == "--scene") {
      const std::string v = next();
      const size_t eq = v.find('='), at = v.rfind('@');
      if (eq == std::string::npos || at == std::string::npos || at < eq) {
        std::fprintf(stderr, "threads: --scene NAME=CONFIG@SECONDS, got %s\n", v.c_str());
        return 2;
      }
      list.push_back({v.substr(0, eq), v.substr(eq + 1, at - eq - 1), std::stod(v.substr(at + 1)), {}});
    } else if (a == "--default-suite") {
      rounds = 3;
    } else {
      std::fprintf(stderr, "threads: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (!do_phases && !do_scenes) do_phases = do_scenes = true;
  if (list.empty())
    list = {
        // the movie's 250 frames per 5 s, in proportion
        {"fig6_round", "configs/paper/fig6_round.json", 0.5, {"outputs.movie.frames=25", "solver.fidelity.model=fem"}},
        // dense in work: every grain's elements every step (the brute-force reference path)
        {"fig3a_round_sf055_all_active",
         "configs/paper/fig3a_round_sf055.json",
         0.01,
         {"solver.activity.enabled=false", "outputs.movie.frames=10", "solver.fidelity.model=fem"}},
        {"couette_steady", "configs/validation/couette_steady.json", 0.02, {}}};
  json j = {{"bench", "threads"}, {"cpu", cpu_model()},      {"date", utc_date()},     {"build", build_kind()},
            {"command", command}, {"phases", json::array()}, {"scenes", json::array()}};
  if (do_phases) j["phases"] = phases(rounds);
  if (do_scenes) {
    const fs::path work = fs::temp_directory_path() / ("granfem-bench-threads-" + std::to_string(getpid()));
    j["scenes"] = scenes(granfem, list, rounds, work);
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  j["summary"] = summary(j["scenes"]);
  for (const json& s : j["summary"]) std::printf("%s\n", json({{"bench", "threads"}, {"summary", s}}).dump().c_str());
  if (!out.empty()) {
    fs::create_directories(out);
    std::ofstream(fs::path(out) / "threads.json") << j.dump(1) << "\n";
    write_md(fs::path(out) / "threads.md", j);
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("threads", threads_main,
              "a team's price per phase (a free plate, 1 vs 2 threads) and the scenes end to end at 1, 2 threads "
              "and the default (--phases, --scenes, --rounds R, --out DIR)");

}  // namespace granfem::bench
