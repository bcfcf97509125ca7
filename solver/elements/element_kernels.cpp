// Dispatch of the element kernels on the block's kind (once per call).
#include "solver/elements/element_kernels.hpp"

namespace granfem {

int element_forces(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end, Real* cf,
                   corotational::Energies* en, const corotational::BulkKernelView* bulk, Real* bulk_power) {
  switch (r.kind) {
    case ElementKind::quad4_1pt:
      return quad4_1pt_forces(r, x, y, begin, end, cf, en, bulk, bulk_power);
    case ElementKind::quad4_full:
      return quad4_full_forces(r, x, y, begin, end, cf, en, bulk, bulk_power);
    case ElementKind::tri3:
      return tri3_forces(r, x, y, begin, end, cf, en, bulk, bulk_power);
  }
  return 0;
}

void element_stresses(const ElementReference& r, const Real* x, const Real* y, Index begin, Index end,
                      ElementBlock& block) {
  Real* sxx = block.sxx.data();
  Real* syy = block.syy.data();
  Real* sxy = block.sxy.data();
  Real* szz = block.szz.data();
  switch (r.kind) {
    case ElementKind::quad4_1pt:
      corotational::stresses<4, 1>(r, x, y, begin, end, sxx, syy, sxy, szz);
      break;
    case ElementKind::quad4_full:
      corotational::stresses<4, 4>(r, x, y, begin, end, sxx, syy, sxy, szz);
      break;
    case ElementKind::tri3:
      corotational::stresses<3, 1>(r, x, y, begin, end, sxx, syy, sxy, szz);
      break;
  }
}

Real element_min_det_f(const ElementReference& r, const Real* x, const Real* y, Index e) {
  switch (r.kind) {
    case ElementKind::quad4_1pt:
      return corotational::min_det_f<4, 1>(r, x, y, e);
    case ElementKind::quad4_full:
      return corotational::min_det_f<4, 4>(r, x, y, e);
    case ElementKind::tri3:
      return corotational::min_det_f<3, 1>(r, x, y, e);
  }
  return 0;
}

}  // namespace granfem
