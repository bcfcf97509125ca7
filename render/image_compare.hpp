// Image regression comparison. VTK's vtkRegressionTestImage default
// threshold 0.15 was seen to pass a frame with a fringe band recoloured, so
// the comparison here is strict and simple: a pixel "differs" when the largest
// of its three channel differences exceeds channel_tolerance, and two images
// match when at most max_differing_pixels pixels differ (and sizes agree).
#pragma once
#include <cstddef>
#include <string>

#include "render/image.hpp"

namespace granfem::render {

struct CompareTolerance {
  // Per-channel difference [0..255] a pixel may show and still count as equal.
  // 2 absorbs last-bit rounding of a different Mesa/llvmpipe build in
  // interpolated pixels; a band recoloured to its neighbour differs by >= 20.
  int channel_tolerance = 2;
  // Pixels allowed to differ by more than channel_tolerance: text
  // anti-aliasing and rasterisation of edges exactly on pixel centres may flip
  // a few pixels between Mesa versions. 0.05 % of a 320x200 image = 32 px,
  // far less than one fringe band of any test image (>= 1,000 px).
  double max_differing_fraction = 0.0005;
};

struct CompareResult {
  bool same_size = false;
  std::size_t differing_pixels = 0;  // pixels whose max channel difference > tolerance
  std::size_t allowed_pixels = 0;    // max_differing_fraction * pixel count
  int max_channel_difference = 0;    // over all pixels [0..255]
  bool match = false;                // same_size && differing_pixels <= allowed_pixels
  std::string summary() const;       // one line for a test failure message
};

// [in] a, b: the images; tol: as above. [out] the verdict.
CompareResult compare_images(const RgbImage& a, const RgbImage& b, const CompareTolerance& tol = {});

// A diff image: black where equal, the absolute difference amplified x8 elsewhere,
// red where the difference is above tolerance (for inspection on failure).
RgbImage diff_image(const RgbImage& a, const RgbImage& b, const CompareTolerance& tol = {});

}  // namespace granfem::render
