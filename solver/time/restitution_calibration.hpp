// The coefficient of restitution a contact damping ratio gives, measured on a
// binary impact of the scene's own grain mesh, and the damping ratio that
// gives a target e (bisection: e falls monotonically with the damping ratio).
//
// A deformable grain does not restitute like a rigid one: part of the impact
// energy stays in its vibrations, so e < 1 without any damping (about 0.99 for
// the paper's 64-quad steel disk), and the linear spring-dashpot relation
// e = exp(-pi zeta / sqrt(1 - zeta^2)) (e.g. Schafer, Dippel & Wolf, J. Phys.
// I France 6 (1996) 5) does not hold for the penalty contact of a meshed grain.
// The impact is therefore run with the solver itself: one grain head-on
// against a rigid wall (grain-wall), or two equal grains head-on (grain-grain),
// starting 1 um apart at closing speed v, until the contact has ended and
// stayed open for 200 steps; e = separation speed / approach speed of the
// grains' centres of mass (body_mean_velocity). No friction (a head-on impact
// has no tangential slip).
#pragma once
#include "solver/contact/contact_settings.hpp"
#include "solver/core/types.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/model/element_block.hpp"

namespace granfem {

struct ImpactSpec {
  GrainMesh mesh;     // the grain, centred anywhere (it is moved)
  Material material;  // its material
  ElementKind element = ElementKind::quad4_1pt;
  PlaneMode plane = PlaneMode::plane_strain;
  Real speed = 1;            // closing speed [m/s] (> 0)
  bool against_wall = true;  // false: two grains
  Real penalty_scale = 0.1;  // ContactSettings::penalty_scale of the scene [-]
  Real dt_safety = 0.9;      // of the scene [-]
};

// e measured at damping ratio zeta [-]. Throws Error if the contact never
// ends within 10^6 steps.
Real measured_restitution(const ImpactSpec& spec, Real zeta);

struct RestitutionCalibration {
  Real damping_ratio = 0;  // [-]
  Real e = 0;              // measured at it [-]
  int impacts = 0;         // solver runs it took
  bool reached = false;    // |e - target| <= tolerance
};

// The damping ratio in [0, zeta_max] with |e(zeta) - target| <= tolerance:
// bracketed by doubling from 1/8, then bisected. A target above e(0) (the
// undamped grain's own e), below e(zeta_max), or below what the largest
// stable ratio gives (the explicit dashpot's limit, see the .cpp) is not
// reached: the nearest is returned, reached = false. The damping ratio is a
// fraction of the critical damping of one node's penalty spring
// (contact_response.hpp), so a grain of many nodes needs ratios above 1 for
// e below about 0.8 (measured on the paper's grain: e = 0.82 at 1, 0.55 at 4).
RestitutionCalibration calibrate_damping_ratio(const ImpactSpec& spec, Real e_target, Real tolerance = 1e-3,
                                               Real zeta_max = 64);

}  // namespace granfem
