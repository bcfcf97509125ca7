// build/granfem-bench fidelity: the fidelity ladder's models (fem, modal at
// several K, rigid) on one dense cell, from the same flowing starting state,
// over the same window: wall time against the error of the time-averaged
// statistics against fem.
//
// The starting state: the config's scene spun up with rigid grains for
// --spinup seconds (cheap), its nodes then handed to every model (each
// projects them onto its own coordinates). Each model then runs --window
// seconds, sampled every --sample seconds:
//   - u/U per bin of y/H (mass-weighted grain-centre x velocity, U the top
//     wall's speed) and the solid fraction per bin (grain areas by centre);
//   - the top and bottom walls' shear and normal stresses;
//   - the cell's kinetic energy; the von Mises stress of one element (element
//     0 of the grain nearest the cell's centre at the start).
// Statistics are block averages (--blocks blocks of consecutive samples): the
// mean and its standard error. Each model's error is its difference from fem's
// mean, with the combined standard error of the two: the profiles' largest
// difference over the bins, the others relative to fem's mean.
//
//   granfem-bench fidelity [--config PATH] [--spinup S] [--window S] [--sample S]
//                          [--blocks B] [--models fem,modal:8,rigid] [--out DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "pipelines/config/config_document.hpp"
#include "pipelines/config/run_config.hpp"
#include "render/offscreen_context.hpp"
#include "render/plot.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

struct Options {
  std::string config = "configs/validation/couette_steady.json";
  Real spinup = 0.3, window = 0.2, sample = 0.002;
  int blocks = 10, bins = 10;
  std::vector<std::pair<GrainModelKind, Index>> models = {{GrainModelKind::fem, 0},    {GrainModelKind::modal, 32},
                                                          {GrainModelKind::modal, 16}, {GrainModelKind::modal, 8},
                                                          {GrainModelKind::modal, 4},  {GrainModelKind::rigid, 0}};
  std::string out;
};

// One statistic: its samples, then block mean and standard error.
struct Stat {
  std::vector<Real> samples;
  Real mean = 0, se = 0;
  void finish(int blocks) {
    const int B = std::min<int>(blocks, static_cast<int>(samples.size()));
    if (B < 2) {
      mean = samples.empty() ? 0 : samples[0];
      return;
    }
    std::vector<Real> m(B, 0);
    const size_t per = samples.size() / B;
    for (int b = 0; b < B; ++b) {
      for (size_t k = 0; k < per; ++k) m[b] += samples[b * per + k];
      m[b] /= static_cast<Real>(per);
    }
    mean = 0;
    for (const Real v : m) mean += v / B;
    Real var = 0;
    for (const Real v : m) var += (v - mean) * (v - mean) / (B - 1);
    se = std::sqrt(var / B);
  }
};

struct RunStats {
  std::string name;
  GrainModelKind model = GrainModelKind::fem;
  Index modes = 0;
  double wall_s = 0;
  Step steps = 0;
  Index rebuilds = 0;  // contact broad-phase rebuilds in the window
  Real dt = 0, balance = 0;
  std::string limited_by;
  std::vector<Stat> u, solid;  // per bin
  Stat tau_top, sigma_top, tau_bottom, sigma_bottom, kinetic, von_mises;
  ExplicitSolver::FidelityCounts counts;
};

// The nodes' public state (what a model is started from).
struct NodeState {
  std::vector<Real> x, y, vx, vy, wall_ux, wall_uy;
};

NodeState take_state(ExplicitSolver& s, const Model& m) {
  const Nodes& nd = s.current_nodes();
  NodeState st{nd.x, nd.y, nd.vx, nd.vy, {}, {}};
  for (const RigidWall& w : m.walls) {
    st.wall_ux.push_back(w.ux);
    st.wall_uy.push_back(w.uy);
  }
  return st;
}

void put_state(const NodeState& st, Model& m) {
  m.nodes.x = st.x;
  m.nodes.y = st.y;
  m.nodes.vx = st.vx;
  m.nodes.vy = st.vy;
  for (size_t w = 0; w < m.walls.size(); ++w) {
    m.walls[w].ux = st.wall_ux[w];
    m.walls[w].uy = st.wall_uy[w];
  }
}

// The cell's geometry for the profiles: the walls' lines (y), length, U.
struct Cell {
  Real y0 = 0, y1 = 0, length = 0, u = 1;
};

Cell cell_of(const Model& m) {
  Cell c;
  c.y0 = 1e30;
  c.y1 = -1e30;
  for (const RigidWall& w : m.walls) {
    c.y0 = std::min(c.y0, w.py);
    c.y1 = std::max(c.y1, w.py);
    if (std::abs(w.vx) > 0) c.u = std::abs(w.vx);
  }
  c.length = m.x_max - m.x_min;
  return c;
}

// One sample: profiles and kinetic energy now, the walls' mean load since the
// last sample (impulse difference over the interval), the probe's von Mises.
void sample(ExplicitSolver& s, const Model& m, const Cell& c, int bins, Index vm_block, Index vm_elem, Real interval,
            std::vector<WallLoad>& last_impulse, RunStats& r) {
  std::vector<Real> mom(bins, 0), mass(bins, 0), area(bins, 0);
  Real ke = 0;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    Real cx, cy, vx, vy;
    s.body_centroid(b, cx, cy);
    s.body_mean_velocity(b, vx, vy);
    const int k = std::clamp(static_cast<int>((cy - c.y0) / (c.y1 - c.y0) * bins), 0, bins - 1);
    Real mb = 0;
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) mb += m.nodes.mass[i];
    mom[k] += mb * vx;
    mass[k] += mb;
    area[k] += m.bodies[b].area0;
    ke += s.body_kinetic_energy(b);
  }
  for (int k = 0; k < bins; ++k) {
    if (mass[k] > 0) r.u[k].samples.push_back(mom[k] / mass[k] / c.u);
    r.solid[k].samples.push_back(area[k] / (c.length * (c.y1 - c.y0) / bins));
  }
  std::vector<WallLoad> imp;
  s.wall_impulses(imp);
  for (size_t k = 0; k < imp.size() && k < last_impulse.size(); ++k) {
    const Real tau = (imp[k].tau - last_impulse[k].tau) / interval;
    const Real sigma = (imp[k].sigma - last_impulse[k].sigma) / interval;
    if (imp[k].name == "top") {
      r.tau_top.samples.push_back(tau);
      r.sigma_top.samples.push_back(sigma);
    } else if (imp[k].name == "bottom") {
      r.tau_bottom.samples.push_back(tau);
      r.sigma_bottom.samples.push_back(sigma);
    }
  }
  last_impulse = imp;
  r.kinetic.samples.push_back(ke);
  r.von_mises.samples.push_back(s.von_mises_of(vm_block, vm_elem));
}

// The grain nearest the cell's centre: its first element (block, element).
void probe_element(ExplicitSolver& s, const Model& m, const Cell& c, Index& block, Index& elem) {
  Real best = 1e30;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    Real cx, cy;
    s.body_centroid(b, cx, cy);
    const Real d = std::hypot(cx - 0.5 * (m.x_min + m.x_max), cy - 0.5 * (c.y0 + c.y1));
    if (d < best) {
      best = d;
      block = m.bodies[b].block;
      elem = m.bodies[b].elem_begin;
    }
  }
}

RunStats run_model(const config::RunConfig& cfg, const NodeState& start, GrainModelKind kind, Index K,
                   const Options& o) {
  RunStats r;
  r.model = kind;
  r.modes = K;
  r.name = kind == GrainModelKind::modal ? "modal K=" + std::to_string(K) : grain_model_name(kind);
  Model m = build_scene(cfg.scene, nullptr);
  put_state(start, m);
  SolverSettings ss = cfg.solver;
  ss.threads = 1;
  ss.t_end = 0;
  ss.fidelity = {};
  ss.fidelity.grains = {kind, K == 0 ? 8 : K};
  const auto t0 = Clock::now();
  ExplicitSolver s(m, ss, cfg.contact);
  r.dt = s.dt();
  r.limited_by = s.step_limited_by();
  const Cell c = cell_of(m);
  r.u.assign(o.bins, {});
  r.solid.assign(o.bins, {});
  Index vb = 0, ve = 0;
  probe_element(s, m, c, vb, ve);
  std::vector<WallLoad> impulse;
  s.wall_impulses(impulse);
  const Index n = static_cast<Index>(std::floor(o.window / o.sample + 1e-9));
  for (Index k = 1; k <= n; ++k) {
    const Real t = k * o.sample;
    s.set_next_stop(t);
    s.advance_to(static_cast<Step>(std::ceil(t / s.dt() - 1e-6)), false);
    sample(s, m, c, o.bins, vb, ve, o.sample, impulse, r);
  }
  r.wall_s = seconds_since(t0);
  r.steps = s.step_count();
  r.rebuilds = s.contact() ? s.contact()->stats().broad_phase_rebuilds : 0;
  r.balance = s.energy().balance_error();
  r.counts = s.fidelity_counts();
  for (Stat& st : r.u) st.finish(o.blocks);
  for (Stat& st : r.solid) st.finish(o.blocks);
  for (Stat* st : {&r.tau_top, &r.sigma_top, &r.tau_bottom, &r.sigma_bottom, &r.kinetic, &r.von_mises})
    st->finish(o.blocks);
  return r;
}

// A difference and its combined standard error.
struct Diff {
  Real value = 0, se = 0;
};

// Largest |difference| of the profiles over the bins, with that bin's SE.
Diff profile_error(const std::vector<Stat>& a, const std::vector<Stat>& ref) {
  Diff e;
  for (size_t k = 0; k < a.size() && k < ref.size(); ++k) {
    const Real d = std::abs(a[k].mean - ref[k].mean);
    if (d >= e.value) e = {d, std::hypot(a[k].se, ref[k].se)};
  }
  return e;
}

Diff relative_error(const Stat& a, const Stat& ref) {
  const Real s = std::abs(ref.mean) > 0 ? std::abs(ref.mean) : 1;
  return {std::abs(a.mean - ref.mean) / s, std::hypot(a.se, ref.se) / s};
}

std::string error_json(const char* name, const Diff& e) {
  std::ostringstream o;
  o << "\"" << name << "\":" << e.value << ",\"" << name << "_se\":" << e.se;
  return o.str();
}

std::string run_json(const RunStats& r, const RunStats& ref, const Options& o) {
  std::ostringstream j;
  j.precision(6);
  j << "{\"bench\":\"fidelity\",\"config\":\"" << o.config << "\",\"model\":\"" << grain_model_name(r.model)
    << "\",\"K\":" << r.modes << ",\"wall_s\":" << r.wall_s << ",\"speedup\":" << ref.wall_s / r.wall_s
    << ",\"steps\":" << r.steps << ",\"rebuilds\":" << r.rebuilds << ",\"dt\":" << r.dt << ",\"step_limited_by\":\""
    << r.limited_by << "\",\"balance_error\":" << r.balance << ",\"max_engaged_nodes\":" << r.counts.max_engaged_nodes
    << ",\"grain_steps\":" << r.counts.fem_grain_steps + r.counts.modal_grain_steps + r.counts.rigid_grain_steps
    << ",\"us_per_step\":" << 1e6 * r.wall_s / static_cast<double>(std::max<Step>(r.steps, 1)) << ","
    << error_json("error_u", profile_error(r.u, ref.u)) << ","
    << error_json("error_solid_fraction", profile_error(r.solid, ref.solid)) << ","
    << error_json("error_tau_top", relative_error(r.tau_top, ref.tau_top)) << ","
    << error_json("error_sigma_top", relative_error(r.sigma_top, ref.sigma_top)) << ","
    << error_json("error_tau_bottom", relative_error(r.tau_bottom, ref.tau_bottom)) << ","
    << error_json("error_sigma_bottom", relative_error(r.sigma_bottom, ref.sigma_bottom)) << ","
    << error_json("error_kinetic", relative_error(r.kinetic, ref.kinetic)) << ","
    << error_json("error_von_mises", relative_error(r.von_mises, ref.von_mises)) << ",\"tau_top\":" << r.tau_top.mean
    << ",\"tau_top_se\":" << r.tau_top.se << ",\"sigma_top\":" << r.sigma_top.mean << ",\"kinetic\":" << r.kinetic.mean
    << ",\"window_s\":" << o.window << ",\"spinup_s\":" << o.spinup << ",\"blocks\":" << o.blocks
    << ",\"threads\":1,\"cpu\":\"" << cpu_model() << "\",\"date\":\"" << utc_date() << "\"}";
  return j.str();
}

void write_markdown(const std::string& path, const std::vector<RunStats>& runs, const Options& o) {
  std::ofstream f(path);
  const RunStats& ref = runs.front();
  f << "# Fidelity ladder: wall time against error (granfem-bench fidelity)\n\n"
    << "Config `" << o.config << "`; spun up " << o.spinup << " s with rigid grains, then each model over the same "
    << o.window << " s window from that state, sampled every " << o.sample << " s, " << o.blocks
    << " block averages; one thread; " << cpu_model() << ", " << utc_date()
    << ". Errors against fem's means, +- the combined standard error (u/U and solid fraction: the largest bin "
       "difference; walls, kinetic energy, von Mises: relative).\n\n"
    << "| model | wall s | speed-up | step s | u/U | solid fraction | tau top | sigma top | kinetic | von Mises "
       "(one element) | balance |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto cell = [&](const Diff& e) {
    std::ostringstream s;
    s.precision(3);
    s << e.value << " +- " << e.se;
    return s.str();
  };
  for (const RunStats& r : runs)
    f << "| " << r.name << " | " << r.wall_s << " | " << ref.wall_s / r.wall_s << " | " << r.dt << " | "
      << cell(profile_error(r.u, ref.u)) << " | " << cell(profile_error(r.solid, ref.solid)) << " | "
      << cell(relative_error(r.tau_top, ref.tau_top)) << " | " << cell(relative_error(r.sigma_top, ref.sigma_top))
      << " | " << cell(relative_error(r.kinetic, ref.kinetic)) << " | "
      << cell(relative_error(r.von_mises, ref.von_mises)) << " | " << r.balance << " |\n";
  f << "\nfem's own standard errors set the floor of every comparison: a window this short resolves differences "
       "of about twice them, no smaller.\n";
}

void write_pareto(const std::string& path, const std::vector<RunStats>& runs) {
  std::vector<render::PlotSeries> series;
  const RunStats& ref = runs.front();
  for (size_t i = 1; i < runs.size(); ++i) {
    render::PlotSeries s;
    s.label = runs[i].name;
    s.markers = true;
    const Real e = std::max(profile_error(runs[i].u, ref.u).value, 1e-4);
    s.x = {std::log10(runs[i].wall_s), std::log10(runs[i].wall_s)};
    s.y = {std::log10(e), std::log10(e)};
    series.push_back(s);
  }
  if (series.empty()) return;
  render::PlotSettings ps;
  ps.title = "Fidelity ladder: u/U error against wall time (fem: " + std::to_string(ref.wall_s) + " s)";
  ps.x_label = "log10(wall time [s])";
  ps.y_label = "log10(max |u/U - u/U fem| [-])";
  ps.log_y = false;
  try {
    render::OffscreenContext ctx(render::Backend::osmesa, ps.width, ps.height);
    render::write_plot_png(ctx, series, ps, path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fidelity: the Pareto plot was not drawn: %s\n", e.what());
  }
}

bool parse(const std::vector<std::string>& args, Options& o) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& k = args[i];
    if (k == "--default-suite") continue;  // `make bench`: the defaults above are the suite
    if (i + 1 >= args.size()) return false;
    const std::string& v = args[++i];
    if (k == "--config")
      o.config = v;
    else if (k == "--spinup")
      o.spinup = std::stod(v);
    else if (k == "--window")
      o.window = std::stod(v);
    else if (k == "--sample")
      o.sample = std::stod(v);
    else if (k == "--blocks")
      o.blocks = std::stoi(v);
    else if (k == "--out")
      o.out = v;
    else if (k == "--models") {
      o.models.clear();
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item == "fem")
          o.models.push_back({GrainModelKind::fem, 0});
        else if (item == "rigid")
          o.models.push_back({GrainModelKind::rigid, 0});
        else if (item.rfind("modal:", 0) == 0)
          o.models.push_back({GrainModelKind::modal, std::stoi(item.substr(6))});
        else
          return false;
      }
      if (o.models.empty() || o.models.front().first != GrainModelKind::fem) return false;  // fem is the reference
    } else
      return false;
  }
  return true;
}

int run_fidelity(const std::vector<std::string>& args) {
  Options o;
  if (!parse(args, o)) {
    std::fprintf(stderr,
                 "fidelity: usage: fidelity [--config PATH] [--spinup S] [--window S] [--sample S] "
                 "[--blocks B] [--models fem,modal:K,...,rigid (fem first)] [--out DIR]\n");
    return 2;
  }
  const config::RunConfig cfg = config::read_run_config(config::load_config(o.config));
  Model m = build_scene(cfg.scene, nullptr);
  SolverSettings ss = cfg.solver;
  ss.threads = 1;
  ss.t_end = o.spinup;
  ss.fidelity = {};
  ss.fidelity.grains = {GrainModelKind::rigid, 0};
  const auto t0 = Clock::now();
  ExplicitSolver spin(m, ss, cfg.contact);
  spin.run();
  std::fprintf(stderr, "fidelity: spun up %.3f s with rigid grains in %.1f s\n", spin.time(), seconds_since(t0));
  const NodeState start = take_state(spin, m);
  std::vector<RunStats> runs;
  for (const auto& [kind, K] : o.models) {
    runs.push_back(run_model(cfg, start, kind, K, o));
    std::printf("%s\n", run_json(runs.back(), runs.front(), o).c_str());
    std::fflush(stdout);
  }
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    std::ofstream j(o.out + "/fidelity.json");
    j << "[\n";
    for (size_t i = 0; i < runs.size(); ++i)
      j << run_json(runs[i], runs.front(), o) << (i + 1 < runs.size() ? ",\n" : "\n");
    j << "]\n";
    write_markdown(o.out + "/fidelity.md", runs, o);
    write_pareto(o.out + "/fidelity_pareto.png", runs);
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("fidelity", run_fidelity,
              "fem, modal at several K and rigid grains on a dense cell from the same flowing state: wall time "
              "against the error of the time-averaged statistics (bench/results/fidelity.md)");

}  // namespace granfem::bench
