// Bilinear 4-node quadrilateral shape functions on the parent square [-1,1]^2
// (Hughes, The Finite Element Method, sec. 3.2):
//   N_a(xi, eta) = (1 + xi_a xi)(1 + eta_a eta) / 4,  corners counter-clockwise.
// Used only at set-up (reference gradients, masses); the kernels read the
// precomputed gradients.
#pragma once
#include <array>

#include "solver/core/types.hpp"

namespace granfem::quad4 {

constexpr std::array<Real, 4> xi_a = {-1, 1, 1, -1};
constexpr std::array<Real, 4> eta_a = {-1, -1, 1, 1};
// Flanagan-Belytschko hourglass pattern h = (1, -1, 1, -1) (IJNME 17, 1981, eq. 3.4).
constexpr std::array<Real, 4> h_a = {1, -1, 1, -1};

// 2x2 Gauss points (+-1/sqrt 3), weight 1 each; order counter-clockwise.
constexpr Real gauss = 0.57735026918962576451;  // 1/sqrt(3)
constexpr std::array<Real, 4> gauss_xi = {-gauss, gauss, gauss, -gauss};
constexpr std::array<Real, 4> gauss_eta = {-gauss, -gauss, gauss, gauss};

inline Real shape(int a, Real xi, Real eta) { return 0.25 * (1 + xi_a[a] * xi) * (1 + eta_a[a] * eta); }

// Reference gradients grad_X N_a at (xi, eta) and det J of the map.
// [in] X, Y: corner coordinates [m]; [out] gx, gy [1/m]; returns det J [m^2 / 4].
inline Real gradients(const Real X[4], const Real Y[4], Real xi, Real eta, Real gx[4], Real gy[4]) {
  Real dxi[4], deta[4];
  for (int a = 0; a < 4; ++a) {
    dxi[a] = 0.25 * xi_a[a] * (1 + eta_a[a] * eta);
    deta[a] = 0.25 * eta_a[a] * (1 + xi_a[a] * xi);
  }
  Real j11 = 0, j12 = 0, j21 = 0, j22 = 0;  // J = d(X,Y)/d(xi,eta)
  for (int a = 0; a < 4; ++a) {
    j11 += X[a] * dxi[a];
    j12 += X[a] * deta[a];
    j21 += Y[a] * dxi[a];
    j22 += Y[a] * deta[a];
  }
  const Real det = j11 * j22 - j12 * j21;
  // grad_X N = J^-T grad_xi N
  for (int a = 0; a < 4; ++a) {
    gx[a] = (j22 * dxi[a] - j21 * deta[a]) / det;
    gy[a] = (-j12 * dxi[a] + j11 * deta[a]) / det;
  }
  return det;
}

}  // namespace granfem::quad4
