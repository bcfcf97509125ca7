// The explicit solver's state and its step (explicit_solver.hpp), shared by
// the solver's own files:
//   explicit_solver.cpp   construction, the public accessors and queries
//   explicit_step.cpp     the step as named phases (advance)
//   explicit_forces.cpp   element and contact forces, the energy ledger pass
//   quiescent_grains.cpp  quiescent grains: wake/sleep, jumps, active ranges
//   solver_checkpoint.cpp save_state / restore_state
// and the owners of what the constructor sets up: step_control.hpp (time step
// and mass scaling), prescribed_velocities.hpp, energy_accumulators.hpp,
// coordinate_mirror.hpp.
//
// State layout between steps: x^n, v^{n-1/2} in the model; the forces f^n at
// x^n are computed lazily (at the start of the next step, or by a ledger pass
// that needs them), exactly once per step, so contact is called once per step.
#pragma once
#include <omp.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "solver/activity/activity_manager.hpp"
#include "solver/contact/contact_system.hpp"
#include "solver/core/team_chooser.hpp"
#include "solver/elements/bulk_viscosity_step.hpp"
#include "solver/elements/corotational_kernel.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/fidelity/reduced_grains.hpp"
#include "solver/model/node_corner_map.hpp"
#include "solver/time/central_difference.hpp"
#include "solver/time/coordinate_mirror.hpp"
#include "solver/time/energy_accumulators.hpp"
#include "solver/time/explicit_solver.hpp"
#include "solver/time/phase_work.hpp"
#include "solver/time/prescribed_velocities.hpp"
#include "solver/time/step_control.hpp"

namespace granfem {

// Chunk t of T of [0, n): static, contiguous, the same for every loop.
inline void chunk(Index n, int t, int T, Index& begin, Index& end) {
  begin = static_cast<Index>(static_cast<long long>(n) * t / T);
  end = static_cast<Index>(static_cast<long long>(n) * (t + 1) / T);
}

// Runs body(t) on T threads (t = 0 .. T-1), or directly when T == 1: a
// parallel region costs a team wake-up (a syscall here) even when its `if`
// clause is false, which at a few active grains outweighs the step's work.
template <class Body>
inline void for_each_thread(int T, Body&& body) {
  if (T > 1) {
#pragma omp parallel num_threads(T)
    body(omp_get_thread_num());
  } else {
    body(0);
  }
}

// A contiguous index range [begin, end).
struct IndexRange {
  Index begin, end;
};

// What one step does, decided at its start (plan_step).
struct StepPlan {
  bool ledger_due;  // a ledger pass (and the energy alarms) at the step's start
  bool damped;      // mass-proportional damping on
  bool fused;       // hot path: forces not yet computed, no ledger due, undamped: the node
                    // gather fused with the update (same bits as the two passes)
  bool write_xy;    // the fused node pass writes the coordinate mirror
  bool read_xy;     // this step's element pass reads it
};

struct ExplicitSolver::Impl {
  Model& model;
  SolverSettings settings;
  std::unique_ptr<ContactSystem> contact;

  // ---- elements and nodes
  std::vector<ElementReference> refs;  // one per block
  std::vector<Index> corner_base;      // first global corner slot per block
  std::vector<Real> cf;                // corner forces, (fx, fy) per slot [N]
  NodeCornerMap map;
  Real* corner_forces(size_t block) { return cf.data() + 2 * static_cast<size_t>(corner_base[block]); }
  CoordinateMirror mirror;
  std::vector<Real> inv_mass;  // [1/kg]
  int threads = 1;

  // ---- the owners of the constructor's work
  StepControl control;  // dt, the update's coefficients, mass scaling
  PrescribedVelocities prescribed;
  EnergyAccumulators energy;

  // ---- the step
  Step step = 0;
  bool forces_valid = false, forces_have_energy = false;
  corotational::Energies elem_energy;
  Real contact_stored = 0;
  // Per rigid wall, the impulse it gave the grains since the start, sum of
  // G^n dt over the steps [N s per thickness b]: the time average of a
  // wall's load over any window, which a sample of the force at one instant
  // (contacts last microseconds) does not resolve.
  std::vector<WallResultant> wall_impulse;
  // Per-step scratch of the node update, kept to avoid allocating every step.
  std::vector<int> step_bad;
  std::vector<Real> step_mvv;
  std::vector<Real> sms_v0x, sms_v0y;  // v^{n-1/2}: damping of the added mass
  std::vector<Real> sms_fx, sms_fy;    // effective forces M a_s [N] (selective mass scaling)
  Counters counters;

  // ---- bulk viscosity (solver/elements/bulk_viscosity.hpp): one state per
  // block, empty when off. cur holds W of the step bulk_step.
  std::vector<BulkViscosityBlock> bulk;
  Step bulk_step = -1;
  BulkStepCheck bulk_check;  // the quadratic term's step check (bulk_viscosity_step.hpp)

  // ---- quiescent grains (solver/activity/). The loops run over the ranges of
  // active elements per block and of active nodes; with activity off there is
  // one range per block and one node range, which is exactly the all-active
  // loop (same chunks, same bits).
  std::unique_ptr<ActivityManager> activity;
  std::uint64_t activity_generation = 0;
  std::vector<std::vector<IndexRange>> elem_ranges;  // per block
  std::vector<IndexRange> node_ranges;
  Index n_active_elements = 0;
  Index n_active_fem_bodies = 0;  // grains the element update advances this step

  // ---- the parallel phases' work (phase_work.hpp): pieces of the active
  // ranges, rebuilt with them (build_phase_work), and per-piece sums.
  PhaseWork elem_work;  // pieces of elem_ranges, group = block
  PhaseWork node_work;  // pieces of node_ranges
  std::vector<corotational::Energies> piece_energy;
  std::vector<Real> piece_power, piece_sum;
  std::vector<int> piece_bad;
  // Per phase, team or calling thread (solver/core/team_chooser.hpp), above
  // the floors team_elements, team_nodes (set_team_thresholds).
  TeamChooser elem_chooser, gather_chooser, node_chooser, ledger_chooser, stress_chooser;
  std::vector<TeamChooser*> choosers() {
    return {&elem_chooser, &gather_chooser, &node_chooser, &ledger_chooser, &stress_chooser};
  }
  Index team_elements = kTeamElements, team_nodes = kTeamNodes;
  void build_phase_work();  // quiescent_grains.cpp, with the ranges
  // Runs body(p) over the pieces of w, on the team c chooses.
  template <class Body>
  void run_phase(TeamChooser& c, const PhaseWork& w, Index floor, Body&& body) {
    run_chosen(c, w.n_pieces() > 1 ? threads : 1, w.n_items(), floor, [&](const int T) { run_pieces(w, T, body); });
  }

  // ---- reduced-order grains (solver/fidelity/): null when every grain is
  // fem. Their elements and nodes are in none of the ranges above; their
  // nodes' contact forces are cleared over reduced_node_ranges.
  std::unique_ptr<ReducedGrains> reduced;
  std::vector<IndexRange> reduced_node_ranges;
  // Positions with the reduced grains' static correction (stress_positions).
  std::vector<Real> recovery_x, recovery_y;
  Step fem_grain_steps = 0;
  bool quiescent_nodes_stale = false;
  // Time: t_base + (step - step_base) dt; a jump between contacts moves the base.
  Real t_base = 0;
  Step step_base = 0;
  Real next_stop = std::numeric_limits<Real>::infinity();
  bool continuing_advance = false;  // continue_interrupted_advance(): the next advance_to keeps next_stop

  Impl(Model& m, const SolverSettings& s) : model(m), settings(s) {}

  Real dt() const { return control.dt; }
  Real time() const { return t_base + static_cast<Real>(step - step_base) * control.dt; }
  [[noreturn]] void fail(const std::string& what) const;

  // ---- construction (explicit_solver.cpp)
  void build_elements();
  void build_masses();
  void build_contact(const ContactSettings& contact_settings);
  void build_activity();
  void build_bulk_viscosity();  // bulk_viscosity_state.cpp
  void build_reduced();         // reduced_grain_phase.cpp

  // ---- the step (explicit_step.cpp): advance() runs the phases in order.
  void advance();
  bool begin_step();  // wake/sleep; true when a jump took the whole step
  StepPlan plan_step() const;
  void step_forces(const StepPlan& p);
  void advance_grains(const StepPlan& p);  // the seam: how each kind of grain moves
  void update_deformable_grains(const StepPlan& p);
  Real update_nodes(const StepPlan& p);
  void prescribed_motion(const StepPlan& p, Real& mvv);
  void added_mass_damping(Real& mvv);
  void check_node_pass() const;
  void advance_quiescent_grains();
  void advance_reduced_grains();  // reduced_grain_phase.cpp
  // The node positions stresses are read from: the nodes, or where reduced
  // grains recover their stresses with the static correction, a copy with
  // body `only`'s (-1: every body's) correction added; corrected[b] = 1 for
  // the bodies that got one (sized to the bodies).
  void stress_positions(Index only, const Real*& x, const Real*& y, std::vector<std::uint8_t>& corrected);
  void ranges_from_mask(const std::vector<std::uint8_t>* active);
  void advance_boundaries(const StepPlan& p);
  void wrap_periodic(bool patch_xy);
  void measure_wrap_reach();
  std::vector<Real> wrap_reach;  // per body: bound on its centroid's distance from its first node [m] (x)
  void end_step(const StepPlan& p);
  [[noreturn]] void report_non_finite() const;

  // ---- forces and the ledger (explicit_forces.cpp)
  Real* update_fx();
  Real sms_ledger_kinetic(const Real* ufx, const Real* ufy, Real& kinetic_mean, Real& d_tail);
  void element_pass(bool energy, bool from_mirror = false);
  [[noreturn]] void report_inverted_element() const;
  void compute_forces(bool energy);
  void add_contact_forces();
  void ensure_forces(bool energy);
  // ---- bulk viscosity's state (bulk_viscosity_state.cpp)
  corotational::BulkKernelView bulk_view(size_t block);
  void bulk_begin_pass(bool& book);
  void bulk_end_pass(bool book, const std::vector<Real>& power);
  void clear_bulk_of_inactive();
  void check_bulk_viscosity_steps();
  void ledger_pass();
  void check_energy();
  std::string worst_body_text() const;
  Real body_ke(Index b) const;

  // ---- quiescent grains (quiescent_grains.cpp)
  void all_active_ranges();
  void rebuild_active_ranges();
  Real body_elastic_energy(Index b);
  void activity_pre_step();
  bool try_jump();
  void wake_grains(Real t);
  void body_internal_forces(Index b, const Real* x, const Real* y, Real* fx, Real* fy);
  void body_viscous_forces(Index b, const Real* vx, const Real* vy, Real* fx, Real* fy);  // reduced_grain_phase.cpp
  void sync_quiescent_nodes();
};

}  // namespace granfem
