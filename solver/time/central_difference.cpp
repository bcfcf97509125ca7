// Node loops of the explicit step (see central_difference.hpp).
#include "solver/time/central_difference.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

#include "solver/elements/kernel_clones.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define GRANFEM_HAVE_AVX512_LOOPS 1
#else
#define GRANFEM_HAVE_AVX512_LOOPS 0
#endif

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

#if GRANFEM_HAVE_AVX512_LOOPS
// gather_and_update_padded for 8 nodes per iteration, written with AVX-512
// intrinsics: the 4 corner pairs of 8 nodes are 2 x 4 16-byte loads assembled
// into two registers and split into the fx and fy lanes by one permute each.
// Every lane does the portable loop's operations in its order (0 + c_0 + c_1 +
// c_2 + c_3, then the update; mul and add never fused: -ffp-contract=off does
// not apply to intrinsics, but no FMA intrinsic is used), so the bits agree.
// The tail (< 8 nodes) runs the portable loop.
#define GRANFEM_AVX512 __attribute__((target("avx512f,avx512dq")))

// The pairs of corner slots s[0..3] in one register: fx0 fy0 fx1 fy1 ...
GRANFEM_AVX512 inline __m512d corner_pairs4(const Real* cf, const Index* s) {
  __m512d v = _mm512_castpd128_pd512(_mm_loadu_pd(cf + 2 * static_cast<std::size_t>(s[0])));
  v = _mm512_insertf64x2(v, _mm_loadu_pd(cf + 2 * static_cast<std::size_t>(s[1])), 1);
  v = _mm512_insertf64x2(v, _mm_loadu_pd(cf + 2 * static_cast<std::size_t>(s[2])), 2);
  return _mm512_insertf64x2(v, _mm_loadu_pd(cf + 2 * static_cast<std::size_t>(s[3])), 3);
}

// Lanes where |v| < inf: false for +-inf and NaN (ordered, non-signalling compare).
GRANFEM_AVX512 inline __mmask8 finite_lanes(__m512d v, __m512d inf) {
  return _mm512_cmp_pd_mask(_mm512_abs_pd(v), inf, _CMP_LT_OQ);
}

template <bool Accumulate>
GRANFEM_AVX512 int gather_and_update_padded_x8(
    Index begin, Index end, const Index* __restrict pad, std::size_t nn, const Real* __restrict cf,
    const CentralDifferenceCoefficients& k, Real* __restrict fx, Real* __restrict fy,
    const Real* __restrict inv_mass, Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
    Real* __restrict y) {
  const __m512d dt = _mm512_set1_pd(k.dt), c_old = _mm512_set1_pd(k.c_old),
                c_force = _mm512_set1_pd(k.c_force), inf = _mm512_set1_pd(std::numeric_limits<Real>::infinity());
  const __m512i even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i odd = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
  __mmask8 ok = 0xFF;
  Index i = begin;
  for (; i + 8 <= end; i += 8) {
    __m512d sx = _mm512_setzero_pd(), sy = _mm512_setzero_pd();
    for (int c = 0; c < NodeCornerMap::kPaddedWidth; ++c) {
      const Index* s = pad + c * nn + i;
      const __m512d lo = corner_pairs4(cf, s), hi = corner_pairs4(cf, s + 4);
      sx = _mm512_add_pd(sx, _mm512_permutex2var_pd(lo, even, hi));
      sy = _mm512_add_pd(sy, _mm512_permutex2var_pd(lo, odd, hi));
    }
    const __m512d f_x = Accumulate ? _mm512_add_pd(_mm512_loadu_pd(fx + i), sx) : sx;
    const __m512d f_y = Accumulate ? _mm512_add_pd(_mm512_loadu_pd(fy + i), sy) : sy;
    _mm512_storeu_pd(fx + i, f_x);
    _mm512_storeu_pd(fy + i, f_y);
    const __m512d im = _mm512_loadu_pd(inv_mass + i);
    const __m512d vxn = _mm512_add_pd(_mm512_mul_pd(c_old, _mm512_loadu_pd(vx + i)),
                                      _mm512_mul_pd(_mm512_mul_pd(c_force, f_x), im));
    const __m512d vyn = _mm512_add_pd(_mm512_mul_pd(c_old, _mm512_loadu_pd(vy + i)),
                                      _mm512_mul_pd(_mm512_mul_pd(c_force, f_y), im));
    const __m512d xn = _mm512_add_pd(_mm512_loadu_pd(x + i), _mm512_mul_pd(dt, vxn));
    const __m512d yn = _mm512_add_pd(_mm512_loadu_pd(y + i), _mm512_mul_pd(dt, vyn));
    ok &= finite_lanes(xn, inf) & finite_lanes(yn, inf) & finite_lanes(vxn, inf) & finite_lanes(vyn, inf);
    _mm512_storeu_pd(vx + i, vxn);
    _mm512_storeu_pd(vy + i, vyn);
    _mm512_storeu_pd(x + i, xn);
    _mm512_storeu_pd(y + i, yn);
  }
  return (ok != 0xFF) | gather_and_update_padded<Accumulate>(i, end, pad, nn, cf, k, fx, fy,
                                                             inv_mass, vx, vy, x, y);
}

bool cpu_has_avx512_loops() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return has;
}
#endif

}  // namespace

int gather_and_update_padded_avx512(Index begin, Index end, const NodeCornerMap& map,
                                    const Real* cf, bool accumulate,
                                    const CentralDifferenceCoefficients& k, Real* fx, Real* fy,
                                    const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y) {
#if GRANFEM_HAVE_AVX512_LOOPS
  if (cpu_has_avx512_loops() && !map.padded.empty()) {
    const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
    return accumulate ? gather_and_update_padded_x8<true>(begin, end, map.padded.data(), nn, cf, k,
                                                          fx, fy, inv_mass, vx, vy, x, y)
                      : gather_and_update_padded_x8<false>(begin, end, map.padded.data(), nn, cf,
                                                           k, fx, fy, inv_mass, vx, vy, x, y);
  }
#else
  (void)begin, (void)end, (void)map, (void)cf, (void)accumulate, (void)k, (void)fx, (void)fy;
  (void)inv_mass, (void)vx, (void)vy, (void)x, (void)y;
#endif
  return -1;
}

GRANFEM_KERNEL_CLONES
int gather_and_update_padded_portable(Index begin, Index end, const NodeCornerMap& map,
                                      const Real* cf, bool accumulate,
                                      const CentralDifferenceCoefficients& k, Real* fx, Real* fy,
                                      const Real* inv_mass, Real* vx, Real* vy, Real* x, Real* y) {
  const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
  return accumulate ? gather_and_update_padded<true>(begin, end, map.padded.data(), nn, cf, k, fx,
                                                     fy, inv_mass, vx, vy, x, y)
                    : gather_and_update_padded<false>(begin, end, map.padded.data(), nn, cf, k,
                                                      fx, fy, inv_mass, vx, vy, x, y);
}

namespace {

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

int gather_and_update(Index begin, Index end, const NodeCornerMap& map, const Real* cf,
                      bool accumulate, const CentralDifferenceCoefficients& k,
                      Real* __restrict fx, Real* __restrict fy, const Real* __restrict inv_mass,
                      Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
                      Real* __restrict y) {
  if (!map.padded.empty()) {
#if GRANFEM_HAVE_AVX512_LOOPS
    if (cpu_has_avx512_loops())
      return gather_and_update_padded_avx512(begin, end, map, cf, accumulate, k, fx, fy, inv_mass,
                                             vx, vy, x, y);
#endif
    return gather_and_update_padded_portable(begin, end, map, cf, accumulate, k, fx, fy, inv_mass,
                                             vx, vy, x, y);
  }
  return gather_and_update_csr(begin, end, map, cf, accumulate, k, fx, fy, inv_mass, vx, vy, x, y);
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
