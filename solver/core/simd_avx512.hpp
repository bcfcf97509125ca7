// Eight doubles in one AVX-512 register, with the arithmetic operators of a
// double, so that a kernel's formula is written once as a template on its value
// type and instantiated both for double (the portable loop, vectorised by the
// compiler for whatever ISA its target clone has) and for Real8 (loops written
// with intrinsics where the compiler's own vectorisation falls short: the
// gathers and the pair layouts of the quad4_1pt kernel and the node pass).
//
// Bits: every operator is one IEEE-754 operation (add, sub, mul, div, sqrt,
// exact negation), and with -ffp-contract=off (top-level CMakeLists.txt) GCC
// fuses none of them, as it fuses none in the double instantiation; so both
// instantiations give the same bits lane for lane (tested:
// GatherAndUpdate.Avx512LoopHasThePortableBits, Quad4OnePoint.Avx512KernelHasThePortableBits).
//
// Only GCC on x86-64 builds these loops (GRANFEM_HAVE_AVX512_LOOPS); they run
// only where the CPU has AVX-512 F and DQ (cpu_has_avx512_loops(), checked
// once), else the portable loops do the work.
#pragma once
#include <cstdint>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define GRANFEM_HAVE_AVX512_LOOPS 1
#define GRANFEM_AVX512 __attribute__((target("avx512f,avx512dq")))
// Passing a 64-byte vector by value in an inlined helper: GCC notes an ABI
// change of GCC 4.6 that cannot matter here (every helper is inlined).
#pragma GCC diagnostic ignored "-Wpsabi"
#else
#define GRANFEM_HAVE_AVX512_LOOPS 0
#endif

namespace granfem {

#if GRANFEM_HAVE_AVX512_LOOPS
inline bool cpu_has_avx512_loops() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return has;
}

namespace simd {

struct Real8 {
  __m512d v;
};

GRANFEM_AVX512 inline Real8 broadcast(double a) { return {_mm512_set1_pd(a)}; }
GRANFEM_AVX512 inline Real8 operator+(Real8 a, Real8 b) { return {_mm512_add_pd(a.v, b.v)}; }
GRANFEM_AVX512 inline Real8 operator-(Real8 a, Real8 b) { return {_mm512_sub_pd(a.v, b.v)}; }
GRANFEM_AVX512 inline Real8 operator*(Real8 a, Real8 b) { return {_mm512_mul_pd(a.v, b.v)}; }
GRANFEM_AVX512 inline Real8 operator/(Real8 a, Real8 b) { return {_mm512_div_pd(a.v, b.v)}; }
// Exact negation (sign bit flipped), as unary minus on a double.
GRANFEM_AVX512 inline Real8 operator-(Real8 a) { return {_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0))}; }
GRANFEM_AVX512 inline Real8 operator+(double a, Real8 b) { return broadcast(a) + b; }
GRANFEM_AVX512 inline Real8 operator-(double a, Real8 b) { return broadcast(a) - b; }
GRANFEM_AVX512 inline Real8 operator-(Real8 a, double b) { return a - broadcast(b); }
GRANFEM_AVX512 inline Real8 operator*(double a, Real8 b) { return broadcast(a) * b; }
GRANFEM_AVX512 inline Real8 operator/(double a, Real8 b) { return broadcast(a) / b; }
// All lanes through the masked form: GCC 12's _mm512_sqrt_pd passes an
// undefined source register and warns of it (-Wmaybe-uninitialized).
GRANFEM_AVX512 inline Real8 sqrt(Real8 a) { return {_mm512_mask_sqrt_pd(a.v, 0xFF, a.v)}; }

GRANFEM_AVX512 inline Real8 load8(const double* p) { return {_mm512_loadu_pd(p)}; }
GRANFEM_AVX512 inline void store8(double* p, Real8 a) { _mm512_storeu_pd(p, a.v); }

// p[idx[0]] .. p[idx[7]]: one gather (loads only, the bits of the scalar loads).
GRANFEM_AVX512 inline Real8 gather8(const double* p, const std::int32_t* idx) {
  const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
  return {_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, i, p, 8)};  // masked: no undefined source
}

// min(a, 0) lane by lane: a where a < 0, else 0 (MINPD returns its second
// operand unless the first is less), the bits of `a < 0.0 ? a : 0.0`.
GRANFEM_AVX512 inline Real8 min0(Real8 a) {
  const __m512d zero = _mm512_setzero_pd();
  return {_mm512_mask_min_pd(zero, 0xFF, a.v, zero)};
}

// The (a, b) pairs at p[2 i], p[2 i + 1] of eight indices i = idx[0..7], split
// into a = (a_0 .. a_7) and b = (b_0 .. b_7): four 16-byte loads per half and
// one permute per output (a gather of eight doubles would be 8 loads per output).
GRANFEM_AVX512 inline __m512d load_pairs4(const double* p, const std::int32_t* i) {
  __m512d v = _mm512_zextpd128_pd512(_mm_loadu_pd(p + 2 * static_cast<long>(i[0])));
  v = _mm512_insertf64x2(v, _mm_loadu_pd(p + 2 * static_cast<long>(i[1])), 1);
  v = _mm512_insertf64x2(v, _mm_loadu_pd(p + 2 * static_cast<long>(i[2])), 2);
  return _mm512_insertf64x2(v, _mm_loadu_pd(p + 2 * static_cast<long>(i[3])), 3);
}
GRANFEM_AVX512 inline void load_pairs8(const double* p, const std::int32_t* idx, Real8& a, Real8& b) {
  const __m512d lo = load_pairs4(p, idx), hi = load_pairs4(p, idx + 4);
  a.v = _mm512_permutex2var_pd(lo, _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0), hi);
  b.v = _mm512_permutex2var_pd(lo, _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1), hi);
}

// Stores a = (a_0 .. a_7), b = (b_0 .. b_7) as the pairs a_0 b_0 a_1 b_1 ... at p[0 .. 16).
GRANFEM_AVX512 inline void store_pairs8(double* p, Real8 a, Real8 b) {
  _mm512_storeu_pd(p, _mm512_permutex2var_pd(a.v, _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0), b.v));
  _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(a.v, _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4), b.v));
}

// Whether the pairs at p[0 .. 16) have the bits of a_0 b_0 a_1 b_1 ... (bitwise
// compare: NaNs and signed zeros compare by their bits).
GRANFEM_AVX512 inline bool same_pairs8(const double* p, Real8 a, Real8 b) {
  const __m512i lo = _mm512_castpd_si512(_mm512_permutex2var_pd(a.v, _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0), b.v));
  const __m512i hi =
      _mm512_castpd_si512(_mm512_permutex2var_pd(a.v, _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4), b.v));
  return (_mm512_cmpneq_epi64_mask(_mm512_loadu_si512(p), lo) |
          _mm512_cmpneq_epi64_mask(_mm512_loadu_si512(p + 8), hi)) == 0;
}

// Lanes of a > 0 (false for NaN), as a bit mask.
GRANFEM_AVX512 inline __mmask8 positive_lanes(Real8 a) {
  return _mm512_cmp_pd_mask(a.v, _mm512_setzero_pd(), _CMP_GT_OQ);
}

// Lanes where |a| < inf: false for +-inf and NaN (ordered, non-signalling compare).
GRANFEM_AVX512 inline __mmask8 finite_lanes(Real8 a) {
  return _mm512_cmp_pd_mask(_mm512_abs_pd(a.v), _mm512_set1_pd(__builtin_inf()), _CMP_LT_OQ);
}

}  // namespace simd
#else
inline bool cpu_has_avx512_loops() { return false; }
#endif

}  // namespace granfem
