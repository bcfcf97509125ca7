// The contact system's state (contact_system.hpp): the boundary, the
// candidate slot lists of the three contact kinds with their friction
// histories and per-step results, the broad-phase bookkeeping and the
// statistics. Shared by the files of the contact system only.
#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "solver/contact/body_dashpot.hpp"
#include "solver/contact/boundary_extraction.hpp"
#include "solver/contact/broad_phase_grid.hpp"
#include "solver/contact/candidate_slots.hpp"
#include "solver/contact/contact_slot.hpp"
#include "solver/contact/contact_system.hpp"

namespace granfem {

struct ContactSystem::Impl {
  ContactSettings settings;
  ContactStats stats;
  std::vector<PairResultant> pairs;
  std::vector<WallResultant> wall_forces;  // per wall, of the last gather

  BoundarySurface surf;
  BroadPhaseGrid grid;
  CandidateSlots seg_cand, seg_cand_old;              // node-to-segment
  CandidateSlots wall_cand, wall_cand_old;            // node-to-wall
  CandidateSlots asp_cand, asp_cand_old;              // rough walls: asperity against grain chords
  std::vector<SlipHistory> asp_hist, asp_hist_old;    // per asperity slot
  std::vector<SlipHistory> seg_hist, seg_hist_old;    // elastic slip per body slot
  std::vector<SlipHistory> wall_hist, wall_hist_old;  // per wall slot
  // With an active set: the lists of the last build over every body, from
  // which the active bodies' slots are taken (contact_active_set.cpp).
  CandidateSlots seg_full, wall_full, asp_full;
  bool full_valid = false;          // the *_full lists are those of the last build
  bool active_set_changed = false;  // set_active_bodies since the last add_forces
  // Per slot of this step: a flag byte (kSlotActive | kSlotDeep), written for
  // every slot, and the full result, written only where a flag is set. The
  // full 144-byte result for every slot was 80 MB written and read back per
  // step at 20,000 grains (558k slots, ~0.5 % of them touching): the
  // superlinear part of the contact-scaling benchmark.
  std::vector<SlotResult> seg_out, wall_out, asp_out;
  std::vector<std::uint8_t> seg_flag, wall_flag, asp_flag;
  std::vector<Real> x_build, y_build;  // boundary node positions at the last build [m]
  std::vector<Real> wall_ux_build, wall_uy_build;
  std::vector<char> deep_prev, deep_now;  // per boundary node: beyond the pass-through depth
  bool built = false;
  Real skin = 0;
  Real max_segment_length = 0;  // longest boundary segment (reference, x 1.25 for stretch) [m]
  // Smooth master surface (smooth_segment.hpp): per segment, whether its
  // start vertex a is a sharp corner (fixed from the reference geometry), and
  // the broad-phase padding and the rebuild travel that cover the curve's
  // departure from the chord (update_curve_pad).
  std::vector<char> vertex_sharp;
  Real curve_pad = 0;       // added to the skin of the segment candidates [m]
  Real rebuild_travel = 0;  // a node or wall moving farther than this since the build triggers a rebuild [m]
  Real offset_bound = 0;    // bound of any curve's offset from its chord until the next rebuild [m]
  void update_curve_pad(const Model& model);
  // OpenMP threads of the slot loops (results do not depend on it: the gather
  // is serial in slot order). The solver sets its own count.
  int threads = 1;
  TeamChooser seg_chooser, wall_chooser, asp_chooser;  // of the slot loops (team_chooser.hpp)
  std::array<TeamChooser*, 3> choosers() { return {&seg_chooser, &wall_chooser, &asp_chooser}; }

  // Active bodies (quiescent grains sleep): nullptr = all. Boundary-node ranges of the active
  // bodies, so the per-step rebuild check visits active nodes only.
  const std::vector<std::uint8_t>* active = nullptr;
  std::vector<std::pair<Index, Index>> active_node_ranges;
  void filter_inactive(const Model& model);       // the active bodies' slots of the full lists
  void apply_active_set(const Model& model);      // filter again for a changed active set
  void keep_old_lists();                          // the lists and histories become the *_old ones
  void adopt_lists();                             // histories carried from the *_old lists; scratch sized

  // Friction per pair of groups (LAMMPS init_one style table, built once).
  Index n_groups = 0;
  std::vector<FrictionLaw> law;
  std::vector<char> has_law;
  // Normal damping per pair of groups (DampingPair), and the body dashpot's
  // state (body_dashpot.hpp).
  std::vector<Real> zeta;
  std::vector<char> body_dashpot;
  bool any_body_dashpot = false;
  BodyDashpot dashpot;

  // Scratch for the active-pair count.
  std::vector<Index> stamp, dir_begin, dir_master;

  void rebuild(const Model& model);
  bool needs_rebuild(const Model& model) const;
  Index group_pair(Index ga, Index gb) const { return ga * n_groups + gb; }

  // One step of add_forces: what the slots read, and the serial gather of
  // their results in slot order (contact_gather.cpp).
  SlotContext slot_context(const Model& model, Real dt) const;
  void gather(Model& model, Real dt, Real& stored_energy, Real& friction_dissipated, Real& damping_dissipated,
              Real& wall_work);
  Index count_active_pairs(Index n_bodies) const;
  struct Gather;
  void check_restored_slots() const;  // throws Error on a slot out of range
};

}  // namespace granfem
