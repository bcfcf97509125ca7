// build/granfem-bench contact-scaling: the contact phase's cost per step
// against grain count at a fixed solid fraction, and the 52-grain shear
// cell's split of one step between elements, contact and integration.
//
// Scaling scene: N paper grains (0.07 in^2, 64 quads) on a hexagonal lattice
// at solid fraction 0.85 in an x-periodic box of aspect ~1 (neighbours 0.25 mm
// apart, inside the 0.37 mm skin, so every grain has ~6 candidate
// neighbours), the whole pack translated back and forth (amplitude 0.6 skin,
// period 40 steps: two rebuilds per period) so the broad phase is rebuilt at a steady cadence while
// the narrow phase sees the same neighbourhoods. Only ContactSystem::add_forces
// is timed. Figures: ns per step (wall and process CPU), per grain-step, per
// candidate, rebuilds, the fitted exponent of time against N (least squares
// on log-log of the CPU time per step, which a shared machine's waiting does
// not inflate; target <= 1.15).
//
// Shear cell: build_scene with the paper's cell (52 grains, rough bottom wall
// at U = 0.7 in/s, 16 grains launched at U); the solver run with and without
// contact, and the central-difference node update alone; elements = (without
// contact) - (node update), contact = (with) - (without).
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/contact/contact_system.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string machine_json(int threads) {
  std::ostringstream s;
  s << "\"threads\":" << threads << ",\"cpu\":\"" << cpu_model() << "\",\"date\":\"" << utc_date() << "\",\"build\":\""
    << build_kind() << "\"";
  return s.str();
}

constexpr Real grain_area = 4.516e-5;  // [m^2]

struct ScalingResult {
  int grains = 0;
  Index boundary_segments = 0, candidates = 0, active_contacts = 0, rebuilds = 0;
  int steps = 0;
  double ns_per_step = 0, ns_per_grain_step = 0, ns_per_candidate = 0, rebuild_ms = 0, cpu_ns_per_step = 0;
  std::string json;
};

ScalingResult scaling_case(int n_grains, int threads) {
  const Real solid_fraction = 0.85;
  const Real r_eq = std::sqrt(grain_area / pi);
  const Real pitch = r_eq * std::sqrt(2 * pi / (std::sqrt(3.0) * solid_fraction));  // hex lattice at phi
  const int per_row = std::max(2, static_cast<int>(std::round(std::sqrt(n_grains * std::sqrt(3.0) / 2))));
  const int rows = (n_grains + per_row - 1) / per_row;
  Model m;
  m.materials = {LinearElastic{}};
  m.periodic_x = true;
  m.x_min = 0;
  m.x_max = per_row * pitch;
  const GrainMesh mesh = mesh_round(grain_area, 1);
  int placed = 0;
  for (int r = 0; r < rows && placed < n_grains; ++r)
    for (int c = 0; c < per_row && placed < n_grains; ++c, ++placed)
      add_grain(m, mesh, (c + 0.5 + 0.5 * (r % 2)) * pitch, r_eq + r * pitch * std::sqrt(3.0) / 2, 0.0,
                ElementKind::quad4_1pt, 0, 0, "round");
  m.nodes.mass.assign(m.nodes.n_nodes(), 7850.0 * grain_area / 81);  // equal shares: timing only
  std::vector<Real> x_ref = m.nodes.x, y_ref = m.nodes.y;

  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.3, 0.3, 0}});
  omp_set_num_threads(threads);
  ContactSystem contact(m, cs);
  const Real skin = contact.skin();
  const Real dt = 1e-7;
  auto place = [&](int step) {  // whole-pack oscillation along x (no relative motion)
    const Real dx = 0.6 * skin * std::sin(2 * pi * step / 40.0);
    for (Index i = 0; i < m.nodes.n_nodes(); ++i) {
      m.nodes.x[i] = x_ref[i] + dx;
      m.nodes.vx[i] = 0.6 * skin * 2 * pi / (40 * dt) * std::cos(2 * pi * step / 40.0);
    }
  };
  Real e = 0, f = 0, d = 0, w = 0;
  // The first call builds; time it alone as one rebuild plus one step.
  place(0);
  std::fill(m.nodes.fx.begin(), m.nodes.fx.end(), 0.0);
  std::fill(m.nodes.fy.begin(), m.nodes.fy.end(), 0.0);
  auto t_first = Clock::now();
  contact.add_forces(m, dt, e, f, d, w);
  const double first = seconds_since(t_first);

  // Warm-up, untimed: one oscillation period (40 steps, two rebuilds), so the
  // swapped candidate buffers have been allocated and touched. Without it the
  // 20,000-grain case (40 timed steps) paid first-touch page faults of ~10 MB
  // of new buffers inside the timed steps: kernel time ~20 % of the run (perf),
  // a one-time cost that a 5e7-step run never sees again.
  for (int k = 1; k <= 40; ++k) {
    place(-k);
    contact.add_forces(m, dt, e, f, d, w);
  }
  // Steps: enough for ~0.5 s of contact work, at least 40 (one oscillation).
  ScalingResult r;
  r.grains = n_grains;
  double timed = 0, cpu = 0;
  int steps = 0;
  const Index rebuilds0 = contact.stats().broad_phase_rebuilds;
  while (steps < 40 || (timed < 0.5 && steps < 4000)) {
    ++steps;
    place(steps);
    std::fill(m.nodes.fx.begin(), m.nodes.fx.end(), 0.0);
    std::fill(m.nodes.fy.begin(), m.nodes.fy.end(), 0.0);
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    contact.add_forces(m, dt, e, f, d, w);
    timed += seconds_since(t0);
    cpu += cpu_seconds() - c0;
  }
  const ContactStats& st = contact.stats();
  r.steps = steps;
  r.rebuilds = st.broad_phase_rebuilds - rebuilds0;
  r.boundary_segments = contact.n_boundary_segments();
  r.candidates = st.candidate_pairs;
  r.active_contacts = st.active_contacts;
  r.ns_per_step = 1e9 * timed / steps;
  r.cpu_ns_per_step = 1e9 * cpu / steps;
  r.ns_per_grain_step = r.cpu_ns_per_step / n_grains;
  r.ns_per_candidate = r.candidates > 0 ? r.cpu_ns_per_step / r.candidates : 0;
  // A rebuild's cost: the first call minus a mean step (both include one narrow phase).
  r.rebuild_ms = 1e3 * std::max(0.0, first - timed / steps);
  std::ostringstream j;
  j << "{\"bench\":\"contact-scaling\",\"grains\":" << n_grains << ",\"solid_fraction\":" << solid_fraction
    << ",\"elements\":" << m.n_elements() << ",\"boundary_segments\":" << r.boundary_segments
    << ",\"candidate_pairs\":" << r.candidates << ",\"active_contacts\":" << r.active_contacts << ",\"steps\":" << steps
    << ",\"broad_phase_rebuilds\":" << r.rebuilds << ",\"skin_m\":" << skin
    << ",\"contact_ns_per_step\":" << r.ns_per_step << ",\"contact_cpu_ns_per_step\":" << r.cpu_ns_per_step
    << ",\"cpu_ns_per_grain_step\":" << r.ns_per_grain_step << ",\"cpu_ns_per_candidate\":" << r.ns_per_candidate
    << ",\"rebuild_ms\":" << r.rebuild_ms << "," << machine_json(threads) << "}";
  r.json = j.str();
  return r;
}

// Least-squares slope of log(t) against log(n).
double fitted_exponent(const std::vector<ScalingResult>& rs) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(rs.size());
  for (const auto& r : rs) {
    const double x = std::log(r.grains), y = std::log(r.cpu_ns_per_step);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The 52-grain shear cell: split of one step.
std::string shear_cell_split(int threads, int steps, std::string& md) {
  SceneSpec spec;
  spec.packing.count = 52;
  spec.cell.bottom.vx = 0.01778;
  spec.cell.bottom.roughness = 0.5;
  spec.initial.mode = InitialVelocitySpec::Mode::k_grains;
  spec.initial.count = 16;
  spec.initial.vx = 0.01778;
  const Model base = build_scene(spec);
  SolverSettings ss;
  ss.threads = threads;
  ss.energy_alarm = 0;  // timing only
  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.3, 0.3, 0}});
  cs.friction.push_back({0, 1, {0.3, 0.3, 0}});
  omp_set_num_threads(threads);

  Model with_model = base;
  ExplicitSolver with(with_model, ss, cs);
  auto t0 = Clock::now();
  for (int n = 0; n < steps; ++n) with.step();
  const double t_with = seconds_since(t0) / steps;

  Model without_model = base;
  ExplicitSolver without(without_model, ss);
  t0 = Clock::now();
  for (int n = 0; n < steps; ++n) without.step();
  const double t_without = seconds_since(t0) / steps;

  // The central-difference node update alone (the integration phase).
  Nodes nd = without_model.nodes;
  const Real dt = without.dt();
  const Real c_old = 1.0, c_force = dt;
  t0 = Clock::now();
  for (int n = 0; n < steps; ++n) {
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      nd.vx[i] = c_old * nd.vx[i] + c_force * nd.fx[i] / nd.mass[i];
      nd.vy[i] = c_old * nd.vy[i] + c_force * nd.fy[i] / nd.mass[i];
      nd.x[i] += dt * nd.vx[i];
      nd.y[i] += dt * nd.vy[i];
    }
    std::atomic_signal_fence(std::memory_order_seq_cst);  // keep the loop (fmt perf-sanity)
  }
  const double t_integration = seconds_since(t0) / steps;
  // Contact alone on the final state (no motion: no rebuild), as a check of
  // the difference, which a shared machine makes noisy.
  Model probe = with_model;
  ContactSystem alone(probe, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  alone.add_forces(probe, dt, e, f, d, w);  // builds
  t0 = Clock::now();
  for (int n = 0; n < steps; ++n) {
    std::fill(probe.nodes.fx.begin(), probe.nodes.fx.end(), 0.0);
    std::fill(probe.nodes.fy.begin(), probe.nodes.fy.end(), 0.0);
    alone.add_forces(probe, dt, e, f, d, w);
  }
  const double t_contact_alone = seconds_since(t0) / steps;
  const double t_contact = std::max(0.0, t_with - t_without);
  const double t_elements = std::max(0.0, t_without - t_integration);
  const ContactStats& st = with.contact()->stats();
  std::ostringstream j;
  j << "{\"bench\":\"contact-shear-cell-split\",\"grains\":52,\"elements\":" << base.n_elements()
    << ",\"steps\":" << steps << ",\"dt_s\":" << with.dt() << ",\"stable_dt_with_contact_s\":" << with.stable_dt()
    << ",\"stable_dt_without_contact_s\":" << without.stable_dt() << ",\"step_ns\":" << 1e9 * t_with
    << ",\"elements_ns\":" << 1e9 * t_elements << ",\"contact_ns\":" << 1e9 * t_contact
    << ",\"integration_ns\":" << 1e9 * t_integration << ",\"contact_alone_ns\":" << 1e9 * t_contact_alone
    << ",\"contact_fraction\":" << t_contact / t_with << ",\"candidate_pairs\":" << st.candidate_pairs
    << ",\"active_pairs\":" << st.active_pairs << ",\"broad_phase_rebuilds\":" << st.broad_phase_rebuilds
    << ",\"max_penetration_m\":" << st.max_penetration << ",\"max_penetration_rel\":" << st.max_penetration_rel << ","
    << machine_json(threads) << "}";
  char row[256];
  std::snprintf(row, sizeof row,
                "\n52-grain shear cell (%d elements), %d steps, %d thread(s): one step %.1f us = elements %.1f + "
                "contact %.1f + integration %.1f us (contact %.0f %%; contact alone %.1f us); stable step with/without "
                "contact %.4e / %.4e s\n",
                base.n_elements(), steps, threads, 1e6 * t_with, 1e6 * t_elements, 1e6 * t_contact, 1e6 * t_integration,
                100 * t_contact / t_with, 1e6 * t_contact_alone, with.stable_dt(), without.stable_dt());
  md += row;
  return j.str();
}

int contact_scaling_main(const std::vector<std::string>& args) {
  bool suite = false;
  std::string out;
  std::vector<int> sizes = {50, 500, 5000, 20000};
  int threads = 1, cell_steps = 2000;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::runtime_error(a + " needs a value");
        return args[++i];
      };
      if (a == "--default-suite")
        suite = true;
      else if (a == "--out")
        out = next();
      else if (a == "--threads")
        threads = std::stoi(next());
      else if (a == "--grains")
        sizes = {std::stoi(next())};
      else if (a == "--cell-steps")
        cell_steps = std::stoi(next());
      else
        throw std::runtime_error("unknown option " + a + " (--grains N, --threads T, --cell-steps S, --out DIR)");
    }
    (void)suite;  // the default suite is the default configuration
    std::vector<ScalingResult> rs;
    for (int n : sizes) {
      rs.push_back(scaling_case(n, threads));
      std::printf("%s\n", rs.back().json.c_str());
      std::fflush(stdout);
    }
    std::ostringstream summary;
    const double exponent = rs.size() > 1 ? fitted_exponent(rs) : 0;
    summary << "{\"bench\":\"contact-scaling-summary\",\"exponent\":" << exponent << ",\"target_exponent\":1.15"
            << ",\"grains\":[";
    for (std::size_t i = 0; i < rs.size(); ++i) summary << (i ? "," : "") << rs[i].grains;
    summary << "],\"contact_cpu_ns_per_step\":[";
    for (std::size_t i = 0; i < rs.size(); ++i) summary << (i ? "," : "") << rs[i].cpu_ns_per_step;
    summary << "],\"contact_ns_per_step\":[";
    for (std::size_t i = 0; i < rs.size(); ++i) summary << (i ? "," : "") << rs[i].ns_per_step;
    summary << "],\"broad_phase_rebuilds\":[";
    for (std::size_t i = 0; i < rs.size(); ++i) summary << (i ? "," : "") << rs[i].rebuilds;
    summary << "]," << machine_json(threads) << "}";
    std::printf("%s\n", summary.str().c_str());
    std::string md = "# Contact benchmark\n\nCPU: " + cpu_model() + "  \nDate: " + utc_date() +
                     "  \nBuild: " + build_kind() +
                     "  \nCommand: `build/granfem-bench contact-scaling --default-suite`\n\n" +
                     "| grains | boundary segments | candidates | active contacts | steps | rebuilds | wall ns/step | "
                     "CPU ns/step | ns/grain-step (CPU) | ns/candidate (CPU) | rebuild ms "
                     "|\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rs) {
      char row[256];
      std::snprintf(row, sizeof row, "| %d | %d | %d | %d | %d | %d | %.0f | %.0f | %.1f | %.1f | %.2f |\n", r.grains,
                    r.boundary_segments, r.candidates, r.active_contacts, r.steps, r.rebuilds, r.ns_per_step,
                    r.cpu_ns_per_step, r.cpu_ns_per_step / r.grains,
                    r.candidates > 0 ? r.cpu_ns_per_step / r.candidates : 0.0, r.rebuild_ms);
      md += row;
    }
    char ex[128];
    std::snprintf(ex, sizeof ex, "\nFitted exponent of contact time against grain count: %.3f (target <= 1.15)\n",
                  exponent);
    md += ex;
    const std::string cell = shear_cell_split(threads, cell_steps, md);
    std::printf("%s\n", cell.c_str());
    std::printf("Performance: contact exponent %.3f, %.1f ns/grain-step at %d grains\n", exponent,
                rs.back().ns_per_grain_step, rs.back().grains);
    if (!out.empty()) {
      std::ofstream j(out + "/contact.json");
      j << "[\n";
      for (const auto& r : rs) j << "  " << r.json << ",\n";
      j << "  " << summary.str() << ",\n  " << cell << "\n]\n";
      std::ofstream mdf(out + "/contact.md");
      mdf << md;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "contact-scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("contact-scaling", contact_scaling_main,
              "contact phase time per step vs grain count (50..20,000), fitted exponent, rebuilds; "
              "52-grain shear cell step split (--grains N --threads T --out DIR)");

}  // namespace granfem::bench
