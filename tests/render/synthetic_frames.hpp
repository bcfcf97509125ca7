// Small synthetic Frames for render tests: no solver needed.
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "frame/frame.hpp"

namespace granfem::render::synthetic {

// An nx x ny grid of quads over [x0, x1] x [y0, y1] m, one body per column
// block of `cols_per_body` columns; cell field "von_mises" = field(cx, cy)
// at the cell centre [Pa]. The domain box is the grid's box.
inline frame::Frame grid_frame(int nx, int ny, double x0, double x1, double y0, double y1,
                               const std::function<double(double, double)>& field, int cols_per_body = 1 << 30) {
  frame::Frame f;
  f.time = 1.25e-3;
  f.step = 12500;
  const double hx = (x1 - x0) / nx, hy = (y1 - y0) / ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      f.x.push_back(x0 + i * hx);
      f.y.push_back(y0 + j * hy);
      f.ux.push_back(0);
      f.uy.push_back(0);
    }
  f.offset.push_back(0);
  auto& vm = f.cell_fields["von_mises"];
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int32_t n0 = j * (nx + 1) + i;
      for (std::int32_t n : {n0, n0 + 1, n0 + nx + 2, n0 + nx + 1}) f.conn.push_back(n);  // counter-clockwise
      f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
      f.cell_body.push_back(i / cols_per_body);
      vm.push_back(field(x0 + (i + 0.5) * hx, y0 + (j + 0.5) * hy));
    }
  int n_bodies = 0;
  for (auto b : f.cell_body) n_bodies = std::max(n_bodies, b + 1);
  for (int b = 0; b < n_bodies; ++b) {
    const double bx0 = x0 + b * cols_per_body * hx;
    const double bx1 = std::min(x1, bx0 + cols_per_body * hx);
    f.bodies.push_back({0.5 * (bx0 + bx1), 0.5 * (y0 + y1), 0});
  }
  f.x_min = x0, f.x_max = x1, f.y_min = y0, f.y_max = y1;
  f.scalars["kinetic_energy"] = 1.0;
  return f;
}

// A "grain": a disc of radius r at (cx, cy) meshed as a ring of n quads
// around a central n-gon split into n triangles; body id `body`. Appends to f.
inline void add_disc(frame::Frame& f, double cx, double cy, double r, int n, std::int32_t body,
                     const std::function<double(double, double)>& field) {
  if (f.offset.empty()) f.offset.push_back(0);
  auto& vm = f.cell_fields["von_mises"];
  const auto base = static_cast<std::int32_t>(f.x.size());
  f.x.push_back(cx);
  f.y.push_back(cy);
  for (int ring = 1; ring <= 2; ++ring)
    for (int k = 0; k < n; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / n;
      f.x.push_back(cx + r * ring / 2 * std::cos(a));
      f.y.push_back(cy + r * ring / 2 * std::sin(a));
    }
  f.ux.resize(f.x.size(), 0.0);
  f.uy.resize(f.x.size(), 0.0);
  auto node = [&](int ring, int k) { return base + 1 + (ring - 1) * n + (k % n); };
  for (int k = 0; k < n; ++k) {  // inner triangles
    for (std::int32_t v : {base, node(1, k), node(1, k + 1)}) f.conn.push_back(v);
    f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
    f.cell_body.push_back(body);
    const double a = 2 * 3.14159265358979323846 * (k + 0.5) / n;
    vm.push_back(field(cx + 0.3 * r * std::cos(a), cy + 0.3 * r * std::sin(a)));
  }
  for (int k = 0; k < n; ++k) {  // outer quads
    for (std::int32_t v : {node(1, k), node(2, k), node(2, k + 1), node(1, k + 1)}) f.conn.push_back(v);
    f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
    f.cell_body.push_back(body);
    const double a = 2 * 3.14159265358979323846 * (k + 0.5) / n;
    vm.push_back(field(cx + 0.75 * r * std::cos(a), cy + 0.75 * r * std::sin(a)));
  }
  if (static_cast<std::int32_t>(f.bodies.size()) <= body) f.bodies.resize(body + 1);
  f.bodies[body] = {cx, cy, 0};
}

}  // namespace granfem::render::synthetic
