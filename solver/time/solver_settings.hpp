// Typed settings of the explicit time loop (filled by pipelines/ or tests).
#pragma once
#include "solver/activity/activity_settings.hpp"
#include "solver/core/types.hpp"
#include "solver/elements/bulk_viscosity.hpp"
#include "solver/fidelity/fidelity_settings.hpp"

namespace granfem {

// Mass scaling kinds: none; uniform (every nodal mass times f, as
// commercial explicit codes do); selective (mass added to each body's
// deformation modes only, solver/time/selective_mass_scaling.hpp).
enum class MassScalingKind { none, uniform, selective };

struct MassScaling {
  MassScalingKind kind = MassScalingKind::none;
  // The step dt_safety x stable step is raised to this target [s] (nothing
  // is added when the natural step already reaches it); > 0 unless kind none.
  Real dt_target = 0;
};

struct SolverSettings {
  Real t_end = 0;                    // end time [s]
  Real dt_safety = 0.9;              // step = safety x stable step [-], in (0, 1]
  Real dt_fixed = 0;                 // [s]; > 0 requests this step (refused if above stable)
  Real damping_alpha = 0;            // mass-proportional damping C = alpha M [1/s] (paper eq. (1)-(4))
  Real hourglass_coefficient = 0.1;  // Flanagan-Belytschko stiffness coefficient [-]
  int threads = 0;                   // OpenMP threads; 0 = OpenMP's default
  Real energy_alarm = 0.05;          // stop when balance_error exceeds this [-]; 0 = off
  Step energy_check_interval = 100;  // steps between energy-balance checks (a ledger pass)
  // Stop when the stored energy (step-mean kinetic + strain + hourglass + contact)
  // exceeds this multiple of all the energy that entered (start value, work in,
  // dissipated) [-]; 0 = off. A stable mode's strain energy is at most
  // 1 / (1 - (w dt)^2/4) times its conserved (shadow) energy, about 7 at the
  // default safety factor; an unstable one grows ~12x per step at 1.2x the
  // critical step (amplification |lambda| = 3.5).
  Real energy_growth_alarm = 100;
  // Stability sweeps only: accept a dt_fixed above the stable step, so
  // that the blow-up itself is what the guards must catch. Never in production.
  bool allow_step_above_stable = false;
  // Quiescent grains advanced as rigid bodies, steps that jump between
  // contacts; off by default: the brute-force run is the reference.
  ActivitySettings activity;
  // Uniform mass scaling: > 0 scales every nodal mass so that the
  // step dt_safety x stable reaches this target [s]; 0 = off. The mass added
  // is reported (ExplicitSolver::added_mass_fraction, report.json).
  Real mass_scaling_dt = 0;
  // Mass scaling by kind. kind uniform with dt_target is the same as
  // mass_scaling_dt = dt_target; setting both is refused.
  MassScaling mass_scaling;
  // Where the CPU has AVX-512, the quad4_1pt kernel reads (x, y) pairs that the
  // fused node pass also writes (a coordinate mirror: one 16-byte load per
  // corner instead of two gathers). The same bits either way (test
  // SolverMirror.GivesTheBitsOfTheSeparateArrays); off only for that comparison.
  bool coordinate_mirror = true;
  // Bulk viscosity (solver/elements/bulk_viscosity.hpp): off unless a term is
  // set; bulk_viscosity_lsdyna is LS-DYNA's default.
  BulkViscosity bulk_viscosity;
  // Which model advances each grain (solver/fidelity/): fem (every element,
  // the default), modal or rigid (reduced_grains.hpp).
  FidelitySettings fidelity;
};

}  // namespace granfem
