// Restitution of a binary impact of a meshed grain and the damping ratio for
// a target (see restitution_calibration.hpp).
#include "solver/time/restitution_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {

namespace {

// Lowest and highest y of the mesh's nodes [m].
void y_extent(const GrainMesh& m, Real& lo, Real& hi) {
  lo = *std::min_element(m.y.begin(), m.y.end());
  hi = *std::max_element(m.y.begin(), m.y.end());
}

}  // namespace

Real measured_restitution(const ImpactSpec& spec, Real zeta) {
  Model m;
  m.plane = spec.plane;
  m.materials = {spec.material};
  Real lo, hi;
  y_extent(spec.mesh, lo, hi);
  const Real clearance = 1e-6;  // [m]: the contact starts within a few steps
  const Real v = spec.speed;
  // Grain A moves down (-y) onto the wall y = 0, or onto grain B below it,
  // which moves up; the closing speed is v either way.
  const Index a = add_grain(m, spec.mesh, 0, clearance - lo, 0, spec.element, 0, 0, "round");
  Index b = -1;
  if (spec.against_wall) {
    RigidWall w;
    w.name = "bottom";
    m.walls = {w};
  } else {
    b = add_grain(m, spec.mesh, 0, -hi, 0, spec.element, 0, 0, "round");
  }
  const Real va = spec.against_wall ? -v : -v / 2;
  for (Index i = m.bodies[a].node_begin; i < m.bodies[a].node_end; ++i) m.nodes.vy[i] = va;
  if (b >= 0)
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) m.nodes.vy[i] = v / 2;
  SolverSettings ss;
  ss.threads = 1;
  ss.dt_safety = spec.dt_safety;
  ss.energy_alarm = 0;  // the ledger is not what is measured here
  ContactSettings cs;
  cs.penalty_scale = spec.penalty_scale;
  cs.damping_ratio = zeta;
  ExplicitSolver solver(m, ss, cs);
  bool touched = false;
  int open_steps = 0;
  for (Step n = 0; n < 1000000; ++n) {
    solver.step();
    const bool touching = solver.contact()->stats().active_contacts > 0;
    touched = touched || touching;
    open_steps = touching ? 0 : open_steps + 1;
    if (touched && open_steps >= 200) {
      Real vxa, vya, vxb = 0, vyb = 0;
      solver.body_mean_velocity(a, vxa, vya);
      if (b >= 0) solver.body_mean_velocity(b, vxb, vyb);
      return (vya - vyb) / v;  // separation speed over approach speed
    }
  }
  throw Error("restitution impact: the contact did not end within 10^6 steps");
}

RestitutionCalibration calibrate_damping_ratio(const ImpactSpec& spec, Real e_target, Real tolerance, Real zeta_max) {
  RestitutionCalibration c;
  const auto take = [&](Real z, Real e) {
    c.damping_ratio = z;
    c.e = e;
    c.reached = std::abs(e - e_target) <= tolerance;
  };
  Real lo = 0, e_lo = measured_restitution(spec, 0);
  c.impacts = 1;
  take(lo, e_lo);
  if (c.reached || e_target >= e_lo) return c;  // even undamped the grain restitutes no more
  // Bracket: double zeta from 1/8 until e <= target. The contact dashpot is
  // explicit, so a ratio too large for the step (c dt / m of order 1; zeta ~
  // 8 on the paper's grain at 0.9 of the stable step) is unstable and gives
  // e > e(zeta / 2), even e > 1: that is the end of the usable range, and a
  // target below it is not reached.
  Real hi = 0.125, e_hi = 0;
  for (;;) {
    e_hi = measured_restitution(spec, hi);
    ++c.impacts;
    if (!(e_hi < e_lo)) {  // unstable (or no longer falling): the last stable ratio is the nearest
      take(lo, e_lo);
      return c;
    }
    if (e_hi <= e_target) break;
    lo = hi;
    e_lo = e_hi;
    take(lo, e_lo);
    if (c.reached) return c;
    if (hi >= zeta_max) return c;
    hi = std::min(2 * hi, zeta_max);
  }
  take(hi, e_hi);
  // Bisection on [lo, hi], e(lo) > target >= e(hi); 60 halvings bound zeta to
  // round-off, the tolerance on e ends it long before.
  for (int k = 0; k < 60 && !c.reached; ++k) {
    const Real mid = 0.5 * (lo + hi);
    const Real e = measured_restitution(spec, mid);
    ++c.impacts;
    if (std::abs(e - e_target) < std::abs(c.e - e_target)) take(mid, e);
    (e > e_target ? lo : hi) = mid;
  }
  return c;
}

}  // namespace granfem
