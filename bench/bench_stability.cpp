// build/granfem-bench stability: a battery that tries to break the solver
// (the stability stress tests). Every case records whether it stayed
// stable, how it was stopped if not (the guard's message: a StabilityError
// must come before any non-finite value), the energy balance error and the
// largest penetration (absolute and relative to the local element size).
// --out DIR writes DIR/stability.json and DIR/stability.md.
//
//   granfem-bench stability [--long-steps N] [--shapes-only] [--bulk-viscosity lsdyna|off] [--out DIR]
//
// Cases:
//  - step sweep 0.5 ... 1.5 x the stable step: a 64-element steel disk with a
//    smooth non-rigid initial velocity field (all modes excited), undamped;
//  - long undamped run (1e7 steps by default): the energy drift per 1e6 steps;
//  - head-on impacts of two grains at 0.01 ... 100 m/s;
//  - friction up to mu = 1.0 (an oblique impact with spin);
//  - a 100x stiffness contrast between two colliding grains;
//  - a jammed packing (solid fraction 0.8) sheared between walls;
//  - a nearly degenerate element (refused or handled);
//  - every grain shape the scene builder makes, corner on face, corner on
//    corner, edge on edge and corner into a rough wall's asperity, at
//    0.01 ... 10 m/s and mu 0 ... 1 (bench_stability_shapes.cpp).
//
//   --shapes-only runs just the grain-shape cases; --bulk-viscosity lsdyna
//   runs every case with LS-DYNA's default bulk viscosity (files
//   stability_bulk_viscosity.*).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "bench/bench_stability.hpp"
#include "solver/contact/smooth_segment.hpp"
#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

// Outer (vertex) radius of the 64-quad round grain: 16 boundary segments.
Real outer_radius() { return round_outer_radius(kArea, 16); }

// One thread: these models have 64-128 elements, far too few to share.
SolverSettings base_settings() {
  SolverSettings ss;
  ss.threads = 1;
  ss.bulk_viscosity = battery_bulk_viscosity();
  return ss;
}

Model steel() {
  Model m;
  m.materials = {LinearElastic{}};
  return m;
}

Index disk(Model& m, Real cx, Real cy, Real vx, Real vy, Index material = 0, Real omega = 0) {
  const Index b = add_grain(m, mesh_round(kArea, 1), cx, cy, 0.0, ElementKind::quad4_1pt, material, 0, "round");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = vx - omega * (m.nodes.y[i] - cy);
    m.nodes.vy[i] = vy + omega * (m.nodes.x[i] - cx);
  }
  return b;
}

// Steps until t_end or max_steps, catching the guards.
void drive(Outcome& o, Model& m, ExplicitSolver& s, Real t_end, Step max_steps) {
  drive_case(o, m, s, [&] {
    while (s.time() < t_end && s.step_count() < max_steps) s.step();
  });
}

Outcome step_sweep_case(Real factor) {
  Outcome o = outcome("step_sweep", "dt/dt_stable=" + std::to_string(factor));
  Model m = steel();
  const Real R = std::sqrt(kArea / pi);
  disk(m, 0, 0, 0, 0);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) {  // smooth non-rigid field: every mode excited
    m.nodes.vx[i] = 0.05 * std::sin(7 * m.nodes.y[i] / R) + 0.02 * std::cos(13 * m.nodes.x[i] / R);
    m.nodes.vy[i] = 0.05 * std::cos(5 * m.nodes.x[i] / R);
  }
  SolverSettings ss = base_settings();
  ss.allow_step_above_stable = true;
  ss.energy_check_interval = 10;
  {
    Model probe = m;
    ExplicitSolver p(probe, base_settings());
    ss.dt_fixed = factor * p.stable_dt();
  }
  ExplicitSolver s(m, ss);
  drive(o, m, s, 1e30, 20000);
  return o;
}

Outcome long_run_case(Step steps) {
  Outcome o = outcome("long_undamped", "steps=" + std::to_string(steps));
  Model m = steel();
  const Real R = std::sqrt(kArea / pi);
  disk(m, 0, 0, 0, 0);
  for (Index i = 0; i < m.nodes.n_nodes(); ++i) m.nodes.vx[i] = 0.05 * m.nodes.x[i] / R;  // breathing-like mode
  SolverSettings ss = base_settings();
  ss.energy_check_interval = 1000;
  ExplicitSolver s(m, ss);
  const auto t0 = Clock::now();
  std::ostringstream drift;
  drift << "\"drift_per_1e6_steps\":[";
  Real e_prev = 0, worst = 0;
  s.update_energy();
  const Real e0 = s.energy().kinetic + s.energy().internal + s.energy().hourglass;
  e_prev = e0;
  try {
    for (Step k = 1; k * 1000000 <= steps; ++k) {
      while (s.step_count() < k * 1000000) s.step();
      s.update_energy();
      const Real e = s.energy().kinetic + s.energy().internal + s.energy().hourglass;
      const Real d = (e - e_prev) / e0;
      worst = std::max(worst, std::abs(d));
      drift << (k > 1 ? "," : "") << d;
      e_prev = e;
    }
    o.balance_error = s.energy().balance_error();
  } catch (const Error& e) {
    o.stable = false;
    o.stopped_by = e.what();
  }
  drift << "],\"worst_drift_per_1e6_steps\":" << worst;
  o.extra = drift.str();
  o.steps = s.step_count();
  o.wall_s = seconds_since(t0);
  o.non_finite_seen = !state_finite(m);
  return o;
}

Outcome impact_case(Real speed) {
  Outcome o = outcome("head_on_impact", "closing_speed_m_per_s=" + std::to_string(speed));
  Model m = steel();
  // Vertex to vertex: a vertex node meets the other grain's smooth contact
  // surface, which lies `inset` inside its vertex (solver/contact/
  // smooth_segment.hpp), so the clearance is from there (half an inset each).
  const Real R = outer_radius() - 0.5 * regular_polygon_vertex_inset(outer_radius(), 16);
  const Real gap = 1e-4 * R;
  disk(m, -R - gap, 0, speed / 2, 0);
  disk(m, R + gap, 0, -speed / 2, 0);
  SolverSettings ss = base_settings();
  ExplicitSolver s(m, ss, ContactSettings{});
  // Through the contact and well apart again: the Hertz duration scales as
  // v^-1/5, a few 1e-5 s at these sizes; 3e-4 s covers every speed here.
  drive(o, m, s, 3e-4, 10000000);
  Real v0x, v0y, v1x, v1y;
  s.body_mean_velocity(0, v0x, v0y);
  s.body_mean_velocity(1, v1x, v1y);
  o.extra = "\"restitution\":" + std::to_string((v1x - v0x) / speed);
  return o;
}

Outcome friction_case(Real mu) {
  Outcome o = outcome("oblique_impact_friction", "mu=" + std::to_string(mu));
  Model m = steel();
  // Centres offset by R across the line of approach, 1e-4 R clear at the start.
  const Real R = outer_radius();
  const Real dx = std::sqrt(std::pow(2.0001 * R, 2) - R * R);
  disk(m, -dx / 2, -0.5 * R, 0.5, 0, 0, 50.0);
  disk(m, dx / 2, 0.5 * R, -0.5, 0, 0, -50.0);
  ContactSettings c;
  c.friction.push_back({0, 0, {mu, mu, 0}});
  ExplicitSolver s(m, base_settings(), c);
  drive(o, m, s, 3e-4, 10000000);
  return o;
}

Outcome contrast_case() {
  Outcome o = outcome("stiffness_contrast", "E_ratio=100");
  Model m = steel();
  m.materials.push_back(LinearElastic{2.1e9, 0.294, 7850});
  const Real R = outer_radius();
  disk(m, -R * 1.0001, 0, 0.5, 0, 0);
  disk(m, R * 1.0001, 0, -0.5, 0, 1);
  ExplicitSolver s(m, base_settings(), ContactSettings{});
  drive(o, m, s, 3e-4, 10000000);
  return o;
}

Outcome jammed_case() {
  Outcome o = outcome("jammed_packing", "solid_fraction=0.8, grains shaken at sigma=0.5 m/s");
  SceneSpec sc;
  sc.packing.solid_fraction = 0.8;  // the paper's 12 x 1.7 in cell: ~233 grains
  // Smooth walls: a rough wall's asperities leave too little room for 0.8.
  sc.cell.bottom.vx = 0.01778;
  // Shaken: a gaussian velocity per grain, so that the pack's ~0.1 mm gaps
  // close within the run (at rest it would see no contact in 20,000 steps, and
  // its "balance error" would be one of round-off against nothing).
  sc.initial.mode = InitialVelocitySpec::Mode::gaussian;
  sc.initial.sigma = 0.5;
  try {
    SceneReport rep;
    Model m = build_scene(sc, &rep);
    o.extra = "\"grains\":" + std::to_string(rep.particles) +
              ",\"achieved_solid_fraction\":" + std::to_string(rep.solid_fraction);
    ContactSettings c;
    c.friction.push_back({0, 0, {0.5, 0.5, 0}});
    c.friction.push_back({0, 1, {0.5, 0.5, 0}});
    SolverSettings ss = base_settings();
    ss.threads = 2;  // ~15,000 elements: worth two threads
    ExplicitSolver s(m, ss, c);
    drive(o, m, s, 1e30, 20000);
  } catch (const SceneError& e) {
    o.stable = false;
    o.stopped_by = std::string("scene refused: ") + e.what();
  }
  return o;
}

Outcome degenerate_case() {
  Outcome o = outcome("degenerate_element", "one quad of aspect 1e-6");
  Model m = steel();
  GrainMesh g;
  g.x = {0, 1e-3, 1e-3, 0};
  g.y = {0, 0, 1e-9, 1e-9};
  g.conn = {0, 1, 2, 3};
  add_grain(m, g, 0, 0, 0, ElementKind::quad4_1pt, 0, 0, "sliver");
  try {
    ExplicitSolver s(m, base_settings());
    o.extra = "\"dt_s\":" + std::to_string(s.dt());
    drive(o, m, s, 1e30, 1000);
  } catch (const Error& e) {
    o.stable = false;
    o.stopped_by = std::string("refused: ") + e.what();
  }
  return o;
}

std::string json_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += (c == '\n' ? ' ' : c);
  }
  return r;
}

std::string to_json(const Outcome& o) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"case\":\"%s\",\"parameter\":\"%s\",\"stable\":%s,\"non_finite_seen\":%s,\"balance_error\":%.3e,"
                "\"max_penetration_m\":%.3e,\"max_penetration_rel\":%.3e,\"steps\":%lld,\"step_s\":%.6e,"
                "\"wall_s\":%.3f",
                o.name.c_str(), o.parameter.c_str(), o.stable ? "true" : "false", o.non_finite_seen ? "true" : "false",
                o.balance_error, o.max_penetration, o.max_penetration_rel, static_cast<long long>(o.steps), o.dt,
                o.wall_s);
  std::string s = buf;
  s += ",\"stopped_by\":\"" + json_escape(o.stopped_by) + "\"";
  if (!o.extra.empty()) s += "," + o.extra;
  return s + "}";
}

// The grain-shape cases at a glance: how many stayed stable, and which not.
std::string shape_summary(const std::vector<Outcome>& all) {
  int n = 0, stable = 0;
  std::string unstable;
  for (const Outcome& o : all) {
    if (o.name.rfind("shape_", 0) != 0) continue;
    ++n;
    if (o.stable)
      ++stable;
    else
      unstable += "- " + o.name + " (" + o.parameter + ")\n";
  }
  std::string s =
      "\nGrain-shape contact cases (`shape_*`: round, diamond, triangle, rectangle, pentagon, L outline; "
      "default meshes; full product of 4 configurations x v = 0.01, 0.1, 1, 10 m/s x mu = 0, 0.5, 1): " +
      std::to_string(stable) + " of " + std::to_string(n) + " stable.\n";
  if (!unstable.empty()) s += "\nNot stable:\n\n" + unstable;
  return s;
}

int bench_stability(const std::vector<std::string>& args) {
  Step long_steps = 10000000;
  bool shapes_only = false;  // just the grain-shape contact cases (bench_stability_shapes.cpp)
  std::string out;
  for (size_t i = 0; i < args.size(); ++i) {
    auto next = [&]() -> std::string { return i + 1 < args.size() ? args[++i] : ""; };
    if (args[i] == "--long-steps")
      long_steps = std::stoll(next());
    else if (args[i] == "--out")
      out = next();
    else if (args[i] == "--shapes-only")
      shapes_only = true;
    else if (args[i] == "--bulk-viscosity") {
      const std::string v = next();
      if (v != "lsdyna" && v != "off") {
        std::fprintf(stderr, "stability: --bulk-viscosity %s: must be lsdyna or off\n", v.c_str());
        return 2;
      }
      battery_bulk_viscosity() = v == "lsdyna" ? bulk_viscosity_lsdyna : BulkViscosity{};
    } else if (args[i] == "--default-suite") {
    } else {
      std::fprintf(stderr, "stability: unknown option %s\n", args[i].c_str());
      return 2;
    }
  }
  std::vector<Outcome> all;
  if (!shapes_only) {
    for (Real f : {0.5, 0.7, 0.9, 1.0, 1.05, 1.1, 1.2, 1.5}) all.push_back(step_sweep_case(f));
    for (Real v : {0.01, 0.1, 1.0, 10.0, 100.0}) all.push_back(impact_case(v));
    for (Real mu : {0.0, 0.25, 0.5, 0.75, 1.0}) all.push_back(friction_case(mu));
    all.push_back(contrast_case());
    all.push_back(jammed_case());
    all.push_back(degenerate_case());
    all.push_back(long_run_case(long_steps));
  }
  for (Outcome& o : shape_contact_cases()) all.push_back(std::move(o));
  std::string json = "{\"bench\":\"stability\",\"cpu\":\"" + cpu_model() + "\",\"date\":\"" + utc_date() +
                     "\",\"build\":\"" + build_kind() + "\",\"cases\":[\n";
  std::string md =
      "# Stability stress tests\n\nCPU: " + cpu_model() + "  \nDate: " + utc_date() +
      "  \nCommand: `build/granfem-bench stability" + std::string(shapes_only ? " --shapes-only" : "") +
      (battery_bulk_viscosity().on() ? " --bulk-viscosity lsdyna" : "") +
      " --out bench/results`\n\n"
      "| case | parameter | stable | non-finite seen | balance error | max penetration / element | dt [s] | stopped by "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < all.size(); ++k) {
    const std::string line = to_json(all[k]);
    std::printf("%s\n", line.c_str());
    json += (k ? ",\n" : "") + line;
    char row[1024];
    std::snprintf(row, sizeof row, "| %s | %s | %s | %s | %.2e | %.2e | %.4e | %s |\n", all[k].name.c_str(),
                  all[k].parameter.c_str(), all[k].stable ? "yes" : "no", all[k].non_finite_seen ? "YES" : "no",
                  all[k].balance_error, all[k].max_penetration_rel, all[k].dt,
                  all[k].stopped_by.substr(0, 160).c_str());
    md += row;
  }
  json += "\n]}\n";
  md += shape_summary(all);
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    // With bulk viscosity the battery's own files stay: *_bulk_viscosity.
    const std::string base = battery_bulk_viscosity().on() ? "stability_bulk_viscosity" : "stability";
    std::ofstream(std::filesystem::path(out) / (base + ".json")) << json;
    std::ofstream(std::filesystem::path(out) / (base + ".md")) << md;
  }
  return 0;
}

GRANFEM_BENCH(
    "stability", bench_stability,
    "stress tests: step sweep, long undamped drift, impacts 0.01-100 m/s, mu to 1, contrast, jammed, degenerate");

}  // namespace
}  // namespace granfem::bench
