// Isotropic linear elastic material, used in the co-rotated frame of each
// element (so large rotations are exact; strains are assumed small).
#pragma once
#include <cmath>
#include <variant>

#include "solver/core/types.hpp"

namespace granfem {

enum class PlaneMode { plane_strain, plane_stress };

struct LinearElastic {
  Real E = 210e9;     // Young's modulus [Pa]
  Real nu = 0.294;    // Poisson's ratio [-]
  Real rho = 7850.0;  // density [kg/m^3]
};

// The material registry (docs/CONVENTIONS.md, Registries): a new kind is one struct here or in its
// own file, one alternative in this variant, one row in the pipeline's table.
using Material = std::variant<LinearElastic>;

// In-plane Lame constants [Pa] for the plane mode: plane stress replaces
// lambda by 2 lambda mu / (lambda + 2 mu) (e.g. Hughes, The FEM, sec. 2.7).
struct PlaneLame {
  Real lambda;  // [Pa]
  Real mu;      // shear modulus [Pa]
};

inline PlaneLame plane_lame(const LinearElastic& m, PlaneMode mode) {
  const Real mu = m.E / (2 * (1 + m.nu));
  const Real lambda3d = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu));
  if (mode == PlaneMode::plane_strain) return {lambda3d, mu};
  return {2 * lambda3d * mu / (lambda3d + 2 * mu), mu};
}

// Dilatational (P-)wave speed of the plane model [m/s]: sqrt((lambda+2mu)/rho).
// Plane strain steel: 5,952 m/s (docs/ARCHITECTURE.md, reference numbers).
inline Real dilatational_wave_speed(const LinearElastic& m, PlaneMode mode) {
  const PlaneLame l = plane_lame(m, mode);
  return std::sqrt((l.lambda + 2 * l.mu) / m.rho);
}

}  // namespace granfem
