// What the stability battery (bench_stability.cpp) and its grain-shape
// contact cases (bench_stability_shapes.cpp) share: the grain area, one
// case's outcome, and the check that no non-finite value reached the state.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "solver/core/errors.hpp"
#include "solver/core/types.hpp"
#include "solver/model/model.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {

inline constexpr Real kArea = 4.516e-5;  // 0.07 in^2 [m^2], the paper's grain area

// Bulk viscosity of every case (--bulk-viscosity lsdyna; off by default): one
// switch for the whole battery, set once from the command line before it runs.
inline BulkViscosity& battery_bulk_viscosity() {
  static BulkViscosity b;
  return b;
}

struct Outcome {
  std::string name, parameter;
  bool stable = true;
  std::string stopped_by;        // "" when stable
  bool non_finite_seen = false;  // a NaN/inf reached the state (a guard failure)
  Real balance_error = 0, max_penetration = 0, max_penetration_rel = 0;
  Step steps = 0;
  Real dt = 0;  // the step the case took [s]
  double wall_s = 0;
  std::string extra;  // case-specific JSON fields
};

inline Outcome outcome(std::string name, std::string parameter) {
  Outcome o;
  o.name = std::move(name);
  o.parameter = std::move(parameter);
  return o;
}

inline bool state_finite(const Model& m) {
  for (Index i = 0; i < m.nodes.n_nodes(); ++i)
    if (!std::isfinite(m.nodes.x[i]) || !std::isfinite(m.nodes.vx[i])) return false;
  return true;
}

// A case's run, its guards caught: run() steps the solver (and may throw a
// guard's Error); then the balance, the stop message, the non-finite check,
// the step count, the wall time and the contact's largest penetration.
template <class Run>
void drive_case(Outcome& o, const Model& m, ExplicitSolver& s, Run&& run) {
  const auto t0 = Clock::now();
  try {
    run();
    s.update_energy();
    o.balance_error = s.energy().balance_error();
  } catch (const Error& e) {
    o.stable = false;
    o.stopped_by = e.what();
  }
  o.non_finite_seen = !state_finite(m);
  o.steps = s.step_count();
  o.dt = s.dt();
  o.wall_s = seconds_since(t0);
  if (s.contact()) {
    o.max_penetration = s.contact()->stats().max_penetration;
    o.max_penetration_rel = s.contact()->stats().max_penetration_rel;
  }
}

// Every grain shape the scene builder makes, in every contact configuration
// (corner on face, corner on corner, edge on edge, corner into a rough wall's
// asperity), at every closing speed and friction coefficient of the battery
// (bench_stability_shapes.cpp).
std::vector<Outcome> shape_contact_cases();

}  // namespace granfem::bench
