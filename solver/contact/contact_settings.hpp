// Typed contact settings (filled by pipelines/ from JSON, or by tests).
// The contact law is composed from parts: normal penalty + optional normal
// damping + Coulomb friction with elastic slip (docs/CONVENTIONS.md, Registries).
#pragma once
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

// Coulomb friction with static/dynamic coefficients and exponential decay with
// slip speed (LS-DYNA *CONTACT: mu = mu_d + (mu_s - mu_d) exp(-decay |v_rel|)).
struct FrictionLaw {
  Real mu_static = 0;   // [-]
  Real mu_dynamic = 0;  // [-]
  Real decay = 0;       // exponential decay coefficient [s/m]
};

// Friction between two contact groups (symmetric). Groups are Model::group_names.
struct FrictionPair {
  Index group_a = 0, group_b = 0;
  FrictionLaw law;
};

struct ContactSettings {
  bool enabled = true;
  // Normal penalty k = scale x (lambda + mu) L^2 / A_e of the contacting
  // element (LS-DYNA's solid rule, boundary_extraction.hpp) [-]. 0.1 (LS-DYNA's
  // SLSFAC default) leaves the stable step of 64-quad grains unchanged
  // (contact bound 1.18x the elements', tests/unit/test_node_to_segment.cpp)
  // and keeps penetrations ~2 % of an element in a squeezed pile
  // (tests/verification/test_dense_pile.cpp).
  Real penalty_scale = 0.1;
  Real tangential_scale = 1.0;         // tangential (elastic-slip) penalty / normal penalty [-], >= 0
  Real damping_ratio = 0.0;            // normal contact damping, fraction of critical [-]
  Real skin = 0;                       // broad-phase skin [m]; 0 = automatic: half the mean boundary segment length
  std::vector<FrictionPair> friction;  // pairs not listed are frictionless; decay 0 = mu_static throughout
  bool record_pair_forces = false;     // keep per-body-pair resultants (force chains)
};

}  // namespace granfem
