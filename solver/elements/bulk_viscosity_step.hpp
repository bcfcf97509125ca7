// The stable step with both terms of bulk viscosity at the current state.
// The step is fixed for a run (same bits at any thread count, and a resumed
// run takes the step it started with), sized at the start with the linear
// term's damping ratio (StepControl::set_element_limit). The quadratic term's
// ratio Q1^2 l |eps_v_dot| / c (LS-DYNA Theory Manual, "Time Step Control":
// dt = l / (Q + sqrt(Q^2 + c^2)), Q = Q1^2 l |eps_v_dot| + Q2 c) depends on the
// compression rates the run meets, so it is checked as the run goes, at every
// ledger pass (solver.energy_check_interval steps, 100 by default: an impact
// of these grains lasts thousands of steps, so a check sees its peak rate): each
// updated element's damped limit (2 / omega_max) (sqrt(1 + xi^2) - xi) with
// xi = xi_linear + xi_quadratic, against the step in use.
#pragma once
#include <limits>

#include "solver/core/types.hpp"
#include "solver/elements/bulk_viscosity.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/model/nodes.hpp"

namespace granfem {

// What the checks saw over the run (saved with the solver state).
struct BulkStepCheck {
  Real step = std::numeric_limits<Real>::infinity();  // smallest damped limit seen [s]
  Real xi_quadratic = 0;                              // largest quadratic-term ratio seen [-]
  Real rate = 0;                                      // volumetric strain rate of the element with `step` [1/s]
  Index block = -1, element = -1;                     // that element
  Step step_seen = -1;                                // the step it was seen at
  Step checks = 0;                                    // ledger passes that checked
};

// Checks elements [begin, end) of block `block` at the nodes' x^n and
// v^{n-1/2}, every integration point; folds what it finds into `seen` (its
// step_seen set to `step` where the smallest limit is new).
// [in] r, b: the block's reference data and bulk viscosity state.
void check_bulk_viscosity_step(const ElementReference& r, const BulkViscosityBlock& b, const Nodes& nodes, Index block,
                               Index begin, Index end, Step step, BulkStepCheck& seen);

}  // namespace granfem
