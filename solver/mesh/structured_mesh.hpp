// A rectangle of quads or triangles as one body, optionally with its interior
// nodes displaced at random (a distorted mesh for patch tests). For tests and
// benchmarks; grains come from solver/scene/.
#pragma once
#include <cstdint>

#include "solver/core/types.hpp"
#include "solver/model/element_block.hpp"
#include "solver/model/model.hpp"

namespace granfem {

struct RectangleMeshSpec {
  Real x0 = 0, y0 = 0;                        // lower-left corner [m]
  Real lx = 1, ly = 1;                        // side lengths [m]
  Index nx = 1, ny = 1;                       // cells along x and y
  ElementKind kind = ElementKind::quad4_1pt;  // tri3: each cell split into two
  Index material = 0;                         // index into Model::materials
  Index group = 0;                            // contact group
  Real distortion = 0;     // interior nodes moved by up to this x cell size, per axis [-] (< 0.25 keeps quads convex)
  std::uint64_t seed = 1;  // of the distortion
};

// Appends the rectangle as a new body (nodes; elements at the end of the
// block of (kind, material), created when missing; the Body). Returns the body id.
// Node (i, j) has id node_begin + j * (nx + 1) + i. Masses are not set.
Index add_rectangle_body(Model& model, const RectangleMeshSpec& spec);

}  // namespace granfem
