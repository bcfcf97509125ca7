// All-against-all 2D contact: boundary extraction, grid broad phase with a
// skin, node-to-segment penalty both ways, Coulomb friction with elastic slip,
// rigid smooth and rough walls, x periodicity by image shifts.
//
// Called once per step by the explicit solver, after the internal forces and
// before the velocity update.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "solver/contact/contact_settings.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"

namespace granfem {

class TeamChooser;

// Resultant of all contact forces between two bodies at one step (force chains).
// body_b < 0 means wall number (-body_b - 1).
struct PairResultant {
  Index body_a = 0, body_b = 0;
  Real fn = 0;          // total normal force magnitude [N/m]
  Real ft = 0;          // total tangential force magnitude [N/m]
  Real px = 0, py = 0;  // force-weighted contact point [m]
};

// Resultant of every contact force one rigid wall exerts on the grains at one
// step (its line and its asperities), the sum over its touching slots in slot
// order [N/m]. The grains exert the opposite force on the wall.
struct WallResultant {
  Real fx = 0, fy = 0;
};

struct ContactStats {
  Real max_penetration = 0;        // largest penetration over the run [m]
  Real max_penetration_rel = 0;    // ... relative to the local element size [-]
  Index active_pairs = 0;          // body pairs in contact now
  Index max_active_pairs = 0;      // over the run
  Index broad_phase_rebuilds = 0;  // over the run
  Index active_set_updates = 0;    // active-set changes taken without a rebuild, over the run
  Index pass_through_events = 0;   // nodes found on the wrong side beyond a segment
  // Added by the contact implementation (additive):
  Real penetration_now = 0;       // largest penetration at the last add_forces [m]
  Real penetration_rel_now = 0;   // ... relative to the local element size [-]
  Index active_contacts = 0;      // active node contacts at the last add_forces
  Index candidate_pairs = 0;      // node-segment + node-wall candidates in the current list
  Step calls = 0;                 // add_forces calls so far
  std::string last_pass_through;  // what the latest pass-through was ("" = none)
};

class ContactSystem {
 public:
  ContactSystem(const Model& model, const ContactSettings& settings);
  ~ContactSystem();
  ContactSystem(ContactSystem&&) noexcept;
  ContactSystem& operator=(ContactSystem&&) noexcept;

  // Adds contact forces at the current positions (and velocities at t - dt/2)
  // into model.nodes.fx/fy. [out] stored_energy: penalty + elastic-slip energy
  // stored NOW (overwritten) [J/m]; friction_dissipated, damping_dissipated,
  // wall_work: this step's INCREMENTS, added to the given references [J/m].
  // A non-finite boundary position throws Error (broad phase) naming it.
  void add_forces(Model& model, Real dt, Real& stored_energy, Real& friction_dissipated, Real& damping_dissipated,
                  Real& wall_work);

  // Largest step the penalty springs allow [s] (so contact stiffness never
  // silently breaks stability). node_mass, node_omega (optional, per node):
  // where node_mass > 0 it replaces the node's lumped mass and node_omega the
  // elements' bound there (a reduced-order grain's effective mass and its
  // highest retained mode).
  Real stable_step_limit(const Model& model, const std::vector<Real>* node_mass = nullptr,
                         const std::vector<Real>* node_omega = nullptr) const;

  // Only bodies whose mask entry is non-zero take part (quiescent grains are
  // out of reach of everything by construction, and their nodes are not kept
  // current). nullptr = every body. The mask must outlive its use; a new call
  // (or a changed mask followed by a call) rebuilds the candidate lists.
  void set_active_bodies(const std::vector<std::uint8_t>* mask);
  // Per node, a compliance in series with the penalty springs at that
  // boundary node [m per N/m] (0: none): a contact between a slave node and a
  // master segment then has k_eff = 1 / (1/k + c_node + c_segment), a wall
  // contact 1 / (1/k + c_node). Set before stable_step_limit.
  void set_compliance(const std::vector<Real>& per_node);
  // OpenMP threads of the contact loops (default: OpenMP's maximum); the
  // results are the same bits at any count.
  void set_threads(int threads);
  // false: the slot loops take the team whenever they have many slots,
  // without timing whether it pays (solver/core/team_chooser.hpp); for tests.
  void set_team_adaptive(bool adaptive);
  // The slot loops' choosers (segment, wall, asperity), for their call counts.
  std::vector<const TeamChooser*> team_choosers() const;

  const ContactStats& stats() const;
  void set_record_pair_forces(bool on);
  const std::vector<PairResultant>& pair_resultants() const;  // of the last add_forces
  // One per Model::walls entry, of the last add_forces (always computed; not
  // in the checkpoint: a restored run reads it only after a step).
  const std::vector<WallResultant>& wall_resultants() const;

  // Additive (contact implementation): the broad-phase skin in use [m], the
  // extracted boundary segment count, and whether the penalty/friction law
  // uses friction between two groups.
  Real skin() const;
  Index n_boundary_segments() const;
  Index n_boundary_nodes() const;

  // Checkpoints: everything add_forces depends on besides the model
  // and the settings: the candidate lists of the last broad-phase build and the
  // positions it was built at (a forced rebuild would change the candidate sets
  // and the rebuild schedule, hence the bits), the elastic-slip (tangential)
  // history per slot, the pass-through memory, the statistics and the last pair
  // resultants. [out] out: a section is appended. restore_state() on a system
  // built from the same model and settings, after set_active_bodies() with the
  // restored mask, continues bitwise; it throws Error on a blob of another
  // scene (boundary sizes or skin differ) or a corrupt one.
  void save_state(std::vector<char>& out) const;
  void restore_state(const std::vector<char>& in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granfem
