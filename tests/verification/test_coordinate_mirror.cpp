// The coordinate mirror of the quad4_1pt AVX-512 kernel: where the
// CPU has AVX-512 the element pass reads (x, y) pairs that the fused node pass
// writes beside the separate x and y arrays. It is a copy, so a run must have
// the bits of the run without it, through every event that writes positions
// outside the fused pass: prescribed nodes, the periodic wrap, ledger steps,
// contact, and grains put to sleep and woken. And a position changed behind
// the solver's back (without invalidate_forces) must stop the run, not be
// silently ignored.
//
// Also here: the AVX-512 quad4_1pt kernel against the portable one, bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "solver/activity/activity_manager.hpp"
#include "solver/core/errors.hpp"
#include "solver/core/simd_avx512.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "tests/verification/contact_test_support.hpp"

namespace granfem {
namespace {

using namespace contact_test;

bool same_bits(const std::vector<Real>& a, const std::vector<Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0;
}

// A periodic cell 50 mm long: disk 0 flies at 30 m/s across the seam into
// disk 1; disk 2 bounces on the bottom wall (which slides at 0.7 m/s); a strip
// clamped at its left end is pulled at its right end (prescribed nodes).
Model mirror_scene() {
  Model m = steel_model();
  m.periodic_x = true;
  m.x_min = 0;
  m.x_max = 0.05;
  const Real R = round_outer_radius(grain_area, 16);
  add_disk(m, 0.045, 0.02, 30.0, 0.0);
  add_disk(m, 0.012, 0.02, -10.0, 0.0);
  add_disk(m, 0.03, R + 2e-6, 0.0, -1.0);
  RectangleMeshSpec s;
  s.x0 = 0.015;
  s.y0 = 0.03;
  s.lx = 0.01;
  s.ly = 1e-3;
  s.nx = 10;
  s.ny = 2;
  const Index strip = add_rectangle_body(m, s);
  const Index n0 = m.bodies[strip].node_begin;
  for (Index j = 0; j <= s.ny; ++j) {
    PrescribedVelocity left, right;
    left.node = n0 + j * (s.nx + 1);
    left.fix_x = left.fix_y = true;
    right.node = n0 + j * (s.nx + 1) + s.nx;
    right.fix_x = true;
    right.vx = 0.5;
    m.prescribed.push_back(left);
    m.prescribed.push_back(right);
  }
  m.walls = {floor_wall(0.7)};
  return m;
}

struct MirrorRun {
  Model model;
  Step mirror_passes = 0;
  Index wakes = 0, sleeps = 0;
  Real min_x0 = 1e9;  // disk 0's smallest centroid x after it started (the wrap)
  Index max_pairs = 0;
};

MirrorRun run_scene(bool mirror, bool activity, Step steps) {
  MirrorRun r;
  r.model = mirror_scene();
  SolverSettings ss;
  ss.threads = 1;
  ss.energy_check_interval = 7;  // ledger steps (not fused) among the fused ones
  ss.coordinate_mirror = mirror;
  ss.activity.enabled = activity;
  ss.activity.check_interval = 20;
  ContactSettings cs;
  cs.friction.push_back({0, 0, {0.3, 0.3, 0}});
  cs.friction.push_back({0, 1, {0.3, 0.3, 0}});
  ExplicitSolver solver(r.model, ss, cs);
  for (Step k = 0; k < steps; ++k) {
    solver.step();
    Real cx, cy;
    solver.body_centroid(0, cx, cy);
    r.min_x0 = std::min(r.min_x0, cx);
  }
  solver.sync_quiescent_nodes();
  r.mirror_passes = solver.mirror_element_passes();
  r.max_pairs = solver.contact()->stats().max_active_pairs;
  if (solver.activity()) {
    r.wakes = solver.activity()->n_wakes();
    r.sleeps = solver.activity()->n_deactivations();
  }
  return r;
}

void expect_same_state(const MirrorRun& a, const MirrorRun& b) {
  EXPECT_TRUE(same_bits(a.model.nodes.x, b.model.nodes.x));
  EXPECT_TRUE(same_bits(a.model.nodes.y, b.model.nodes.y));
  EXPECT_TRUE(same_bits(a.model.nodes.vx, b.model.nodes.vx));
  EXPECT_TRUE(same_bits(a.model.nodes.vy, b.model.nodes.vy));
}

constexpr Step kSteps = 6000;  // ~3.8e-4 s: disk 0 wraps (~1.7e-4 s) and hits disk 1

TEST(SolverMirror, GivesTheBitsOfTheSeparateArrays) {
  if (!cpu_has_avx512_loops()) GTEST_SKIP() << "no AVX-512 F/DQ: the mirror is never used";
  const MirrorRun with = run_scene(true, false, kSteps), without = run_scene(false, false, kSteps);
  // The preconditions: the mirror was read on most steps (6 of every 7 are
  // fused; the one after a ledger step reads the separate arrays), disk 0
  // crossed the seam, and contacts happened.
  EXPECT_GT(with.mirror_passes, kSteps * 2 / 3);
  EXPECT_EQ(without.mirror_passes, 0);
  EXPECT_LT(with.min_x0, 0.01);
  EXPECT_GT(with.max_pairs, 0);
  expect_same_state(with, without);
}

TEST(SolverMirror, GivesTheSameBitsWithGrainsAsleepAndWoken) {
  if (!cpu_has_avx512_loops()) GTEST_SKIP() << "no AVX-512 F/DQ: the mirror is never used";
  const MirrorRun with = run_scene(true, true, kSteps), without = run_scene(false, true, kSteps);
  EXPECT_GT(with.sleeps, 0);  // the preconditions: grains slept and woke
  EXPECT_GT(with.wakes, 0);
  EXPECT_GT(with.mirror_passes, 0);
  EXPECT_EQ(with.sleeps, without.sleeps);
  EXPECT_EQ(with.wakes, without.wakes);
  expect_same_state(with, without);
}

TEST(SolverMirror, APositionChangedWithoutInvalidateForcesStopsTheRun) {
  if (!cpu_has_avx512_loops()) GTEST_SKIP() << "no AVX-512 F/DQ: the mirror is never used";
  Model m = steel_model();
  add_disk(m, 0.0, 0.0, 1.0, 0.0);
  SolverSettings ss;
  ss.threads = 1;
  ExplicitSolver solver(m, ss);
  for (int k = 0; k < 3; ++k) solver.step();
  m.nodes.x[5] += 1e-6;  // behind the solver's back
  EXPECT_THROW(solver.step(), StabilityError);

  // Announced with invalidate_forces(), the same change is honoured: the run
  // goes on, with the bits of a run that never had the mirror.
  Model a = steel_model(), b = steel_model();
  add_disk(a, 0.0, 0.0, 1.0, 0.0);
  add_disk(b, 0.0, 0.0, 1.0, 0.0);
  SolverSettings off = ss;
  off.coordinate_mirror = false;
  ExplicitSolver sa(a, ss), sb(b, off);
  for (int k = 0; k < 3; ++k) {
    sa.step();
    sb.step();
  }
  a.nodes.x[5] += 1e-6;
  b.nodes.x[5] += 1e-6;
  sa.invalidate_forces();
  sb.invalidate_forces();
  for (int k = 0; k < 20; ++k) {
    sa.step();
    sb.step();
  }
  EXPECT_GT(sa.mirror_element_passes(), 10);
  EXPECT_TRUE(same_bits(a.nodes.x, b.nodes.x));
  EXPECT_TRUE(same_bits(a.nodes.vy, b.nodes.vy));
}

TEST(Quad4OnePoint, Avx512KernelHasThePortableBits) {
  // A distorted 7 x 5 plate (35 elements: four blocks of 8 and a tail of 3),
  // deformed by a non-affine field (so every strain, rotation and hourglass
  // term is non-zero), over [0, 35) and [2, 35): the corner forces of the
  // AVX-512 kernel reading (x, y) pairs have the bits of the portable kernel's.
  // Any change of operation order (an FMA, a reassociated sum) shows in the bits.
  Model m = steel_model();
  RectangleMeshSpec s;
  s.lx = 4.2e-3;
  s.ly = 3e-3;
  s.nx = 7;
  s.ny = 5;
  s.distortion = 0.2;
  add_rectangle_body(m, s);
  const ElementReference r =
      build_element_reference(m.blocks[0], m.nodes, std::get<LinearElastic>(m.materials[0]), m.plane, m.thickness, 0.1);
  const Index nn = m.nodes.n_nodes();
  std::vector<Real> x = m.nodes.x, y = m.nodes.y, xy(2 * nn);
  for (Index i = 0; i < nn; ++i) {
    x[i] += 1e-5 * std::sin(3e3 * m.nodes.y0[i]) + 2e-4 * m.nodes.y0[i];
    y[i] += 1e-5 * std::cos(2e3 * m.nodes.x0[i] * m.nodes.y0[i] * 1e3);
    xy[2 * i] = x[i];
    xy[2 * i + 1] = y[i];
  }
  for (Index begin : {0, 2}) {
    std::vector<Real> portable(2 * 4 * r.n, 0.0), avx(portable.size(), 0.0);
    EXPECT_EQ(element_forces(r, x.data(), y.data(), begin, r.n, portable.data(), nullptr), 0);
    const int bad = quad4_1pt_forces_from_pairs(r, xy.data(), begin, r.n, avx.data());
    if (bad < 0) GTEST_SKIP() << "no AVX-512 F/DQ on this CPU";
    EXPECT_EQ(bad, 0);
    EXPECT_TRUE(same_bits(portable, avx)) << "begin " << begin;
    Real fmax = 0;
    for (Real f : portable) fmax = std::max(fmax, std::abs(f));
    EXPECT_GT(fmax, 1.0);  // the precondition: the field stresses the plate [N]
  }
  // An inverted element in a vector lane is reported, as by the portable kernel.
  const Index e = 5, a = r.conn[2 * r.n + e], c = r.conn[e];
  std::swap(xy[2 * a], xy[2 * c]);
  std::swap(xy[2 * a + 1], xy[2 * c + 1]);
  std::vector<Real> cf(2 * 4 * r.n);
  EXPECT_EQ(quad4_1pt_forces_from_pairs(r, xy.data(), 0, r.n, cf.data()), 1);
}

}  // namespace
}  // namespace granfem
