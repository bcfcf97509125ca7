// Colour-map tables. Perceptual maps are matplotlib's (van der Walt & Smith,
// "A better default colormap for matplotlib", SciPy 2015; cividis: Nuñez et
// al., PLOS ONE 13 (2018) e0199239) sampled at t = 0, 1/8, ..., 1 as 8-bit
// sRGB, linear between samples: the bands of a fringe plot (<= ~20) sample
// them far more coarsely than the 1/8 spacing loses. The default "lsdyna"
// map is the blue - cyan - green - yellow - red rainbow of LS-PrePost's
// default fringe palette, which the paper's Figs. 6-7 use.
#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "render/render_error.hpp"

namespace granfem::render {
namespace {

using Byte3 = std::array<int, 3>;

constexpr Byte3 kLsdyna[] = {{0, 0, 255}, {0, 255, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};
constexpr Byte3 kViridis[] = {{68, 1, 84},    {71, 44, 122}, {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                              {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
constexpr Byte3 kPlasma[] = {{13, 8, 135},   {76, 2, 161},   {126, 3, 168},  {169, 35, 149}, {204, 71, 120},
                             {230, 108, 92}, {248, 149, 64}, {253, 197, 39}, {240, 249, 33}};
constexpr Byte3 kInferno[] = {{0, 0, 4},     {31, 12, 72},  {85, 15, 109},  {136, 34, 106}, {186, 54, 85},
                              {227, 89, 51}, {249, 142, 9}, {248, 201, 50}, {252, 255, 164}};
constexpr Byte3 kCividis[] = {{0, 34, 78},     {18, 53, 112},   {59, 73, 108},   {87, 93, 109}, {112, 113, 115},
                              {138, 135, 121}, {166, 157, 117}, {196, 181, 108}, {253, 231, 55}};
constexpr Byte3 kGray[] = {{0, 0, 0}, {255, 255, 255}};

std::span<const Byte3> table(ColorMap map) {
  switch (map) {
    case ColorMap::lsdyna:
      return kLsdyna;
    case ColorMap::viridis:
      return kViridis;
    case ColorMap::plasma:
      return kPlasma;
    case ColorMap::inferno:
      return kInferno;
    case ColorMap::cividis:
      return kCividis;
    case ColorMap::gray:
      return kGray;
  }
  throw RenderError("colormap: unknown ColorMap value");
}

}  // namespace

Rgb colormap_rgb(ColorMap map, double t, bool reverse) {
  const auto tab = table(map);
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0);
  if (reverse) t = 1.0 - t;
  const double s = t * static_cast<double>(tab.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), tab.size() - 2);
  const double w = s - static_cast<double>(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = ((1.0 - w) * tab[i][k] + w * tab[i + 1][k]) / 255.0;
  return c;
}

std::vector<Rgb> band_colors(ColorMap map, int n, bool reverse) {
  if (n < 2) throw RenderError("fringe bands = " + std::to_string(n) + ": must be >= 2");
  std::vector<Rgb> c(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) c[k] = colormap_rgb(map, (k + 0.5) / n, reverse);
  return c;
}

int band_index(double value, double lo, double hi, int n) {
  if (!(hi > lo)) return 0;
  const double s = (value - lo) / (hi - lo) * n;
  if (!(s >= 0)) return 0;  // also NaN
  return std::min(static_cast<int>(s), n - 1);
}

std::array<int, 3> to_bytes(const Rgb& c) {
  std::array<int, 3> b;
  for (int k = 0; k < 3; ++k) b[k] = static_cast<int>(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
  return b;
}

}  // namespace granfem::render
