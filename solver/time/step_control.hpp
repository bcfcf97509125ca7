// Time-step control and mass scaling. The stable step of undamped central
// differences is 2 / omega_max (the highest frequency of the system); by the
// element eigenvalue inequality the assembled omega_max is at most the largest
// element's, so the elements' stable step is the minimum over elements of
// 2 / omega_max (elements/element_reference.cpp), and the contact penalty adds
// its own limit (ContactSystem::stable_step_limit). Mass scaling raises the elements' step
// towards a target: uniformly (every nodal mass times f) or selectively (the
// deformation modes only, selective_mass_scaling.hpp).
#pragma once
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "solver/contact/contact_system.hpp"
#include "solver/core/types.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/fidelity/reduced_grains.hpp"
#include "solver/model/model.hpp"
#include "solver/time/central_difference.hpp"
#include "solver/time/selective_mass_scaling.hpp"
#include "solver/time/solver_settings.hpp"

namespace granfem {

struct StepControl {
  std::vector<Real> block_dt;                // 2 / omega_max per block [s]
  Index ctrl_block = -1, ctrl_element = -1;  // the element that sets the elements' step
  Real stable_dt = 0;                        // elements' (and contact's) stable step, before the safety factor [s]
  Real elements_dt = 0;                      // the elements' part of it [s]
  Real dt = 0;                               // the step in use [s]
  CentralDifferenceCoefficients cd;
  Real added_mass_fraction = 0;  // mass scaling: added mass / physical mass [-]
  std::unique_ptr<SelectiveMassScaling> sms;

  // The elements' stable step, per block and overall, with its element;
  // bulk: bulk viscosity's per-block state (nullptr or empty: none), whose
  // linear term lowers each element's step to its damped limit.
  // skip (per block, per element; nullptr: none): elements left out (those
  // of reduced-order grains, whose step is the retained modes').
  void set_element_limit(const std::vector<ElementReference>& refs,
                         const std::vector<BulkViscosityBlock>* bulk = nullptr,
                         const std::vector<std::vector<std::uint8_t>>* skip = nullptr);
  // The reduced grains' retained modes, 2 / omega_K [s] (infinity: none).
  void add_mode_limit(Real modes_stable_dt);
  Real modes_dt = std::numeric_limits<Real>::infinity();
  Real bulk_factor = 1;  // the controlling element's damped-limit factor [-]
  // Uniform or selective mass scaling as the settings ask (masses and inverse
  // masses scaled in place). Throws Error for contradictory settings.
  void scale_masses(Model& model, const SolverSettings& settings, std::vector<Real>& inv_mass);
  // The contact penalty's limit, of the scaled system when masses are scaled.
  // reduced (nullptr: none): its grains' boundary nodes count with the
  // effective mass of their few coordinates, engaged_nodes of them at once.
  void add_contact_limit(const Model& model, const ContactSystem& contact, const ReducedGrains* reduced = nullptr,
                         Real engaged_nodes = 1);
  // dt: dt_fixed (refused above the stable step unless allowed) or
  // dt_safety x stable; and the update's coefficients. Throws StabilityError, Error.
  void choose_step(const SolverSettings& settings);
  // What sets the stable step, in words: the controlling element (its body
  // and grain shape) and its 2 / omega_max, or the contact penalty's bound.
  std::string limited_by(const Model& model) const;
};

}  // namespace granfem
