// Quiescent grains (solver/activity/): the active element and node ranges the
// step loops run over, waking and putting grains to sleep before a step, the
// jump between contacts when no grain is active, and the probes the activity
// manager needs (a body's elastic energy and internal forces).
#include <algorithm>
#include <cmath>

#include "solver/elements/element_kernels.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {

void ExplicitSolver::Impl::all_active_ranges() {
  if (reduced) {
    ranges_from_mask(nullptr);
    return;
  }
  n_active_fem_bodies = model.n_bodies();
  elem_ranges.assign(refs.size(), {});
  for (size_t b = 0; b < refs.size(); ++b) elem_ranges[b].push_back({0, refs[b].n});
  node_ranges.assign(1, {0, model.nodes.n_nodes()});
  n_active_elements = model.n_elements();
  build_phase_work();
}

// The pieces of the element and node passes over the active ranges
// (phase_work.hpp): the same pieces at every thread count.
void ExplicitSolver::Impl::build_phase_work() {
  elem_work.clear();
  for (size_t b = 0; b < elem_ranges.size(); ++b)
    for (const IndexRange& r : elem_ranges[b])
      elem_work.add_range(static_cast<Index>(b), r.begin, r.end, kElementPiece);
  node_work.clear();
  for (const IndexRange& r : node_ranges) node_work.add_range(0, r.begin, r.end, kNodePiece);
}

// The active bodies' element and node ranges (active: nullptr = every body),
// adjacent bodies merged; reduced grains' nodes in reduced_node_ranges (their
// elements in no range), and the reduced grains told which are advanced.
void ExplicitSolver::Impl::ranges_from_mask(const std::vector<std::uint8_t>* active) {
  elem_ranges.assign(refs.size(), {});
  node_ranges.clear();
  reduced_node_ranges.clear();
  n_active_elements = 0;
  n_active_fem_bodies = 0;
  const auto add_nodes = [](std::vector<IndexRange>& ranges, const Body& body) {
    if (!ranges.empty() && ranges.back().end == body.node_begin)
      ranges.back().end = body.node_end;
    else
      ranges.push_back({body.node_begin, body.node_end});
  };
  for (Index b = 0; b < model.n_bodies(); ++b) {
    if (active && !(*active)[b]) continue;
    const Body& body = model.bodies[b];
    if (reduced && reduced->reduced(b)) {
      add_nodes(reduced_node_ranges, body);
      continue;
    }
    ++n_active_fem_bodies;
    auto& er = elem_ranges[body.block];
    if (!er.empty() && er.back().end == body.elem_begin)
      er.back().end = body.elem_end;
    else
      er.push_back({body.elem_begin, body.elem_end});
    add_nodes(node_ranges, body);
    n_active_elements += body.elem_end - body.elem_begin;
  }
  build_phase_work();
  if (reduced) reduced->set_live(model, active, control.dt);
}

void ExplicitSolver::Impl::rebuild_active_ranges() {
  ranges_from_mask(&activity->active_mask());
  // Quiescent nodes carry no force (add_contact_forces clears only the
  // active ranges; outputs may read nodes.fx/fy of every node).
  Nodes& nd = model.nodes;
  for (Index b = 0; b < model.n_bodies(); ++b) {
    if (activity->active(b)) continue;
    const Body& body = model.bodies[b];
    std::fill(nd.fx.begin() + body.node_begin, nd.fx.begin() + body.node_end, 0.0);
    std::fill(nd.fy.begin() + body.node_begin, nd.fy.begin() + body.node_end, 0.0);
  }
  clear_bulk_of_inactive();
  activity_generation = activity->generation();
  mirror.invalidate();  // woken bodies were placed; their pairs are stale
  if (contact) contact->set_active_bodies(&activity->active_mask());
  forces_valid = false;
  forces_have_energy = false;
}

// Strain + hourglass energy of one body at the current positions [J].
Real ExplicitSolver::Impl::body_elastic_energy(Index b) {
  const Body& body = model.bodies[b];
  corotational::Energies en;
  element_forces(refs[body.block], model.nodes.x.data(), model.nodes.y.data(), body.elem_begin, body.elem_end,
                 corner_forces(body.block), &en);
  return en.internal + en.hourglass;
}

// Before a step with activity on: wake the grains whose safe time has come,
// and every check_interval steps put clear, calm grains to sleep.
void ExplicitSolver::Impl::activity_pre_step() {
  const Real t = time();
  wake_grains(t);
  const Step interval = std::max<Step>(1, settings.activity.check_interval);
  if (step % interval == 0) {
    if (reduced) reduced->place_all(model, control.dt);  // the check reads whole grains
    const Nodes& nd = model.nodes;
    Real ke = activity->quiescent_kinetic_energy() + (reduced ? reduced->kinetic_energy() : 0.0);
    for (const IndexRange& r : node_ranges)
      for (Index i = r.begin; i < r.end; ++i) ke += 0.5 * nd.mass[i] * (nd.vx[i] * nd.vx[i] + nd.vy[i] * nd.vy[i]);
    const Real cell = ke + elem_energy.internal + elem_energy.hourglass + contact_stored;
    energy.deactivation_sum += activity->check(
        model, t, control.dt, [this](Index b) { return body_elastic_energy(b); }, cell);
  }
  if (activity->generation() != activity_generation) rebuild_active_ranges();
}

// With no grain active (and nothing prescribed), every body flies free:
// advance all of them over several steps at once, up to the earliest time a
// contact could start, the next stop, the end, max_jump, or the next sleep
// check, whichever comes first. Returns false when no jump is due. Called
// after activity_pre_step(), so the step it leaves from has had its wakes
// and check.
//
// A jump is exactly the steps it replaces: it covers whole steps (the run
// stays on the time grid t = n dt), it advances the free bodies and the
// walls step by step with the same additions (the same bits: a jump
// straight to the wake time shifted the grid, and over 0.5 s of the paper
// cell's collisions one grain's stress history drifted 4 % from the
// all-active run's), and it never passes a check step, where the safe times
// are refreshed (jumping past them woke grains at staler, earlier bounds:
// 205 sleeps against 119 in a 20 ms pipeline test). What it saves is the
// per-step overhead of the solver around an empty active set.
bool ExplicitSolver::Impl::try_jump() {
  if (!settings.activity.jumps || activity->n_active() > 0 || !prescribed.empty()) return false;
  const Real now = time();
  const Real dt = control.dt;
  // Whole steps to time t: down (last step at or before t) for a wake, up
  // (first step at or after t) for a stop. The 1e-6 step allowance covers
  // the round-off of t - now (1e-16 of t / dt ~ 1e-8 steps at t = 5 s);
  // rounding up a stop one step too far would skip an output's step.
  constexpr Real kSlack = 1e-6;
  const Step interval = std::max<Step>(1, settings.activity.check_interval);
  Step n = interval - step % interval;  // to the next check step
  const auto limit = [&](Real t, bool up) {
    const Real x = (t - now) / dt;
    if (!(x < static_cast<Real>(n))) return;  // beyond the current limit (or infinite)
    n = std::min<Step>(n, static_cast<Step>(up ? std::ceil(x - kSlack) : std::floor(x + kSlack)));
  };
  limit(activity->next_wake_time(), false);
  limit(next_stop, true);
  if (settings.t_end > 0) limit(settings.t_end, true);
  if (settings.activity.max_jump > 0) limit(now + settings.activity.max_jump, false);
  if (n < 2) return false;  // one step is an ordinary step
  for (Step j = 0; j < n; ++j) {
    activity->advance(dt);
    for (RigidWall& w : model.walls) {
      w.ux += w.vx * dt;
      w.uy += w.vy * dt;
    }
  }
  step += n;
  ++counters.steps;
  ++counters.jumps;
  forces_valid = false;
  forces_have_energy = false;
  quiescent_nodes_stale = true;
  return true;
}

// Wakes the grains due at t; the vibration energy they bring back leaves the
// ledger's deactivation term (it entered it when they fell asleep).
void ExplicitSolver::Impl::wake_grains(Real t) {
  // A wake refreshes the safe times from every active body's nodes: the
  // reduced grains' interiors must be where their coordinates say.
  if (reduced && reduced->interior_stale() && activity->next_wake_time() <= t) reduced->place_all(model, control.dt);
  activity->wake_due(model, t, control.dt);
  energy.deactivation_sum -= activity->take_restored_energy();
  // What modal damping took while they slept left the deactivation term
  // into bulk viscosity's (bulk off: no modal damping, exactly 0).
  const Real damped = activity->take_modal_dissipation();
  if (damped != 0) {
    energy.deactivation_sum -= damped;
    energy.bulk_sum += damped;
  }
}

// Internal forces of body b's elements at positions x, y into fx, fy (global
// node arrays): the grain-mode builder's stiffness probe. Uses the corner
// arrays as scratch, so only between steps (forces are recomputed after).
void ExplicitSolver::Impl::body_internal_forces(Index b, const Real* x, const Real* y, Real* fx, Real* fy) {
  const Body& body = model.bodies[b];
  element_forces(refs[body.block], x, y, body.elem_begin, body.elem_end, corner_forces(body.block), nullptr);
  gather_corner_forces(body.node_begin, body.node_end, map, cf.data(), false, fx, fy);
  forces_valid = false;
  forces_have_energy = false;
}

void ExplicitSolver::Impl::sync_quiescent_nodes() {
  if (reduced && reduced->interior_stale()) reduced->place_all(model, control.dt);
  if (!activity || !quiescent_nodes_stale) return;
  activity->place_all(model, control.dt);
  quiescent_nodes_stale = false;
}

}  // namespace granfem
