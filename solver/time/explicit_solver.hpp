// The explicit time loop: central differences with lumped mass and
// mass-proportional damping (Kabir & Lovell 2008, eq. (1)-(4)):
//   v^{n+1/2} = [(1 - alpha dt/2) v^{n-1/2} + dt M^-1 f^n] / (1 + alpha dt/2)
//   x^{n+1}   = x^n + dt v^{n+1/2}
// The caller drives the loop (pipelines/ samples outputs between steps).
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/contact/contact_settings.hpp"
#include "solver/contact/contact_system.hpp"
#include "solver/elements/bulk_viscosity_step.hpp"
#include "solver/energy/energy_ledger.hpp"
#include "solver/model/model.hpp"
#include "solver/time/solver_settings.hpp"
#include "solver/time/wall_loads.hpp"

namespace granfem {

class ActivityManager;

class ExplicitSolver {
 public:
  // [in] model: advanced in place; must outlive the solver. Its node velocities
  // are taken as v^{-1/2}; prescribed components start at their value.
  // contact: nullopt = no contact at all (element tests).
  // Precomputes the element reference data (SoA), assembles the lumped masses
  // (model.nodes.mass, row-sum), and sets the step: min over elements of
  // 2 / omega_max (element eigenvalue bound, elements/element_reference.cpp)
  // and contact's limit, times dt_safety, or dt_fixed.
  // Throws SceneError for a degenerate or inverted reference element (named),
  // Error for invalid settings, StabilityError (step 0) when dt_fixed exceeds
  // the stable step (unless allow_step_above_stable).
  ExplicitSolver(Model& model, const SolverSettings& settings,
                 const std::optional<ContactSettings>& contact = std::nullopt);
  ~ExplicitSolver();

  // Advances one step. Throws StabilityError (step, time, entity, quantity).
  void step();
  // Steps until time() >= t_end (settings) or max_steps more steps, whichever
  // comes first; with t_end <= 0, exactly max_steps steps (none if max_steps < 0).
  void run(Step max_steps = -1);
  // One pipeline event: steps until step_count() reaches target (nothing if it
  // has), a jump between contacts stopping there at the latest. With
  // record_pairs the step that lands on target records the contact pair
  // resultants (force chains; the other steps do not). on_step, when given, is
  // told the step count after each step (progress). stop, when given, is
  // asked after each step: true ends the advance there, before target (a
  // caller's interruption; the solver knows nothing of why).
  void advance_to(Step target, bool record_pairs, const std::function<void(Step)>& on_step = {},
                  const std::function<bool()>& stop = {});
  // The next advance_to continues one that `stop` ended at this step (and
  // that a checkpoint restored): it keeps that advance's stop time (its
  // jumps between contacts end where the uninterrupted advance's would, to
  // the bit) instead of computing it again from this step.
  void continue_interrupted_advance();

  Real time() const;

  // Quiescent grains (SolverSettings::activity). A jump between
  // contacts ends at the first step time at or after the next stop (an
  // output's sample time), as a step would [s].
  void set_next_stop(Real t);
  // The node state now, every quiescent grain's nodes placed at the current
  // time: the view every output reads nodes through. Placing is lazy (once per
  // step, and only when something reads them: placing every sleeper each
  // step, rigidly or with its kept vibration, O(dofs^2) per grain, would cost
  // nearly all of a dilute run). model().nodes holds the solver's raw state,
  // where sleepers' nodes may lag; the solver's own accessors (von_mises,
  // body_*) place them themselves.
  const Nodes& current_nodes() const;
  // What current_nodes() does first, for code that then reads model() whole.
  void sync_quiescent_nodes();
  // Mass scaling (SolverSettings::mass_scaling_dt): mass added / physical mass [-].
  Real added_mass_fraction() const;
  const ActivityManager* activity() const;  // nullptr when activity is off
  // The step index n, time() = n dt: a jump between contacts advances it by
  // the whole steps it covers (counters().steps counts the steps taken).
  Step step_count() const;
  Real dt() const;         // the step in use [s]
  Real stable_dt() const;  // elements' (and contact's) stable step, before the safety factor [s]
  // The ledger as of its last pass: every energy_check_interval steps (at the
  // start of the step) and at each update_energy() call. `kinetic` is the
  // central-difference form (1/2) v^{n-1/2} M v^{n+1/2}, which makes the balance
  // exact for linear systems (see explicit_solver.cpp).
  const EnergyLedger& energy() const;
  // One ledger pass at the current state (computes the forces of this state if
  // not done yet; the next step reuses them, so contact still runs once a step).
  void update_energy();

  // Von Mises stress per element, global numbering (blocks in order) [Pa];
  // computed on demand only (an unrequested field costs nothing).
  void von_mises(std::vector<Real>& out) const;
  Real von_mises_of(Index block, Index element) const;

  // Per-body kinetic energy (1/2 sum m v^2 of its nodes) [J/m].
  Real body_kinetic_energy(Index body) const;
  // Mass-weighted centroid of a body's nodes now [m], and its mean (momentum /
  // mass) velocity at t - dt/2 [m/s].
  void body_centroid(Index body, Real& cx, Real& cy) const;
  void body_mean_velocity(Index body, Real& vx, Real& vy) const;

  // Stable step of one block's elements alone, 2 / omega_max (no safety) [s];
  // and the element that sets the elements' stable step (block, element).
  Real block_stable_dt(Index block) const;
  void controlling_element(Index& block, Index& element) const;
  // What sets the stable step, in words: the controlling element (its body
  // and grain shape) and its 2 / omega_max, or the contact penalty's bound.
  std::string step_limited_by() const;

  // Co-rotated stresses of every block into ElementBlock::sxx/syy/sxy/szz at
  // the current positions [Pa] (on demand; von_mises() calls it).
  void update_stresses();

  // Call after changing node positions or velocities between steps (e.g. a
  // rigid placement of a quiescent grain): the forces at the current state are
  // recomputed before the next step.
  void invalidate_forces();

  // OpenMP threads of the element and node loops (>= 1): an upper bound, each
  // phase of a step takes a team only when its work that step reaches a
  // threshold (solver/time/phase_work.hpp). Results are bitwise identical at
  // any count (forces, and energy sums added per fixed piece).
  void set_threads(int threads);
  int threads() const;
  // The work of one phase in one step below which the element pass (active
  // elements) and the node passes (active nodes) never take a team (defaults
  // kTeamElements, kTeamNodes); above it each phase takes the way that costs
  // less on this machine now (solver/core/team_chooser.hpp), or with adaptive
  // false always the team (contact's slot loops too). For benchmarks and
  // tests: results do not depend on it.
  void set_team_thresholds(Index elements, Index nodes, bool adaptive = true);
  // Calls of the step's parallel loops that ran on a team of more than one
  // thread, and on the calling thread (since construction, not saved).
  struct TeamCounts {
    Step team_phases = 0, serial_phases = 0;
  };
  TeamCounts team_counts() const;

  // The load on every rigid wall (Model::walls order, from the contact forces
  // of the last force evaluation: call update_energy() first to have them at
  // the current state) and then every deformable wall strip (Model::wall_strips
  // order, the face reaction of the last step) (wall_loads.hpp). [out] out.
  void wall_loads(std::vector<WallLoad>& out) const;
  // The same walls' impulse on the grains since the start, sum over the
  // steps of G^n dt, resolved like a load (fn, ft [N s/m]; sigma, tau
  // [Pa s]): the difference of two readings over their time span is the
  // wall's mean load over that window. Rigid walls only. [out] out.
  void wall_impulses(std::vector<WallLoad>& out) const;

  ContactSystem* contact();  // nullptr when contact is off
  const Model& model() const;

  // Counters: what the loop actually did (tests prove skipping by these).
  struct Counters {
    Step element_updates = 0;  // element kernel evaluations
    Step von_mises_evaluations = 0;
    Step steps = 0;          // steps taken
    Step ledger_passes = 0;  // energy ledger evaluations
    Step jumps = 0;          // steps that jumped between contacts (no grain active),
                             // each over a whole number of steps
  };
  const Counters& counters() const;
  // Bulk viscosity's step check so far (bulk_viscosity_step.hpp; checks == 0
  // when bulk viscosity is off).
  const BulkStepCheck& bulk_step_check() const;

  // The fidelity ladder (SolverSettings::fidelity): the model of each body
  // and what each model did. Grain-steps count the steps each body was
  // advanced by its model (a sleeping grain's steps count for none).
  GrainModelKind grain_model(Index body) const;
  Index grain_modes(Index body) const;  // K of a modal grain (0 otherwise)
  struct FidelityCounts {
    Step fem_grain_steps = 0, modal_grain_steps = 0, rigid_grain_steps = 0;
    Index max_engaged_nodes = 0;  // most boundary nodes of one reduced grain loaded in one step
    Real projection_dropped = 0;  // kinetic energy outside the retained modes at projections [J/m]
  };
  FidelityCounts fidelity_counts() const;
  // Element passes whose quad4_1pt blocks read the coordinate mirror
  // (SolverSettings::coordinate_mirror; since construction or restore, not saved).
  Step mirror_element_passes() const;

  // Opaque state for checkpoints: everything the continuation depends
  // on that is not public in Model (time base, step, dt, ledger and its running
  // sums, counters, corner-force validity, activity state, the contact system's
  // history). restore_state() on a solver built from the same model and
  // settings continues bitwise as the uninterrupted solver, given the model's
  // public state of the same instant: nodes x, y, vx, vy and, because a ledger
  // pass may have computed f^n already (the next step then reuses it), fx, fy;
  // and the walls' ux, uy. Masses, element data and the step are rebuilt by the
  // constructor (and the step is checked). [out] out: the blob is appended.
  void save_state(std::vector<char>& out) const;
  // Throws Error on a mismatched blob (another scene: node, element, body or
  // wall counts, the step, contact or activity on/off differ; or a corrupt one).
  void restore_state(const std::vector<char>& in);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granfem
