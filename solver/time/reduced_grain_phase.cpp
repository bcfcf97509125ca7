// Reduced-order grains in the explicit solver (solver/fidelity/): which
// bodies they are, the step their retained modes and their contact allow, and
// their phase of the step.
#include <algorithm>
#include <cmath>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/elements/bulk_viscosity.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {

// After the masses: the reduced grains' bases (from the elements' stiffness and,
// with bulk viscosity, its viscous forces), then the elements' step over the
// element grains only, and the retained modes' step.
void ExplicitSolver::Impl::build_reduced() {
  if (!settings.fidelity.any_reduced()) return;
  if (control.sms || control.added_mass_fraction > 0)
    throw Error("solver settings: mass scaling and reduced-order grains (fidelity) cannot be combined");
  std::vector<std::uint8_t> pinned(model.n_bodies(), 0);
  for (const PrescribedVelocity& p : model.prescribed)
    for (Index b = 0; b < model.n_bodies(); ++b)
      if (p.node >= model.bodies[b].node_begin && p.node < model.bodies[b].node_end) pinned[b] = 1;
  BodyForceFunction viscous;
  if (!bulk.empty())
    viscous = [this](Index b, const Real* vx, const Real* vy, Real* fx, Real* fy) {
      body_viscous_forces(b, vx, vy, fx, fy);
    };
  reduced = std::make_unique<ReducedGrains>(
      model, settings.fidelity, pinned,
      [this](Index b, const Real* x, const Real* y, Real* fx, Real* fy) { body_internal_forces(b, x, y, fx, fy); },
      viscous);
  if (!reduced->any()) {
    reduced.reset();
    return;
  }
  std::vector<std::vector<std::uint8_t>> skip(refs.size());
  for (size_t k = 0; k < refs.size(); ++k) skip[k].assign(refs[k].n, 0);
  for (Index b = 0; b < model.n_bodies(); ++b)
    if (reduced->reduced(b)) {
      const Body& body = model.bodies[b];
      std::fill(skip[body.block].begin() + body.elem_begin, skip[body.block].begin() + body.elem_end, 1);
    }
  control.set_element_limit(refs, &bulk, &skip);
  control.add_mode_limit(reduced->modes_stable_dt());
}

// The viscous forces of a body's velocity field (bulk viscosity's linear
// term at the reference): the damping probe of mode sets.
void ExplicitSolver::Impl::body_viscous_forces(Index b, const Real* vx, const Real* vy, Real* fx, Real* fy) {
  const Body& body = model.bodies[b];
  std::fill(fx + body.node_begin, fx + body.node_end, 0.0);
  std::fill(fy + body.node_begin, fy + body.node_end, 0.0);
  bulk_viscosity_reference_forces(refs[body.block], bulk[body.block], body.elem_begin, body.elem_end, vx, vy, fx, fy);
}

// The reduced grains' phase: their coordinates from the contact forces at
// x^n, their boundary nodes placed at x^{n+1}; the damping they did booked.
void ExplicitSolver::Impl::advance_reduced_grains() {
  if (!reduced) return;
  const ReducedStepWork w = reduced->advance(model, control.cd, settings.damping_alpha);
  if (w.bad_body >= 0)
    fail("reduced grain " + std::to_string(w.bad_body) + " (" + model.bodies[w.bad_body].shape + ", " +
         grain_model_name(reduced->model_of(w.bad_body)) + "): its coordinates are not finite");
  energy.damping_sum += w.damping;
  energy.bulk_sum += w.modal;
}

void ExplicitSolver::Impl::stress_positions(Index only, const Real*& x, const Real*& y,
                                            std::vector<std::uint8_t>& corrected) {
  const Nodes& nd = model.nodes;
  x = nd.x.data();
  y = nd.y.data();
  corrected.assign(model.n_bodies(), 0);
  if (!reduced || !reduced->recovers_static_stress()) return;
  recovery_x.resize(nd.x.size());
  recovery_y.resize(nd.y.size());
  const Index first = only < 0 ? 0 : only, last = only < 0 ? model.n_bodies() : only + 1;
  const Index node_begin = model.bodies[first].node_begin, node_end = model.bodies[last - 1].node_end;
  std::copy(nd.x.begin() + node_begin, nd.x.begin() + node_end, recovery_x.begin() + node_begin);
  std::copy(nd.y.begin() + node_begin, nd.y.begin() + node_end, recovery_y.begin() + node_begin);
  for (Index b = first; b < last; ++b)
    corrected[b] = reduced->add_static_correction(model, b, recovery_x.data(), recovery_y.data()) ? 1 : 0;
  x = recovery_x.data();
  y = recovery_y.data();
}

}  // namespace granfem
