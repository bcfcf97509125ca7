// One explicit step as a sequence of named phases, each over the solver's
// plain state (explicit_solver_impl.hpp). The central-difference update with
// lumped mass and mass-proportional damping (Kabir & Lovell 2008 eq. (1)-(4)):
//   v^{n+1/2} = c_old v^{n-1/2} + c_force f^n / m,   x^{n+1} = x^n + dt v^{n+1/2}.
//
//   begin_step          wake and put to sleep quiescent grains; a jump between
//                       contacts may take the whole step
//   step_forces         f^n: the ledger pass and its alarms when due, else the
//                       element forces and the contact forces
//   advance_grains      each kind of grain moves: the deformable (finite-
//                       element) grains by the node update with the prescribed
//                       motion, the reduced-order (modal, rigid) ones in their
//                       own coordinates, the quiescent ones by their exact
//                       rigid flight
//   advance_boundaries  the walls move, bodies wrap across the periodic seam
//   end_step            the step count, the forces marked stale
#include <algorithm>
#include <cmath>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {

void ExplicitSolver::Impl::advance() {
  if (begin_step()) return;
  const StepPlan p = plan_step();
  step_forces(p);
  advance_grains(p);
  advance_boundaries(p);
  end_step(p);
}

bool ExplicitSolver::Impl::begin_step() {
  if (!activity) return false;
  activity_pre_step();
  return try_jump();
}

StepPlan ExplicitSolver::Impl::plan_step() const {
  StepPlan p;
  const Step interval = std::max<Step>(1, settings.energy_check_interval);
  p.ledger_due = step % interval == 0 && energy.last_ledger_step != step;
  p.damped = settings.damping_alpha != 0;
  p.fused = !p.ledger_due && !forces_valid && !p.damped && !control.sms;
  // The mirror: read by this step's element pass when it holds the positions,
  // written by every fused node pass.
  p.write_xy = p.fused && mirror.in_use();
  p.read_xy = p.write_xy && mirror.holds(step);
  return p;
}

void ExplicitSolver::Impl::step_forces(const StepPlan& p) {
  if (p.ledger_due) {
    ledger_pass();
    check_energy();
    check_bulk_viscosity_steps();
  } else if (p.fused) {  // the node pass gathers the corner forces itself
    element_pass(false, p.read_xy);
    add_contact_forces();
  } else {
    ensure_forces(false);
  }
}

// How each kind of grain is advanced over the step. A grain model of its own
// (a reduced-order grain) adds its advance here, over its own grains.
void ExplicitSolver::Impl::advance_grains(const StepPlan& p) {
  update_deformable_grains(p);
  advance_reduced_grains();
  advance_quiescent_grains();
}

void ExplicitSolver::Impl::update_deformable_grains(const StepPlan& p) {
  fem_grain_steps += n_active_fem_bodies;
  prescribed.save(model.nodes);  // x^n, v^{n-1/2} for the reaction work
  Real mvv = update_nodes(p);
  prescribed_motion(p, mvv);
  added_mass_damping(mvv);
  // Damping work of the step: dt/2 (alpha m v_bar) . (v^{n-1/2} + v^{n+1/2}) = alpha dt m |v_bar|^2.
  energy.damping_sum += settings.damping_alpha * control.dt * mvv;
  check_node_pass();
}

// The central-difference update of the active nodes, across threads when
// there are enough of them (fused with the corner gather on the hot path).
// Returns sum m |v_bar|^2 over the nodes when damped [kg m^2/s^2] (per-piece
// sums added in piece order, phase_work.hpp).
Real ExplicitSolver::Impl::update_nodes(const StepPlan& p) {
  Nodes& nd = model.nodes;
  const bool with_contact = contact != nullptr;
  step_bad.assign(node_work.n_pieces(), 0);
  step_mvv.assign(node_work.n_pieces(), 0);
  Real* ufx = p.fused ? nullptr : update_fx();
  Real* ufy = control.sms ? sms_fy.data() : nd.fy.data();
  if (control.sms && p.damped) {
    sms_v0x = nd.vx;
    sms_v0y = nd.vy;
  }
  const NodeArrays arrays{.fx = p.fused ? nd.fx.data() : ufx,
                          .fy = p.fused ? nd.fy.data() : ufy,
                          .mass = nd.mass.data(),
                          .inv_mass = inv_mass.data(),
                          .vx = nd.vx.data(),
                          .vy = nd.vy.data(),
                          .x = nd.x.data(),
                          .y = nd.y.data(),
                          .xy = p.write_xy ? mirror.pairs() : nullptr};
  const CentralDifferenceCoefficients& cd = control.cd;
  run_phase(node_chooser, node_work, team_nodes, [&](const size_t k) {
    const WorkPiece& w = node_work.piece(k);
    if (p.fused)
      step_bad[k] = gather_and_update(w.begin, w.end, map, cf.data(), with_contact, cd, arrays, p.read_xy);
    else if (p.damped)
      step_bad[k] = central_difference_update_damped(w.begin, w.end, cd, arrays, &step_mvv[k]);
    else
      step_bad[k] = central_difference_update(w.begin, w.end, cd, arrays);
  });
  Real mvv = 0;
  for (const Real m : step_mvv) mvv += m;
  return mvv;
}

// Prescribed velocities override the update; the reaction's work and the
// damping of those components use the prescribed v^{n+1/2}.
void ExplicitSolver::Impl::prescribed_motion(const StepPlan& p, Real& mvv) {
  prescribed.apply(model.nodes, control.dt, settings.damping_alpha, p.write_xy ? &mirror : nullptr, mvv,
                   energy.reaction_sum);
}

// With selective mass scaling and damping, the damping -alpha M_s v_bar also
// works on the added mass dM.
void ExplicitSolver::Impl::added_mass_damping(Real& mvv) {
  if (!(control.sms && settings.damping_alpha != 0)) return;
  const Nodes& nd = model.nodes;
  for (size_t i = 0; i < sms_v0x.size(); ++i) {
    sms_v0x[i] = 0.5 * (sms_v0x[i] + nd.vx[i]);
    sms_v0y[i] = 0.5 * (sms_v0y[i] + nd.vy[i]);
  }
  mvv += 2 * control.sms->added_kinetic_energy(model, sms_v0x.data(), sms_v0y.data(), sms_v0x.data(), sms_v0y.data());
}

void ExplicitSolver::Impl::check_node_pass() const {
  for (const int bad : step_bad)
    if (bad & 1) report_non_finite();
  for (const int bad : step_bad)
    if (bad & 2)
      fail(
          "node positions were changed between steps without invalidate_forces(): the "
          "element forces of this step used the old ones");
}

// Quiescent grains: exact free flight, no element work.
void ExplicitSolver::Impl::advance_quiescent_grains() {
  if (activity && activity->n_active() < model.n_bodies()) {
    activity->advance(control.dt);
    quiescent_nodes_stale = true;
  }
}

void ExplicitSolver::Impl::advance_boundaries(const StepPlan& p) {
  if (contact) {  // the walls' impulse over this step: G^n dt
    const std::vector<WallResultant>& g = contact->wall_resultants();
    wall_impulse.resize(model.walls.size());
    for (size_t w = 0; w < g.size() && w < wall_impulse.size(); ++w) {
      wall_impulse[w].fx += g[w].fx * control.dt;
      wall_impulse[w].fy += g[w].fy * control.dt;
    }
  }
  for (RigidWall& w : model.walls) {
    w.ux += w.vx * control.dt;
    w.uy += w.vy * control.dt;
  }
  if (model.periodic_x) {
    wrap_periodic(p.write_xy);
    if (reduced) reduced->wrap_periodic(model);
  }
}

void ExplicitSolver::Impl::end_step(const StepPlan& p) {
  ++step;
  ++counters.steps;
  forces_valid = false;
  forces_have_energy = false;
  if (p.write_xy) mirror.written_for(step);
}

// A body whose centroid left [x_min, x_max) is shifted by the period as a
// whole: F = sum x_a grad N_a is unchanged by a rigid shift (sum grad N_a = 0).
// [in] patch_xy: the mirror was written this step (shifted pairs follow).
//
// The centroid is a mass-weighted mean of the nodes, so it lies within
// reach_b = max_i |x_i - x_first| of the body's first node; reach_b is
// measured once and doubled (a grain's nodes keep their distances to within
// its elastic strain, far below 100 % before any element inverts). A body
// whose first node is farther than that from both ends of the cell cannot
// have left it: its centroid is not summed (the decision, and the bits, are
// those of the full sum).
void ExplicitSolver::Impl::wrap_periodic(bool patch_xy) {
  const Real len = model.x_max - model.x_min;
  Nodes& nd = model.nodes;
  if (wrap_reach.size() != static_cast<size_t>(model.n_bodies())) measure_wrap_reach();
  for (Index id = 0; id < model.n_bodies(); ++id) {
    const Body& b = model.bodies[id];
    if (b.node_end <= b.node_begin) continue;
    if (activity && !activity->active(id)) continue;  // wraps its own rigid state
    if (reduced && reduced->reduced(id)) continue;      // wraps its own mass centre
    const Real x0 = nd.x[b.node_begin], reach = wrap_reach[id];
    if (x0 + reach < model.x_max && x0 - reach >= model.x_min) continue;
    Real m = 0, mx = 0;
    for (Index i = b.node_begin; i < b.node_end; ++i) {
      m += nd.mass[i];
      mx += nd.mass[i] * nd.x[i];
    }
    const Real cx = mx / m;
    Real shift = 0;
    if (cx >= model.x_max)
      shift = -len;
    else if (cx < model.x_min)
      shift = len;
    if (shift != 0)
      for (Index i = b.node_begin; i < b.node_end; ++i) {
        nd.x[i] += shift;
        if (patch_xy) mirror.set_x(i, nd.x[i]);
      }
  }
}

void ExplicitSolver::Impl::measure_wrap_reach() {
  const Nodes& nd = model.nodes;
  wrap_reach.assign(static_cast<size_t>(model.n_bodies()), 0);
  for (Index id = 0; id < model.n_bodies(); ++id) {
    const Body& b = model.bodies[id];
    Real r = 0;
    for (Index i = b.node_begin; i < b.node_end; ++i) r = std::max(r, std::abs(nd.x[i] - nd.x[b.node_begin]));
    wrap_reach[id] = 2 * r;
  }
}

void ExplicitSolver::Impl::report_non_finite() const {
  const Nodes& nd = model.nodes;
  for (Index i = 0; i < nd.n_nodes(); ++i) {
    const Real v[4] = {nd.vx[i], nd.vy[i], nd.x[i], nd.y[i]};
    const char* q[4] = {"vx", "vy", "x", "y"};
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(v[c]))
        fail("node " + std::to_string(i) + " (body " + std::to_string(nd.body.empty() ? -1 : nd.body[i]) +
             "): " + q[c] + " is not finite (force fx = " + format_printf("%.3e", nd.fx[i]) +
             " N, fy = " + format_printf("%.3e", nd.fy[i]) + " N)");
  }
  fail("a node reported a non-finite value but none was found on re-check");
}

}  // namespace granfem
