// 4-node quad, one-point integration + Flanagan-Belytschko stiffness hourglass control
// (Flanagan & Belytschko, IJNME 17 (1981) 679-706). The single centre point
// under-integrates the bilinear field; the two hourglass modes get the
// gamma-projected restoring force (see corotational_kernel.hpp).
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/kernel_clones.hpp"

namespace granfem {
namespace {

GRANFEM_KERNEL_CLONES
int quad4_1pt_fast(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf) {
  return corotational::forces<4, 1, true>(r, x, y, begin, end, cf);
}

// Energy sums are a serial reduction in element order (deterministic); this
// variant runs only on ledger steps.
int quad4_1pt_energy(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                     corotational::Energies* en) {
  return corotational::forces_with_energy<4, 1, true>(r, x, y, begin, end, cf, en);
}

// With bulk viscosity (bulk_viscosity.hpp): serial in element order on every
// step, since its power is summed on every step.
GRANFEM_KERNEL_CLONES
int quad4_1pt_bulk(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                   corotational::Energies* en, const corotational::BulkKernelView& b, Real* power) {
  return en ? corotational::forces_with_energy<4, 1, true, true>(r, x, y, begin, end, cf, en, &b, power)
            : corotational::forces_bulk<4, 1, true>(r, x, y, begin, end, cf, b, power);
}

}  // namespace

int quad4_1pt_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                     corotational::Energies* en, const corotational::BulkKernelView* bulk, Real* bulk_power) {
  if (bulk) return quad4_1pt_bulk(r, x, y, begin, end, cf, en, *bulk, bulk_power);
  return en ? quad4_1pt_energy(r, x, y, begin, end, cf, en) : quad4_1pt_fast(r, x, y, begin, end, cf);
}

}  // namespace granfem
