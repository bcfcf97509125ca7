// The solve stage's report sections (see solve_report.hpp).
#include "pipelines/run/solve_report.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include "solver/activity/activity_manager.hpp"
#include "solver/contact/contact_system.hpp"

namespace granfem::run {

using nlohmann::json;

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

const char* mass_scaling_name(const config::RunConfig& c) {
  if (c.solver.mass_scaling.kind == MassScalingKind::selective) return "selective";
  if (c.solver.mass_scaling.kind == MassScalingKind::uniform || c.solver.mass_scaling_dt > 0) return "uniform";
  return "none";
}

json contact_report(ExplicitSolver& solver) {
  const ContactSystem* cts = solver.contact();
  if (!cts) return {{"max_penetration", 0}, {"max_active_pairs", 0}, {"enabled", false}};
  const ContactStats& st = cts->stats();
  return {{"max_penetration", st.max_penetration},
          {"max_penetration_rel", st.max_penetration_rel},
          {"max_active_pairs", st.max_active_pairs},
          {"broad_phase_rebuilds", st.broad_phase_rebuilds},
          // Changes of the active set (grains asleep or woken) taken by
          // filtering the last build's lists, without a rebuild.
          {"active_set_updates", st.active_set_updates},
          {"pass_through_events", st.pass_through_events}};
}

json counters_report(const ExplicitSolver& solver, const SolveTotals& t) {
  json k = {{"element_updates", solver.counters().element_updates},
            {"von_mises_evaluations", solver.counters().von_mises_evaluations},
            {"history_von_mises_cost_per_sample", t.history_von_mises_cost},
            {"frames_recorded", t.frames_recorded}};
  if (const ActivityManager* a = solver.activity()) {
    // What the quiescent grains saved, and what they cost the ledger.
    const Step all = solver.step_count() * static_cast<Step>(solver.model().n_elements());
    k["element_updates_skipped"] = all - solver.counters().element_updates;
    // Steps taken: a jump between contacts is one step over many dt.
    k["steps_taken"] = solver.counters().steps;
    k["jumps"] = solver.counters().jumps;
    k["deactivations"] = a->n_deactivations();
    k["wakes"] = a->n_wakes();
    k["vibrating_sleepers_at_end"] = a->n_vibrating();
    k["grain_mode_sets"] = a->n_mode_sets();
  }
  return k;
}

}  // namespace

json scene_report(const SceneReport& s) {
  json j = {{"particles", s.particles},
            {"elements", s.elements},
            {"nodes", s.nodes},
            {"solid_fraction", s.solid_fraction},
            {"grain_diameter", s.grain_diameter},
            {"packing_method", s.packing_method},
            {"notes", s.notes}};
  // Rough walls: the achieved asperity pitch and radius (only when a wall is rough).
  const auto rough = [&](Real pitch, Real radius) -> json {
    if (!(radius > 0)) return nullptr;
    return {{"pitch", pitch}, {"asperity_radius", radius}, {"pitch_over_asperity_diameter", pitch / (2 * radius)}};
  };
  if (s.asperity_radius_bottom > 0 || s.asperity_radius_top > 0)
    j["asperities"] = {{"bottom", rough(s.pitch_bottom, s.asperity_radius_bottom)},
                       {"top", rough(s.pitch_top, s.asperity_radius_top)}};
  // Per grain kind: the mesh of one grain and the explicit step it allows.
  j["grain_kinds"] = json::array();
  for (const SceneReport::GrainKindMesh& g : s.grain_kinds)
    j["grain_kinds"].push_back({{"shape", g.shape},
                                {"element", g.element},
                                {"elements_per_grain", g.elements},
                                {"nodes_per_grain", g.nodes},
                                {"min_courant_length", g.min_courant_length},
                                {"courant_step", g.courant_step},
                                {"min_angle_deg", g.min_angle_deg}});
  // Deformable (meshed) walls: which, and their mesh (empty for rigid walls).
  j["deformable_walls"] = json::array();
  for (const SceneReport::DeformableWall& w : s.deformable_walls)
    j["deformable_walls"].push_back({{"wall", w.name},
                                     {"body", w.body},
                                     {"elements", w.elements},
                                     {"nodes", w.nodes},
                                     {"prescribed_nodes", w.prescribed_nodes},
                                     {"thickness", w.thickness},
                                     {"element_size", w.element_size},
                                     {"element", w.element}});
  return j;
}

json ledger_json(const EnergyLedger& l, const bool bulk) {
  json j = {{"kinetic", l.kinetic},
            {"internal", l.internal},
            {"hourglass", l.hourglass},
            {"contact", l.contact},
            {"friction_dissipated", l.friction_dissipated},
            {"damping_dissipated", l.damping_dissipated},
            {"deactivation", l.deactivation},
            {"external_work", l.external_work},
            {"initial_total", l.initial_total},
            {"imbalance", l.imbalance()},
            {"balance_error", l.balance_error()},
            {"unit", "J/m"}};
  if (bulk) j["bulk_viscosity_dissipated"] = l.bulk_viscosity_dissipated;
  return j;
}

namespace {

// The fidelity ladder: grains and grain-steps per model, the modes kept, the
// contact bound's check and what stress output means for each model.
json fidelity_report(const ExplicitSolver& solver, const FidelitySettings& settings) {
  const Model& m = solver.model();
  Index n[3] = {0, 0, 0};
  json modes = json::object();
  for (Index b = 0; b < m.n_bodies(); ++b) {
    const GrainModelKind k = solver.grain_model(b);
    ++n[static_cast<int>(k)];
    if (k == GrainModelKind::modal) modes[m.bodies[b].shape] = solver.grain_modes(b);
  }
  const ExplicitSolver::FidelityCounts f = solver.fidelity_counts();
  json j = {
      {"grains", {{"fem", n[0]}, {"modal", n[1]}, {"rigid", n[2]}}},
      {"grain_steps", {{"fem", f.fem_grain_steps}, {"modal", f.modal_grain_steps}, {"rigid", f.rigid_grain_steps}}},
      {"modes_by_shape", modes},
      {"max_engaged_nodes", f.max_engaged_nodes},
      {"engaged_nodes_assumed", settings.engaged_nodes},
      {"projection_dropped_kinetic", f.projection_dropped}};
  const bool corrected = settings.stress_recovery == StressRecovery::static_correction;
  if (n[1] + n[2] > 0) {
    j["stress_recovery"] = corrected ? "static_correction" : "kept_modes";
    j["stress"] = corrected ? "modal and rigid grains: the kept modes plus the truncated modes' static response to "
                              "the last step's contact loads (mode acceleration; rigid grains: that response alone)"
                            : "modal grains: the kept modes alone (the local contact stress is missing); rigid "
                              "grains carry no stress (von Mises 0)";
  }
  return j;
}

}  // namespace

void solver_report(ExplicitSolver& solver, const config::RunConfig& c, const SolveTotals& t, json& solver_out,
                   json& energy, json& contact, json& counters) {
  const Step steps = solver.step_count();
  const Step element_steps = solver.counters().element_updates - t.updates0;
  const ExplicitSolver::TeamCounts teams = solver.team_counts();
  solver_out = {{"steps", steps},
                {"dt", solver.dt()},
                {"stable_dt", solver.stable_dt()},
                {"step_limited_by", solver.step_limited_by()},
                {"t_end", c.solver.t_end},
                {"time_reached", solver.time()},
                {"wall_seconds", t.wall_s},
                {"ns_per_element_step", element_steps > 0 ? 1e9 * t.wall_s / static_cast<double>(element_steps) : 0.0},
                {"threads", solver.threads()},
                // Calls of the step's parallel loops that took a team, and that
                // ran on the calling thread (solver/core/team_chooser.hpp).
                {"parallel_loops", {{"team_calls", teams.team_phases}, {"serial_calls", teams.serial_phases}}},
                {"added_mass_fraction", solver.added_mass_fraction()},
                {"mass_scaling", mass_scaling_name(c)},
                {"resumed_from_step", t.resume_step},
                // --resume restarts from the checkpoint's state: the steps this
                // process solved, and those at or before the checkpoint (0).
                {"resume",
                 {{"restored_from_step", t.resume_step},
                  {"steps_replayed", t.steps_replayed},
                  {"steps_solved", steps - t.steps0}}},
                {"cpu", cpu_model()}};
  const BulkViscosity& bv = c.solver.bulk_viscosity;
  if (bv.on()) {
    const BulkStepCheck& k = solver.bulk_step_check();
    // The quadratic term's share of the step, checked at every ledger pass
    // (solver/elements/bulk_viscosity_step.hpp): the smallest damped limit
    // seen against the step in use (the run stops below 1).
    const bool seen = k.checks > 0 && std::isfinite(k.step);
    solver_out["bulk_viscosity"] = {{"quadratic", bv.quadratic},
                                    {"linear", bv.linear},
                                    {"step_check",
                                     {{"checks", k.checks},
                                      {"max_quadratic_ratio", k.xi_quadratic},
                                      {"min_stable_step", seen ? json(k.step) : json(nullptr)},
                                      {"min_stable_step_over_dt", seen ? json(k.step / solver.dt()) : json(nullptr)},
                                      {"at_step", k.step_seen},
                                      {"block", k.block},
                                      {"element", k.element},
                                      {"volumetric_rate", k.rate}}}};
  }
  solver_out["fidelity"] = fidelity_report(solver, c.solver.fidelity);
  // How far a shear cell has been sheared: a flow that started from rest
  // needs tens of strain units to level off (its steadiness section judges).
  const Real wall_speed = std::abs(c.scene.cell.top.vx - c.scene.cell.bottom.vx);
  if (wall_speed > 0 && c.scene.cell.gap > 0)
    solver_out["shear"] = {
        {"strain_units", wall_speed * solver.time() / c.scene.cell.gap},
        {"wall_speed", wall_speed},
        {"gap", c.scene.cell.gap},
        {"definition", "U t / H: U the walls' relative x speed [m/s], H the gap [m], t the time reached"}};
  energy = ledger_json(solver.energy(), bv.on());
  contact = contact_report(solver);
  counters = counters_report(solver, t);
}

}  // namespace granfem::run
