// Per-block reference data of the element kernels, precomputed once at solver
// construction from the reference coordinates (total co-rotational
// formulation: gradients are taken with respect to X and never updated).
//
// Layout is component-major structure of arrays: the value of component c of
// element e lives at [c * n + e], so that a loop over elements reads every
// array with unit stride and the compiler can vectorise it (LULESH, MFEM
// element-last layouts). Corner a of element e is corner slot a * n + e.
#pragma once
#include <vector>

#include "solver/core/types.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/model/element_block.hpp"
#include "solver/model/nodes.hpp"

namespace granfem {

struct ElementReference {
  ElementKind kind = ElementKind::quad4_1pt;
  Index n = 0;  // elements in the block
  int npe = 4;  // nodes per element
  int npt = 1;  // integration points per element

  // Material in the plane mode of the model (plane_lame) [Pa]; lambda_zz is the
  // coefficient of tr(eps) in szz: lambda (3D) in plane strain, 0 in plane stress.
  Real lambda = 0, mu = 0, lambda_zz = 0;
  Real rho = 0;  // density [kg/m^3]

  std::vector<Index> conn;  // [a * n + e]: node id of corner a (counter-clockwise)
  // Reference gradients grad_X N_a at integration point p: [(p * npe + a) * n + e] [1/m].
  std::vector<Real> gx, gy;
  // Integration weight times thickness, w_p det J_p t: [p * n + e] [m^2 * m].
  std::vector<Real> wt;
  // quad4_1pt only: Flanagan-Belytschko hourglass base vectors
  // gamma_a = (h_a - (h.X) b_xa - (h.Y) b_ya) / 4 (IJNME 17 (1981), eq. 3.9)
  // [a * n + e] [-], and the hourglass stiffness k_hg [e] [N/m] (energy
  // (1/2) k_hg |sum_a gamma_a x_a|^2 in J, i.e. J/m for thickness 1 m).
  std::vector<Real> gamma;
  std::vector<Real> k_hg;

  // Upper bound of the element's highest natural frequency with its lumped
  // corner masses (element eigenvalue inequality, Hughes, The FEM, 9.1.5) [rad/s].
  std::vector<Real> omega_max;
};

// Builds the reference data of one block. Throws SceneError naming the element
// and body when an element is degenerate or inverted in the reference
// configuration (det J <= 0 at an integration point).
// [in] block, nodes (x0, y0 used), material, plane mode, thickness [m],
//      hourglass_coefficient [-] (quad4_1pt).
ElementReference build_element_reference(const ElementBlock& block, const Nodes& nodes, const LinearElastic& material,
                                         PlaneMode plane, Real thickness, Real hourglass_coefficient);

// Lumped corner masses of one element by row-sum of the consistent mass matrix,
// m_a = rho t integral N_a dA (exact 2x2 Gauss for quads; A/3 for tri3) [kg].
// [in] ref, nodes (x0, y0), element e; [out] m[0..npe).
void element_corner_masses(const ElementReference& ref, const Nodes& nodes, Index e, Real thickness, Real m[4]);

}  // namespace granfem
