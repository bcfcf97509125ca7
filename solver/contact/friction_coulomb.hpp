// Coulomb friction with static/dynamic coefficients decaying exponentially with
// slip speed, regularised by elastic slip (a tangential penalty spring with a
// return map onto the Coulomb cone).
//
//   mu(v) = mu_d + (mu_s - mu_d) exp(-decay |v|)
//     (LS-DYNA Keyword Manual, *CONTACT card 2: FS, FD, DC)
//   trial:  f_t* = f_t^old - k_t v_t dt                 (elastic predictor)
//   cap:    |f_t| <= mu f_n, f_t = mu f_n f_t*/|f_t*|   (radial return)
// (Wriggers, Computational Contact Mechanics, sec. 5.2, penalty regularised
// Coulomb law; LAMMPS GRANULAR "mindlin" history spring with the same cap.)
// The spring stores f_t^2 / (2 k_t). The dissipation of a step is what the
// slip's work put into the contact less what the spring kept. Central
// differences see the work of a force sequence as the trapezoid of consecutive
// force values over the displacement between them (the shadow kinetic energy
// (1/2) m v^{n-1/2}.v^{n+1/2} changes by (1/2)(F^n + F^{n+1}).dx), so with the
// slip s = -v_t dt = (f_t* - f_t^old) / k_t:
//   D = (1/2)(f_t^old + f_t) s - [f_t^2 / (2 k_t) - (f_t^old)^2 / (2 k_t^old)]
//     = (1/2)(f_t^old + f_t)(f_t* - f_t) / k_t + (1/2)(f_t^old)^2 (1/k_t^old - 1/k_t).
// It is 0 in stick at a fixed k_t, the cap's plastic slip when sliding at a
// fixed cap, and it also books what a shrinking cap (a falling normal force)
// and a change of spring (a new master face) release: the ledger closes with
// it step by step. (The cap law alone, mu f_n (|f_t*| - mu f_n) / k_t, left
// the energy a falling normal force released out of every term.)
#pragma once
#include <cmath>

#include "solver/contact/contact_settings.hpp"
#include "solver/core/types.hpp"

namespace granfem {

// [in] law, slip speed |v_t| [m/s]. Returns mu [-].
inline Real friction_coefficient(const FrictionLaw& law, Real slip_speed) {
  if (law.decay <= 0 || law.mu_static == law.mu_dynamic) return law.mu_static > 0 ? law.mu_static : law.mu_dynamic;
  return law.mu_dynamic + (law.mu_static - law.mu_dynamic) * std::exp(-law.decay * std::abs(slip_speed));
}

// A slot's contact history: the elastic-slip force and the spring holding it
// (the stored energy is ft^2 / (2 kt); kt = 0: none held), and the normal
// penalty the contact has used since its onset (0: open).
struct SlipHistory {
  Real ft = 0;  // [N/m]
  Real kt = 0;  // [N/m per m]
  Real k = 0;   // [N/m per m]
};

// Energy the history's spring holds [J/m].
inline Real slip_energy(const SlipHistory& h) { return h.kt > 0 ? h.ft * h.ft / (2 * h.kt) : 0.0; }

struct TangentialResponse {
  Real ft = 0;          // tangential force on the slave along the contact tangent [N/m]
  Real dissipated = 0;  // friction work dissipated over this step [J/m]
  Real stored = 0;      // elastic-slip spring energy ft^2 / (2 k_t) [J/m]
  bool slipping = false;
};

// [in] old: the history of the last step; kt: tangential stiffness now
// [N/m per m] (> 0); vt: relative tangential velocity of the slave [m/s];
// dt [s]; mu [-]; fn: normal force magnitude >= 0 [N/m].
inline TangentialResponse coulomb_elastic_slip(const SlipHistory& old, Real kt, Real vt, Real dt, Real mu, Real fn) {
  TangentialResponse r;
  const Real ft_old = old.ft;
  const Real trial = ft_old - kt * vt * dt;
  const Real cap = mu * fn;
  if (std::abs(trial) <= cap) {
    r.ft = trial;
  } else {
    r.ft = trial > 0 ? cap : -cap;
    r.slipping = true;
  }
  r.dissipated = 0.5 * (ft_old + r.ft) * (trial - r.ft) / kt;
  if (old.kt > 0 && old.kt != kt) r.dissipated += 0.5 * ft_old * ft_old * (1 / old.kt - 1 / kt);
  r.stored = r.ft * r.ft / (2 * kt);
  return r;
}

}  // namespace granfem
