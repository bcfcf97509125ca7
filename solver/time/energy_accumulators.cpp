// Energy accumulators and alarms (see energy_accumulators.hpp).
#include "solver/time/energy_accumulators.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"
#include "solver/materials/linear_elastic.hpp"

namespace granfem {
void EnergyAccumulators::set_scales(const Model& model) {
  Real total_mass = 0, c_max = 0;
  for (Real m : model.nodes.mass) total_mass += m;
  for (const Material& mat : model.materials)
    c_max = std::max(c_max, dilatational_wave_speed(std::get<LinearElastic>(mat), model.plane));
  growth_floor = 1e-18 * total_mass * c_max * c_max;
  Real u = max_boundary_speed(model);
  for (Index i = 0; i < model.nodes.n_nodes(); ++i) u = std::max(u, std::hypot(model.nodes.vx[i], model.nodes.vy[i]));
  drive_energy = 0.5 * total_mass * u * u;
}

void EnergyAccumulators::record(Real kinetic, Real kinetic_mean, Real d_tail, Real r_tail,
                                const corotational::Energies& elements, Real contact_stored, Step n,
                                Real bulk_tail) {
  const Real w_tail = -0.5 * wall_work_step;
  if (!ledger_started) {
    damping_tail0 = d_tail;
    reaction_tail0 = r_tail;
    wall_tail0 = w_tail;
    bulk_tail0 = bulk_sum + bulk_tail;
  }
  EnergyLedger& l = ledger;
  l.deactivation = deactivation_sum;
  l.kinetic = kinetic;
  l.kinetic_step_mean = kinetic_mean;
  l.internal = elements.internal;
  l.hourglass = elements.hourglass;
  l.contact = contact_stored;
  l.friction_dissipated = contact_friction;
  l.damping_dissipated = damping_sum + d_tail - damping_tail0 + contact_damping;
  l.bulk_viscosity_dissipated = bulk_sum + bulk_tail - bulk_tail0;
  l.external_work = wall_work + w_tail - wall_tail0 + reaction_sum + r_tail - reaction_tail0;
  if (!ledger_started) {
    l.initial_total = l.kinetic + l.internal + l.hourglass + l.contact + l.friction_dissipated + l.damping_dissipated +
                      l.bulk_viscosity_dissipated + l.deactivation - l.external_work;
    ledger_started = true;
  }
  l.note_magnitudes();
  last_ledger_step = n;
}

EnergyAccumulators::Alarm EnergyAccumulators::alarm(const SolverSettings& settings, Real dt) const {
  const EnergyLedger& l = ledger;
  const Real terms[] = {l.kinetic,      l.internal,           l.hourglass,
                        l.contact,      l.damping_dissipated, l.bulk_viscosity_dissipated,
                        l.external_work};
  const char* names[] = {"kinetic", "internal", "hourglass", "contact", "damping", "bulk viscosity", "external work"};
  for (int k = 0; k < 7; ++k)
    if (!std::isfinite(terms[k])) return {std::string("energy ledger: ") + names[k] + " energy is not finite", false};
  // Growth: the energy stored now (with the step-mean kinetic energy, which an
  // unstable mode cannot hide the way the shadow form does) against the energy
  // that ever entered: the start value, the work in and what was dissipated.
  // A stable run stays within a few times it; an unstable mode grows ~12x per step.
  const Real stored = l.kinetic_step_mean + l.internal + l.hourglass + l.contact;
  const Real budget = std::abs(l.initial_total) + std::abs(l.external_work) + std::abs(l.friction_dissipated) +
                      std::abs(l.damping_dissipated) + std::abs(l.bulk_viscosity_dissipated) + std::abs(l.deactivation);
  if (settings.energy_growth_alarm > 0 && budget > 0 && stored > growth_floor &&
      stored > settings.energy_growth_alarm * budget)
    return {"energy balance: the stored energy " + format_printf("%.3e", stored) + " J is " +
                format_printf("%.3e", stored / budget) + " x all the energy that entered (alarm at " +
                format_printf("%.3g", settings.energy_growth_alarm) + "): unstable growth, the step " +
                format_printf("%.4e", dt) + " s is above the critical one",
            true};
  const Real scale = std::max(l.max_energy_seen, drive_energy);
  const Real imbalance = std::abs(l.imbalance());
  if (settings.energy_alarm > 0 && l.max_energy_seen > growth_floor && imbalance > settings.energy_alarm * scale)
    return {"energy balance: the imbalance " + format_printf("%.3e", imbalance) + " J is " +
                format_printf("%.3e", imbalance / scale) + " of the energy scale " + format_printf("%.3e", scale) +
                " J (the larger of the largest energy seen and (1/2) M U^2; alarm at " +
                format_printf("%.3g", settings.energy_alarm) + "; E_kin = " + format_printf("%.3e", l.kinetic) +
                " J, E_int = " + format_printf("%.3e", l.internal) + " J, E_hg = " +
                format_printf("%.3e", l.hourglass) + " J, E_contact = " + format_printf("%.3e", l.contact) +
                " J, friction = " + format_printf("%.3e", l.friction_dissipated) +
                " J, damping = " + format_printf("%.3e", l.damping_dissipated) +
                " J, bulk viscosity = " + format_printf("%.3e", l.bulk_viscosity_dissipated) + " J, deactivation = " +
                format_printf("%.3e", l.deactivation) + " J, W_ext = " + format_printf("%.3e", l.external_work) + " J)",
            true};
  return {};
}

}  // namespace granfem
