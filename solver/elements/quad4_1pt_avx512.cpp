// quad4_1pt internal forces eight elements at a time with AVX-512, reading the
// node coordinates as (x, y) pairs (the solver's coordinate mirror, written by
// the fused node pass). The compiler's own vector loop over the separate x and
// y arrays emulates each gather with 8 scalar loads and inserts per register
// and spills most of its registers; here each corner's 8 coordinate pairs are
// 8 16-byte loads and two permutes (the element phase went from
// about 6.2 to 5.0 ns per element at 1e5 elements, 1 thread, in a standalone
// comparison on the same data).
//
// The arithmetic is quad4_1pt_core (corotational_kernel.hpp) instantiated on
// simd::Real8, so it is the portable kernel's formula with its operations in
// its order: the same bits (test Quad4OnePoint.Avx512KernelHasThePortableBits).
#include "solver/core/simd_avx512.hpp"
#include "solver/elements/element_kernels.hpp"

namespace granfem {

#if GRANFEM_HAVE_AVX512_LOOPS
namespace {

GRANFEM_AVX512 int quad4_1pt_pairs_x8(const corotational::KernelView v, const Real* __restrict xy, Index begin,
                                      Index end, Real* __restrict cf) {
  using simd::load8;
  using simd::Real8;
  const Index n = v.n;
  unsigned bad = 0;
  Index e = begin;
  for (; e + 8 <= end; e += 8) {
    Real8 x[4], y[4];
    for (int a = 0; a < 4; ++a) simd::load_pairs8(xy, v.conn + a * n + e, x[a], y[a]);
    Real8 fx[4], fy[4], det, unused_int, unused_hg;
    corotational::quad4_1pt_core<Real8, false>(x, y, load8(v.gx + e), load8(v.gx + n + e), load8(v.gy + e),
                                               load8(v.gy + n + e), load8(v.wt + e), load8(v.gamma + e),
                                               load8(v.gamma + n + e), load8(v.k_hg + e), v.lambda, v.two_mu, fx, fy,
                                               det, unused_int, unused_hg);
    bad |= simd::positive_lanes(det) != 0xFF;  // inverted, degenerate or NaN
    for (int a = 0; a < 4; ++a) simd::store_pairs8(cf + 2 * static_cast<std::size_t>(a * n + e), fx[a], fy[a]);
  }
  for (; e < end; ++e) {  // the tail, one element at a time: the portable kernel on the pairs
    Real unused_int = 0, unused_hg = 0;
    bad |= corotational::quad4_1pt_forces_one<false, 2>(v, xy, xy + 1, e, cf, unused_int, unused_hg);
  }
  return static_cast<int>(bad != 0);
}

// As quad4_1pt_pairs_x8 with bulk viscosity: the velocities gathered from
// b.vx, b.vy, W_{n-1} and W_n at [a * n + e], and the power of each element
// added to *power one lane after the other (element order, the portable
// loop's sum).
GRANFEM_AVX512 int quad4_1pt_pairs_bulk_x8(const corotational::KernelView v, const Real* __restrict xy, Index begin,
                                           Index end, Real* __restrict cf, const corotational::BulkKernelView& b,
                                           Real* power) {
  using simd::load8;
  using simd::Real8;
  const Index n = v.n;
  unsigned bad = 0;
  Real pw = 0;
  Index e = begin;
  for (; e + 8 <= end; e += 8) {
    Real8 x[4], y[4];
    corotational::BulkPoint<Real8> bp;
    for (int a = 0; a < 4; ++a) {
      simd::load_pairs8(xy, v.conn + a * n + e, x[a], y[a]);
      bp.vx[a] = simd::gather8(b.vx, v.conn + a * n + e);
      bp.vy[a] = simd::gather8(b.vy, v.conn + a * n + e);
      bp.prev[a] = load8(b.prev + a * n + e);
    }
    bp.area0 = load8(b.area0 + e);
    bp.rho_q1sq = b.rho_q1sq;
    bp.rho_q2c = b.rho_q2c;
    Real8 fx[4], fy[4], det, unused_int, unused_hg;
    corotational::quad4_1pt_core<Real8, false, true>(x, y, load8(v.gx + e), load8(v.gx + n + e), load8(v.gy + e),
                                                     load8(v.gy + n + e), load8(v.wt + e), load8(v.gamma + e),
                                                     load8(v.gamma + n + e), load8(v.k_hg + e), v.lambda, v.two_mu, fx,
                                                     fy, det, unused_int, unused_hg, &bp);
    bad |= simd::positive_lanes(det) != 0xFF;  // inverted, degenerate or NaN
    for (int a = 0; a < 4; ++a) {
      simd::store_pairs8(cf + 2 * static_cast<std::size_t>(a * n + e), fx[a], fy[a]);
      simd::store8(b.cur + a * n + e, bp.cur[a]);
    }
    alignas(64) double lanes[8];
    simd::store8(lanes, bp.power);
    for (int i = 0; i < 8; ++i) pw += lanes[i];
  }
  for (; e < end; ++e) {  // the tail, one element at a time: the portable kernel on the pairs
    Real unused_int = 0, unused_hg = 0;
    bad |= corotational::quad4_1pt_forces_one<false, 2, true>(v, xy, xy + 1, e, cf, unused_int, unused_hg, &b, &pw);
  }
  *power += pw;
  return static_cast<int>(bad != 0);
}

}  // namespace
#endif

int quad4_1pt_forces_from_pairs(const ElementReference& r, const Real* xy, Index begin, Index end, Real* cf,
                                const corotational::BulkKernelView* bulk, Real* bulk_power) {
#if GRANFEM_HAVE_AVX512_LOOPS
  if (r.kind == ElementKind::quad4_1pt && cpu_has_avx512_loops())
    return bulk ? quad4_1pt_pairs_bulk_x8(corotational::view_of(r), xy, begin, end, cf, *bulk, bulk_power)
                : quad4_1pt_pairs_x8(corotational::view_of(r), xy, begin, end, cf);
#else
  (void)r, (void)xy, (void)begin, (void)end, (void)cf, (void)bulk, (void)bulk_power;
#endif
  return -1;
}

}  // namespace granfem
