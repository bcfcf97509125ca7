// Reference data of the element kernels (see element_reference.hpp).
#include "solver/elements/element_reference.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/elements/quad4_shape.hpp"

namespace granfem {
namespace {

std::string element_name(const ElementBlock& block, Index e) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "element %d (body %d)", static_cast<int>(e),
                static_cast<int>(block.body.empty() ? -1 : block.body[e]));
  return buf;
}

// Plane elasticity matrix, Voigt (xx, yy, 2xy) with engineering shear [Pa].
Eigen::Matrix3d voigt_d(Real lambda, Real mu) {
  Eigen::Matrix3d d;
  d << lambda + 2 * mu, lambda, 0, lambda, lambda + 2 * mu, 0, 0, 0, mu;
  return d;
}

}  // namespace

void element_corner_masses(const ElementReference& ref, const Nodes& nodes, Index e, Real thickness, Real m[4]) {
  const Index n = ref.n;
  if (ref.kind == ElementKind::tri3) {
    // Row-sum of the consistent mass of a linear triangle: rho t A / 3 per corner.
    const Real share = ref.rho * ref.wt[e] / 3;
    for (int a = 0; a < 3; ++a) m[a] = share;
    return;
  }
  Real X[4], Y[4];
  for (int a = 0; a < 4; ++a) {
    X[a] = nodes.x0[ref.conn[a * n + e]];
    Y[a] = nodes.y0[ref.conn[a * n + e]];
  }
  // m_a = rho t sum_p N_a(p) det J(p): 2x2 Gauss integrates N_a det J (bi-quadratic
  // at most) exactly.
  for (int a = 0; a < 4; ++a) m[a] = 0;
  for (int p = 0; p < 4; ++p) {
    Real gx[4], gy[4];
    const Real det = quad4::gradients(X, Y, quad4::gauss_xi[p], quad4::gauss_eta[p], gx, gy);
    for (int a = 0; a < 4; ++a)
      m[a] += ref.rho * thickness * det * quad4::shape(a, quad4::gauss_xi[p], quad4::gauss_eta[p]);
  }
}

ElementReference build_element_reference(const ElementBlock& block, const Nodes& nodes, const LinearElastic& material,
                                         PlaneMode plane, Real thickness, Real hourglass_coefficient) {
  ElementReference r;
  r.kind = block.kind;
  r.n = block.n_elements();
  r.npe = nodes_per_element(block.kind);
  r.npt = points_per_element(block.kind);
  const PlaneLame lame = plane_lame(material, plane);
  r.lambda = lame.lambda;
  r.mu = lame.mu;
  r.lambda_zz = plane == PlaneMode::plane_strain ? lame.lambda : 0.0;
  r.rho = material.rho;
  const Index n = r.n;
  const int npe = r.npe, npt = r.npt;

  r.conn.resize(static_cast<size_t>(npe) * n);
  r.gx.resize(static_cast<size_t>(npt) * npe * n);
  r.gy.resize(r.gx.size());
  r.wt.resize(static_cast<size_t>(npt) * n);
  r.omega_max.resize(n);
  if (r.kind == ElementKind::quad4_1pt) {
    r.gamma.resize(static_cast<size_t>(4) * n);
    r.k_hg.resize(n);
  }

  const Eigen::Matrix3d d = voigt_d(r.lambda, r.mu);
  const Eigen::Matrix3d l = d.llt().matrixL();  // D = L L^T

  for (Index e = 0; e < n; ++e) {
    Real X[4] = {0, 0, 0, 0}, Y[4] = {0, 0, 0, 0};
    for (int a = 0; a < npe; ++a) {
      const Index node = block.conn[static_cast<size_t>(npe) * e + a];
      r.conn[a * n + e] = node;
      X[a] = nodes.x0[node];
      Y[a] = nodes.y0[node];
    }
    // Gradients and weights per point.
    Real g[4][2][4] = {};  // [point][x|y][corner]
    Real w[4] = {};
    if (r.kind == ElementKind::tri3) {
      const Real two_a = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
      if (!(two_a > 0))
        throw SceneError(element_name(block, e) + ": degenerate or clockwise triangle, 2A = " + std::to_string(two_a) +
                         " m^2");
      // Constant-strain triangle: grad N_a = (y_b - y_c, x_c - x_b) / 2A (Hughes 3.4).
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        g[0][0][a] = (Y[b] - Y[c]) / two_a;
        g[0][1][a] = (X[c] - X[b]) / two_a;
      }
      w[0] = 0.5 * two_a * thickness;
    } else if (r.kind == ElementKind::quad4_1pt) {
      const Real det = quad4::gradients(X, Y, 0, 0, g[0][0], g[0][1]);
      if (!(det > 0))
        throw SceneError(element_name(block, e) + ": degenerate or clockwise quad, det J = " + std::to_string(det));
      // Opposite corners' centre gradients are opposite (the fast kernel
      // relies on it): store them exactly so.
      for (int d = 0; d < 2; ++d) {
        g[0][d][2] = -g[0][d][0];
        g[0][d][3] = -g[0][d][1];
      }
      w[0] = 4 * det * thickness;  // det J is linear in (xi, eta): 4 det J(0) is the exact area
    } else {
      for (int p = 0; p < 4; ++p) {
        const Real det = quad4::gradients(X, Y, quad4::gauss_xi[p], quad4::gauss_eta[p], g[p][0], g[p][1]);
        if (!(det > 0))
          throw SceneError(element_name(block, e) + ": degenerate or non-convex quad, det J = " + std::to_string(det) +
                           " at Gauss point " + std::to_string(p));
        w[p] = det * thickness;
      }
    }
    for (int p = 0; p < npt; ++p) {
      r.wt[p * n + e] = w[p];
      for (int a = 0; a < npe; ++a) {
        r.gx[(p * npe + a) * n + e] = g[p][0][a];
        r.gy[(p * npe + a) * n + e] = g[p][1][a];
      }
    }

    Real k_hg = 0, gamma2 = 0;
    if (r.kind == ElementKind::quad4_1pt) {
      // Flanagan & Belytschko (1981) eq. (3.9): gamma_a = (h_a - (h.X) b_xa - (h.Y) b_ya) / 4
      // with b = grad_X N at the centre. gamma is orthogonal to the rigid and linear
      // fields (gamma.1 = gamma.X = gamma.Y = 0), so it picks out the hourglass mode only.
      Real hx = 0, hy = 0, gg = 0;
      for (int a = 0; a < 4; ++a) {
        hx += quad4::h_a[a] * X[a];
        hy += quad4::h_a[a] * Y[a];
        gg += g[0][0][a] * g[0][0][a] + g[0][1][a] * g[0][1][a];
      }
      // Opposite corners from the first two (gamma_0 + gamma_2 = 1/2,
      // gamma_1 + gamma_3 = -1/2 exactly), as the fast kernel derives them
      // (corotational_kernel.hpp: quad4_1pt_forces_one).
      Real ga[4];
      for (int a = 0; a < 2; ++a) ga[a] = 0.25 * (quad4::h_a[a] - hx * g[0][0][a] - hy * g[0][1][a]);
      ga[2] = 0.5 - ga[0];
      ga[3] = -0.5 - ga[1];
      for (int a = 0; a < 4; ++a) {
        r.gamma[a * n + e] = ga[a];
        gamma2 += ga[a] * ga[a];
      }
      // Stiffness-type control, FB eq. (4.12) form: k = c_hg (lambda + 2 mu) A t (b.b),
      // b.b = sum_a |grad N_a|^2; energy (1/2) k |sum_a gamma_a x_a|^2.
      k_hg = hourglass_coefficient * (r.lambda + 2 * r.mu) * w[0] * gg;
      r.k_hg[e] = k_hg;
    }

    // Highest frequency bound with the lumped corner masses: by Weyl's inequality
    // lambda_max(K) <= sum of the parts' lambda_max, and lambda_max(M^-1 K) <=
    // lambda_max(K) / m_min. The 1-point and triangle stiffness w B^T D B has the
    // same non-zero eigenvalues as the 3x3 w L^T (B B^T) L. For the full quad the
    // 8x8 generalised problem is solved directly (tight).
    Real m[4];
    element_corner_masses(r, nodes, e, thickness, m);
    const Real m_min = *std::min_element(m, m + npe);
    Real lam_max = 0;
    if (r.kind == ElementKind::quad4_full) {
      Eigen::Matrix<double, 8, 8> k = Eigen::Matrix<double, 8, 8>::Zero();
      for (int p = 0; p < 4; ++p) {
        Eigen::Matrix<double, 3, 8> b = Eigen::Matrix<double, 3, 8>::Zero();
        for (int a = 0; a < 4; ++a) {
          b(0, 2 * a) = g[p][0][a];
          b(1, 2 * a + 1) = g[p][1][a];
          b(2, 2 * a) = g[p][1][a];
          b(2, 2 * a + 1) = g[p][0][a];
        }
        k += w[p] * b.transpose() * d * b;
      }
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) k(i, j) /= std::sqrt(m[i / 2] * m[j / 2]);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 8, 8>> es(k, Eigen::EigenvaluesOnly);
      lam_max = es.eigenvalues().maxCoeff();
    } else {
      Real sxx = 0, syy = 0, sxy = 0;
      for (int a = 0; a < npe; ++a) {
        sxx += g[0][0][a] * g[0][0][a];
        syy += g[0][1][a] * g[0][1][a];
        sxy += g[0][0][a] * g[0][1][a];
      }
      Eigen::Matrix3d bbt;
      bbt << sxx, 0, sxy, 0, syy, sxy, sxy, sxy, sxx + syy;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(l.transpose() * bbt * l, Eigen::EigenvaluesOnly);
      lam_max = (w[0] * es.eigenvalues().maxCoeff() + k_hg * gamma2) / m_min;
    }
    r.omega_max[e] = std::sqrt(std::max(lam_max, 0.0));
  }
  return r;
}

}  // namespace granfem
