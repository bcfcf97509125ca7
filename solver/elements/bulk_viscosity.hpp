// Bulk viscosity: a pressure from the element's volumetric strain rate that
// damps the ringing of the highest element frequencies, as explicit codes add
// it to every solid element by default (LS-DYNA *CONTROL_BULK_VISCOSITY,
// Hallquist, LS-DYNA Theory Manual, "Artificial Bulk Viscosity"; Abaqus/Explicit
// "linear bulk viscosity ... to damp ringing in the highest element frequency"):
//
//   q = rho l (Q1^2 l min(eps_v_dot, 0)^2 - Q2 c eps_v_dot)      [Pa]
//
// eps_v_dot = tr(D) = J_dot / J the volumetric strain rate [1/s], l = sqrt of
// the current element area [m], c the dilatational wave speed sqrt((lambda +
// 2 mu) / rho) of the plane mode [m/s], rho the density. q is a pressure,
// positive in compression: the Cauchy stress used for the forces is
// sigma - q I. The quadratic (von Neumann-Richtmyer) term acts in compression
// only; the linear term acts in both signs of the rate, as Abaqus/Explicit's
// does (LS-DYNA applies both in compression only): a ringing mode is damped over
// its whole cycle, so the linear term is a fixed fraction of critical damping
// of the element's dilatational mode, which is what the modal damping of
// sleeping grains reproduces (solver/activity/grain_modes.hpp).
//
// In the total co-rotational kernels (corotational_kernel.hpp) the pressure
// enters the first Piola stress as P_q = J sigma_q F^-T = -q cof(F),
// cof(F) = J F^-T = [[F22, -F21], [-F12, F11]]; J_dot = cof(F) : F_dot with
// F_dot = sum_a v_a (x) grad_X N_a from the velocities v^{n-1/2}.
//
// The work it does is booked in central-difference form like every other
// non-conservative force (explicit_forces.cpp): the element's corner forces
// g_n = -w P_q^n grad_X N do dt/2 g_n . (v^{n-1/2} + v^{n+1/2}) over a step, and
// sum_a g_a . v_a = -w P_q : F_dot, so the kernel of step n books
// -dt/2 (W_n + W_{n-1}) : F_dot^{n-1/2}, W_n = -w P_q^n kept per element
// (its g_{n-1} . v^{n-1/2} half is the previous step's).
#pragma once
#include <cmath>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/elements/element_reference.hpp"

namespace granfem {

// Settings (the config's solver.bulk_viscosity). Both zero: off, and the
// kernels take exactly the path they take without bulk viscosity.
struct BulkViscosity {
  Real quadratic = 0;  // Q1 [-] (LS-DYNA default 1.5)
  Real linear = 0;     // Q2 [-] (LS-DYNA default 0.06; Abaqus/Explicit b1 = 0.06)
  bool on() const { return quadratic != 0 || linear != 0; }
};

// LS-DYNA's defaults (*CONTROL_BULK_VISCOSITY: Q1 = 1.5, Q2 = 0.06).
inline constexpr BulkViscosity bulk_viscosity_lsdyna{1.5, 0.06};

// The stable step of an element with bulk viscosity (LS-DYNA Theory Manual,
// "Time Step Control": dt = l / (Q + sqrt(Q^2 + c^2)), Q = Q1^2 l |eps_v_dot| +
// Q2 c in compression) as a factor on the undamped step l / c:
// dt / (l / c) = 1 / (xi + sqrt(1 + xi^2)) = sqrt(1 + xi^2) - xi, xi = Q / c.
// It is the damped central-difference limit (2 / omega)(sqrt(1 + xi^2) - xi)
// for the damping ratio xi (Belytschko, Liu & Moran, Nonlinear FE, 6.2.3).
// The solver applies it to each element's own 2 / omega_max with the linear
// term's ratio of that mode, xi = Q2 omega_max l / (2 c)
// (bulk_viscosity_damping_ratio, step_control.cpp): LS-DYNA's Q2 when
// 2 c / omega_max = l, and larger for a slender element, whose l = sqrt(area)
// is far above its thin size (a quad of aspect 1e-6 has xi ~ 60 and inverts at
// the undamped step). The quadratic term's Q1^2 l |eps_v_dot| / c depends on
// the run's compression rates (2.7e-5 at most in a 1 m/s impact of two steel
// disks): it is checked as the run goes (bulk_viscosity_step.hpp).
// [in] xi: the damping ratio [-].
inline Real bulk_viscosity_step_factor(Real xi) { return std::sqrt(1 + xi * xi) - xi; }

// The linear term's damping ratio of one element's uniaxial-strain mode
// (elastic stiffness lambda + 2 mu = rho c^2): xi(omega) = Q2 omega l / (2 c),
// which is Q2 at the element's highest frequency 2 c / l (Abaqus/Explicit's
// "fraction of critical damping of the highest element frequency"). A grain's
// modes have their own ratios from its element matrices
// (add_modal_damping, solver/activity/grain_modes.hpp).
inline Real bulk_viscosity_damping_ratio(Real q2, Real omega, Real l, Real c) { return q2 * omega * l / (2 * c); }

namespace corotational {

// Bulk viscosity's per-block inputs to the kernels. Slot k (0..3 for the
// components 11, 12, 21, 22) of integration point p of element e is
// [(p * 4 + k) * n + e] in prev and cur.
struct BulkKernelView {
  const Real* vx;     // node velocities v^{n-1/2} [m/s]
  const Real* vy;     // [m/s]
  const Real* area0;  // reference element area [e] [m^2]
  const Real* prev;   // W_{n-1} = -w P_q of the previous step [N m]
  Real* cur;          // [out] W_n [N m]
  Real rho_q1sq;      // rho Q1^2 [kg/m^3]
  Real rho_q2c;       // rho Q2 c [kg/(m^2 s)]
};

// min(a, 0), as one IEEE operation on both value types (simd::min0 for Real8
// returns a where a < 0, else 0: the same bits).
inline Real min0(Real a) { return a < 0.0 ? a : 0.0; }

// Bulk viscosity at one integration point. [in] F, F_dot (from v^{n-1/2}) and
// det F; area0 [m^2]; w: weight times thickness [m^3]; prev: W_{n-1}.
// [out] cur: W_n = w q cof(F); [in,out] p11..p22 (-w P) get W_n added.
// Returns (W_n + W_{n-1}) : F_dot [W], of which the step dissipates -dt/2.
template <class V>
[[gnu::always_inline]] inline V bulk_viscosity_point(V f11, V f12, V f21, V f22, V d11, V d12, V d21, V d22, V det,
                                                     V area0, V w, Real rho_q1sq, Real rho_q2c, const V (&prev)[4],
                                                     V (&cur)[4], V& p11, V& p12, V& p21, V& p22) {
  using std::sqrt;
  const V jdot = f22 * d11 - f21 * d12 - f12 * d21 + f11 * d22;  // cof(F) : F_dot = dJ/dt
  const V rate = jdot / det;                                     // eps_v_dot = J_dot / J [1/s]
  const V l = sqrt(det * area0);                                 // sqrt of the current area [m]
  const V m = min0(rate);                                        // compression only (quadratic term)
  const V q = l * (rho_q1sq * (l * (m * m)) - rho_q2c * rate);   // [Pa], positive in compression
  const V wq = w * q;
  cur[0] = wq * f22;
  cur[1] = -(wq * f21);
  cur[2] = -(wq * f12);
  cur[3] = wq * f11;
  p11 = p11 + cur[0];
  p12 = p12 + cur[1];
  p21 = p21 + cur[2];
  p22 = p22 + cur[3];
  return (cur[0] + prev[0]) * d11 + (cur[1] + prev[1]) * d12 + (cur[2] + prev[2]) * d21 + (cur[3] + prev[3]) * d22;
}

}  // namespace corotational

// Per-block state of bulk viscosity in the solver: the reference areas, the
// kernels' coefficients and W of the last two steps.
struct BulkViscosityBlock {
  std::vector<Real> area0;      // [e] [m^2]
  std::vector<Real> prev, cur;  // [(p * 4 + k) * n + e] [N m]
  Real rho_q1sq = 0, rho_q2c = 0;
};

// The linear term's damping ratio of element e's highest mode,
// bulk_viscosity_damping_ratio with rho Q2 c from the block state and
// rho c^2 = lambda + 2 mu, l = sqrt(area0): what the step control sizes the
// step with and the step check adds the quadratic term to.
inline Real linear_damping_ratio(const BulkViscosityBlock& b, const ElementReference& r, Index e) {
  return b.rho_q2c * r.omega_max[e] * std::sqrt(b.area0[e]) / (2 * (r.lambda + 2 * r.mu));
}

// The linear term's viscous forces g = -C v at the reference configuration
// (F = I, l = sqrt(area0)) for the node velocities vx, vy [m/s], elements
// [begin, end) of block r, added to the node arrays fx, fy [N]: v . C v is the
// power the term takes from a small vibration with velocity v, which a grain
// advanced in its normal modes turns into each mode's damping
// (solver/activity/grain_modes.hpp).
void bulk_viscosity_reference_forces(const ElementReference& r, const BulkViscosityBlock& b, Index begin, Index end,
                                     const Real* vx, const Real* vy, Real* fx, Real* fy);

}  // namespace granfem
