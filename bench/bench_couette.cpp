// build/granfem-bench couette: the steady Couette validation (configs/validation/
// couette_steady.json) run to its end, or a finished run of it read back, and
// written up as bench/results/couette.md (.csv, .png):
//   - per bin of y/H (grain centres): u/U, solid fraction, T/U^2 and omega R/U
//     with the standard errors of the run's block means, and the symmetrised
//     profile (u(y) + U - u(H - y)) / (2U) against u/U;
//   - the walls' tau and sigma over rho U^2 (rho the grains' density), tau/sigma,
//     and the momentum balance tau_top - tau_bottom with its standard error;
//   - the kinetic energy per grain over m U^2 and its drift over the window;
//   - the run time, steps, step and grain model;
//   - optional: other runs of the same cell (--compare, repeatable: at U = 0.25
//     m/s, whose u/U, T/U^2 and tau/(rho U^2) the rigid limit makes the same; with
//     another grain model, whose difference is that model's error), and the
//     fidelity ladder's fem comparison (--fidelity, granfem-bench fidelity's
//     JSON: both models from one state over a shorter window) for the model used.
// "Within errors" is |difference| <= 2 standard errors (95 % for a normal
// mean); the tables give the difference in standard errors so a reader can
// judge at any other level.
//
//   granfem-bench couette [--config PATH | --run DIR] [--set key=value]... [--threads N]
//                         [--compare DIR | --compare-config PATH] [--fidelity FILE]
//                         [--runs DIR (default out/bench)] [--out DIR] [--default-suite]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "pipelines/config/config_document.hpp"
#include "pipelines/config/run_config.hpp"
#include "pipelines/output/csv_table.hpp"
#include "pipelines/output/json_file.hpp"
#include "pipelines/run/run_command.hpp"
#include "render/offscreen_context.hpp"
#include "render/plot.hpp"
#include "solver/core/errors.hpp"

namespace granfem::bench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Options {
  std::string config = "configs/validation/couette_steady.json";
  std::string run, compare_config, fidelity, out;
  std::vector<std::string> compare;  // runs of the same cell to difference against the run
  std::string runs = "out/bench";    // where runs it makes go (checkpoints, frames: not in bench/results)
  std::vector<std::string> sets;
  int threads = 1;
  std::string command;  // as typed, for the write-up
};

// A mean and its standard error.
struct Value {
  Real mean = NAN, se = NAN;
};
Value operator-(Value a, Value b) { return {a.mean - b.mean, std::hypot(a.se, b.se)}; }
Value scaled(Value v, Real s) { return {v.mean * s, v.se * std::abs(s)}; }
// |difference| / its standard error.
Real in_se(Value d) { return std::abs(d.mean) / d.se; }

struct Bin {
  Real y = 0;  // y/H of the bin centre
  Real samples = 0;
  Value u, temperature, spin, solid;
};

struct RunSummary {
  fs::path dir;
  json report;
  config::RunConfig cfg;
  std::vector<Bin> bins;
  Real U = 1, H = 1, rho = 1, grain_mass = 1;  // grain_mass per unit thickness [kg/m]
  Index grains = 0;
};

Value value_of(const json& estimate) {
  auto num = [](const json& j) { return j.is_number() ? j.get<Real>() : Real(NAN); };
  return {num(estimate.value("mean", json())), num(estimate.value("stderr", json()))};
}

std::size_t column(const output::CsvTable& t, const std::string& quantity) {
  for (std::size_t c = 0; c < t.columns().size(); ++c)
    if (t.columns()[c].quantity == quantity) return c;
  throw Error("couette: profiles_grains.csv has no column " + quantity);
}

std::vector<Bin> read_bins(const fs::path& csv) {
  const output::CsvTable t = output::read_csv(csv);
  std::vector<Bin> bins(t.n_rows());
  auto v = [&](std::size_t r, const std::string& q) {
    return Value{t.at(r, column(t, q)), t.at(r, column(t, q + "_stderr"))};
  };
  for (std::size_t r = 0; r < t.n_rows(); ++r)
    bins[r] = {t.at(r, column(t, "y_over_H")),
               t.at(r, column(t, "grain_samples")),
               v(r, "u_over_U"),
               v(r, "T_over_U2"),
               v(r, "omegaR_over_U"),
               v(r, "solid_fraction")};
  return bins;
}

RunSummary load_run(const fs::path& dir) {
  RunSummary s;
  s.dir = dir;
  s.report = output::read_json_or_null(dir / "report.json");
  if (!s.report.is_object()) throw Error("couette: no report.json in " + dir.string());
  if (s.report.value("status", "") != "ok")
    throw Error("couette: " + dir.string() + " did not finish: status " + s.report.value("status", "?"));
  s.cfg = config::read_run_config(config::load_config(dir / "config.json"));
  s.bins = read_bins(dir / "profiles" / "profiles_grains.csv");
  s.U = std::abs(s.cfg.scene.cell.top.vx - s.cfg.scene.cell.bottom.vx);
  s.H = s.cfg.scene.cell.gap;
  s.rho = std::get<LinearElastic>(s.cfg.scene.materials.front()).rho;
  s.grain_mass = s.rho * s.cfg.scene.grain_area * s.cfg.scene.thickness;
  s.grains = s.cfg.scene.packing.count;
  return s;
}

// The symmetrised profile at bin i: (u_i + 1 - u_mirror) / 2 in units of U.
Value symmetrised(const std::vector<Bin>& b, std::size_t i) {
  const Bin& m = b[b.size() - 1 - i];
  return {(b[i].u.mean + 1 - m.u.mean) / 2, std::hypot(b[i].u.se, m.u.se) / 2};
}

std::string cell(Value v) {
  char buf[64];
  if (!std::isfinite(v.mean)) return "-";
  std::snprintf(buf, sizeof buf, "%.4g +- %.2g", v.mean, v.se);
  return buf;
}
std::string num(Real v, const char* fmt = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return std::isfinite(v) ? buf : "-";
}

const json& wall(const RunSummary& s, const std::string& name) {
  for (const json& w : s.report.at("walls").at("walls"))
    if (w.value("wall", "") == name) return w;
  throw Error("couette: report.json has no " + name + " wall");
}

std::string model_name(const RunSummary& s) {
  const GrainModelChoice& g = s.cfg.solver.fidelity.grains;
  if (g.model == GrainModelKind::modal) return "modal K=" + std::to_string(g.modes);
  return g.model == GrainModelKind::rigid ? "rigid" : "fem";
}

void write_header(std::ostream& f, const RunSummary& s, const Options& o) {
  const json& sv = s.report.at("solver");
  const Real t_end = sv.at("time_reached").get<Real>();
  const json& win = s.report.at("walls").at("window");
  const Real from = win.at("from").get<Real>();
  f << "# Steady Couette validation (granfem-bench couette)\n\n"
    << "Run `" << s.dir.string() << "` of `" << s.cfg.description.substr(0, s.cfg.description.find(" ("))
    << "`: " << s.grains << " grains, H = " << num(s.H) << " m, U = " << num(s.U) << " m/s, grain model **"
    << model_name(s) << "**. " << num(t_end, "%.4g") << " s = " << num(s.U * t_end / s.H, "%.1f")
    << " strain units (U t / H); "
    << "averaged from " << num(from, "%.4g") << " s (" << num(s.U * from / s.H, "%.1f") << " strain units) over "
    << num(s.U * (t_end - from) / s.H, "%.1f") << ", " << win.value("blocks", 0)
    << " blocks. Solve: " << sv.value("steps", 0) << " steps of " << num(sv.at("dt").get<Real>()) << " s in "
    << num(sv.at("wall_seconds").get<Real>(), "%.0f") << " s wall on " << sv.value("threads", 0) << " thread(s), "
    << sv.value("cpu", "") << "; energy balance error " << num(s.report.at("energy").at("balance_error").get<Real>())
    << ". Errors are the standard errors of block means; \"in SE\" is |difference| / its standard error "
       "(within errors: <= 2).\n\nCommand: `"
    << o.command << "`; written " << utc_date() << ", load average " << num(load_average(), "%.2f") << " on "
    << cpu_model() << " (the run time is the machine's as shared: other runs beside it).\n\n";
}

void write_profile_table(std::ostream& f, const RunSummary& s) {
  f << "## Profiles across the gap (binned by grain centre)\n\n"
    << "| y/H | samples | u/U | (u(y)+U-u(H-y))/(2U) | sym - u/U in SE | solid fraction | T/U^2 | omega R/U |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.bins.size(); ++i) {
    const Bin& b = s.bins[i];
    const Value sym = symmetrised(s.bins, i);
    f << "| " << num(b.y, "%.2f") << " | " << num(b.samples, "%.0f") << " | " << cell(b.u) << " | " << cell(sym)
      << " | " << num(in_se(sym - b.u), "%.2f") << " | " << cell(b.solid) << " | " << cell(b.temperature) << " | "
      << cell(b.spin) << " |\n";
  }
  f << "\nsym - u/U = (1 - u_i - u_mirror) / 2: its standard error combines the two bins' (taken as independent).\n\n";
}

void write_walls(std::ostream& f, const RunSummary& s) {
  const Real q = 1 / (s.rho * s.U * s.U);
  f << "## Wall stresses (rho = " << num(s.rho) << " kg/m^3, the grains' density)\n\n"
    << "| wall | sigma [Pa] | tau [Pa] | sigma/(rho U^2) | tau/(rho U^2) | tau/sigma |\n|---|---|---|---|---|---|\n";
  for (const char* name : {"bottom", "top"}) {
    const json& w = wall(s, name);
    const Value sig = value_of(w.at("sigma")), tau = value_of(w.at("tau"));
    f << "| " << name << " | " << cell(sig) << " | " << cell(tau) << " | " << cell(scaled(sig, q)) << " | "
      << cell(scaled(tau, q)) << " | " << cell(value_of(w.at("tau_over_sigma"))) << " |\n";
  }
  const Value d = value_of(s.report.at("walls").at("tau_top_minus_bottom"));
  f << "\nMomentum balance: tau_top - tau_bottom = " << cell(d) << " Pa (" << num(in_se(d), "%.2f")
    << " SE; its standard error from the block means of the difference series, which carries the walls' "
       "correlation).\n\n";
}

void write_steadiness(std::ostream& f, const RunSummary& s) {
  const json& st = s.report.at("steadiness");
  const Real q = 1 / (static_cast<Real>(s.grains) * s.grain_mass * s.U * s.U);
  const json& drift = st.at("drift");
  f << "## Steadiness\n\nKinetic energy per grain / (m U^2) = " << cell(scaled(value_of(st.at("kinetic_energy")), q))
    << " (m = " << num(s.grain_mass) << " kg/m per grain); drift over the window "
    << num(100 * drift.value("relative_over_window", NAN), "%.2f") << " % of the mean, slope "
    << num(std::abs(drift.value("slope", NAN)) / drift.value("stderr", NAN), "%.2f")
    << " SE; levelled off: " << (st.value("levelled_off", false) ? "yes" : "no") << ".\n\n";
}

void write_compare(std::ostream& f, const RunSummary& s, const RunSummary& c) {
  // Another speed: the rigid limit's check; another model: its error.
  const char* what = std::abs(c.U - s.U) > 1e-12 * s.U ? "Rigid limit" : "Grain model";
  f << "## " << what << ": `" << c.dir.string() << "` (U = " << num(c.U) << " m/s, "
    << num(c.U * c.report.at("solver").at("time_reached").get<Real>() / c.H, "%.0f") << " strain units, "
    << model_name(c) << ") less this run\n\n"
    << "| y/H | d(u/U) | in SE | d(T/U^2) | in SE | d(solid fraction) | in SE |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.bins.size() && i < c.bins.size(); ++i) {
    const Value du = c.bins[i].u - s.bins[i].u, dt = c.bins[i].temperature - s.bins[i].temperature,
                ds = c.bins[i].solid - s.bins[i].solid;
    f << "| " << num(s.bins[i].y, "%.2f") << " | " << cell(du) << " | " << num(in_se(du), "%.2f") << " | " << cell(dt)
      << " | " << num(in_se(dt), "%.2f") << " | " << cell(ds) << " | " << num(in_se(ds), "%.2f") << " |\n";
  }
  for (const char* name : {"bottom", "top"}) {
    const Value a = scaled(value_of(wall(s, name).at("tau")), 1 / (s.rho * s.U * s.U));
    const Value b = scaled(value_of(wall(c, name).at("tau")), 1 / (c.rho * c.U * c.U));
    f << "\n"
      << name << " wall tau/(rho U^2): " << cell(a) << " against " << cell(b) << ", " << num(in_se(b - a), "%.2f")
      << " SE.";
  }
  f << "\n\n";
}

void write_fidelity(std::ostream& f, const RunSummary& s, const std::string& file) {
  std::ifstream in(file);
  const json rows = json::parse(in);
  const std::string name = model_name(s);
  f << "## Against full FEM (`" << file << "`: both models from one state, over a shorter window)\n\n";
  for (const json& r : rows) {
    const std::string m = r.value("model", "");
    const std::string label = m == "modal" ? "modal K=" + std::to_string(r.value("K", 0)) : m;
    if (label != name) continue;
    f << label << " against fem over " << r.value("window_s", 0.0) << " s from the state of a "
      << r.value("spinup_s", 0.0) << " s spin-up with rigid grains (granfem-bench fidelity), differences +- "
      << "combined standard error: u/U (largest bin, absolute) "
      << cell({r.value("error_u", NAN), r.value("error_u_se", NAN)}) << ", solid fraction "
      << cell({r.value("error_solid_fraction", NAN), r.value("error_solid_fraction_se", NAN)})
      << " (largest bin, absolute); relative: tau top "
      << cell({r.value("error_tau_top", NAN), r.value("error_tau_top_se", NAN)}) << ", sigma top "
      << cell({r.value("error_sigma_top", NAN), r.value("error_sigma_top_se", NAN)}) << ", kinetic energy "
      << cell({r.value("error_kinetic", NAN), r.value("error_kinetic_se", NAN)}) << "; speed-up "
      << num(r.value("speedup", NAN)) << "x.\n\n";
    return;
  }
  f << "(no row for " << name << ")\n\n";
}

void write_csv(const fs::path& path, const RunSummary& s) {
  output::CsvTable t({{"y_over_H", "-"},
                      {"samples", "-"},
                      {"u_over_U", "-"},
                      {"u_over_U_stderr", "-"},
                      {"symmetrised_u_over_U", "-"},
                      {"symmetrised_stderr", "-"},
                      {"solid_fraction", "-"},
                      {"solid_fraction_stderr", "-"},
                      {"T_over_U2", "-"},
                      {"T_over_U2_stderr", "-"},
                      {"omegaR_over_U", "-"},
                      {"omegaR_over_U_stderr", "-"}});
  for (std::size_t i = 0; i < s.bins.size(); ++i) {
    const Bin& b = s.bins[i];
    const Value sym = symmetrised(s.bins, i);
    t.add_row({b.y, b.samples, b.u.mean, b.u.se, sym.mean, sym.se, b.solid.mean, b.solid.se, b.temperature.mean,
               b.temperature.se, b.spin.mean, b.spin.se});
  }
  t.write(path);
}

void write_plot(const fs::path& path, const RunSummary& s) {
  render::PlotSeries u{"u/U", {}, {}, true}, sym{"(u(y)+U-u(H-y))/(2U)", {}, {}, true},
      sf{"solid fraction", {}, {}, true}, temp{"10 T/U^2", {}, {}, true};
  for (std::size_t i = 0; i < s.bins.size(); ++i) {
    const Bin& b = s.bins[i];
    if (!std::isfinite(b.u.mean)) continue;  // no grain centre entered the bin
    u.x.push_back(b.u.mean), u.y.push_back(b.y);
    sym.x.push_back(symmetrised(s.bins, i).mean), sym.y.push_back(b.y);
    sf.x.push_back(b.solid.mean), sf.y.push_back(b.y);
    temp.x.push_back(10 * b.temperature.mean), temp.y.push_back(b.y);
  }
  render::PlotSettings ps;
  ps.title = "Steady Couette: profiles across the gap (" + model_name(s) + ")";
  ps.x_label = "u/U, solid fraction, 10 T/U^2 [-]";
  ps.y_label = "y/H [-]";
  try {
    render::OffscreenContext ctx(render::Backend::osmesa, ps.width, ps.height);
    render::write_plot_png(ctx, {u, sym, sf, temp}, ps, path.string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "couette: the profile plot was not drawn: %s\n", e.what());
  }
}

// The figure of merit on stdout: the two checks and the run's cost.
std::string summary_json(const RunSummary& s) {
  Real worst = 0;
  for (std::size_t i = 0; i < s.bins.size(); ++i)
    if (std::isfinite(s.bins[i].u.mean)) worst = std::max(worst, in_se(symmetrised(s.bins, i) - s.bins[i].u));
  const Value d = value_of(s.report.at("walls").at("tau_top_minus_bottom"));
  json j = {{"bench", "couette"},
            {"run", s.dir.string()},
            {"model", model_name(s)},
            {"wall_s", s.report.at("solver").at("wall_seconds")},
            {"steps", s.report.at("solver").at("steps")},
            {"momentum_balance_se", in_se(d)},
            {"symmetry_worst_bin_se", worst},
            {"levelled_off", s.report.at("steadiness").value("levelled_off", false)},
            {"cpu", cpu_model()},
            {"date", utc_date()}};
  return j.dump();
}

bool parse(const std::vector<std::string>& args, Options& o) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& k = args[i];
    if (k == "--default-suite") {  // `make bench`: both shipped runs, compared, and the fem window if measured
      o.compare_config = "configs/validation/couette_steady_u025.json";
      if (fs::exists("bench/results/couette_fem.json")) o.fidelity = "bench/results/couette_fem.json";
      continue;
    }
    if (i + 1 >= args.size()) return false;
    const std::string& v = args[++i];
    if (k == "--config")
      o.config = v;
    else if (k == "--run")
      o.run = v;
    else if (k == "--compare")
      o.compare.push_back(v);
    else if (k == "--compare-config")
      o.compare_config = v;
    else if (k == "--fidelity")
      o.fidelity = v;
    else if (k == "--set")
      o.sets.push_back(v);
    else if (k == "--threads")
      o.threads = std::stoi(v);
    else if (k == "--runs")
      o.runs = v;
    else if (k == "--out")
      o.out = v;
    else
      return false;
  }
  return true;
}

// Runs a config into dir unless a finished run of it is there (the run's own
// cache: an unchanged config is not solved again). Returns the exit code.
int run_into(const std::string& config, const fs::path& dir, const Options& o) {
  run::RunOptions ro;
  ro.out = dir;
  ro.threads = o.threads;
  ro.sets = o.sets;
  return run::run_command(config, ro);
}

int run_couette(const std::vector<std::string>& args) {
  Options o;
  o.command = "build/granfem-bench couette";
  for (const std::string& a : args) o.command += " " + a;
  if (!parse(args, o)) {
    std::fprintf(stderr,
                 "couette: usage: couette [--config PATH | --run DIR] [--set key=value]... [--threads N] "
                 "[--compare DIR | --compare-config PATH] [--fidelity FILE] [--runs DIR] [--out DIR] "
                 "[--default-suite]\n");
    return 2;
  }
  if (o.run.empty()) {  // run the config (README, "Steady Couette validation": its cost)
    o.run = (fs::path(o.runs) / fs::path(o.config).stem()).string();
    if (const int rc = run_into(o.config, o.run, o); rc != 0) return rc;
  }
  if (o.compare.empty() && !o.compare_config.empty()) {
    o.compare.push_back((fs::path(o.runs) / fs::path(o.compare_config).stem()).string());
    if (const int rc = run_into(o.compare_config, o.compare.back(), o); rc != 0) return rc;
  }
  const RunSummary s = load_run(o.run);
  std::printf("%s\n", summary_json(s).c_str());
  if (o.out.empty()) return 0;
  fs::create_directories(o.out);
  std::ofstream f(fs::path(o.out) / "couette.md");
  write_header(f, s, o);
  write_profile_table(f, s);
  write_walls(f, s);
  write_steadiness(f, s);
  for (const std::string& c : o.compare) write_compare(f, s, load_run(c));
  if (!o.fidelity.empty()) write_fidelity(f, s, o.fidelity);
  write_csv(fs::path(o.out) / "couette.csv", s);
  write_plot(fs::path(o.out) / "couette.png", s);
  return 0;
}

}  // namespace

GRANFEM_BENCH("couette", run_couette,
              "the steady Couette validation run (or read back): profiles with standard errors, the symmetrised "
              "profile, wall stresses and the momentum balance, steadiness (bench/results/couette.md)");

}  // namespace granfem::bench
