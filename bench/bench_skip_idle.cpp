// build/granfem-bench skip-idle: the paper's 52-grain round shear cell
// (Kabir & Lovell 2008 Fig. 3a: 12 x 1.7 in, R = 1 rough bottom wall at
// U = 0.7 in/s, smooth stationary top, 16 grains at U, mu = 0.25), run twice
// over the same window at the same settings: every element every step (the
// reference), and with quiescent grains advanced rigidly. Prints and
// writes (--out DIR: DIR/skip_idle.json) the wall time of each, the speed-up,
// and the skipping run's error against the reference:
//  - error_velocity_profile: L2 of u/U over the bins (grain-centroid x
//    velocity, mass-weighted per bin of y/H, averaged over the window's
//    samples) over the L2 of the reference profile;
//  - error_kinetic_energy: L2 of the cell kinetic-energy history over its L2;
//  - error_stress_history: the same for the von Mises history of the most
//    loaded grain's maximum (the grain with the largest time integral of its
//    element maximum in the reference run).
// Granular flows are chaotic: once trajectories differ by round-off they
// diverge over many collisions, so long windows compare statistics, not paths.
//
//   granfem-bench skip-idle [--window S] [--sample S] [--threads T] [--energy-ratio r]
//                           [--vibration modal|drop] [--out DIR] [--skipping-only]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/activity/activity_manager.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

constexpr Real kInch = 0.0254;
constexpr Real kU = 0.7 * kInch;  // wall speed [m/s]

ContactSettings paper_contact(Real mu) {
  ContactSettings c;
  c.friction.push_back({0, 0, {mu, mu, 0}});
  c.friction.push_back({0, 1, {mu, mu, 0}});
  return c;
}

struct Histories {
  std::vector<Real> kinetic;                    // per sample [J/m]
  std::vector<std::vector<Real>> grain_max;     // per sample, per grain: max von Mises [Pa]
  std::vector<Real> profile_mom, profile_mass;  // per bin sums
  double wall_solver = 0, wall_sampling = 0;
  Step steps = 0, element_updates = 0;
  Index wakes = 0, deactivations = 0;
  Real balance = 0, deactivation = 0;
};

Histories run(bool skipping, Real window, Real sample, int threads, int bins, Real energy_ratio,
              ActivitySettings::Vibration vibration, Real& out_dt) {
  Histories h;
  SceneReport rep;
  Model m = build_scene(paper_cell_scene(kU), &rep);
  SolverSettings ss;
  ss.dt_safety = 0.9;
  ss.threads = threads;
  ss.activity.enabled = skipping;
  ss.activity.energy_ratio = energy_ratio;
  ss.activity.vibration = vibration;
  ss.energy_check_interval = 1000;
  ExplicitSolver s(m, ss, paper_contact(0.25));
  out_dt = s.dt();
  const Index nb = m.n_bodies();
  const Real H = 0.04318;
  h.profile_mom.assign(bins, 0);
  h.profile_mass.assign(bins, 0);
  std::vector<Real> vm;
  Index n_samples = static_cast<Index>(std::floor(window / sample + 1e-9));
  for (Index k = 0; k <= n_samples; ++k) {
    const Real t_sample = k * sample;
    const auto t0 = Clock::now();
    s.set_next_stop(t_sample);
    while (s.time() < t_sample * (1 - 1e-12)) s.step();
    h.wall_solver += seconds_since(t0);
    const auto t1 = Clock::now();
    s.sync_quiescent_nodes();
    s.update_energy();
    h.kinetic.push_back(s.energy().kinetic);
    s.von_mises(vm);
    std::vector<Real> gmax(nb, 0);
    for (Index b = 0; b < nb; ++b) {
      const Body& body = m.bodies[b];
      Index base = 0;
      for (Index blk = 0; blk < body.block; ++blk) base += m.blocks[blk].n_elements();
      for (Index e = body.elem_begin; e < body.elem_end; ++e) gmax[b] = std::max(gmax[b], vm[base + e]);
      Real cx, cy, vx, vy;
      s.body_centroid(b, cx, cy);
      s.body_mean_velocity(b, vx, vy);
      const int bin = std::clamp(static_cast<int>(cy / H * bins), 0, bins - 1);
      Real mass = 0;
      for (Index i = body.node_begin; i < body.node_end; ++i) mass += m.nodes.mass[i];
      h.profile_mom[bin] += mass * vx;
      h.profile_mass[bin] += mass;
    }
    h.grain_max.push_back(std::move(gmax));
    h.wall_sampling += seconds_since(t1);
  }
  h.steps = s.counters().steps;  // steps taken (a jump is one)
  h.element_updates = s.counters().element_updates;
  if (const ActivityManager* a = s.activity()) {
    h.wakes = a->n_wakes();
    h.deactivations = a->n_deactivations();
  }
  h.balance = s.energy().balance_error();
  h.deactivation = s.energy().deactivation;
  return h;
}

Real relative_l2(const std::vector<Real>& a, const std::vector<Real>& ref) {
  Real num = 0, den = 0;
  for (size_t i = 0; i < std::min(a.size(), ref.size()); ++i) {
    num += (a[i] - ref[i]) * (a[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return den > 0 ? std::sqrt(num / den) : 0;
}

std::vector<Real> profile(const Histories& h) {
  std::vector<Real> p(h.profile_mom.size(), 0);
  for (size_t i = 0; i < p.size(); ++i) p[i] = h.profile_mass[i] > 0 ? h.profile_mom[i] / h.profile_mass[i] / kU : 0;
  return p;
}

int bench_skip_idle(const std::vector<std::string>& args) {
  Real window = 0.5, sample = 1e-4;
  int threads = 1, bins = 10;
  Real energy_ratio = ActivitySettings{}.energy_ratio;
  std::string out;
  bool skipping_only = false;
  ActivitySettings::Vibration vibration = ActivitySettings{}.vibration;
  for (size_t i = 0; i < args.size(); ++i) {
    auto next = [&]() -> std::string { return i + 1 < args.size() ? args[++i] : ""; };
    if (args[i] == "--window")
      window = std::stod(next());
    else if (args[i] == "--skipping-only")
      skipping_only = true;
    else if (args[i] == "--vibration") {
      const std::string v = next();
      if (v != "modal" && v != "drop") {
        std::fprintf(stderr, "skip-idle: --vibration must be modal or drop, not '%s'\n", v.c_str());
        return 2;
      }
      vibration = v == "modal" ? ActivitySettings::Vibration::modal : ActivitySettings::Vibration::drop;
    } else if (args[i] == "--sample")
      sample = std::stod(next());
    else if (args[i] == "--threads")
      threads = std::stoi(next());
    else if (args[i] == "--bins")
      bins = std::stoi(next());
    else if (args[i] == "--energy-ratio")
      energy_ratio = std::stod(next());
    else if (args[i] == "--out")
      out = next();
    else if (args[i] == "--default-suite") {
    } else {
      std::fprintf(stderr, "skip-idle: unknown option %s\n", args[i].c_str());
      return 2;
    }
  }
  Real dt = 0;
  if (skipping_only) {
    // Profiling aid: the skipping run alone, no reference and no errors.
    const Histories skip = run(true, window, sample, threads, bins, energy_ratio, vibration, dt);
    std::printf(
        "{\"bench\":\"skip-idle\",\"skipping_only\":true,\"window_s\":%.6g,\"dt_s\":%.6e,"
        "\"wall_s_skipping\":%.4f,\"wall_s_sampling_skipping\":%.4f,\"steps\":%lld,"
        "\"us_per_step\":%.4f,\"element_updates\":%lld,\"wakes\":%d,\"deactivations\":%d}\n",
        window, dt, skip.wall_solver, skip.wall_sampling, static_cast<long long>(skip.steps),
        skip.wall_solver / std::max<Step>(1, skip.steps) * 1e6, static_cast<long long>(skip.element_updates),
        static_cast<int>(skip.wakes), static_cast<int>(skip.deactivations));
    return 0;
  }
  const Histories ref = run(false, window, sample, threads, bins, energy_ratio, vibration, dt);
  const Histories skip = run(true, window, sample, threads, bins, energy_ratio, vibration, dt);
  // The most loaded grain of the reference run.
  const size_t nb = ref.grain_max.empty() ? 0 : ref.grain_max[0].size();
  size_t worst = 0;
  Real worst_int = -1;
  for (size_t b = 0; b < nb; ++b) {
    Real sum = 0;
    for (const auto& g : ref.grain_max) sum += g[b];
    if (sum > worst_int) {
      worst_int = sum;
      worst = b;
    }
  }
  std::vector<Real> sr, ss;
  for (const auto& g : ref.grain_max) sr.push_back(g[worst]);
  for (const auto& g : skip.grain_max) ss.push_back(g[worst]);
  const Real e_prof = relative_l2(profile(skip), profile(ref));
  const Real e_ke = relative_l2(skip.kinetic, ref.kinetic);
  const Real e_vm = relative_l2(ss, sr);
  char json[2048];
  std::snprintf(json, sizeof json,
                "{\"bench\":\"skip-idle\",\"scene\":\"paper fig3a, 52 round grains, R=1, mu=0.25\","
                "\"energy_ratio\":%.3g,\"vibration\":\"%s\",\"window_s\":%.6g,\"sample_s\":%.6g,\"dt_s\":%.6e,"
                "\"threads\":%d,\"bins\":%d,"
                "\"wall_s_all_active\":%.4f,\"wall_s_skipping\":%.4f,\"speedup\":%.3f,"
                "\"wall_s_sampling_all_active\":%.4f,\"wall_s_sampling_skipping\":%.4f,"
                "\"steps_all_active\":%lld,\"steps_skipping\":%lld,"
                "\"element_updates_all_active\":%lld,\"element_updates_skipping\":%lld,"
                "\"wakes\":%d,\"deactivations\":%d,\"deactivation_energy_J_per_m\":%.6e,"
                "\"balance_error_all_active\":%.3e,\"balance_error_skipping\":%.3e,"
                "\"error_velocity_profile\":%.5f,\"error_kinetic_energy\":%.5f,\"error_stress_history\":%.5f,"
                "\"stress_history_grain\":%zu,\"cpu\":\"%s\",\"date\":\"%s\",\"build\":\"%s\"}",
                energy_ratio, vibration == ActivitySettings::Vibration::modal ? "modal" : "drop", window, sample, dt,
                threads, bins, ref.wall_solver, skip.wall_solver,
                skip.wall_solver > 0 ? ref.wall_solver / skip.wall_solver : 0.0, ref.wall_sampling, skip.wall_sampling,
                static_cast<long long>(ref.steps), static_cast<long long>(skip.steps),
                static_cast<long long>(ref.element_updates), static_cast<long long>(skip.element_updates),
                static_cast<int>(skip.wakes), static_cast<int>(skip.deactivations), skip.deactivation, ref.balance,
                skip.balance, e_prof, e_ke, e_vm, worst, cpu_model().c_str(), utc_date().c_str(), build_kind().c_str());
  std::printf("%s\n", json);
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    std::ofstream(std::filesystem::path(out) / "skip_idle.json") << json << "\n";
  }
  return 0;
}

GRANFEM_BENCH("skip-idle", bench_skip_idle,
              "paper 52-grain cell, all-active vs quiescent grains skipped: wall time, speed-up, errors");

}  // namespace
}  // namespace granfem::bench
