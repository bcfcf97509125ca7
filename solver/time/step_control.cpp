// Time-step control and mass scaling (see step_control.hpp).
#include "solver/time/step_control.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "solver/core/errors.hpp"
#include "solver/core/printf_format.hpp"

namespace granfem {
void StepControl::set_element_limit(const std::vector<ElementReference>& refs,
                                    const std::vector<BulkViscosityBlock>* bulk,
                                    const std::vector<std::vector<std::uint8_t>>* skip) {
  stable_dt = std::numeric_limits<Real>::infinity();
  block_dt.clear();
  ctrl_block = ctrl_element = -1;
  const bool damped = bulk && !bulk->empty();
  for (size_t b = 0; b < refs.size(); ++b) {
    Real dtb = std::numeric_limits<Real>::infinity();
    for (Index e = 0; e < refs[b].n; ++e) {
      if (skip && (*skip)[b][e]) continue;
      Real factor = 1.0;
      if (damped) {
        // The linear term's damping ratio of the element's highest mode,
        // xi = Q2 omega_max l / (2 c) = rho Q2 c omega_max l / (2 rho c^2)
        // (bulk_viscosity_damping_ratio), l = sqrt(area): Q2 x sqrt(2) for a
        // square quad, far more for a sliver, whose l is its long side.
        factor = bulk_viscosity_step_factor(linear_damping_ratio((*bulk)[b], refs[b], e));
      }
      const Real dte = factor == 1.0 ? 2.0 / refs[b].omega_max[e] : factor * (2.0 / refs[b].omega_max[e]);
      if (dte < dtb) dtb = dte;
      if (dte < stable_dt) {
        stable_dt = dte;
        bulk_factor = factor;
        ctrl_block = static_cast<Index>(b);
        ctrl_element = e;
      }
    }
    block_dt.push_back(dtb);
  }
  elements_dt = stable_dt;
}

void StepControl::add_mode_limit(Real d) {
  modes_dt = d;
  if (d < stable_dt) stable_dt = d;
  elements_dt = stable_dt;
}

void StepControl::scale_masses(Model& model, const SolverSettings& settings, std::vector<Real>& inv_mass) {
  // Uniform mass scaling (as commercial explicit codes do): every nodal mass
  // times f, so every element frequency times 1/sqrt(f) and the step
  // dt_safety x stable reaches the target. It slows all inertial dynamics
  // alike (the benchmark reports the error it costs).
  const MassScaling& ms = settings.mass_scaling;
  if (ms.kind != MassScalingKind::none && settings.mass_scaling_dt > 0)
    throw Error("solver settings: set mass_scaling or mass_scaling_dt, not both");
  if (ms.kind != MassScalingKind::none && !(ms.dt_target > 0 && std::isfinite(ms.dt_target)))
    throw Error("solver settings: mass_scaling.dt_target must be > 0 [s] when a kind is chosen");
  const Real uniform_dt = ms.kind == MassScalingKind::uniform ? ms.dt_target : settings.mass_scaling_dt;
  if (uniform_dt > 0 && uniform_dt > settings.dt_safety * stable_dt) {
    const Real f = std::pow(uniform_dt / (settings.dt_safety * stable_dt), 2);
    for (size_t i = 0; i < model.nodes.mass.size(); ++i) {
      model.nodes.mass[i] *= f;
      inv_mass[i] = 1.0 / model.nodes.mass[i];
    }
    stable_dt *= std::sqrt(f);
    for (Real& d : block_dt) d *= std::sqrt(f);
    added_mass_fraction = f - 1;
  }
  // Selective mass scaling (selective_mass_scaling.hpp): the deformation
  // modes' mass times beta, so every deformation frequency drops by exactly
  // sqrt(beta) (K R = 0) and the elements' step grows by sqrt(beta); the rigid
  // modes, which set the grains' flow, keep their inertia.
  if (ms.kind == MassScalingKind::selective && ms.dt_target > settings.dt_safety * stable_dt) {
    if (settings.activity.enabled)
      throw Error(
          "solver settings: selective mass scaling and activity (quiescent grains) "
          "cannot be combined");
    const Real beta = std::pow(ms.dt_target / (settings.dt_safety * stable_dt), 2);
    sms = std::make_unique<SelectiveMassScaling>(model, beta);
    stable_dt *= std::sqrt(beta);
    for (Real& d : block_dt) d *= std::sqrt(beta);
    added_mass_fraction = sms->added_mass_fraction();
  }
  elements_dt = stable_dt;
}

void StepControl::add_contact_limit(const Model& model, const ContactSystem& contact, const ReducedGrains* reduced,
                                    Real engaged_nodes) {
  if (reduced) {  // no mass scaling with reduced grains (build_reduced refuses it)
    std::vector<Real> mass, omega;
    reduced->contact_bound_inputs(model.nodes.n_nodes(), engaged_nodes, mass, omega);
    stable_dt = std::min(stable_dt, contact.stable_step_limit(model, &mass, &omega));
    return;
  }
  const Real mass_factor = sms ? sms->beta() : 1 + added_mass_fraction;
  if (mass_factor > 1) {
    // The penalty's bound (omega_e^2 + omega_c^2 per node) of the scaled
    // system: on a copy whose densities carry the factor (the element part
    // omega_e, which the bound takes from the element's own mass, drops by its
    // square root, as it does in the solver) and whose nodal masses are the
    // scaled ones (selective: each node's effective mass).
    Model scaled = model;
    for (Material& mat : scaled.materials) std::get<LinearElastic>(mat).rho *= mass_factor;
    if (sms) sms->effective_nodal_mass(model, scaled.nodes.mass);
    stable_dt = std::min(stable_dt, contact.stable_step_limit(scaled));
  } else {
    stable_dt = std::min(stable_dt, contact.stable_step_limit(model));
  }
}

std::string StepControl::limited_by(const Model& model) const {
  if (stable_dt >= elements_dt && elements_dt == modes_dt)
    return "retained modes of the reduced grains: 2 / omega_K = " + format_printf("%.4e", modes_dt) + " s";
  if (stable_dt < elements_dt)
    return "contact penalty: " + format_printf("%.4e", stable_dt) +
           " s = 2 / sqrt(omega_e^2 + omega_c^2) at a boundary node, below the elements' " +
           format_printf("%.4e", elements_dt) + " s";
  std::string who = "element " + std::to_string(ctrl_element) + " of block " + std::to_string(ctrl_block);
  for (Index b = 0; b < model.n_bodies(); ++b) {
    const Body& bd = model.bodies[b];
    if (bd.block == ctrl_block && ctrl_element >= bd.elem_begin && ctrl_element < bd.elem_end)
      who += " (body " + std::to_string(b) + (bd.shape.empty() ? "" : ", " + bd.shape) + ")";
  }
  if (bulk_factor != 1.0)
    return who + ": (2 / omega_max) x " + format_printf("%.4f", bulk_factor) +
           " (bulk viscosity's damped limit) = " + format_printf("%.4e", elements_dt) + " s";
  return who + ": 2 / omega_max = " + format_printf("%.4e", elements_dt) + " s";
}

void StepControl::choose_step(const SolverSettings& settings) {
  if (settings.dt_fixed > 0) {
    if (settings.dt_fixed > stable_dt && !settings.allow_step_above_stable) {
      std::string who = stable_dt < elements_dt
                            ? std::string("contact penalty")
                            : "element " + std::to_string(ctrl_element) + " of block " + std::to_string(ctrl_block);
      throw StabilityError(0, 0,
                           "requested dt_fixed = " + format_printf("%.4e", settings.dt_fixed) +
                               " s exceeds the stable step " + format_printf("%.4e", stable_dt) + " s (set by " + who +
                               ")");
    }
    dt = settings.dt_fixed;
  } else {
    if (!std::isfinite(stable_dt))
      throw Error(
          "nothing bounds the time step (no element grain, no retained mode and no contact): set "
          "solver.dt_fixed");
    dt = settings.dt_safety * stable_dt;
  }
  if (!(dt > 0 && std::isfinite(dt))) throw Error("time step is not positive and finite");
  cd = central_difference_coefficients(dt, settings.damping_alpha);
}

}  // namespace granfem
