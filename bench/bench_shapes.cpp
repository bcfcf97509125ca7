// build/granfem-bench shapes: what a grain shape costs at its default mesh.
// Per shape (round; the paper's diamond, triangle and rectangle, Kabir &
// Lovell 2008 Fig. 3b; 2:1 and 4:1 ellipses as 40-point outlines; an L; a
// pentagon; a five-notch star), all of the paper's grain area (0.07 in^2):
// elements per grain, the stable step (the elements' eigenvalue bound,
// element_reference.hpp, and contact's), and in the paper's 52-grain shear
// cell made of that shape (bench_common.hpp: R = 1 rough bottom wall at
// 0.7 in/s, 16 grains moving, mu = 0.25, one thread, every element every
// step) the ns per element update, per grain-step and the wall time per
// simulated second, each next to the round cell's.
//
// The VM's speed drifts (+-30 % over minutes), so the round cell and the
// shape's cell run in short alternating windows (A B A B ...) on solvers
// built once, and each ratio is the median over the pairs of windows.
//
//   granfem-bench shapes [--steps N] [--pairs P] [--only SHAPE] [--out DIR]
// --only SHAPE: that shape's row alone (and round's windows beside it).
// --out DIR writes DIR/shapes.json and DIR/shapes.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

constexpr Real kPi = 3.14159265358979323846;
constexpr Real kU = 0.7 * 0.0254;  // wall speed [m/s]

struct ShapeCase {
  std::string name;
  GrainKindSpec kind;
};

Outline ellipse(Real ratio) {
  Outline p;
  for (int k = 0; k < 40; ++k) p.push_back({ratio * std::cos(2 * kPi * k / 40), std::sin(2 * kPi * k / 40)});
  return p;
}

// Five points and five notches, notch radius 0.55 of the points' (the notch's
// interior angle about 215 deg).
Outline star() {
  Outline p;
  for (int k = 0; k < 10; ++k) {
    const Real r = k % 2 ? 0.55 : 1.0;
    p.push_back({r * std::cos(kPi / 2 + kPi * k / 5), r * std::sin(kPi / 2 + kPi * k / 5)});
  }
  return p;
}

std::vector<ShapeCase> shape_cases() {
  std::vector<ShapeCase> c;
  const auto add = [&](const char* name, GrainShape s) -> GrainKindSpec& {
    GrainKindSpec k;
    k.shape = s;
    c.push_back({name, k});
    return c.back().kind;
  };
  add("round", GrainShape::round);
  add("diamond", GrainShape::diamond);
  add("triangle", GrainShape::triangle);
  add("rectangle", GrainShape::rectangle);
  add("ellipse_2to1", GrainShape::outline).outline = ellipse(2);
  add("ellipse_4to1", GrainShape::outline).outline = ellipse(4);
  add("L", GrainShape::outline).outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  add("pentagon", GrainShape::polygon).sides = 5;
  add("star_5_notches", GrainShape::outline).outline = star();
  return c;
}

ContactSettings paper_contact() {
  ContactSettings c;
  c.friction.push_back({0, 0, {0.25, 0.25, 0}});
  c.friction.push_back({0, 1, {0.25, 0.25, 0}});
  return c;
}

// One shape's cell: its model (kept alive for the solver) and solver.
struct Cell {
  SceneReport report;
  std::unique_ptr<Model> model;
  std::unique_ptr<ExplicitSolver> solver;
  Index elements_per_grain = 0;
};

Cell make_cell(const GrainKindSpec& kind) {
  Cell c;
  SceneSpec s = paper_cell_scene(kU);
  s.grains = {kind};
  c.model = std::make_unique<Model>(build_scene(s, &c.report));
  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.threads = 1;
  ss.activity.enabled = false;  // every element every step: the cost of the mesh itself
  ss.energy_check_interval = 1000;
  c.solver = std::make_unique<ExplicitSolver>(*c.model, ss, paper_contact());
  c.elements_per_grain = c.report.grain_kinds.empty() ? 0 : c.report.grain_kinds.front().elements;
  return c;
}

struct Window {
  double wall = 0;  // [s]
  Step steps = 0, element_updates = 0;
};

Window run_window(Cell& c, Step steps) {
  const Step e0 = c.solver->counters().element_updates;
  const auto t0 = Clock::now();
  for (Step k = 0; k < steps; ++k) c.solver->step();
  return {seconds_since(t0), steps, c.solver->counters().element_updates - e0};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  std::string name;
  Index elements_per_grain = 0, grains = 0;
  Real stable_dt = 0, courant_step = 0, round_stable_dt = 0;
  double ns_element = 0, ns_grain_step = 0, wall_per_sim_s = 0;                 // median of the shape's windows
  double ratio_ns_element = 0, ratio_wall_per_sim_s = 0, ratio_stable_dt = 0;  // shape / round, median of pairs
  std::string limited_by;
};

int bench_shapes(const std::vector<std::string>& args) {
  Step steps = 1500;
  int pairs = 5;
  std::string out, only;
  for (size_t i = 0; i < args.size(); ++i) {
    auto next = [&]() -> std::string { return i + 1 < args.size() ? args[++i] : ""; };
    if (args[i] == "--steps")
      steps = std::stoll(next());
    else if (args[i] == "--pairs")
      pairs = std::stoi(next());
    else if (args[i] == "--out")
      out = next();
    else if (args[i] == "--only")
      only = next();
    else if (args[i] == "--default-suite") {
    } else {
      std::fprintf(stderr, "shapes: unknown option %s\n", args[i].c_str());
      return 2;
    }
  }
  const std::vector<ShapeCase> cases = shape_cases();
  std::vector<Row> rows;
  Cell round = make_cell(cases.front().kind);
  for (const ShapeCase& sc : cases) {
    if (!only.empty() && sc.name != only) continue;
    Cell shape = make_cell(sc.kind);
    Row r;
    r.name = sc.name;
    r.elements_per_grain = shape.elements_per_grain;
    r.grains = shape.report.particles;
    r.stable_dt = shape.solver->stable_dt();
    r.round_stable_dt = round.solver->stable_dt();
    r.courant_step = shape.report.grain_kinds.front().courant_step;
    r.ratio_stable_dt = r.stable_dt / r.round_stable_dt;
    r.limited_by = shape.solver->step_limited_by();
    std::vector<double> ns_e, ns_g, wps, q_e, q_w;
    for (int p = 0; p < pairs; ++p) {
      const Window a = run_window(round, steps);
      const Window b = run_window(shape, steps);
      const double a_ns_e = a.wall / a.element_updates * 1e9, b_ns_e = b.wall / b.element_updates * 1e9;
      const double a_wps = a.wall / (a.steps * round.solver->dt()), b_wps = b.wall / (b.steps * shape.solver->dt());
      ns_e.push_back(b_ns_e);
      ns_g.push_back(b.wall / (static_cast<double>(b.steps) * r.grains) * 1e9);
      wps.push_back(b_wps);
      q_e.push_back(b_ns_e / a_ns_e);
      q_w.push_back(b_wps / a_wps);
    }
    r.ns_element = median(ns_e);
    r.ns_grain_step = median(ns_g);
    r.wall_per_sim_s = median(wps);
    r.ratio_ns_element = median(q_e);
    r.ratio_wall_per_sim_s = median(q_w);
    std::printf(
        "{\"bench\":\"shapes\",\"shape\":\"%s\",\"elements_per_grain\":%d,\"grains\":%d,\"stable_dt_s\":%.4e,"
        "\"courant_step_s\":%.4e,\"stable_dt_over_round\":%.3f,\"step_limited_by\":\"%s\",\"ns_per_element_update\":%.2f,"
        "\"ns_per_grain_step\":%.1f,\"wall_s_per_simulated_s\":%.1f,\"ns_per_element_update_over_round\":%.3f,"
        "\"wall_per_simulated_s_over_round\":%.3f}\n",
        r.name.c_str(), static_cast<int>(r.elements_per_grain), static_cast<int>(r.grains), r.stable_dt, r.courant_step,
        r.ratio_stable_dt, r.limited_by.c_str(), r.ns_element, r.ns_grain_step, r.wall_per_sim_s, r.ratio_ns_element,
        r.ratio_wall_per_sim_s);
    std::fflush(stdout);
    rows.push_back(r);
  }
  if (out.empty()) return 0;
  std::filesystem::create_directories(out);
  std::ofstream js(std::filesystem::path(out) / "shapes.json");
  js << "{\"bench\":\"shapes\",\"steps_per_window\":" << steps << ",\"pairs\":" << pairs
     << ",\"threads\":1,\"cpu\":\"" << cpu_model() << "\",\"date\":\"" << utc_date() << "\",\"build\":\""
     << build_kind() << "\",\"rows\":[";
  std::ofstream md(std::filesystem::path(out) / "shapes.md");
  md << "# granfem-bench shapes\n\n"
     << "52-grain paper shear cell of one shape, one thread, every element every step; " << pairs
     << " alternating windows of " << steps << " steps, round and shape (ratios: median over the pairs). "
     << cpu_model() << ", " << utc_date() << ", " << build_kind() << ".\n\n"
     << "| shape | elements/grain | stable step [s] | / round | ns per element update | / round | ns per "
        "grain-step | wall s per simulated s | / round |\n|---|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "%s{\"shape\":\"%s\",\"elements_per_grain\":%d,\"stable_dt_s\":%.4e,\"courant_step_s\":%.4e,"
                  "\"stable_dt_over_round\":%.3f,\"step_limited_by\":\"%s\",\"ns_per_element_update\":%.2f,"
                  "\"ns_per_element_update_over_round\":%.3f,\"ns_per_grain_step\":%.1f,"
                  "\"wall_s_per_simulated_s\":%.1f,\"wall_per_simulated_s_over_round\":%.3f}",
                  i ? "," : "", r.name.c_str(), static_cast<int>(r.elements_per_grain), r.stable_dt, r.courant_step,
                  r.ratio_stable_dt, r.limited_by.c_str(), r.ns_element, r.ratio_ns_element, r.ns_grain_step,
                  r.wall_per_sim_s, r.ratio_wall_per_sim_s);
    js << buf;
    std::snprintf(buf, sizeof buf, "| %s | %d | %.3e | %.2f | %.1f | %.2f | %.0f | %.0f | %.2f |\n", r.name.c_str(),
                  static_cast<int>(r.elements_per_grain), r.stable_dt, r.ratio_stable_dt, r.ns_element,
                  r.ratio_ns_element, r.ns_grain_step, r.wall_per_sim_s, r.ratio_wall_per_sim_s);
    md << buf;
  }
  js << "]}\n";
  md << "\nTargets (issue: any grain shape at the round grain's cost): stable step >= 0.6x round's, ns per "
        "element update <= 1.5x round's, wall time per simulated second <= 3x round's.\n";
  return 0;
}

GRANFEM_BENCH("shapes", bench_shapes,
              "per grain shape: elements, stable step, ns per element update in a 52-grain cell, vs round");

}  // namespace
}  // namespace granfem::bench
