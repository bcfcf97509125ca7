// Checkpoints of the explicit solver (explicit_solver.hpp: save_state,
// restore_state): everything the continuation depends on that is not public
// in Model, in a fixed field order.
#include <array>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "solver/core/errors.hpp"
#include "solver/core/state_blob.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {
namespace {
constexpr char kSolverMagic[9] = "GFSOLVR1";
// 2: the walls' work tail (wall_work_step, wall_tail0); 3: bulk viscosity (its
// ledger term, running sums and per-block W arrays); 4: the reduced-order
// grains' section and the element grains' grain-step count; 5: bulk
// viscosity's step check (what it saw so far). Layout 2 is
// still read: its ledger lacks the last field, bulk_viscosity_dissipated (0 then).
constexpr std::uint32_t kSolverVersion = 5;
constexpr std::uint32_t kOldestSolverVersion = 2;
static_assert(offsetof(EnergyLedger, bulk_viscosity_dissipated) + sizeof(Real) == sizeof(EnergyLedger),
              "a layout-2 checkpoint's ledger is the ledger without its last field");

// The ledger as layout `version` holds it.
template <class F>
void ledger_field(EnergyLedger& l, std::uint32_t version, F&& f) {
  if (version >= 3) {
    f(l);
    return;
  }
  std::array<char, offsetof(EnergyLedger, bulk_viscosity_dissipated)> head;
  f(head);
  std::memcpy(static_cast<void*>(&l), head.data(), head.size());  // trivially copyable
  l.bulk_viscosity_dissipated = 0;
}

// The state a checkpoint carries, in blob order: f(field) for each (flags as
// one byte each). The same list writes and reads it.
template <class State, class F>
void for_each_saved(State& s, F&& f, std::uint32_t version = kSolverVersion) {
  // Time base and step.
  f(s.step);
  f(s.t_base);
  f(s.step_base);
  f(s.next_stop);
  // Forces of the current state: valid when a ledger pass computed them (the
  // next step then reuses model.nodes.fx/fy instead of recomputing, and the
  // contact system was called for this state already).
  f(s.forces_valid);
  f(s.forces_have_energy);
  f(s.elem_energy.internal);  // read by the activity check's cell energy
  f(s.elem_energy.hourglass);
  f(s.contact_stored);
  // Ledger and its running sums.
  if constexpr (std::is_const_v<State>)
    f(s.energy.ledger);
  else
    ledger_field(s.energy.ledger, version, f);
  f(s.energy.ledger_started);
  f(s.energy.damping_sum);
  f(s.energy.damping_tail0);
  f(s.energy.reaction_sum);
  f(s.energy.reaction_tail0);
  f(s.energy.contact_friction);
  f(s.energy.contact_damping);
  f(s.energy.wall_work);
  f(s.energy.wall_work_step);
  f(s.energy.wall_tail0);
  f(s.energy.last_ledger_step);
  f(s.energy.deactivation_sum);
  f(s.counters);
  f(s.quiescent_nodes_stale);
  f(s.activity_generation);
  if (version >= 3) {  // bulk viscosity's running sums (its W arrays follow, per block)
    f(s.energy.bulk_sum);
    f(s.energy.bulk_tail0);
    f(s.bulk_step);
  }
  if (version >= 4) f(s.fem_grain_steps);
  if (version >= 5) f(s.bulk_check);
}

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
  for_each_saved(s, [&](const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, bool>)
      w.put(static_cast<std::uint8_t>(v));
    else
      w.put(v);
  });
  for (const BulkViscosityBlock& b : s.bulk) {
    w.put_vector(b.prev);
    w.put_vector(b.cur);
  }
  // The components' own sections.
  std::vector<char> part;
  if (s.activity) s.activity->save_state(part);
  w.put_bytes(part);
  part.clear();
  if (s.contact) s.contact->save_state(part);
  w.put_bytes(part);
  part.clear();
  if (s.reduced) s.reduced->save_state(part);
  w.put_bytes(part);
  w.put_vector(s.wall_impulse);
}

void ExplicitSolver::restore_state(const std::vector<char>& in) {
  Impl& s = *impl_;
  StateReader r(in, kSolverMagic, kOldestSolverVersion, kSolverVersion, "solver state");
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
  for_each_saved(
      t,
      [&](auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, bool>)
          v = r.get<std::uint8_t>() != 0;
        else
          r.get(v);
      },
      r.version());
  std::vector<BulkViscosityBlock> bulk = s.bulk;  // layout 2: no W (a run without bulk viscosity)
  if (r.version() >= 3)
    for (BulkViscosityBlock& b : bulk) {
      r.get_vector(b.prev, "bulk viscosity W_{n-1}", static_cast<std::int64_t>(b.prev.size()));
      r.get_vector(b.cur, "bulk viscosity W_n", static_cast<std::int64_t>(b.cur.size()));
    }
  std::vector<char> activity_blob, contact_blob, reduced_blob;
  r.get_bytes(activity_blob, "activity section");
  r.get_bytes(contact_blob, "contact section");
  std::vector<WallResultant> wall_impulse;
  if (r.version() >= 4) {
    r.get_bytes(reduced_blob, "reduced-grain section");
    r.get_vector(wall_impulse, "wall impulses");
  }
  if (s.reduced && reduced_blob.empty())
    throw Error("solver state: the checkpoint has no reduced-grain section, but this run has reduced grains");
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
  if (s.reduced) s.reduced->restore_state(reduced_blob);

  s.step = t.step;
  s.t_base = t.t_base;
  s.step_base = t.step_base;
  s.next_stop = t.next_stop;
  s.forces_valid = t.forces_valid;
  s.forces_have_energy = t.forces_have_energy;
  s.elem_energy = t.elem_energy;
  s.contact_stored = t.contact_stored;
  t.energy.growth_floor = s.energy.growth_floor;  // from the model, not saved
  t.energy.drive_energy = s.energy.drive_energy;
  s.energy = t.energy;
  s.counters = t.counters;
  s.fem_grain_steps = t.fem_grain_steps;
  s.wall_impulse = std::move(wall_impulse);
  s.quiescent_nodes_stale = t.quiescent_nodes_stale;
  s.activity_generation = t.activity_generation;
  s.bulk = std::move(bulk);
  s.bulk_step = r.version() >= 3 ? t.bulk_step : -1;
  s.bulk_check = t.bulk_check;  // layout < 5: nothing seen yet
  s.mirror.invalidate();  // the restored positions are not in the mirror
  // Forces valid means f^n at x^n is in model.nodes.fx/fy: the caller restored
  // them with the positions (the corner forces are not needed: the next step
  // gathers nothing, and a ledger pass recomputes them bit for bit).
}

}  // namespace granfem
