// The energy ledger: every term the balance needs, accumulated by
// the kernels and the time loop. The balance error is a first-class output and
// an instability alarm.
#pragma once
#include <algorithm>
#include <cmath>

#include "solver/core/types.hpp"

namespace granfem {

struct EnergyLedger {
  Real kinetic = 0;              // (1/2) sum m v^2 at the current step [J/m]
  Real internal = 0;             // elastic strain energy [J/m]
  Real hourglass = 0;            // hourglass-control energy [J/m]
  Real contact = 0;              // penalty (contact spring) energy stored now [J/m]
  Real friction_dissipated = 0;  // cumulative [J/m]
  Real damping_dissipated = 0;   // cumulative, mass-proportional and contact damping [J/m]
  Real deactivation = 0;         // cumulative elastic energy dropped by quiescent grains [J/m]
  Real external_work = 0;        // cumulative work of walls, prescribed velocities, loads [J/m]
  Real initial_total = 0;        // E_kin + E_int + ... at t = 0 [J/m]
  Real max_energy_seen = 0;      // largest of the magnitudes above seen so far [J/m]
  // Instability indicator, not a balance term: (1/2) sum m |v_bar|^2 with the
  // step-mean velocity v_bar = (v^{n-1/2} + v^{n+1/2}) / 2 [J/m]. `kinetic` is the
  // central-difference (shadow) form (1/2) sum m v^{n-1/2}.v^{n+1/2}, which a
  // linear system conserves exactly even while it blows up; this one grows.
  Real kinetic_step_mean = 0;
  // Cumulative, bulk viscosity (the elements' and the sleeping grains' modal
  // damping) [J/m]. Last: a checkpoint of layout 2 holds the fields above it.
  Real bulk_viscosity_dissipated = 0;

  // Sum of stored and dissipated energy minus work in, minus the start value.
  Real imbalance() const {
    return kinetic + internal + hourglass + contact + friction_dissipated + damping_dissipated +
           bulk_viscosity_dissipated + deactivation - external_work - initial_total;
  }
  // |imbalance| relative to the largest energy seen (0 when nothing moved).
  Real balance_error() const { return max_energy_seen > 0 ? std::abs(imbalance()) / max_energy_seen : 0.0; }
  void note_magnitudes() {
    for (Real e : {kinetic, internal, hourglass, contact, friction_dissipated, damping_dissipated,
                   bulk_viscosity_dissipated, deactivation, std::abs(external_work), initial_total})
      max_energy_seen = std::max(max_energy_seen, std::abs(e));
  }
};

}  // namespace granfem
