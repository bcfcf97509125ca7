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
// against a rigid wall (grain-wall), or two grains head-on (grain-grain),
// starting 1 um apart at closing speed v (polygons face-on: ImpactSpec),
// until the contact has ended and stayed open for 200 steps; e = separation
// speed / approach speed of the grains' centres of mass (body_mean_velocity).
// No friction (a head-on impact has no tangential slip).
//
// The dashpot is the body dashpot by default (contact_settings.hpp,
// DashpotVelocity): the node dashpot is explicit in the node's own velocity
// and unstable at the ratios e = 0.5 needs (zeta ~ 8 against a wall, 1 to 2
// between grains, at dt_safety 0.9); the body dashpot damps the grains'
// relative velocity and reaches e = 0.5 and below.
#pragma once
#include "solver/contact/contact_settings.hpp"
#include "solver/core/types.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/model/element_block.hpp"
#include "solver/time/solver_settings.hpp"

namespace granfem {

struct ImpactSpec {
  GrainMesh mesh;       // the grain, centred anywhere (it is moved)
  Material material;    // its material
  GrainMesh mesh_b;     // grain-grain: the lower grain (no nodes: the same as mesh)
  Material material_b;  // its material (with mesh_b)
  ElementKind element = ElementKind::quad4_1pt;
  PlaneMode plane = PlaneMode::plane_strain;
  Real speed = 1;            // closing speed [m/s] (> 0)
  bool against_wall = true;  // false: two grains
  Real penalty_scale = 0.1;  // ContactSettings::penalty_scale of the scene [-]
  // The scene's solver settings (dt_safety, hourglass, bulk viscosity, mass
  // scaling, the grain model: fidelity.grains applies to the impact's
  // grains); the impact runs on one thread, without activity or alarms.
  SolverSettings solver;
  DashpotVelocity dashpot = DashpotVelocity::body;
  // Turn the grain (face_on) and grain B (face_on_b; with mesh_b, else
  // face_on serves both) so that their longest boundary faces meet: a
  // polygon's corners meeting head-on glance off each other, so its e is
  // that of a face-on impact. Round grains keep their mesh's orientation.
  bool face_on = false, face_on_b = false;
};

// One impact at damping ratio zeta: e [-], and the ledger at its end.
struct ImpactOutcome {
  Real e = 0;              // separation speed / approach speed [-]
  Real balance_error = 0;  // the ledger's [-]
  Real damping_share = 0;  // contact damping dissipated / initial kinetic energy [-]
  Step contact_steps = 0;  // steps with a contact active
};
// Throws Error if the contact never ends within 10^6 steps.
ImpactOutcome impact_outcome(const ImpactSpec& spec, Real zeta);
// e measured at damping ratio zeta [-] (impact_outcome(spec, zeta).e).
Real measured_restitution(const ImpactSpec& spec, Real zeta);

struct RestitutionCalibration {
  Real damping_ratio = 0;  // [-]
  Real e = 0;              // measured at it [-]
  int impacts = 0;         // solver runs it took
  bool reached = false;    // |e - target| <= tolerance
  Real e_undamped = 0;     // e(0), the highest reachable [-]
  Real e_lowest = 0;       // the lowest e seen on the way [-] (the lowest reachable when not reached below it)
};

// The damping ratio in [0, zeta_max] with |e(zeta) - target| <= tolerance:
// bracketed by doubling from 1/8, then bisected. A target above e(0) (the
// undamped grain's own e), below e(zeta_max), or below what the largest
// stable ratio gives (the node dashpot's explicit limit, see the .cpp) is
// not reached: the nearest is returned, reached = false. The damping ratio is
// a fraction of the critical damping of one node's penalty spring
// (contact_response.hpp), so a grain of many nodes needs ratios above 1 for
// e below about 0.8.
RestitutionCalibration calibrate_damping_ratio(const ImpactSpec& spec, Real e_target, Real tolerance = 1e-3,
                                               Real zeta_max = 256);

}  // namespace granfem
