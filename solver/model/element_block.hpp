// A block of elements of one kind and one material: flat connectivity and the
// block's own state arrays. A loop over a block has no type branch inside it
// (OpenRadioss element groups); dispatch on `kind` happens once per block.
#pragma once
#include <string_view>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

// The element registry's keys. Adding a kind: one kernel file under
// solver/elements/ and one row in solver/elements/element_registry.cpp.
enum class ElementKind {
  quad4_1pt,   // 4-node quad, one-point integration + Flanagan-Belytschko hourglass control
  quad4_full,  // 4-node quad, 2x2 Gauss integration
  tri3,        // 3-node constant-strain triangle
};

constexpr int nodes_per_element(ElementKind k) { return k == ElementKind::tri3 ? 3 : 4; }
// The kind's name as configs, reports and benchmarks spell it.
constexpr const char* element_kind_name(ElementKind k) {
  return k == ElementKind::quad4_1pt ? "quad4_1pt" : k == ElementKind::quad4_full ? "quad4_full" : "tri3";
}
// Integration points per element for the stress state arrays.
constexpr int points_per_element(ElementKind k) { return k == ElementKind::quad4_full ? 4 : 1; }

struct ElementBlock {
  ElementKind kind = ElementKind::quad4_1pt;
  Index material = 0;       // index into Model::materials
  std::vector<Index> conn;  // nodes_per_element(kind) node ids per element, counter-clockwise
  std::vector<Index> body;  // owning body id per element

  // Stress state, per integration point (points_per_element(kind) per element),
  // in the element's co-rotated frame [Pa]. Filled by the kernels; von Mises is
  // invariant under that rotation.
  std::vector<Real> sxx, syy, sxy, szz;

  Index n_elements() const { return static_cast<Index>(conn.size() / nodes_per_element(kind)); }
};

}  // namespace granfem
