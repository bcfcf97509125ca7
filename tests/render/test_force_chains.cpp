// Force chains: width (and colour parameter) grow with the normal force; the
// threshold keeps only contacts above threshold_factor x the mean force;
// grain-wall segments end at the contact point; drawn chains are wider in
// the image for larger forces; bad contacts fail naming them.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/force_chains.hpp"
#include "render/fringe_renderer.hpp"
#include "render/render_error.hpp"
#include "synthetic_frames.hpp"

using namespace granfem::render;
using granfem::frame::Frame;

namespace {

// Four grains in a row (centroids at x = 0, 1, 2, 3 m, y = 0) and a wall
// contact of grain 3 at (3, -0.5); normal forces 100, 200, 400 and 50 N/m.
Frame chain_frame() {
  Frame f;
  for (int i = 0; i < 4; ++i) f.bodies.push_back({double(i), 0.0, 0});
  f.contacts.push_back({0, 1, 100, 0, 0.5, 0});
  f.contacts.push_back({1, 2, 200, 0, 1.5, 0});
  f.contacts.push_back({2, 3, 400, 0, 2.5, 0});
  f.contacts.push_back({3, -1, 50, 0, 3.0, -0.5});
  f.contacts.push_back({0, 2, -30, 0, 1.0, 0});  // tensile / separated: never drawn
  return f;
}

}  // namespace

TEST(ForceChains, WidthGrowsWithForce) {
  ForceChainSettings s;
  s.threshold_factor = 0;
  s.min_width_px = 1;
  s.max_width_px = 9;
  const auto set = build_force_chains(chain_frame(), s);
  ASSERT_EQ(set.segments.size(), 4u);  // the tensile contact is dropped
  EXPECT_DOUBLE_EQ(set.max_fn, 400);
  EXPECT_DOUBLE_EQ(set.mean_fn, (100 + 200 + 400 + 50) / 4.0);
  auto segs = set.segments;
  std::sort(segs.begin(), segs.end(), [](const auto& a, const auto& b) { return a.fn < b.fn; });
  for (std::size_t i = 1; i < segs.size(); ++i) {
    EXPECT_GT(segs[i].width_px, segs[i - 1].width_px);
    EXPECT_GT(segs[i].t, segs[i - 1].t);
  }
  // Linear from min width at the threshold (0 here) to max width at 400 N/m.
  EXPECT_DOUBLE_EQ(segs.back().width_px, 9);
  EXPECT_DOUBLE_EQ(segs[1].width_px, 1 + 8 * 100.0 / 400.0);
}

TEST(ForceChains, ThresholdKeepsOnlyForcesAboveIt) {
  ForceChainSettings s;  // threshold_factor 1: above the mean (187.5 N/m)
  const auto set = build_force_chains(chain_frame(), s);
  EXPECT_DOUBLE_EQ(set.threshold_fn, 187.5);
  ASSERT_EQ(set.segments.size(), 2u);
  for (const auto& seg : set.segments) EXPECT_GE(seg.fn, 187.5);
  EXPECT_DOUBLE_EQ(set.segments.front().width_px,
                   s.min_width_px + (s.max_width_px - s.min_width_px) * (200 - 187.5) / (400 - 187.5));
}

TEST(ForceChains, WallContactEndsAtTheContactPoint) {
  ForceChainSettings s;
  s.threshold_factor = 0;
  const auto set = build_force_chains(chain_frame(), s);
  const auto it = std::find_if(set.segments.begin(), set.segments.end(), [](const auto& g) { return g.fn == 50; });
  ASSERT_NE(it, set.segments.end());
  EXPECT_DOUBLE_EQ(it->x0, 3);
  EXPECT_DOUBLE_EQ(it->y0, 0);
  EXPECT_DOUBLE_EQ(it->x1, 3);
  EXPECT_DOUBLE_EQ(it->y1, -0.5);
}

TEST(ForceChains, BadContactFailsNamingIt) {
  Frame f = chain_frame();
  f.contacts[2].body_b = 9;
  try {
    build_force_chains(f, ForceChainSettings{});
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "frame step 0: contact 2 joins bodies 2 and 9 but the frame has 4 bodies");
  }
  ForceChainSettings bad;
  bad.min_width_px = 5;
  bad.max_width_px = 2;
  EXPECT_THROW(build_force_chains(chain_frame(), bad), RenderError);
}

TEST(ForceChains, DrawnWidthGrowsWithForceInTheImage) {
  // Two horizontal chains alone (no field): fn 100 at y = 1, fn 400 at y = 3,
  // over a light-gray grid "grain" so the image is not flat. Count the dark
  // pixels down one column crossing each chain: the strong chain is wider.
  Frame f = synthetic::grid_frame(1, 1, -1, 5, -1, 5, [](double, double) { return 0.0; });
  f.bodies = {{0, 1, 0}, {4, 1, 0}, {0, 3, 0}, {4, 3, 0}};
  f.contacts = {{0, 1, 100, 0, 2, 1}, {2, 3, 400, 0, 2, 3}};
  FringeSettings s;
  s.width = 200;
  s.height = 200;
  s.field = "";
  s.show_time = false;
  s.show_edges = false;
  s.force_chains.enabled = true;
  s.force_chains.threshold_factor = 0;
  s.force_chains.min_width_px = 2;
  s.force_chains.max_width_px = 12;
  OffscreenContext ctx(Backend::osmesa, 200, 200);
  FringeRenderer r(ctx, s);
  const RgbImage img = r.render(f);
  EXPECT_EQ(r.last_info().chain_segments, 2u);
  auto dark_rows_near = [&](double y_world) {
    int px, py;
    r.world_to_pixel(2.0, y_world, px, py);
    int n = 0;
    for (int y = std::max(0, py - 20); y < std::min(img.height, py + 20); ++y) {
      const auto* p = img.pixel(px, y);
      if (p[0] < 160) ++n;  // chains are at most 0.55 gray-white; the grain 0.82
    }
    return n;
  };
  const int weak = dark_rows_near(1.0), strong = dark_rows_near(3.0);
  // Widths 2 + 10 * (100 / 400) = 4.5 px and 12 px; rasterisation +-1 px.
  EXPECT_NEAR(weak, 4.5, 1.5);
  EXPECT_NEAR(strong, 12, 1.5);
  EXPECT_GT(strong, weak);
}
