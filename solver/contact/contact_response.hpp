// The contact law of one active contact, composed from parts (docs/CONVENTIONS.md,
// Registries):
// normal penalty + optional normal damping (fraction of critical) + Coulomb
// friction with elastic slip. Shared by node-to-segment and node-to-wall
// contacts, so both obey exactly the same law.
//
//   f_pen = k p                         penalty, p = penetration >= 0
//   f_dmp = -c v_d, c = 2 zeta sqrt(k m_eff)   (critical damping of the
//           contact oscillator m_eff x'' + c x' + k x = 0); v_d the damped
//           normal velocity: the node's v_n, or the bodies' (DashpotVelocity)
//   f_n   = max(0, f_pen + f_dmp)       contacts push, never pull
//   f_t   = Coulomb elastic slip with mu(|v_t|), capped at mu f_n
#pragma once
#include <cmath>

#include "solver/contact/friction_coulomb.hpp"
#include "solver/core/types.hpp"

namespace granfem {

struct ContactResponse {
  Real fn = 0;                   // normal force on the slave, along +n [N/m]
  Real ft = 0;                   // tangential force on the slave, along +t [N/m]
  Real stored = 0;               // penalty + elastic-slip energy [J/m]
  Real friction_dissipated = 0;  // this step [J/m]
  Real damping_dissipated = 0;   // this step [J/m]
  Real fd = 0;                   // the body dashpot's part of fn, fn - f_pen (node dashpot: 0) [N/m]
};

// [in] p: penetration >= 0 [m]; k: normal penalty [N/m per m]; kt: tangential
// penalty [N/m per m]; vn, vt: relative velocity of the slave against the
// master along n and t (t-dt/2) [m/s]; vd: the normal velocity the dashpot
// damps (vn, or the bodies' relative normal velocity) [m/s]; m_eff: effective mass [kg/m] (0 = no
// damping); zeta: damping fraction of critical [-]; law: friction law;
// hist: the slot's elastic-slip history of the last step; dt [s].
inline ContactResponse contact_response(Real p, Real k, Real kt, Real vn, Real vt, Real vd, Real m_eff, Real zeta,
                                        const FrictionLaw& law, bool has_friction, const SlipHistory& hist, Real dt) {
  ContactResponse r;
  const Real f_pen = k * p;
  Real fn = f_pen;
  if (zeta > 0 && m_eff > 0) {
    const Real c = 2 * zeta * std::sqrt(k * m_eff);
    fn = std::max(Real(0), f_pen - c * vd);
    // The damping force's work on the nodes' relative motion, -(f_n - f_pen)
    // v_n dt: >= 0 for the node dashpot (vd = vn: it opposes the normal
    // relative velocity); for the body dashpot the nodes' vn differs from the
    // bodies' by their vibration, and the work is booked as done.
    r.damping_dissipated = -(fn - f_pen) * vn * dt;
  }
  r.fn = fn;
  r.stored = 0.5 * k * p * p;
  if (has_friction && kt > 0) {
    const Real mu = friction_coefficient(law, vt);
    const TangentialResponse tr = coulomb_elastic_slip(hist, kt, vt, dt, mu, fn);
    r.ft = tr.ft;
    r.stored += tr.stored;
    r.friction_dissipated = tr.dissipated;
  }
  return r;
}

}  // namespace granfem
