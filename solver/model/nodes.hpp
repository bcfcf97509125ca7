// All nodes of all bodies, concatenated, one array per field (structure of
// arrays, LULESH Domain). Kernels take spans of the fields they touch.
#pragma once
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

struct Nodes {
  std::vector<Real> x0, y0;  // reference coordinates [m]
  std::vector<Real> x, y;    // current coordinates [m]
  std::vector<Real> vx, vy;  // velocity at t - dt/2 [m/s] (central differences)
  std::vector<Real> fx, fy;  // assembled force, external - internal [N/m] (per unit thickness)
  std::vector<Real> mass;    // lumped mass [kg/m] (per unit thickness)
  std::vector<Index> body;   // owning body id

  Index n_nodes() const { return static_cast<Index>(x.size()); }

  // Appends one node at rest; returns its id.
  Index add(Real x_ref, Real y_ref, Index body_id) {
    x0.push_back(x_ref);
    y0.push_back(y_ref);
    x.push_back(x_ref);
    y.push_back(y_ref);
    vx.push_back(0);
    vy.push_back(0);
    fx.push_back(0);
    fy.push_back(0);
    mass.push_back(0);
    body.push_back(body_id);
    return n_nodes() - 1;
  }
};

}  // namespace granfem
