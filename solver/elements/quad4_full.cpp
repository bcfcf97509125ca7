// 4-node quad, full 2x2 Gauss integration (Hughes, The FEM, 3.8): no
// hourglass modes, four co-rotated stress points per element; about four
// times the work of quad4_1pt.
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/kernel_clones.hpp"

namespace granfem {
namespace {

GRANFEM_KERNEL_CLONES
int quad4_full_fast(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf) {
  return corotational::forces<4, 4, false>(r, x, y, begin, end, cf);
}

// Energy sums are a serial reduction in element order (deterministic); this
// variant runs only on ledger steps.
int quad4_full_energy(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                      corotational::Energies* en) {
  return corotational::forces_with_energy<4, 4, false>(r, x, y, begin, end, cf, en);
}

// With bulk viscosity (bulk_viscosity.hpp): serial in element order on every
// step, since its power is summed on every step.
GRANFEM_KERNEL_CLONES
int quad4_full_bulk(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                    corotational::Energies* en, const corotational::BulkKernelView& b, Real* power) {
  return en ? corotational::forces_with_energy<4, 4, false, true>(r, x, y, begin, end, cf, en, &b, power)
            : corotational::forces_bulk<4, 4, false>(r, x, y, begin, end, cf, b, power);
}

}  // namespace

int quad4_full_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                      corotational::Energies* en, const corotational::BulkKernelView* bulk, Real* bulk_power) {
  if (bulk) return quad4_full_bulk(r, x, y, begin, end, cf, en, *bulk, bulk_power);
  return en ? quad4_full_energy(r, x, y, begin, end, cf, en) : quad4_full_fast(r, x, y, begin, end, cf);
}

}  // namespace granfem
