// The explicit time loop (see explicit_solver.hpp).
//
// State layout between steps: x^n, v^{n-1/2} in the model; the forces f^n at
// x^n are computed lazily (at the start of the next step, or by a ledger pass
// that needs them), exactly once per step, so contact is called once per step.
//
// Energy ledger (exact discrete balance of central differences). With
//   E_n = 1/2 v^{n-1/2} M v^{n+1/2} + W(x^n)
// a linear undamped system conserves E_n exactly, and a non-conservative nodal
// force g (damping -alpha M v_bar, constraint reactions) does the work
//   E_{n+1} - E_n = dt/2 v^{n+1/2} . (g_n + g_{n+1}).
// Summed over steps: sum_k dt/2 g_k . (v^{k-1/2} + v^{k+1/2}) - tail_0 + tail_N,
// tail_n = dt/2 g_n . v^{n-1/2}. The step loop accumulates the sum; a ledger
// pass adds the tails. The kinetic term uses the product of the two half-step
// velocities around t_n (v^{n+1/2} predicted from f^n without changing the state).
// For the non-linear co-rotational forces the balance then closes to O(dt^2).
#include "solver/time/explicit_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "solver/activity/activity_manager.hpp"
#include "solver/core/errors.hpp"
#include "solver/core/simd_avx512.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/materials/von_mises.hpp"
#include "solver/mesh/lumped_mass.hpp"
#include "solver/mesh/node_corner_map.hpp"
#include "solver/time/central_difference.hpp"
#include "solver/time/selective_mass_scaling.hpp"

namespace granfem {
namespace {

// Chunk t of T of [0, n): static, contiguous, the same for every loop.
inline void chunk(Index n, int t, int T, Index& begin, Index& end) {
  begin = static_cast<Index>(static_cast<long long>(n) * t / T);
  end = static_cast<Index>(static_cast<long long>(n) * (t + 1) / T);
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

// Runs body(t) on T threads (t = 0 .. T-1), or directly when T == 1: a
// parallel region costs a team wake-up (a syscall here) even when its `if`
// clause is false, which at a few active grains outweighs the step's work.
template <class Body>
inline void for_each_thread(int T, Body&& body) {
  if (T > 1) {
#pragma omp parallel num_threads(T)
    body(omp_get_thread_num());
  } else {
    body(0);
  }
}

// A contiguous index range [begin, end).
struct IndexRange {
  Index begin, end;
};

}  // namespace

struct ExplicitSolver::Impl {
  Model& model;
  SolverSettings settings;
  std::unique_ptr<ContactSystem> contact;

  std::vector<ElementReference> refs;  // one per block
  std::vector<Index> corner_base;      // first global corner slot per block
  std::vector<Real> cf;                // corner forces, (fx, fy) per slot [N]
  NodeCornerMap map;
  Real* corner_forces(size_t block) { return cf.data() + 2 * static_cast<size_t>(corner_base[block]); }
  // The coordinate mirror: (x, y) pairs of every node [m], written by the fused
  // node pass and read by the quad4_1pt AVX-512 kernel (use_xy: the CPU has it,
  // some block is quad4_1pt, the padded map exists). xy_step: the step at whose
  // start the mirror holds the positions of every active node (-1: stale). The
  // steps that write positions otherwise (ledger and damped steps, jumps,
  // wakes, restores, invalidate_forces) leave it stale, and the element pass
  // reads the separate arrays; the node pass checks the pairs it finds against
  // the positions it starts from, so a change made behind the solver's back
  // stops the run instead of going unseen.
  std::vector<Real> xy;
  bool use_xy = false;
  Step xy_step = -1;
  Step mirror_passes = 0;  // element passes that read it (diagnostic)
  std::vector<Real> inv_mass;          // [1/kg]

  std::vector<Real> block_dt;          // 2 / omega_max per block [s]
  Index ctrl_block = -1, ctrl_element = -1;
  Real stable_dt = 0, dt = 0;
  CentralDifferenceCoefficients cd;
  int threads = 1;

  Step step = 0;
  bool forces_valid = false, forces_have_energy = false;
  corotational::Energies elem_energy;
  Real contact_stored = 0;

  // Ledger accumulators (see the file comment).
  EnergyLedger ledger;
  bool ledger_started = false;
  Real damping_sum = 0, damping_tail0 = 0;    // mass-proportional damping [J]
  Real reaction_sum = 0, reaction_tail0 = 0;  // prescribed-velocity work [J]
  Real contact_friction = 0, contact_damping = 0, wall_work = 0;  // from contact [J]
  Step last_ledger_step = -1;

  // Prescribed velocities, merged per node: fix flags and values.
  struct Fix { Index node; bool fx, fy; Real vx, vy; };
  std::vector<Fix> fixes;
  // Per-step scratch of advance(), kept to avoid allocating every step.
  struct Saved { Real x, y, vx, vy; };
  std::vector<Saved> step_saved;
  std::vector<int> step_bad;
  std::vector<Real> step_mvv;

  Counters counters;

  // ---- activity (issue 8; solver/activity/) ------------------------------
  // The loops run over the ranges of active elements per block and of active
  // nodes; with activity off there is one range per block and one node range,
  // which is exactly the all-active loop (same chunks, same bits).
  std::unique_ptr<ActivityManager> activity;
  std::uint64_t activity_generation = 0;
  std::vector<std::vector<IndexRange>> elem_ranges;  // per block
  std::vector<IndexRange> node_ranges;
  Index n_active_elements = 0;
  Real deactivation_sum = 0;      // elastic energy dropped by deactivations [J]
  // Below this stored energy the growth and balance alarms stay silent: 1e-18 M c^2, the
  // energy of a strain of ~1e-9 in the whole model. A run that starts at rest
  // (a jammed packing, a lone element) has a budget of round-off, and its
  // round-off energies are not an instability; a real one grows ~12x per step
  // and passes this floor within a few steps of reaching any physical level.
  Real growth_floor = 0;          // [J]
  Real added_mass_fraction = 0;   // mass scaling: added mass / physical mass [-]
  // Selective mass scaling (issue 7): the update is fed the effective forces
  // M a_s (selective_mass_scaling.hpp) in sms_fx/fy; nodes.fx/fy stay physical.
  std::unique_ptr<SelectiveMassScaling> sms;
  std::vector<Real> sms_fx, sms_fy;  // [N]
  // The forces the update divides by the lumped mass: physical, or M a_s.
  Real* update_fx() {
    if (!sms) return model.nodes.fx.data();
    sms->effective_forces(model, dt, model.nodes.fx.data(), model.nodes.fy.data(), sms_fx, sms_fy, threads);
    return sms_fx.data();
  }
  // Ledger terms of the added mass dM at state n (selective_mass_scaling.hpp):
  // returns 1/2 v^{n-1/2} dM v^{n+1/2} (v^{n+1/2} predicted from the effective
  // forces ufx, ufy [N]); adds 1/2 v_bar dM v_bar to kinetic_mean and the
  // damping tail dt/2 alpha v_bar dM v^{n-1/2} to d_tail [J] (the damping
  // -alpha M_s v_bar that the update applies to the scaled modes).
  Real sms_ledger_kinetic(const Real* ufx, const Real* ufy, Real& kinetic_mean, Real& d_tail) {
    const Nodes& nd = model.nodes;
    const size_t n = nd.mass.size();
    std::vector<Real> px(n), py(n), bx(n), by(n);
    for (size_t i = 0; i < n; ++i) {
      px[i] = next_velocity(cd, nd.vx[i], ufx[i], inv_mass[i]);
      py[i] = next_velocity(cd, nd.vy[i], ufy[i], inv_mass[i]);
      bx[i] = 0.5 * (nd.vx[i] + px[i]);
      by[i] = 0.5 * (nd.vy[i] + py[i]);
    }
    kinetic_mean += sms->added_kinetic_energy(model, bx.data(), by.data(), bx.data(), by.data());
    if (settings.damping_alpha != 0)
      d_tail += dt * settings.damping_alpha *
                sms->added_kinetic_energy(model, bx.data(), by.data(), nd.vx.data(), nd.vy.data());
    return sms->added_kinetic_energy(model, nd.vx.data(), nd.vy.data(), px.data(), py.data());
  }
  bool quiescent_nodes_stale = false;
  // Time: t_base + (step - step_base) dt; a jump between contacts moves the base.
  Real t_base = 0;
  Step step_base = 0;
  Real next_stop = std::numeric_limits<Real>::infinity();

  Impl(Model& m, const SolverSettings& s) : model(m), settings(s) {}

  Real time() const { return t_base + static_cast<Real>(step - step_base) * dt; }

  void all_active_ranges() {
    elem_ranges.assign(refs.size(), {});
    for (size_t b = 0; b < refs.size(); ++b) elem_ranges[b].push_back({0, refs[b].n});
    node_ranges.assign(1, {0, model.nodes.n_nodes()});
    n_active_elements = model.n_elements();
  }

  // Active bodies' element and node ranges, adjacent bodies merged.
  void rebuild_active_ranges() {
    elem_ranges.assign(refs.size(), {});
    node_ranges.clear();
    n_active_elements = 0;
    for (Index b = 0; b < model.n_bodies(); ++b) {
      if (!activity->active(b)) continue;
      const Body& body = model.bodies[b];
      auto& er = elem_ranges[body.block];
      if (!er.empty() && er.back().end == body.elem_begin) er.back().end = body.elem_end;
      else er.push_back({body.elem_begin, body.elem_end});
      if (!node_ranges.empty() && node_ranges.back().end == body.node_begin)
        node_ranges.back().end = body.node_end;
      else node_ranges.push_back({body.node_begin, body.node_end});
      n_active_elements += body.elem_end - body.elem_begin;
    }
    // Quiescent nodes carry no force (add_contact_forces clears only the
    // active ranges; outputs may read nodes.fx/fy of every node).
    Nodes& nd = model.nodes;
    for (Index b = 0; b < model.n_bodies(); ++b) {
      if (activity->active(b)) continue;
      const Body& body = model.bodies[b];
      std::fill(nd.fx.begin() + body.node_begin, nd.fx.begin() + body.node_end, 0.0);
      std::fill(nd.fy.begin() + body.node_begin, nd.fy.begin() + body.node_end, 0.0);
    }
    activity_generation = activity->generation();
    xy_step = -1;  // woken bodies were placed; their pairs are stale
    if (contact) contact->set_active_bodies(&activity->active_mask());
    forces_valid = false;
    forces_have_energy = false;
  }

  // Strain + hourglass energy of one body at the current positions [J].
  Real body_elastic_energy(Index b) {
    const Body& body = model.bodies[b];
    corotational::Energies en;
    element_forces(refs[body.block], model.nodes.x.data(), model.nodes.y.data(), body.elem_begin,
                   body.elem_end, corner_forces(body.block), &en);
    return en.internal + en.hourglass;
  }

  // Before a step with activity on: wake the grains whose safe time has come,
  // and every check_interval steps put clear, calm grains to sleep.
  void activity_pre_step() {
    const Real t = time();
    wake_grains(t);
    const Step interval = std::max<Step>(1, settings.activity.check_interval);
    if (step % interval == 0) {
      const Nodes& nd = model.nodes;
      Real ke = activity->quiescent_kinetic_energy();
      for (const IndexRange& r : node_ranges)
        for (Index i = r.begin; i < r.end; ++i)
          ke += 0.5 * nd.mass[i] * (nd.vx[i] * nd.vx[i] + nd.vy[i] * nd.vy[i]);
      const Real cell = ke + elem_energy.internal + elem_energy.hourglass + contact_stored;
      deactivation_sum += activity->check(
          model, t, dt, [this](Index b) { return body_elastic_energy(b); }, cell);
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
  bool try_jump() {
    if (!settings.activity.jumps || activity->n_active() > 0 || !fixes.empty()) return false;
    const Real now = time();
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
  void wake_grains(Real t) {
    activity->wake_due(model, t, dt);
    deactivation_sum -= activity->take_restored_energy();
  }

  // Internal forces of body b's elements at positions x, y into fx, fy (global
  // node arrays): the grain-mode builder's stiffness probe. Uses the corner
  // arrays as scratch, so only between steps (forces are recomputed after).
  void body_internal_forces(Index b, const Real* x, const Real* y, Real* fx, Real* fy) {
    const Body& body = model.bodies[b];
    element_forces(refs[body.block], x, y, body.elem_begin, body.elem_end,
                   corner_forces(body.block), nullptr);
    gather_corner_forces(body.node_begin, body.node_end, map, cf.data(), false, fx, fy);
    forces_valid = false;
    forces_have_energy = false;
  }

  void sync_quiescent_nodes() {
    if (!activity || !quiescent_nodes_stale) return;
    activity->place_all(model, dt);
    quiescent_nodes_stale = false;
  }

  [[noreturn]] void fail(const std::string& what) const { throw StabilityError(step, time(), what); }

  // ---- forces ------------------------------------------------------------
  void element_pass(bool energy, bool from_mirror = false) {
    const Real* x = model.nodes.x.data();
    const Real* y = model.nodes.y.data();
    const int T = threads;
    std::vector<int> bad(T, 0);
    std::vector<corotational::Energies> en(static_cast<size_t>(T));
    for_each_thread(T, [&](const int t) {
      for (size_t b = 0; b < refs.size(); ++b) {
        Real* block_cf = corner_forces(b);
        for (const IndexRange& r : elem_ranges[b]) {
          Index begin, end;
          chunk(r.end - r.begin, t, T, begin, end);
          if (from_mirror && refs[b].kind == ElementKind::quad4_1pt)
            bad[t] |= quad4_1pt_forces_from_pairs(refs[b], xy.data(), r.begin + begin,
                                                  r.begin + end, block_cf) != 0;
          else
            bad[t] |= element_forces(refs[b], x, y, r.begin + begin, r.begin + end, block_cf,
                                     energy ? &en[t] : nullptr);
        }
      }
    });
    counters.element_updates += n_active_elements;
    mirror_passes += from_mirror;
    for (int t = 0; t < T; ++t)
      if (bad[t]) report_inverted_element();
    if (energy) {
      elem_energy = {};
      for (int t = 0; t < T; ++t) {  // chunk order: deterministic
        elem_energy.internal += en[t].internal;
        elem_energy.hourglass += en[t].hourglass;
      }
    }
  }

  [[noreturn]] void report_inverted_element() const {
    const Real* x = model.nodes.x.data();
    const Real* y = model.nodes.y.data();
    for (size_t b = 0; b < refs.size(); ++b)
      for (Index e = 0; e < refs[b].n; ++e) {
        const Real j = element_min_det_f(refs[b], x, y, e);
        if (!(j > 0)) {
          const Index body = model.blocks[b].body.empty() ? -1 : model.blocks[b].body[e];
          fail("element " + std::to_string(e) + " of block " + std::to_string(b) + " (body " +
               std::to_string(body) + ") inverted or degenerate: det F = " + fmt("%.3e", j) +
               " at an integration point");
        }
      }
    fail("an element reported det F <= 0 but none was found on re-check");
  }

  void compute_forces(bool energy) {
    element_pass(energy);
    add_contact_forces();
    Nodes& nd = model.nodes;
    const bool with_contact = contact != nullptr;
    const int T = threads;
    for_each_thread(T, [&](const int t) {
      for (const IndexRange& r : node_ranges) {
        Index begin, end;
        chunk(r.end - r.begin, t, T, begin, end);
        gather_corner_forces(r.begin + begin, r.begin + end, map, cf.data(), with_contact,
                             nd.fx.data(), nd.fy.data());
      }
    });
    forces_valid = true;
    forces_have_energy = energy;
  }

  // Contact forces of the current state into zeroed node forces (once per step).
  void add_contact_forces() {
    Nodes& nd = model.nodes;
    if (contact) {
      // Only the active nodes: contact touches no quiescent grain, whose forces
      // were zeroed when it went to sleep (rebuild_active_ranges), so the
      // whole-array fill (8 % of a skipping step, perf) is not needed.
      for (const IndexRange& r : node_ranges) {
        std::fill(nd.fx.begin() + r.begin, nd.fx.begin() + r.end, 0.0);
        std::fill(nd.fy.begin() + r.begin, nd.fy.begin() + r.end, 0.0);
      }
      Real stored = 0, fric = 0, damp = 0, work = 0;
      contact->add_forces(model, dt, stored, fric, damp, work);
      contact_stored = stored;
      contact_friction += fric;
      contact_damping += damp;
      wall_work += work;
    }
  }

  void ensure_forces(bool energy) {
    if (!forces_valid) compute_forces(energy);
    else if (energy && !forces_have_energy) {
      element_pass(true);  // same corner forces, bit for bit; contact not called again
      forces_have_energy = true;
    }
  }

  // ---- ledger ------------------------------------------------------------
  // The ledger at the current state n (forces f^n computed if needed). The
  // velocities v^{n+1/2} it needs are predicted from f^n without changing the
  // state; the next step computes the same values.
  void ledger_pass() {
    ensure_forces(true);
    const Nodes& nd = model.nodes;
    const int T = threads;
    std::vector<Real> ke(T, 0), dtail(T, 0), kmean(T, 0);
    const Real alpha = settings.damping_alpha;
    const Real* ufx = update_fx();
    const Real* ufy = sms ? sms_fy.data() : nd.fy.data();
    for_each_thread(T, [&](const int t) {
      Real k = 0, d = 0, km = 0;
      for (const IndexRange& r : node_ranges) {
      Index begin, end;
      chunk(r.end - r.begin, t, T, begin, end);
      for (Index i = r.begin + begin; i < r.begin + end; ++i) {
        const Real vxp = next_velocity(cd, nd.vx[i], ufx[i], inv_mass[i]);
        const Real vyp = next_velocity(cd, nd.vy[i], ufy[i], inv_mass[i]);
        k += 0.5 * nd.mass[i] * (nd.vx[i] * vxp + nd.vy[i] * vyp);
        const Real bx = 0.5 * (nd.vx[i] + vxp), by = 0.5 * (nd.vy[i] + vyp);
        km += 0.5 * nd.mass[i] * (bx * bx + by * by);
        // damping force g = -alpha m v_bar; tail = dt/2 (alpha m v_bar) . v^{n-1/2} (dissipated)
        d += 0.5 * dt * alpha * nd.mass[i] *
             (0.5 * (nd.vx[i] + vxp) * nd.vx[i] + 0.5 * (nd.vy[i] + vyp) * nd.vy[i]);
      }
      }
      ke[t] = k;
      dtail[t] = d;
      kmean[t] = km;
    });
    Real kinetic = 0, d_tail = 0, kinetic_mean = 0;
    for (int t = 0; t < T; ++t) {
      kinetic += ke[t];
      d_tail += dtail[t];
      kinetic_mean += kmean[t];
    }
    if (sms) kinetic += sms_ledger_kinetic(ufx, ufy, kinetic_mean, d_tail);
    if (activity) {  // quiescent grains: the exact kinetic energy of their rigid motion
      const Real q = activity->quiescent_kinetic_energy();
      kinetic += q;
      kinetic_mean += q;
    }
    // Prescribed nodes: their true v^{n+1/2} is the prescribed value (the
    // reaction supplies the difference): correct the kinetic term and the
    // damping tail, and form the reaction tail.
    Real r_tail = 0;
    for (const Fix& f : fixes) {
      const Index i = f.node;
      const Real m = nd.mass[i];
      const Real vp[2] = {next_velocity(cd, nd.vx[i], nd.fx[i], inv_mass[i]),
                          next_velocity(cd, nd.vy[i], nd.fy[i], inv_mass[i])};
      const Real vm[2] = {nd.vx[i], nd.vy[i]};
      const Real fo[2] = {nd.fx[i], nd.fy[i]};
      const bool fixed[2] = {f.fx, f.fy};
      const Real pv[2] = {f.vx, f.vy};
      for (int c = 0; c < 2; ++c) {
        if (!fixed[c]) continue;
        kinetic += 0.5 * m * vm[c] * (pv[c] - vp[c]);
        d_tail += 0.5 * dt * alpha * m * 0.5 * vm[c] * (pv[c] - vp[c]);
        r_tail += 0.5 * dt * reaction(m, vm[c], pv[c], fo[c]) * vm[c];
      }
    }
    if (!ledger_started) {
      damping_tail0 = d_tail;
      reaction_tail0 = r_tail;
    }
    EnergyLedger& l = ledger;
    l.deactivation = deactivation_sum;
    l.kinetic = kinetic;
    l.kinetic_step_mean = kinetic_mean;
    l.internal = elem_energy.internal;
    l.hourglass = elem_energy.hourglass;
    l.contact = contact_stored;
    l.friction_dissipated = contact_friction;
    l.damping_dissipated = damping_sum + d_tail - damping_tail0 + contact_damping;
    l.external_work = wall_work + reaction_sum + r_tail - reaction_tail0;
    if (!ledger_started) {
      l.initial_total = l.kinetic + l.internal + l.hourglass + l.contact + l.friction_dissipated +
                        l.damping_dissipated + l.deactivation - l.external_work;
      ledger_started = true;
    }
    l.note_magnitudes();
    last_ledger_step = step;
    ++counters.ledger_passes;
  }

  // Reaction of a prescribed component: m (v+ - v-)/dt = f + R - alpha m v_bar [N].
  Real reaction(Real m, Real v_old, Real v_new, Real f) const {
    return m * (v_new - v_old) / dt - f + settings.damping_alpha * m * 0.5 * (v_old + v_new);
  }

  void check_energy() {
    const EnergyLedger& l = ledger;
    const Real terms[] = {l.kinetic, l.internal, l.hourglass, l.contact, l.damping_dissipated,
                          l.external_work};
    const char* names[] = {"kinetic", "internal", "hourglass", "contact", "damping", "external work"};
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(terms[k]))
        fail(std::string("energy ledger: ") + names[k] + " energy is not finite");
    // Growth: the energy stored now (with the step-mean kinetic energy, which an
    // unstable mode cannot hide the way the shadow form does) against the energy
    // that ever entered: the start value, the work in and what was dissipated.
    // A stable run stays within a few times it; an unstable mode grows ~12x per step.
    const Real stored = l.kinetic_step_mean + l.internal + l.hourglass + l.contact;
    const Real budget = std::abs(l.initial_total) + std::abs(l.external_work) +
                        std::abs(l.friction_dissipated) + std::abs(l.damping_dissipated) +
                        std::abs(l.deactivation);
    if (settings.energy_growth_alarm > 0 && budget > 0 && stored > growth_floor &&
        stored > settings.energy_growth_alarm * budget)
      fail("energy balance: the stored energy " + fmt("%.3e", stored) + " J is " +
           fmt("%.3e", stored / budget) +
           " x all the energy that entered (alarm at " + fmt("%.3g", settings.energy_growth_alarm) +
           "): unstable growth, the step " + fmt("%.4e", dt) + " s is above the critical one" +
           worst_body_text());
    if (settings.energy_alarm > 0 && l.max_energy_seen > growth_floor &&
        l.balance_error() > settings.energy_alarm) {
      fail("energy balance error " + fmt("%.3e", l.balance_error()) + " exceeds the alarm " +
           fmt("%.3e", settings.energy_alarm) + " (E_kin = " + fmt("%.3e", l.kinetic) +
           " J, E_int = " + fmt("%.3e", l.internal) + " J, E_hg = " + fmt("%.3e", l.hourglass) +
           " J, W_ext = " + fmt("%.3e", l.external_work) + " J)" + worst_body_text());
    }
  }

  // The body that holds the most kinetic energy: where a blow-up lives.
  std::string worst_body_text() const {
    Index worst = -1;
    Real worst_ke = -1;
    for (Index b = 0; b < model.n_bodies(); ++b) {
      const Real k = body_ke(b);
      if (k > worst_ke) { worst_ke = k; worst = b; }
    }
    return "; body " + std::to_string(worst) + " holds the most kinetic energy, " +
           fmt("%.3e", worst_ke) + " J";
  }

  Real body_ke(Index b) const {
    const Nodes& nd = model.nodes;
    const Body& body = model.bodies[b];
    Real k = 0;
    for (Index i = body.node_begin; i < body.node_end; ++i)
      k += 0.5 * nd.mass[i] * (nd.vx[i] * nd.vx[i] + nd.vy[i] * nd.vy[i]);
    return k;
  }

  // ---- step --------------------------------------------------------------
  void advance() {
    if (activity) {
      activity_pre_step();
      if (try_jump()) return;
    }
    const Step interval = std::max<Step>(1, settings.energy_check_interval);
    const bool ledger_due = step % interval == 0 && last_ledger_step != step;
    const bool damped = settings.damping_alpha != 0;
    // Hot path: forces not yet computed, no ledger due, undamped: the node
    // gather is fused with the update (same bits as the two separate passes).
    const bool fused = !ledger_due && !forces_valid && !damped && !sms;
    // The mirror: read by this step's element pass when it holds the positions,
    // written by every fused node pass.
    const bool write_xy = fused && use_xy;
    const bool read_xy = write_xy && xy_step == step;
    if (ledger_due) {
      ledger_pass();
      check_energy();
    } else if (fused) {
      element_pass(false, read_xy);
      add_contact_forces();
    } else {
      ensure_forces(false);
    }

    Nodes& nd = model.nodes;
    // Prescribed components: keep x^n and v^{n-1/2} for the reaction work
    // (f^n is in nodes.fx/fy after the update in every path).
    std::vector<Saved>& saved = step_saved;  // members: no allocation per step
    saved.resize(fixes.size());
    for (size_t k = 0; k < fixes.size(); ++k) {
      const Index i = fixes[k].node;
      saved[k] = {nd.x[i], nd.y[i], nd.vx[i], nd.vy[i]};
    }

    const int T = threads;
    const bool with_contact = contact != nullptr;
    std::vector<int>& bad = step_bad;  // members: no allocation per step
    std::vector<Real>& mvv = step_mvv;
    bad.assign(T, 0);
    mvv.assign(T, 0);
    Real* ufx = fused ? nullptr : update_fx();
    Real* ufy = sms ? sms_fy.data() : nd.fy.data();
    std::vector<Real> sms_v0x, sms_v0y;  // v^{n-1/2}: damping of the added mass
    if (sms && damped) {
      sms_v0x = nd.vx;
      sms_v0y = nd.vy;
    }
    const NodeArrays arrays{.fx = fused ? nd.fx.data() : ufx,
                           .fy = fused ? nd.fy.data() : ufy,
                           .mass = nd.mass.data(),
                           .inv_mass = inv_mass.data(),
                           .vx = nd.vx.data(),
                           .vy = nd.vy.data(),
                           .x = nd.x.data(),
                           .y = nd.y.data(),
                           .xy = write_xy ? xy.data() : nullptr};
    for_each_thread(T, [&](const int t) {
      for (const IndexRange& r : node_ranges) {
        Index begin, end;
        chunk(r.end - r.begin, t, T, begin, end);
        begin += r.begin;
        end += r.begin;
        if (fused)
          bad[t] |= gather_and_update(begin, end, map, cf.data(), with_contact, cd, arrays, read_xy);
        else if (damped)
          bad[t] |= central_difference_update_damped(begin, end, cd, arrays, &mvv[t]);
        else
          bad[t] |= central_difference_update(begin, end, cd, arrays);
      }
    });
    Real mvv_sum = 0;
    for (int t = 0; t < T; ++t) mvv_sum += mvv[t];

    // Prescribed velocities override the update; the reaction's work and the
    // damping of those components use the prescribed v^{n+1/2}.
    for (size_t k = 0; k < fixes.size(); ++k) {
      const Fix& f = fixes[k];
      const Index i = f.node;
      const Saved& s = saved[k];
      const Real m = nd.mass[i];
      if (f.fx) {
        if (damped) {
          const Real b_free = 0.5 * (s.vx + nd.vx[i]), b_fix = 0.5 * (s.vx + f.vx);
          mvv_sum += m * (b_fix * b_fix - b_free * b_free);
        }
        reaction_sum += reaction(m, s.vx, f.vx, nd.fx[i]) * 0.5 * (s.vx + f.vx) * dt;
        nd.vx[i] = f.vx;
        nd.x[i] = s.x + dt * f.vx;
        if (write_xy) xy[2 * static_cast<size_t>(i)] = nd.x[i];
      }
      if (f.fy) {
        if (damped) {
          const Real b_free = 0.5 * (s.vy + nd.vy[i]), b_fix = 0.5 * (s.vy + f.vy);
          mvv_sum += m * (b_fix * b_fix - b_free * b_free);
        }
        reaction_sum += reaction(m, s.vy, f.vy, nd.fy[i]) * 0.5 * (s.vy + f.vy) * dt;
        nd.vy[i] = f.vy;
        nd.y[i] = s.y + dt * f.vy;
        if (write_xy) xy[2 * static_cast<size_t>(i) + 1] = nd.y[i];
      }
    }
    // Damping work of the step: dt/2 (alpha m v_bar) . (v^{n-1/2} + v^{n+1/2}) = alpha dt m |v_bar|^2.
    if (sms && damped) {  // the damping -alpha M_s v_bar also works on the added mass dM
      for (size_t i = 0; i < sms_v0x.size(); ++i) {
        sms_v0x[i] = 0.5 * (sms_v0x[i] + nd.vx[i]);
        sms_v0y[i] = 0.5 * (sms_v0y[i] + nd.vy[i]);
      }
      mvv_sum += 2 * sms->added_kinetic_energy(model, sms_v0x.data(), sms_v0y.data(), sms_v0x.data(),
                                               sms_v0y.data());
    }
    damping_sum += settings.damping_alpha * dt * mvv_sum;

    for (int t = 0; t < T; ++t)
      if (bad[t] & 1) report_non_finite();
    for (int t = 0; t < T; ++t)
      if (bad[t] & 2)
        fail("node positions were changed between steps without invalidate_forces(): the "
             "element forces of this step used the old ones");

    for (RigidWall& w : model.walls) {
      w.ux += w.vx * dt;
      w.uy += w.vy * dt;
    }
    if (model.periodic_x) wrap_periodic(write_xy);
    if (activity && activity->n_active() < model.n_bodies()) {
      activity->advance(dt);  // quiescent grains: exact free flight, no element work
      quiescent_nodes_stale = true;
    }
    ++step;
    ++counters.steps;
    forces_valid = false;
    forces_have_energy = false;
    if (write_xy) xy_step = step;
  }

  [[noreturn]] void report_non_finite() const {
    const Nodes& nd = model.nodes;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      const Real v[4] = {nd.vx[i], nd.vy[i], nd.x[i], nd.y[i]};
      const char* q[4] = {"vx", "vy", "x", "y"};
      for (int c = 0; c < 4; ++c)
        if (!std::isfinite(v[c]))
          fail("node " + std::to_string(i) + " (body " +
               std::to_string(nd.body.empty() ? -1 : nd.body[i]) + "): " + q[c] +
               " is not finite (force fx = " + fmt("%.3e", nd.fx[i]) + " N, fy = " +
               fmt("%.3e", nd.fy[i]) + " N)");
    }
    fail("a node reported a non-finite value but none was found on re-check");
  }

  // A body whose centroid left [x_min, x_max) is shifted by the period as a
  // whole: F = sum x_a grad N_a is unchanged by a rigid shift (sum grad N_a = 0).
  // [in] patch_xy: the mirror was written this step (shifted pairs follow).
  void wrap_periodic(bool patch_xy) {
    const Real len = model.x_max - model.x_min;
    Nodes& nd = model.nodes;
    for (Index id = 0; id < model.n_bodies(); ++id) {
      const Body& b = model.bodies[id];
      if (b.node_end <= b.node_begin) continue;
      if (activity && !activity->active(id)) continue;  // wraps its own rigid state
      Real m = 0, mx = 0;
      for (Index i = b.node_begin; i < b.node_end; ++i) {
        m += nd.mass[i];
        mx += nd.mass[i] * nd.x[i];
      }
      const Real cx = mx / m;
      Real shift = 0;
      if (cx >= model.x_max) shift = -len;
      else if (cx < model.x_min) shift = len;
      if (shift != 0)
        for (Index i = b.node_begin; i < b.node_end; ++i) {
          nd.x[i] += shift;
          if (patch_xy) xy[2 * static_cast<size_t>(i)] = nd.x[i];
        }
    }
  }
};

// ---- construction ----------------------------------------------------------
ExplicitSolver::ExplicitSolver(Model& model, const SolverSettings& settings,
                               const std::optional<ContactSettings>& contact)
    : impl_(std::make_unique<Impl>(model, settings)) {
  Impl& s = *impl_;
  if (!(settings.dt_safety > 0 && settings.dt_safety <= 1))
    throw Error("solver settings: dt_safety = " + fmt("%g", settings.dt_safety) +
                " must be in (0, 1]");
  if (settings.damping_alpha < 0)
    throw Error("solver settings: damping_alpha must be >= 0 [1/s]");
  if (settings.hourglass_coefficient < 0)
    throw Error("solver settings: hourglass_coefficient must be >= 0");
  if (model.n_elements() == 0) throw SceneError("model has no elements");
  // Default thread count: every core, but no more threads than blocks of
  // ~2,000 elements (a 64-element grain pair shared by two threads runs
  // slower than one, and far slower on a loaded machine: the barrier waits).
  set_threads(settings.threads > 0
                  ? settings.threads
                  : std::clamp(model.n_elements() / 2000, 1, omp_get_max_threads()));

  Index base = 0;
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    ElementBlock& blk = model.blocks[b];
    if (blk.material < 0 || blk.material >= static_cast<Index>(model.materials.size()))
      throw SceneError("block " + std::to_string(b) + ": material " +
                       std::to_string(blk.material) + " does not exist");
    const auto& mat = std::get<LinearElastic>(model.materials[blk.material]);
    s.refs.push_back(build_element_reference(blk, model.nodes, mat, model.plane, model.thickness,
                                             settings.hourglass_coefficient));
    s.corner_base.push_back(base);
    base += s.refs.back().npe * s.refs.back().n;
    const size_t npts = static_cast<size_t>(points_per_element(blk.kind)) * blk.n_elements();
    blk.sxx.assign(npts, 0);
    blk.syy.assign(npts, 0);
    blk.sxy.assign(npts, 0);
    blk.szz.assign(npts, 0);
  }
  s.cf.assign(2 * (static_cast<size_t>(base) + 1), 0);  // + the map's zero slot (never written)
  std::vector<const std::vector<Index>*> conns;
  for (const auto& r : s.refs) conns.push_back(&r.conn);
  s.map = build_node_corner_map(model.nodes.n_nodes(), conns, s.corner_base);
  s.use_xy = settings.coordinate_mirror && cpu_has_avx512_loops() && !s.map.padded.empty() &&
             std::any_of(s.refs.begin(), s.refs.end(),
                         [](const ElementReference& r) { return r.kind == ElementKind::quad4_1pt; });
  if (s.use_xy) s.xy.assign(2 * static_cast<size_t>(model.nodes.n_nodes()), 0.0);

  assemble_lumped_mass(model, s.refs);
  s.inv_mass.resize(model.nodes.mass.size());
  for (size_t i = 0; i < s.inv_mass.size(); ++i) s.inv_mass[i] = 1.0 / model.nodes.mass[i];

  // Stable step: 2 / omega_max per element (element eigenvalue inequality:
  // the assembled omega_max is at most the largest element's).
  s.stable_dt = std::numeric_limits<Real>::infinity();
  for (size_t b = 0; b < s.refs.size(); ++b) {
    Real dtb = std::numeric_limits<Real>::infinity();
    for (Index e = 0; e < s.refs[b].n; ++e) {
      const Real dte = 2.0 / s.refs[b].omega_max[e];
      if (dte < dtb) dtb = dte;
      if (dte < s.stable_dt) {
        s.stable_dt = dte;
        s.ctrl_block = static_cast<Index>(b);
        s.ctrl_element = e;
      }
    }
    s.block_dt.push_back(dtb);
  }
  // Uniform mass scaling (issue 7; as commercial explicit codes do): every
  // nodal mass times f, so every element frequency times 1/sqrt(f) and the
  // step dt_safety x stable reaches the target. It slows all inertial
  // dynamics alike (the benchmark reports the error it costs).
  const MassScaling& ms = settings.mass_scaling;
  if (ms.kind != MassScalingKind::none && settings.mass_scaling_dt > 0)
    throw Error("solver settings: set mass_scaling or mass_scaling_dt, not both");
  if (ms.kind != MassScalingKind::none && !(ms.dt_target > 0 && std::isfinite(ms.dt_target)))
    throw Error("solver settings: mass_scaling.dt_target must be > 0 [s] when a kind is chosen");
  const Real uniform_dt = ms.kind == MassScalingKind::uniform ? ms.dt_target : settings.mass_scaling_dt;
  if (uniform_dt > 0 && uniform_dt > settings.dt_safety * s.stable_dt) {
    const Real f = std::pow(uniform_dt / (settings.dt_safety * s.stable_dt), 2);
    for (size_t i = 0; i < model.nodes.mass.size(); ++i) {
      model.nodes.mass[i] *= f;
      s.inv_mass[i] = 1.0 / model.nodes.mass[i];
    }
    s.stable_dt *= std::sqrt(f);
    for (Real& d : s.block_dt) d *= std::sqrt(f);
    s.added_mass_fraction = f - 1;
  }
  // Selective mass scaling (issue 7; selective_mass_scaling.hpp): the
  // deformation modes' mass times beta, so every deformation frequency drops
  // by exactly sqrt(beta) (K R = 0) and the elements' step grows by sqrt(beta);
  // the rigid modes, which set the grains' flow, keep their inertia.
  if (ms.kind == MassScalingKind::selective && ms.dt_target > settings.dt_safety * s.stable_dt) {
    if (settings.activity.enabled)
      throw Error("solver settings: selective mass scaling and activity (quiescent grains) "
                  "cannot be combined");
    const Real beta = std::pow(ms.dt_target / (settings.dt_safety * s.stable_dt), 2);
    s.sms = std::make_unique<SelectiveMassScaling>(model, beta);
    s.stable_dt *= std::sqrt(beta);
    for (Real& d : s.block_dt) d *= std::sqrt(beta);
    s.added_mass_fraction = s.sms->added_mass_fraction();
  }
  const Real elements_dt = s.stable_dt;
  if (contact && contact->enabled) {
    s.contact = std::make_unique<ContactSystem>(model, *contact);
    s.contact->set_threads(s.threads);
    const Real mass_factor = s.sms ? s.sms->beta() : 1 + s.added_mass_fraction;
    if (mass_factor > 1) {
      // The penalty's bound (omega_e^2 + omega_c^2 per node) of the scaled
      // system: on a copy whose densities carry the factor (the element part
      // omega_e, which the bound takes from the element's own mass, drops by
      // its square root, as it does in the solver) and whose nodal masses are
      // the scaled ones (selective: each node's effective mass).
      Model scaled = model;
      for (Material& mat : scaled.materials) std::get<LinearElastic>(mat).rho *= mass_factor;
      if (s.sms) s.sms->effective_nodal_mass(model, scaled.nodes.mass);
      s.stable_dt = std::min(s.stable_dt, s.contact->stable_step_limit(scaled));
    } else {
      s.stable_dt = std::min(s.stable_dt, s.contact->stable_step_limit(model));
    }
  }
  if (settings.dt_fixed > 0) {
    if (settings.dt_fixed > s.stable_dt && !settings.allow_step_above_stable) {
      std::string who = s.stable_dt < elements_dt
                            ? std::string("contact penalty")
                            : "element " + std::to_string(s.ctrl_element) + " of block " +
                                  std::to_string(s.ctrl_block);
      throw StabilityError(0, 0, "requested dt_fixed = " + fmt("%.4e", settings.dt_fixed) +
                                     " s exceeds the stable step " + fmt("%.4e", s.stable_dt) +
                                     " s (set by " + who + ")");
    }
    s.dt = settings.dt_fixed;
  } else {
    s.dt = settings.dt_safety * s.stable_dt;
  }
  if (!(s.dt > 0 && std::isfinite(s.dt))) throw Error("time step is not positive and finite");
  s.cd = central_difference_coefficients(s.dt, settings.damping_alpha);

  // Prescribed velocities merged per node (a later entry wins per component).
  for (const PrescribedVelocity& p : model.prescribed) {
    if (p.node < 0 || p.node >= model.nodes.n_nodes())
      throw SceneError("prescribed velocity on node " + std::to_string(p.node) +
                       ", which does not exist");
    auto it = std::find_if(s.fixes.begin(), s.fixes.end(),
                           [&](const Impl::Fix& f) { return f.node == p.node; });
    if (it == s.fixes.end()) {
      s.fixes.push_back({p.node, false, false, 0, 0});
      it = s.fixes.end() - 1;
    }
    if (p.fix_x) { it->fx = true; it->vx = p.vx; }
    if (p.fix_y) { it->fy = true; it->vy = p.vy; }
  }
  // Prescribed nodes start at their prescribed velocity.
  for (const Impl::Fix& f : s.fixes) {
    if (f.fx) model.nodes.vx[f.node] = f.vx;
    if (f.fy) model.nodes.vy[f.node] = f.vy;
  }
  if (model.periodic_x && !(model.x_max > model.x_min))
    throw SceneError("periodic_x needs x_max > x_min");

  {
    Real total_mass = 0, c_max = 0;
    for (Real m : model.nodes.mass) total_mass += m;
    for (const Material& mat : model.materials)
      c_max = std::max(c_max, dilatational_wave_speed(std::get<LinearElastic>(mat), model.plane));
    s.growth_floor = 1e-18 * total_mass * c_max * c_max;
  }
  s.all_active_ranges();
  if (settings.activity.enabled) {
    if (settings.damping_alpha != 0)
      throw Error("solver settings: activity (quiescent grains) needs damping_alpha = 0: a free "
                  "rigid grain under mass-proportional damping is not advanced exactly");
    bool ranges_ok = model.n_bodies() > 0;
    for (const Body& b : model.bodies)
      ranges_ok = ranges_ok && b.elem_end > b.elem_begin && b.node_end > b.node_begin;
    if (!ranges_ok)
      throw SceneError("solver settings: activity needs every body's node and element ranges");
    s.activity = std::make_unique<ActivityManager>(model, settings.activity);
    s.activity->set_force_function([&s](Index b, const Real* x, const Real* y, Real* fx, Real* fy) {
      s.body_internal_forces(b, x, y, fx, fy);
    });
    for (const Impl::Fix& f : s.fixes) s.activity->pin(model.nodes.body[f.node]);
    s.rebuild_active_ranges();
  }
}

ExplicitSolver::~ExplicitSolver() = default;

void ExplicitSolver::step() { impl_->advance(); }

void ExplicitSolver::set_next_stop(Real t) { impl_->next_stop = t; }
Real ExplicitSolver::added_mass_fraction() const { return impl_->added_mass_fraction; }
void ExplicitSolver::sync_quiescent_nodes() { impl_->sync_quiescent_nodes(); }
const ActivityManager* ExplicitSolver::activity() const { return impl_->activity.get(); }

void ExplicitSolver::run(Step max_steps) {
  Impl& s = *impl_;
  // Steps until t >= t_end; time is step * dt exactly, so count steps.
  // t_end <= 0: no end time, max_steps alone bounds the run.
  const bool timed = s.settings.t_end > 0;
  const Step target =
      timed ? static_cast<Step>(std::ceil(s.settings.t_end / s.dt * (1 - 1e-12))) : 0;
  if (!timed && max_steps < 0) return;
  Step done = 0;
  // Jumps between contacts move by whole steps, so time is still step * dt;
  // the test on time also holds for a state restored with a moved time base.
  auto before_end = [&] {
    return s.activity ? s.time() < s.settings.t_end * (1 - 1e-12) : s.step < target;
  };
  while ((!timed || before_end()) && (max_steps < 0 || done < max_steps)) {
    s.advance();
    ++done;
  }
}

Real ExplicitSolver::time() const { return impl_->time(); }
Step ExplicitSolver::step_count() const { return impl_->step; }
Real ExplicitSolver::dt() const { return impl_->dt; }
Real ExplicitSolver::stable_dt() const { return impl_->stable_dt; }
const EnergyLedger& ExplicitSolver::energy() const { return impl_->ledger; }
void ExplicitSolver::update_energy() { impl_->ledger_pass(); }

void ExplicitSolver::update_stresses() {
  Impl& s = *impl_;
  s.sync_quiescent_nodes();
  const Real* x = s.model.nodes.x.data();
  const Real* y = s.model.nodes.y.data();
  const int T = s.threads;
  for_each_thread(T, [&](const int t) {
    for (size_t b = 0; b < s.refs.size(); ++b) {
      Index begin, end;
      chunk(s.refs[b].n, t, T, begin, end);
      element_stresses(s.refs[b], x, y, begin, end, s.model.blocks[b]);
    }
  });
}

void ExplicitSolver::von_mises(std::vector<Real>& out) const {
  Impl& s = *impl_;
  const_cast<ExplicitSolver*>(this)->update_stresses();
  out.clear();
  out.reserve(s.model.n_elements());
  for (const ElementBlock& blk : s.model.blocks) {
    const int np = points_per_element(blk.kind);
    for (Index e = 0; e < blk.n_elements(); ++e) {
      // Element value: von Mises of the element-mean stress (points averaged).
      Real a = 0, b = 0, c = 0, d = 0;
      for (int p = 0; p < np; ++p) {
        const size_t k = static_cast<size_t>(e) * np + p;
        a += blk.sxx[k]; b += blk.syy[k]; c += blk.sxy[k]; d += blk.szz[k];
      }
      out.push_back(granfem::von_mises(a / np, b / np, c / np, d / np));
    }
  }
  s.counters.von_mises_evaluations += s.model.n_elements();
}

Real ExplicitSolver::von_mises_of(Index block, Index element) const {
  Impl& s = *impl_;
  s.sync_quiescent_nodes();
  ElementBlock& blk = s.model.blocks.at(block);
  element_stresses(s.refs.at(block), s.model.nodes.x.data(), s.model.nodes.y.data(), element,
                   element + 1, blk);
  const int np = points_per_element(blk.kind);
  Real a = 0, b = 0, c = 0, d = 0;
  for (int p = 0; p < np; ++p) {
    const size_t k = static_cast<size_t>(element) * np + p;
    a += blk.sxx[k]; b += blk.syy[k]; c += blk.sxy[k]; d += blk.szz[k];
  }
  ++s.counters.von_mises_evaluations;
  return granfem::von_mises(a / np, b / np, c / np, d / np);
}

Real ExplicitSolver::body_kinetic_energy(Index body) const {
  impl_->sync_quiescent_nodes();
  return impl_->body_ke(body);
}

namespace {
// Mass-weighted means of two nodal fields over a body's nodes.
void body_mass_mean(const Model& model, Index body, const std::vector<Real>& a, const std::vector<Real>& b,
                    Real& mean_a, Real& mean_b) {
  const Nodes& nd = model.nodes;
  const Body& bd = model.bodies.at(body);
  Real m = 0, sa = 0, sb = 0;
  for (Index i = bd.node_begin; i < bd.node_end; ++i) {
    m += nd.mass[i]; sa += nd.mass[i] * a[i]; sb += nd.mass[i] * b[i];
  }
  mean_a = sa / m;
  mean_b = sb / m;
}
}  // namespace

void ExplicitSolver::body_centroid(Index body, Real& cx, Real& cy) const {
  impl_->sync_quiescent_nodes();
  body_mass_mean(impl_->model, body, impl_->model.nodes.x, impl_->model.nodes.y, cx, cy);
}

void ExplicitSolver::body_mean_velocity(Index body, Real& vx, Real& vy) const {
  impl_->sync_quiescent_nodes();
  body_mass_mean(impl_->model, body, impl_->model.nodes.vx, impl_->model.nodes.vy, vx, vy);
}

Real ExplicitSolver::block_stable_dt(Index block) const { return impl_->block_dt.at(block); }
void ExplicitSolver::controlling_element(Index& block, Index& element) const {
  block = impl_->ctrl_block;
  element = impl_->ctrl_element;
}
void ExplicitSolver::invalidate_forces() {
  impl_->forces_valid = false;
  impl_->forces_have_energy = false;
  impl_->xy_step = -1;
}
void ExplicitSolver::set_threads(int threads) {
  impl_->threads = std::max(1, threads);
  if (impl_->contact) impl_->contact->set_threads(impl_->threads);
}
int ExplicitSolver::threads() const { return impl_->threads; }

ContactSystem* ExplicitSolver::contact() { return impl_->contact.get(); }
const Model& ExplicitSolver::model() const { return impl_->model; }
const ExplicitSolver::Counters& ExplicitSolver::counters() const { return impl_->counters; }
Step ExplicitSolver::mirror_element_passes() const { return impl_->mirror_passes; }

}  // namespace granfem

// ---- checkpoints (issue 5) ---------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {
constexpr char kSolverMagic[9] = "GFSOLVR1";
constexpr std::uint32_t kSolverVersion = 1;
}  // namespace

void ExplicitSolver::save_state(std::vector<char>& out) const {
  const Impl& s = *impl_;
  StateWriter w(out, kSolverMagic, kSolverVersion);
  // Identity of the scene and settings (checked on restore).
  w.put(s.model.nodes.n_nodes());
  w.put(s.model.n_elements());
  w.put(s.model.n_bodies());
  w.put(static_cast<std::int64_t>(s.model.walls.size()));
  w.put(static_cast<std::int64_t>(s.fixes.size()));
  w.put(static_cast<std::uint8_t>(s.contact != nullptr));
  w.put(static_cast<std::uint8_t>(s.activity != nullptr));
  w.put(s.dt);
  // Time base and step.
  w.put(s.step);
  w.put(s.t_base);
  w.put(s.step_base);
  w.put(s.next_stop);
  // Forces of the current state: valid when a ledger pass computed them (the
  // next step then reuses model.nodes.fx/fy instead of recomputing, and the
  // contact system was called for this state already).
  w.put(static_cast<std::uint8_t>(s.forces_valid));
  w.put(static_cast<std::uint8_t>(s.forces_have_energy));
  w.put(s.elem_energy.internal);  // read by the activity check's cell energy
  w.put(s.elem_energy.hourglass);
  w.put(s.contact_stored);
  // Ledger and its running sums.
  w.put(s.ledger);
  w.put(static_cast<std::uint8_t>(s.ledger_started));
  w.put(s.damping_sum);
  w.put(s.damping_tail0);
  w.put(s.reaction_sum);
  w.put(s.reaction_tail0);
  w.put(s.contact_friction);
  w.put(s.contact_damping);
  w.put(s.wall_work);
  w.put(s.last_ledger_step);
  w.put(s.deactivation_sum);
  w.put(s.counters);
  w.put(static_cast<std::uint8_t>(s.quiescent_nodes_stale));
  w.put(s.activity_generation);
  // The components' own sections.
  std::vector<char> part;
  if (s.activity) s.activity->save_state(part);
  w.put_bytes(part);
  part.clear();
  if (s.contact) s.contact->save_state(part);
  w.put_bytes(part);
}

void ExplicitSolver::restore_state(const std::vector<char>& in) {
  Impl& s = *impl_;
  StateReader r(in, kSolverMagic, kSolverVersion, "solver state");
  r.expect(s.model.nodes.n_nodes(), "node count");
  r.expect(s.model.n_elements(), "element count");
  r.expect(s.model.n_bodies(), "body count");
  r.expect(static_cast<std::int64_t>(s.model.walls.size()), "wall count");
  r.expect(static_cast<std::int64_t>(s.fixes.size()), "prescribed-node count");
  r.expect(static_cast<std::uint8_t>(s.contact != nullptr), "contact on/off");
  r.expect(static_cast<std::uint8_t>(s.activity != nullptr), "activity on/off");
  r.expect(s.dt, "time step dt [s]");
  // Read everything into locals first: a refused blob leaves the solver as it was.
  Impl t(s.model, s.settings);
  r.get(t.step);
  r.get(t.t_base);
  r.get(t.step_base);
  r.get(t.next_stop);
  t.forces_valid = r.get<std::uint8_t>() != 0;
  t.forces_have_energy = r.get<std::uint8_t>() != 0;
  r.get(t.elem_energy.internal);
  r.get(t.elem_energy.hourglass);
  r.get(t.contact_stored);
  r.get(t.ledger);
  t.ledger_started = r.get<std::uint8_t>() != 0;
  r.get(t.damping_sum);
  r.get(t.damping_tail0);
  r.get(t.reaction_sum);
  r.get(t.reaction_tail0);
  r.get(t.contact_friction);
  r.get(t.contact_damping);
  r.get(t.wall_work);
  r.get(t.last_ledger_step);
  r.get(t.deactivation_sum);
  r.get(t.counters);
  t.quiescent_nodes_stale = r.get<std::uint8_t>() != 0;
  r.get(t.activity_generation);
  std::vector<char> activity_blob, contact_blob;
  r.get_bytes(activity_blob, "activity section");
  r.get_bytes(contact_blob, "contact section");
  r.finish();
  if (t.step < 0 || t.step_base > t.step) throw Error("solver state: step counters out of order (corrupt)");

  // Components first: the activity mask decides the ranges and the contact
  // system's active set (set_active_bodies drops the candidate lists, so the
  // contact state is restored after it).
  if (s.activity) {
    s.activity->restore_state(activity_blob);
    s.rebuild_active_ranges();
  }
  if (s.contact) s.contact->restore_state(contact_blob);

  s.step = t.step;
  s.t_base = t.t_base;
  s.step_base = t.step_base;
  s.next_stop = t.next_stop;
  s.forces_valid = t.forces_valid;
  s.forces_have_energy = t.forces_have_energy;
  s.elem_energy = t.elem_energy;
  s.contact_stored = t.contact_stored;
  s.ledger = t.ledger;
  s.ledger_started = t.ledger_started;
  s.damping_sum = t.damping_sum;
  s.damping_tail0 = t.damping_tail0;
  s.reaction_sum = t.reaction_sum;
  s.reaction_tail0 = t.reaction_tail0;
  s.contact_friction = t.contact_friction;
  s.contact_damping = t.contact_damping;
  s.wall_work = t.wall_work;
  s.last_ledger_step = t.last_ledger_step;
  s.deactivation_sum = t.deactivation_sum;
  s.counters = t.counters;
  s.quiescent_nodes_stale = t.quiescent_nodes_stale;
  s.activity_generation = t.activity_generation;
  s.xy_step = -1;  // the restored positions are not in the mirror
  // Forces valid means f^n at x^n is in model.nodes.fx/fy: the caller restored
  // them with the positions (the corner forces are not needed: the next step
  // gathers nothing, and a ledger pass recomputes them bit for bit).
}

}  // namespace granfem
