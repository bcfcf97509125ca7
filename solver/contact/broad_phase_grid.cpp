// Uniform-grid broad phase (see broad_phase_grid.hpp).
#include "solver/contact/broad_phase_grid.hpp"

#include <algorithm>
#include <cmath>

#include "solver/contact/node_to_segment.hpp"
#include "solver/core/errors.hpp"

namespace granfem {

namespace {
// floor(t) as a cell index, clamped to +-2^29 before the conversion (NaN to
// the lower end): a node far outside the cell (a restored state, a run about
// to trip its alarms) must not overflow the index, and two clamped indices
// still subtract within 32 bits.
Index floor_index(Real t) {
  constexpr Real limit = 536870912.0;  // 2^29
  if (!(t > -limit)) return -static_cast<Index>(limit);
  if (!(t < limit)) return static_cast<Index>(limit);
  return static_cast<Index>(std::floor(t));
}
}  // namespace

// The grid over the padded segment boxes: cells of size `cell` in y, and in x
// (cell_x >= cell when periodic, the period split into whole columns).
struct BroadPhaseGrid::GridLayout {
  bool periodic;
  Index ncx = 0, ncy = 0;
  Real cell = 0, cell_x = 0, x0 = 0, y_lo = 0;  // [m]

  Index col_of(Real x) const {  // column of an x (wrapped when periodic)
    Index c = floor_index((x - x0) / cell_x);
    if (periodic) {
      c %= ncx;
      if (c < 0) c += ncx;
    }
    return std::clamp<Index>(c, 0, ncx - 1);
  }
  Index row_of(Real y) const {
    return std::clamp<Index>(floor_index((y - y_lo) / cell), 0, ncy - 1);
  }
  // Visits the cells of the box [bx0, bx1] x [by0, by1] (each cell once).
  template <class Fn>
  void for_cells(Real bx0, Real bx1, Real by0, Real by1, Fn&& fn) const {
    const Index r0 = row_of(by0), r1 = row_of(by1);
    Index c0 = floor_index((bx0 - x0) / cell_x);
    Index c1 = floor_index((bx1 - x0) / cell_x);
    if (!periodic) {
      c0 = std::clamp<Index>(c0, 0, ncx - 1);
      c1 = std::clamp<Index>(c1, 0, ncx - 1);
    } else if (c1 - c0 + 1 >= ncx) {
      c0 = 0;
      c1 = ncx - 1;
    }
    for (Index r = r0; r <= r1; ++r)
      for (Index c = c0; c <= c1; ++c) {
        Index cw = c;
        if (periodic) {
          cw %= ncx;
          if (cw < 0) cw += ncx;
        }
        fn(r * ncx + cw);
      }
  }
};

// The cell size: the largest padded extent, so a box overlaps at most 2 cells
// per direction; grown while the cell count exceeds a few cells per segment,
// so sparse scenes do not pay for empty cells.
BroadPhaseGrid::GridLayout BroadPhaseGrid::grid_layout(const Model& model, Index ns, Real extent, Real x_lo, Real x_hi,
                                                       Real y_lo, Real y_hi) {
  GridLayout g;
  g.periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  if (g.periodic && !(period > 0)) throw SceneError("contact: periodic_x with x_max <= x_min");
  Real cell = extent;
  const double max_cells = 4.0 * ns + 1024;
  auto count_cells = [&](Real c, Index& nx, Index& ny) {
    nx = g.periodic ? std::max<Index>(1, floor_index(period / c)) : floor_index((x_hi - x_lo) / c) + 1;
    ny = floor_index((y_hi - y_lo) / c) + 1;
  };
  count_cells(cell, g.ncx, g.ncy);
  while (static_cast<double>(g.ncx) * g.ncy > max_cells) {
    cell *= 1.5;
    count_cells(cell, g.ncx, g.ncy);
  }
  g.cell = cell;
  g.cell_x = g.periodic ? period / g.ncx : cell;  // >= cell: a padded box still spans <= 2 columns
  g.x0 = g.periodic ? model.x_min : x_lo;
  g.y_lo = y_lo;
  return g;
}

void BroadPhaseGrid::build(const Model& model, const BoundarySurface& surf, Real skin, SegmentCandidates& out) {
  out.clear();
  const Index ns = surf.n_segments();
  if (ns == 0 || surf.n_nodes() == 0) return;
  const GridLayout g = pad_segment_boxes(model, surf, skin);
  stats_.n_cells_x = g.ncx;
  stats_.n_cells_y = g.ncy;
  stats_.cell_size = g.cell;
  // Counting sort of segments into cells; segments enter in increasing id,
  // so each cell's list is sorted.
  const Index n_cells = g.ncx * g.ncy;
  const auto cells_of = [&](Index s, auto&& fn) { g.for_cells(box_x0_[s], box_x1_[s], box_y0_[s], box_y1_[s], fn); };
  cell_count_.assign(n_cells + 1, 0);
  for (Index s = 0; s < ns; ++s) cells_of(s, [&](Index c) { ++cell_count_[c + 1]; });
  for (Index c = 0; c < n_cells; ++c) cell_count_[c + 1] += cell_count_[c];
  cell_begin_.assign(cell_count_.begin(), cell_count_.end());
  cell_items_.resize(cell_count_[n_cells]);
  for (Index s = 0; s < ns; ++s) cells_of(s, [&](Index c) { cell_items_[cell_begin_[c]++] = s; });
  // Each boundary node against the segments of its own cell.
  for (Index bn = 0; bn < surf.n_nodes(); ++bn) {
    const Index nd = surf.node[bn];
    node_slots(model, surf, skin, bn, g.row_of(model.nodes.y[nd]) * g.ncx + g.col_of(model.nodes.x[nd]), out);
  }
  stats_.n_candidate_pairs = static_cast<Index>(out.item.size());
}

// The segment boxes padded by the skin, and the grid over them.
BroadPhaseGrid::GridLayout BroadPhaseGrid::pad_segment_boxes(const Model& model, const BoundarySurface& surf,
                                                             Real skin) {
  const Index ns = surf.n_segments();
  const auto& X = model.nodes.x;
  const auto& Y = model.nodes.y;
  box_x0_.resize(ns);
  box_x1_.resize(ns);
  box_y0_.resize(ns);
  box_y1_.resize(ns);
  Real extent = 0;
  Real y_lo = Y[surf.node[0]], y_hi = y_lo, x_lo = X[surf.node[0]], x_hi = x_lo;
  for (Index s = 0; s < ns; ++s) {
    const Index a = surf.seg_a[s], b = surf.seg_b[s];
    box_x0_[s] = std::min(X[a], X[b]) - skin;
    box_x1_[s] = std::max(X[a], X[b]) + skin;
    box_y0_[s] = std::min(Y[a], Y[b]) - skin;
    box_y1_[s] = std::max(Y[a], Y[b]) + skin;
    extent = std::max({extent, box_x1_[s] - box_x0_[s], box_y1_[s] - box_y0_[s]});
    x_lo = std::min(x_lo, box_x0_[s]);
    x_hi = std::max(x_hi, box_x1_[s]);
    y_lo = std::min(y_lo, box_y0_[s]);
    y_hi = std::max(y_hi, box_y1_[s]);
  }
  if (!std::isfinite(extent) || !std::isfinite(x_lo + x_hi + y_lo + y_hi))
    throw Error("contact broad phase: non-finite boundary node position");
  return grid_layout(model, ns, extent, x_lo, x_hi, y_lo, y_hi);
}

// Boundary node bn against the segments of its own cell c, those within the
// skin: one slot per master body (a cell lists its segments by id, and a
// body's segments have contiguous ids, so they come grouped by body).
void BroadPhaseGrid::node_slots(const Model& model, const BoundarySurface& surf, Real skin, Index bn, Index c,
                                SegmentCandidates& out) const {
  const auto& X = model.nodes.x;
  const auto& Y = model.nodes.y;
  const bool periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  const Index nd = surf.node[bn];
  const Index my_body = model.nodes.body[nd];
  const Real xs = X[nd], ys = Y[nd];
  Index open_body = -1;
  for (Index i = cell_count_[c]; i < cell_count_[c + 1]; ++i) {
    const Index s = cell_items_[i];
    const Index sb = surf.seg_body[s];
    if (sb == my_body) continue;
    // Nearest periodic image of the node relative to the segment's box.
    Real xn = xs;
    if (periodic) xn -= period * std::round((xs - 0.5 * (box_x0_[s] + box_x1_[s])) / period);
    if (xn < box_x0_[s] || xn > box_x1_[s] || ys < box_y0_[s] || ys > box_y1_[s]) continue;
    const Index a = surf.seg_a[s], b = surf.seg_b[s];
    if (distance_to_segment(xn, ys, X[a], Y[a], X[b], Y[b]) > skin) continue;
    if (sb != open_body) {  // segments are grouped by body: a new body opens a new slot
      if (open_body >= 0) out.slot_begin.push_back(static_cast<Index>(out.item.size()));
      out.slot_node.push_back(bn);
      out.slot_body.push_back(sb);
      open_body = sb;
    }
    out.item.push_back(s);
  }
  if (open_body >= 0) out.slot_begin.push_back(static_cast<Index>(out.item.size()));
}

}  // namespace granfem
