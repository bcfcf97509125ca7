// Node loops of the explicit step (see central_difference.hpp).
#include "solver/time/central_difference.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "solver/core/simd_avx512.hpp"
#include "solver/elements/kernel_clones.hpp"

namespace granfem {

CentralDifferenceCoefficients central_difference_coefficients(Real dt, Real alpha) {
  const Real a = 0.5 * alpha * dt;
  return {dt, (1 - a) / (1 + a), dt / (1 + a)};
}

namespace {

// Corner sums of node i: the padded fixed-width form when the map has it.
struct CornerSum {
  const Index* __restrict off;
  const Index* __restrict cor;
  const Index* __restrict pad;
  std::size_t nn;
  int width;
};

CornerSum corner_sum_of(const NodeCornerMap& map) {
  return {map.offset.data(), map.corner.data(), map.padded.empty() ? nullptr : map.padded.data(),
          static_cast<std::size_t>(map.n_nodes()), map.padded_width};
}

}  // namespace

void gather_corner_forces(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate, Real* fx,
                          Real* fy) {
  const CornerSum cs = corner_sum_of(map);
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    if (cs.pad) {
      for (int k = 0; k < cs.width; ++k) {
        const Index c = cs.pad[k * cs.nn + i];
        sx += cf[2 * c];
        sy += cf[2 * c + 1];
      }
    } else {
      for (Index k = cs.off[i]; k < cs.off[i + 1]; ++k) {
        sx += cf[2 * cs.cor[k]];
        sy += cf[2 * cs.cor[k] + 1];
      }
    }
    if (accumulate) {
      fx[i] += sx;
      fy[i] += sy;
    } else {
      fx[i] = sx;
      fy[i] = sy;
    }
  }
}

namespace {

// |a| < inf: false for +-inf and NaN. The scalar form of simd::finite_lanes
// (a comparison vectorises; std::isfinite may not).
[[gnu::always_inline]] inline bool finite_lanes(Real a) { return std::fabs(a) < std::numeric_limits<Real>::infinity(); }

// One node's step on value type V (Real, or simd::Real8 for eight nodes):
// v^{n+1/2} = c_old v^{n-1/2} + c_force f^n / m, x^{n+1} = x^n + dt v^{n+1/2}
// (eq. (3), (4)), in place. Returns the lanes whose new velocity and position
// are finite (a bool for Real, a lane mask for Real8): the finiteness check of
// every node pass.
template <class V>
[[gnu::always_inline]] inline auto update_node(CentralDifferenceCoefficients k, V f_x, V f_y, V inv_m, V& vx, V& vy,
                                               V& x, V& y) {
  vx = next_velocity(k, vx, f_x, inv_m);
  vy = next_velocity(k, vy, f_y, inv_m);
  x = x + k.dt * vx;
  y = y + k.dt * vy;
  return finite_lanes(x) & finite_lanes(y) & finite_lanes(vx) & finite_lanes(vy);
}

// update_node on node i of the arrays (the scalar loops). Returns 1 when a new
// value is not finite.
[[gnu::always_inline]] inline int update_node_at(Index i, CentralDifferenceCoefficients k, Real f_x, Real f_y,
                                                 const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y) {
  Real u = vx[i], w = vy[i], p = x[i], q = y[i];
  const int ok = update_node(k, f_x, f_y, inv_mass[i], u, w, p, q);
  vx[i] = u;
  vy[i] = w;
  x[i] = p;
  y[i] = q;
  return !ok;
}

}  // namespace

GRANFEM_KERNEL_CLONES
int central_difference_update(Index begin, Index end, const CentralDifferenceCoefficients& coef, const NodeArrays a) {
  const CentralDifferenceCoefficients k = coef;  // a local: hoisted out of the loop
  int bad = 0;
  for (Index i = begin; i < end; ++i) bad |= update_node_at(i, k, a.fx[i], a.fy[i], a.inv_mass, a.vx, a.vy, a.x, a.y);
  return bad;
}

namespace {

// The fused pass over [begin, end) with the padded map (fixed trip count:
// vectorisable with gathers, no data-dependent branch).
// Always inlined, so that each target clone of gather_and_update compiles it
// for its own ISA (an out-of-line template would be the baseline SSE2 copy).
// The arrays come in a NodeArrays by value (__restrict fields): a loop reading
// them through a lambda's captures lost the __restrict guarantees and with
// them the vectorisation (a skipping step of the paper cell went 2.96 -> 3.50
// us, perf). update_node_at takes plain pointers: given __restrict parameters
// of its own or the NodeArrays, GCC 12 vectorises fewer of the clones' loops
// (-fopt-info-vec).
template <bool Accumulate, int W>
[[gnu::always_inline]] inline int gather_and_update_padded(Index begin, Index end, const Index* __restrict pad,
                                                           std::size_t nn, const Real* __restrict cf,
                                                           const CentralDifferenceCoefficients k, const NodeArrays a) {
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
#pragma GCC unroll 8
    for (int c = 0; c < W; ++c) {
      const Index s = pad[c * nn + i];
      sx += cf[2 * s];
      sy += cf[2 * s + 1];
    }
    const Real f_x = Accumulate ? a.fx[i] + sx : sx;
    const Real f_y = Accumulate ? a.fy[i] + sy : sy;
    a.fx[i] = f_x;
    a.fy[i] = f_y;
    bad |= update_node_at(i, k, f_x, f_y, a.inv_mass, a.vx, a.vy, a.x, a.y);
  }
  return bad;
}

// The coordinate mirror around a scalar node pass over [begin, end) (the
// portable and CSR loops, and the AVX-512 loop's tail): update() runs the
// pass; with xy, the pairs found there are first compared with x, y (when
// check; 2 is added to the result if any differs) and the new x, y stored
// there after.
// Always inlined, with the update lambdas, so that each target clone compiles
// the pass for its own ISA.
template <class Update>
[[gnu::always_inline]] inline int with_mirror(Index begin, Index end, const Real* x, const Real* y, Real* xy,
                                              bool check, Update update) {
  int stale = 0;
  if (xy && check)
    for (Index i = begin; i < end && !stale; ++i)
      if (std::memcmp(&xy[2 * static_cast<std::size_t>(i)], &x[i], sizeof(Real)) != 0 ||
          std::memcmp(&xy[2 * static_cast<std::size_t>(i) + 1], &y[i], sizeof(Real)) != 0)
        stale = 2;
  const int bad = update();
  if (xy)
    for (Index i = begin; i < end; ++i) {
      xy[2 * static_cast<std::size_t>(i)] = x[i];
      xy[2 * static_cast<std::size_t>(i) + 1] = y[i];
    }
  return bad | stale;
}

#if GRANFEM_HAVE_AVX512_LOOPS
// gather_and_update_padded for 8 nodes per iteration in AVX-512: the W (4 or
// 8) corner pairs of 8 nodes are 2 x W 16-byte loads split into the fx and fy
// lanes by one permute each (simd::load_pairs8). Every lane does the portable
// loop's operations in its order (0 + c_0 + ... + c_{W-1}, then update_node; with
// -ffp-contract=off nothing is fused), so the bits agree. With Mirror, the new
// positions are also stored as (x, y) pairs in a.xy, and with check_xy the
// pairs found there first must have the bits of x, y (bit 2 of the result if
// not). The tail (< 8 nodes) runs the portable loop.
template <bool Accumulate, bool Mirror, int W>
GRANFEM_AVX512 int gather_and_update_padded_x8(Index begin, Index end, const Index* __restrict pad, std::size_t nn,
                                               const Real* __restrict cf, const CentralDifferenceCoefficients k,
                                               const NodeArrays a, bool check_xy) {
  using simd::load8;
  using simd::Real8;
  using simd::store8;
  __mmask8 finite = 0xFF;
  bool mirror_ok = true;
  Index i = begin;
  for (; i + 8 <= end; i += 8) {
    Real8 sx = simd::broadcast(0.0), sy = sx;
    for (int c = 0; c < W; ++c) {
      Real8 cx, cy;
      simd::load_pairs8(cf, pad + c * nn + i, cx, cy);
      sx = sx + cx;
      sy = sy + cy;
    }
    const Real8 f_x = Accumulate ? load8(a.fx + i) + sx : sx;
    const Real8 f_y = Accumulate ? load8(a.fy + i) + sy : sy;
    store8(a.fx + i, f_x);
    store8(a.fy + i, f_y);
    const Real8 x0 = load8(a.x + i), y0 = load8(a.y + i);
    Real8 u = load8(a.vx + i), w = load8(a.vy + i), p = x0, q = y0;
    finite &= update_node(k, f_x, f_y, load8(a.inv_mass + i), u, w, p, q);
    store8(a.vx + i, u);
    store8(a.vy + i, w);
    store8(a.x + i, p);
    store8(a.y + i, q);
    if constexpr (Mirror) {
      if (check_xy) mirror_ok &= simd::same_pairs8(a.xy + 2 * static_cast<std::size_t>(i), x0, y0);
      simd::store_pairs8(a.xy + 2 * static_cast<std::size_t>(i), p, q);
    }
  }
  const int bad = (finite != 0xFF) | (mirror_ok ? 0 : 2);
  return bad | with_mirror(
                   i, end, a.x, a.y, Mirror ? a.xy : nullptr, check_xy, [&]() __attribute__((always_inline)) {
                     return gather_and_update_padded<Accumulate, W>(i, end, pad, nn, cf, k, a);
                   });
}
#endif

// The fused pass with the CSR map (nodes of more than kWidePaddedWidth corners).
GRANFEM_KERNEL_CLONES
int gather_and_update_csr(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                          const CentralDifferenceCoefficients k, const NodeArrays a) {
  const Index* __restrict off = map.offset.data();
  const Index* __restrict cor = map.corner.data();
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    for (Index c = off[i]; c < off[i + 1]; ++c) {
      sx += cf[2 * cor[c]];
      sy += cf[2 * cor[c] + 1];
    }
    const Real f_x = accumulate ? a.fx[i] + sx : sx;
    const Real f_y = accumulate ? a.fy[i] + sy : sy;
    a.fx[i] = f_x;
    a.fy[i] = f_y;
    bad |= update_node_at(i, k, f_x, f_y, a.inv_mass, a.vx, a.vy, a.x, a.y);
  }
  return bad;
}

}  // namespace

int gather_and_update_padded_avx512(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                                    const CentralDifferenceCoefficients& k, const NodeArrays a, bool check_xy) {
#if GRANFEM_HAVE_AVX512_LOOPS
  if (cpu_has_avx512_loops() && !map.padded.empty()) {
    const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
    const Index* pad = map.padded.data();
    if (map.padded_width == NodeCornerMap::kWidePaddedWidth) {
      constexpr int W = NodeCornerMap::kWidePaddedWidth;
      if (a.xy)
        return accumulate ? gather_and_update_padded_x8<true, true, W>(begin, end, pad, nn, cf, k, a, check_xy)
                          : gather_and_update_padded_x8<false, true, W>(begin, end, pad, nn, cf, k, a, check_xy);
      return accumulate ? gather_and_update_padded_x8<true, false, W>(begin, end, pad, nn, cf, k, a, false)
                        : gather_and_update_padded_x8<false, false, W>(begin, end, pad, nn, cf, k, a, false);
    }
    constexpr int W = NodeCornerMap::kPaddedWidth;
    if (a.xy)
      return accumulate ? gather_and_update_padded_x8<true, true, W>(begin, end, pad, nn, cf, k, a, check_xy)
                        : gather_and_update_padded_x8<false, true, W>(begin, end, pad, nn, cf, k, a, check_xy);
    return accumulate ? gather_and_update_padded_x8<true, false, W>(begin, end, pad, nn, cf, k, a, false)
                      : gather_and_update_padded_x8<false, false, W>(begin, end, pad, nn, cf, k, a, false);
  }
#else
  (void)begin, (void)end, (void)map, (void)cf, (void)accumulate, (void)k, (void)a, (void)check_xy;
#endif
  return -1;
}

GRANFEM_KERNEL_CLONES
int gather_and_update_padded_portable(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                                      const CentralDifferenceCoefficients& k, const NodeArrays a, bool check_xy) {
  const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
  const Index* pad = map.padded.data();
  return with_mirror(
      begin, end, a.x, a.y, a.xy, check_xy, [&]() __attribute__((always_inline)) {
        constexpr int W4 = NodeCornerMap::kPaddedWidth, W8 = NodeCornerMap::kWidePaddedWidth;
        if (map.padded_width == W8)
          return accumulate ? gather_and_update_padded<true, W8>(begin, end, pad, nn, cf, k, a)
                            : gather_and_update_padded<false, W8>(begin, end, pad, nn, cf, k, a);
        return accumulate ? gather_and_update_padded<true, W4>(begin, end, pad, nn, cf, k, a)
                          : gather_and_update_padded<false, W4>(begin, end, pad, nn, cf, k, a);
      });
}

int gather_and_update(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                      const CentralDifferenceCoefficients& k, const NodeArrays a, bool check_xy) {
  if (!map.padded.empty()) {
    if (cpu_has_avx512_loops()) return gather_and_update_padded_avx512(begin, end, map, cf, accumulate, k, a, check_xy);
    return gather_and_update_padded_portable(begin, end, map, cf, accumulate, k, a, check_xy);
  }
  return with_mirror(
      begin, end, a.x, a.y, a.xy, check_xy, [&]() __attribute__((always_inline)) {
        return gather_and_update_csr(begin, end, map, cf, accumulate, k, a);
      });
}

int central_difference_update_damped(Index begin, Index end, const CentralDifferenceCoefficients& coef,
                                     const NodeArrays a, Real* mvv) {
  const CentralDifferenceCoefficients k = coef;
  int bad = 0;
  Real sum = 0;
  for (Index i = begin; i < end; ++i) {
    const Real vx0 = a.vx[i], vy0 = a.vy[i];
    bad |= update_node_at(i, k, a.fx[i], a.fy[i], a.inv_mass, a.vx, a.vy, a.x, a.y);
    const Real bx = 0.5 * (vx0 + a.vx[i]), by = 0.5 * (vy0 + a.vy[i]);
    sum += a.mass[i] * (bx * bx + by * by);
  }
  *mvv += sum;
  return bad;
}

}  // namespace granfem
