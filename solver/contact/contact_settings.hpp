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

// What velocity the normal dashpot of a pair damps (contact_response.hpp).
//   node  the slave node's velocity against the master surface's (the
//         classical penalty dashpot). It feeds back on the node's own mass:
//         with the node's highest frequency omega (elements + penalty), the
//         velocity-lagged central difference is stable only for
//         (omega dt)^2 + 2 c dt / m <= 4, i.e. omega dt <= 2 (sqrt(1 + xi^2)
//         - xi) with xi = c / (2 m omega) (the critical step with damping,
//         Belytschko, Liu & Moran, Nonlinear Finite Elements for Continua and
//         Structures (2000), ch. 6),
//         which leaves c dt / m ~ 0.4 at dt_safety 0.9: zeta ~ 8 against a
//         wall and 1 to 2 between grains, e >= 0.55 / 0.87 on the paper's grain.
//   body  the relative velocity of the two bodies' boundary mass centres (a
//         rigid wall's own velocity for a wall): the dashpot of rigid-particle
//         discrete elements (Cundall & Strack, Geotechnique 29 (1979) 47),
//         which reads the grain's motion, not a node's. Its force changes that
//         velocity by c dt / M_boundary per step (M_boundary: a grain's
//         boundary-node mass, tens of node masses), so any ratio in use is
//         stable, and a meshed grain reaches e = 0.5 and below. It does not
//         see spin: exact for round grains, whose contact normal passes
//         through the centre; a non-round grain's spin is not damped.
enum class DashpotVelocity { node, body };

// Normal damping between two contact groups (symmetric), in place of the
// scene's damping_ratio (restitution calibration,
// solver/time/restitution_calibration.hpp).
struct DampingPair {
  Index group_a = 0, group_b = 0;
  Real ratio = 0;  // fraction of critical, c = 2 ratio sqrt(k m_eff) [-]
  DashpotVelocity velocity = DashpotVelocity::body;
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
  std::vector<DampingPair> damping;    // pairs not listed: damping_ratio, node dashpot
  bool record_pair_forces = false;     // keep per-body-pair resultants (force chains)
};

}  // namespace granfem
