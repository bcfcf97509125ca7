// The coupled damped vibration of a sleeping grain (see coupled_modal_damping.hpp).
#include "solver/activity/coupled_modal_damping.hpp"

// Serial Eigen: the decomposition must have the same bits at every thread
// count (it is built between steps, once per grain shape).
#define EIGEN_DONT_PARALLELIZE
#include <Eigen/Dense>
#include <cmath>

namespace granfem {

CoupledModalDamping build_coupled_damping(const GrainModes& modes, Real dt) {
  CoupledModalDamping d;
  const Index n = modes.n_dof();
  if (modes.damping_matrix.size() != static_cast<size_t>(n) * n) return d;
  for (Index j = 0; j < n; ++j)
    if (modes.omega[j] > 0 && modes.omega[j] * dt < 2) d.modes.push_back(j);
  const Index m = static_cast<Index>(d.modes.size());
  if (m == 0 || m > kMaxCoupledModes) return {};
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  for (Index c = 0; c < m; ++c) {
    const Index jc = d.modes[c];
    for (Index r = 0; r < m; ++r) {
      const Real dtd = dt * modes.damping_matrix[static_cast<size_t>(jc) * n + d.modes[r]];
      T(r, c) = -dtd;
      T(r, m + c) = dtd;
    }
    T(c, c) += 2 - dt * dt * modes.omega[jc] * modes.omega[jc];
    T(c, m + c) -= 1;
    T(m + c, c) = 1;
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(T);
  if (es.info() != Eigen::Success) return {};
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::MatrixXcd Vinv = V.partialPivLu().inverse();
  // A defective or nearly defective T would make V ill-conditioned and the
  // closed form amplify round-off: checked on random vectors, T z against
  // V Lambda V^-1 z and z against V V^-1 z (O(m^2), where the whole product
  // would be O(m^3)).
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(2 * m, 3);
  for (Index i = 0; i < 2 * m; ++i)
    for (int c = 0; c < 3; ++c) Z(i, c) = std::sin(1.0 + 0.7 * static_cast<Real>(i) + 2.3 * c);  // fixed, generic
  const Eigen::MatrixXcd Y = Vinv * Z.cast<std::complex<Real>>();
  const Real err_t = (V * (lam.asDiagonal() * Y) - (T * Z).cast<std::complex<Real>>()).norm() / (T.norm() * Z.norm());
  const Real err_v = (V * Y - Z.cast<std::complex<Real>>()).norm() / Z.norm();
  if (!(err_t <= 1e-10 && err_v <= 1e-10) || lam.cwiseAbs().maxCoeff() > 1 + 1e-12) return {};
  d.dt = dt;
  d.column_norm.resize(2 * m);
  d.log_lambda.resize(2 * m);
  d.weight.resize(2 * m);
  d.v_q.resize(static_cast<size_t>(m) * 2 * m);
  d.v_inv.assign(Vinv.data(), Vinv.data() + static_cast<size_t>(4) * m * m);
  for (Index i = 0; i < 2 * m; ++i) {
    // T is real: its complex eigenvalues come in conjugate pairs, with
    // conjugate eigenvectors, so the pair's two terms are each other's
    // conjugates and their sum is twice the real part of the first. The
    // second then has weight 0 and the first 2 (the real ones 1).
    const bool second = i > 0 && lam[i].imag() < 0 && lam[i] == std::conj(lam[i - 1]) &&
                        V.col(i) == V.col(i - 1).conjugate() && d.weight[i - 1] == 1;
    d.weight[i] = 1;
    if (second) {
      d.weight[i - 1] = 2;
      d.weight[i] = 0;
    }
    d.log_lambda[i] = std::log(lam[i]);
    Real s = 0;
    for (Index r = 0; r < m; ++r) {
      d.v_q[static_cast<size_t>(i) * m + r] = V(r, i);
      s += std::norm(V(r, i));
    }
    d.column_norm[i] = std::sqrt(s);
  }
  return d;
}

std::vector<Real> coupled_coordinates(const CoupledModalDamping& d, const std::vector<Real>& q0,
                                      const std::vector<Real>& qm) {
  const Index m = static_cast<Index>(d.modes.size());
  std::vector<Real> y(4 * static_cast<size_t>(m), 0.0);
  for (Index c = 0; c < 2 * m; ++c) {
    const Real zc = c < m ? q0[d.modes[c]] : qm[d.modes[c - m]];
    if (zc == 0) continue;
    const std::complex<Real>* col = d.v_inv.data() + static_cast<size_t>(c) * 2 * m;
    for (Index i = 0; i < 2 * m; ++i) {
      y[2 * i] += col[i].real() * zc;
      y[2 * i + 1] += col[i].imag() * zc;
    }
  }
  return y;
}

void coupled_amplitudes(const CoupledModalDamping& d, const std::vector<Real>& y, Real tau, std::vector<Real>& out) {
  const Index m = static_cast<Index>(d.modes.size());
  const Real k = tau / d.dt;
  // Components decayed below kNegligible of the vibration's initial bound are
  // skipped: all of them together are then below 2m kNegligible of it, and a
  // grain asleep for long costs only its undamped components (hourglass
  // patterns, which have no volume change at the centre point).
  const Real floor = kNegligibleCoupledComponent * coupled_amplitude_bound(d, y);
  std::vector<Real> acc(m, 0.0);
  for (Index i = 0; i < 2 * m; ++i) {
    if (d.weight[i] == 0) continue;  // a conjugate pair's second: in its first's weight
    const std::complex<Real> yi(y[2 * i], y[2 * i + 1]);
    const Real size = d.column_norm[i] * std::abs(yi) * std::exp(k * d.log_lambda[i].real());
    if (!(size > floor)) continue;
    const std::complex<Real> w = d.weight[i] * std::exp(k * d.log_lambda[i]) * yi;  // lambda_i^k y_i
    const std::complex<Real>* col = d.v_q.data() + static_cast<size_t>(i) * m;
    for (Index r = 0; r < m; ++r) acc[r] += col[r].real() * w.real() - col[r].imag() * w.imag();
  }
  for (Index r = 0; r < m; ++r) out[d.modes[r]] = acc[r];
}

Real coupled_amplitude_bound(const CoupledModalDamping& d, const std::vector<Real>& y) {
  Real b = 0;
  for (size_t i = 0; i < d.column_norm.size(); ++i) b += d.column_norm[i] * std::hypot(y[2 * i], y[2 * i + 1]);
  return b;
}

}  // namespace granfem
