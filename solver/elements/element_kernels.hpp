// The element kernels, one entry per kind (dispatch once per block chunk, never
// per element). Each kind's instantiation of the co-rotational kernel lives in
// its own file: quad4_1pt.cpp, quad4_full.cpp, tri3.cpp.
#pragma once
#include "solver/elements/corotational_kernel.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/model/element_block.hpp"

namespace granfem {

// Internal forces of elements [begin, end) of one block into its corner arrays.
// [in] r, x, y (current coordinates [m]); [out] cf: corner forces as (fx, fy)
// pairs, slot s = a * r.n + e at cf[2 s], cf[2 s + 1] [N];
// en: nullptr skips the energy sums (the fast path), else energies are added to it;
// bulk: nullptr, or bulk viscosity's inputs (bulk_viscosity.hpp: W_n written to
// bulk->cur) with its (W_n + W_{n-1}) : F_dot summed in element order into
// *bulk_power [W]. Returns the count of elements with det F <= 0 or non-finite at some point.
int quad4_1pt_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                     corotational::Energies* en, const corotational::BulkKernelView* bulk = nullptr,
                     Real* bulk_power = nullptr);
int quad4_full_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                      corotational::Energies* en, const corotational::BulkKernelView* bulk = nullptr,
                      Real* bulk_power = nullptr);
int tri3_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                corotational::Energies* en, const corotational::BulkKernelView* bulk = nullptr,
                Real* bulk_power = nullptr);

// quad4_1pt_forces without energies, from the node coordinates as (x, y)
// pairs, xy[2 i], xy[2 i + 1] [m], eight elements at a time with AVX-512
// (quad4_1pt_avx512.cpp): the same bits as quad4_1pt_forces. Returns -1 and
// does nothing where the CPU lacks AVX-512 F/DQ or r is not quad4_1pt.
// With bulk (bulk viscosity) as quad4_1pt_forces: the same bits.
int quad4_1pt_forces_from_pairs(const ElementReference& r, const Real* xy, Index begin, Index end, Real* cf,
                                const corotational::BulkKernelView* bulk = nullptr, Real* bulk_power = nullptr);

// Dispatch on r.kind (once per call).
int element_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                   corotational::Energies* en, const corotational::BulkKernelView* bulk = nullptr,
                   Real* bulk_power = nullptr);

// Co-rotated stresses [Pa] of elements [begin, end) into block.sxx/syy/sxy/szz
// (sized points_per_element * n by the caller).
void element_stresses(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end,
                      ElementBlock& block);

// Smallest det F over the element's integration points [-].
Real element_min_det_f(const ElementReference& r, const Real* x, const Real* y, Index e);

}  // namespace granfem
