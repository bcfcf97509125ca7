// Selective mass scaling per body: mass is added to each body's
// deformation modes only, so that the stable step reaches a target while the
// body's rigid-body translation and rotation inertia are untouched.
//
// Olovsson, Simonsson & Unosson, "Selective mass scaling for explicit finite
// element analyses", IJNME 63 (2005) 1436-1445, add per element
// lambda (M_e - M_e P_e), P_e the mass-weighted projection on the element's
// rigid translations. Here the "element" is the whole body and the rigid modes
// include the rotation. Per body, with lumped mass M (diagonal), rigid-mode
// basis R = [e_x, e_y, e_theta] at the current positions (e_theta,i =
// (-(y_i - y_c), x_i - x_c) about the mass centroid) and the M-orthogonal
// projector P = R (R^T M R)^-1 R^T M (R^T M R = diag(m, m, J) about the
// centroid), the scaled mass matrix is
//   M_s = M + (beta - 1) (M - M P),      added mass dM = (beta - 1)(M - M P).
// dM is symmetric positive semi-definite and dM R = 0: rigid modes keep their
// inertia exactly. Its inverse is M_s^-1 = [P + (I - P)/beta] M^-1 (P is a
// projector), i.e. the nodal acceleration is split as the brief states:
//   a = a_rigid + (M^-1 f - a_rigid) / beta,   a_rigid = P M^-1 f
// (linear part F / m, angular part T / J about the centroid).
// The linearised stiffness K has K R = 0, so every deformation eigenvector phi
// of K phi = w^2 M phi is M-orthogonal to R, P phi = 0, M_s phi = beta M phi:
// every deformation frequency drops by exactly sqrt(beta), the step can grow by
// sqrt(beta), and the mode shapes are unchanged.
//
// Objectivity (centripetal term). A spinning body needs the radial
// acceleration -w^2 r, which lies in the deformation subspace (it is
// M-orthogonal to R). Scaled as above, a spinning grain would have to stretch
// beta times more to keep turning. The added mass therefore acts on the
// acceleration relative to the body's rigid motion, centripetal part
// included: a_rigid = a_c + alpha x r - w_d^2 r, with w the mass-weighted fit
// of the body's angular velocity, i.e. M a + dM (a - a_rigid) = f. In the
// continuous limit the extra force dM a_rigid = -(beta-1) w^2 M r exactly
// cancels the power 1/2 v^T dM' v of the turning projector (dM' = d/dt dM),
// so the energy 1/2 v^T M_s v + W is conserved to first order in the
// deformation rate; the ledger books the kinetic energy with M_s
// (added_kinetic_energy) and tests/unit/test_selective_mass_scaling.cpp
// measures the closure. w_d^2 = 2 (1 - cos(w dt)) / dt^2 is the
// central-difference radial acceleration of an exact rigid rotation by w dt per
// step: when the forces carry exactly the rigid motion's acceleration
// (f = M a_rigid, a body in steady spin), the scaled and unscaled
// accelerations agree to round-off, and the steady centrifugal stretch is the
// unscaled one.
// Linear and angular momentum change exactly as the total force and torque
// say (sum m a = F, sum m r x a = T), as without scaling.
#pragma once
#include <vector>

#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

class SelectiveMassScaling {
 public:
  // [in] model: its bodies' node ranges and lumped masses (model.nodes.mass,
  // already assembled) [kg]; must outlive this object. beta >= 1: the
  // deformation-mass factor [-]. Throws Error when a body has fewer than 3
  // nodes or a node with a prescribed velocity (the reaction of a prescribed
  // node is formed with the lumped mass; that mix is not supported).
  SelectiveMassScaling(const Model& model, Real beta);

  Real beta() const { return beta_; }

  // Effective nodal forces e = M a_s, a_s the selectively scaled acceleration
  // above, at the current positions (model.nodes.x, y) and velocities v^{n-1/2}
  // (model.nodes.vx, vy) [m/s]; dt the step [s] (for w_d).
  // [in] fx, fy: physical nodal forces f^n [N]; [out] ex, ey [N] (resized).
  // The central-difference update with the lumped mass, fed e instead of f,
  // advances M_s a = f (+ the rigid-frame term). Bodies in parallel on
  // `threads` threads; each body's sums are serial: deterministic.
  void effective_forces(const Model& model, Real dt, const Real* fx, const Real* fy, std::vector<Real>& ex,
                        std::vector<Real>& ey, int threads) const;

  // Kinetic energy of the added mass in the product form of the ledger,
  // 1/2 v_a^T dM v_b with dM at the current positions [J]:
  // (beta - 1)/2 (v_a M v_b - (P v_a)^T M (P v_b)) summed over bodies.
  // [in] vax, vay, vbx, vby: two nodal velocity fields [m/s].
  Real added_kinetic_energy(const Model& model, const Real* vax, const Real* vay, const Real* vbx,
                            const Real* vby) const;

  // Added mass over the physical mass, trace(dM) / trace(M) [-] at the
  // reference positions (the trace changes little as a body deforms).
  Real added_mass_fraction() const { return added_fraction_; }

  // Per node, the mass m_i / (1/beta + (1 - 1/beta) m_i (1/m_b + r_i^2/J)) [kg]:
  // the inverse of node i's diagonal of M_s^-1 (its mobility to a point force).
  // The contact penalty's stable-step bound uses it in place of m_i.
  // [out] mass (one entry per node of the model; bodies' nodes only changed).
  void effective_nodal_mass(const Model& model, std::vector<Real>& mass) const;

 private:
  Real beta_ = 1;
  Real added_fraction_ = 0;
};

}  // namespace granfem
