// Bulk viscosity's state in the solver (solver/elements/bulk_viscosity.hpp):
// per block the reference areas, the coefficients rho Q1^2 and rho Q2 c, and
// W = w q cof(F) of the last two steps, which the central-difference booking
// of its work needs (explicit_forces.cpp). The kernel pass of a new step swaps
// the two arrays and books its dissipation once; a second pass over the same
// state (the ledger's energy pass after a fast one) gives the same forces and
// books nothing.
#include <cmath>
#include <string>
#include <utility>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {

void ExplicitSolver::Impl::build_bulk_viscosity() {
  const BulkViscosity& bv = settings.bulk_viscosity;
  if (!(bv.quadratic >= 0 && bv.linear >= 0 && std::isfinite(bv.quadratic) && std::isfinite(bv.linear)))
    throw Error("solver settings: bulk_viscosity quadratic and linear must be finite and >= 0");
  bulk.clear();
  if (!bv.on()) return;
  for (const ElementReference& r : refs) {
    BulkViscosityBlock b;
    b.area0.assign(r.n, 0);
    for (int p = 0; p < r.npt; ++p)
      for (Index e = 0; e < r.n; ++e) b.area0[e] += r.wt[p * r.n + e] / model.thickness;
    b.prev.assign(static_cast<size_t>(4 * r.npt) * r.n, 0);
    b.cur = b.prev;
    // c: the dilatational wave speed of the plane mode, sqrt((lambda + 2 mu) / rho).
    const Real c = std::sqrt((r.lambda + 2 * r.mu) / r.rho);
    b.rho_q1sq = r.rho * bv.quadratic * bv.quadratic;
    b.rho_q2c = r.rho * bv.linear * c;
    bulk.push_back(std::move(b));
  }
}

corotational::BulkKernelView ExplicitSolver::Impl::bulk_view(size_t block) {
  BulkViscosityBlock& b = bulk[block];
  return {
      model.nodes.vx.data(), model.nodes.vy.data(), b.area0.data(), b.prev.data(), b.cur.data(), b.rho_q1sq, b.rho_q2c};
}

// [out] book: this pass is the first over the state of this step (it books
// the dissipation); W_{n-1} is then what the last step's pass wrote.
void ExplicitSolver::Impl::bulk_begin_pass(bool& book) {
  book = !bulk.empty() && bulk_step != step;
  if (!book) return;
  for (BulkViscosityBlock& b : bulk) std::swap(b.prev, b.cur);
}

// The step's dissipation -dt/2 sum (W_n + W_{n-1}) : F_dot, per-thread sums
// added in chunk order [J].
void ExplicitSolver::Impl::bulk_end_pass(bool book, const std::vector<Real>& power) {
  if (!book) return;
  Real p = 0;
  for (const Real w : power) p += w;
  energy.bulk_sum += -0.5 * control.dt * p;
  bulk_step = step;
}

// A sleeping grain's elements have no W: zeroed when it falls asleep, so the
// first pass after its wake books only its own half-step (its vibration while
// asleep is damped modally, solver/activity/grain_modes.hpp).
void ExplicitSolver::Impl::clear_bulk_of_inactive() {
  if (bulk.empty() || !activity) return;
  for (Index bd = 0; bd < model.n_bodies(); ++bd) {
    if (activity->active(bd)) continue;
    const Body& body = model.bodies[bd];
    BulkViscosityBlock& b = bulk[body.block];
    const Index n = refs[body.block].n;
    for (size_t k = 0; k < b.prev.size() / n; ++k)
      for (Index e = body.elem_begin; e < body.elem_end; ++e) {
        b.prev[k * n + e] = 0;
        b.cur[k * n + e] = 0;
      }
  }
}

// The quadratic term's share of the stable step (bulk_viscosity_step.hpp),
// at a ledger pass: every updated element grain (not asleep, not reduced) at
// x^n, v^{n-1/2}; a limit below the step in use stops the run.
void ExplicitSolver::Impl::check_bulk_viscosity_steps() {
  if (bulk.empty()) return;
  for (Index bd = 0; bd < model.n_bodies(); ++bd) {
    if ((activity && !activity->active(bd)) || (reduced && reduced->reduced(bd))) continue;
    const Body& body = model.bodies[bd];
    check_bulk_viscosity_step(refs[body.block], bulk[body.block], model.nodes, body.block, body.elem_begin,
                              body.elem_end, step, bulk_check);
  }
  ++bulk_check.checks;
  if (bulk_check.step >= control.dt) return;
  fail("bulk viscosity: element " + std::to_string(bulk_check.element) + " of block " +
       std::to_string(bulk_check.block) + " compresses at " + format_printf("%.4g", -bulk_check.rate) +
       " 1/s; with the quadratic term (solver.bulk_viscosity.quadratic) its stable step is " +
       format_printf("%.4e", bulk_check.step) + " s, below the step in use " + format_printf("%.4e", control.dt) +
       " s: lower solver.dt_safety or the quadratic coefficient");
}

}  // namespace granfem
