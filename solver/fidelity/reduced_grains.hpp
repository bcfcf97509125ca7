// Reduced-order grains: the modal and rigid rungs of the fidelity ladder
// (fidelity_settings.hpp). A reduced grain's configuration is its mass centre
// c, its rotation theta from the reference and K modal amplitudes q in the
// rotating frame (a floating frame of reference, Shabana, Dynamics of
// Multibody Systems, ch. 5, linearised as in co-rotational modal synthesis):
//   x_i = c + R(theta) (a_i + u_i),   u_i = sum_j q_j phi_j,i,
// a_i = X_i - X_c the reference arm of node i, phi_j the M-orthonormal free-free
// modes of the grain's lumped mass and small-strain stiffness
// (solver/activity/grain_modes.hpp), made exactly M-orthogonal to the three
// rigid modes so that the modal motion carries no momentum:
// sum_i m_i phi_j,i = 0 and sum_i m_i a_i x phi_j,i = 0.
//
// Equations of motion: the generalized forces of the node forces f_i (contact
// and walls act on boundary nodes only) are F = sum f_i, T = sum (x_i - c) x f_i,
// Q_j = sum phi_j,i . R^T f_i -- the transpose of dx/d(c, theta, q), so the
// power of the node forces is the generalized power exactly -- and
//   M c'' = F,  I theta'' = T,  q'' + Omega^2 q = Q - alpha q' - D q',
// with I = sum m_i |a_i|^2, alpha the mass-proportional damping and D the
// retained modes' block of bulk viscosity's linear term, Phi^T C Phi, whole:
// its off-diagonal terms move energy between modes as the element run's
// viscous forces do. The inertial
// coupling of spin and vibration (centrifugal and Coriolis terms) is of order
// (Omega / omega_1)^2 ~ 1e-10 for steel grains at these spins and is dropped,
// as the sleeping grains' closed form does. Each coordinate is advanced by
// the same damped central differences as an element node (eq. (1)-(4) of
// Kabir & Lovell 2008), with alpha averaged over the two half steps and the
// viscous force from q'^{n-1/2} (the element kernel's bulk viscosity reads
// v^{n-1/2}), so the ledger's exact discrete balance holds coordinate by
// coordinate.
//
// Only the boundary nodes are placed every step (contact reads nothing else);
// the interior nodes and with them the element stresses are placed on demand
// (outputs, sleep checks). The stresses an output reads add, by default, the
// truncated modes' static response to the contact loads (mode acceleration,
// residual_flexibility.hpp); with the kept modes alone, rigid grains (K = 0)
// carry no stress.
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "solver/activity/grain_modes.hpp"
#include "solver/contact/boundary_extraction.hpp"
#include "solver/core/types.hpp"
#include "solver/fidelity/fidelity_settings.hpp"
#include "solver/fidelity/residual_flexibility.hpp"
#include "solver/model/model.hpp"
#include "solver/time/central_difference.hpp"

namespace granfem {

// Most elastic modes a reduced grain keeps (K; one more may be added so that
// no degenerate pair of modes is split).
constexpr Index kMaxReducedModes = 64;

// The modal basis of one grain shape (shared by every grain of that mesh).
struct ReducedBasis {
  Index n_nodes = 0;
  Index n_modes = 0;               // K
  std::vector<Real> arm_x, arm_y;  // reference arms a_i [m]
  // The mode shapes node by node, a node's modes contiguous (the per-step
  // loops run over a grain's nodes): node i, mode j at
  // (phi[(i K + j) 2], phi[(i K + j) 2 + 1]) [1/sqrt(kg/m)].
  std::vector<Real> phi;
  std::vector<Real> omega2;  // omega_j^2 [1/s^2]
  // The retained modes' whole damping matrix D_jk = phi_j^T C phi_k [1/s],
  // K x K column-major; empty: undamped.
  std::vector<Real> damping_matrix;
  std::vector<Index> boundary;  // local ids of the boundary nodes
  // Per boundary node (as `boundary`): n . R_i n, R_i = sum over the elastic
  // modes not kept of phi_j,i phi_j,i^T / omega_j^2, n the node's reference
  // outward normal: the static compliance the truncated modes would add under
  // a normal load there (residual flexibility, Craig & Chang's static
  // correction of component modes) [m per N/m].
  std::vector<Real> boundary_compliance;
  // The truncated modes' static response to boundary loads, kept for the
  // stress recovery (StressRecovery::static_correction; empty otherwise).
  ResidualFlexibility residual;
  Real mass = 0, inertia = 0;      // M [kg/m], I [kg m^2/m]
  std::vector<Real> inv_mass_eff;  // per node: 1/M + |a_i|^2/I + sum_j |phi_j,i|^2 [m/kg]
  Real omega_max = 0;              // highest retained frequency [rad/s]
};

// The state of one reduced grain: x^n, v^{n-1/2} in generalized coordinates.
struct ReducedState {
  Real cx = 0, cy = 0, theta = 0;  // c^n [m], theta^n [rad]
  Real vx = 0, vy = 0, omega = 0;  // V^{n-1/2} [m/s], omega^{n-1/2} [rad/s]
  std::vector<Real> q, p;          // q^n, q'^{n-1/2} [sqrt(kg/m) m, .../s]
};

// What a step's reduced update adds to the ledger's running sums [J/m].
struct ReducedStepWork {
  Real damping = 0;     // mass-proportional: alpha dt sum m_z |z_bar|^2
  Real modal = 0;       // bulk viscosity's modal damping: dt p_bar . D p^{n-1/2}
  Index bad_body = -1;  // a grain whose coordinates are no longer finite (-1: none)
};

// The ledger's state terms of the reduced grains at state n [J/m].
struct ReducedLedgerTerms {
  Real kinetic = 0, kinetic_mean = 0, strain = 0, damping_tail = 0, modal_tail = 0;
};

class ReducedGrains {
 public:
  // Chooses each body's model (settings.choice_for(shape)); pinned bodies
  // (prescribed nodes: a wall strip) stay fem. Builds one basis per distinct
  // mesh of a modal or rigid grain from force (the elements' internal forces,
  // the stiffness probe) and, when given, damping (bulk viscosity's viscous
  // forces). [in] model: masses assembled.
  ReducedGrains(const Model& model, const FidelitySettings& settings, const std::vector<std::uint8_t>& pinned,
                const BodyForceFunction& force, const BodyForceFunction& damping);

  bool any() const { return n_reduced_ > 0; }
  Index n_reduced() const { return n_reduced_; }
  bool reduced(Index b) const { return basis_of_[b] >= 0; }
  GrainModelKind model_of(Index b) const { return kind_[b]; }
  Index modes_of(Index b) const { return basis_of_[b] < 0 ? 0 : bases_[basis_of_[b]].n_modes; }
  // Highest retained frequency of body b (0: rigid; infinity: fem) [rad/s].
  Real omega_max_of(Index b) const {
    return basis_of_[b] < 0 ? std::numeric_limits<Real>::infinity() : bases_[basis_of_[b]].omega_max;
  }
  const std::vector<ReducedBasis>& bases() const { return bases_; }

  // Stable step of the retained modes over the reduced grains, per mode
  // (2 / omega_j)(sqrt(1 + xi_j^2) - xi_j) with xi_j = sum_k |D_jk| / (2 omega_j)
  // (the viscous force is explicit; Gershgorin's bound on D's row), 2 / omega_max
  // undamped (infinity when every one is rigid) [s].
  Real modes_stable_dt() const;
  // Per node, for the contact penalty's bound: the effective mass a boundary
  // node of a reduced grain presents, 1 / (n_engaged inv_mass_eff) (0 for
  // other nodes), and the retained modes' highest frequency there.
  void contact_bound_inputs(Index n_nodes, Real engaged_nodes, std::vector<Real>& mass, std::vector<Real>& omega) const;
  // Per node, the residual compliance of reduced grains' boundary nodes
  // (ReducedBasis::boundary_compliance; 0 elsewhere) [m per N/m].
  std::vector<Real> contact_compliance(Index n_nodes) const;

  // Body b's state from its nodes (x^n, v^{n-1/2}): the mass-weighted rigid
  // fit and the projection of the rest onto the retained modes (what lies
  // outside them is dropped: dropped_energy says how much); its nodes are
  // then placed at the projected state.
  void project(Model& model, Index b, Real dt);
  // Marks which reduced grains are advanced now (the activity mask; nullptr:
  // all), projecting those that were not.
  void set_live(Model& model, const std::vector<std::uint8_t>* active, Real dt);
  bool live(Index b) const { return live_[b] != 0; }

  // One step of every live reduced grain from the node forces fx, fy at x^n:
  // the generalized update, then its boundary nodes placed at x^{n+1},
  // v^{n+1/2}. Returns the ledger's work terms; counts grain-steps.
  ReducedStepWork advance(Model& model, const CentralDifferenceCoefficients& cd, Real alpha);
  // The ledger's state terms at state n (v^{n+1/2} predicted from the node
  // forces without changing the state).
  ReducedLedgerTerms ledger_terms(const Model& model, const CentralDifferenceCoefficients& cd, Real alpha) const;
  // Kinetic energy at v^{n-1/2}, (1/2)(M |V|^2 + I omega^2 + |p|^2) [J/m].
  Real kinetic_energy() const;
  // Stress recovery (StressRecovery::static_correction): adds to x, y (global
  // node arrays, body b's nodes holding its placed state) the truncated
  // modes' static response R f to the forces on b's boundary nodes (the
  // model's fx, fy: the last step's contact loads, from x^n), rotated from the
  // grain's frame. Returns false, changing nothing, where there is none: b
  // not a live reduced grain, no residual kept, or no load.
  bool add_static_correction(const Model& model, Index b, Real* x, Real* y) const;
  bool recovers_static_stress() const { return static_stress_; }
  // Places every live grain's nodes, interior included (outputs, checks).
  void place_all(Model& model, Real dt);
  bool interior_stale() const { return interior_stale_; }
  // A grain whose mass centre left [x_min, x_max) shifts by the period.
  void wrap_periodic(Model& model);

  Step grain_steps(GrainModelKind k) const { return grain_steps_[static_cast<int>(k)]; }
  // Energy the projections dropped (outside the retained modes) [J/m].
  Real dropped_energy() const { return dropped_; }
  // Most boundary nodes of one reduced grain that carried a force in one step
  // (against FidelitySettings::engaged_nodes, the step bound's assumption).
  Index max_engaged_nodes() const { return max_engaged_; }

  // Checkpoints: every grain's state, live flags and counters, bit for bit.
  void save_state(std::vector<char>& out) const;
  void restore_state(const std::vector<char>& in);

 private:
  void place(Model& model, Index b, bool boundary_only, Real dt) const;
  Index basis_for(const Model& model, Index b, const BodyForceFunction& force, const BodyForceFunction& damping,
                  Index modes, std::vector<std::vector<Real>>& keys, const BoundarySurface& surf,
                  const FidelitySettings& settings);
  std::vector<ReducedBasis> bases_;
  std::vector<Index> basis_of_;  // per body: its basis, -1 = fem
  std::vector<GrainModelKind> kind_;
  std::vector<ReducedState> state_;
  std::vector<std::uint8_t> live_;
  Index n_reduced_ = 0;
  bool interior_stale_ = false;
  bool static_stress_ = false;  // any basis keeps its residual for the stress recovery
  Real dt_ = 0;                 // the step of the last advance (placements of velocities) [s]
  Step grain_steps_[3] = {0, 0, 0};
  Real dropped_ = 0;
  Index max_engaged_ = 0;
  const Model& model_;
};

}  // namespace granfem
