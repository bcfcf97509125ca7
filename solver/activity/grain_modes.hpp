// Free vibration of a quiescent grain in its own (co-rotating) frame, carried
// exactly by its normal modes instead of element updates.
//
// A grain that touches nothing but rings after a collision is, to first order
// in its strain (~1e-6 for steel grains at these speeds), a linear system in
// its body frame: M u'' + K u = 0, M the lumped mass, K the tangent stiffness
// at the stress-free reference (the co-rotational element's small-strain
// stiffness plus the hourglass stiffness). The coupling to the grain's spin is
// of order (Omega / omega_1)^2 ~ 1e-10 here (spin ~ 10 rad/s against a lowest
// vibration ~ 1e5 rad/s) and is neglected.
//
// The central-difference scheme applied to that linear system is solved in
// closed form mode by mode: with M-orthonormal modes (K phi = omega^2 M phi),
// the amplitude obeys q_{k+1} - 2 q_k + q_{k-1} = -(omega dt)^2 q_k, whose
// solution is q_k = A cos(W k dt) + B sin(W k dt) with the discrete frequency
// W = (2 / dt) asin(omega dt / 2) (Hughes, The Finite Element Method, 9.1.3).
// So a sleeping grain's vibration at any later step is what the element
// updates would have produced for the linearised system, to round-off, at the
// cost of one evaluation when its nodes are needed (wake, outputs), none per
// step.
#pragma once
#include <functional>
#include <limits>
#include <vector>

#include "solver/activity/rigid_motion.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

struct CoupledModalDamping;  // coupled_modal_damping.hpp

// Internal nodal forces of body b's elements at node positions x, y (global
// node arrays; only body b's entries are read and written) [N/m].
// [out] fx, fy: global node arrays, body b's entries overwritten.
using BodyForceFunction = std::function<void(Index b, const Real* x, const Real* y, Real* fx, Real* fy)>;

struct GrainModes {
  Index n_nodes = 0;            // nodes of the body (dofs: 2 n_nodes, x then y per node)
  std::vector<Real> sqrt_mass;  // per dof [sqrt(kg/m)]
  // Eigenvectors psi of M^-1/2 K M^-1/2, column j at [j * n_dof, (j + 1) n_dof);
  // the mode shapes are phi_j = M^-1/2 psi_j (M-orthonormal) [-].
  std::vector<Real> psi;
  std::vector<Real> omega;  // natural frequencies [rad/s]; 0 for the rigid modes
  Real omega_min = 0;       // lowest non-zero frequency [rad/s]
  // Degenerate pairs (a disk's modes of one angular order come in pairs of
  // equal frequency): partner[j] = the other mode of j's pair, or -1; and
  // gyro[j] = psi_j^T J psi_partner, J the per-node rotation by +90 degrees.
  // A grain spinning at Omega couples each pair through the Coriolis term
  // 2 Omega J u' of its body-frame motion; to first order in Omega the pair's
  // vibration pattern then precesses within the pair at Omega gyro (Bryan's
  // effect): q_pair(tau) = R(Omega gyro tau) q_uncoupled(tau). Without it the
  // pattern would turn with the grain, and a grain spinning at 5 rad/s drifted
  // from the element run by 1 % of its stress history per 0.1 s.
  std::vector<Index> partner;
  std::vector<Real> gyro;
  // Per mode, c_j = phi_j^T C phi_j [1/s]: the modal damping of the
  // element run's linear viscous forces (bulk viscosity's linear term,
  // solver/elements/bulk_viscosity.hpp), the diagonal of the modal damping
  // matrix. Empty: undamped.
  std::vector<Real> damping;
  // The whole modal damping matrix D_ij = phi_i^T C phi_j [1/s], column-major
  // n_dof x n_dof (coupled_modal_damping.hpp); empty where only the diagonal
  // is kept (undamped, or more modes than kMaxCoupledModes).
  std::vector<Real> damping_matrix;
  Index n_dof() const { return 2 * n_nodes; }
};

// Builds the modes of body b from its reference configuration: K by central
// differences of force(b, ...) about the reference positions (exact for the
// linear part up to O(h^2); h = 1e-7 of the body's size keeps the strain of a
// perturbation at 1e-7, where the kernel's round-off is ~1e-9 relative),
// symmetrised, then a dense symmetric eigen-decomposition (Eigen). Frequencies
// below 1e-6 of the largest are the rigid modes and are set to 0.
GrainModes build_grain_modes(const Model& model, Index b, const BodyForceFunction& force);

// The identity of a body's mode set: its element block (kind and material
// decide the stiffness), its bounding radius, then per node the arm from the
// reference mass centre and the mass. Bodies of equal keys (to 1e-12 of the
// size: the same mesh translated) share one mode set, as all round grains of
// a scene do.
std::vector<Real> grain_mode_key(const Model& model, Index b);
bool same_grain_mode_key(const std::vector<Real>& a, const std::vector<Real>& b);

// Fills modes.damping: c_j = -phi_j . g(phi_j), g = damping(b, phi_j) the
// viscous forces of a velocity field phi_j (linear in it) [N/m per m/s]; and
// modes.damping_matrix, D_ij = -phi_i . g(phi_j), up to kMaxCoupledModes
// vibration modes.
void add_modal_damping(const Model& model, Index b, GrainModes& modes, const BodyForceFunction& damping);

// Vibration state of a sleeping grain: per mode, q(tau) = e^(decay tau)
// (a cos(W tau) + c sin(W tau)), tau the time since it fell asleep. Undamped,
// decay = 0. Damped (modes.damping), central differences with the viscous
// force from v^{n-1/2} give q_{k+1} = (2 - c dt - (omega dt)^2) q_k -
// (1 - c dt) q_{k-1}, whose roots are r e^(+-i W dt): r = sqrt(1 - c dt),
// cos(W dt) = (2 - c dt - (omega dt)^2) / (2 r), decay = ln(r) / dt, which the
// element run follows mode by mode to the coupling of the modes through C's
// off-diagonal terms. With the whole damping matrix (coupled_modal_damping.hpp)
// the damped modes' amplitudes come from their eigen-coordinates coupled_y
// instead (their a, c and decay are then 0; w keeps the undamped discrete
// frequency).
struct ModalState {
  std::vector<Real> a, c;       // [sqrt(kg/m) m]
  std::vector<Real> w;          // discrete frequencies W for the step in use [rad/s]
  Real tau = 0;                 // time since projection [s]
  Real spin = 0;                // the grain's angular velocity Omega [rad/s] (free: constant)
  Real dt = 0;                  // the step the discrete frequencies are for [s]
  Real displacement_bound = 0;  // bound on any node's vibration displacement [m]
  std::vector<Real> decay;      // per mode [1/s] (<= 0); empty: undamped
  Real energy0 = 0;             // vibration_energy at tau = 0 [J/m]
  std::vector<Real> coupled_y;  // coupled modes' eigen-coordinates, (re, im) pairs; empty: none
};

// Projects body b's current state (positions x^n, velocities v^{n-1/2}) onto
// its rigid fit s plus modal vibration in the body frame. [in] dt: the step;
// omega_cap: modes above it are not carried (a reduced-order grain keeps only
// its lowest ones; what the projection finds above is round-off) [rad/s];
// coupled: the damping matrix's decomposition for dt (nullptr or empty: each
// mode damped on its own by its diagonal term). A state projected with it is
// evaluated with it: the same pointer goes to vibration_energy and
// place_vibrating_body.
ModalState project_vibration(const Model& model, Index b, const RigidState& s, const GrainModes& modes, Real dt,
                             Real omega_cap = std::numeric_limits<Real>::infinity(),
                             const CoupledModalDamping* coupled = nullptr);

// The vibration's energy at q.tau in the ledger's central-difference form,
// sum over modes of (1/2) p_{-1/2} p_{+1/2} + (1/2) omega^2 q^2, an exact
// invariant of the recurrence, so the same at every tau [J/m]. It matches the
// ledger's kinetic (1/2) v^{n-1/2} M v^{n+1/2} plus strain energy of the body's
// vibration to the order of the strain.
Real vibration_energy(const GrainModes& modes, const ModalState& q, const CoupledModalDamping* coupled = nullptr);

// Writes body b's nodes at the rigid state s plus the vibration at time tau:
// positions at s's time, velocities at s's time - dt/2 (central differences).
// [out] model.nodes.x, y, vx, vy of body b.
void place_vibrating_body(Model& model, Index b, const RigidState& s, const GrainModes& modes, const ModalState& q,
                          Real dt, const CoupledModalDamping* coupled = nullptr);

}  // namespace granfem
