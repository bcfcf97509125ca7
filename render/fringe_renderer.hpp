// Fringe images of a Frame: banded von Mises (or any cell field) on
// the deformed mesh, element edges, walls, a scalar bar with title and unit,
// a time stamp and title, and an optional force-chain overlay. One
// FringeRenderer keeps its VTK pipeline (poly data, mapper, lookup table,
// actors) and updates points and scalars frame after frame.
//
// Typical movie loop:
//   OffscreenContext ctx(Backend::osmesa, s.width, s.height);
//   FringeRenderer r(ctx, s);                       // s.range = RangeMode::global
//   r.set_global_range(global_field_range(frame_paths, s.field));
//   MovieEncoder enc("out/stress.mp4", s.width, s.height, movie_settings);
//   for (auto& p : frame_paths) enc.add_frame(r.render(frame::read_frame(p)));
//   enc.finish();
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "frame/frame.hpp"
#include "render/field_range.hpp"
#include "render/image.hpp"
#include "render/offscreen_context.hpp"
#include "render/render_settings.hpp"

namespace granfem::render {

// What the last render() drew, for tests and reports.
struct FringeRenderInfo {
  double range_lo = 0, range_hi = 0;    // scalar bar range, in display units (Pa or psi)
  std::string scalar_bar_title;         // with the unit, e.g. "von Mises [MPa]"
  std::vector<std::string> bar_labels;  // the scalar bar's labels, low to high (first = range_lo, last = range_hi)
  int bands = 0;
  std::size_t chain_segments = 0;  // force-chain segments drawn
  double mean_cell_px = 0;         // sqrt(mean element area) on screen [px]
  bool edges_drawn = false;        // show_edges and mean_cell_px >= min_edge_cell_px
  // World box shown [m]: pixel (px, py) (top row 0) maps to
  // x = view_x_min + (px + 0.5) * (view_x_max - view_x_min) / width, etc.
  double view_x_min = 0, view_x_max = 0, view_y_min = 0, view_y_max = 0;
  // Pixel area the mesh is drawn in (the scalar bar lies outside it) [px].
  int plot_x0 = 0, plot_y0 = 0, plot_x1 = 0, plot_y1 = 0;  // top-left inclusive, bottom-right exclusive
};

class FringeRenderer {
 public:
  // [in] ctx: the context to draw with; must outlive this renderer.
  // [in] settings: copied; change them with set_settings().
  FringeRenderer(OffscreenContext& ctx, const FringeSettings& settings);
  ~FringeRenderer();
  FringeRenderer(const FringeRenderer&) = delete;
  FringeRenderer& operator=(const FringeRenderer&) = delete;

  void set_settings(const FringeSettings& settings);
  const FringeSettings& settings() const;

  // The range RangeMode::global uses [Pa] (unit conversion is applied for
  // display). Throws RenderError if !r.valid().
  void set_global_range(const FieldRange& r);

  // Renders f. [out] the image (settings().width x height).
  // Throws RenderError: field missing or wrong length, non-finite value,
  // global range not set, or (reject_flat_image) an all-one-colour result.
  RgbImage render(const frame::Frame& f);
  // The same into an image the caller keeps (a movie loop): its storage is
  // reused when the size is unchanged. [out] img.
  void render(const frame::Frame& f, RgbImage& img);

  // render() then write_png(). [in] path: the PNG to write.
  void render_png(const frame::Frame& f, const std::string& path);

  const FringeRenderInfo& last_info() const;

  // Maps a world point [m] to the pixel it lands in (top row 0), using the
  // last render's view; for tests that probe a known location.
  void world_to_pixel(double x, double y, int& px, int& py) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The global range of `field` over a run's frame files (reads each once).
// [in] frame_paths: files written by frame::write_frame. Throws as field_range().
FieldRange global_field_range(const std::vector<std::string>& frame_paths, const std::string& field);

// The text of a scalar-bar label for value v (display units): "%.4g".
std::string format_bar_label(double v);

// Pa per display unit: 1 for Pa, 6894.757293168 for psi.
double stress_unit_factor(StressUnit u);
// The scalar bar's unit label for a range: "Pa", "kPa", "MPa", "GPa" or "psi", "ksi";
// [out] scale: display value = value_in_Pa / scale.
std::string stress_unit_label(StressUnit u, double max_abs_pa, double& scale);

}  // namespace granfem::render
