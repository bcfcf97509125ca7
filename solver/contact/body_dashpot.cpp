// The body dashpot's velocities and the booking of its work (see body_dashpot.hpp).
#include "solver/contact/body_dashpot.hpp"

#include <string>

#include "solver/core/errors.hpp"

namespace granfem {

// The boundary nodes, because a reduced grain (solver/fidelity/) places only
// those every step; a round grain's boundary ring has the mass centre's
// velocity in any rigid motion (its spin averages out over the ring).
void BodyDashpot::update_velocities(const Model& model, const BoundarySurface& surf,
                                    const std::vector<std::uint8_t>* active) {
  const std::vector<Real>& M = model.nodes.mass;
  const Index nb = static_cast<Index>(surf.body_node_begin.size());
  vx.assign(model.bodies.size(), 0);
  vy.assign(model.bodies.size(), 0);
  for (Index b = 0; b < nb; ++b) {
    if (active && !(*active)[b]) continue;
    Real m = 0, px = 0, py = 0;
    for (Index bn = surf.body_node_begin[b]; bn < surf.body_node_end[b]; ++bn) {
      const Index n = surf.node[bn];
      m += M[n];
      px += M[n] * model.nodes.vx[n];
      py += M[n] * model.nodes.vy[n];
    }
    if (m > 0) {
      vx[b] = px / m;
      vy[b] = py / m;
    }
  }
}

Real BodyDashpot::settle(const Model& model, Real dt) {
  Real power = -wall_power;
  for (std::size_t k = 0; k < node.size(); ++k)
    power += gx[k] * model.nodes.vx[node[k]] + gy[k] * model.nodes.vy[node[k]];
  node.clear();
  gx.clear();
  gy.clear();
  wall_power = 0;
  return -0.5 * dt * power;
}

void BodyDashpot::save(StateWriter& w) const {
  w.put_vector(node);
  w.put_vector(gx);
  w.put_vector(gy);
  w.put(wall_power);
}

void BodyDashpot::restore(StateReader& r, Index n_nodes) {
  r.get_vector(node, "body dashpot nodes");
  r.get_vector(gx, "body dashpot forces x", static_cast<std::int64_t>(node.size()));
  r.get_vector(gy, "body dashpot forces y", static_cast<std::int64_t>(node.size()));
  r.get(wall_power);
  for (Index n : node)
    if (n < 0 || n >= n_nodes)
      throw Error("contact state: a body dashpot force names node " + std::to_string(n) + ", out of range");
}

}  // namespace granfem
