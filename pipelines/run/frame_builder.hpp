// Builds a frame::Frame (the one interface to render/, docs/ARCHITECTURE.md) from the
// solver's current state: what the plan asked for at this step and nothing
// more (von Mises only when the frame shows it, contacts only for chains).
#pragma once
#include <vector>

#include "frame/frame.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

// [in] s: the solver (its model's current state); with_von_mises: fill
// cell_fields["von_mises"] [Pa]; with_contacts: fill contacts from the last
// step's pair resultants (recording must have been on for that step).
// [in,out] scratch: reused buffer for the von Mises field.
// The frame holds the model's own nodes and cells (what VTU output takes).
frame::Frame make_frame(ExplicitSolver& s, bool with_von_mises, bool with_contacts, std::vector<Real>& scratch);

// For the pictures of an x-periodic model (no-op otherwise): a body that
// reaches past x_max (x_min) is drawn a second time shifted by -L (+L): its
// image nodes and cells are appended after the model's (same body id and
// fields), so a grain on the seam shows on both edges of the cell and a
// deformable wall's strip, one period long but carried along by U t, still
// covers the whole view. [in] m: the model f was made from (make_frame: its
// first nodes are the model's, as the solver's current_nodes() gave them).
void append_periodic_images(frame::Frame& f, const Model& m);

// The drawable polyline of a rigid wall (asperities as half-disks) over
// [x_lo, x_hi] along the wall line [m].
frame::WallPolyline wall_polyline(const RigidWall& w, Real x_lo, Real x_hi);

}  // namespace granfem::run
