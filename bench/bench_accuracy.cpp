// build/granfem-bench accuracy: time against error. Problems with a
// known answer, each run over a grid of numerical choices; for each run the
// error, the wall and CPU time; the Pareto front (error against CPU time) per
// problem; a plot of the fronts; recommended defaults derived from them.
//
//   granfem-bench accuracy [--quick] [--out DIR]
//
// Problems (errors are relative, dimensionless):
//  - impact_head_on: two steel grains (the paper's 0.07 in^2) closing at
//    2 U = 0.0356 m/s; error = max(|t_contact / t_Johnson - 1|, 1 - e) against
//    the 2D quasi-static Hertz estimate of tests/verification/test_impact.cpp
//    (Johnson 1985 eq. (5.36)) and the elastic restitution e = 1.
//  - impact_oblique: the line of centres at 65 deg to the motion, the same
//    normal closing speed, mu = 0.25: the disks slide throughout
//    (tan 65 deg = 2.1 > 3 mu (1 + e) = 1.5 for two equal disks), so the
//    tangential impulse is mu x the normal one. Error = |J_t / (mu J_n) - 1|
//    from the bodies' momentum along and across the line of centres (the
//    faceted outline tilts the contact normal), or the contact duration or
//    restitution error as for the head-on impact, whichever is largest; the
//    contact's own ratio (sum |f_t| dt over sum |f_n| dt, Coulomb's cap
//    J_t <= mu J_n) is reported beside it and flagged when above 1.
//  - hertz: the locally refined cylinder on a rigid flat of
//    tests/verification/test_hertz.cpp (Johnson ch. 4); error = the largest of
//    the half-width, peak-pressure and subsurface-von-Mises errors. Resolution
//    axis: the fine spacing h = a/2, a/4, a/8 (not a grain).
//  - grain_contact_stress: the paper's situation: a round grain of 12, 64, 256
//    or 1024 elements squeezed statically between rigid flats; its largest
//    element-average von Mises against Hertz's 0.557 p0 for the measured load
//    (a 64-element grain cannot resolve the contact zone: reported beside
//    hertz, not on a front).
//  - wave: the plane-strain dilatational wave in a strip (test_dilatational_wave);
//    error = |t_arrival c / L - 1|; resolution axis: elements along the strip.
//  - shear_cell: the paper's 52-grain cell (as bench/bench_skip_idle.cpp, but
//    wall and 16 grains at 1 m/s as configs/default.json, so that grains meet
//    within the window) over 2 ms; errors of the grain velocity profile (8
//    bins, summed over samples every 0.1 ms) and of the cell kinetic-energy
//    history (physical mass) against our finest run (256 elements per grain,
//    safety 0.5; same centres and velocities), L2 relative; error = the larger.
// Grid: one axis at a time around the defaults (64 elements per grain,
// quad4_1pt, safety 0.9, penalty 0.1, no mass scaling), plus a few
// combinations (mass scaling with a finer mesh). Not the Cartesian product.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/accuracy_problems.hpp"
#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "render/offscreen_context.hpp"
#include "render/plot.hpp"
#include "solver/contact/contact_system.hpp"
#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"
#include "tests/support/hertz_reference.hpp"

namespace granfem::bench {
namespace {

using namespace accuracy;

// ---- the grid -----------------------------------------------------------------
// One axis at a time around the defaults, plus combinations.
// The defaults first, then variants of them, each named by its axis.
struct ChoiceGrid {
  std::vector<Choice> choices{Choice{}};
  template <class Set>
  void vary(const std::string& axis, Set&& set) {
    Choice c;
    c.axis = axis;
    set(c);
    choices.push_back(c);
  }
};

std::vector<Choice> grain_grid(bool quick, bool with_refine4) {
  ChoiceGrid grid;
  const auto add = [&](const std::string& axis, auto&& set) { grid.vary(axis, set); };
  std::vector<int> refines = quick ? std::vector<int>{0, 2} : std::vector<int>{0, 2};
  if (with_refine4 && !quick) refines.push_back(4);
  for (int rf : refines) add("elements", [&](Choice& c) { c.refine = rf; });
  if (!quick) {
    for (Real sf : {0.5, 1.0}) add("safety", [&](Choice& c) { c.safety = sf; });
    for (ElementKind k : {ElementKind::quad4_full, ElementKind::tri3}) add("element", [&](Choice& c) { c.kind = k; });
    for (Real p : {0.03, 0.3, 1.0}) add("penalty", [&](Choice& c) { c.penalty = p; });
  } else {
    add("penalty", [&](Choice& c) { c.penalty = 0.3; });
  }
  for (MassScalingKind k : {MassScalingKind::uniform, MassScalingKind::selective})
    for (Real f : quick ? std::vector<Real>{2.0} : std::vector<Real>{2.0, 4.0})
      add("mass_scaling", [&](Choice& c) {
        c.mass = k;
        c.mass_factor = f;
      });
  // Bulk viscosity (LS-DYNA's defaults), at the default mesh and the finest.
  add("bulk_viscosity", [&](Choice& c) { c.bulk = true; });
  if (!quick)
    add("bulk_viscosity", [&](Choice& c) {
      c.bulk = true;
      c.refine = 4;
    });
  if (!quick) {  // combinations: a finer mesh bought back with selective mass scaling
    add("combination", [&](Choice& c) {
      c.refine = 2;
      c.mass = MassScalingKind::selective;
      c.mass_factor = 2;
    });
    add("combination", [&](Choice& c) {
      c.refine = 2;
      c.penalty = 0.3;
    });
    add("combination", [&](Choice& c) {
      c.kind = ElementKind::quad4_full;
      c.penalty = 0.3;
    });
  }
  return grid.choices;
}

// Pareto front per problem over (cpu_s, error): not dominated by a point at
// most as costly and at most as wrong (one strictly).
void mark_fronts(std::vector<Result>& rs) {
  for (Result& a : rs) {
    if (!a.ok || !a.on_front_plot) continue;
    a.front = true;
    for (const Result& b : rs) {
      if (&a == &b || !b.ok || b.problem != a.problem || !b.on_front_plot) continue;
      if (b.cpu_s <= a.cpu_s && b.error <= a.error && (b.cpu_s < a.cpu_s || b.error < a.error)) {
        a.front = false;
        break;
      }
    }
  }
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o;
}

std::string to_json(const Result& r) {
  std::ostringstream o;
  o.precision(6);
  o << "{\"bench\":\"accuracy\",\"problem\":\"" << r.problem << "\",\"axis\":\"" << r.c.axis << "\""
    << ",\"elements_per_grain\":" << elements_per_grain(r.c.refine) << ",\"resolution\":\"" << r.resolution
    << "\",\"element\":\"" << element_kind_name(r.c.kind) << "\",\"dt_safety\":" << r.c.safety
    << ",\"penalty_scale\":" << r.c.penalty << ",\"mass_scaling\":\"" << mass_name(r.c.mass)
    << "\",\"mass_factor\":" << r.c.mass_factor << ",\"ok\":" << (r.ok ? "true" : "false");
  if (r.c.bulk) o << ",\"bulk_viscosity\":\"lsdyna\"";
  if (!r.ok) o << ",\"failure\":\"" << json_escape(r.failure) << "\"";
  o << ",\"error\":" << r.error << ",\"pareto_front\":" << (r.front ? "true" : "false") << ",\"wall_s\":" << r.wall_s
    << ",\"cpu_s\":" << r.cpu_s << ",\"load_average\":" << r.load << ",\"steps\":" << r.steps << ",\"dt_s\":" << r.dt
    << ",\"elements\":" << r.elements << ",\"added_mass_fraction\":" << r.added_mass;
  for (const auto& [k, v] : r.figures) o << ",\"" << k << "\":" << v;
  o << ",\"threads\":1,\"cpu\":\"" << json_escape(cpu_model()) << "\",\"date\":\"" << utc_date() << "\",\"build\":\""
    << build_kind() << "\"}";
  return o.str();
}

std::string choice_text(const Result& r) {
  std::ostringstream o;
  o << (r.resolution.empty() ? std::to_string(elements_per_grain(r.c.refine)) + " el/grain" : r.resolution) << ", "
    << element_kind_name(r.c.kind) << ", safety " << r.c.safety << ", penalty " << r.c.penalty << ", mass "
    << mass_text(r.c) << (r.c.bulk ? ", bulk viscosity lsdyna" : "");
  return o.str();
}

void write_markdown(const std::string& path, const std::vector<Result>& rs, double total_wall, double total_cpu,
                    bool quick) {
  std::ofstream f(path);
  f << "# Time against error (granfem-bench accuracy" << (quick ? " --quick" : "") << ")\n\n";
  f << "Machine: " << cpu_model() << "; " << utc_date() << "; " << build_kind()
    << "; 1 thread; load average at the end " << load_average() << ". Suite: " << total_wall << " s wall, " << total_cpu
    << " s CPU.\n\n";
  f << "Grid: one axis at a time around the defaults (64 elements per grain, quad4_1pt, safety 0.9, "
       "penalty 0.1, no mass scaling) plus a few combinations; not the Cartesian product. "
       "Error: relative, defined per problem in bench/bench_accuracy.cpp. Front: Pareto front of "
       "error against CPU time per problem (*). Mass scaling factors are target step / natural step.\n\n";
  std::string current;
  for (const Result& r : rs) {
    if (r.problem != current) {
      current = r.problem;
      f << "\n## " << current
        << "\n\n| front | axis | choice | error | CPU s | wall s | steps | dt [s] | "
           "added mass | figures |\n|---|---|---|---|---|---|---|---|---|---|\n";
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %.3f | %.3f | %lld | %.3e | %.3g | ", r.front ? "*" : "",
                  r.c.axis.c_str(), choice_text(r).c_str(),
                  r.ok ? (std::to_string(r.error).c_str()) : ("failed: " + r.failure).c_str(), r.cpu_s, r.wall_s,
                  static_cast<long long>(r.steps), r.dt, r.added_mass);
    f << buf;
    for (const auto& [k, v] : r.figures) f << k << " " << v << "; ";
    f << "|\n";
  }
  // Recommended defaults: per problem, the cheapest front point whose error is
  // within 1.25x of the best error seen for that problem, or below 2 %.
  f << "\n## Recommended defaults (derived from the fronts)\n\n"
       "Per problem, the cheapest point on the front whose error is at most max(1.25 x the best "
       "error, 0.02):\n\n";
  std::vector<std::string> problems;
  for (const Result& r : rs)
    if (std::find(problems.begin(), problems.end(), r.problem) == problems.end() && r.on_front_plot)
      problems.push_back(r.problem);
  for (const std::string& p : problems) {
    Real best = 1e300;
    for (const Result& r : rs)
      if (r.problem == p && r.ok && r.on_front_plot) best = std::min(best, r.error);
    const Result* pick = nullptr;
    for (const Result& r : rs)
      if (r.problem == p && r.front && r.error <= std::max(1.25 * best, 0.02) && (!pick || r.cpu_s < pick->cpu_s))
        pick = &r;
    if (pick)
      f << "- " << p << ": " << choice_text(*pick) << " (error " << pick->error << ", " << pick->cpu_s
        << " s CPU; best error " << best << ")\n";
  }
  f << "\nWhat these fronts say about the shipped defaults is discussed in README.md (Benchmarks, "
       "time against error).\n";
}

void write_plot(const std::string& path, const std::vector<Result>& rs) {
  std::map<std::string, std::vector<const Result*>> fronts;
  for (const Result& r : rs)
    if (r.front) fronts[r.problem].push_back(&r);
  std::vector<render::PlotSeries> series;
  for (auto& [p, pts] : fronts) {
    std::sort(pts.begin(), pts.end(), [](const Result* a, const Result* b) { return a->cpu_s < b->cpu_s; });
    render::PlotSeries s;
    s.label = p;
    s.markers = true;
    for (const Result* r : pts) {
      s.x.push_back(std::log10(std::max(r->cpu_s, 1e-4)));
      s.y.push_back(std::log10(std::max<double>(r->error, 1e-6)));  // errors of 0 drawn at 1e-6
    }
    if (s.x.size() == 1) {  // a one-point front: a marker (a line needs two points)
      s.x.push_back(s.x[0]);
      s.y.push_back(s.y[0]);
    }
    series.push_back(s);
  }
  if (series.empty()) return;
  render::PlotSettings ps;
  ps.title = "Pareto fronts: error against CPU time (granfem-bench accuracy)";
  ps.x_label = "log10(CPU time [s])";
  // log10 values on both (linear) axes: render/plot has a logarithmic y axis
  // only, and the CPU times need one on x as well.
  ps.y_label = "log10(relative error [-])";
  ps.log_y = false;
  try {
    render::OffscreenContext ctx(render::Backend::osmesa, ps.width, ps.height);
    render::write_plot_png(ctx, series, ps, path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy: the Pareto plot was not drawn: %s\n", e.what());
  }
}

int run_accuracy(const std::vector<std::string>& args) {
  bool quick = false;
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--quick")
      quick = true;
    else if (args[i] == "--out" && i + 1 < args.size())
      out = args[++i];
    else if (args[i] == "--default-suite") {
    } else {
      std::fprintf(stderr, "accuracy: unknown argument %s (usage: accuracy [--quick] [--out DIR])\n", args[i].c_str());
      return 2;
    }
  }
  const auto t_suite = Clock::now();
  const double c_suite = cpu_seconds();
  std::vector<Result> rs;
  auto record = [&](Result r) {
    r.load = load_average();
    std::printf("%s\n", to_json(r).c_str());
    std::fflush(stdout);
    rs.push_back(std::move(r));
  };
  auto guarded = [&](const std::string& problem, const Choice& c, const std::function<Result()>& fn) {
    try {
      record(fn());
    } catch (const std::exception& e) {
      Result r;
      r.problem = problem;
      r.c = c;
      r.ok = false;
      r.failure = e.what();
      record(r);
    }
  };
  // Impacts: the full grain grid (1024 elements too: these are two grains).
  const char* only = std::getenv("GRANFEM_ACCURACY_ONLY");  // debugging: one problem
  auto want = [&](const char* p) { return !only || std::string(only) == p; };
  if (want("impact_head_on"))
    for (const Choice& c : grain_grid(quick, true)) guarded("impact_head_on", c, [&] { return impact_head_on(c); });
  if (want("impact_oblique"))
    for (const Choice& c : grain_grid(quick, true)) guarded("impact_oblique", c, [&] { return impact_oblique(c); });
  // Hertz: resolution h, element, penalty (around 10, the verification
  // test's: 0.1 leaves the penalty layer's compliance comparable to the
  // contact zone's), safety, uniform mass scaling (selective needs no prescribed nodes).
  {
    Choice d;
    d.penalty = 10;
    std::vector<std::pair<Choice, int>> hz = {{d, 4}};
    auto var = [&](const std::string& axis, int div, auto&& set) {
      Choice c = d;
      c.axis = axis;
      set(c);
      hz.push_back({c, div});
    };
    for (int div : quick ? std::vector<int>{2} : std::vector<int>{2, 8}) var("elements", div, [](Choice&) {});
    if (!quick) {
      var("element", 4, [](Choice& c) { c.kind = ElementKind::quad4_full; });
      for (Real p : {1.0, 3.0, 30.0}) var("penalty", 4, [&](Choice& c) { c.penalty = p; });
      var("safety", 4, [](Choice& c) { c.safety = 0.5; });
      var("mass_scaling", 4, [](Choice& c) {
        c.mass = MassScalingKind::uniform;
        c.mass_factor = 2;
      });
    }
    for (const auto& [c, div] : hz)
      if (want("hertz")) guarded("hertz", c, [&] { return hertz(c, div); });
  }
  // The coarse grain under a contact, beside Hertz.
  for (int rf : quick ? std::vector<int>{1} : std::vector<int>{0, 1, 2, 4}) {
    Choice c;
    c.refine = rf;
    c.axis = "elements";
    if (want("grain_contact_stress")) guarded("grain_contact_stress", c, [&] { return grain_contact_stress(c); });
  }
  // Strip wave: resolution, element, safety, mass scaling (uniform; selective
  // is refused with prescribed nodes, and a wave is all deformation anyway).
  {
    std::vector<std::pair<Choice, Index>> wv;
    Choice d;
    wv.push_back({d, 400});
    auto var = [&](const std::string& axis, Index nx, auto&& set) {
      Choice c = d;
      c.axis = axis;
      set(c);
      wv.push_back({c, nx});
    };
    for (Index nx : quick ? std::vector<Index>{100} : std::vector<Index>{100, 200, 800})
      var("elements", nx, [](Choice&) {});
    if (!quick) {
      for (Real sf : {0.5, 1.0}) var("safety", 400, [&](Choice& c) { c.safety = sf; });
      for (ElementKind k : {ElementKind::quad4_full, ElementKind::tri3})
        var("element", 400, [&](Choice& c) { c.kind = k; });
    }
    var("mass_scaling", 400, [](Choice& c) {
      c.mass = MassScalingKind::uniform;
      c.mass_factor = 2;
    });
    for (const auto& [c, nx] : wv)
      if (want("wave")) guarded("wave", c, [&] { return wave(c, nx); });
  }
  // Shear cell: against the finest run (256 elements per grain, safety 0.5).
  if (want("shear_cell")) {
    const Real window = quick ? 5e-4 : 2e-3, sample = quick ? 5e-5 : 1e-4;
    Choice ref;
    ref.refine = 2;
    ref.safety = 0.5;
    ref.axis = "reference";
    CellHistory href;
    Result rref;
    try {
      rref = shear_cell(ref, window, sample, href);
    } catch (const std::exception& e) {
      rref.ok = false;
      rref.failure = e.what();
    }
    ChoiceGrid cell_grid;
    const auto var = [&](const std::string& axis, auto&& set) { cell_grid.vary(axis, set); };
    if (!quick) {
      var("elements", [](Choice& c) { c.refine = 2; });
      var("safety", [](Choice& c) { c.safety = 1.0; });
      var("element", [](Choice& c) { c.kind = ElementKind::quad4_full; });
      var("element", [](Choice& c) { c.kind = ElementKind::tri3; });
      for (Real p : {0.03, 0.3}) var("penalty", [&](Choice& c) { c.penalty = p; });
    }
    for (MassScalingKind k : {MassScalingKind::uniform, MassScalingKind::selective})
      for (Real fct : quick ? std::vector<Real>{2.0} : std::vector<Real>{2.0, 4.0})
        var("mass_scaling", [&](Choice& c) {
          c.mass = k;
          c.mass_factor = fct;
        });
    // Bulk viscosity (LS-DYNA's defaults): at the default mesh, and at the
    // reference's resolution (its error is then what bulk viscosity itself changes).
    var("bulk_viscosity", [](Choice& c) { c.bulk = true; });
    var("bulk_viscosity", [](Choice& c) {
      c.bulk = true;
      c.refine = 2;
      c.safety = 0.5;
    });
    if (!quick)  // a finer mesh bought back with selective mass scaling
      var("combination", [](Choice& c) {
        c.refine = 2;
        c.mass = MassScalingKind::selective;
        c.mass_factor = 2;
      });
    for (const Choice& c : cell_grid.choices) {
      guarded("shear_cell", c, [&] {
        if (!rref.ok) throw Error("reference run failed: " + rref.failure);
        CellHistory h;
        Result r = shear_cell(c, window, sample, h);
        const Real ep = l2_relative(h.profile, href.profile), ek = l2_relative(h.kinetic, href.kinetic);
        r.error = std::max(ep, ek);
        r.figures.insert(r.figures.begin(), {{"error_velocity_profile", ep}, {"error_kinetic_energy", ek}});
        return r;
      });
    }
    rref.problem = "shear_cell";
    rref.c = ref;
    rref.error = 0;
    rref.on_front_plot = false;  // the answer itself
    record(rref);
  }
  mark_fronts(rs);
  const double total_wall = seconds_since(t_suite), total_cpu = cpu_seconds() - c_suite;
  std::printf(
      "{\"bench\":\"accuracy\",\"summary\":true,\"runs\":%zu,\"suite_wall_s\":%.2f,\"suite_cpu_s\":%.2f,"
      "\"quick\":%s,\"load_average\":%.2f}\n",
      rs.size(), total_wall, total_cpu, quick ? "true" : "false", load_average());
  std::printf("Performance: accuracy suite %.1f s wall, %.1f s CPU, %zu runs\n", total_wall, total_cpu, rs.size());
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    {
      std::ofstream j(out + "/accuracy.json");
      j << "[\n";
      for (std::size_t i = 0; i < rs.size(); ++i) j << "  " << to_json(rs[i]) << (i + 1 < rs.size() ? ",\n" : "\n");
      j << "]\n";
    }
    write_markdown(out + "/accuracy.md", rs, total_wall, total_cpu, quick);
    write_plot(out + "/accuracy_pareto.png", rs);
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("accuracy", run_accuracy,
              "time against error: impacts, Hertz, wave, shear cell over mesh, step, element, penalty, "
              "mass scaling; Pareto fronts [--quick] [--out DIR]");

}  // namespace granfem::bench
