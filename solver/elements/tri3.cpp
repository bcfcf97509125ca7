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

}  // namespace

int tri3_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                corotational::Energies* en) {
  return en ? tri3_energy(r, x, y, begin, end, cf, en) : tri3_fast(r, x, y, begin, end, cf);
}

}  // namespace granfem
