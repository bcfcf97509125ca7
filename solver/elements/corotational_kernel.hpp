// The total co-rotational element kernel shared by quad4_1pt, quad4_full and
// tri3 (one template, instantiated per kind in its own file, so a block loop has
// no type branch inside it).
//
// At each integration point, from the reference gradients:
//   F = sum_a x_a (x) grad_X N_a
//   R(theta), theta = atan2(F21 - F12, F11 + F22)   (2D polar decomposition;
//       cos/sin from one sqrt, no atan2)
//   U = R^T F (symmetric by the choice of theta),  eps = U - I  (Biot strain)
//   S = lambda tr(eps) I + 2 mu eps,  P = R S  (first Piola stress)
//   f_a = -w t P grad_X N_a
// A rigid rotation gives U = I exactly, so zero strain (objectivity). For an
// isotropic material S commutes with U, hence P = dW/dF exactly for the strain
// energy W = 1/2 eps:S w t: the internal forces are conservative and the
// ledger's internal energy is exactly the potential of the forces.
//
// quad4_1pt adds the Flanagan-Belytschko (1981) stiffness hourglass force on
// H = sum_a gamma_a x_a. Since gamma.X = 0, R^T H is the co-rotated hourglass
// displacement gamma.(R^T x - X), and |R^T H| = |H|, so the energy
// 1/2 k |H|^2 and the force f_a = -k H gamma_a are objective and exact.
#pragma once
#include <cmath>
#include <cstddef>

#include "solver/core/types.hpp"
#include "solver/elements/bulk_viscosity.hpp"
#include "solver/elements/element_reference.hpp"

namespace granfem::corotational {

// Co-rotated Biot strain from F at one point. [out] rotation (c, s) and strain
// components (e12 is the tensor shear, half the engineering one). V is double,
// or simd::Real8 for eight elements at once (the same operations lane by lane).
template <class V>
[[gnu::always_inline]] inline void polar_strain(V f11, V f12, V f21, V f22, V& c, V& s, V& e11, V& e22, V& e12) {
  using std::sqrt;
  const V p = f11 + f22, q = f21 - f12;
  const V inv_r = 1.0 / sqrt(p * p + q * q);  // r = 0 only if det F <= 0 (caught)
  c = p * inv_r;
  s = q * inv_r;
  e11 = c * f11 + s * f21 - 1.0;
  e22 = c * f22 - s * f12 - 1.0;
  // U12 = c F12 + s F22 = -s F11 + c F21 analytically; the mean is symmetric to round-off.
  e12 = 0.5 * (c * (f12 + f21) + s * (f22 - f11));
}

// -w P = -w R S at one integration point from F: the co-rotated Biot strain
// (polar_strain), the linear elastic S = lambda tr(eps) I + 2 mu eps, rotated
// back. [in] w: weight times thickness [m^2 m]; [in,out] w_int: the strain
// energy 1/2 w eps:S added when Energy [J]. V as in polar_strain.
template <class V, bool Energy>
[[gnu::always_inline]] inline void weighted_piola(V f11, V f12, V f21, V f22, Real lambda, Real two_mu, V w, V& w_int,
                                                  V& p11, V& p12, V& p21, V& p22) {
  V c, s, e11, e22, e12;
  polar_strain(f11, f12, f21, f22, c, s, e11, e22, e12);
  const V tr = e11 + e22;
  const V s11 = lambda * tr + two_mu * e11;
  const V s22 = lambda * tr + two_mu * e22;
  const V s12 = two_mu * e12;
  if constexpr (Energy) w_int = w_int + 0.5 * w * (s11 * e11 + s22 * e22 + 2.0 * s12 * e12);
  p11 = -w * (c * s11 - s * s12);
  p12 = -w * (c * s12 - s * s22);
  p21 = -w * (s * s11 + c * s12);
  p22 = -w * (s * s12 + c * s22);
}

struct Energies {
  Real internal = 0;   // [J] (per the model's thickness)
  Real hourglass = 0;  // [J]
};

// Internal forces of one element e into the corner arrays (the loop body).
// [in] r: reference data; x, y: current node coordinates [m].
// [out] cf: corner forces as (fx, fy) pairs, slot s = a * r.n + e at
// cf[2 s], cf[2 s + 1] [N]; w_int, w_hg: energies
// added when Energy [J]. Returns 1 when det F <= 0 (or non-finite) at a point.
// The reference arrays as plain pointers, loaded once before the element loop
// (read through `const ElementReference&` inside the loop, the vectors' data
// pointers would be reloaded every iteration, since the corner stores could
// alias them, and the loop would not vectorise).
struct KernelView {
  Index n;
  const Index* conn;
  const Real *gx, *gy, *wt, *gamma, *k_hg;
  Real lambda, two_mu;
};

inline KernelView view_of(const ElementReference& r) {
  return {r.n, r.conn.data(), r.gx.data(), r.gy.data(), r.wt.data(), r.gamma.data(), r.k_hg.data(), r.lambda, 2 * r.mu};
}

// Bulk viscosity at integration point p of element e of a generic kernel:
// F_dot from the corner velocities ua, va, W_{n-1} read and W_n written at
// [(p * 4 + k) * n + e], p11..p22 (-w P) updated. Returns the point's
// (W_n + W_{n-1}) : F_dot [W] (bulk_viscosity_point).
template <int NPE>
[[gnu::always_inline]] inline Real bulk_at_point(const KernelView& v, const BulkKernelView& b, Index e, int p,
                                                 const Real (&ua)[NPE], const Real (&va)[NPE], Real f11, Real f12,
                                                 Real f21, Real f22, Real det, Real& p11, Real& p12, Real& p21,
                                                 Real& p22) {
  const Index n = v.n;
  Real d11 = 0, d12 = 0, d21 = 0, d22 = 0;
#pragma GCC unroll 4
  for (int a = 0; a < NPE; ++a) {
    const Real gxa = v.gx[(p * NPE + a) * n + e], gya = v.gy[(p * NPE + a) * n + e];
    d11 += ua[a] * gxa;
    d12 += ua[a] * gya;
    d21 += va[a] * gxa;
    d22 += va[a] * gya;
  }
  Real prev[4], cur[4];
  for (int k = 0; k < 4; ++k) prev[k] = b.prev[(p * 4 + k) * n + e];
  const Real pw = bulk_viscosity_point<Real>(f11, f12, f21, f22, d11, d12, d21, d22, det, b.area0[e], v.wt[p * n + e],
                                             b.rho_q1sq, b.rho_q2c, prev, cur, p11, p12, p21, p22);
  for (int k = 0; k < 4; ++k) b.cur[(p * 4 + k) * n + e] = cur[k];
  return pw;
}

// Bulk: bulk viscosity (bulk_viscosity.hpp) from b's velocities, with its
// W_n into b.cur and its (W_n + W_{n-1}) : F_dot added to power [W].
template <int NPE, int NPT, bool Hourglass, bool Energy, bool Bulk = false>
[[gnu::always_inline]] inline int element_forces_one(const KernelView v, const Real* __restrict x,
                                                     const Real* __restrict y, Index e, Real* __restrict cf,
                                                     Real& w_int, Real& w_hg, const BulkKernelView* b = nullptr,
                                                     Real* power = nullptr) {
  const Index n = v.n;
  const Index* __restrict conn = v.conn;
  const Real* __restrict gx = v.gx;
  const Real* __restrict gy = v.gy;
  const Real* __restrict wt = v.wt;
  const Real lambda = v.lambda, two_mu = v.two_mu;
  int bad = 0;
  Real xa[NPE], ya[NPE], fxa[NPE], fya[NPE], ua[NPE], va[NPE];
#pragma GCC unroll 4
  for (int a = 0; a < NPE; ++a) {
    xa[a] = x[conn[a * n + e]];
    ya[a] = y[conn[a * n + e]];
    fxa[a] = 0;
    fya[a] = 0;
    if constexpr (Bulk) {
      ua[a] = b->vx[conn[a * n + e]];
      va[a] = b->vy[conn[a * n + e]];
    }
  }
#pragma GCC unroll 4
  for (int p = 0; p < NPT; ++p) {
    Real f11 = 0, f12 = 0, f21 = 0, f22 = 0;
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      const Real gxa = gx[(p * NPE + a) * n + e], gya = gy[(p * NPE + a) * n + e];
      f11 += xa[a] * gxa;
      f12 += xa[a] * gya;
      f21 += ya[a] * gxa;
      f22 += ya[a] * gya;
    }
    const Real det = f11 * f22 - f12 * f21;
    bad |= !(det > 0);  // inverted, degenerate or NaN
    Real p11, p12, p21, p22;
    weighted_piola<Real, Energy>(f11, f12, f21, f22, lambda, two_mu, wt[p * n + e], w_int, p11, p12, p21, p22);
    if constexpr (Bulk) *power += bulk_at_point<NPE>(v, *b, e, p, ua, va, f11, f12, f21, f22, det, p11, p12, p21, p22);
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      const Real gxa = gx[(p * NPE + a) * n + e], gya = gy[(p * NPE + a) * n + e];
      fxa[a] += p11 * gxa + p12 * gya;
      fya[a] += p21 * gxa + p22 * gya;
    }
  }
  if constexpr (Hourglass) {
    const Real* __restrict gamma = v.gamma;
    Real hx = 0, hy = 0;
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      hx += gamma[a * n + e] * xa[a];
      hy += gamma[a * n + e] * ya[a];
    }
    const Real k = v.k_hg[e];
    if constexpr (Energy) w_hg += 0.5 * k * (hx * hx + hy * hy);
    const Real khx = k * hx, khy = k * hy;
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      fxa[a] -= khx * gamma[a * n + e];
      fya[a] -= khy * gamma[a * n + e];
    }
  }
#pragma GCC unroll 4
  for (int a = 0; a < NPE; ++a) {
    cf[2 * (a * n + e)] = fxa[a];
    cf[2 * (a * n + e) + 1] = fya[a];
  }
  return bad;
}

// quad4_1pt specialisation of element_forces_one<4, 1, true, Energy>. At the
// centre the gradients of opposite corners are opposite, grad N_2 = -grad N_0
// and grad N_3 = -grad N_1 (dN/dxi = (-1, 1, 1, -1)/4, dN/deta = (-1, -1, 1, 1)/4),
// and the hourglass vectors satisfy gamma_2 = 1/2 - gamma_0, gamma_3 = -1/2 -
// gamma_1 (gamma_a = (h_a - (h.X) b_xa - (h.Y) b_ya) / 4, h = (1, -1, 1, -1));
// the reference builder stores them so. Written with the diagonals x_0 - x_2,
// x_1 - x_3 as Flanagan & Belytschko (1981) eq. (16) do, F takes 8 products
// instead of 16 and the stress part of the corner forces 8 instead of 16
// (f_2 = -f_0, f_3 = -f_1), and only the a = 0, 1 slices of gx, gy, gamma are
// read (48 bytes less per element). Same mathematics as the generic loop;
// the sums are ordered differently, so the bits differ at round-off.
// The arithmetic of quad4_1pt_forces_one on one value type V (double, or
// simd::Real8 for eight elements: quad4_1pt_avx512.cpp), from the corner
// coordinates and the element's reference data. [out] fx, fy: corner forces
// [N]; det: det F (the caller flags det <= 0); w_int, w_hg: energies added
// when Energy [J].
// Bulk: bulk viscosity from bp's corner velocities (bulk_viscosity_point:
// bp->cur and bp->power are written).
template <class V>
struct BulkPoint {
  V vx[4], vy[4];  // [in] corner velocities v^{n-1/2} [m/s]
  V area0;         // [in] reference area [m^2]
  V prev[4];       // [in] W_{n-1} [N m]
  V cur[4];        // [out] W_n [N m]
  V power;         // [out] (W_n + W_{n-1}) : F_dot [W]
  Real rho_q1sq, rho_q2c;
};

template <class V, bool Energy, bool Bulk = false>
[[gnu::always_inline]] inline void quad4_1pt_core(const V (&x)[4], const V (&y)[4], V bx0, V bx1, V by0, V by1, V w,
                                                  V g0, V g1, V k, Real lambda, Real two_mu, V (&fx)[4], V (&fy)[4],
                                                  V& det, V& w_int, V& w_hg, BulkPoint<V>* bp = nullptr) {
  const V x02 = x[0] - x[2], x13 = x[1] - x[3], y02 = y[0] - y[2], y13 = y[1] - y[3];
  const V f11 = x02 * bx0 + x13 * bx1, f12 = x02 * by0 + x13 * by1;
  const V f21 = y02 * bx0 + y13 * bx1, f22 = y02 * by0 + y13 * by1;
  det = f11 * f22 - f12 * f21;
  V p11, p12, p21, p22;
  weighted_piola<V, Energy>(f11, f12, f21, f22, lambda, two_mu, w, w_int, p11, p12, p21, p22);
  if constexpr (Bulk) {
    const V u02 = bp->vx[0] - bp->vx[2], u13 = bp->vx[1] - bp->vx[3];
    const V v02 = bp->vy[0] - bp->vy[2], v13 = bp->vy[1] - bp->vy[3];
    const V d11 = u02 * bx0 + u13 * bx1, d12 = u02 * by0 + u13 * by1;
    const V d21 = v02 * bx0 + v13 * bx1, d22 = v02 * by0 + v13 * by1;
    bp->power = bulk_viscosity_point<V>(f11, f12, f21, f22, d11, d12, d21, d22, det, bp->area0, w, bp->rho_q1sq,
                                        bp->rho_q2c, bp->prev, bp->cur, p11, p12, p21, p22);
  }
  const V fx0 = p11 * bx0 + p12 * by0, fx1 = p11 * bx1 + p12 * by1;
  const V fy0 = p21 * bx0 + p22 * by0, fy1 = p21 * bx1 + p22 * by1;
  // Hourglass: H = sum_a gamma_a x_a = gamma_0 x02 + gamma_1 x13 + (x_2 - x_3) / 2.
  const V g2 = 0.5 - g0, g3 = -0.5 - g1;
  const V hx = g0 * x02 + g1 * x13 + 0.5 * (x[2] - x[3]);
  const V hy = g0 * y02 + g1 * y13 + 0.5 * (y[2] - y[3]);
  if constexpr (Energy) w_hg = w_hg + 0.5 * k * (hx * hx + hy * hy);
  const V khx = k * hx, khy = k * hy;
  fx[0] = fx0 - khx * g0;
  fx[1] = fx1 - khx * g1;
  fx[2] = -fx0 - khx * g2;
  fx[3] = -fx1 - khx * g3;
  fy[0] = fy0 - khy * g0;
  fy[1] = fy1 - khy * g1;
  fy[2] = -fy0 - khy * g2;
  fy[3] = -fy1 - khy * g3;
}

// Node i's coordinates are x[Stride i], y[Stride i]: Stride 1 for the separate
// arrays, 2 for (x, y) pairs (x = xy, y = xy + 1: the AVX-512 kernel's tail).
// Bulk: bulk viscosity from b (velocities at stride 1), power as in element_forces_one.
template <bool Energy, int Stride = 1, bool Bulk = false>
[[gnu::always_inline]] inline int quad4_1pt_forces_one(const KernelView v, const Real* __restrict x,
                                                       const Real* __restrict y, Index e, Real* __restrict cf,
                                                       Real& w_int, Real& w_hg, const BulkKernelView* b = nullptr,
                                                       Real* power = nullptr) {
  const Index n = v.n;
  const Index* __restrict conn = v.conn;
  const std::size_t i0 = Stride * static_cast<std::size_t>(conn[e]),
                    i1 = Stride * static_cast<std::size_t>(conn[n + e]),
                    i2 = Stride * static_cast<std::size_t>(conn[2 * n + e]),
                    i3 = Stride * static_cast<std::size_t>(conn[3 * n + e]);
  const Real xa[4] = {x[i0], x[i1], x[i2], x[i3]};
  const Real ya[4] = {y[i0], y[i1], y[i2], y[i3]};
  Real fx[4], fy[4], det;
  BulkPoint<Real> bp;
  if constexpr (Bulk) {
    for (int a = 0; a < 4; ++a) {
      bp.vx[a] = b->vx[conn[a * n + e]];
      bp.vy[a] = b->vy[conn[a * n + e]];
      bp.prev[a] = b->prev[a * n + e];
    }
    bp.area0 = b->area0[e];
    bp.rho_q1sq = b->rho_q1sq;
    bp.rho_q2c = b->rho_q2c;
  }
  quad4_1pt_core<Real, Energy, Bulk>(xa, ya, v.gx[e], v.gx[n + e], v.gy[e], v.gy[n + e], v.wt[e], v.gamma[e],
                                     v.gamma[n + e], v.k_hg[e], v.lambda, v.two_mu, fx, fy, det, w_int, w_hg, &bp);
  if constexpr (Bulk) {
    for (int a = 0; a < 4; ++a) b->cur[a * n + e] = bp.cur[a];
    *power += bp.power;
  }
#pragma GCC unroll 4
  for (int a = 0; a < 4; ++a) {
    cf[2 * (a * n + e)] = fx[a];
    cf[2 * (a * n + e) + 1] = fy[a];
  }
  return !(det > 0);  // inverted, degenerate or NaN
}

// Internal forces of elements [begin, end) into the corner arrays (fast path).
// Iterations are independent (each writes only its own corner slots), which
// `omp simd` asserts so that the compiler vectorises across elements.
// Returns the count of elements with det F <= 0 (or non-finite) at some point.
template <int NPE, int NPT, bool Hourglass>
[[gnu::always_inline]] inline int forces(const ElementReference& r, const Real* x, const Real* y, Index begin,
                                         Index end, Real* cf) {
  const KernelView v = view_of(r);
  int bad = 0;
#pragma omp simd reduction(| : bad)
  for (Index e = begin; e < end; ++e) {
    Real unused_int = 0, unused_hg = 0;
    if constexpr (NPE == 4 && NPT == 1 && Hourglass)
      bad |= quad4_1pt_forces_one<false>(v, x, y, e, cf, unused_int, unused_hg);
    else
      bad |= element_forces_one<NPE, NPT, Hourglass, false>(v, x, y, e, cf, unused_int, unused_hg);
  }
  return bad;
}

// As forces(), with bulk viscosity (bulk_viscosity.hpp): W_n into b.cur, and
// the sum over [begin, end) of (W_n + W_{n-1}) : F_dot in element order
// (serial: the same bits on every clone) added to *power [W].
template <int NPE, int NPT, bool Hourglass>
[[gnu::always_inline]] inline int forces_bulk(const ElementReference& r, const Real* x, const Real* y, Index begin,
                                              Index end, Real* cf, const BulkKernelView& b, Real* power) {
  const KernelView v = view_of(r);
  int bad = 0;
  Real pw = 0;
  for (Index e = begin; e < end; ++e) {
    Real unused_int = 0, unused_hg = 0;
    if constexpr (NPE == 4 && NPT == 1 && Hourglass)
      bad |= quad4_1pt_forces_one<false, 1, true>(v, x, y, e, cf, unused_int, unused_hg, &b, &pw);
    else
      bad |= element_forces_one<NPE, NPT, Hourglass, false, true>(v, x, y, e, cf, unused_int, unused_hg, &b, &pw);
  }
  *power += pw;
  return bad;
}

// As forces(), and adds the strain and hourglass energies of [begin, end) to
// *en, summed serially in element order (deterministic; ledger steps only).
// With b (bulk viscosity) its power as in forces_bulk.
template <int NPE, int NPT, bool Hourglass, bool Bulk = false>
inline int forces_with_energy(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                              Energies* en, const BulkKernelView* b = nullptr, Real* power = nullptr) {
  const KernelView v = view_of(r);
  int bad = 0;
  Real w_int = 0, w_hg = 0, pw = 0;
  for (Index e = begin; e < end; ++e) {
    if constexpr (NPE == 4 && NPT == 1 && Hourglass)
      bad |= quad4_1pt_forces_one<true, 1, Bulk>(v, x, y, e, cf, w_int, w_hg, b, &pw);
    else
      bad |= element_forces_one<NPE, NPT, Hourglass, true, Bulk>(v, x, y, e, cf, w_int, w_hg, b, &pw);
  }
  en->internal += w_int;
  en->hourglass += w_hg;
  if constexpr (Bulk) *power += pw;
  return bad;
}

// Co-rotated stresses of elements [begin, end) [Pa], slot p * n + e of each array
// (the block's sxx, syy, sxy, szz layout is [e * NPT + p], written here).
template <int NPE, int NPT>
inline void stresses(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* sxx,
                     Real* syy, Real* sxy, Real* szz) {
  const Index n = r.n;
  for (Index e = begin; e < end; ++e) {
    Real xa[NPE], ya[NPE];
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      xa[a] = x[r.conn[a * n + e]];
      ya[a] = y[r.conn[a * n + e]];
    }
#pragma GCC unroll 4
    for (int p = 0; p < NPT; ++p) {
      Real f11 = 0, f12 = 0, f21 = 0, f22 = 0;
#pragma GCC unroll 4
      for (int a = 0; a < NPE; ++a) {
        const Real gxa = r.gx[(p * NPE + a) * n + e], gya = r.gy[(p * NPE + a) * n + e];
        f11 += xa[a] * gxa;
        f12 += xa[a] * gya;
        f21 += ya[a] * gxa;
        f22 += ya[a] * gya;
      }
      Real c, s, e11, e22, e12;
      polar_strain(f11, f12, f21, f22, c, s, e11, e22, e12);
      const Real tr = e11 + e22;
      const size_t k = static_cast<size_t>(e) * NPT + p;
      sxx[k] = r.lambda * tr + 2 * r.mu * e11;
      syy[k] = r.lambda * tr + 2 * r.mu * e22;
      sxy[k] = 2 * r.mu * e12;
      szz[k] = r.lambda_zz * tr;  // plane strain: eps_zz = 0 -> szz = lambda tr (= nu (sxx + syy))
    }
  }
}

// det F per element, smallest over its points (for naming an inverted element).
template <int NPE, int NPT>
inline Real min_det_f(const ElementReference& r, const Real* x, const Real* y, Index e) {
  const Index n = r.n;
  Real jmin = 0;
#pragma GCC unroll 4
  for (int p = 0; p < NPT; ++p) {
    Real f11 = 0, f12 = 0, f21 = 0, f22 = 0;
#pragma GCC unroll 4
    for (int a = 0; a < NPE; ++a) {
      const Real xa = x[r.conn[a * n + e]], ya = y[r.conn[a * n + e]];
      const Real gxa = r.gx[(p * NPE + a) * n + e], gya = r.gy[(p * NPE + a) * n + e];
      f11 += xa * gxa;
      f12 += xa * gya;
      f21 += ya * gxa;
      f22 += ya * gya;
    }
    const Real j = f11 * f22 - f12 * f21;
    if (p == 0 || !(j >= jmin)) jmin = j;
  }
  return jmin;
}

}  // namespace granfem::corotational
