// Node loops of the explicit step (see central_difference.hpp).
#include "solver/time/central_difference.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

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

void gather_corner_forces(Index begin, Index end, const NodeCornerMap& map, const Real* cfx,
                          const Real* cfy, bool accumulate, Real* fx, Real* fy) {
  const CornerSum cs = corner_sum_of(map);
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    if (cs.pad) {
#pragma GCC unroll 4
      for (int k = 0; k < NodeCornerMap::kPaddedWidth; ++k) {
        const Index c = cs.pad[k * cs.nn + i];
        sx += cfx[c];
        sy += cfy[c];
      }
    } else {
      for (Index k = cs.off[i]; k < cs.off[i + 1]; ++k) {
        sx += cfx[cs.cor[k]];
        sy += cfy[cs.cor[k]];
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
                             const Real* __restrict cfx, const Real* __restrict cfy,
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
      sx += cfx[s];
      sy += cfy[s];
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

}  // namespace

GRANFEM_KERNEL_CLONES
int gather_and_update(Index begin, Index end, const NodeCornerMap& map, const Real* cfx,
                      const Real* cfy, bool accumulate, const CentralDifferenceCoefficients& k,
                      Real* __restrict fx, Real* __restrict fy, const Real* __restrict inv_mass,
                      Real* __restrict vx, Real* __restrict vy, Real* __restrict x,
                      Real* __restrict y) {
  if (!map.padded.empty()) {
    const std::size_t nn = static_cast<std::size_t>(map.n_nodes());
    return accumulate ? gather_and_update_padded<true>(begin, end, map.padded.data(), nn, cfx, cfy,
                                                       k, fx, fy, inv_mass, vx, vy, x, y)
                      : gather_and_update_padded<false>(begin, end, map.padded.data(), nn, cfx,
                                                        cfy, k, fx, fy, inv_mass, vx, vy, x, y);
  }
  const Index* __restrict off = map.offset.data();
  const Index* __restrict cor = map.corner.data();
  const Real dt = k.dt, c_old = k.c_old, c_force = k.c_force;
  int bad = 0;
  for (Index i = begin; i < end; ++i) {
    Real sx = 0, sy = 0;
    for (Index c = off[i]; c < off[i + 1]; ++c) {
      sx += cfx[cor[c]];
      sy += cfy[cor[c]];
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
