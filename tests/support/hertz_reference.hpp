// Analytic references of 2D (plane-strain) Hertz contact, shared by the
// verification tests and the accuracy benchmark so that both judge the solver
// against the same formulas (Johnson, Contact Mechanics, 1985):
//  - two equal cylinders pressed by P per unit length: half-width, approach
//    (eq. 5.36) and its inverse, and the contact duration of a head-on impact
//    integrated from the force-approach law;
//  - the stresses on the axis below a cylinder on a flat (eq. 4.49) as von
//    Mises per p0, and its maximum over depth;
//  - graded 1D coordinates for the refined Hertz meshes.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::hertz {

constexpr Real kPi = 3.14159265358979323846;

struct Cylinders {
  Real R, E, nu;                                          // radius [m], Young's modulus [Pa], Poisson's ratio [-]
  Real estar() const { return E / (2 * (1 - nu * nu)); }  // combined plane-strain modulus [Pa]
  Real half_width(Real P) const { return std::sqrt(4 * P * (R / 2) / (kPi * estar())); }
  Real approach(Real P) const {  // Johnson eq. (5.36), two equal cylinders [m]
    if (P <= 0) return 0;
    return 2 * P * (1 - nu * nu) / (kPi * E) * (2 * std::log(4 * R / half_width(P)) - 1);
  }
  Real force(Real delta) const {  // inverse of approach() by bisection [N/m]
    if (delta <= 0) return 0;
    Real lo = 0, hi = 1;
    while (approach(hi) < delta) hi *= 2;
    for (int i = 0; i < 200; ++i) {
      const Real mid = 0.5 * (lo + hi);
      (approach(mid) < delta ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  // Contact duration of m_eff delta'' = -P(delta) from delta = 0 at closing
  // speed v [s] (velocity Verlet; the step 1e-10 s is ~1e-5 of the ~1e-5 s
  // duration). [out] peak_force: the largest P reached [N/m] (optional).
  Real contact_duration(Real m_eff, Real v, Real* peak_force = nullptr) const {
    Real d = 0, vel = v, t = 0, acc = 0, peak = 0;
    const Real h = 1e-10;
    while (true) {
      const Real v_half = vel + 0.5 * h * acc;
      d += h * v_half;
      t += h;
      if (d <= 0) break;
      const Real P = force(d);
      peak = std::max(peak, P);
      acc = -P / m_eff;
      vel = v_half + 0.5 * h * acc;
    }
    if (peak_force) *peak_force = peak;
    return t;
  }
};

// Von Mises on the axis below a cylinder on a flat, per p0, at depth z/a = s
// (Johnson eq. 4.49, plane strain: sigma_y = nu (sigma_x + sigma_z)).
inline Real axis_von_mises(Real s, Real nu) {
  const Real r = std::sqrt(1 + s * s);
  const Real sx = -((1 + 2 * s * s) / r - 2 * s);
  const Real sz = -1 / r;
  const Real sy = nu * (sx + sz);
  return std::sqrt(0.5 * ((sx - sy) * (sx - sy) + (sy - sz) * (sy - sz) + (sz - sx) * (sz - sx)));
}

// Maximum of axis_von_mises over the depths ds, 2 ds, ..., n ds.
// [out] depth: where it is (z/a).
inline Real axis_von_mises_max(Real nu, Real ds, int n, Real& depth) {
  Real best = 0;
  for (int i = 1; i <= n; ++i) {
    const Real s = i * ds;
    const Real v = axis_von_mises(s, nu);
    if (v > best) {
      best = v;
      depth = s;
    }
  }
  return best;
}

// Graded 1D coordinates from 0: spacing h up to `fine`, then growing by `g`
// per cell up to `end` (the last cell absorbs the remainder) [m].
inline std::vector<Real> graded(Real h, Real fine, Real end, Real g) {
  std::vector<Real> c = {0};
  while (c.back() + h <= fine * (1 + 1e-9)) c.push_back(c.back() + h);
  Real step = h;
  while (c.back() < end) {
    step *= g;
    if (c.back() + 1.5 * step >= end) {
      c.push_back(end);
      break;
    }
    c.push_back(c.back() + step);
  }
  return c;
}

}  // namespace granfem::hertz
