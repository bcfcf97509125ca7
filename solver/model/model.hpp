// The model the solver advances: nodes, element blocks, bodies, rigid walls,
// materials and the domain's periodicity. Built by solver/scene/ (or by hand
// in tests); advanced by solver/time/explicit_solver.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/model/element_block.hpp"
#include "solver/model/nodes.hpp"

namespace granfem {

// One deformable body (a grain, or a meshed wall). Its nodes are contiguous;
// its elements are a contiguous range of one block.
struct Body {
  Index node_begin = 0, node_end = 0;  // [node_begin, node_end) in Model::nodes
  Index block = 0;                     // index into Model::blocks
  Index elem_begin = 0, elem_end = 0;  // [elem_begin, elem_end) within that block
  Index group = 0;                     // contact group (Model::group_names), e.g. "grain"
  std::string shape;                   // what the scene builder made: "round", "diamond", ...
  Real area0 = 0;                      // reference area [m^2]
};

// A rigid straight wall with a prescribed velocity. Bodies are on the side its
// normal points to. A rough wall carries half-disk asperities whose centres lie
// on the wall line (at arc positions s along the tangent t = (-ny, nx)).
struct RigidWall {
  std::string name;              // "bottom", "top", "left", "right"
  Real px = 0, py = 0;           // a point of the wall line at t = 0 [m]
  Real nx = 0, ny = 1;           // unit normal, into the domain [-]
  Real vx = 0, vy = 0;           // prescribed velocity [m/s]
  Real ux = 0, uy = 0;           // displacement since t = 0 [m] (advanced by the solver)
  Real asperity_radius = 0;      // [m]; 0 = smooth
  std::vector<Real> asperity_s;  // centre positions along the tangent at t = 0 [m]
  Index group = 1;               // contact group
  Real length = 0;               // extent the grains load, the divisor of its stresses [m]; 0 = not set (stresses NaN)
};

// A deformable wall strip (solver/scene/deformable_wall.hpp): the body whose
// outer-face nodes carry the wall's prescribed velocity. The force it exerts on
// the grains is the reaction at that face (the strip's own inertia aside).
struct WallStrip {
  std::string name;     // "bottom" or "top"
  Index body = -1;      // its body id
  Real nx = 0, ny = 1;  // unit normal of its inner face, into the domain [-]
  Real length = 0;      // along the wall [m]
};

// A nodal velocity prescribed for the whole run (e.g. a clamped end).
struct PrescribedVelocity {
  Index node = 0;
  bool fix_x = false, fix_y = false;
  Real vx = 0, vy = 0;  // [m/s]
};

struct Model {
  PlaneMode plane = PlaneMode::plane_strain;
  Real thickness = 1.0;  // out-of-plane thickness [m]; forces and masses are per this thickness

  Nodes nodes;
  std::vector<ElementBlock> blocks;
  std::vector<Body> bodies;
  std::vector<Material> materials;
  std::vector<RigidWall> walls;
  std::vector<WallStrip> wall_strips;
  std::vector<PrescribedVelocity> prescribed;
  std::vector<std::string> group_names = {"grain", "wall"};

  // x periodicity: bodies leaving at x_max re-enter at x_min (contact sees images).
  bool periodic_x = false;
  Real x_min = 0, x_max = 0;  // [m], used when periodic_x

  Index n_bodies() const { return static_cast<Index>(bodies.size()); }
  Index n_elements() const {
    Index n = 0;
    for (const auto& b : blocks) n += b.n_elements();
    return n;
  }
};

// The fastest speed the boundaries drive the model at: the rigid walls and the
// prescribed node velocities (a deformable wall's outer face) [m/s]. Energy
// enters through them at a rate the cell's own energy does not bound.
inline Real max_boundary_speed(const Model& m) {
  Real u = 0;
  for (const RigidWall& w : m.walls) u = std::max(u, std::hypot(w.vx, w.vy));
  for (const PrescribedVelocity& p : m.prescribed)
    u = std::max(u, std::hypot(p.fix_x ? p.vx : 0.0, p.fix_y ? p.vy : 0.0));
  return u;
}

}  // namespace granfem
