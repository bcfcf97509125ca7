// Random sequential addition and shaken hexagonal lattice packing of grains
// (see packing.hpp for the methods and their sources).
#include "solver/scene/packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "solver/core/errors.hpp"
#include "solver/scene/random_stream.hpp"

namespace granfem {

namespace {

using Point = std::array<Real, 2>;

Real point_segment_distance(const Point& p, const Point& a, const Point& b) {
  const Real ux = b[0] - a[0], uy = b[1] - a[1];
  const Real len2 = ux * ux + uy * uy;
  Real t = len2 > 0 ? ((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / len2 : 0;
  t = std::clamp(t, Real(0), Real(1));
  return std::hypot(p[0] - a[0] - t * ux, p[1] - a[1] - t * uy);
}

Real cross(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

bool segments_cross(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Real d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

// Distance between segments ab and cd (0 when they cross).
Real segment_distance(const Point& a, const Point& b, const Point& c, const Point& d) {
  if (segments_cross(a, b, c, d)) return 0;
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

// Crossing-number point-in-polygon test (O'Rourke, Computational Geometry in
// C, sec. 7.4).
bool inside(const std::vector<Point>& poly, const Point& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point& a = poly[i];
    const Point& b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

// The outline of a placed grain in cell coordinates, shifted by dx [m].
// [out] w (resized; its capacity is reused between calls).
void world_outline(const PackingShape& s, const PlacedGrain& g, Real dx, std::vector<Point>& w) {
  const Real c = std::cos(g.angle), sn = std::sin(g.angle);
  w.resize(s.outline.size());
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = {g.x + dx + c * s.outline[i][0] - sn * s.outline[i][1], g.y + sn * s.outline[i][0] + c * s.outline[i][1]};
}

// Clearance between two polygons: 0 when one contains a corner of the other,
// else the smallest edge-to-edge distance; returns early once below
// `stop_below` (the caller only asks "is it at least that").
Real polygon_clearance(const std::vector<Point>& p, const std::vector<Point>& q, Real stop_below) {
  if (inside(p, q[0]) || inside(q, p[0])) return 0;
  Real d = std::numeric_limits<Real>::max();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j) {
      d = std::min(d, segment_distance(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()]));
      if (d < stop_below) return d;
    }
  return d;
}

// Clearance between a polygon and a disk (0 when the centre is inside).
Real polygon_disk_clearance(const std::vector<Point>& p, const PackingDisk& d) {
  const Point c{d.x, d.y};
  if (inside(p, c)) return 0;
  Real m = std::numeric_limits<Real>::max();
  for (std::size_t i = 0; i < p.size(); ++i) m = std::min(m, point_segment_distance(c, p[i], p[(i + 1) % p.size()]));
  return m - d.r;
}

Real wrap(Real dx, Real period) {
  if (period <= 0) return dx;
  return dx - period * std::round(dx / period);  // minimum image
}

// Scratch outlines for pair_clearance (one pair per caller, reused).
struct OutlineScratch {
  std::vector<Point> a, b;
};

// Clearance of two grains (exact for polygons; circles for two round
// grains). Exact above `gap`; below it, any value < gap (early exit).
Real pair_clearance(const PackingShape& sa, const PlacedGrain& a, const PackingShape& sb, const PlacedGrain& b,
                    Real period, Real gap, OutlineScratch& scratch) {
  const Real dx = wrap(b.x - a.x, period), dy = b.y - a.y;
  const Real centre = std::hypot(dx, dy);
  const Real circles = centre - sa.bound_radius - sb.bound_radius;
  if (sa.round && sb.round) return circles;
  if (circles >= gap) return circles;  // bounding circles already clear: the answer is "clear"
  // Polygons, with b moved to a's nearest image.
  PlacedGrain bi = b;
  bi.x = a.x + dx;
  if (sb.round) {
    world_outline(sa, a, 0, scratch.a);
    return polygon_disk_clearance(scratch.a, {bi.x, bi.y, sb.bound_radius});
  }
  world_outline(sb, bi, 0, scratch.b);
  if (sa.round) return polygon_disk_clearance(scratch.b, {a.x, a.y, sa.bound_radius});
  world_outline(sa, a, 0, scratch.a);
  return polygon_clearance(scratch.a, scratch.b, gap);
}

// Uniform grid of cells over the cell for neighbour queries (periodic in x
// when the cell is).
class CellGrid {
 public:
  CellGrid(const PackingRegion& r, Real cell_size) : region_(r) {
    nx_ = std::max(1, static_cast<int>(std::floor(r.length / cell_size)));
    ny_ = std::max(1, static_cast<int>(std::floor(r.gap / cell_size)));
    hx_ = r.length / nx_;
    hy_ = r.gap / ny_;
    cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  }
  int cell_of(Real x, Real y) const {
    int i = static_cast<int>(std::floor(x / hx_));
    if (region_.periodic_x) i = ((i % nx_) + nx_) % nx_;
    i = std::clamp(i, 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y / hy_)), 0, ny_ - 1);
    return j * nx_ + i;
  }
  void insert(Index g, Real x, Real y) { cells_[cell_of(x, y)].push_back(g); }
  void remove(Index g, Real x, Real y) {
    auto& c = cells_[cell_of(x, y)];
    c.erase(std::find(c.begin(), c.end(), g));
  }
  // Calls f(g) for every grain in the cells within `reach` [m] of (x, y).
  template <class F>
  void for_near(Real x, Real y, Real reach, F&& f) const {
    const int ri = static_cast<int>(std::ceil(reach / hx_)), rj = static_cast<int>(std::ceil(reach / hy_));
    const int ci = static_cast<int>(std::floor(x / hx_)), cj = static_cast<int>(std::floor(y / hy_));
    int i_lo = ci - ri, i_hi = ci + ri;
    if (region_.periodic_x && i_hi - i_lo + 1 >= nx_) {
      i_lo = 0;
      i_hi = nx_ - 1;
    }
    for (int j = std::max(0, cj - rj); j <= std::min(ny_ - 1, cj + rj); ++j)
      for (int i = i_lo; i <= i_hi; ++i) {
        int ii = i;
        if (region_.periodic_x)
          ii = ((i % nx_) + nx_) % nx_;
        else if (i < 0 || i >= nx_)
          continue;
        for (Index g : cells_[j * nx_ + ii]) f(g);
      }
  }

 private:
  const PackingRegion& region_;
  int nx_, ny_;
  Real hx_, hy_;
  std::vector<std::vector<Index>> cells_;
};

class Packer {
 public:
  Packer(const std::vector<PackingShape>& shapes, const PackingRegion& region, Real gap)
      : base_(shapes), shapes_(shapes), region_(region), full_gap_(gap), gap_(gap) {
    for (const auto& s : shapes) r_max_ = std::max(r_max_, s.bound_radius);
    // Cells sized for full-size grains serve every scale <= 1.
    grid_ = std::make_unique<CellGrid>(region, 2 * r_max_ + gap);
  }

  // Scales every grain about its centroid, and the clearance with it
  // (grow_and_relax); 1 = the real grains.
  void set_scale(Real s) {
    scale_ = s;
    for (std::size_t k = 0; k < base_.size(); ++k) {
      shapes_[k].bound_radius = s * base_[k].bound_radius;
      for (std::size_t i = 0; i < base_[k].outline.size(); ++i)
        shapes_[k].outline[i] = {s * base_[k].outline[i][0], s * base_[k].outline[i][1]};
    }
    gap_ = s * full_gap_;
  }
  Real scale() const { return scale_; }

  // Every placed grain fits the cell and its neighbours at the current scale.
  bool all_fit() const {
    for (Index i = 0; i < static_cast<Index>(placed_.size()); ++i)
      if (!fits_cell(placed_[i]) || !clear_of_others(placed_[i], i)) return false;
    return true;
  }

  // Grain g fits the walls and obstacles with clearance gap_.
  bool fits_cell(const PlacedGrain& g) const {
    const PackingShape& s = shapes_[g.kind];
    const Real r = s.bound_radius;
    const bool circle_inside = g.y - r >= gap_ && g.y + r <= region_.gap - gap_ &&
                               (region_.periodic_x || (g.x - r >= gap_ && g.x + r <= region_.length - gap_));
    std::vector<Point>& w = scratch_.a;
    w.clear();
    if (!circle_inside) {
      if (s.round) return false;
      world_outline(s, g, 0, w);
      for (const auto& p : w) {
        if (p[1] < gap_ || p[1] > region_.gap - gap_) return false;
        if (!region_.periodic_x && (p[0] < gap_ || p[0] > region_.length - gap_)) return false;
      }
    }
    const Real period = region_.periodic_x ? region_.length : 0;
    for (const auto& o : region_.obstacles) {
      const Real dx = wrap(o.x - g.x, period), dy = o.y - g.y;
      const Real centre = std::hypot(dx, dy);
      if (centre - r - o.r >= gap_) continue;
      if (s.round) return false;
      if (w.empty()) world_outline(s, g, 0, w);
      if (polygon_disk_clearance(w, {g.x + dx, o.y, o.r}) < gap_) return false;
    }
    return true;
  }

  // Grain g (not yet in the grid, or `self` skipped) keeps clear of the others.
  bool clear_of_others(const PlacedGrain& g, Index self) const {
    bool ok = true;
    const Real period = region_.periodic_x ? region_.length : 0;
    grid_->for_near(g.x, g.y, 2 * r_max_ + gap_, [&](Index o) {
      if (!ok || o == self) return;
      if (pair_clearance(shapes_[g.kind], g, shapes_[placed_[o].kind], placed_[o], period, gap_, scratch_) < gap_)
        ok = false;
    });
    return ok;
  }

  void add(const PlacedGrain& g) {
    placed_.push_back(g);
    grid_->insert(static_cast<Index>(placed_.size()) - 1, g.x, g.y);
  }

  // Random sequential addition; returns false when the attempt budget runs out.
  bool random_sequential(const std::vector<Index>& kinds, RandomStream& rng, long long max_attempts,
                         bool random_orientation, long long& attempts) {
    for (Index k : kinds) {
      const PackingShape& s = shapes_[k];
      bool placed = false;
      while (!placed) {
        if (attempts >= max_attempts) return false;
        ++attempts;
        PlacedGrain g;
        g.kind = k;
        g.x = rng.uniform(0, region_.length);
        g.y = rng.uniform(0, region_.gap);
        g.angle = (random_orientation && !s.round) ? rng.uniform(0, 2 * pi) : 0;
        if (fits_cell(g) && clear_of_others(g, -1)) {
          add(g);
          placed = true;
        }
      }
    }
    return true;
  }

  const std::vector<PlacedGrain>& placed() const { return placed_; }
  void reset() {
    placed_.clear();
    set_scale(1);
    grid_ = std::make_unique<CellGrid>(region_, 2 * r_max_ + full_gap_);
  }
  Real r_max() const { return r_max_; }

  // Monte Carlo shaking of the placed grains: `sweeps` proposals per grain.
  // Returns the adapted step [m] for the next call.
  Real shake(int sweeps, Real step0, bool random_orientation, RandomStream& rng, long long& proposed,
             long long& accepted) {
    Real step = step0;
    const Index n = static_cast<Index>(placed_.size());
    for (int s = 0; s < sweeps; ++s) {
      long long acc_sweep = 0;
      for (Index i = 0; i < n; ++i) {
        PlacedGrain g = placed_[i];
        const PackingShape& sh = shapes_[g.kind];
        g.x += rng.uniform(-step, step);
        g.y += rng.uniform(-step, step);
        if (random_orientation && !sh.round) g.angle += rng.uniform(-step, step) / sh.bound_radius;
        if (region_.periodic_x) g.x -= region_.length * std::floor(g.x / region_.length);
        ++proposed;
        if (g.y < 0 || g.y > region_.gap || g.x < 0 || g.x > region_.length) continue;
        if (!fits_cell(g) || !clear_of_others(g, i)) continue;
        grid_->remove(i, placed_[i].x, placed_[i].y);
        placed_[i] = g;
        grid_->insert(i, g.x, g.y);
        ++accepted;
        ++acc_sweep;
      }
      // Adapt the step towards ~40 % acceptance (Frenkel & Smit,
      // Understanding Molecular Simulation, ch. 3), capped at a radius.
      const Real rate = n > 0 ? static_cast<Real>(acc_sweep) / n : 0;
      if (rate < 0.3)
        step *= 0.7;
      else if (rate > 0.5)
        step = std::min(step * 1.3, r_max_);
    }
    return step;
  }

  // Grow and relax: random sequential addition of the grains shrunk to
  // scale s0 (easy at a quarter of the target density), then rounds of
  // shaking and growth; each round grows the scale to the largest value in
  // [s, min(1, 1.05 s)] at which every grain still fits (bisection, 10
  // halvings), until the grains reach full size. A Monte Carlo analogue of
  // the Lubachevsky-Stillinger compression (J. Stat. Phys. 60, 1990).
  // Returns false (and the reached scale in `reached`) when growth stalls
  // (less than 1e-4 relative in 40 successive rounds) or max_rounds run out.
  bool grow_and_relax(const std::vector<Index>& kinds, Real s0, RandomStream& rng, long long max_attempts,
                      bool random_orientation, int max_rounds, long long& proposed, long long& accepted,
                      Real& reached) {
    set_scale(s0);
    long long attempts = 0;
    if (!random_sequential(kinds, rng, max_attempts, random_orientation, attempts)) {
      reached = 0;
      return false;
    }
    Real step = 0.25 * r_max_ * s0;
    int stalled = 0;
    for (int round = 0; round < max_rounds && scale_ < 1 && stalled < 40; ++round) {
      step = shake(3, step, random_orientation, rng, proposed, accepted);
      const Real s_ok = scale_;
      Real lo = s_ok, hi = std::min(Real(1), s_ok * 1.05);
      set_scale(hi);
      if (all_fit()) {
        lo = hi;
      } else {
        for (int b = 0; b < 10; ++b) {
          const Real mid = (lo + hi) / 2;
          set_scale(mid);
          if (all_fit())
            lo = mid;
          else
            hi = mid;
        }
      }
      set_scale(lo);
      stalled = (lo - s_ok < 1e-4 * s_ok) ? stalled + 1 : 0;
    }
    reached = scale_;
    return scale_ >= 1;
  }

 private:
  const std::vector<PackingShape>& base_;
  std::vector<PackingShape> shapes_;  // base_ at the current scale
  const PackingRegion& region_;
  Real full_gap_;
  Real gap_;  // full_gap_ at the current scale
  Real scale_ = 1;
  Real r_max_ = 0;
  mutable OutlineScratch scratch_;  // reused outline buffers of the overlap tests
  std::vector<PlacedGrain> placed_;
  std::unique_ptr<CellGrid> grid_;
};

// Hexagonal lattice of bounding circles (diameter D, clearance included) in
// the cell: rows spread evenly over the free height, odd rows shifted by half
// a spacing. Chooses, among lattices with at least `count` sites, the one with
// the largest nearest-neighbour spacing; falls back to the most sites.
struct Lattice {
  std::vector<Point> sites;
  Real spacing = 0;  // nearest-neighbour centre distance [m]
};

Lattice make_lattice(const PackingRegion& region, Real D, Real y_lo, Real y_hi, Real x_lo, Real x_hi, Index count) {
  Lattice best;
  bool best_fits = false;
  if (y_hi < y_lo || x_hi < x_lo) return best;
  const Real width = region.periodic_x ? region.length : x_hi - x_lo;
  const int nc_max =
      region.periodic_x ? static_cast<int>(std::floor(width / D)) : static_cast<int>(std::floor(width / D)) + 1;
  for (int nc = std::max(1, nc_max); nc >= 1; --nc) {
    const Real a = region.periodic_x ? width / nc : (nc > 1 ? width / (nc - 1) : width);
    if (a < D && nc > 1) continue;
    // Row spacing: staggered neighbours at distance >= D, and rows two apart
    // (same x) at >= D.
    const Real h = std::max(std::sqrt(std::max(Real(0), D * D - a * a / 4)), D / 2);
    const Real H = y_hi - y_lo;
    const int nr = static_cast<int>(std::floor(H / h + 1e-12)) + 1;
    const Real hr = nr > 1 ? H / (nr - 1) : 0;
    Lattice l;
    for (int r = 0; r < nr; ++r) {
      const Real y = nr > 1 ? y_lo + r * hr : (y_lo + y_hi) / 2;
      const Real shift = (r % 2) ? a / 2 : 0;
      for (int c = 0; c < nc; ++c) {
        Real x = region.periodic_x ? (c + 0.5) * a + shift : x_lo + c * a + shift;
        if (region.periodic_x)
          x -= region.length * std::floor(x / region.length);
        else if (x > x_hi + 1e-12 * width)
          continue;
        l.sites.push_back({x, y});
      }
    }
    // Nearest-neighbour spacing of this lattice.
    Real s = nc > 1 || region.periodic_x ? a : std::numeric_limits<Real>::max();
    if (nr > 1) s = std::min({s, std::hypot(a / 2, hr), 2 * hr});
    l.spacing = s;
    const bool fits = static_cast<Index>(l.sites.size()) >= count;
    if ((fits && (!best_fits || l.spacing > best.spacing)) ||
        (!fits && !best_fits && l.sites.size() > best.sites.size())) {
      best = l;
      best_fits = fits;
    }
  }
  return best;
}

}  // namespace

bool grains_clear(const PackingShape& sa, const PlacedGrain& a, const PackingShape& sb, const PlacedGrain& b, Real gap,
                  Real period) {
  OutlineScratch scratch;
  return pair_clearance(sa, a, sb, b, period, gap, scratch) >= gap;
}

Real min_clearance(const std::vector<PackingShape>& shapes, const std::vector<PlacedGrain>& grains, Real period) {
  Real m = std::numeric_limits<Real>::max();
  OutlineScratch scratch;
  for (std::size_t i = 0; i < grains.size(); ++i)
    for (std::size_t j = i + 1; j < grains.size(); ++j)  // gap = +inf: always the exact clearance
      m = std::min(m, pair_clearance(shapes[grains[i].kind], grains[i], shapes[grains[j].kind], grains[j], period,
                                     std::numeric_limits<Real>::max(), scratch));
  return m;
}

PackingResult pack_grains(const std::vector<PackingShape>& shapes, const std::vector<Index>& kinds,
                          const PackingRegion& region, const PackingSpec& spec, Real min_gap) {
  if (!(min_gap > 0)) throw SceneError("packing: min_gap must be > 0 [m]");
  if (shapes.empty()) throw SceneError("packing: no grain kinds");
  for (Index k : kinds)
    if (k < 0 || k >= static_cast<Index>(shapes.size())) throw SceneError("packing: grain kind out of range");
  Packer packer(shapes, region, min_gap);
  const Real D = 2 * packer.r_max() + min_gap;
  if (region.periodic_x && region.length < 2 * D) {
    std::ostringstream m;
    m << "packing: periodic cell length " << region.length << " m is shorter than two grain diameters (" << 2 * D
      << " m incl. clearance): the minimum-image overlap test needs more";
    throw SceneError(m.str());
  }
  const Index count = static_cast<Index>(kinds.size());
  PackingResult result;
  RandomStream rng(spec.seed, stream_packing);

  if (spec.method != PackingMethod::lattice_shaken) {
    long long attempts = 0;
    const bool ok = packer.random_sequential(kinds, rng, spec.max_attempts, spec.random_orientation, attempts);
    result.attempts = attempts;
    if (ok) {
      result.grains = packer.placed();
      result.method = "random_sequential";
      return result;
    }
    if (spec.method == PackingMethod::random_sequential) {
      std::ostringstream m;
      m << "packing: random sequential addition jammed: placed " << packer.placed().size() << " of " << count
        << " grains in " << attempts << " attempts (max_attempts); use packing method "
        << "lattice_shaken or fewer grains";
      throw SceneError(m.str());
    }
    packer.reset();
  }

  // Lattice sites for the bounding circles, clear of walls and asperities.
  const Real r = packer.r_max();
  Real y_lo = r + min_gap, y_hi = region.gap - r - min_gap;
  for (const auto& o : region.obstacles) {
    // Asperities on a wall line push the first row over their tops.
    if (o.y < region.gap / 2)
      y_lo = std::max(y_lo, o.y + o.r + r + min_gap);
    else
      y_hi = std::min(y_hi, o.y - o.r - r - min_gap);
  }
  const Real x_lo = region.periodic_x ? 0 : r + min_gap;
  const Real x_hi = region.periodic_x ? region.length : region.length - r - min_gap;
  const Lattice lattice = make_lattice(region, D, y_lo, y_hi, x_lo, x_hi, count);
  const bool lattice_fits = static_cast<Index>(lattice.sites.size()) >= count;
  // Automatic: disks that the hexagonal lattice cannot hold cannot be packed
  // (it is the densest arrangement of rows); other shapes may still pack
  // closer than their bounding circles, so they grow and relax.
  bool all_round = true;
  for (const auto& sh : shapes) all_round = all_round && sh.round;
  if (spec.method == PackingMethod::grow_and_relax ||
      (spec.method == PackingMethod::automatic && !lattice_fits && !all_round)) {
    // Grow from a quarter of the target's area fraction (s0^2 = 1/4).
    long long proposed = 0, accepted = 0;
    Real reached = 0;
    const bool ok = packer.grow_and_relax(kinds, 0.5, rng, spec.max_attempts, spec.random_orientation, spec.grow_rounds,
                                          proposed, accepted, reached);
    if (!ok) {
      std::ostringstream m;
      m << "packing: " << count << " grains do not fit: grow-and-relax jammed at " << std::round(1000 * reached) / 10
        << " % of the grain size";
      if (!lattice_fits)
        m << ", and a hexagonal lattice of their bounding circles (diameter " << 2 * r << " m, clearance " << min_gap
          << " m) holds at most " << lattice.sites.size() << " in this cell";
      throw SceneError(m.str());
    }
    result.grains = packer.placed();
    result.method = "grow_and_relax";
    result.attempts = proposed;
    result.shake_acceptance = proposed > 0 ? static_cast<Real>(accepted) / proposed : 0;
    return result;
  }
  if (!lattice_fits) {
    std::ostringstream m;
    m << "packing: " << count << " grains do not fit: a hexagonal lattice of their bounding circles "
      << "(diameter " << 2 * r << " m, clearance " << min_gap << " m) holds at most " << lattice.sites.size()
      << " in this cell";
    throw SceneError(m.str());
  }
  // Random vacancies: the first `count` sites of a Fisher-Yates shuffle.
  std::vector<Index> order(lattice.sites.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Index>(i);
  for (std::size_t i = 0; i + 1 < order.size(); ++i) std::swap(order[i], order[i + rng.below(order.size() - i)]);
  for (Index g = 0; g < count; ++g) {
    PlacedGrain p;
    p.kind = kinds[g];
    p.x = lattice.sites[order[g]][0];
    p.y = lattice.sites[order[g]][1];
    p.angle = (spec.random_orientation && !shapes[p.kind].round) ? rng.uniform(0, 2 * pi) : 0;
    packer.add(p);
  }
  // Shake: first step half the free room between neighbouring circles.
  long long proposed = 0, accepted = 0;
  const Real step0 = std::max(Real(0.05) * r, (lattice.spacing - 2 * r) / 2);
  packer.shake(spec.shake_sweeps, step0, spec.random_orientation, rng, proposed, accepted);
  result.grains = packer.placed();
  result.method = "lattice_shaken";
  result.attempts = proposed;
  result.shake_acceptance = proposed > 0 ? static_cast<Real>(accepted) / proposed : 0;
  result.lattice_sites = static_cast<Index>(lattice.sites.size());
  return result;
}

}  // namespace granfem
