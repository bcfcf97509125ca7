// The running sums behind the energy ledger (explicit_solver.cpp has the
// exact discrete balance): the damping and prescribed-velocity work summed
// over the steps with their start tails, the contact terms, the energy
// dropped by quiescent grains; record() turns them and one pass's state terms
// into the ledger, and alarm() says whether it shows an instability.
#pragma once
#include <string>

#include "solver/core/types.hpp"
#include "solver/elements/corotational_kernel.hpp"
#include "solver/energy/energy_ledger.hpp"
#include "solver/model/model.hpp"
#include "solver/time/solver_settings.hpp"

namespace granfem {

struct EnergyAccumulators {
  EnergyLedger ledger;
  bool ledger_started = false;
  Real damping_sum = 0, damping_tail0 = 0;                        // mass-proportional damping [J]
  Real reaction_sum = 0, reaction_tail0 = 0;                      // prescribed-velocity work [J]
  Real contact_friction = 0, contact_damping = 0, wall_work = 0;  // from contact [J]
  // The walls' work of the step that starts at the current state, F^n . v dt
  // (booked in wall_work when the contact forces are computed); at state n
  // only its first half is done, as for the prescribed nodes' reaction tail.
  Real wall_work_step = 0, wall_tail0 = 0;  // [J]
  Step last_ledger_step = -1;
  Real deactivation_sum = 0;  // elastic energy dropped by deactivations [J]
  // Bulk viscosity's dissipation: the element kernels' central-difference
  // work -dt/2 (W_n + W_{n-1}) : F_dot summed over the steps (its first
  // step's v^{-1/2} half is the start tail), plus what the sleeping grains'
  // modal damping took from their kept vibration [J].
  Real bulk_sum = 0, bulk_tail0 = 0;
  // Below this stored energy the growth and balance alarms stay silent: 1e-18 M c^2, the
  // energy of a strain of ~1e-9 in the whole model. A run that starts at rest
  // (a jammed packing, a lone element) has a budget of round-off, and its
  // round-off energies are not an instability; a real one grows ~12x per step
  // and passes this floor within a few steps of reaching any physical level.
  Real growth_floor = 0;  // [J]
  // The balance alarm judges the imbalance against the larger of the largest
  // energy seen and the drive energy (1/2) M U^2, U the fastest wall,
  // prescribed or initial speed: each contact onset commits an O(k (v dt)^2)
  // error (up to k (v dt)^2 / 8 for a node met at constant closing speed v:
  // the penalty force switches on between two steps), which is a large share
  // of the energies seen while a cell starting from rest has just begun to
  // move, and a negligible one of the flow's energy scale.
  Real drive_energy = 0;  // [J]
  // Sets growth_floor and drive_energy (U: the fastest boundary or initial
  // node speed) from the model's masses, materials and speeds.
  void set_scales(const Model& model);

  // The ledger at step n from one pass's terms: the kinetic energy (central-
  // difference form) and its step-mean form, the damping and reaction tails
  // dt/2 g_n . v^{n-1/2} [J], the element energies and the contact energy
  // stored now. The first pass fixes the start tails and the initial total.
  // bulk_tail: the tail dt/2 g_n . v^{n-1/2} of a viscous force averaged
  // over the half steps that books in bulk_sum (reduced grains' modal damping).
  void record(Real kinetic, Real kinetic_mean, Real damping_tail, Real reaction_tail,
              const corotational::Energies& elements, Real contact_stored, Step n, Real bulk_tail = 0);

  // An alarm of the ledger as it stands: a term not finite, unstable growth,
  // or a balance error above the alarm (SolverSettings). Empty when none;
  // with_body: the caller should name the body that holds the most kinetic energy.
  struct Alarm {
    std::string what;
    bool with_body = false;
  };
  Alarm alarm(const SolverSettings& settings, Real dt) const;
};

}  // namespace granfem
