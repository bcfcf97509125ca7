// The image comparison used by render regression tests must be strict: a
// reference with one fringe band recoloured to its neighbour's colour FAILS
// (VTK 9.1's vtkRegressionTestImage default threshold 0.15 passed
// such an image), while an identical image and a few stray pixels pass.
#include <gtest/gtest.h>

#include "reference_images.hpp"
#include "render/colormap.hpp"
#include "render/image_compare.hpp"
#include "render/render_error.hpp"

using namespace granfem::render;

namespace {

RgbImage reference() { return read_png(synthetic::reference_path("fringe_two_grains_lsdyna")); }

// Replaces every pixel of colour `from` by `to`; returns how many changed.
std::size_t recolour(RgbImage& img, const std::array<int, 3>& from, const std::array<int, 3>& to) {
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto* p = img.pixel(x, y);
      if (std::abs(p[0] - from[0]) <= 1 && std::abs(p[1] - from[1]) <= 1 && std::abs(p[2] - from[2]) <= 1) {
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(to[k]);
        ++n;
      }
    }
  return n;
}

}  // namespace

TEST(ImageCompare, IdenticalImagesMatch) {
  const RgbImage a = reference();
  const auto r = compare_images(a, a);
  EXPECT_TRUE(r.match);
  EXPECT_EQ(r.differing_pixels, 0u);
  EXPECT_EQ(r.max_channel_difference, 0);
}

TEST(ImageCompare, OneRecolouredFringeBandFails) {
  RgbImage img = reference();
  // Band 5 of 12 (lsdyna) -> band 6: the smallest change a wrong range or a
  // wrong band index would make.
  const auto colors = band_colors(ColorMap::lsdyna, 12);
  const std::size_t changed = recolour(img, to_bytes(colors[5]), to_bytes(colors[6]));
  const CompareResult r = compare_images(img, reference());
  // Validity precondition: the band is present and larger than the allowance,
  // else this test could not fail.
  ASSERT_GT(changed, r.allowed_pixels) << "band 5 barely present in the reference";
  EXPECT_FALSE(r.match) << r.summary();
  EXPECT_EQ(r.differing_pixels, changed);
  // For scale: VTK's default threshold 0.15 compares a normalised error
  // averaged over the image; the same change averages to far below it.
  const double mean_abs = static_cast<double>(changed) * r.max_channel_difference / (img.width * img.height) / 255.0;
  EXPECT_LT(mean_abs, 0.15);
}

TEST(ImageCompare, StrayPixelsWithinAllowancePass) {
  const RgbImage ref = reference();
  RgbImage img = ref;
  const CompareTolerance tol;
  const auto allowed = static_cast<std::size_t>(tol.max_differing_fraction * img.width * img.height);
  ASSERT_GE(allowed, 2u);
  for (std::size_t i = 0; i < allowed; ++i) img.pixel(static_cast<int>(i), 0)[0] ^= 0xff;
  EXPECT_TRUE(compare_images(img, ref).match);
  img.pixel(static_cast<int>(allowed), 0)[0] ^= 0xff;
  EXPECT_FALSE(compare_images(img, ref).match) << "one more than allowed";
}

TEST(ImageCompare, LastBitNoiseIsTolerated) {
  const RgbImage ref = reference();
  RgbImage img = ref;
  for (auto& c : img.rgb) c = static_cast<std::uint8_t>(c < 255 ? c + 1 : c - 1);
  const auto r = compare_images(img, ref);
  EXPECT_TRUE(r.match) << r.summary();
  EXPECT_EQ(r.max_channel_difference, 1);
}

TEST(ImageCompare, SizeMismatchFails) {
  const RgbImage ref = reference();
  RgbImage img = ref;
  img.width -= 1;
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  EXPECT_FALSE(compare_images(img, ref).match);
}

TEST(ImageCompare, BlankAndOneColourImagesFail) {
  RgbImage blank;
  EXPECT_THROW(require_not_flat(blank, "empty"), RenderError);
  RgbImage flat;
  flat.width = 16;
  flat.height = 8;
  flat.rgb.assign(16 * 8 * 3, 200);
  try {
    require_not_flat(flat, "frame 3");
    FAIL() << "flat image accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3: image is blank: all 16 x 8 pixels are RGB(200, 200, 200)"),
              std::string::npos)
        << e.what();
  }
  flat.pixel(15, 7)[2] = 201;  // one pixel differs: not flat
  EXPECT_NO_THROW(require_not_flat(flat, "frame 3"));
  EXPECT_EQ(count_distinct_colors(flat), 2u);
}

TEST(ImageCompare, PngRoundTripIsExact) {
  const RgbImage ref = reference();
  const std::string path = std::string(GRANFEM_BINARY_DIR) + "/test_image_compare_roundtrip.png";
  write_png(path, ref);
  const RgbImage back = read_png(path);
  EXPECT_EQ(back.width, ref.width);
  EXPECT_EQ(back.rgb, ref.rgb);
  EXPECT_THROW(read_png(path + ".missing"), RenderError);
}
