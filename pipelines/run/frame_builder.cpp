#include "pipelines/run/frame_builder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granfem::run {

void append_periodic_images(frame::Frame& f, const Model& m) {
  if (!m.periodic_x) return;
  // The frame's own first nodes are the model's, as current_nodes() gave them.
  const std::size_t n_model = m.nodes.x.size();
  if (f.x.size() < n_model)
    throw std::invalid_argument("append_periodic_images: the frame holds fewer nodes than the model it was made from");
  const Real len = m.x_max - m.x_min;
  std::vector<std::int32_t> cell_base(m.blocks.size() + 1, 0);
  for (std::size_t k = 0; k < m.blocks.size(); ++k) cell_base[k + 1] = cell_base[k] + m.blocks[k].n_elements();
  std::vector<double>* vm = f.cell_fields.count("von_mises") ? &f.cell_fields["von_mises"] : nullptr;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    const Body& body = m.bodies[b];
    if (body.node_end <= body.node_begin) continue;
    Real bx0 = 1e300, bx1 = -1e300;
    for (Index i = body.node_begin; i < body.node_end; ++i) {
      bx0 = std::min(bx0, f.x[i]);
      bx1 = std::max(bx1, f.x[i]);
    }
    for (const Real shift : {bx1 > m.x_max ? -len : 0.0, bx0 < m.x_min ? len : 0.0}) {
      if (shift == 0) continue;
      const std::int32_t base = static_cast<std::int32_t>(f.x.size());
      for (Index i = body.node_begin; i < body.node_end; ++i) {
        f.x.push_back(f.x[i] + shift);
        f.y.push_back(f.y[i]);
        f.ux.push_back(f.ux[i]);
        f.uy.push_back(f.uy[i]);
      }
      const ElementBlock& blk = m.blocks[body.block];
      const int npe = nodes_per_element(blk.kind);
      for (Index e = body.elem_begin; e < body.elem_end; ++e) {
        for (int a = 0; a < npe; ++a)
          f.conn.push_back(base + blk.conn[static_cast<std::size_t>(npe) * e + a] - body.node_begin);
        f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
        f.cell_body.push_back(b);
        if (vm) vm->push_back((*vm)[cell_base[body.block] + e]);
      }
    }
  }
}

frame::WallPolyline wall_polyline(const RigidWall& w, Real x_lo, Real x_hi) {
  // Points of the wall line: o + s t + h n, with o = p + u the moving origin,
  // t = (-ny, nx) the tangent and n the normal (model.hpp). Asperity centres
  // move with the wall, so in this frame they stay at their t = 0 arc positions;
  // each becomes a half-disk bulging along n into the cell.
  frame::WallPolyline pl;
  const Real tx = -w.ny, ty = w.nx;
  const Real ox = w.px + w.ux, oy = w.py + w.uy;
  Real s0 = -std::abs(x_hi - x_lo), s1 = std::abs(x_hi - x_lo);  // side walls: a cell-sized span
  if (std::abs(tx) > 1e-12) {
    s0 = (x_lo - ox) / tx;
    s1 = (x_hi - ox) / tx;
  }
  if (s0 > s1) std::swap(s0, s1);
  const Real span = s1 - s0;
  std::vector<Real> centres;
  for (Real c : w.asperity_s)
    centres.push_back(span > 0 ? s0 + std::fmod(std::fmod(c - s0, span) + span, span) : c);  // periodic wrap
  std::sort(centres.begin(), centres.end());
  auto add = [&](Real s, Real h) {
    pl.x.push_back(ox + s * tx + h * w.nx);
    pl.y.push_back(oy + s * ty + h * w.ny);
  };
  add(s0, 0);
  const Real r = w.asperity_radius;
  if (r > 0) {
    constexpr int arc = 12;  // segments per half-disk: smooth at movie sizes
    for (Real c : centres) {
      if (c - r < s0 || c + r > s1) continue;  // cut by the view edge: left out of the drawing
      for (int k = 0; k <= arc; ++k) {
        const Real a = pi * k / arc;  // from -t through +n to +t
        add(c - r * std::cos(a), r * std::sin(a));
      }
    }
  }
  add(s1, 0);
  return pl;
}

frame::Frame make_frame(ExplicitSolver& s, bool with_von_mises, bool with_contacts, std::vector<Real>& scratch) {
  const Model& m = s.model();
  frame::Frame f;
  f.time = s.time();
  f.step = s.step_count();
  const Nodes& n = s.current_nodes();
  f.x.assign(n.x.begin(), n.x.end());
  f.y.assign(n.y.begin(), n.y.end());
  f.ux.resize(n.x.size());
  f.uy.resize(n.x.size());
  for (std::size_t i = 0; i < n.x.size(); ++i) {
    f.ux[i] = n.x[i] - n.x0[i];
    f.uy[i] = n.y[i] - n.y0[i];
  }
  f.offset.push_back(0);
  for (const auto& b : m.blocks) {
    const int npe = nodes_per_element(b.kind);
    for (Index e = 0; e < b.n_elements(); ++e) {
      for (int a = 0; a < npe; ++a) f.conn.push_back(b.conn[static_cast<std::size_t>(npe) * e + a]);
      f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
      f.cell_body.push_back(b.body[e]);
    }
  }
  if (with_von_mises) {
    s.von_mises(scratch);
    f.cell_fields["von_mises"] = scratch;
  }
  f.bodies.resize(m.bodies.size());
  for (Index b = 0; b < m.n_bodies(); ++b) {
    s.body_centroid(b, f.bodies[b].cx, f.bodies[b].cy);
    f.bodies[b].group = m.bodies[b].group;
  }
  if (with_contacts && s.contact())
    for (const auto& p : s.contact()->pair_resultants())
      f.contacts.push_back({p.body_a, p.body_b, p.fn, p.ft, p.px, p.py});

  // View box: the periodic cell in x (or the nodes' extent), walls in y.
  Real xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (std::size_t i = 0; i < n.x.size(); ++i) {
    xlo = std::min(xlo, n.x[i]);
    xhi = std::max(xhi, n.x[i]);
    ylo = std::min(ylo, n.y[i]);
    yhi = std::max(yhi, n.y[i]);
  }
  if (m.periodic_x) {
    xlo = m.x_min;
    xhi = m.x_max;
  }
  for (const auto& w : m.walls) {
    if (std::abs(w.nx) < 1e-12) {  // horizontal wall: bounds y
      ylo = std::min(ylo, w.py + w.uy);
      yhi = std::max(yhi, w.py + w.uy);
    } else {
      xlo = std::min(xlo, w.px + w.ux);
      xhi = std::max(xhi, w.px + w.ux);
    }
  }
  if (n.x.empty()) xlo = xhi = ylo = yhi = 0;
  f.x_min = xlo;
  f.x_max = xhi;
  f.y_min = ylo;
  f.y_max = yhi;
  for (const auto& w : m.walls) {
    if (std::abs(w.nx) < 1e-12)
      f.walls.push_back(wall_polyline(w, xlo, xhi));
    else
      f.walls.push_back({{w.px + w.ux, w.px + w.ux}, {ylo, yhi}});
  }
  f.scalars["kinetic_energy"] = s.energy().kinetic;
  return f;
}

}  // namespace granfem::run
