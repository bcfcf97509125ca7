// Smooth master surface (solver/contact/smooth_segment.hpp) and the energy
// consistency of the frictionless node-to-segment penalty force.
//
// The reproduction of the oblique-impact energy defect: one slave node driven
// along a prescribed path through a regular 16-gon (the 64-quad grain's
// boundary) and out again. With a conservative law the work done ON the node
// by the contact force equals minus the change of the booked penalty energy at
// every point of the path, and is zero over the whole path (the energy is zero
// outside). The former averaged-normal law (force along the interpolated
// vertex normal, energy of the distance to the straight segment) fails this by
// percents; the smooth-surface law passes to the quadrature error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "solver/contact/node_to_segment.hpp"
#include "solver/contact/smooth_segment.hpp"

namespace granfem {
namespace {

constexpr Real kPi = 3.14159265358979323846;

// Regular n-gon of circumradius R, counter-clockwise (body on the left).
struct Polygon {
  std::vector<Real> x, y;
  int n() const { return static_cast<int>(x.size()); }
  int wrap(int i) const { return (i % n() + n()) % n(); }
};
Polygon regular_polygon(int n, Real R, Real phase = 0) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    p.x.push_back(R * std::cos(phase + 2 * kPi * i / n));
    p.y.push_back(R * std::sin(phase + 2 * kPi * i / n));
  }
  return p;
}

// Contact of one node with the polygon: force on the node [N/m], forces on
// the polygon's vertices, and the booked energy [J/m]; nearest face decides,
// as in contact_system.cpp.
struct Contact {
  Real fx = 0, fy = 0, energy = 0;
  std::vector<Real> mfx, mfy;  // on each polygon vertex
};

// The smooth-surface law (the one the contact system uses).
Contact smooth_law(const Polygon& P, Real xs, Real ys, Real k) {
  Contact c;
  c.mfx.assign(P.n(), 0);
  c.mfy.assign(P.n(), 0);
  Real best_abs = 1e300;
  CurveProjection best;
  int best_s = -1;
  for (int s = 0; s < P.n(); ++s) {
    const int id[4] = {P.wrap(s - 1), s, P.wrap(s + 1), P.wrap(s + 2)};
    Real x[4], y[4];
    for (int j = 0; j < 4; ++j) {
      x[j] = P.x[id[j]];
      y[j] = P.y[id[j]];
    }
    const SegmentProjection q = project_on_segment(xs, ys, x[1], y[1], x[2], y[2]);
    if (q.xi < -0.5 || q.xi > 1.5) continue;
    const CurveProjection p = project_on_curve(xs, ys, x, y, false, false, std::clamp(q.xi, Real(0), Real(1)));
    if (!p.ok || p.t < -1e-9 || p.t > 1 + 1e-9) continue;
    if (std::abs(p.gap) < best_abs) {
      best_abs = std::abs(p.gap);
      best = p;
      best_s = s;
    }
  }
  if (best_s < 0 || best.gap >= 0) return c;
  const Real pen = -best.gap;
  c.fx = k * pen * best.nx;
  c.fy = k * pen * best.ny;
  c.energy = 0.5 * k * pen * pen;
  const int id[4] = {P.wrap(best_s - 1), best_s, P.wrap(best_s + 1), P.wrap(best_s + 2)};
  for (int j = 0; j < 4; ++j) {
    c.mfx[id[j]] -= best.w[j] * c.fx;
    c.mfy[id[j]] -= best.w[j] * c.fy;
  }
  return c;
}

// The former law: chord gap, force along the averaged vertex normal.
Contact averaged_normal_law(const Polygon& P, Real xs, Real ys, Real k) {
  Contact c;
  c.mfx.assign(P.n(), 0);
  c.mfy.assign(P.n(), 0);
  Real best_abs = 1e300;
  SegmentProjection best;
  int best_s = -1;
  for (int s = 0; s < P.n(); ++s) {
    const SegmentProjection p = project_on_segment(xs, ys, P.x[s], P.y[s], P.x[P.wrap(s + 1)], P.y[P.wrap(s + 1)]);
    if (p.xi < -1e-9 || p.xi > 1 + 1e-9) continue;
    if (std::abs(p.gap) < best_abs) {
      best_abs = std::abs(p.gap);
      best = p;
      best_s = s;
    }
  }
  if (best_s < 0 || best.gap >= 0) return c;
  const int a = best_s, b = P.wrap(best_s + 1), pa = P.wrap(best_s - 1), nb = P.wrap(best_s + 2);
  Real npx, npy, nnx, nny, nx, ny;
  segment_normal(P.x[pa], P.y[pa], P.x[a], P.y[a], npx, npy);
  segment_normal(P.x[b], P.y[b], P.x[nb], P.y[nb], nnx, nny);
  const Real xi = std::clamp(best.xi, Real(0), Real(1));
  smoothed_normal(npx, npy, best.nx, best.ny, nnx, nny, xi, nx, ny);
  const Real pen = -best.gap;
  c.fx = k * pen * nx;
  c.fy = k * pen * ny;
  c.energy = 0.5 * k * pen * pen;
  c.mfx[a] -= (1 - xi) * c.fx;
  c.mfy[a] -= (1 - xi) * c.fy;
  c.mfx[b] -= xi * c.fx;
  c.mfy[b] -= xi * c.fy;
  return c;
}

// Drives the node along a straight chord of the polygon at depth `depth`
// below the top vertex level (it enters, slides across vertices, leaves),
// while the polygon turns rigidly by `turn` [rad] and breathes by `strain`
// (master nodes move too). Returns the largest |W(s) + E(s) - E(0)| over the
// path, relative to the largest booked energy; W = work of all contact forces
// (node and polygon vertices), midpoint rule on `steps` steps.
template <class Law>
Real worst_work_energy_mismatch(Law law, Real depth, Real turn, Real strain, int steps, Real* peak_out = nullptr,
                                Real* work_total = nullptr) {
  const int n = 16;
  const Real R = 3.9e-3, k = 1e10;
  auto polygon_at = [&](Real s) {
    Polygon P = regular_polygon(n, R * (1 + strain * std::sin(kPi * s)), turn * s + 0.1);
    return P;
  };
  // Path: horizontal line from x = -1.3 R to +1.3 R at height R cos(pi/n) - depth.
  const Real yline = R * std::cos(kPi / n) - depth;
  auto node_at = [&](Real s, Real& x, Real& y) {
    x = -1.3 * R + 2.6 * R * s;
    y = yline;
  };
  Real W = 0, peak = 0, worst = 0;
  Real x0, y0;
  node_at(0, x0, y0);
  const Real e0 = law(polygon_at(0), x0, y0, k).energy;
  for (int i = 0; i < steps; ++i) {
    const Real s0 = Real(i) / steps, s1 = Real(i + 1) / steps, sm = 0.5 * (s0 + s1);
    Real xa, ya, xb, yb, xm, ym;
    node_at(s0, xa, ya);
    node_at(s1, xb, yb);
    node_at(sm, xm, ym);
    const Polygon Pa = polygon_at(s0), Pb = polygon_at(s1), Pm = polygon_at(sm);
    const Contact c = law(Pm, xm, ym, k);
    W += c.fx * (xb - xa) + c.fy * (yb - ya);
    for (int j = 0; j < n; ++j) W += c.mfx[j] * (Pb.x[j] - Pa.x[j]) + c.mfy[j] * (Pb.y[j] - Pa.y[j]);
    const Real e1 = law(Pb, xb, yb, k).energy;
    peak = std::max(peak, e1);
    worst = std::max(worst, std::abs(W + e1 - e0));
  }
  if (peak_out) *peak_out = peak;
  if (work_total) *work_total = W;
  return peak > 0 ? worst / peak : 0;
}

// Point and derivative of piece `seg` of the closed polygon's smooth curve.
void curve_point(const Polygon& P, int seg, Real t, Real& x, Real& y, Real& dx, Real& dy) {
  const Real h = 1e-6;
  Real N[4], Nm[4], Np[4];
  smooth_segment_weights(t, N);
  smooth_segment_weights(t - h, Nm);
  smooth_segment_weights(t + h, Np);
  x = y = dx = dy = 0;
  for (int j = 0; j < 4; ++j) {
    const int id = P.wrap(seg - 1 + j);
    x += N[j] * P.x[id];
    y += N[j] * P.y[id];
    dx += (Np[j] - Nm[j]) / (2 * h) * P.x[id];
    dy += (Np[j] - Nm[j]) / (2 * h) * P.y[id];
  }
}

TEST(SmoothSegment, C1AcrossVerticesAndKeepsTheMeshArea) {
  const Polygon P = regular_polygon(16, 1.0);
  for (int s = 0; s < 16; ++s) {
    // End of piece s = start of piece s + 1, in position and tangent (the C1
    // property the energy relies on). Central differences of a cubic are
    // exact up to rounding: 1e-9 of |c'| ~ 0.4.
    Real x1, y1, t1x, t1y, x2, y2, t2x, t2y;
    curve_point(P, s, 1.0, x1, y1, t1x, t1y);
    curve_point(P, P.wrap(s + 1), 0.0, x2, y2, t2x, t2y);
    EXPECT_NEAR(x1, x2, 1e-15);
    EXPECT_NEAR(y1, y2, 1e-15);
    EXPECT_NEAR(t1x, t2x, 1e-9);
    EXPECT_NEAR(t1y, t2y, 1e-9);
  }
  // Enclosed area (shoelace on 16 x 400 curve points) against the polygon's:
  // equal to first order in the corner angle; the second-order remainder is
  // O(theta^2) of the 2.6 % a Catmull-Rom curve would add, so 0.2 % bounds it.
  Real area = 0, px = 0, py = 0, x0 = 0, y0 = 0;
  for (int s = 0; s < 16; ++s)
    for (int i = 0; i < 400; ++i) {
      Real x, y, dx, dy;
      curve_point(P, s, i / 400.0, x, y, dx, dy);
      if (s == 0 && i == 0) {
        x0 = x;
        y0 = y;
      } else
        area += 0.5 * (px * y - x * py);
      px = x;
      py = y;
    }
  area += 0.5 * (px * y0 - x0 * py);
  const Real polygon = 0.5 * 16 * std::sin(2 * kPi / 16);
  std::printf("smooth curve area / 16-gon area - 1 = %.3e\n", area / polygon - 1);
  EXPECT_LT(std::abs(area / polygon - 1), 2e-3);
  Real sum_abs_max = 0, n0_max = 0;
  for (int i = 0; i <= 1000; ++i) {
    Real N[4];
    smooth_segment_weights(i / 1000.0, N);
    EXPECT_NEAR(N[0] + N[1] + N[2] + N[3], 1.0, 1e-15);
    EXPECT_NEAR(N[1] + 2 * N[2] + 3 * N[3], 1 + i / 1000.0, 1e-15);  // linear precision
    n0_max = std::max({n0_max, std::abs(N[0]), std::abs(N[3])});
    sum_abs_max = std::max(sum_abs_max, std::abs(N[0]) + std::abs(N[1]) + std::abs(N[2]) + std::abs(N[3]));
  }
  EXPECT_NEAR(n0_max, smooth_segment_bulge_weight, 1e-15);
  EXPECT_NEAR(sum_abs_max, smooth_segment_motion_weight, 1e-12);
}

TEST(SmoothSegment, SharpEndsGiveTheStraightSegment) {
  // Square corners: both ends sharp, so the curve is the chord with the
  // linear parametrisation and project_on_curve equals project_on_segment.
  const Real x[4] = {0, 0, 2, 2}, y[4] = {1, 0, 0, 1};  // prev above a, next above b
  for (Real xs : {0.1, 0.7, 1.9})
    for (Real ys : {-0.3, 0.05, 0.2}) {
      const SegmentProjection q = project_on_segment(xs, ys, x[1], y[1], x[2], y[2]);
      const CurveProjection p = project_on_curve(xs, ys, x, y, true, true, 0.5);
      ASSERT_TRUE(p.ok);
      EXPECT_NEAR(p.t, q.xi, 1e-14);
      EXPECT_NEAR(p.gap, q.gap, 1e-14);
      EXPECT_NEAR(p.w[1], 1 - q.xi, 1e-14);
      EXPECT_NEAR(p.w[2], q.xi, 1e-14);
      EXPECT_EQ(p.w[0], 0.0);
      EXPECT_EQ(p.w[3], 0.0);
    }
  EXPECT_EQ(curve_bulge_bound(x, y, true, true), 0.0);
}

TEST(SmoothSegment, GapGradientIsExactAndMomentFree) {
  // Finite differences of the gap with respect to the slave and the four
  // master nodes against (n, -N_j n).
  const Polygon P = regular_polygon(16, 1.0);
  Real x[4], y[4];
  for (int j = 0; j < 4; ++j) {
    x[j] = P.x[j];
    y[j] = P.y[j];
  }
  x[2] += 0.01;
  y[3] -= 0.02;                                                                 // a distorted piece
  const Real xs = 0.5 * (x[1] + x[2]) - 0.03, ys = 0.5 * (y[1] + y[2]) - 0.01;  // inside
  auto gap = [&](const Real* xx, const Real* yy, Real sx, Real sy) {
    return project_on_curve(sx, sy, xx, yy, false, false, 0.5).gap;
  };
  const CurveProjection p = project_on_curve(xs, ys, x, y, false, false, 0.5);
  ASSERT_TRUE(p.ok);
  ASSERT_LT(p.gap, 0);
  const Real h = 1e-6;
  // Central differences: error O(h^2 g''') ~ 1e-12; 1e-8 leaves rounding room
  // (1e-16 / h = 1e-10 of the gap's unit scale).
  EXPECT_NEAR((gap(x, y, xs + h, ys) - gap(x, y, xs - h, ys)) / (2 * h), p.nx, 1e-8);
  EXPECT_NEAR((gap(x, y, xs, ys + h) - gap(x, y, xs, ys - h)) / (2 * h), p.ny, 1e-8);
  Real mx = 0;
  for (int j = 0; j < 4; ++j) {
    Real xp[4], xm[4], yp[4], ym[4];
    for (int q = 0; q < 4; ++q) {
      xp[q] = xm[q] = x[q];
      yp[q] = ym[q] = y[q];
    }
    xp[j] += h;
    xm[j] -= h;
    yp[j] += h;
    ym[j] -= h;
    EXPECT_NEAR((gap(xp, y, xs, ys) - gap(xm, y, xs, ys)) / (2 * h), -p.w[j] * p.nx, 1e-8) << j;
    EXPECT_NEAR((gap(x, yp, xs, ys) - gap(x, ym, xs, ys)) / (2 * h), -p.w[j] * p.ny, 1e-8) << j;
    // Moment of the reaction -w_j f about the origin, f = n.
    mx += x[j] * (-p.w[j] * p.ny) - y[j] * (-p.w[j] * p.nx);
  }
  // Slave force n at (xs, ys) plus the reaction: zero net moment.
  EXPECT_NEAR(mx + (xs * p.ny - ys * p.nx), 0.0, 1e-14);
}

TEST(SmoothSegment, FrictionlessWorkEqualsBookedEnergyChange) {
  // The failing case, reproduced: depth 0.2 mm ~ the impact's deepest penetration
  // scale x 100, fixed polygon first. 20000 midpoint steps: the quadrature
  // error of a C1 energy along the path is O(h^2) ~ 1e-8 relative, far
  // below the 1e-5 bound; the averaged-normal law misses by > 1e-2.
  Real peak = 0, W = 0;
  const Real smooth = worst_work_energy_mismatch(smooth_law, 2e-4, 0, 0, 20000, &peak, &W);
  ASSERT_GT(peak, 0) << "the path never penetrated: the test would be vacuous";
  EXPECT_LT(smooth, 1e-5);
  EXPECT_LT(std::abs(W) / peak, 1e-5) << "net work over a path that starts and ends outside";
  const Real averaged = worst_work_energy_mismatch(averaged_normal_law, 2e-4, 0, 0, 20000);
  EXPECT_GT(averaged, 1e-2) << "the former law is expected to be non-conservative (the defect reproduced)";
  std::printf("work-energy mismatch / peak energy: smooth %.3e, averaged normal %.3e\n", smooth, averaged);
}

TEST(SmoothSegment, WorkEqualsEnergyWithMovingDeformingMaster) {
  // The master turns by 0.3 rad (the node crosses extra vertices) and breathes
  // by 1e-3 while the node slides: the work of all forces (node and master
  // vertices) still equals the booked energy change, since the force is the
  // exact gradient with respect to every coordinate it depends on.
  Real peak = 0;
  const Real smooth = worst_work_energy_mismatch(smooth_law, 2e-4, 0.3, 1e-3, 20000, &peak);
  ASSERT_GT(peak, 0);
  EXPECT_LT(smooth, 1e-5);
}

}  // namespace
}  // namespace granfem
