// Uniform-grid broad phase (see broad_phase_grid.hpp).
#include "solver/contact/broad_phase_grid.hpp"

#include <algorithm>
#include <cmath>

#include "solver/contact/node_to_segment.hpp"
#include "solver/core/errors.hpp"

namespace granfem {

void BroadPhaseGrid::build(const Model& model, const BoundarySurface& surf, Real skin, SegmentCandidates& out) {
  out.clear();
  const Index ns = surf.n_segments();
  const Index nbn = surf.n_nodes();
  if (ns == 0 || nbn == 0) return;
  const auto& X = model.nodes.x;
  const auto& Y = model.nodes.y;

  // Padded segment boxes and the cell size: the largest padded extent, so a
  // box overlaps at most 2 cells per direction.
  box_x0_.resize(ns); box_x1_.resize(ns); box_y0_.resize(ns); box_y1_.resize(ns);
  Real extent = 0;
  Real y_lo = Y[surf.node[0]], y_hi = y_lo, x_lo = X[surf.node[0]], x_hi = x_lo;
  for (Index s = 0; s < ns; ++s) {
    const Index a = surf.seg_a[s], b = surf.seg_b[s];
    box_x0_[s] = std::min(X[a], X[b]) - skin; box_x1_[s] = std::max(X[a], X[b]) + skin;
    box_y0_[s] = std::min(Y[a], Y[b]) - skin; box_y1_[s] = std::max(Y[a], Y[b]) + skin;
    extent = std::max({extent, box_x1_[s] - box_x0_[s], box_y1_[s] - box_y0_[s]});
    x_lo = std::min(x_lo, box_x0_[s]); x_hi = std::max(x_hi, box_x1_[s]);
    y_lo = std::min(y_lo, box_y0_[s]); y_hi = std::max(y_hi, box_y1_[s]);
  }
  if (!std::isfinite(extent) || !std::isfinite(x_lo + x_hi + y_lo + y_hi))
    throw Error("contact broad phase: non-finite boundary node position");

  const bool periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  if (periodic && !(period > 0)) throw SceneError("contact: periodic_x with x_max <= x_min");
  // Keep the cell count proportional to the segment count (a few cells per
  // segment at most) so sparse scenes do not pay for empty cells.
  Real cell = extent;
  const double max_cells = 4.0 * ns + 1024;
  auto count_cells = [&](Real c, Index& nx, Index& ny) {
    nx = periodic ? std::max<Index>(1, static_cast<Index>(std::floor(period / c)))
                  : static_cast<Index>(std::floor((x_hi - x_lo) / c)) + 1;
    ny = static_cast<Index>(std::floor((y_hi - y_lo) / c)) + 1;
  };
  Index ncx = 0, ncy = 0;
  count_cells(cell, ncx, ncy);
  while (static_cast<double>(ncx) * ncy > max_cells) {
    cell *= 1.5;
    count_cells(cell, ncx, ncy);
  }
  const Real cell_x = periodic ? period / ncx : cell;  // >= cell: a padded box still spans <= 2 columns
  const Real x0 = periodic ? model.x_min : x_lo;
  stats_.n_cells_x = ncx;
  stats_.n_cells_y = ncy;
  stats_.cell_size = cell;

  auto col_of = [&](Real x) -> Index {  // column of an x (wrapped when periodic)
    Index c = static_cast<Index>(std::floor((x - x0) / cell_x));
    if (periodic) { c %= ncx; if (c < 0) c += ncx; }
    return std::clamp<Index>(c, 0, ncx - 1);
  };
  auto row_of = [&](Real y) -> Index {
    return std::clamp<Index>(static_cast<Index>(std::floor((y - y_lo) / cell)), 0, ncy - 1);
  };
  // Visit the cells of segment s's padded box (each cell once).
  auto for_cells = [&](Index s, auto&& fn) {
    const Index r0 = row_of(box_y0_[s]), r1 = row_of(box_y1_[s]);
    Index c0 = static_cast<Index>(std::floor((box_x0_[s] - x0) / cell_x));
    Index c1 = static_cast<Index>(std::floor((box_x1_[s] - x0) / cell_x));
    if (!periodic) { c0 = std::clamp<Index>(c0, 0, ncx - 1); c1 = std::clamp<Index>(c1, 0, ncx - 1); }
    else if (c1 - c0 + 1 >= ncx) { c0 = 0; c1 = ncx - 1; }
    for (Index r = r0; r <= r1; ++r)
      for (Index c = c0; c <= c1; ++c) {
        Index cw = c;
        if (periodic) { cw %= ncx; if (cw < 0) cw += ncx; }
        fn(r * ncx + cw);
      }
  };

  // Counting sort of segments into cells; segments enter in increasing id,
  // so each cell's list is sorted.
  const Index n_cells = ncx * ncy;
  cell_count_.assign(n_cells + 1, 0);
  for (Index s = 0; s < ns; ++s) for_cells(s, [&](Index c) { ++cell_count_[c + 1]; });
  for (Index c = 0; c < n_cells; ++c) cell_count_[c + 1] += cell_count_[c];
  cell_begin_.assign(cell_count_.begin(), cell_count_.end());
  cell_items_.resize(cell_count_[n_cells]);
  for (Index s = 0; s < ns; ++s) for_cells(s, [&](Index c) { cell_items_[cell_begin_[c]++] = s; });

  // Each boundary node against the segments of its own cell.
  for (Index bn = 0; bn < nbn; ++bn) {
    const Index nd = surf.node[bn];
    const Index my_body = model.nodes.body[nd];
    const Real xs = X[nd], ys = Y[nd];
    const Index c = row_of(ys) * ncx + col_of(xs);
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
  stats_.n_candidate_pairs = static_cast<Index>(out.item.size());
}

}  // namespace granfem
