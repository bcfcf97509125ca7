// The node -> corner gather of the deterministic assembly (node_corner_map.hpp,
// central_difference.hpp): the padded fixed-width form must sum exactly what the
// CSR lists hold, in the same order (so the bits are the CSR loop's), and a mesh
// with a node of more corners than the padded width must fall back to the CSR.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/outline_mesh.hpp"
#include "solver/model/node_corner_map.hpp"
#include "solver/time/central_difference.hpp"

namespace granfem {
namespace {

// The node arrays of a pass over these vectors (xy: the coordinate mirror, or none).
NodeArrays arrays(std::vector<Real>& fx, std::vector<Real>& fy, std::vector<Real>& inv_mass, std::vector<Real>& vx,
                  std::vector<Real>& vy, std::vector<Real>& x, std::vector<Real>& y) {
  return NodeArrays{.fx = fx.data(),
                    .fy = fy.data(),
                    .inv_mass = inv_mass.data(),
                    .vx = vx.data(),
                    .vy = vy.data(),
                    .x = x.data(),
                    .y = y.data()};
}
NodeArrays arrays(std::vector<Real>& fx, std::vector<Real>& fy, std::vector<Real>& inv_mass, std::vector<Real>& vx,
                  std::vector<Real>& vy, std::vector<Real>& x, std::vector<Real>& y, std::vector<Real>& xy) {
  NodeArrays a = arrays(fx, fy, inv_mass, vx, vy, x, y);
  a.xy = xy.data();
  return a;
}

// Component-major connectivity [a * n + e] of a mesh given element-major.
std::vector<Index> component_major(const std::vector<Index>& em, int npe) {
  const Index n = static_cast<Index>(em.size()) / npe;
  std::vector<Index> cm(em.size());
  for (Index e = 0; e < n; ++e)
    for (int a = 0; a < npe; ++a) cm[a * n + e] = em[e * npe + a];
  return cm;
}

// Random corner forces over several decades (so that any change of the
// summation order would show in the bits); the zero slot stays 0.
std::vector<Real> random_corners(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Real> c(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    c[k] = (static_cast<Real>(rng() >> 11) * 0x1.0p-53 - 0.5) * std::ldexp(1.0, static_cast<int>(rng() % 40) - 20);
  return c;
}

// The reference: the CSR lists summed in their stored order.
void csr_sum(const NodeCornerMap& m, const std::vector<Real>& c, std::vector<Real>& f) {
  f.assign(m.n_nodes(), 0.0);
  for (Index i = 0; i < m.n_nodes(); ++i)
    for (Index k = m.offset[i]; k < m.offset[i + 1]; ++k) f[i] += c[m.corner[k]];
}

// The solver's corner layout: (fx, fy) pairs, slot s at [2 s], [2 s + 1].
std::vector<Real> interleave(const std::vector<Real>& cx, const std::vector<Real>& cy) {
  std::vector<Real> c(2 * cx.size());
  for (std::size_t k = 0; k < cx.size(); ++k) {
    c[2 * k] = cx[k];
    c[2 * k + 1] = cy[k];
  }
  return c;
}

bool same_bits(Real a, Real b) {
  // +0 and -0 may differ (the padding adds +0.0 to a sum of -0): compare values
  // for zeros, bits otherwise.
  if (a == 0 && b == 0) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(NodeCornerMap, PaddedGatherOfAnOGridDiskHasTheCsrBits) {
  // The O-grid disk mixes nodes of 2, 3 and 4 corners: the padded form exists
  // and must reproduce the CSR sums bit for bit.
  const GrainMesh g = mesh_round(4.5e-5, 2);
  ASSERT_EQ(g.nodes_per_element, 4);
  const std::vector<Index> conn = component_major(g.conn, 4);
  const NodeCornerMap m = build_node_corner_map(static_cast<Index>(g.x.size()), {&conn}, {0});
  ASSERT_FALSE(m.padded.empty());
  int valence_seen[5] = {0, 0, 0, 0, 0};
  for (Index i = 0; i < m.n_nodes(); ++i) ++valence_seen[m.offset[i + 1] - m.offset[i]];
  EXPECT_GT(valence_seen[2], 0);  // the precondition of this test: mixed valences
  EXPECT_GT(valence_seen[3], 0);
  EXPECT_GT(valence_seen[4], 0);

  const std::vector<Real> cx = random_corners(conn.size(), 1), cy = random_corners(conn.size(), 2);
  const std::vector<Real> cf = interleave(cx, cy);
  std::vector<Real> rx, ry;
  csr_sum(m, cx, rx);
  csr_sum(m, cy, ry);
  std::vector<Real> fx(m.n_nodes(), 0.0), fy(m.n_nodes(), 0.0);
  gather_corner_forces(0, m.n_nodes(), m, cf.data(), false, fx.data(), fy.data());
  for (Index i = 0; i < m.n_nodes(); ++i) {
    EXPECT_TRUE(same_bits(fx[i], rx[i])) << "node " << i;
    EXPECT_TRUE(same_bits(fy[i], ry[i])) << "node " << i;
  }

  // The fused pass (gather + undamped update) gives the bits of the two
  // separate passes, with and without accumulated (contact) forces.
  for (bool accumulate : {false, true}) {
    const Index n = m.n_nodes();
    std::vector<Real> ax(n), ay(n), vx(n), vy(n), x(n), y(n), im(n);
    std::mt19937_64 rng(3);
    for (Index i = 0; i < n; ++i) {
      ax[i] = 1e-3 * static_cast<Real>(rng() % 1000);
      ay[i] = -1e-3 * static_cast<Real>(rng() % 1000);
      vx[i] = 1e-2 * static_cast<Real>(rng() % 100);
      vy[i] = 1e-2 * static_cast<Real>(rng() % 100);
      x[i] = g.x[i];
      y[i] = g.y[i];
      im[i] = 1e6 + static_cast<Real>(rng() % 1000);
    }
    const CentralDifferenceCoefficients k = central_difference_coefficients(7e-8, 0);
    std::vector<Real> fx2 = ax, fy2 = ay, vx2 = vx, vy2 = vy, x2 = x, y2 = y;
    gather_corner_forces(0, n, m, cf.data(), accumulate, ax.data(), ay.data());
    central_difference_update(0, n, k, arrays(ax, ay, im, vx, vy, x, y));
    gather_and_update(0, n, m, cf.data(), accumulate, k, arrays(fx2, fy2, im, vx2, vy2, x2, y2));
    for (Index i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(vx2[i], vx[i]) && same_bits(vy2[i], vy[i])) << "node " << i;
      EXPECT_TRUE(same_bits(x2[i], x[i]) && same_bits(y2[i], y[i])) << "node " << i;
    }
  }
}

TEST(GatherAndUpdate, Avx512LoopHasThePortableBits) {
  // The intrinsics loop (8 nodes per iteration, corner pairs loaded 16 bytes at
  // a time) against the portable one on the O-grid disk: every velocity,
  // position and force the same bits, with and without accumulated forces, and
  // over node ranges whose length is not a multiple of 8 (the tail). Any change
  // of operation order (a fused multiply-add, the corners summed in another
  // order) shows in the bits.
  const GrainMesh g = mesh_round(4.5e-5, 2);
  const std::vector<Index> conn = component_major(g.conn, 4);
  const Index n = static_cast<Index>(g.x.size());
  const NodeCornerMap m = build_node_corner_map(n, {&conn}, {0});
  ASSERT_FALSE(m.padded.empty());
  ASSERT_GT(n, 16);
  const std::vector<Real> cf = interleave(random_corners(conn.size(), 5), random_corners(conn.size(), 6));
  const CentralDifferenceCoefficients k = central_difference_coefficients(7e-8, 0);
  for (bool accumulate : {false, true})
    for (Index begin : {0, 3}) {
      std::vector<Real> f(n), vx(n), vy(n), x(g.x), y(g.y), im(n);
      std::mt19937_64 rng(7);
      for (Index i = 0; i < n; ++i) {
        f[i] = 1e-3 * static_cast<Real>(rng() % 1000);
        vx[i] = 1e-2 * static_cast<Real>(rng() % 100);
        vy[i] = -1e-2 * static_cast<Real>(rng() % 100);
        im[i] = 1e6 + static_cast<Real>(rng() % 1000);
      }
      std::vector<Real> fx1 = f, fy1 = f, vx1 = vx, vy1 = vy, x1 = x, y1 = y, fx2 = f, fy2 = f;
      const int bad_p = gather_and_update_padded_portable(begin, n, m, cf.data(), accumulate, k,
                                                          arrays(fx1, fy1, im, vx1, vy1, x1, y1));
      const int bad_v =
          gather_and_update_padded_avx512(begin, n, m, cf.data(), accumulate, k, arrays(fx2, fy2, im, vx, vy, x, y));
      if (bad_v < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
      EXPECT_EQ(bad_p, 0);
      EXPECT_EQ(bad_v, 0);
      for (Index i = 0; i < n; ++i) {
        EXPECT_TRUE(same_bits(vx1[i], vx[i]) && same_bits(vy1[i], vy[i])) << "node " << i;
        EXPECT_TRUE(same_bits(x1[i], x[i]) && same_bits(y1[i], y[i])) << "node " << i;
        EXPECT_TRUE(same_bits(fx1[i], fx2[i]) && same_bits(fy1[i], fy2[i])) << "node " << i;
      }
    }
}

TEST(GatherAndUpdate, Avx512LoopWritesAndChecksTheCoordinateMirror) {
  // With the mirror, both loops store the new positions as (x, y) pairs (same
  // bits) and report (value 2) a pair that was not the starting position, in a
  // vector lane (node 3) and in the tail (the last node).
  const GrainMesh g = mesh_round(4.5e-5, 2);
  const std::vector<Index> conn = component_major(g.conn, 4);
  const Index n = static_cast<Index>(g.x.size());
  ASSERT_NE(n % 8, 0);  // the precondition: a tail
  const NodeCornerMap m = build_node_corner_map(n, {&conn}, {0});
  const std::vector<Real> cf = interleave(random_corners(conn.size(), 8), random_corners(conn.size(), 9));
  const CentralDifferenceCoefficients k = central_difference_coefficients(7e-8, 0);
  for (Index stale : {Index(-1), Index(3), n - 1}) {
    std::vector<Real> xy0(2 * static_cast<size_t>(n));
    for (Index i = 0; i < n; ++i) {
      xy0[2 * i] = g.x[i];
      xy0[2 * i + 1] = g.y[i];
    }
    if (stale >= 0) xy0[2 * stale + 1] += 1e-9;
    std::vector<Real> f1(n, 0.0), f2 = f1, vx1(n, 0.1), vy1(n, 0.0), x1(g.x), y1(g.y), im(n, 1e6);
    std::vector<Real> fx2 = f1, fy2 = f1, vx2 = vx1, vy2 = vy1, x2 = x1, y2 = y1, xy1 = xy0, xy2 = xy0;
    const int p = gather_and_update_padded_portable(0, n, m, cf.data(), false, k,
                                                    arrays(f1, f2, im, vx1, vy1, x1, y1, xy1), true);
    const int v = gather_and_update_padded_avx512(0, n, m, cf.data(), false, k,
                                                  arrays(fx2, fy2, im, vx2, vy2, x2, y2, xy2), true);
    if (v < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
    EXPECT_EQ(p, stale >= 0 ? 2 : 0) << "stale node " << stale;
    EXPECT_EQ(v, stale >= 0 ? 2 : 0) << "stale node " << stale;
    for (Index i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(xy1[2 * i], x1[i]) && same_bits(xy1[2 * i + 1], y1[i])) << "node " << i;
      EXPECT_TRUE(same_bits(xy2[2 * i], xy1[2 * i]) && same_bits(xy2[2 * i + 1], xy1[2 * i + 1])) << "node " << i;
    }
  }
}

TEST(GatherAndUpdate, Avx512LoopReportsANonFiniteNode) {
  // An infinite corner force in any lane (here the 6th node of the first block
  // of 8) must be reported, as the portable loop's finiteness test does.
  const GrainMesh g = mesh_round(4.5e-5, 2);
  const std::vector<Index> conn = component_major(g.conn, 4);
  const Index n = static_cast<Index>(g.x.size());
  const NodeCornerMap m = build_node_corner_map(n, {&conn}, {0});
  std::vector<Real> cf(2 * (conn.size() + 1), 0.0);
  cf[2 * m.padded[5]] = std::numeric_limits<Real>::infinity();
  const CentralDifferenceCoefficients k = central_difference_coefficients(7e-8, 0);
  std::vector<Real> fx(n, 0.0), fy(n, 0.0), vx(n, 0.0), vy(n, 0.0), x(g.x), y(g.y), im(n, 1.0);
  const int bad = gather_and_update_padded_avx512(0, n, m, cf.data(), false, k, arrays(fx, fy, im, vx, vy, x, y));
  if (bad < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
  EXPECT_NE(bad, 0);
  std::vector<Real> fx1(n, 0.0), fy1(n, 0.0), vx1(n, 0.0), vy1(n, 0.0), x1(g.x), y1(g.y);
  EXPECT_NE(gather_and_update_padded_portable(0, n, m, cf.data(), false, k, arrays(fx1, fy1, im, vx1, vy1, x1, y1)), 0);
}

// n triangles around one centre node 0 (valence n), rim nodes 1..n.
NodeCornerMap fan_map(Index n, std::vector<Index>& conn) {
  std::vector<Index> em;
  for (Index k = 0; k < n; ++k) em.insert(em.end(), {0, 1 + k, 1 + (k + 1) % n});
  conn = component_major(em, 3);
  return build_node_corner_map(n + 1, {&conn}, {0});
}

// The gather over every node of a fan has the CSR's bits.
void expect_fan_gather_has_csr_bits(const NodeCornerMap& m, const std::vector<Index>& conn) {
  const std::vector<Real> cx = random_corners(conn.size(), 4);
  std::vector<Real> rx, fx(m.n_nodes(), 0.0), fy(m.n_nodes(), 0.0);
  csr_sum(m, cx, rx);
  const std::vector<Real> cf = interleave(cx, cx);
  gather_corner_forces(0, m.n_nodes(), m, cf.data(), false, fx.data(), fy.data());
  for (Index i = 0; i < m.n_nodes(); ++i) EXPECT_TRUE(same_bits(fx[i], rx[i])) << "node " << i;
}

TEST(NodeCornerMap, ANodeOfSixCornersGetsTheWidePaddedForm) {
  // Valence 6 (an unstructured mesh's interior node) > 4: the map pads every
  // node to 8 slots, and the gather keeps the CSR's bits.
  std::vector<Index> conn;
  const NodeCornerMap m = fan_map(6, conn);
  EXPECT_EQ(m.offset[1] - m.offset[0], 6);
  EXPECT_EQ(m.padded_width, NodeCornerMap::kWidePaddedWidth);
  EXPECT_EQ(m.padded.size(), static_cast<std::size_t>(NodeCornerMap::kWidePaddedWidth) * 7);
  expect_fan_gather_has_csr_bits(m, conn);
}

TEST(NodeCornerMap, ANodeOfNineCornersFallsBackToTheCsr) {
  // Valence 9 > the wide padded width: no padded form; the gather (CSR path)
  // still sums every corner.
  std::vector<Index> conn;
  const NodeCornerMap m = fan_map(9, conn);
  EXPECT_TRUE(m.padded.empty());
  EXPECT_EQ(m.padded_width, 0);
  expect_fan_gather_has_csr_bits(m, conn);
}

TEST(GatherAndUpdate, WidePaddedAvx512LoopHasThePortableBits) {
  // The 8-wide padded loops on an unstructured (Gmsh) quad mesh, whose nodes
  // have 2 to 5 or 6 corners: AVX-512 and portable agree bit for bit.
  const Outline star = normalise_outline({{1, 0}, {0.3, 0.3}, {0, 1}, {-0.3, 0.3}, {-1, 0}, {-0.3, -0.3}, {0, -1},
                                          {0.3, -0.3}},
                                         4.5e-5);
  const GrainMesh g = mesh_outline(star, 4e-4, true, "star");
  const std::vector<Index> conn = component_major(g.conn, 4);
  const Index n = static_cast<Index>(g.x.size());
  const NodeCornerMap m = build_node_corner_map(n, {&conn}, {0});
  ASSERT_EQ(m.padded_width, NodeCornerMap::kWidePaddedWidth);  // the precondition: some node of > 4 corners
  const std::vector<Real> cf = interleave(random_corners(conn.size(), 5), random_corners(conn.size(), 6));
  const CentralDifferenceCoefficients k = central_difference_coefficients(7e-8, 0);
  for (bool accumulate : {false, true}) {
    std::vector<Real> f(n, 0.5), vx(n, 0.1), vy(n, -0.2), x(g.x), y(g.y), im(n, 1e6);
    std::vector<Real> fx1 = f, fy1 = f, vx1 = vx, vy1 = vy, x1 = x, y1 = y, fx2 = f, fy2 = f;
    const int bad_p = gather_and_update_padded_portable(3, n, m, cf.data(), accumulate, k,
                                                        arrays(fx1, fy1, im, vx1, vy1, x1, y1));
    const int bad_v =
        gather_and_update_padded_avx512(3, n, m, cf.data(), accumulate, k, arrays(fx2, fy2, im, vx, vy, x, y));
    if (bad_v < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
    EXPECT_EQ(bad_p, 0);
    EXPECT_EQ(bad_v, 0);
    for (Index i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(vx1[i], vx[i]) && same_bits(vy1[i], vy[i])) << "node " << i;
      EXPECT_TRUE(same_bits(x1[i], x[i]) && same_bits(y1[i], y[i])) << "node " << i;
      EXPECT_TRUE(same_bits(fx1[i], fx2[i]) && same_bits(fy1[i], fy2[i])) << "node " << i;
    }
  }
}

}  // namespace
}  // namespace granfem
