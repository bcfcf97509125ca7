// OffscreenContext: both headless backends start with DISPLAY unset; VTK's GL
// set-up runs (textures work, so text is drawn, not black boxes - the symptom
// of a missing GLX shim); the image reads back the right way up; one context
// is reused across sizes; the context counter counts.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cstdlib>

#include "render/colormap.hpp"
#include "render/fringe_renderer.hpp"
#include "render/offscreen_context.hpp"
#include "render/render_error.hpp"
#include "synthetic_frames.hpp"

using namespace granfem::render;

namespace {

// One row of two cells over [0, 2] x [0, 1] m: left 10 Pa, right 90 Pa, fixed
// range [0, 100] Pa in 2 bands: left blue-ish band 0, right red-ish band 1.
granfem::frame::Frame two_cells() {
  return synthetic::grid_frame(2, 1, 0, 2, 0, 1, [](double x, double) { return x < 1 ? 10.0 : 90.0; });
}

FringeSettings two_cell_settings() {
  FringeSettings s;
  s.width = 200;
  s.height = 160;
  s.bands = 2;
  s.range = RangeMode::fixed;
  s.range_min = 0;
  s.range_max = 100;
  s.show_scalar_bar = false;
  s.show_edges = false;
  s.show_time = true;  // the text under test
  s.font_size = 16;
  return s;
}

void check_image(FringeRenderer& r, const RgbImage& img) {
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 160);
  const auto bands = band_colors(ColorMap::lsdyna, 2);
  int px, py;
  // Left cell centre: band 0; right cell centre: band 1. Mixing them up
  // would mean the image is mirrored; the vertical check below catches flips.
  r.world_to_pixel(0.5, 0.5, px, py);
  const auto* left = img.pixel(px, py);
  const auto want0 = to_bytes(bands[0]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(left[k], want0[k], 1) << "channel " << k;
  r.world_to_pixel(1.5, 0.5, px, py);
  const auto* right = img.pixel(px, py);
  const auto want1 = to_bytes(bands[1]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(right[k], want1[k], 1) << "channel " << k;
  // The time stamp sits in the top rows (top-left): dark glyph pixels on the
  // white background there, none in the bottom rows (rows run top-down).
  const auto& info = r.last_info();
  auto dark_in_rows = [&](int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < img.width / 2; ++x) {
        const auto* p = img.pixel(x, y);
        if (p[0] < 100 && p[1] < 100 && p[2] < 100) ++n;
      }
    return n;
  };
  EXPECT_GT(dark_in_rows(0, info.plot_y0), 30) << "time stamp glyphs missing: textures are not working";
  EXPECT_EQ(dark_in_rows(img.height - 4, img.height), 0);
}

}  // namespace

TEST(OffscreenContext, DisplayIsUnsetInRenderTests) {
  const char* d = std::getenv("DISPLAY");
  EXPECT_TRUE(d == nullptr || *d == '\0') << "render tests must prove headless operation";
}

TEST(OffscreenContext, OsmesaDrawsFringesAndText) {
  const auto before = OffscreenContext::contexts_created();
  OffscreenContext ctx(Backend::osmesa, 200, 160);
  EXPECT_EQ(OffscreenContext::contexts_created(), before + 1);
  EXPECT_NE(ctx.description().find("OSMesa"), std::string::npos) << ctx.description();
  FringeRenderer r(ctx, two_cell_settings());
  check_image(r, r.render(two_cells()));
}

TEST(OffscreenContext, EglDrawsFringesAndText) {
  OffscreenContext ctx(Backend::egl, 200, 160);
  EXPECT_NE(ctx.description().find("EGL"), std::string::npos) << ctx.description();
  FringeRenderer r(ctx, two_cell_settings());
  check_image(r, r.render(two_cells()));
}

TEST(OffscreenContext, OneContextServesManyFramesAndSizes) {
  const auto before = OffscreenContext::contexts_created();
  OffscreenContext ctx(Backend::osmesa, 64, 48);
  FringeRenderer r(ctx, two_cell_settings());
  auto s = two_cell_settings();
  s.width = 320;
  s.height = 240;
  r.set_settings(s);
  EXPECT_EQ(r.render(two_cells()).width, 320);
  r.set_settings(two_cell_settings());
  for (int i = 0; i < 3; ++i) check_image(r, r.render(two_cells()));
  EXPECT_EQ(ctx.width(), 200);
  EXPECT_EQ(OffscreenContext::contexts_created(), before + 1) << "rendering must not create contexts";
}

TEST(OffscreenContext, BothBackendsGiveTheSameImage) {
  // Both are Mesa llvmpipe here, so the pixels agree exactly; on a GPU the
  // EGL device rasterises differently and this test is skipped.
  OffscreenContext a(Backend::osmesa, 200, 160);
  OffscreenContext b(Backend::egl, 200, 160);
  if (b.description().find("surfaceless") == std::string::npos) GTEST_SKIP() << "EGL on " << b.description();
  FringeRenderer ra(a, two_cell_settings()), rb(b, two_cell_settings());
  const auto ia = ra.render(two_cells());
  const auto ib = rb.render(two_cells());
  EXPECT_EQ(ia.rgb, ib.rgb);
}

TEST(OffscreenContext, ExecutableExportsTheGlxShim) {
  // render/CMakeLists.txt compiles glx_shim.cpp into every executable linking
  // granfem_render and exports its symbols; GLEW must find them in the
  // executable itself, ahead of libGLX. dladdr of the resolved symbol must
  // name the same object as a function of this test program.
  Dl_info self{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&check_image), &self), 0);
  for (const char* name : {"glXGetProcAddressARB", "glXQueryVersion", "glXGetClientString"}) {
    void* sym = dlsym(RTLD_DEFAULT, name);
    ASSERT_NE(sym, nullptr) << name;
    Dl_info where{};
    ASSERT_NE(dladdr(sym, &where), 0) << name;
    EXPECT_EQ(where.dli_fbase, self.dli_fbase) << name << " resolves to " << (where.dli_fname ? where.dli_fname : "?")
                                               << ", not to this executable: the shim is not exported";
  }
}

TEST(OffscreenContext, UnknownBackendNameListsValidOnes) {
  try {
    parse_backend("glx");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "render backend \"glx\": valid backends are \"osmesa\", \"egl\"");
  }
  EXPECT_EQ(parse_backend("egl"), Backend::egl);
  EXPECT_STREQ(backend_name(Backend::osmesa), "osmesa");
}

TEST(OffscreenContext, RejectsEmptySize) { EXPECT_THROW(OffscreenContext(Backend::osmesa, 0, 10), RenderError); }
