// A sleeping grain's damped vibration with the whole modal damping matrix
// D = Phi^T C Phi, not only its diagonal.
//
// Central differences with the viscous force from v^{n-1/2}, in M-orthonormal
// modal coordinates, give q_{k+1} = (2I - dt D - dt^2 Omega^2) q_k - (I - dt D) q_{k-1}:
// with the diagonal of D alone the modes stay apart and each has its own
// closed form (grain_modes.hpp, ModalState). The off-diagonal terms couple
// them: bulk viscosity's linear term damps the volume change of each element,
// and the highest modes share their elements' dilatation, so energy passes
// between them within their first periods (a single high mode loses energy
// 5 % faster over its first two e-foldings than its diagonal rate says).
// The coupled recurrence is z_{k+1} = T z_k, z_k = (q_k, q_{k-1}), with the
// companion matrix T = [[2I - dt D - dt^2 Omega^2, -(I - dt D)], [I, 0]]; its
// eigen-decomposition T = V Lambda V^-1 (done once per grain shape and step)
// gives q_k = Re(V_q Lambda^k V^-1 z_0) at any k for one complex product, so a
// sleeping grain still costs nothing per step.
#pragma once
#include <complex>
#include <vector>

#include "solver/activity/grain_modes.hpp"
#include "solver/core/types.hpp"

namespace granfem {

struct CoupledModalDamping {
  Real dt = 0;               // the step the companion matrix is for [s]
  std::vector<Index> modes;  // the coupled (damped, carried) modes j, ascending; m of them
  // The eigenvalues' logarithms per step (2m), the q_k rows of the
  // eigenvectors (m x 2m, column-major) and the inverse of the eigenvector
  // matrix (2m x 2m, column-major).
  std::vector<std::complex<Real>> log_lambda, v_q, v_inv;
  std::vector<Real> column_norm;  // |V_q column i| (2m), for the displacement bound
  // Per eigenvalue: 1, or 2 and 0 for the first and second of a conjugate
  // pair (the pair's sum is twice the first's real part).
  std::vector<Real> weight;
  bool empty() const { return modes.empty(); }
};

// Largest mode count coupled (the companion matrix is twice that; its dense
// non-symmetric eigen-decomposition is O((2m)^3): a round grain's 159 take
// under 0.1 s, once per grain shape and run). Bigger mode sets keep the diagonal.
constexpr Index kMaxCoupledModes = 400;

// The decomposition for modes.damping_matrix at step dt over the modes a
// sleeper carries (omega > 0, omega dt < 2). Empty (the diagonal then serves)
// when the set has no damping matrix, more than kMaxCoupledModes modes, or
// the decomposition is not accurate to 1e-9 of T (a defective T; never seen).
CoupledModalDamping build_coupled_damping(const GrainModes& modes, Real dt);

// Eigen-coordinates y = V^-1 (q_0, q_{-1}) of the coupled modes' amplitudes
// at tau = 0 and -dt (full mode arrays q0, qm) as interleaved (re, im) pairs [sqrt(kg/m) m].
std::vector<Real> coupled_coordinates(const CoupledModalDamping& d, const std::vector<Real>& q0,
                                      const std::vector<Real>& qm);

// Writes the coupled modes' amplitudes at tau (k = tau / dt steps) into out
// (a full mode array: only the coupled entries are written). Eigen-components
// that have decayed below kNegligibleCoupledComponent of the initial bound
// are left out (together under 1e-10 of it for 400 modes).
constexpr Real kNegligibleCoupledComponent = 1e-13;
void coupled_amplitudes(const CoupledModalDamping& d, const std::vector<Real>& y, Real tau, std::vector<Real>& out);

// Bound on |q_S(tau)| for every tau >= 0 (every |lambda| <= 1): sum_i |V_q col i| |y_i|.
Real coupled_amplitude_bound(const CoupledModalDamping& d, const std::vector<Real>& y);

}  // namespace granfem
