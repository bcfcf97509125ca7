// 3-node constant-strain triangle (Hughes, The FEM, 3.4): one point, exact
// for its linear displacement field.
#include "solver/elements/element_kernels.hpp"
#include "solver/elements/kernel_clones.hpp"

namespace granfem {
namespace {

GRANFEM_KERNEL_CLONES
int tri3_fast(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf) {
  return corotational::forces<3, 1, false>(r, x, y, begin, end, cf);
}

// Energy sums are a serial reduction in element order (deterministic); this
// variant runs only on ledger steps.
int tri3_energy(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                corotational::Energies* en) {
  return corotational::forces_with_energy<3, 1, false>(r, x, y, begin, end, cf, en);
}

// With bulk viscosity (bulk_viscosity.hpp): serial in element order on every
// step, since its power is summed on every step.
GRANFEM_KERNEL_CLONES
int tri3_bulk(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
              corotational::Energies* en, const corotational::BulkKernelView& b, Real* power) {
  return en ? corotational::forces_with_energy<3, 1, false, true>(r, x, y, begin, end, cf, en, &b, power)
            : corotational::forces_bulk<3, 1, false>(r, x, y, begin, end, cf, b, power);
}

}  // namespace

int tri3_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                corotational::Energies* en, const corotational::BulkKernelView* bulk, Real* bulk_power) {
  if (bulk) return tri3_bulk(r, x, y, begin, end, cf, en, *bulk, bulk_power);
  return en ? tri3_energy(r, x, y, begin, end, cf, en) : tri3_fast(r, x, y, begin, end, cf);
}

}  // namespace granfem
