// The explicit time loop (see explicit_solver.hpp): construction, the public
// accessors and the on-demand queries. The state and the step's phases are in
// explicit_solver_impl.hpp; the energy ledger's discrete balance is derived in
// explicit_forces.cpp.
#include "solver/time/explicit_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/lumped_mass.hpp"
#include "solver/materials/von_mises.hpp"
#include "solver/time/explicit_solver_impl.hpp"

namespace granfem {
namespace {

void validate_settings(const Model& model, const SolverSettings& settings) {
  if (!(settings.dt_safety > 0 && settings.dt_safety <= 1))
    throw Error("solver settings: dt_safety = " + format_printf("%g", settings.dt_safety) + " must be in (0, 1]");
  if (settings.damping_alpha < 0) throw Error("solver settings: damping_alpha must be >= 0 [1/s]");
  if (settings.hourglass_coefficient < 0) throw Error("solver settings: hourglass_coefficient must be >= 0");
  if (model.n_elements() == 0) throw SceneError("model has no elements");
}

}  // namespace

// The element reference data (SoA) per block, the corner-force arrays, the
// node-corner map, the stress arrays and the coordinate mirror.
void ExplicitSolver::Impl::build_elements() {
  Index base = 0;
  for (size_t b = 0; b < model.blocks.size(); ++b) {
    ElementBlock& blk = model.blocks[b];
    if (blk.material < 0 || blk.material >= static_cast<Index>(model.materials.size()))
      throw SceneError("block " + std::to_string(b) + ": material " + std::to_string(blk.material) + " does not exist");
    const auto& mat = std::get<LinearElastic>(model.materials[blk.material]);
    refs.push_back(
        build_element_reference(blk, model.nodes, mat, model.plane, model.thickness, settings.hourglass_coefficient));
    corner_base.push_back(base);
    base += refs.back().npe * refs.back().n;
    const size_t npts = static_cast<size_t>(points_per_element(blk.kind)) * blk.n_elements();
    blk.sxx.assign(npts, 0);
    blk.syy.assign(npts, 0);
    blk.sxy.assign(npts, 0);
    blk.szz.assign(npts, 0);
  }
  cf.assign(2 * (static_cast<size_t>(base) + 1), 0);  // + the map's zero slot (never written)
  std::vector<const std::vector<Index>*> conns;
  for (const auto& r : refs) conns.push_back(&r.conn);
  map = build_node_corner_map(model.nodes.n_nodes(), conns, corner_base);
  mirror.init(settings.coordinate_mirror, map, refs, model.nodes.n_nodes());
}

// Lumped masses (row sum), their inverses, the elements' stable step and the
// mass scaling.
void ExplicitSolver::Impl::build_masses() {
  assemble_lumped_mass(model, refs);
  inv_mass.resize(model.nodes.mass.size());
  for (size_t i = 0; i < inv_mass.size(); ++i) inv_mass[i] = 1.0 / model.nodes.mass[i];
  // Bulk viscosity's linear term lowers each element's step to its damped
  // central-difference limit (bulk_viscosity_step_factor).
  control.set_element_limit(refs, &bulk);
  control.scale_masses(model, settings, inv_mass);
}

void ExplicitSolver::Impl::build_contact(const ContactSettings& contact_settings) {
  contact = std::make_unique<ContactSystem>(model, contact_settings);
  contact->set_threads(threads);
  if (reduced && settings.fidelity.contact_compliance)
    contact->set_compliance(reduced->contact_compliance(model.nodes.n_nodes()));
  control.add_contact_limit(model, *contact, reduced.get(), settings.fidelity.engaged_nodes);
}

void ExplicitSolver::Impl::build_activity() {
  if (settings.damping_alpha != 0)
    throw Error(
        "solver settings: activity (quiescent grains) needs damping_alpha = 0: a free "
        "rigid grain under mass-proportional damping is not advanced exactly");
  bool ranges_ok = model.n_bodies() > 0;
  for (const Body& b : model.bodies) ranges_ok = ranges_ok && b.elem_end > b.elem_begin && b.node_end > b.node_begin;
  if (!ranges_ok) throw SceneError("solver settings: activity needs every body's node and element ranges");
  activity = std::make_unique<ActivityManager>(model, settings.activity);
  activity->set_force_function(
      [this](Index b, const Real* x, const Real* y, Real* fx, Real* fy) { body_internal_forces(b, x, y, fx, fy); });
  if (!bulk.empty())  // kept vibrations damped as the element run damps them (bulk viscosity's linear term)
    activity->set_damping_function([this](Index b, const Real* vx, const Real* vy, Real* fx, Real* fy) {
      body_viscous_forces(b, vx, vy, fx, fy);
    });
  for (const PrescribedVelocities::Fix& f : prescribed.fixes()) activity->pin(model.nodes.body[f.node]);
  if (reduced)  // a sleeping reduced grain keeps only the vibration it carries
    for (Index b = 0; b < model.n_bodies(); ++b)
      if (reduced->reduced(b)) activity->cap_modes(b, reduced->omega_max_of(b));
  rebuild_active_ranges();
}

ExplicitSolver::ExplicitSolver(Model& model, const SolverSettings& settings,
                               const std::optional<ContactSettings>& contact)
    : impl_(std::make_unique<Impl>(model, settings)) {
  Impl& s = *impl_;
  validate_settings(model, settings);
  // Default thread count: every core. It is an upper bound: each phase takes
  // a team only when its work of the step pays for one (phase_work.hpp), so a
  // dilute cell of a few awake grains runs on one thread and a dense one on all.
  set_threads(settings.threads > 0 ? settings.threads : omp_get_max_threads());
  s.build_elements();
  s.build_bulk_viscosity();
  s.build_masses();
  s.build_reduced();
  if (contact && contact->enabled) s.build_contact(*contact);
  s.control.choose_step(settings);
  s.prescribed.merge(model);
  s.prescribed.start(model.nodes);
  if (model.periodic_x && !(model.x_max > model.x_min)) throw SceneError("periodic_x needs x_max > x_min");
  s.energy.set_scales(model);
  s.all_active_ranges();
  if (settings.activity.enabled) s.build_activity();
}

ExplicitSolver::~ExplicitSolver() = default;

void ExplicitSolver::step() { impl_->advance(); }

void ExplicitSolver::set_next_stop(Real t) { impl_->next_stop = t; }
Real ExplicitSolver::added_mass_fraction() const { return impl_->control.added_mass_fraction; }
void ExplicitSolver::sync_quiescent_nodes() { impl_->sync_quiescent_nodes(); }
const Nodes& ExplicitSolver::current_nodes() const {
  impl_->sync_quiescent_nodes();
  return impl_->model.nodes;
}
const ActivityManager* ExplicitSolver::activity() const { return impl_->activity.get(); }

void ExplicitSolver::run(Step max_steps) {
  Impl& s = *impl_;
  // Steps until t >= t_end; time is step * dt exactly, so count steps.
  // t_end <= 0: no end time, max_steps alone bounds the run.
  const bool timed = s.settings.t_end > 0;
  const Step target = timed ? static_cast<Step>(std::ceil(s.settings.t_end / s.control.dt * (1 - 1e-12))) : 0;
  if (!timed && max_steps < 0) return;
  Step done = 0;
  // Jumps between contacts move by whole steps, so time is still step * dt;
  // the test on time also holds for a state restored with a moved time base.
  auto before_end = [&] { return s.activity ? s.time() < s.settings.t_end * (1 - 1e-12) : s.step < target; };
  while ((!timed || before_end()) && (max_steps < 0 || done < max_steps)) {
    s.advance();
    ++done;
  }
}

void ExplicitSolver::advance_to(Step target, bool record_pairs, const std::function<void(Step)>& on_step,
                                const std::function<bool()>& stop) {
  Impl& s = *impl_;
  const bool keep_stop = s.continuing_advance;
  s.continuing_advance = false;
  if (s.step >= target) return;
  // t_base + (k0 - step_base) dt + (target - k0) dt is not the same double
  // for every start k0: a continued advance keeps the value its start gave.
  if (!keep_stop) s.next_stop = s.time() + static_cast<Real>(target - s.step) * s.control.dt;
  while (s.step < target) {
    if (s.contact) s.contact->set_record_pair_forces(record_pairs && s.step + 1 == target);
    s.advance();
    if (on_step) on_step(s.step);
    if (stop && s.step < target && stop()) return;
  }
}

void ExplicitSolver::continue_interrupted_advance() { impl_->continuing_advance = true; }

Real ExplicitSolver::time() const { return impl_->time(); }
Step ExplicitSolver::step_count() const { return impl_->step; }
Real ExplicitSolver::dt() const { return impl_->control.dt; }
Real ExplicitSolver::stable_dt() const { return impl_->control.stable_dt; }
const EnergyLedger& ExplicitSolver::energy() const { return impl_->energy.ledger; }
void ExplicitSolver::update_energy() { impl_->ledger_pass(); }

void ExplicitSolver::update_stresses() {
  Impl& s = *impl_;
  s.sync_quiescent_nodes();
  const Real *x, *y;
  std::vector<std::uint8_t> corrected;
  s.stress_positions(-1, x, y, corrected);
  Index n_elements = 0;
  for (const ElementReference& r : s.refs) n_elements += r.n;
  run_chosen(s.stress_chooser, s.threads, n_elements, s.team_elements, [&](const int T) {
    for_each_thread(T, [&](const int t) {
      for (size_t b = 0; b < s.refs.size(); ++b) {
        Index begin, end;
        chunk(s.refs[b].n, t, T, begin, end);
        element_stresses(s.refs[b], x, y, begin, end, s.model.blocks[b]);
      }
    });
  });
  // A rigid grain without a static correction carries no stress: exactly 0,
  // not the round-off of a rigid placement.
  if (!s.reduced) return;
  for (Index b = 0; b < s.model.n_bodies(); ++b) {
    if (s.reduced->model_of(b) != GrainModelKind::rigid || corrected[b]) continue;
    const Body& body = s.model.bodies[b];
    ElementBlock& blk = s.model.blocks[body.block];
    const auto np = static_cast<std::ptrdiff_t>(points_per_element(blk.kind));
    for (std::vector<Real>* v : {&blk.sxx, &blk.syy, &blk.sxy, &blk.szz})
      std::fill(v->begin() + body.elem_begin * np, v->begin() + body.elem_end * np, 0.0);
  }
}

void ExplicitSolver::von_mises(std::vector<Real>& out) const {
  Impl& s = *impl_;
  const_cast<ExplicitSolver*>(this)->update_stresses();
  out.clear();
  out.reserve(s.model.n_elements());
  for (const ElementBlock& blk : s.model.blocks) {
    const int np = points_per_element(blk.kind);
    for (Index e = 0; e < blk.n_elements(); ++e) {
      // Element value: von Mises of the element-mean stress (points averaged).
      Real a = 0, b = 0, c = 0, d = 0;
      for (int p = 0; p < np; ++p) {
        const size_t k = static_cast<size_t>(e) * np + p;
        a += blk.sxx[k];
        b += blk.syy[k];
        c += blk.sxy[k];
        d += blk.szz[k];
      }
      out.push_back(granfem::von_mises(a / np, b / np, c / np, d / np));
    }
  }
  s.counters.von_mises_evaluations += s.model.n_elements();
}

Real ExplicitSolver::von_mises_of(Index block, Index element) const {
  Impl& s = *impl_;
  s.sync_quiescent_nodes();
  ElementBlock& blk = s.model.blocks.at(block);
  const Real* x = s.model.nodes.x.data();
  const Real* y = s.model.nodes.y.data();
  if (s.reduced && !blk.body.empty()) {
    const Index b = blk.body.at(element);
    std::vector<std::uint8_t> corrected;
    s.stress_positions(b, x, y, corrected);
    if (s.reduced->model_of(b) == GrainModelKind::rigid && !corrected[b]) return 0;
  }
  element_stresses(s.refs.at(block), x, y, element, element + 1, blk);
  const int np = points_per_element(blk.kind);
  Real a = 0, b = 0, c = 0, d = 0;
  for (int p = 0; p < np; ++p) {
    const size_t k = static_cast<size_t>(element) * np + p;
    a += blk.sxx[k];
    b += blk.syy[k];
    c += blk.sxy[k];
    d += blk.szz[k];
  }
  ++s.counters.von_mises_evaluations;
  return granfem::von_mises(a / np, b / np, c / np, d / np);
}

Real ExplicitSolver::body_kinetic_energy(Index body) const {
  impl_->sync_quiescent_nodes();
  return impl_->body_ke(body);
}

namespace {
// Mass-weighted means of two nodal fields over a body's nodes.
void body_mass_mean(const Model& model, Index body, const std::vector<Real>& a, const std::vector<Real>& b,
                    Real& mean_a, Real& mean_b) {
  const Nodes& nd = model.nodes;
  const Body& bd = model.bodies.at(body);
  Real m = 0, sa = 0, sb = 0;
  for (Index i = bd.node_begin; i < bd.node_end; ++i) {
    m += nd.mass[i];
    sa += nd.mass[i] * a[i];
    sb += nd.mass[i] * b[i];
  }
  mean_a = sa / m;
  mean_b = sb / m;
}
}  // namespace

void ExplicitSolver::body_centroid(Index body, Real& cx, Real& cy) const {
  impl_->sync_quiescent_nodes();
  body_mass_mean(impl_->model, body, impl_->model.nodes.x, impl_->model.nodes.y, cx, cy);
}

void ExplicitSolver::body_mean_velocity(Index body, Real& vx, Real& vy) const {
  impl_->sync_quiescent_nodes();
  body_mass_mean(impl_->model, body, impl_->model.nodes.vx, impl_->model.nodes.vy, vx, vy);
}

Real ExplicitSolver::block_stable_dt(Index block) const { return impl_->control.block_dt.at(block); }
std::string ExplicitSolver::step_limited_by() const { return impl_->control.limited_by(impl_->model); }
void ExplicitSolver::controlling_element(Index& block, Index& element) const {
  block = impl_->control.ctrl_block;
  element = impl_->control.ctrl_element;
}
void ExplicitSolver::invalidate_forces() {
  impl_->forces_valid = false;
  impl_->forces_have_energy = false;
  impl_->mirror.invalidate();
}
void ExplicitSolver::set_threads(int threads) {
  impl_->threads = std::max(1, threads);
  if (impl_->contact) impl_->contact->set_threads(impl_->threads);
}
int ExplicitSolver::threads() const { return impl_->threads; }
void ExplicitSolver::set_team_thresholds(Index elements, Index nodes, bool adaptive) {
  impl_->team_elements = elements;
  impl_->team_nodes = nodes;
  for (TeamChooser* c : impl_->choosers()) c->set_adaptive(adaptive);
  if (impl_->contact) impl_->contact->set_team_adaptive(adaptive);
}
ExplicitSolver::TeamCounts ExplicitSolver::team_counts() const {
  TeamCounts n;
  const std::vector<TeamChooser*> own = impl_->choosers();
  std::vector<const TeamChooser*> all(own.begin(), own.end());
  if (impl_->contact)
    for (const TeamChooser* c : impl_->contact->team_choosers()) all.push_back(c);
  for (const TeamChooser* c : all) {
    n.team_phases += c->team_calls();
    n.serial_phases += c->serial_calls();
  }
  return n;
}

ContactSystem* ExplicitSolver::contact() { return impl_->contact.get(); }

void ExplicitSolver::wall_loads(std::vector<WallLoad>& out) const {
  const Model& m = impl_->model;
  out.clear();
  const std::vector<WallResultant>* res = impl_->contact ? &impl_->contact->wall_resultants() : nullptr;
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const RigidWall& wall = m.walls[w];
    const WallResultant g = res && res->size() == m.walls.size() ? (*res)[w] : WallResultant{};
    out.push_back(resolve_wall_load(wall.name, false, g.fx, g.fy, wall.nx, wall.ny, m.thickness, wall.length));
  }
  for (const WallStrip& s : m.wall_strips) {
    Real rx, ry;
    impl_->prescribed.body_reaction(m.nodes, s.body, rx, ry);
    out.push_back(resolve_wall_load(s.name, true, rx, ry, s.nx, s.ny, m.thickness, s.length));
  }
}
void ExplicitSolver::wall_impulses(std::vector<WallLoad>& out) const {
  const Model& m = impl_->model;
  out.clear();
  for (std::size_t w = 0; w < m.walls.size(); ++w) {
    const RigidWall& wall = m.walls[w];
    const WallResultant g = w < impl_->wall_impulse.size() ? impl_->wall_impulse[w] : WallResultant{};
    out.push_back(resolve_wall_load(wall.name, false, g.fx, g.fy, wall.nx, wall.ny, m.thickness, wall.length));
  }
}
const Model& ExplicitSolver::model() const { return impl_->model; }
const ExplicitSolver::Counters& ExplicitSolver::counters() const { return impl_->counters; }
const BulkStepCheck& ExplicitSolver::bulk_step_check() const { return impl_->bulk_check; }

GrainModelKind ExplicitSolver::grain_model(Index body) const {
  return impl_->reduced ? impl_->reduced->model_of(body) : GrainModelKind::fem;
}
Index ExplicitSolver::grain_modes(Index body) const { return impl_->reduced ? impl_->reduced->modes_of(body) : 0; }
ExplicitSolver::FidelityCounts ExplicitSolver::fidelity_counts() const {
  const Impl& s = *impl_;
  FidelityCounts c;
  c.fem_grain_steps = s.fem_grain_steps;
  if (s.reduced) {
    c.modal_grain_steps = s.reduced->grain_steps(GrainModelKind::modal);
    c.rigid_grain_steps = s.reduced->grain_steps(GrainModelKind::rigid);
    c.max_engaged_nodes = s.reduced->max_engaged_nodes();
    c.projection_dropped = s.reduced->dropped_energy();
  }
  return c;
}
Step ExplicitSolver::mirror_element_passes() const { return impl_->mirror.reads(); }

}  // namespace granfem
