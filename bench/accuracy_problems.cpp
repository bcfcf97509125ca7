// The accuracy benchmark's problems (see accuracy_problems.hpp and
// bench_accuracy.cpp's header for what each measures against what).
#include "bench/accuracy_problems.hpp"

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
#include "tests/support/hertz_segment.hpp"

namespace granfem::bench::accuracy {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// ---- numerical choices ----------------------------------------------------

const char* mass_name(MassScalingKind k) {
  switch (k) {
    case MassScalingKind::none:
      return "none";
    case MassScalingKind::uniform:
      return "uniform";
    case MassScalingKind::selective:
      return "selective";
  }
  return "?";
}
int elements_per_grain(int refine) { return refine == 0 ? 12 : 64 * refine * refine; }

std::string mass_text(const Choice& c) {
  if (c.mass == MassScalingKind::none) return "none";
  char b[32];
  std::snprintf(b, sizeof b, "%s %gx", mass_name(c.mass), c.mass_factor);
  return b;
}

// The 12-quad disk: a 2 x 2 central square and one ring of 8 quads to an
// 8-gon of the grain's area (the coarsest sensible round grain, "~16").
GrainMesh coarse_disk(Real area) {
  const Real R = round_outer_radius(area, 8);
  GrainMesh m;
  const Real s = 0.45 * R;  // half side of the central square
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      m.x.push_back(i * s);
      m.y.push_back(j * s);
    }
  // Square boundary nodes counter-clockwise from (s, 0), and the 8-gon's.
  const int ring[8] = {5, 8, 7, 6, 3, 0, 1, 2};
  for (int k = 0; k < 8; ++k) {
    m.x.push_back(R * std::cos(k * pi / 4));
    m.y.push_back(R * std::sin(k * pi / 4));
  }
  const Index sq[4][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}, {4, 5, 8, 7}};
  for (const auto& q : sq) m.conn.insert(m.conn.end(), {q[0], q[1], q[2], q[3]});
  for (int k = 0; k < 8; ++k) {
    const int k1 = (k + 1) % 8;
    m.conn.insert(m.conn.end(), {ring[k], 9 + k, 9 + k1, ring[k1]});
  }
  // Area exactly the grain's: scale (the square's corners make it slightly off).
  const Real f = std::sqrt(area / mesh_area(m));
  for (auto& v : m.x) v *= f;
  for (auto& v : m.y) v *= f;
  return m;
}

GrainMesh grain_mesh(const Choice& c) {
  GrainMesh m = c.refine == 0 ? coarse_disk(kArea) : mesh_round(kArea, c.refine);
  if (c.kind == ElementKind::tri3) m = quads_to_triangles(m);
  return m;
}

Index add_disk(Model& m, const Choice& c, Real cx, Real cy, Real vx, Real vy, Real angle = 0) {
  const Index b = add_grain(m, grain_mesh(c), cx, cy, angle, c.kind, 0, 0, "round");
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
  return b;
}

SolverSettings solver_settings(const Choice& c) {
  SolverSettings s;
  s.dt_safety = c.safety;
  s.threads = 1;  // one quiet core: the figures compare choices, not threads
  if (c.bulk) s.bulk_viscosity = bulk_viscosity_lsdyna;
  return s;
}

ContactSettings contact_settings(const Choice& c, Real mu = 0) {
  ContactSettings cs;
  cs.penalty_scale = c.penalty;
  if (mu > 0) {
    cs.friction.push_back({0, 0, {mu, mu, 0}});
    cs.friction.push_back({0, 1, {mu, mu, 0}});
  }
  return cs;
}

// The solver for a model with the choice's mass scaling: the target step is
// mass_factor x the step the same model has without scaling (a probe on a copy).
std::unique_ptr<ExplicitSolver> make_solver(Model& m, const Choice& c, SolverSettings ss,
                                            const std::optional<ContactSettings>& cs) {
  if (c.mass != MassScalingKind::none) {
    Model probe_model = m;
    ExplicitSolver probe(probe_model, ss, cs);
    ss.mass_scaling.kind = c.mass;
    ss.mass_scaling.dt_target = c.mass_factor * probe.dt();
  }
  return std::make_unique<ExplicitSolver>(m, ss, cs);
}

// ---- one measurement ---------------------------------------------------------

// What every problem records of its run: wall and CPU time since (w0, c0),
// steps, the step, the added mass and the elements.
void record_run(Result& r, const ExplicitSolver& s, const Model& m, Clock::time_point w0, double c0) {
  r.wall_s = seconds_since(w0);
  r.cpu_s = cpu_seconds() - c0;
  r.steps = s.step_count();
  r.dt = s.dt();
  r.added_mass = s.added_mass_fraction();
  r.elements = m.n_elements();
}

Real body_mass(const Model& m, Index b) {
  Real s = 0;
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) s += m.nodes.mass[i];
  return s;
}

// Two grains: body 0 at (-R - gap/2, 0) moving (vn, vt), body 1 at rest.
// Returns the contact duration [s]; [out] body 1's impulse (jx, jy) [N s/m].
Result impact(const Choice& c, const std::string& problem, Real vt, Real mu, Real& t_fe, Real& jn, Real& jt,
              Real& restitution) {
  Real nx = 1, ny = 0;  // line of centres, body 0 to body 1
  Result r;
  r.problem = problem;
  r.c = c;
  const Real R = round_outer_radius(kArea, c.refine == 0 ? 8 : 16 * c.refine);
  const Real v_close = 2 * kU, gap = 2e-7;
  Model m;
  m.materials = {LinearElastic{}};
  // Head-on: along x, vertex on vertex (as test_impact.cpp). Oblique: the line
  // of centres at theta = 65 deg to the motion (x), bounding circles 1e-4 R
  // apart (as bench_stability's friction case); normal closing speed v_close.
  const Real theta = vt != 0 ? 65.0 * pi / 180 : 0;
  nx = std::cos(theta);
  ny = std::sin(theta);
  if (vt != 0) {
    const Real d = 2 * R * (1 + 1e-4);
    add_disk(m, c, -d * nx, -d * ny, v_close / nx, 0);
    add_disk(m, c, 0, 0, 0, 0);
  } else {
    add_disk(m, c, -R - gap / 2, 0, v_close, 0);
    add_disk(m, c, R + gap / 2, 0, 0, 0);
  }
  SolverSettings ss = solver_settings(c);
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds();
  ContactSettings cs = contact_settings(c, mu);
  cs.record_pair_forces = true;  // the contact's own normal and tangential parts
  auto s = make_solver(m, c, ss, cs);
  const Real m1 = body_mass(m, 1);
  Step first = -1, last = -1;
  Real in = 0, it = 0;  // time integrals of the pair's normal and tangential force [N s/m]
  for (Step n = 0; n < 2000000; ++n) {
    s->step();
    for (const PairResultant& p : s->contact()->pair_resultants()) {
      in += p.fn * s->dt();
      it += p.ft * s->dt();
    }
    const bool touching = s->contact()->stats().active_contacts > 0;
    if (touching) {
      if (first < 0) first = n;
      last = n;
    }
    if (first >= 0 && !touching && n - last > (last - first) + 100) break;
    if (first < 0 && n > 200000) break;
  }
  record_run(r, *s, m, w0, c0);
  if (first < 0 || last - first < 3) {
    r.ok = false;
    r.failure = "contact not resolved";
    return r;
  }
  t_fe = (last - first + 1) * s->dt();
  Real v0x, v0y, v1x, v1y;
  s->body_mean_velocity(0, v0x, v0y);
  s->body_mean_velocity(1, v1x, v1y);
  jn = m1 * (v1x * nx + v1y * ny);  // body 1 started at rest: along the line of centres
  jt = m1 * std::abs(-v1x * ny + v1y * nx);
  r.figures = {{"contact_jn", in}, {"contact_jt", it}};
  restitution = ((v1x - v0x) * nx + (v1y - v0y) * ny) / v_close;
  return r;
}

Result impact_head_on(const Choice& c) {
  Real t_fe = 0, jn = 0, jt = 0, e = 0;
  Result r = impact(c, "impact_head_on", 0, 0, t_fe, jn, jt, e);
  if (!r.ok) return r;
  const Real R = round_outer_radius(kArea, 16);
  const Real m_disk = kArea * 7850.0;
  const hertz::Cylinders hz{R, 210e9, 0.294};
  const Real t_h = hz.contact_duration(m_disk / 2, 2 * kU);
  // Error: the contact duration against Johnson's, or the energy the grains
  // lost to vibration (1 - e; elastic disks: e -> ~0.996 at 1024 elements),
  // whichever is larger.
  r.error = std::max(std::abs(t_fe / t_h - 1), std::abs(1 - e));
  r.figures = {
      {"t_contact_s", t_fe}, {"t_johnson_s", t_h}, {"duration_error", std::abs(t_fe / t_h - 1)}, {"restitution", e}};
  return r;
}

Result impact_oblique(const Choice& c) {
  Real t_fe = 0, jn = 0, jt = 0, e = 0;
  const Real mu = 0.25;
  Result r = impact(c, "impact_oblique", 1, mu, t_fe, jn, jt, e);
  if (!r.ok) return r;
  // The contact's own impulses (sum over the pair of |f_n| dt and |f_t| dt):
  // sliding throughout (tan 65 deg = 2.1 > 3 mu (1 + e) = 1.5 for disks), so
  // J_t = mu J_n; Coulomb's cap J_t <= mu J_n is violated above 1.
  const Real in = r.figures[0].second, it = r.figures[1].second;
  const Real ratio = it / (mu * in);
  // Error: what the bodies received, along the line of centres (the round
  // grain's answer; the faceted outline tilts the contact normal by up to
  // pi / n_boundary), and the normal dynamics as for the head-on impact
  // (sliding friction leaves them unchanged for disks): the largest of
  // |J_t / (mu J_n) - 1|, |t_contact / t_Johnson - 1| and |1 - e|.
  const Real t_h =
      hertz::Cylinders{round_outer_radius(kArea, 16), 210e9, 0.294}.contact_duration(kArea * 7850.0 / 2, 2 * kU);
  r.error = std::max({std::abs(jt / (mu * jn) - 1), std::abs(t_fe / t_h - 1), std::abs(1 - e)});
  r.figures = {{"jt_over_mu_jn", ratio},
               {"coulomb_violated", ratio > 1 + 1e-6 ? 1.0 : 0.0},
               {"jt_over_mu_jn_centre_line", jt / (mu * jn)},
               {"t_contact_s", t_fe},
               {"restitution", e}};
  return r;
}

// ---- Hertz: refined cylinder segment on a rigid flat (test_hertz.cpp) --------

Real hertz_axis_von_mises_max(Real nu) {  // per p0 (Johnson eq. 4.49), depths 1e-4 a ... 3 a
  Real depth = 0;
  return hertz::axis_von_mises_max(nu, 1e-4, 30000, depth);
}

Result hertz(const Choice& c, int h_div) {
  Result r;
  r.problem = "hertz";
  r.c = c;
  r.resolution = "h = a/" + std::to_string(h_div);
  const Real R = 0.01, nu = 0.3, a_design = 0.02 * R, h = a_design / h_div;
  hertz::Segment seg =
      hertz::cylinder_segment(R, nu, a_design, h, c.kind == ElementKind::tri3 ? ElementKind::quad4_1pt : c.kind);
  Model& m = seg.model;
  const Index nx = seg.nx;
  const Real travel = 1.3e-5, t_ramp = 3e-6, t_hold = 3e-6;
  SolverSettings ss = solver_settings(c);
  ss.damping_alpha = 3e6;
  ss.energy_alarm = 0;
  ContactSettings cs = contact_settings(c);
  cs.damping_ratio = 0.3;
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds();
  auto s = make_solver(m, c, ss, cs);
  const Step n_ramp = static_cast<Step>(t_ramp / s->dt()), n_hold = static_cast<Step>(t_hold / s->dt());
  m.walls[0].vy = travel / (n_ramp * s->dt());
  for (Step n = 0; n < n_ramp; ++n) s->step();
  m.walls[0].vy = 0;
  for (Step n = 0; n < n_hold; ++n) s->step();
  Model probe = m;
  std::fill(probe.nodes.fx.begin(), probe.nodes.fx.end(), 0.0);
  std::fill(probe.nodes.fy.begin(), probe.nodes.fy.end(), 0.0);
  ContactSettings cs_probe = cs;
  cs_probe.damping_ratio = 0;
  ContactSystem probe_contact(probe, cs_probe);
  Real e0 = 0, e1 = 0, e2 = 0, e3 = 0;
  probe_contact.add_forces(probe, s->dt(), e0, e1, e2, e3);
  Real f_sum = 0, fx2 = 0;
  for (Index i = 0; i < nx; ++i) {
    f_sum += probe.nodes.fy[i];
    fx2 += probe.nodes.fy[i] * probe.nodes.x[i] * probe.nodes.x[i];
  }
  const Index centre = nx / 2;
  const Real estar = 210e9 / (1 - nu * nu);
  const Real a_h = std::sqrt(4 * f_sum * R / (pi * estar)), p0_h = 2 * f_sum / (pi * a_h);
  const Real a_fe = 2 * std::sqrt(fx2 / f_sum);
  const Real p0_fe = probe.nodes.fy[centre] / (0.5 * (m.nodes.x0[centre + 1] - m.nodes.x0[centre - 1]));
  std::vector<Real> vm;
  s->von_mises(vm);
  const Real vm_fe = *std::max_element(vm.begin(), vm.end());
  const Real vm_h = hertz_axis_von_mises_max(nu) * p0_h;
  record_run(r, *s, m, w0, c0);
  const Real ea = std::abs(a_fe / a_h - 1), ep = std::abs(p0_fe / p0_h - 1), ev = std::abs(vm_fe / vm_h - 1);
  r.error = std::max({ea, ep, ev});
  r.figures = {{"half_width_error", ea},
               {"peak_pressure_error", ep},
               {"von_mises_error", ev},
               {"a_over_h", a_h / h},
               {"force_N_per_m", f_sum}};
  return r;
}

// ---- the paper's situation: a coarse grain under a contact -------------------
// A grain squeezed between two rigid flats (bottom at rest, top lowered by
// `travel`, then held; mass-proportional damping to equilibrium). Figure: the
// largest element-average von Mises over Hertz's 0.557 p0 for the measured
// load, p0 = sqrt(F E* / (pi R)) (Johnson eq. 4.45, cylinder on a flat).
Result grain_contact_stress(const Choice& c) {
  Result r;
  r.problem = "grain_contact_stress";
  r.c = c;
  r.on_front_plot = false;
  const Real R = round_outer_radius(kArea, c.refine == 0 ? 8 : 16 * c.refine);
  Model m;
  m.materials = {LinearElastic{}};
  add_disk(m, c, 0, R, 0, 0);
  RigidWall bottom;
  bottom.name = "bottom";
  m.walls.push_back(bottom);
  RigidWall top;
  top.name = "top";
  top.py = 2 * R;
  top.ny = -1;
  m.walls.push_back(top);
  SolverSettings ss = solver_settings(c);
  ss.damping_alpha = 1.5e6;  // ~0.5 critical for the grain's first mode (c / R ~ 1.6e6 1/s)
  ss.energy_alarm = 0;
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds();
  auto s = make_solver(m, c, ss, contact_settings(c));
  const Real travel = 2e-6;  // [m]: strain ~ 3e-4
  const Real t_ramp = 2e-5, t_hold = 2e-5;
  const Step n_ramp = static_cast<Step>(t_ramp / s->dt()), n_hold = static_cast<Step>(t_hold / s->dt());
  m.walls[1].vy = -travel / (n_ramp * s->dt());
  for (Step n = 0; n < n_ramp; ++n) s->step();
  m.walls[1].vy = 0;
  for (Step n = 0; n < n_hold; ++n) s->step();
  Model probe = m;
  std::fill(probe.nodes.fx.begin(), probe.nodes.fx.end(), 0.0);
  std::fill(probe.nodes.fy.begin(), probe.nodes.fy.end(), 0.0);
  ContactSystem pc(probe, contact_settings(c));
  Real e0 = 0, e1 = 0, e2 = 0, e3 = 0;
  pc.add_forces(probe, s->dt(), e0, e1, e2, e3);
  Real f = 0;
  for (Index i = 0; i < probe.nodes.n_nodes(); ++i)
    if (probe.nodes.y[i] < R) f += probe.nodes.fy[i];
  std::vector<Real> vm;
  s->von_mises(vm);
  const Real vm_fe = *std::max_element(vm.begin(), vm.end());
  const Real estar = 210e9 / (1 - 0.294 * 0.294);
  const Real p0 = std::sqrt(f * estar / (pi * R));
  const Real vm_h = hertz_axis_von_mises_max(0.294) * p0;
  record_run(r, *s, m, w0, c0);
  r.error = std::abs(vm_fe / vm_h - 1);
  r.figures = {{"vm_max_over_hertz", vm_fe / vm_h},
               {"force_N_per_m", f},
               {"hertz_half_width_over_element",
                std::sqrt(4 * f * R / (pi * estar)) / (R / (c.refine == 0 ? 2 : 8 * c.refine))}};
  return r;
}

// ---- strip wave (test_dilatational_wave.cpp) -----------------------------------
Result wave(const Choice& c, Index nx) {
  Result r;
  r.problem = "wave";
  r.c = c;
  r.resolution = std::to_string(nx) + " x 2";
  Model model;
  model.materials = {LinearElastic{}};
  RectangleMeshSpec spec;
  spec.lx = 0.1;
  spec.ly = 0.1 / nx * 2;
  spec.nx = nx;
  spec.ny = 2;
  spec.kind = c.kind;
  add_rectangle_body(model, spec);
  const Real v0 = 1.0;
  for (Index j = 0; j <= spec.ny; ++j)
    for (Index i = 0; i <= spec.nx; ++i) {
      PrescribedVelocity p;
      p.node = j * (spec.nx + 1) + i;
      p.fix_y = true;
      if (i == 0) {
        p.fix_x = true;
        p.vx = v0;
      }
      model.prescribed.push_back(p);
    }
  SolverSettings ss = solver_settings(c);
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds();
  auto s = make_solver(model, c, ss, std::nullopt);
  const Real cw = dilatational_wave_speed(LinearElastic{}, PlaneMode::plane_strain);
  const Real t_expected = spec.lx / cw;
  const Index probe = spec.nx;
  Real v_prev = 0, t_prev = 0, t_arrival = -1;
  while (s->time() < 4 * t_expected) {  // uniform mass scaling f slows the front by sqrt(f)
    s->step();
    const Real v = model.nodes.vx[probe];
    const Real t = s->time() - 0.5 * s->dt();
    if (v >= v0) {
      t_arrival = t_prev + (t - t_prev) * (v0 - v_prev) / (v - v_prev);
      break;
    }
    v_prev = v;
    t_prev = t;
  }
  record_run(r, *s, model, w0, c0);
  if (t_arrival < 0) {
    r.ok = false;
    r.failure = "front never arrived";
    return r;
  }
  r.error = std::abs(t_arrival / t_expected - 1);
  r.figures = {{"t_arrival_s", t_arrival}, {"t_expected_s", t_expected}};
  return r;
}

// ---- the 52-grain shear cell ---------------------------------------------------

// The cell built once at 64 quads per grain, then every grain re-meshed in
// place with the choice's mesh and element (same centres and velocities): the
// packing and the choice of moving grains draw from the seed in ways that
// depend on the mesh, and the runs must start from the same state.
Model shear_cell_model(const Choice& c) {
  const Model base = build_scene(paper_cell_scene(kCellSpeed), nullptr);
  Model m = base;
  m.nodes = Nodes{};
  m.blocks.clear();
  m.bodies.clear();
  const GrainMesh mesh = grain_mesh(c);
  for (Index b = 0; b < base.n_bodies(); ++b) {
    const Body& bd = base.bodies[b];
    Real cx = 0, cy = 0;
    for (Index i = bd.node_begin; i < bd.node_end; ++i) {
      cx += base.nodes.x[i];
      cy += base.nodes.y[i];
    }
    cx /= bd.node_end - bd.node_begin;  // the O-grid is symmetric: node mean = centroid
    cy /= bd.node_end - bd.node_begin;
    const Index nb = add_grain(m, mesh, cx, cy, 0.0, c.kind, 0, bd.group, "round");
    for (Index i = m.bodies[nb].node_begin; i < m.bodies[nb].node_end; ++i) {
      m.nodes.vx[i] = base.nodes.vx[bd.node_begin];  // rigid translation at t = 0
      m.nodes.vy[i] = base.nodes.vy[bd.node_begin];
    }
  }
  return m;
}

Result shear_cell(const Choice& c, Real window, Real sample, CellHistory& h) {
  Result r;
  r.problem = "shear_cell";
  r.c = c;
  Model m = shear_cell_model(c);
  SolverSettings ss = solver_settings(c);
  ss.energy_check_interval = 1000;
  ContactSettings cs = contact_settings(c, 0.25);
  const auto w0 = Clock::now();
  const double c0 = cpu_seconds();
  auto s = make_solver(m, c, ss, cs);
  const int bins = 8;
  const Real H = 0.04318;
  std::vector<Real> mom(bins, 0), mass(bins, 0);
  const Index n_samples = static_cast<Index>(std::floor(window / sample + 1e-9));
  for (Index k = 0; k <= n_samples; ++k) {
    while (s->time() < k * sample * (1 - 1e-12)) s->step();
    s->update_energy();
    Real ke = 0;  // the grains' kinetic energy with the physical mass
    for (Index b = 0; b < m.n_bodies(); ++b) ke += s->body_kinetic_energy(b);
    if (c.mass == MassScalingKind::uniform) ke /= 1 + s->added_mass_fraction();  // nodal masses carry f
    h.kinetic.push_back(ke);
    for (Index b = 0; b < m.n_bodies(); ++b) {
      Real cx, cy, vx, vy;
      s->body_centroid(b, cx, cy);
      s->body_mean_velocity(b, vx, vy);
      const int bin = std::clamp(static_cast<int>(cy / H * bins), 0, bins - 1);
      const Real mb = body_mass(m, b);
      mom[bin] += mb * vx;
      mass[bin] += mb;
    }
  }
  for (int b = 0; b < bins; ++b) h.profile.push_back(mass[b] > 0 ? mom[b] / mass[b] / kCellSpeed : 0);
  record_run(r, *s, m, w0, c0);
  r.figures = {{"balance_error", s->energy().balance_error()},
               {"max_penetration_rel", s->contact()->stats().max_penetration_rel}};
  return r;
}

Real l2_relative(const std::vector<Real>& a, const std::vector<Real>& ref) {
  Real num = 0, den = 0;
  for (std::size_t i = 0; i < std::min(a.size(), ref.size()); ++i) {
    num += (a[i] - ref[i]) * (a[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return den > 0 ? std::sqrt(num / den) : 0;
}

}  // namespace granfem::bench::accuracy
