// Restitution of a binary impact of a meshed grain and the damping ratio for
// a target (see restitution_calibration.hpp).
#include "solver/time/restitution_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/core/errors.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem {

namespace {

// Lowest and highest y of the mesh's nodes [m].
void y_extent(const GrainMesh& m, Real& lo, Real& hi) {
  lo = *std::min_element(m.y.begin(), m.y.end());
  hi = *std::max_element(m.y.begin(), m.y.end());
}

// The mesh turned about its origin (the centroid, as make_grain_mesh gives
// it) so that its longest boundary edge faces down (up: up), its outward
// normal along -y (+y). A polygon's corner meeting a corner head-on glances
// off: face-on is the impact whose e is defined.
GrainMesh turned_face_on(const GrainMesh& mesh, bool up) {
  const std::vector<Index> loop = mesh_boundary_loop(mesh);  // counter-clockwise
  Real best = -1, nx = 0, ny = -1;
  for (size_t k = 0; k < loop.size(); ++k) {
    const Index i = loop[k], j = loop[(k + 1) % loop.size()];
    const Real dx = mesh.x[j] - mesh.x[i], dy = mesh.y[j] - mesh.y[i], len = std::hypot(dx, dy);
    if (len > best * (1 + 1e-9)) {  // the first of equal longest edges
      best = len;
      nx = dy / len;  // counter-clockwise: outward normal (dy, -dx) / len
      ny = -dx / len;
    }
  }
  const Real turn = (up ? 0.5 : -0.5) * 3.141592653589793 - std::atan2(ny, nx);
  const Real c = std::cos(turn), s = std::sin(turn);
  GrainMesh out = mesh;
  for (Index k = 0; k < mesh.n_nodes(); ++k) {
    out.x[k] = c * mesh.x[k] - s * mesh.y[k];
    out.y[k] = s * mesh.x[k] + c * mesh.y[k];
  }
  return out;
}

}  // namespace

Real measured_restitution(const ImpactSpec& spec, Real zeta) { return impact_outcome(spec, zeta).e; }

ImpactOutcome impact_outcome(const ImpactSpec& spec, Real zeta) {
  Model m;
  m.plane = spec.plane;
  const bool two_kinds = spec.mesh_b.n_nodes() > 0;
  const GrainMesh mesh_a = spec.face_on ? turned_face_on(spec.mesh, false) : spec.mesh;
  const GrainMesh& plain_b = two_kinds ? spec.mesh_b : spec.mesh;
  const GrainMesh mesh_b = (two_kinds ? spec.face_on_b : spec.face_on) ? turned_face_on(plain_b, true) : plain_b;
  m.materials = {spec.material, two_kinds ? spec.material_b : spec.material};
  Real lo, hi_a, lo_b, hi;
  y_extent(mesh_a, lo, hi_a);
  y_extent(mesh_b, lo_b, hi);
  const Real clearance = 1e-6;  // [m]: the contact starts within a few steps
  const Real v = spec.speed;
  // Grain A moves down (-y) onto the wall y = 0, or onto grain B below it,
  // which moves up; the closing speed is v either way.
  const Index a = add_grain(m, mesh_a, 0, clearance - lo, 0, spec.element, 0, 0, "round");
  Index b = -1;
  if (spec.against_wall) {
    RigidWall w;
    w.name = "bottom";
    m.walls = {w};
  } else {
    b = add_grain(m, mesh_b, 0, -hi, 0, spec.element, 1, 0, "round");
  }
  const Real va = spec.against_wall ? -v : -v / 2;
  for (Index i = m.bodies[a].node_begin; i < m.bodies[a].node_end; ++i) m.nodes.vy[i] = va;
  if (b >= 0)
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) m.nodes.vy[i] = v / 2;
  SolverSettings ss = spec.solver;
  ss.threads = 1;
  ss.energy_alarm = 0;  // the ledger is reported, not guarded
  ss.activity = {};     // both grains are in contact throughout: nothing sleeps
  ContactSettings cs;
  cs.penalty_scale = spec.penalty_scale;
  if (spec.dashpot == DashpotVelocity::node)
    cs.damping_ratio = zeta;
  else
    cs.damping = {{0, 0, zeta, DashpotVelocity::body}, {0, 1, zeta, DashpotVelocity::body}};  // grain-grain, -wall
  ExplicitSolver solver(m, ss, cs);
  solver.update_energy();
  const Real kinetic0 = solver.energy().kinetic;
  ImpactOutcome out;
  bool touched = false;
  int open_steps = 0;
  for (Step n = 0; n < 1000000; ++n) {
    solver.step();
    const bool touching = solver.contact()->stats().active_contacts > 0;
    touched = touched || touching;
    out.contact_steps += touching;
    open_steps = touching ? 0 : open_steps + 1;
    if (touched && open_steps >= 200) {
      Real vxa, vya, vxb = 0, vyb = 0;
      solver.body_mean_velocity(a, vxa, vya);
      if (b >= 0) solver.body_mean_velocity(b, vxb, vyb);
      out.e = (vya - vyb) / v;  // separation speed over approach speed
      solver.update_energy();
      out.balance_error = solver.energy().balance_error();
      out.damping_share = solver.energy().damping_dissipated / kinetic0;
      return out;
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
  const auto measure = [&](Real z) {
    const Real e = measured_restitution(spec, z);
    ++c.impacts;
    c.e_lowest = std::min(c.e_lowest, e);
    return e;
  };
  c.e_lowest = 2;
  Real lo = 0, e_lo = measure(0);
  c.e_undamped = e_lo;
  take(lo, e_lo);
  if (c.reached || e_target >= e_lo) return c;  // even undamped the grain restitutes no more
  // Bracket: double zeta from 1/8 until e <= target. The node dashpot is
  // explicit in the node's velocity, so a ratio too large for the step
  // ((omega dt)^2 + 2 c dt / m > 4; zeta ~ 8 on the paper's grain at 0.9 of
  // the stable step) is unstable and gives e > e(zeta / 2), even e > 1: that
  // is the end of the usable range, and a target below it is not reached.
  // The body dashpot has no such end; e(zeta) falling no more (it levels off
  // where the dashpot stops the grain's approach within a few nodes'
  // contact) ends the range the same way.
  Real hi = 0.125, e_hi = 0;
  for (;;) {
    e_hi = measure(hi);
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
    const Real e = measure(mid);
    if (std::abs(e - e_target) < std::abs(c.e - e_target)) take(mid, e);
    (e > e_target ? lo : hi) = mid;
  }
  return c;
}

}  // namespace granfem
