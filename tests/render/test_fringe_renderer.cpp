// FringeRenderer: a known stress lands in its fringe band at a known pixel;
// the scalar bar's range and labels equal the data range (per frame), the
// fixed range and the global range; psi conversion; the image regression
// against tests/data/render/ references; a flat image is an error; the
// displacement scale moves what is drawn; bad frames fail naming what.
#include <gtest/gtest.h>

#include <cmath>

#include "reference_images.hpp"
#include "render/colormap.hpp"
#include "render/fringe_renderer.hpp"
#include "render/render_error.hpp"
#include "synthetic_frames.hpp"

using namespace granfem::render;
using granfem::frame::Frame;

namespace {

// One context for the whole suite, as in a run.
OffscreenContext& context() {
  static OffscreenContext ctx(Backend::osmesa, 320, 200);
  return ctx;
}

// Two grains side by side, with a stress field linear in x and a wall below:
// the reference scene of the regression images.
Frame two_grains() {
  Frame f;
  f.time = 3.5e-4;
  f.step = 3500;
  auto field = [](double x, double y) { return 40e6 + 2e9 * x + 1e9 * y; };
  synthetic::add_disc(f, 0.010, 0.010, 0.008, 16, 0, field);
  synthetic::add_disc(f, 0.027, 0.010, 0.008, 16, 1, field);
  f.walls.push_back({{0.0, 0.04}, {0.0015, 0.0015}});
  f.contacts.push_back({0, 1, 800, 0, 0.0185, 0.010});
  f.contacts.push_back({0, -1, 300, 0, 0.010, 0.0015});
  f.contacts.push_back({1, -1, 500, 0, 0.027, 0.0015});
  f.x_min = 0, f.x_max = 0.04, f.y_min = 0, f.y_max = 0.02;
  return f;
}

FringeSettings small(int w = 320, int h = 200) {
  FringeSettings s;
  s.width = w;
  s.height = h;
  s.font_size = 12;
  return s;
}

}  // namespace

TEST(FringeRenderer, KnownStressLandsInItsBandAtItsPixel) {
  // 10 cells in a row over [0, 1] m, cell i carries (10 i + 5) MPa. With a
  // fixed range [0, 100] MPa in 10 bands, cell i lies in the middle of band i,
  // so its pixels must show band i's colour exactly (lighting is off).
  Frame f =
      synthetic::grid_frame(10, 1, 0, 1, 0, 0.1, [](double x, double) { return (std::floor(x * 10) * 10 + 5) * 1e6; });
  FringeSettings s = small();
  s.bands = 10;
  s.range = RangeMode::fixed;
  s.range_min = 0;
  s.range_max = 100e6;
  s.show_edges = false;
  FringeRenderer r(context(), s);
  const RgbImage img = r.render(f);
  const auto colors = band_colors(ColorMap::lsdyna, 10);
  for (int i = 0; i < 10; ++i) {
    int px, py;
    r.world_to_pixel(0.1 * i + 0.05, 0.05, px, py);
    const auto* p = img.pixel(px, py);
    const auto want = to_bytes(colors[band_index((10 * i + 5) * 1e6, 0, 100e6, 10)]);
    ASSERT_EQ(band_index((10 * i + 5) * 1e6, 0, 100e6, 10), i);
    // +-1: the only rounding is VTK's double -> 8-bit colour conversion.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], want[k], 1) << "cell " << i << " channel " << k;
  }
  // Neighbouring bands differ clearly (the recoloured-band test relies on it).
  for (int i = 0; i + 1 < 10; ++i) {
    const auto a = to_bytes(colors[i]), b = to_bytes(colors[i + 1]);
    EXPECT_GE(std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])}), 20);
  }
}

TEST(FringeRenderer, ScalarBarRangeEqualsDataRangePerFrame) {
  Frame f = two_grains();
  const FieldRange data = field_range(f, "von_mises");
  FringeRenderer r(context(), small());
  r.render(f);
  const auto& info = r.last_info();
  // Display unit MPa (data ~ 60..120 MPa): range / 1e6 to rounding of one division.
  EXPECT_DOUBLE_EQ(info.range_lo, data.lo / 1e6);
  EXPECT_DOUBLE_EQ(info.range_hi, data.hi / 1e6);
  EXPECT_EQ(info.scalar_bar_title, "von Mises [MPa]");
  ASSERT_GE(info.bar_labels.size(), 2u);
  EXPECT_EQ(info.bar_labels.front(), format_bar_label(data.lo / 1e6));
  EXPECT_EQ(info.bar_labels.back(), format_bar_label(data.hi / 1e6));
}

TEST(FringeRenderer, FixedAndGlobalRangesAreUsedAsGiven) {
  Frame f = two_grains();
  FringeSettings s = small();
  s.range = RangeMode::fixed;
  s.range_min = 0;
  s.range_max = 200e6;
  FringeRenderer r(context(), s);
  r.render(f);
  EXPECT_DOUBLE_EQ(r.last_info().range_lo, 0);
  EXPECT_DOUBLE_EQ(r.last_info().range_hi, 200);
  EXPECT_EQ(r.last_info().bar_labels.back(), "200");

  s.range = RangeMode::global;
  r.set_settings(s);
  EXPECT_THROW(r.render(f), RenderError) << "global range not set";
  FieldRange g{10e6, 300e6};
  r.set_global_range(g);
  r.render(f);
  EXPECT_DOUBLE_EQ(r.last_info().range_lo, 10);
  EXPECT_DOUBLE_EQ(r.last_info().range_hi, 300);
}

TEST(FringeRenderer, PsiUnitsConvertTheRange) {
  Frame f = two_grains();
  const FieldRange data = field_range(f, "von_mises");
  FringeSettings s = small();
  s.unit = StressUnit::psi;
  FringeRenderer r(context(), s);
  r.render(f);
  // 60..120 MPa = 8.7..17.4 ksi; 1 psi = 6894.757293168 Pa exactly (NIST SP 811).
  EXPECT_EQ(r.last_info().scalar_bar_title, "von Mises [ksi]");
  EXPECT_NEAR(r.last_info().range_hi, data.hi / 6894.757293168361 / 1e3, 1e-12 * data.hi);
  EXPECT_NEAR(stress_unit_factor(StressUnit::psi), 4.4482216152605 / (0.0254 * 0.0254), 1e-9);
}

TEST(FringeRenderer, MatchesReferenceImages) {
  Frame f = two_grains();
  FringeSettings s = small();
  s.title = "two grains";
  FringeRenderer r(context(), s);
  synthetic::expect_matches_reference(r.render(f), "fringe_two_grains_lsdyna");

  s.colormap = ColorMap::viridis;
  s.location = FieldLocation::nodal;
  s.force_chains.enabled = true;
  s.force_chains.threshold_factor = 0;
  r.set_settings(s);
  synthetic::expect_matches_reference(r.render(f), "fringe_two_grains_viridis_nodal_chains");

  // The wide shear-cell shape puts the scalar bar below the mesh.
  Frame cell = synthetic::grid_frame(
      60, 8, 0, 0.3048, 0, 0.04318, [](double x, double y) { return 1e6 * (1 + 50 * x + 30 * y); }, 6);
  FringeSettings w = small();
  w.bands = 8;
  r.set_settings(w);
  synthetic::expect_matches_reference(r.render(cell), "fringe_shear_cell_8_bands");
}

TEST(FringeRenderer, RendersTheSameBitsTwice) {
  FringeRenderer r(context(), small());
  const RgbImage a = r.render(two_grains());
  const RgbImage b = r.render(two_grains());
  EXPECT_EQ(a.rgb, b.rgb);
}

TEST(FringeRenderer, FlatImageIsAnError) {
  // A view box far from all geometry, no annotations: every pixel is the
  // background. That is an error, not an image.
  FringeSettings s = small();
  s.view.kind = ViewSettings::Kind::box;
  s.view.box_x_min = 10, s.view.box_x_max = 11, s.view.box_y_min = 10, s.view.box_y_max = 11;
  s.show_scalar_bar = false;
  s.show_time = false;
  s.show_walls = false;
  FringeRenderer r(context(), s);
  try {
    r.render(two_grains());
    FAIL() << "a flat image was accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("image is blank"), std::string::npos) << e.what();
  }
  s.reject_flat_image = false;
  r.set_settings(s);
  EXPECT_EQ(count_distinct_colors(r.render(two_grains())), 1u);
}

TEST(FringeRenderer, ZoomOnBodyAndElement) {
  Frame f = two_grains();
  FringeSettings s = small();
  s.view.kind = ViewSettings::Kind::bodies;
  s.view.bodies = {1};
  FringeRenderer r(context(), s);
  r.render(f);
  // Body 1 spans x in [0.019, 0.035] m: the view is centred on it, body 0's
  // centre (0.010) is outside.
  EXPECT_LT(r.last_info().view_x_min, 0.019);
  EXPECT_GT(r.last_info().view_x_min, 0.010);
  EXPECT_GT(r.last_info().view_x_max, 0.035);
  s.view.kind = ViewSettings::Kind::element;
  s.view.element = 0;  // a triangle at body 0's centre
  r.set_settings(s);
  r.render(f);
  // Triangle 0: nodes (0.010, 0.010), (0.014, 0.010), (0.01370, 0.01153) m;
  // larger extent 4 mm, shown 5 element sizes across (20 mm) plus the 3 %
  // margin on each side = 21.2 mm, centred at the box centre (12 mm, 10.77 mm).
  const auto& i = r.last_info();
  EXPECT_NEAR(std::min(i.view_x_max - i.view_x_min, i.view_y_max - i.view_y_min), 0.0212, 1e-12);
  EXPECT_NEAR(0.5 * (i.view_x_min + i.view_x_max), 0.012, 1e-12);
  s.view.element = 100000;
  r.set_settings(s);
  EXPECT_THROW(r.render(f), RenderError);
}

TEST(FringeRenderer, DisplacementScaleMagnifiesDeformation) {
  // One cell over [0,1]^2 with its right edge displaced by 1 mm: at scale 1
  // the point (1.3, 0.5) is background; at scale 500 the edge reaches x = 1.5.
  Frame f = synthetic::grid_frame(1, 1, 0, 1, 0, 1, [](double, double) { return 5.0; });
  for (int n : {1, 3}) f.ux[n] = 1e-3, f.x[n] += 1e-3;
  f.x_min = -0.1, f.x_max = 2, f.y_min = -0.1, f.y_max = 1.1;
  FringeSettings s = small();
  s.range = RangeMode::fixed, s.range_min = 0, s.range_max = 10;
  s.show_edges = false;
  FringeRenderer r(context(), s);
  auto is_background = [&](const RgbImage& img) {
    int px, py;
    r.world_to_pixel(1.3, 0.5, px, py);
    const auto* p = img.pixel(px, py);
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
  };
  EXPECT_TRUE(is_background(r.render(f)));
  s.view.displacement_scale = 500;
  r.set_settings(s);
  EXPECT_FALSE(is_background(r.render(f)));
  f.ux.clear();
  EXPECT_THROW(r.render(f), RenderError) << "scale != 1 without displacements";
}

TEST(FringeRenderer, BadFramesFailNamingWhat) {
  FringeRenderer r(context(), small());
  Frame f = two_grains();
  f.cell_fields["von_mises"][7] = std::nan("");
  try {
    r.render(f);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("at cell 7 (body 0)"), std::string::npos) << e.what();
  }
  f = two_grains();
  f.cell_fields.erase("von_mises");
  f.cell_fields["pressure"] = std::vector<double>(f.n_cells(), 1.0);
  try {
    r.render(f);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "frame step 3500: no cell field \"von_mises\" (it has: pressure)");
  }
  f = two_grains();
  f.conn[5] = 99999;
  EXPECT_THROW(r.render(f), RenderError);
}
