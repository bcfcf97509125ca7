// Grid broad phase: the candidate list equals the brute-force set of
// (node, other body's segment) pairs within the skin, also across a periodic
// x boundary; distant bodies give no candidates; the list is rebuilt only
// after some node moved more than half the skin.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "solver/contact/broad_phase_grid.hpp"
#include "solver/contact/contact_system.hpp"
#include "solver/contact/node_to_segment.hpp"
#include "solver/mesh/structured_mesh.hpp"

namespace granfem {
namespace {

Model scattered_blocks(bool periodic, std::uint64_t seed) {
  Model m;
  m.materials = {LinearElastic{}};
  m.periodic_x = periodic;
  m.x_min = 0;
  m.x_max = 0.02;
  std::mt19937_64 rng(seed);
  auto u = [&](Real lo, Real hi) { return lo + (hi - lo) * static_cast<Real>(rng() >> 11) * 0x1.0p-53; };
  for (int b = 0; b < 40; ++b) {
    RectangleMeshSpec r;
    r.lx = 1e-3;
    r.ly = 1e-3;
    r.nx = 2;
    r.ny = 2;
    // Some blocks straddle x_max in the periodic case (unwrapped coordinates).
    r.x0 = u(0, 0.0205);
    r.y0 = u(0, 0.006);
    add_rectangle_body(m, r);
  }
  return m;
}

using PairSet = std::set<std::tuple<Index, Index>>;  // (boundary node, segment)

PairSet brute_force(const Model& m, const BoundarySurface& s, Real skin) {
  PairSet out;
  const Real period = m.x_max - m.x_min;
  for (Index bn = 0; bn < s.n_nodes(); ++bn)
    for (Index g = 0; g < s.n_segments(); ++g) {
      const Index nd = s.node[bn];
      if (s.seg_body[g] == m.nodes.body[nd]) continue;
      Real x = m.nodes.x[nd];
      const Index a = s.seg_a[g], b = s.seg_b[g];
      if (m.periodic_x) x -= period * std::round((x - 0.5 * (m.nodes.x[a] + m.nodes.x[b])) / period);
      if (distance_to_segment(x, m.nodes.y[nd], m.nodes.x[a], m.nodes.y[a], m.nodes.x[b], m.nodes.y[b]) <= skin)
        out.insert({bn, g});
    }
  return out;
}

void expect_grid_equals_brute_force(bool periodic) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Model m = scattered_blocks(periodic, seed);
    const BoundarySurface s = extract_boundary(m, 0.1);
    const Real skin = 2e-4;
    BroadPhaseGrid grid;
    SegmentCandidates c;
    grid.build(m, s, skin, c);
    PairSet got;
    for (Index i = 0; i < c.n_slots(); ++i) {
      if (i > 0) {  // sorted by (node, body), each slot's segments ascending
        EXPECT_TRUE(std::make_pair(c.slot_node[i - 1], c.slot_body[i - 1]) <
                    std::make_pair(c.slot_node[i], c.slot_body[i]));
      }
      for (Index k = c.slot_begin[i]; k < c.slot_begin[i + 1]; ++k) {
        EXPECT_EQ(s.seg_body[c.item[k]], c.slot_body[i]);
        if (k > c.slot_begin[i]) {
          EXPECT_LT(c.item[k - 1], c.item[k]);
        }
        got.insert({c.slot_node[i], c.item[k]});
      }
    }
    const PairSet want = brute_force(m, s, skin);
    EXPECT_GT(want.size(), 0u) << "the scene has no close pairs: the comparison would be empty";
    EXPECT_EQ(got, want) << "seed " << seed << (periodic ? " periodic" : "");
  }
}

TEST(BroadPhaseGrid, CandidatesEqualBruteForceWithinSkin) { expect_grid_equals_brute_force(false); }
TEST(BroadPhaseGrid, CandidatesEqualBruteForceAcrossPeriodicBoundary) { expect_grid_equals_brute_force(true); }

TEST(BroadPhaseGrid, DistantBodiesProduceNoCandidates) {
  Model m;
  m.materials = {LinearElastic{}};
  for (int b = 0; b < 5; ++b) {
    RectangleMeshSpec r;
    r.lx = 1e-3;
    r.ly = 1e-3;
    r.nx = 2;
    r.ny = 2;
    r.x0 = b * 5e-3;  // 4 mm apart, skin 0.2 mm
    add_rectangle_body(m, r);
  }
  const BoundarySurface s = extract_boundary(m, 0.1);
  BroadPhaseGrid grid;
  SegmentCandidates c;
  grid.build(m, s, 2e-4, c);
  EXPECT_EQ(c.n_slots(), 0);
  EXPECT_EQ(grid.stats().n_candidate_pairs, 0);
}

TEST(ContactSystemBroadPhase, RebuildsOnlyAfterHalfTheSkin) {
  Model m;
  m.materials = {LinearElastic{}};
  for (int b = 0; b < 2; ++b) {
    RectangleMeshSpec r;
    r.lx = 1e-3;
    r.ly = 1e-3;
    r.nx = 2;
    r.ny = 2;
    r.x0 = b * 1.1e-3;
    add_rectangle_body(m, r);
  }
  ContactSettings cs;
  cs.skin = 1e-4;
  ContactSystem contact(m, cs);
  Real e = 0, f = 0, d = 0, w = 0;
  contact.add_forces(m, 1e-8, e, f, d, w);
  EXPECT_EQ(contact.stats().broad_phase_rebuilds, 1);  // the first call builds
  auto move_body1 = [&](Real dx) {
    for (Index i = m.bodies[1].node_begin; i < m.bodies[1].node_end; ++i) m.nodes.x[i] += dx;
  };
  move_body1(-0.45e-4);  // 0.45 skin: the list is still complete
  contact.add_forces(m, 1e-8, e, f, d, w);
  EXPECT_EQ(contact.stats().broad_phase_rebuilds, 1);
  move_body1(-0.1e-4);  // 0.55 skin since the build: rebuild
  contact.add_forces(m, 1e-8, e, f, d, w);
  EXPECT_EQ(contact.stats().broad_phase_rebuilds, 2);
  contact.add_forces(m, 1e-8, e, f, d, w);
  EXPECT_EQ(contact.stats().broad_phase_rebuilds, 2);
}

}  // namespace
}  // namespace granfem
