// Plots: series are drawn in their palette colours with a legend and axis
// titles; a reference image guards the layout; bad series fail naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "reference_images.hpp"
#include "render/plot.hpp"
#include "render/render_error.hpp"

using namespace granfem::render;

namespace {

OffscreenContext& context() {
  static OffscreenContext ctx(Backend::osmesa, 64, 64);
  return ctx;
}

std::vector<PlotSeries> profiles() {
  std::vector<PlotSeries> v;
  for (int k = 0; k < 3; ++k) {
    PlotSeries p;
    p.label = "mu = " + std::to_string(k * 25 / 100.0).substr(0, 4);
    for (int i = 0; i <= 20; ++i) {
      p.x.push_back(std::pow(i / 20.0, 1 + k));
      p.y.push_back(i / 20.0);
    }
    v.push_back(p);
  }
  return v;
}

PlotSettings velocity_profile() {
  PlotSettings s;
  s.width = 400;
  s.height = 300;
  s.title = "velocity profile";
  s.x_label = "u/U [-]";
  s.y_label = "y/H [-]";
  s.font_size = 14;
  return s;
}

int count_colour(const RgbImage& img, int r, int g, int b) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      if (std::abs(p[0] - r) <= 8 && std::abs(p[1] - g) <= 8 && std::abs(p[2] - b) <= 8) ++n;
    }
  return n;
}

}  // namespace

TEST(Plot, SeriesAreDrawnInTheirColours) {
  const RgbImage img = render_plot(context(), profiles(), velocity_profile());
  EXPECT_EQ(img.width, 400);
  EXPECT_EQ(img.height, 300);
  // tab10 blue, orange, green: each series' line (and legend swatch) puts at
  // least a few dozen pixels of its colour (a 2 px line ~ 300 px long).
  EXPECT_GT(count_colour(img, 31, 119, 180), 50);
  EXPECT_GT(count_colour(img, 255, 127, 14), 50);
  EXPECT_GT(count_colour(img, 44, 160, 44), 50);
  EXPECT_EQ(count_colour(img, 214, 39, 40), 0) << "no fourth series";
}

TEST(Plot, MatchesReferenceImage) {
  synthetic::expect_matches_reference(render_plot(context(), profiles(), velocity_profile()), "plot_velocity_profile");
}

TEST(Plot, BadSeriesFailNamingThem) {
  auto v = profiles();
  v[1].y.pop_back();
  try {
    render_plot(context(), v, velocity_profile());
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "plot \"velocity profile\" series 1 (\"mu = 0.25\"): 21 x values, 20 y values");
  }
  v = profiles();
  v[0].y[0] = 0;
  auto s = velocity_profile();
  s.log_y = true;
  EXPECT_THROW(render_plot(context(), v, s), RenderError) << "y = 0 on a log axis";
  EXPECT_THROW(render_plot(context(), {}, velocity_profile()), RenderError);
}

TEST(Plot, WritesPng) {
  const std::string path = std::string(GRANFEM_BINARY_DIR) + "/test_plot_energy.png";
  PlotSeries ke{"cell", {0, 1, 2, 3}, {0, 2e-3, 3e-3, 3.2e-3}, true};
  PlotSettings s;
  s.width = 320;
  s.height = 240;
  s.x_label = "time [s]";
  s.y_label = "kinetic energy [J/m]";
  write_plot_png(context(), {ke}, s, path);
  EXPECT_EQ(read_png(path).width, 320);
}

namespace {

// Largest distance [px] of the series' pixels (tab10 blue, 31 119 180) from
// the least-squares line through their per-column mean rows.
double straightness_residual(const RgbImage& img) {
  std::vector<double> xs, ys;
  for (int x = 0; x < img.width; ++x) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < img.height; ++y) {
      const auto* p = img.pixel(x, y);
      if (std::abs(p[0] - 31) <= 8 && std::abs(p[1] - 119) <= 8 && std::abs(p[2] - 180) <= 8) {
        sum += y;
        ++n;
      }
    }
    if (n > 0) {
      xs.push_back(x);
      ys.push_back(sum / n);
    }
  }
  if (xs.size() < 10) return 1e9;
  double mx = 0, my = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    mx += xs[i];
    my += ys[i];
  }
  mx /= xs.size();
  my /= ys.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) * (xs[i] - mx);
  }
  const double slope = sxy / sxx;
  double worst = 0;
  for (size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(ys[i] - (my + slope * (xs[i] - mx))));
  return worst;
}

}  // namespace

TEST(Plot, LogAxisDrawsADecadeSeriesAsAStraightLine) {
  // y = 10^x over four decades is a straight line on a logarithmic y axis.
  PlotSeries p{"10^x", {}, {}, false};
  for (int i = 0; i <= 60; ++i) {
    p.x.push_back(i / 20.0);
    p.y.push_back(std::pow(10.0, i / 20.0));
  }
  PlotSettings s = velocity_profile();
  s.title = "log axis";
  s.legend = false;
  s.log_y = true;
  const double log_residual = straightness_residual(render_plot(context(), {p}, s));
  s.log_y = false;
  const double linear_residual = straightness_residual(render_plot(context(), {p}, s));
  // The line is 2 px wide and anti-aliased: its column means sit within ~1 px
  // of the true line; 3 px allows for the pixel grid. On a linear axis the
  // same series bends by tens of pixels (the precondition that makes the
  // check meaningful).
  EXPECT_LT(log_residual, 3.0);
  EXPECT_GT(linear_residual, 20.0);
  std::printf("straightness residual: log axis %.2f px, linear axis %.2f px\n", log_residual, linear_residual);
  s.log_y = true;
  write_plot_png(context(), {p}, s, std::string(GRANFEM_BINARY_DIR) + "/test_plot_log_axis.png");
}
