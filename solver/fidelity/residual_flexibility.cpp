// The residual flexibility of a reduced grain (residual_flexibility.hpp).
#include "solver/fidelity/residual_flexibility.hpp"

namespace granfem {

ResidualFlexibility residual_flexibility(const GrainModes& g, const std::vector<Index>& elastic, Index kept,
                                         const std::vector<Index>& boundary) {
  ResidualFlexibility R;
  R.n_nodes = g.n_nodes;
  R.boundary = boundary;
  const Index n = g.n_dof();
  R.columns.assign(static_cast<size_t>(2 * boundary.size()) * n, 0.0);
  std::vector<Real> phi(n);
  for (size_t m = static_cast<size_t>(kept); m < elastic.size(); ++m) {
    const Index j = elastic[m];
    const Real* psi = g.psi.data() + static_cast<size_t>(j) * n;
    for (Index r = 0; r < n; ++r) phi[r] = psi[r] / g.sqrt_mass[r];
    const Real inv_w2 = 1 / (g.omega[j] * g.omega[j]);
    for (size_t k = 0; k < boundary.size(); ++k)
      for (int d = 0; d < 2; ++d) {
        const Real a = phi[2 * boundary[k] + d] * inv_w2;
        Real* col = R.columns.data() + (2 * k + d) * static_cast<size_t>(n);
        for (Index r = 0; r < n; ++r) col[r] += a * phi[r];
      }
  }
  return R;
}

Real normal_compliance(const ResidualFlexibility& R, Index k, Real nx, Real ny) {
  const Index i = R.boundary[k];
  const Real* cx = R.column(k, 0);
  const Real* cy = R.column(k, 1);
  // n^T [R_ii] n with the 2 x 2 block at node i (symmetric).
  return nx * (cx[2 * i] * nx + cy[2 * i] * ny) + ny * (cx[2 * i + 1] * nx + cy[2 * i + 1] * ny);
}

void add_static_response(const ResidualFlexibility& R, Index k, Real fx, Real fy, Real* u) {
  const Real* cx = R.column(k, 0);
  const Real* cy = R.column(k, 1);
  const Index n = 2 * R.n_nodes;
  for (Index r = 0; r < n; ++r) u[r] += cx[r] * fx + cy[r] * fy;
}

}  // namespace granfem
