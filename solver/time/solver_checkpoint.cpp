// Checkpoints of the explicit solver (explicit_solver.hpp: save_state,
// restore_state): everything the continuation depends on that is not public
// in Model, in a fixed field order.
#include "solver/core/errors.hpp"
#include "solver/core/state_blob.hpp"
#include "solver/time/explicit_solver_impl.hpp"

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
  w.put(static_cast<std::int64_t>(s.prescribed.size()));
  w.put(static_cast<std::uint8_t>(s.contact != nullptr));
  w.put(static_cast<std::uint8_t>(s.activity != nullptr));
  w.put(s.control.dt);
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
  w.put(s.energy.ledger);
  w.put(static_cast<std::uint8_t>(s.energy.ledger_started));
  w.put(s.energy.damping_sum);
  w.put(s.energy.damping_tail0);
  w.put(s.energy.reaction_sum);
  w.put(s.energy.reaction_tail0);
  w.put(s.energy.contact_friction);
  w.put(s.energy.contact_damping);
  w.put(s.energy.wall_work);
  w.put(s.energy.last_ledger_step);
  w.put(s.energy.deactivation_sum);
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
  r.expect(static_cast<std::int64_t>(s.prescribed.size()), "prescribed-node count");
  r.expect(static_cast<std::uint8_t>(s.contact != nullptr), "contact on/off");
  r.expect(static_cast<std::uint8_t>(s.activity != nullptr), "activity on/off");
  r.expect(s.control.dt, "time step dt [s]");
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
  r.get(t.energy.ledger);
  t.energy.ledger_started = r.get<std::uint8_t>() != 0;
  r.get(t.energy.damping_sum);
  r.get(t.energy.damping_tail0);
  r.get(t.energy.reaction_sum);
  r.get(t.energy.reaction_tail0);
  r.get(t.energy.contact_friction);
  r.get(t.energy.contact_damping);
  r.get(t.energy.wall_work);
  r.get(t.energy.last_ledger_step);
  r.get(t.energy.deactivation_sum);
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
  t.energy.growth_floor = s.energy.growth_floor;  // from the model, not saved
  s.energy = t.energy;
  s.counters = t.counters;
  s.quiescent_nodes_stale = t.quiescent_nodes_stale;
  s.activity_generation = t.activity_generation;
  s.mirror.invalidate();  // the restored positions are not in the mirror
  // Forces valid means f^n at x^n is in model.nodes.fx/fy: the caller restored
  // them with the positions (the corner forces are not needed: the next step
  // gathers nothing, and a ledger pass recomputes them bit for bit).
}

}  // namespace granfem
