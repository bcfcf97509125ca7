// The refined cylinder segment on a rigid flat of the Hertz checks, shared by
// the verification test (tests/verification/test_hertz.cpp) and the accuracy
// benchmark (bench/accuracy_problems.cpp) so that both load the same mesh: a
// block W = H = 0.6 R whose bottom row follows the cylinder's surface, columns
// symmetric about x = 0 (a node on the axis) with spacing h up to 2 a_design
// and rows h up to 1.6 a_design, then graded geometrically (1.15) outwards;
// its top row clamped, a rigid flat "bottom" wall at y = 0 below it.
#pragma once
#include <cmath>
#include <vector>

#include "solver/model/model.hpp"
#include "tests/support/hertz_reference.hpp"

namespace granfem::hertz {

struct Segment {
  Model model;
  Index nx = 0;  // nodes per row; row 0 (nodes 0 .. nx-1) is the contact surface
};

// [in] R: cylinder radius [m]; nu: Poisson's ratio (steel otherwise);
// a_design: the half-width the fine zone is sized for [m]; h: fine spacing [m];
// kind: a quad element kind.
inline Segment cylinder_segment(Real R, Real nu, Real a_design, Real h, ElementKind kind) {
  Segment s;
  Model& m = s.model;
  m.plane = PlaneMode::plane_strain;
  m.materials = {LinearElastic{210e9, nu, 7850.0}};
  const Real W = 0.6 * R, H = 0.6 * R;
  const std::vector<Real> half = graded(h, 2.0 * a_design, W, 1.15);
  std::vector<Real> xs;
  for (std::size_t i = half.size(); i-- > 1;) xs.push_back(-half[i]);
  for (Real v : half) xs.push_back(v);
  const std::vector<Real> ds = graded(h, 1.6 * a_design, H, 1.15);
  const Index nx = static_cast<Index>(xs.size()), ny = static_cast<Index>(ds.size());
  Body body;
  for (Index j = 0; j < ny; ++j)
    for (Index i = 0; i < nx; ++i) {
      const Real yb = R - std::sqrt(R * R - xs[i] * xs[i]);  // the cylinder's surface
      m.nodes.add(xs[i], yb + ds[j] * (H - yb) / H, 0);
    }
  body.node_end = m.nodes.n_nodes();
  ElementBlock blk;
  blk.kind = kind;
  blk.material = 0;
  for (Index j = 0; j + 1 < ny; ++j)
    for (Index i = 0; i + 1 < nx; ++i) {
      const Index n0 = j * nx + i;
      blk.conn.insert(blk.conn.end(), {n0, n0 + 1, n0 + 1 + nx, n0 + nx});
      blk.body.push_back(0);
    }
  body.elem_end = blk.n_elements();
  m.blocks.push_back(blk);
  m.bodies.push_back(body);
  for (Index i = 0; i < nx; ++i) m.prescribed.push_back({(ny - 1) * nx + i, true, true, 0, 0});  // clamped top
  RigidWall flat;
  flat.name = "bottom";
  m.walls.push_back(flat);
  s.nx = nx;
  return s;
}

}  // namespace granfem::hertz
