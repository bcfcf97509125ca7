// The forces of a state and the energy ledger pass (explicit_solver_impl.hpp).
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
#include <algorithm>
#include <string>
#include <vector>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {

void ExplicitSolver::Impl::fail(const std::string& what) const { throw StabilityError(step, time(), what); }

// The forces the update divides by the lumped mass: physical, or with
// selective mass scaling the effective forces M a_s (selective_mass_scaling.hpp)
// in sms_fx/fy (nodes.fx/fy stay physical).
Real* ExplicitSolver::Impl::update_fx() {
  if (!control.sms) return model.nodes.fx.data();
  // A team only for as many nodes as pay for one (phase_work.hpp's floor; per body, the same bits either way).
  control.sms->effective_forces(model, control.dt, model.nodes.fx.data(), model.nodes.fy.data(), sms_fx, sms_fy,
                                model.nodes.n_nodes() >= team_nodes ? threads : 1);
  return sms_fx.data();
}

// Ledger terms of the added mass dM at state n (selective_mass_scaling.hpp):
// returns 1/2 v^{n-1/2} dM v^{n+1/2} (v^{n+1/2} predicted from the effective
// forces ufx, ufy [N]); adds 1/2 v_bar dM v_bar to kinetic_mean and the
// damping tail dt/2 alpha v_bar dM v^{n-1/2} to d_tail [J] (the damping
// -alpha M_s v_bar that the update applies to the scaled modes).
Real ExplicitSolver::Impl::sms_ledger_kinetic(const Real* ufx, const Real* ufy, Real& kinetic_mean, Real& d_tail) {
  const Nodes& nd = model.nodes;
  const CentralDifferenceCoefficients& cd = control.cd;
  const SelectiveMassScaling& sms = *control.sms;
  const size_t n = nd.mass.size();
  std::vector<Real> px(n), py(n), bx(n), by(n);
  for (size_t i = 0; i < n; ++i) {
    px[i] = next_velocity(cd, nd.vx[i], ufx[i], inv_mass[i]);
    py[i] = next_velocity(cd, nd.vy[i], ufy[i], inv_mass[i]);
    bx[i] = 0.5 * (nd.vx[i] + px[i]);
    by[i] = 0.5 * (nd.vy[i] + py[i]);
  }
  kinetic_mean += sms.added_kinetic_energy(model, bx.data(), by.data(), bx.data(), by.data());
  if (settings.damping_alpha != 0)
    d_tail += control.dt * settings.damping_alpha *
              sms.added_kinetic_energy(model, bx.data(), by.data(), nd.vx.data(), nd.vy.data());
  return sms.added_kinetic_energy(model, nd.vx.data(), nd.vy.data(), px.data(), py.data());
}

// The element forces of the active elements into the corner arrays (with
// energy: the strain and hourglass energies, summed in chunk order); from the
// coordinate mirror for the quad4_1pt blocks when it holds the positions. With
// bulk viscosity its pressure is in the forces and the first pass of a step
// books its work (bulk_viscosity_state.cpp).
void ExplicitSolver::Impl::element_pass(bool with_energy, bool from_mirror) {
  const Real* x = model.nodes.x.data();
  const Real* y = model.nodes.y.data();
  const size_t np = elem_work.n_pieces();
  piece_bad.assign(np, 0);
  piece_energy.assign(np, {});
  piece_power.assign(np, 0);
  bool book_bulk = false;
  bulk_begin_pass(book_bulk);
  std::vector<corotational::BulkKernelView> bv(bulk.empty() ? 0 : refs.size());
  for (size_t b = 0; b < bv.size(); ++b) bv[b] = bulk_view(b);
  run_phase(elem_chooser, elem_work, team_elements, [&](const size_t p) {
    const WorkPiece& w = elem_work.piece(p);
    const auto b = static_cast<size_t>(w.group);
    Real* block_cf = corner_forces(b);
    const corotational::BulkKernelView* bvp = bulk.empty() ? nullptr : &bv[b];
    if (from_mirror && refs[b].kind == ElementKind::quad4_1pt)
      piece_bad[p] =
          quad4_1pt_forces_from_pairs(refs[b], mirror.pairs(), w.begin, w.end, block_cf, bvp, &piece_power[p]) != 0;
    else
      piece_bad[p] = element_forces(refs[b], x, y, w.begin, w.end, block_cf, with_energy ? &piece_energy[p] : nullptr,
                                    bvp, &piece_power[p]) != 0;
  });
  bulk_end_pass(book_bulk, piece_power);
  counters.element_updates += n_active_elements;
  if (from_mirror) mirror.note_read();
  for (const int bad : piece_bad)
    if (bad) report_inverted_element();
  if (with_energy) {
    elem_energy = {};
    for (const corotational::Energies& e : piece_energy) {  // piece order: deterministic at any thread count
      elem_energy.internal += e.internal;
      elem_energy.hourglass += e.hourglass;
    }
  }
}

void ExplicitSolver::Impl::report_inverted_element() const {
  const Real* x = model.nodes.x.data();
  const Real* y = model.nodes.y.data();
  for (size_t b = 0; b < refs.size(); ++b)
    for (Index e = 0; e < refs[b].n; ++e) {
      const Real j = element_min_det_f(refs[b], x, y, e);
      if (!(j > 0)) {
        const Index body = model.blocks[b].body.empty() ? -1 : model.blocks[b].body[e];
        fail("element " + std::to_string(e) + " of block " + std::to_string(b) + " (body " + std::to_string(body) +
             ") inverted or degenerate: det F = " + format_printf("%.3e", j) + " at an integration point");
      }
    }
  fail("an element reported det F <= 0 but none was found on re-check");
}

void ExplicitSolver::Impl::compute_forces(bool with_energy) {
  element_pass(with_energy);
  add_contact_forces();
  Nodes& nd = model.nodes;
  const bool with_contact = contact != nullptr;
  run_phase(gather_chooser, node_work, team_nodes, [&](const size_t p) {
    const WorkPiece& w = node_work.piece(p);
    gather_corner_forces(w.begin, w.end, map, cf.data(), with_contact, nd.fx.data(), nd.fy.data());
  });
  forces_valid = true;
  forces_have_energy = with_energy;
}

// Contact forces of the current state into zeroed node forces (once per step).
void ExplicitSolver::Impl::add_contact_forces() {
  if (!contact) return;
  Nodes& nd = model.nodes;
  // Only the active nodes: contact touches no quiescent grain, whose forces
  // were zeroed when it went to sleep (rebuild_active_ranges), so the
  // whole-array fill (8 % of a skipping step, perf) is not needed.
  for (const std::vector<IndexRange>* ranges : {&node_ranges, &reduced_node_ranges})
    for (const IndexRange& r : *ranges) {
      std::fill(nd.fx.begin() + r.begin, nd.fx.begin() + r.end, 0.0);
      std::fill(nd.fy.begin() + r.begin, nd.fy.begin() + r.end, 0.0);
    }
  Real stored = 0, fric = 0, damp = 0, work = 0;
  contact->add_forces(model, control.dt, stored, fric, damp, work);
  contact_stored = stored;
  energy.contact_friction += fric;
  energy.contact_damping += damp;
  energy.wall_work += work;
  energy.wall_work_step = work;
}

void ExplicitSolver::Impl::ensure_forces(bool with_energy) {
  if (!forces_valid)
    compute_forces(with_energy);
  else if (with_energy && !forces_have_energy) {
    element_pass(true);  // same corner forces, bit for bit; contact not called again
    forces_have_energy = true;
  }
}

// The ledger at the current state n (forces f^n computed if needed). The
// velocities v^{n+1/2} it needs are predicted from f^n without changing the
// state; the next step computes the same values.
void ExplicitSolver::Impl::ledger_pass() {
  ensure_forces(true);
  const Nodes& nd = model.nodes;
  const CentralDifferenceCoefficients& cd = control.cd;
  const Real dt = control.dt;
  const Real alpha = settings.damping_alpha;
  const Real* ufx = update_fx();
  const Real* ufy = control.sms ? sms_fy.data() : nd.fy.data();
  piece_sum.assign(3 * node_work.n_pieces(), 0);  // per piece: kinetic, damping tail, mean kinetic
  run_phase(ledger_chooser, node_work, team_nodes, [&](const size_t p) {
    const WorkPiece& w = node_work.piece(p);
    Real k = 0, d = 0, km = 0;
    for (Index i = w.begin; i < w.end; ++i) {
      const Real vxp = next_velocity(cd, nd.vx[i], ufx[i], inv_mass[i]);
      const Real vyp = next_velocity(cd, nd.vy[i], ufy[i], inv_mass[i]);
      k += 0.5 * nd.mass[i] * (nd.vx[i] * vxp + nd.vy[i] * vyp);
      const Real bx = 0.5 * (nd.vx[i] + vxp), by = 0.5 * (nd.vy[i] + vyp);
      km += 0.5 * nd.mass[i] * (bx * bx + by * by);
      // damping force g = -alpha m v_bar; tail = dt/2 (alpha m v_bar) . v^{n-1/2} (dissipated)
      d += 0.5 * dt * alpha * nd.mass[i] * (0.5 * (nd.vx[i] + vxp) * nd.vx[i] + 0.5 * (nd.vy[i] + vyp) * nd.vy[i]);
    }
    piece_sum[3 * p] = k;
    piece_sum[3 * p + 1] = d;
    piece_sum[3 * p + 2] = km;
  });
  Real kinetic = 0, d_tail = 0, kinetic_mean = 0;
  for (size_t p = 0; p < node_work.n_pieces(); ++p) {  // piece order: the same bits at any thread count
    kinetic += piece_sum[3 * p];
    d_tail += piece_sum[3 * p + 1];
    kinetic_mean += piece_sum[3 * p + 2];
  }
  if (control.sms) kinetic += sms_ledger_kinetic(ufx, ufy, kinetic_mean, d_tail);
  if (activity) {  // quiescent grains: the exact kinetic energy of their rigid motion
    const Real q = activity->quiescent_kinetic_energy();
    kinetic += q;
    kinetic_mean += q;
  }
  corotational::Energies elements = elem_energy;
  Real modal_tail = 0;
  if (reduced) {  // the reduced grains' own coordinates (reduced_grains.hpp)
    const ReducedLedgerTerms rt = reduced->ledger_terms(model, cd, alpha);
    kinetic += rt.kinetic;
    kinetic_mean += rt.kinetic_mean;
    d_tail += rt.damping_tail;
    elements.internal += rt.strain;
    modal_tail = rt.modal_tail;
  }
  Real r_tail = 0;
  prescribed.ledger_terms(nd, cd, inv_mass, alpha, kinetic, d_tail, r_tail);
  energy.record(kinetic, kinetic_mean, d_tail, r_tail, elements, contact_stored, step, modal_tail);
  ++counters.ledger_passes;
}

void ExplicitSolver::Impl::check_energy() {
  const EnergyAccumulators::Alarm a = energy.alarm(settings, control.dt);
  if (!a.what.empty()) fail(a.with_body ? a.what + worst_body_text() : a.what);
}

// The body that holds the most kinetic energy: where a blow-up lives.
std::string ExplicitSolver::Impl::worst_body_text() const {
  Index worst = -1;
  Real worst_ke = -1;
  for (Index b = 0; b < model.n_bodies(); ++b) {
    const Real k = body_ke(b);
    if (k > worst_ke) {
      worst_ke = k;
      worst = b;
    }
  }
  return "; body " + std::to_string(worst) + " holds the most kinetic energy, " + format_printf("%.3e", worst_ke) +
         " J";
}

Real ExplicitSolver::Impl::body_ke(Index b) const {
  const Nodes& nd = model.nodes;
  const Body& body = model.bodies[b];
  Real k = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i)
    k += 0.5 * nd.mass[i] * (nd.vx[i] * nd.vx[i] + nd.vy[i] * nd.vy[i]);
  return k;
}

}  // namespace granfem
