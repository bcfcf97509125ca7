// Structured rectangle meshes (see structured_mesh.hpp).
#include "solver/mesh/structured_mesh.hpp"

#include <random>

#include "solver/core/errors.hpp"

namespace granfem {

Index add_rectangle_body(Model& model, const RectangleMeshSpec& s) {
  if (s.nx < 1 || s.ny < 1 || !(s.lx > 0) || !(s.ly > 0))
    throw SceneError("rectangle mesh: need nx, ny >= 1 and lx, ly > 0");
  if (!(s.distortion >= 0 && s.distortion < 0.25))
    throw SceneError("rectangle mesh: distortion must be in [0, 0.25) (convex quads)");
  const Index body_id = model.n_bodies();
  Body body;
  body.group = s.group;
  body.shape = "rectangle";
  body.area0 = s.lx * s.ly;
  body.node_begin = model.nodes.n_nodes();
  const Real hx = s.lx / s.nx, hy = s.ly / s.ny;
  // Portable uniform [-1, 1): 53 random bits of mt19937_64 (std::uniform_real_distribution
  // is not specified bit-for-bit across library versions).
  std::mt19937_64 rng(s.seed);
  auto uniform = [&rng] { return static_cast<Real>(rng() >> 11) * 0x1.0p-52 - 1.0; };
  for (Index j = 0; j <= s.ny; ++j)
    for (Index i = 0; i <= s.nx; ++i) {
      Real x = s.x0 + i * hx, y = s.y0 + j * hy;
      if (s.distortion > 0 && i > 0 && i < s.nx && j > 0 && j < s.ny) {
        x += s.distortion * hx * uniform();
        y += s.distortion * hy * uniform();
      }
      model.nodes.add(x, y, body_id);
    }
  body.node_end = model.nodes.n_nodes();

  Index block_id = -1;
  for (size_t b = 0; b < model.blocks.size(); ++b)
    if (model.blocks[b].kind == s.kind && model.blocks[b].material == s.material) block_id = static_cast<Index>(b);
  if (block_id < 0) {
    ElementBlock blk;
    blk.kind = s.kind;
    blk.material = s.material;
    model.blocks.push_back(blk);
    block_id = static_cast<Index>(model.blocks.size()) - 1;
  }
  ElementBlock& blk = model.blocks[block_id];
  body.block = block_id;
  body.elem_begin = blk.n_elements();
  auto id = [&](Index i, Index j) { return body.node_begin + j * (s.nx + 1) + i; };
  for (Index j = 0; j < s.ny; ++j)
    for (Index i = 0; i < s.nx; ++i) {
      const Index n0 = id(i, j), n1 = id(i + 1, j), n2 = id(i + 1, j + 1), n3 = id(i, j + 1);
      if (s.kind == ElementKind::tri3) {
        blk.conn.insert(blk.conn.end(), {n0, n1, n2, n0, n2, n3});
        blk.body.insert(blk.body.end(), {body_id, body_id});
      } else {
        blk.conn.insert(blk.conn.end(), {n0, n1, n2, n3});
        blk.body.push_back(body_id);
      }
    }
  body.elem_end = blk.n_elements();
  model.bodies.push_back(body);
  return body_id;
}

}  // namespace granfem
