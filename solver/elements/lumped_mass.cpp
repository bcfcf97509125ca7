// Lumped mass assembly (see lumped_mass.hpp). Serial: runs once at set-up.
#include "solver/elements/lumped_mass.hpp"

#include <algorithm>
#include <string>

#include "solver/core/errors.hpp"

namespace granfem {

void assemble_lumped_mass(Model& model, const std::vector<ElementReference>& refs) {
  Nodes& nodes = model.nodes;
  std::fill(nodes.mass.begin(), nodes.mass.end(), 0.0);
  for (const ElementReference& r : refs)
    for (Index e = 0; e < r.n; ++e) {
      Real m[4];
      element_corner_masses(r, nodes, e, model.thickness, m);
      for (int a = 0; a < r.npe; ++a) nodes.mass[r.conn[a * r.n + e]] += m[a];
    }
  for (Index i = 0; i < nodes.n_nodes(); ++i)
    if (!(nodes.mass[i] > 0))
      throw SceneError("node " + std::to_string(i) + " (body " +
                       std::to_string(nodes.body.empty() ? -1 : nodes.body[i]) +
                       ") belongs to no element: its lumped mass is " + std::to_string(nodes.mass[i]) + " kg");
}

}  // namespace granfem
