// Per-grain activity. A grain is quiescent when no other body can
// come within `reach` of it before its next check (bounding circles, closing
// speeds bounded from above) and its elastic energy is small against its
// rigid-body kinetic energy. A quiescent grain is advanced as a rigid body,
// exactly (a free body's momentum and angular momentum are constant), with no
// element kernel and no contact search; its nodes are placed only when
// something needs them. It is reactivated, stress-free with its rigid velocity
// field, before any contact can start.
//
// Safety argument for reactivation: between checks every body's speed is at
// most s_max = sqrt(2 E / m_min) + max wall speed, with E the cell's kinetic
// plus elastic plus contact energy at the check (no energy source other than
// the walls, whose speed is added). Two bounding circles a gap g apart cannot
// touch within g / (2 s_max); a quiescent pair moves at constant velocities, so
// its exact closing speed |V_a - V_b| is used instead. Each quiescent grain
// keeps t_safe, the earliest time a neighbour could come within `reach`; it is
// woken at t_safe (or at the next check, which recomputes every t_safe).
#pragma once
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "solver/activity/activity_settings.hpp"
#include "solver/activity/coupled_modal_damping.hpp"
#include "solver/activity/grain_modes.hpp"
#include "solver/activity/rigid_motion.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

class ActivityManager {
 public:
  // [in] model: masses assembled; kept by reference for geometry (walls, periodicity).
  ActivityManager(const Model& model, const ActivitySettings& settings);

  bool enabled() const { return settings_.enabled; }
  bool active(Index b) const { return active_[b] != 0; }
  const std::vector<std::uint8_t>& active_mask() const { return active_; }
  Index n_active() const { return n_active_; }
  // Bumped whenever the active set changes (callers rebuild their ranges).
  std::uint64_t generation() const { return generation_; }

  // Deactivation check of every active body at time t. elastic_energy(b) returns
  // the strain + hourglass energy of body b [J/m] at the current positions.
  // Deactivated bodies are projected onto their rigid motion (placed, stress-free).
  // Returns the elastic energy dropped [J/m] (the ledger's deactivation term).
  Real check(Model& model, Real t, Real dt, const std::function<Real(Index)>& elastic_energy, Real cell_energy);

  // Wakes the quiescent bodies whose t_safe <= t: places them (rigid field plus
  // their kept vibration, velocities at t - dt/2) and marks them active; the
  // vibration energy they bring back is added to take_restored_energy().
  // Returns how many woke.
  Index wake_due(Model& model, Real t, Real dt);
  // Elastic energy that wakes gave back since the last call [J/m] (the
  // ledger's deactivation term shrinks by it), and resets it.
  Real take_restored_energy() {
    const Real e = restored_energy_;
    restored_energy_ = 0;
    return e;
  }
  // Internal forces of one body's elements (the solver's kernels), needed to
  // build a grain's normal modes for Vibration::modal. Without it, modal
  // falls back to drop.
  void set_force_function(BodyForceFunction f) { force_ = std::move(f); }
  // The viscous forces of a body's velocity field (bulk viscosity's linear
  // term, solver/elements/bulk_viscosity.hpp): with it, kept vibrations are
  // damped mode by mode as the element run damps them (grain_modes.hpp), and
  // what that takes is booked when the grain wakes (take_modal_dissipation).
  void set_damping_function(BodyForceFunction f) { damping_ = std::move(f); }
  // The vibration energy modal damping took from grains woken since the last
  // call [J/m] (it sat in the ledger's deactivation term), and resets it.
  Real take_modal_dissipation() {
    const Real e = modal_dissipated_;
    modal_dissipated_ = 0;
    return e;
  }
  // Grains asleep with a kept vibration, and the mode sets built [-].
  Index n_vibrating() const;
  Index n_mode_sets() const { return static_cast<Index>(modes_.size()); }

  // Advances every quiescent body by dt as a free rigid body (and wraps it
  // across a periodic x boundary).
  void advance(Real dt);

  // Earliest t_safe over quiescent bodies [s] (infinity when none).
  Real next_wake_time() const;

  // Places every quiescent body's nodes at the current time (outputs).
  void place_all(Model& model, Real dt) const;

  // Sum of the quiescent bodies' rigid kinetic energies [J/m].
  Real quiescent_kinetic_energy() const;

  // Body b never becomes quiescent (e.g. it has prescribed nodal velocities).
  void pin(Index b) { pinned_[b] = 1; }
  // Body b carries no vibration above omega_cap [rad/s] (a reduced-order
  // grain's highest retained mode; 0: rigid, none): a kept vibration drops
  // the modes above it.
  void cap_modes(Index b, Real omega_cap) { omega_cap_[b] = omega_cap; }

  Index n_deactivations() const { return n_deactivations_; }
  Index n_wakes() const { return n_wakes_; }
  Real reach() const { return reach_; }

  // Checkpoints: the activity state (which grains sleep, their rigid
  // motions, t_safe, the speed bound, counters, generation). [out] out: a
  // section is appended. restore_state() on a manager built from the same
  // model and settings continues bitwise; it throws Error on a blob of another
  // scene (body count, reference radii or pins differ) or a corrupt one.
  void save_state(std::vector<char>& out) const;
  void restore_state(const std::vector<char>& in);

 private:
  // Bounding circle of body b now: centre, radius, velocity.
  // A pinned body (prescribed nodes: a deformable wall's strip, whose circle
  // would span the cell) is bounded by its box [x0, x1] x [y0, y1] instead.
  struct Circle {
    Real cx, cy, r, vx, vy;
    bool box = false;
    Real x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  };
  Circle circle(const Model& model, Index b) const;
  Real gap(const Circle& a, const Circle& b) const;          // clearance, periodic images [m]
  Real wall_gap(const Circle& c, const RigidWall& w) const;  // above the asperity tops [m]
  // Lower bound on the clearance to the wall's line and asperities [m].
  Real wall_clearance(const Circle& c, const RigidWall& w) const;
  // t_safe of every quiescent body: the earliest time a contact could start.
  // Two parts: the bound against the other quiescent bodies and the walls
  // (constant velocities: exact, valid until the active set changes), kept in
  // t_static_, refreshed only when `full` (set changes, and every
  // kStaticRefreshChecks checks to tighten it); and the bound against active
  // bodies (speed <= s_max only), recomputed at every call. A full pass is
  // O(N^2); the partial one O(quiescent x active) -- with 2 of 52 grains awake
  // that was 10 % of a skipping step before.
  // [in] circles: every body's bounding circle now, when the caller has them
  // (nullptr: computed here).
  void recompute_safe_times(const Model& model, Real t, Real s_max, bool full,
                            const std::vector<Circle>* circles = nullptr);
  static constexpr int kStaticRefreshChecks = 16;
  std::vector<Circle> circles_;                    // scratch of recompute_safe_times
  std::vector<Real> t_static_;                     // [s] quiescent bodies: bound from quiescent bodies and walls
  std::vector<Index> active_ids_, quiescent_ids_;  // scratch of recompute_safe_times
  Step checks_since_full_ = 0;

  // Modal vibration of sleepers (Vibration::modal).
  bool modal() const { return settings_.vibration == ActivitySettings::Vibration::modal && force_ != nullptr; }
  // The mode set of body b (built on first use, shared by bodies of the same
  // reference shape, mass and stiffness); -1 when it has too many dofs.
  Index modes_of(const Model& model, Index b);
  // Largest dofs for which modes are built (a dense eigen-decomposition,
  // O(n^3): 1,500 dofs take about a second).
  static constexpr Index kMaxModalDofs = 1500;
  // The coupled damping decomposition of mode set `set` at step dt, built on
  // first use (nullptr: the set keeps the diagonal alone).
  const CoupledModalDamping* coupled_of(Index set, Real dt) const;
  mutable std::vector<std::pair<Real, CoupledModalDamping>> coupled_;  // per mode set: (dt, decomposition)
  BodyForceFunction force_, damping_;
  Real modal_dissipated_ = 0;
  std::vector<GrainModes> modes_;
  std::vector<std::vector<Real>> mode_keys_;  // per mode set: arms and masses of its body
  std::vector<Index> mode_of_body_;           // -2 not yet looked up, -1 none
  std::vector<ModalState> vib_;               // per body, valid while vibrating_
  std::vector<std::uint8_t> vibrating_;
  Real restored_energy_ = 0;

  const Model& model_;
  ActivitySettings settings_;
  Real reach_ = 0;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint8_t> pinned_;
  std::vector<Real> omega_cap_;    // per body [rad/s], infinity unless capped
  std::vector<RigidState> rigid_;  // valid for quiescent bodies
  std::vector<Real> t_safe_;       // [s], quiescent bodies
  std::vector<Real> radius_;       // reference bounding radius per body [m]
  Real m_min_ = 0;                 // smallest body mass [kg/m]
  Real energy_floor_ = 0;          // 1e-18 c_max^2: round-off energy per unit mass [J/kg]
  Real wall_speed_ = 0;            // largest wall speed [m/s]
  Real s_max_ = 0;                 // speed bound of the last check [m/s]
  Index n_active_ = 0;
  std::uint64_t generation_ = 0;
  Index n_deactivations_ = 0, n_wakes_ = 0;
};

}  // namespace granfem
