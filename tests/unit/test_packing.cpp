// Packing: deterministic for a seed, free of overlap (grain-grain, grain-wall,
// grain-asperity), dense targets reachable by the shaken lattice, impossible
// targets refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/packing.hpp"
#include "solver/scene/random_stream.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {
namespace {

constexpr Real paper_area = 4.516e-5;  // [m^2]

PackingShape round_shape() {
  const GrainMesh m = mesh_round(paper_area, 1);
  return {mesh_boundary_corners(m), mesh_bounding_radius(m), true};
}

PackingShape polygon_shape(const GrainMesh& m) { return {mesh_boundary_corners(m), mesh_bounding_radius(m), false}; }

PackingRegion paper_cell() {
  PackingRegion r;
  r.length = 0.3048;
  r.gap = 0.04318;
  r.periodic_x = true;
  return r;
}

// Every grain inside y in [gap_min, gap - gap_min] (by its outline corners)
// and clear of every obstacle and other grain by at least min_gap.
void expect_overlap_free(const std::vector<PackingShape>& shapes, const PackingRegion& region,
                         const std::vector<PlacedGrain>& grains, Real min_gap) {
  // Clearance is checked by the same exact test that placed them, so it must
  // hold to rounding: allow 1e-9 of the gap (floating point in the
  // transforms), no more.
  const Real tol = 1e-9 * min_gap;
  EXPECT_GE(min_clearance(shapes, grains, region.periodic_x ? region.length : 0), min_gap - tol);
  for (const auto& g : grains) {
    const auto& s = shapes[g.kind];
    const Real c = std::cos(g.angle), sn = std::sin(g.angle);
    for (const auto& p : s.outline) {
      const Real y = g.y + sn * p[0] + c * p[1];
      EXPECT_GE(y, min_gap - tol);
      EXPECT_LE(y, region.gap - min_gap + tol);
    }
    for (const auto& o : region.obstacles) {
      Real dx = o.x - g.x;
      if (region.periodic_x) dx -= region.length * std::round(dx / region.length);
      // Round grains: circles; polygons: their corners' bounding circle is a
      // conservative lower bound only, so test corners against the disk.
      if (s.round) {
        EXPECT_GE(std::hypot(dx, o.y - g.y) - o.r - s.bound_radius, min_gap - tol);
      } else {
        for (const auto& p : s.outline) {
          const Real x = g.x + c * p[0] - sn * p[1], y = g.y + sn * p[0] + c * p[1];
          Real ddx = o.x - x;
          if (region.periodic_x) ddx -= region.length * std::round(ddx / region.length);
          EXPECT_GE(std::hypot(ddx, o.y - y) - o.r, min_gap - tol);
        }
      }
    }
  }
}

TEST(RandomStream, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is
  // 9981545732273789042 on every conforming library; our mappings on top are
  // plain arithmetic, so a seed gives the same scene everywhere.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  // uniform01 uses the top 53 bits: exact multiples of 2^-53 in [0, 1).
  RandomStream r(1, stream_packing);
  for (int i = 0; i < 1000; ++i) {
    const Real u = r.uniform01();
    ASSERT_GE(u, 0);
    ASSERT_LT(u, 1);
    EXPECT_EQ(u * 0x1.0p53, std::floor(u * 0x1.0p53));
  }
  // below(n) covers [0, n) and nothing else.
  std::vector<int> hits(7, 0);
  for (int i = 0; i < 7000; ++i) hits[r.below(7)]++;
  for (int h : hits) EXPECT_GT(h, 800);  // expected 1000, sd 29: 800 is 7 sd below
  // Streams of one seed differ; the same (seed, stream) repeats.
  RandomStream a(5, stream_kinds), b(5, stream_velocities), c(5, stream_kinds);
  const std::uint64_t xa = a.next();
  EXPECT_NE(xa, b.next());
  EXPECT_EQ(xa, c.next());
}

TEST(Packing, SameSeedSamePackingBitwise) {
  const std::vector<PackingShape> shapes = {round_shape()};
  const std::vector<Index> kinds(52, 0);
  PackingSpec spec;
  spec.seed = 7;
  const auto a = pack_grains(shapes, kinds, paper_cell(), spec, 7.6e-5);
  const auto b = pack_grains(shapes, kinds, paper_cell(), spec, 7.6e-5);
  ASSERT_EQ(a.grains.size(), 52u);
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    EXPECT_EQ(a.grains[i].x, b.grains[i].x);
    EXPECT_EQ(a.grains[i].y, b.grains[i].y);
  }
  spec.seed = 8;
  const auto c = pack_grains(shapes, kinds, paper_cell(), spec, 7.6e-5);
  EXPECT_NE(a.grains[0].x, c.grains[0].x);  // another seed, another packing
}

TEST(Packing, PapersFiftyTwoRoundGrainsAreOverlapFree) {
  const std::vector<PackingShape> shapes = {round_shape()};
  const std::vector<Index> kinds(52, 0);
  const auto r = pack_grains(shapes, kinds, paper_cell(), PackingSpec{}, 7.6e-5);
  EXPECT_EQ(r.method, "random_sequential");
  expect_overlap_free(shapes, paper_cell(), r.grains, 7.6e-5);
}

TEST(Packing, MixedShapesWithRandomOrientationAreOverlapFree) {
  std::vector<PackingShape> shapes = {round_shape(), polygon_shape(mesh_diamond(paper_area, pi / 3, 1, false)),
                                      polygon_shape(mesh_triangle(paper_area, 1, false)),
                                      polygon_shape(mesh_rectangle(paper_area, 3, 1e-3, false))};
  std::vector<Index> kinds;
  for (int i = 0; i < 120; ++i) kinds.push_back(i % 4);
  PackingRegion region = paper_cell();
  region.obstacles = {{0.01, 0, 0.0038}, {0.02, 0, 0.0038}, {0.1, 0.04318, 0.0038}};
  const auto r = pack_grains(shapes, kinds, region, PackingSpec{}, 5e-5);
  ASSERT_EQ(r.grains.size(), kinds.size());
  bool rotated = false;
  for (const auto& g : r.grains) rotated = rotated || (g.kind != 0 && g.angle != 0);
  EXPECT_TRUE(rotated);
  expect_overlap_free(shapes, region, r.grains, 5e-5);
}

TEST(Packing, ExactPolygonTestAllowsCloserThanBoundingCircles) {
  // Two long rectangles side by side, parallel: their bounding circles
  // overlap but the rectangles keep a clearance; the exact test must say so.
  const PackingShape s = polygon_shape(mesh_rectangle(paper_area, 4, 1e-3, false));
  const Real half_short = std::sqrt(paper_area / 4) / 2;
  PlacedGrain a{0, 0, 0, 0}, b{0, 2 * half_short + 1e-4, 0, 0};
  EXPECT_TRUE(grains_clear(s, a, s, b, 0.9e-4, 0));
  EXPECT_FALSE(grains_clear(s, a, s, b, 1.1e-4, 0));
  b.angle = pi / 2;                                 // crossed: they overlap
  EXPECT_FALSE(grains_clear(s, a, s, b, 1e-9, 0));  // (clearance exactly 0 counts as touching, not overlap)
}

TEST(Packing, PeriodicImagesAreSeen) {
  const PackingShape s = round_shape();
  const Real r = s.bound_radius;
  PlacedGrain a{0.001, 0.02, 0, 0}, b{0.3048 - 0.001, 0.02, 0, 0};  // 2 mm apart through x = 0
  EXPECT_FALSE(grains_clear(s, a, s, b, 0, 0.3048));
  EXPECT_TRUE(grains_clear(s, a, s, b, 0, 0));  // without periodicity far apart
  b.x = 0.3048 - (2 * r + 1e-4) + 0.001;        // centres 2 r + 0.1 mm apart through x = 0
  EXPECT_TRUE(grains_clear(s, a, s, b, 0.9e-4, 0.3048));
}

TEST(Packing, DenseTargetsUseTheShakenLattice) {
  // 0.55 (fig3a_round_sf055: 160 grains) and 0.80 (jammed stress test: 233).
  const std::vector<PackingShape> shapes = {round_shape()};
  for (int n : {160, 233}) {
    const std::vector<Index> kinds(n, 0);
    const auto r = pack_grains(shapes, kinds, paper_cell(), PackingSpec{}, 7.6e-5);
    ASSERT_EQ(static_cast<int>(r.grains.size()), n);
    EXPECT_EQ(r.method, "lattice_shaken");
    EXPECT_GT(r.shake_acceptance, 0);  // shaking moved grains off the lattice
    expect_overlap_free(shapes, paper_cell(), r.grains, 7.6e-5);
  }
}

TEST(Packing, GrowAndRelaxPacksMixedShapesBeyondTheirBoundingCircles) {
  // Mixed shapes at 0.55: their bounding circles (rectangle's: 1.4 x the
  // disk's) leave a lattice far too few sites, RSA jams near 0.45; growing
  // half-size grains while shaking reaches it. 35 grains in a 65 mm long
  // cell keep the test short.
  std::vector<PackingShape> shapes = {round_shape(), polygon_shape(mesh_diamond(paper_area, pi / 3, 1, false)),
                                      polygon_shape(mesh_triangle(paper_area, 1, false)),
                                      polygon_shape(mesh_rectangle(paper_area, 2, 1e-3, false))};
  PackingRegion region = paper_cell();
  region.length = 0.065;
  const int n = static_cast<int>(std::lround(0.55 * region.length * region.gap / paper_area));
  ASSERT_EQ(n, 34);
  std::vector<Index> kinds;
  for (int i = 0; i < n; ++i) kinds.push_back(i % 4);
  PackingSpec spec;
  const auto r = pack_grains(shapes, kinds, region, spec, 7.6e-5);
  EXPECT_EQ(r.method, "grow_and_relax");
  ASSERT_EQ(static_cast<int>(r.grains.size()), n);
  expect_overlap_free(shapes, region, r.grains, 7.6e-5);
  // Deterministic like the other methods.
  const auto again = pack_grains(shapes, kinds, region, spec, 7.6e-5);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(r.grains[i].x, again.grains[i].x);
    EXPECT_EQ(r.grains[i].angle, again.grains[i].angle);
  }
}

TEST(Packing, RandomSequentialOnlyJamsWithAClearError) {
  const std::vector<PackingShape> shapes = {round_shape()};
  const std::vector<Index> kinds(160, 0);
  PackingSpec spec;
  spec.method = PackingMethod::random_sequential;
  spec.max_attempts = 20000;
  try {
    pack_grains(shapes, kinds, paper_cell(), spec, 7.6e-5);
    FAIL() << "RSA reached 0.55";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("packing: random sequential addition jammed: placed "), std::string::npos) << what;
    EXPECT_NE(what.find(" of 160 grains in 20000 attempts (max_attempts); use packing method "
                        "lattice_shaken or fewer grains"),
              std::string::npos)
        << what;
  }
}

TEST(Packing, TooManyForTheLatticeIsRefused) {
  const std::vector<PackingShape> shapes = {round_shape()};
  const std::vector<Index> kinds(250, 0);  // 0.858: above what 6 rows of 39 hold at 1 % clearance
  try {
    pack_grains(shapes, kinds, paper_cell(), PackingSpec{}, 7.6e-5);
    FAIL() << "250 grains accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("packing: 250 grains do not fit: a hexagonal lattice of their "
                                          "bounding circles (diameter ",
                                          0),
              0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(" holds at most 234 in this cell"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granfem
