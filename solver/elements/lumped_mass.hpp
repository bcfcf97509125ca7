// Lumped nodal masses assembled from the elements: row-sum of each element's
// consistent mass, m_a = rho t integral N_a dA (Hughes, The FEM, 7.3.2).
#pragma once
#include <vector>

#include "solver/elements/element_reference.hpp"
#include "solver/model/model.hpp"

namespace granfem {

// [in] refs: one per model block (same order); [out] model.nodes.mass [kg]
// (per the model's thickness). Throws SceneError naming the first node that
// belongs to no element (zero mass: it could never be integrated).
void assemble_lumped_mass(Model& model, const std::vector<ElementReference>& refs);

}  // namespace granfem
