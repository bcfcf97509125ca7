// An 8-bit RGB image in memory, top row first (the order PNG files and video
// encoders use), plus PNG reading and writing (VTK's vtkPNGWriter/Reader).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace granfem::render {

struct RgbImage {
  int width = 0, height = 0;      // [px]
  std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, row-major, top row first

  std::uint8_t* pixel(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* pixel(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
};

// Writes img to path as an 8-bit RGB PNG, atomically (path + ".tmp", then rename).
// Throws RenderError naming the path on failure.
void write_png(const std::string& path, const RgbImage& img);

// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws RenderError naming the path.
RgbImage read_png(const std::string& path);

// Number of distinct colours in img (exact; up to 2^24).
std::size_t count_distinct_colors(const RgbImage& img);

// Throws RenderError("<what>: image is blank ...") when every pixel of img has
// the same colour, or img is empty (a flat frame is what a broken context draws).
// [in] what: names the image in the message (e.g. "frame 12 (t = 1e-3 s)").
void require_not_flat(const RgbImage& img, const std::string& what);

}  // namespace granfem::render
