// The stable step with both terms of bulk viscosity (see bulk_viscosity_step.hpp).
#include "solver/elements/bulk_viscosity_step.hpp"

#include <cmath>

namespace granfem {

void check_bulk_viscosity_step(const ElementReference& r, const BulkViscosityBlock& b, const Nodes& nd, Index block,
                               Index begin, Index end, Step step, BulkStepCheck& seen) {
  const Index n = r.n;
  const Real c = std::sqrt((r.lambda + 2 * r.mu) / r.rho);  // dilatational wave speed [m/s]
  const Real q1sq = b.rho_q1sq / r.rho;
  for (Index e = begin; e < end; ++e) {
    Real worst_rate = 0, worst_l = 0;  // the most compressive point's rate and size
    for (int p = 0; p < r.npt; ++p) {
      Real f11 = 0, f12 = 0, f21 = 0, f22 = 0, d11 = 0, d12 = 0, d21 = 0, d22 = 0;
      for (int a = 0; a < r.npe; ++a) {
        const Index k = r.conn[a * n + e];
        const size_t g = static_cast<size_t>(p * r.npe + a) * n + e;
        f11 += nd.x[k] * r.gx[g], f12 += nd.x[k] * r.gy[g], f21 += nd.y[k] * r.gx[g], f22 += nd.y[k] * r.gy[g];
        d11 += nd.vx[k] * r.gx[g], d12 += nd.vx[k] * r.gy[g], d21 += nd.vy[k] * r.gx[g], d22 += nd.vy[k] * r.gy[g];
      }
      const Real det = f11 * f22 - f12 * f21;
      const Real rate = (f22 * d11 - f21 * d12 - f12 * d21 + f11 * d22) / det;  // J_dot / J [1/s]
      if (rate < worst_rate) {
        worst_rate = rate;
        worst_l = std::sqrt(det * b.area0[e]);
      }
    }
    // The linear term's ratio of the element's highest mode, as at the start
    // (StepControl::set_element_limit), plus the quadratic term's.
    const Real xi_lin = linear_damping_ratio(b, r, e);
    const Real xi_q = q1sq * worst_l * -worst_rate / c;
    const Real limit = bulk_viscosity_step_factor(xi_lin + xi_q) * (2 / r.omega_max[e]);
    if (xi_q > seen.xi_quadratic) seen.xi_quadratic = xi_q;
    if (limit < seen.step) {
      seen.step = limit;
      seen.rate = worst_rate;
      seen.block = block;
      seen.element = e;
      seen.step_seen = step;
    }
  }
}

}  // namespace granfem
