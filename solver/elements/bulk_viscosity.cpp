// The linear bulk viscosity term at the reference configuration, for the
// modal damping of grains that are not advanced by the element update
// (bulk_viscosity.hpp).
#include "solver/elements/bulk_viscosity.hpp"

#include <cmath>

namespace granfem {

void bulk_viscosity_reference_forces(const ElementReference& r, const BulkViscosityBlock& b, Index begin, Index end,
                                     const Real* vx, const Real* vy, Real* fx, Real* fy) {
  const Index n = r.n;
  for (Index e = begin; e < end; ++e) {
    // At F = I: J = 1, l = sqrt(area0), cof(F) = I, and the linear term's
    // q = -rho Q2 c l div v gives the corner forces w q grad_X N_a.
    const Real l = std::sqrt(b.area0[e]);
    for (int p = 0; p < r.npt; ++p) {
      Real d = 0;
      for (int a = 0; a < r.npe; ++a) {
        const Index k = r.conn[a * n + e];
        d += vx[k] * r.gx[(p * r.npe + a) * n + e] + vy[k] * r.gy[(p * r.npe + a) * n + e];
      }
      const Real wq = r.wt[p * n + e] * (-b.rho_q2c * l * d);
      for (int a = 0; a < r.npe; ++a) {
        const Index k = r.conn[a * n + e];
        fx[k] += wq * r.gx[(p * r.npe + a) * n + e];
        fy[k] += wq * r.gy[(p * r.npe + a) * n + e];
      }
    }
  }
}

}  // namespace granfem
