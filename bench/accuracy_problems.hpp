// The accuracy benchmark's problems (bench_accuracy.cpp runs them over its
// grid of choices): the numerical choices one run takes, one measurement's
// result, and each problem with a known answer (the problems are described
// in bench_accuracy.cpp's header).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench::accuracy {

constexpr Real kArea = 4.516e-5;   // 0.07 in^2 [m^2]
constexpr Real kU = 0.7 * 0.0254;  // paper's wall speed [m/s]
// The shear cell's wall and moving-grain speed [m/s]: 1 m/s as configs/default.json
// (at the paper's 0.0178 m/s no grain meets another within a few ms).
constexpr Real kCellSpeed = 1.0;

// CPU seconds of this process: each measurement records it (and the load
// average, bench_common.hpp) beside its wall time.
double cpu_seconds();

// ---- numerical choices ----------------------------------------------------
struct Choice {
  int refine = 1;  // grain mesh: 0 = 12-quad coarse O-grid, else 64 refine^2
  ElementKind kind = ElementKind::quad4_1pt;
  Real safety = 0.9;   // dt_safety [-]
  Real penalty = 0.1;  // contact penalty scale [-]
  MassScalingKind mass = MassScalingKind::none;
  Real mass_factor = 1;          // target step / natural step [-]
  bool bulk = false;             // bulk viscosity at LS-DYNA's defaults (Q1 1.5, Q2 0.06)
  std::string axis = "default";  // which axis this point varies
};

const char* mass_name(MassScalingKind k);
int elements_per_grain(int refine);
std::string mass_text(const Choice& c);

// ---- one measurement ---------------------------------------------------------
struct Result {
  std::string problem;
  Choice c;
  std::string resolution;                             // the problem's own resolution label
  Real error = 0;                                     // primary relative error [-]
  std::vector<std::pair<std::string, Real>> figures;  // named secondary figures
  double wall_s = 0, cpu_s = 0, load = 0;
  Step steps = 0;
  Real dt = 0, added_mass = 0;
  Index elements = 0;
  bool ok = true;
  std::string failure;
  bool front = false;
  bool on_front_plot = true;  // false: reported only (grain_contact_stress)
};

struct CellHistory {
  std::vector<Real> kinetic;  // per sample [J/m]
  std::vector<Real> profile;  // mean grain x velocity per bin / U over the window [-]
};

Result impact_head_on(const Choice& c);
Result impact_oblique(const Choice& c);
Result hertz(const Choice& c, int h_div);
Result grain_contact_stress(const Choice& c);
Result wave(const Choice& c, Index nx);
Result shear_cell(const Choice& c, Real window, Real sample, CellHistory& h);
// L2 norm of a - ref over that of ref [-].
Real l2_relative(const std::vector<Real>& a, const std::vector<Real>& ref);

}  // namespace granfem::bench::accuracy
