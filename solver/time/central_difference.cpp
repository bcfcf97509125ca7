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
};

CornerSum corner_sum_of(const NodeCornerMap& map) {
  return {map.offset.data(), map.corner.data(), map.padded.empty() ? nullptr : map.padded.data(),
          static_cast<std::size_t>(map.n_nodes())};
}

}  // namespace

void gather_corner_forces(Index begin, Index end, const NodeCornerMap& map, const Real* cf,
                          bool accumulate, Real* fx, Real* fy) {
  const CornerSum cs = corner_sum_of(map);
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    if (cs.pad) {
#pragma GCC unroll 4
      for (int k = 0; k < NodeCornerMap::kPaddedWidth; ++k) {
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

GRANFEM_KERNEL_CLONES
int central_difference_update(Index begin, Index end, const CentralDifferenceCoefficients& k,
                              const Real* __restrict fx, const Real* __restrict fy,
                              const Real* __restrict inv_mass, Real* __restrict vx,
                              Real* __restrict vy, Real* __restrict x, Real* __restrict y) {
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  constexpr Real inf = std::numeric_limits<Real>::infinity();
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    const Real vxn = c_old * vx[i] + c_force * fx[i] * inv_mass[i];
    const Real vyn = c_old * vy[i] + c_force * fy[i] * inv_mass[i];
    const Real xn = x[i] + dt * vxn, yn = y[i] + dt * vyn;
    // |value| < inf is false for +-inf and NaN; a comparison vectorises, isfinite may not.
    bad |= !(std::fabs(xn) < inf) | !(std::fabs(yn) < inf) | !(std::fabs(vxn) < inf) |
           !(std::fabs(vyn) < inf);
    vx[i] = vxn; vy[i] = vyn;
    x[i] = xn; y[i] = yn;
  }
  return bad;
}

namespace {

// The fused pass over [begin, end) with the padded map (fixed trip count:
// vectorisable with gathers, no data-dependent branch).
// Always inlined, so that each target clone of gather_and_update compiles it
// for its own ISA (an out-of-line template would be the baseline SSE2 copy).
// The update lines repeat the CSR loop's below on purpose: one loop taking
// the corner sum as a lambda lost the __restrict guarantees and with them the
// vectorisation (a skipping step of the paper cell went 2.96 -> 3.50 us, perf).
template <bool Accumulate>
[[gnu::always_inline]] inline int gather_and_update_padded(Index begin, Index end, const Index* __restrict pad, std::size_t nn,
                             const Real* __restrict cf,
                             const CentralDifferenceCoefficients& k, Real* __restrict fx,
                             Real* __restrict fy, const Real* __restrict inv_mass,
                             Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
                             Real* __restrict y) {
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  constexpr Real inf = std::numeric_limits<Real>::infinity();
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
#pragma GCC unroll 4
    for (int c = 0; c < NodeCornerMap::kPaddedWidth; ++c) {
      const Index s = pad[c * nn + i];
      sx += cf[2 * s];
      sy += cf[2 * s + 1];
    }
    const Real f_x = Accumulate ? fx[i] + sx : sx;
    const Real f_y = Accumulate ? fy[i] + sy : sy;
    fx[i] = f_x;
    fy[i] = f_y;
    const Real vxn = c_old * vx[i] + c_force * f_x * inv_mass[i];
    const Real vyn = c_old * vy[i] + c_force * f_y * inv_mass[i];
    const Real xn = x[i] + dt * vxn, yn = y[i] + dt * vyn;
    bad |= !(std::fabs(xn) < inf) | !(std::fabs(yn) < inf) | !(std::fabs(vxn) < inf) |
           !(std::fabs(vyn) < inf);
    vx[i] = vxn; vy[i] = vyn;
    x[i] = xn; y[i] = yn;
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
[[gnu::always_inline]] inline int with_mirror(Index begin, Index end, const Real* x, const Real* y, Real* xy, bool check,
                Update update) {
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
// gather_and_update_padded for 8 nodes per iteration in AVX-512: the 4 corner
// pairs of 8 nodes are 2 x 4 16-byte loads split into the fx and fy lanes by
// one permute each (simd::load_pairs8). Every lane does the portable loop's
// operations in its order (0 + c_0 + c_1 + c_2 + c_3, then the update; with
// -ffp-contract=off nothing is fused), so the bits agree. With Mirror, the new
// positions are also stored as (x, y) pairs in xy, and with check_xy the pairs
// found there first must have the bits of x, y (bit 2 of the result if not).
// The tail (< 8 nodes) runs the portable loop.
template <bool Accumulate, bool Mirror>
GRANFEM_AVX512 int gather_and_update_padded_x8(
    Index begin, Index end, const Index* __restrict pad, std::size_t nn, const Real* __restrict cf,
    const CentralDifferenceCoefficients& k, Real* __restrict fx, Real* __restrict fy,
    const Real* __restrict inv_mass, Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
    Real* __restrict y, Real* __restrict xy, bool check_xy) {
  using simd::Real8;
  using simd::load8;
  using simd::store8;
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  __mmask8 finite = 0xFF;
  bool mirror_ok = true;
  Index i = begin;
  for (; i + 8 <= end; i += 8) {
    Real8 sx = simd::broadcast(0.0), sy = sx;
    for (int c = 0; c < NodeCornerMap::kPaddedWidth; ++c) {
      Real8 cx, cy;
      simd::load_pairs8(cf, pad + c * nn + i, cx, cy);
      sx = sx + cx;
      sy = sy + cy;
    }
    const Real8 f_x = Accumulate ? load8(fx + i) + sx : sx;
    const Real8 f_y = Accumulate ? load8(fy + i) + sy : sy;
    store8(fx + i, f_x);
    store8(fy + i, f_y);
    const Real8 im = load8(inv_mass + i), x0 = load8(x + i), y0 = load8(y + i);
    const Real8 vxn = c_old * load8(vx + i) + c_force * f_x * im;
    const Real8 vyn = c_old * load8(vy + i) + c_force * f_y * im;
    const Real8 xn = x0 + dt * vxn, yn = y0 + dt * vyn;
    finite &= simd::finite_lanes(xn) & simd::finite_lanes(yn) & simd::finite_lanes(vxn) &
              simd::finite_lanes(vyn);
    store8(vx + i, vxn);
    store8(vy + i, vyn);
    store8(x + i, xn);
    store8(y + i, yn);
    if constexpr (Mirror) {
      if (check_xy) mirror_ok &= simd::same_pairs8(xy + 2 * static_cast<std::size_t>(i), x0, y0);
      simd::store_pairs8(xy + 2 * static_cast<std::size_t>(i), xn, yn);
    }
  }
  const int bad = (finite != 0xFF) | (mirror_ok ? 0 : 2);
  return bad | with_mirror(i, end, x, y, Mirror ? xy : nullptr, check_xy, [&]() __attribute__((always_inline)) {
           return gather_and_update_padded<Accumulate>(i, end, pad, nn, cf, k, fx, fy, inv_mass, vx,
                                                       vy, x, y);
         });
}
#endif

// The fused pass with the CSR map (nodes of more than kPaddedWidth corners).
GRANFEM_KERNEL_CLONES
int gather_and_update_csr(Index begin, Index end, const NodeCornerMap& map, const Real* cf,
                          bool accumulate, const CentralDifferenceCoefficients& k,
                          Real* __restrict fx, Real* __restrict fy, const Real* __restrict inv_mass,
                          Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
                          Real* __restrict y) {
  const Index* __restrict off = map.offset.data();
  const Index* __restrict cor = map.corner.data();
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    for (Index c = off[i]; c < off[i + 1]; ++c) {
      sx += cf[2 * cor[c]];
      sy += cf[2 * cor[c] + 1];
    }
    const Real f_x = accumulate ? fx[i] + sx : sx;
    const Real f_y = accumulate ? fy[i] + sy : sy;
    fx[i] = f_x;
    fy[i] = f_y;
    const Real vxn = c_old * vx[i] + c_force * f_x * inv_mass[i];
    const Real vyn = c_old * vy[i] + c_force * f_y * inv_mass[i];
    const Real xn = x[i] + dt * vxn, yn = y[i] + dt * vyn;
    bad |= !std::isfinite(xn) | !std::isfinite(yn) | !std::isfinite(vxn) | !std::isfinite(vyn);
    vx[i] = vxn; vy[i] = vyn;
    x[i] = xn; y[i] = yn;
  }
  return bad;
}

}  // namespace

int gather_and_update_padded_avx512(Index begin, Index end, const NodeCornerMap& map,
                                    const Real* cf, bool accumulate,
                                    const CentralDifferenceCoefficients& k, Real* fx, Real* fy,
                                    const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y,
                                    Real* xy, bool check_xy) {
#if GRANFEM_HAVE_AVX512_LOOPS
  if (cpu_has_avx512_loops() && !map.padded.empty()) {
    const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
    const Index* pad = map.padded.data();
    if (xy)
      return accumulate ? gather_and_update_padded_x8<true, true>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y, xy, check_xy)
                        : gather_and_update_padded_x8<false, true>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y, xy, check_xy);
    return accumulate ? gather_and_update_padded_x8<true, false>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y, nullptr, false)
                      : gather_and_update_padded_x8<false, false>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y, nullptr, false);
  }
#else
  (void)begin, (void)end, (void)map, (void)cf, (void)accumulate, (void)k, (void)fx, (void)fy;
  (void)inv_mass, (void)vx, (void)vy, (void)x, (void)y, (void)xy, (void)check_xy;
#endif
  return -1;
}

GRANFEM_KERNEL_CLONES
int gather_and_update_padded_portable(Index begin, Index end, const NodeCornerMap& map,
                                      const Real* cf, bool accumulate,
                                      const CentralDifferenceCoefficients& k, Real* fx, Real* fy,
                                      const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y,
                                      Real* xy, bool check_xy) {
  const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
  const Index* pad = map.padded.data();
  return with_mirror(begin, end, x, y, xy, check_xy, [&]() __attribute__((always_inline)) {
    return accumulate
               ? gather_and_update_padded<true>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y)
               : gather_and_update_padded<false>(begin, end, pad, nn, cf, k, fx, fy, inv_mass, vx, vy, x, y);
  });
}

int gather_and_update(Index begin, Index end, const NodeCornerMap& map, const Real* cf,
                      bool accumulate, const CentralDifferenceCoefficients& k,
                      Real* __restrict fx, Real* __restrict fy, const Real* __restrict inv_mass,
                      Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
                      Real* __restrict y, Real* xy, bool check_xy) {
  if (!map.padded.empty()) {
    if (cpu_has_avx512_loops())
      return gather_and_update_padded_avx512(begin, end, map, cf, accumulate, k, fx, fy, inv_mass,
                                             vx, vy, x, y, xy, check_xy);
    return gather_and_update_padded_portable(begin, end, map, cf, accumulate, k, fx, fy, inv_mass,
                                             vx, vy, x, y, xy, check_xy);
  }
  return with_mirror(begin, end, x, y, xy, check_xy, [&]() __attribute__((always_inline)) {
    return gather_and_update_csr(begin, end, map, cf, accumulate, k, fx, fy, inv_mass, vx, vy, x, y);
  });
}

int central_difference_update_damped(Index begin, Index end, const CentralDifferenceCoefficients& k,
                                     const Real* fx, const Real* fy, const Real* mass,
                                     const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y,
                                     Real* mvv) {
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  int bad = 0;
  Real sum = 0;
  for (Index i = begin; i < end; ++i) {
    const Real vxn = c_old * vx[i] + c_force * fx[i] * inv_mass[i];
    const Real vyn = c_old * vy[i] + c_force * fy[i] * inv_mass[i];
    const Real bx = 0.5 * (vx[i] + vxn), by = 0.5 * (vy[i] + vyn);
    sum += mass[i] * (bx * bx + by * by);
    const Real xn = x[i] + dt * vxn, yn = y[i] + dt * vyn;
    bad |= !std::isfinite(xn) | !std::isfinite(yn) | !std::isfinite(vxn) | !std::isfinite(vyn);
    vx[i] = vxn; vy[i] = vyn;
    x[i] = xn; y[i] = yn;
  }
  *mvv += sum;
  return bad;
}

}  // namespace granfem
