// Fringe images of a Frame (fringe_renderer.hpp).
//
// Layout: the mesh is drawn by a renderer on layer 1 whose viewport is the
// plot area; a full-window renderer on layer 0 paints the background and
// holds the 2D annotations (scalar bar, time stamp, title). The scalar bar
// goes below the plot area when the viewed box is wider than the plot area's
// aspect (the 7:1 shear cell), else to its right.
//
// Banded fringes: a vtkLookupTable with `bands` table values on per-cell
// scalars (or nodal-averaged point scalars interpolated in colour-texture
// space, so band boundaries run through cells as in a contour plot). Lighting
// is off, so a cell's pixels carry exactly its band's colour.
//
// Reuse: poly data, mapper, lookup table and actors persist; render() writes
// new point coordinates and scalars into the existing arrays and rebuilds the
// cell array only when the connectivity changed.
#include "render/fringe_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "render/colormap.hpp"
#include "render/force_chains.hpp"
#include "render/fringe_mesh.hpp"
#include "render/render_error.hpp"
#include "render/scalar_bar.hpp"

namespace granfem::render {
namespace {

// 1 psi = 1 lbf / in^2 = 4.4482216152605 N / (0.0254 m)^2 (NIST SP 811, B.8).
constexpr double kPaPerPsi = 6894.757293168361;

std::string format_time(double t) {
  char buf[64];
  const double a = std::fabs(t);
  if (a >= 1.0 || a == 0.0)
    std::snprintf(buf, sizeof buf, "t = %.4f s", t);
  else if (a >= 1e-3)
    std::snprintf(buf, sizeof buf, "t = %.3f ms", t * 1e3);
  else
    std::snprintf(buf, sizeof buf, "t = %.2f \xC2\xB5s", t * 1e6);  // U+00B5 micro sign
  return buf;
}

// Text colour readable on the background: black on light, white on dark.
std::array<double, 3> ink_for(const std::array<double, 3>& bg) {
  const double luma = 0.2126 * bg[0] + 0.7152 * bg[1] + 0.0722 * bg[2];
  return luma > 0.5 ? std::array<double, 3>{0, 0, 0} : std::array<double, 3>{1, 1, 1};
}

}  // namespace

double stress_unit_factor(StressUnit u) { return u == StressUnit::psi ? kPaPerPsi : 1.0; }

std::string stress_unit_label(StressUnit u, double max_abs_pa, double& scale) {
  if (u == StressUnit::psi) {
    const double psi = max_abs_pa / kPaPerPsi;
    if (psi >= 1e4) {
      scale = 1e3 * kPaPerPsi;
      return "ksi";
    }
    scale = kPaPerPsi;
    return "psi";
  }
  if (max_abs_pa >= 1e9) {
    scale = 1e9;
    return "GPa";
  }
  if (max_abs_pa >= 1e6) {
    scale = 1e6;
    return "MPa";
  }
  if (max_abs_pa >= 1e3) {
    scale = 1e3;
    return "kPa";
  }
  scale = 1;
  return "Pa";
}

struct FringeRenderer::Impl {
  OffscreenContext& ctx;
  FringeSettings s;
  FieldRange global_range;
  FringeRenderInfo info;

  vtkNew<vtkRenderer> background;  // layer 0: background + 2D annotations
  vtkNew<vtkRenderer> scene;       // layer 1: mesh, walls, chains in the plot area

  vtkNew<vtkPolyData> mesh;
  vtkNew<vtkPoints> mesh_points;
  vtkNew<vtkCellArray> mesh_cells;
  vtkNew<vtkDoubleArray> cell_scalars;
  vtkNew<vtkDoubleArray> point_scalars;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkPolyDataMapper> mesh_mapper;
  vtkNew<vtkActor> mesh_actor;
  std::vector<std::int32_t> last_offset, last_conn;  // connectivity in mesh_cells

  vtkNew<vtkPolyData> walls;
  vtkNew<vtkPolyDataMapper> walls_mapper;
  vtkNew<vtkActor> walls_actor;

  vtkNew<vtkPolyData> chains;
  vtkNew<vtkPolyDataMapper> chains_mapper;
  vtkNew<vtkActor> chains_actor;

  ScalarBar bar{background};
  vtkNew<vtkTextActor> time_text;
  vtkNew<vtkTextActor> title_text;

  std::vector<double> nodal_sum;  // scratch for nodal averaging
  std::vector<int> nodal_count;

  Impl(OffscreenContext& c, const FringeSettings& settings) : ctx(c), s(settings) {
    mesh->SetPoints(mesh_points);
    mesh->SetPolys(mesh_cells);
    cell_scalars->SetName("field");
    point_scalars->SetName("field_nodal");
    mesh_mapper->SetInputData(mesh);
    mesh_mapper->SetLookupTable(lut);
    mesh_mapper->UseLookupTableScalarRangeOn();
    mesh_actor->SetMapper(mesh_mapper);
    auto* mp = mesh_actor->GetProperty();
    mp->SetLighting(false);  // exact band colours: no shading
    mp->SetAmbient(1.0);
    mp->SetDiffuse(0.0);
    mp->SetSpecular(0.0);
    mp->SetLineWidth(1.0f);

    walls_mapper->SetInputData(walls);
    walls_mapper->ScalarVisibilityOff();
    walls_actor->SetMapper(walls_mapper);
    walls_actor->GetProperty()->SetLighting(false);
    walls_actor->GetProperty()->SetColor(0, 0, 0);
    walls_actor->GetProperty()->SetLineWidth(2.0f);

    chains_mapper->SetInputData(chains);
    chains_mapper->SetScalarModeToUseCellData();
    chains_mapper->SetColorModeToDirectScalars();
    chains_actor->SetMapper(chains_mapper);
    chains_actor->GetProperty()->SetLighting(false);

    scene->AddActor(mesh_actor);
    scene->AddActor(walls_actor);
    scene->AddActor(chains_actor);
    scene->SetLayer(1);
    scene->InteractiveOff();
    scene->GetActiveCamera()->ParallelProjectionOn();
    background->SetLayer(0);
    background->InteractiveOff();
    background->AddActor2D(time_text);
    background->AddActor2D(title_text);
  }

  ~Impl() {
    ctx.make_current();
    ctx.window()->RemoveRenderer(scene);
    ctx.window()->RemoveRenderer(background);
  }

  void attach() {
    auto* w = ctx.window();
    if (!w->HasRenderer(background)) {
      // Other users of the context (plots) detach theirs; ours go back on.
      w->SetNumberOfLayers(std::max(2, w->GetNumberOfLayers()));
      w->AddRenderer(background);
      w->AddRenderer(scene);
    }
  }
  void detach() {
    ctx.window()->RemoveRenderer(scene);
    ctx.window()->RemoveRenderer(background);
  }

  // The fringe range [Pa] for this frame.
  FieldRange frame_range(const frame::Frame& f) const {
    switch (s.range) {
      case RangeMode::fixed:
        if (!(s.range_max > s.range_min))
          throw RenderError("fringe range fixed [" + std::to_string(s.range_min) + ", " + std::to_string(s.range_max) +
                            "]: max must be > min");
        return FieldRange{s.range_min, s.range_max};
      case RangeMode::global:
        if (!global_range.valid())
          throw RenderError(
              "fringe range \"global\": set_global_range() was not called (use global_field_range() "
              "over the run's frames)");
        return global_range;
      case RangeMode::per_frame:
        break;
    }
    return field_range(f, s.field);
  }

  void update_scalars(const frame::Frame& f, double lo_pa, double hi_pa, double scale) {
    const auto& v = f.cell_fields.at(s.field);
    const auto nc = f.n_cells();
    if (s.location == FieldLocation::cell) {
      cell_scalars->SetNumberOfValues(nc);
      double* dst = cell_scalars->GetPointer(0);
      for (std::int32_t c = 0; c < nc; ++c) dst[c] = v[c] / scale;
      cell_scalars->Modified();
      mesh->GetCellData()->SetScalars(cell_scalars);
      mesh->GetPointData()->SetScalars(nullptr);
      mesh_mapper->SetScalarModeToUseCellData();
      mesh_mapper->InterpolateScalarsBeforeMappingOff();
    } else {
      // Nodal average: unweighted mean of the cells sharing the node.
      const auto nn = f.n_nodes();
      nodal_sum.assign(nn, 0.0);
      nodal_count.assign(nn, 0);
      for (std::int32_t c = 0; c < nc; ++c)
        for (auto k = f.offset[c]; k < f.offset[c + 1]; ++k) {
          nodal_sum[f.conn[k]] += v[c];
          ++nodal_count[f.conn[k]];
        }
      point_scalars->SetNumberOfValues(nn);
      double* dst = point_scalars->GetPointer(0);
      for (std::int32_t i = 0; i < nn; ++i)
        dst[i] = nodal_count[i] ? nodal_sum[i] / nodal_count[i] / scale : lo_pa / scale;
      point_scalars->Modified();
      mesh->GetPointData()->SetScalars(point_scalars);
      mesh->GetCellData()->SetScalars(nullptr);
      mesh_mapper->SetScalarModeToUsePointData();
      // Map in texture space so band edges are sharp iso-lines inside cells.
      mesh_mapper->InterpolateScalarsBeforeMappingOn();
    }
    (void)hi_pa;
    mesh_mapper->ScalarVisibilityOn();
  }

  void update_lut(double lo, double hi) {
    const auto colors = band_colors(s.colormap, s.bands, s.reverse_colormap);
    lut->SetNumberOfTableValues(s.bands);
    for (int k = 0; k < s.bands; ++k) lut->SetTableValue(k, colors[k][0], colors[k][1], colors[k][2], 1.0);
    // A constant field still gets a valid, non-degenerate range.
    if (!(hi > lo)) {
      const double pad = std::max(std::fabs(lo) * 1e-6, 1e-30);
      lo -= pad;
      hi += pad;
    }
    lut->SetTableRange(lo, hi);
    lut->SetRampToLinear();
    lut->SetScaleToLinear();
    lut->Modified();
    info.range_lo = lo;
    info.range_hi = hi;
  }

  void update_walls(const frame::Frame& f, double z) {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> lines;
    if (s.show_walls)
      for (const auto& w : f.walls) {
        if (w.x.size() != w.y.size() || w.x.size() < 2) continue;
        const vtkIdType first = pts->GetNumberOfPoints();
        for (std::size_t i = 0; i < w.x.size(); ++i) pts->InsertNextPoint(w.x[i], w.y[i], z);
        lines->InsertNextCell(static_cast<vtkIdType>(w.x.size()));
        for (std::size_t i = 0; i < w.x.size(); ++i) lines->InsertCellPoint(first + static_cast<vtkIdType>(i));
      }
    walls->SetPoints(pts);
    walls->SetLines(lines);
    walls_actor->SetVisibility(lines->GetNumberOfCells() > 0);
  }

  // Force chains as quads in world coordinates [m]: width_px * (m per px).
  void update_chains(const frame::Frame& f, double m_per_px, double z) {
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetNumberOfComponents(3);
    info.chain_segments = 0;
    if (s.force_chains.enabled) {
      const auto set = build_force_chains(f, s.force_chains);
      for (const auto& seg : set.segments) {
        const double dx = seg.x1 - seg.x0, dy = seg.y1 - seg.y0;
        const double len = std::hypot(dx, dy);
        if (!(len > 0)) continue;
        const double h = 0.5 * seg.width_px * m_per_px;
        const double nx = -dy / len * h, ny = dx / len * h;
        const vtkIdType b = pts->GetNumberOfPoints();
        pts->InsertNextPoint(seg.x0 + nx, seg.y0 + ny, z);
        pts->InsertNextPoint(seg.x0 - nx, seg.y0 - ny, z);
        pts->InsertNextPoint(seg.x1 - nx, seg.y1 - ny, z);
        pts->InsertNextPoint(seg.x1 + nx, seg.y1 + ny, z);
        const vtkIdType q[4] = {b, b + 1, b + 2, b + 3};
        quads->InsertNextCell(4, q);
        // The weakest drawn chain takes the map at 0.45, not 0, so that it
        // stays visible on a white background with the reversed gray map.
        const auto c =
            to_bytes(colormap_rgb(s.force_chains.colormap, 0.45 + 0.55 * seg.t, s.force_chains.reverse_colormap));
        const unsigned char uc[3] = {static_cast<unsigned char>(c[0]), static_cast<unsigned char>(c[1]),
                                     static_cast<unsigned char>(c[2])};
        colors->InsertNextTypedTuple(uc);
        ++info.chain_segments;
      }
    }
    chains->SetPoints(pts);
    chains->SetPolys(quads);
    chains->GetCellData()->SetScalars(colors);
    chains_actor->GetProperty()->SetOpacity(s.force_chains.opacity);
    chains_actor->SetVisibility(info.chain_segments > 0);
  }

  // The world box to show [m], before fitting to the plot area's aspect.
  void view_box(const frame::Frame& f, double& x0, double& x1, double& y0, double& y1) {
    const auto& v = s.view;
    auto node_box = [&](auto&& take) {
      x0 = y0 = std::numeric_limits<double>::infinity();
      x1 = y1 = -std::numeric_limits<double>::infinity();
      double* p = static_cast<double*>(mesh_points->GetVoidPointer(0));
      for (std::int32_t c = 0; c < f.n_cells(); ++c) {
        if (!take(c)) continue;
        for (auto k = f.offset[c]; k < f.offset[c + 1]; ++k) {
          const double* q = p + 3 * f.conn[k];
          x0 = std::min(x0, q[0]);
          x1 = std::max(x1, q[0]);
          y0 = std::min(y0, q[1]);
          y1 = std::max(y1, q[1]);
        }
      }
    };
    switch (v.kind) {
      case ViewSettings::Kind::whole_cell:
        x0 = f.x_min, x1 = f.x_max, y0 = f.y_min, y1 = f.y_max;
        if (!(x1 > x0) || !(y1 > y0)) node_box([](std::int32_t) { return true; });
        break;
      case ViewSettings::Kind::box:
        x0 = v.box_x_min, x1 = v.box_x_max, y0 = v.box_y_min, y1 = v.box_y_max;
        break;
      case ViewSettings::Kind::bodies:
        node_box([&](std::int32_t c) {
          return c < static_cast<std::int32_t>(f.cell_body.size()) &&
                 std::find(v.bodies.begin(), v.bodies.end(), f.cell_body[c]) != v.bodies.end();
        });
        break;
      case ViewSettings::Kind::element: {
        if (v.element < 0 || v.element >= f.n_cells())
          throw RenderError("view element " + std::to_string(v.element) + ": the frame has " +
                            std::to_string(f.n_cells()) + " cells");
        node_box([&](std::int32_t c) { return c == v.element; });
        // Show the element with its neighbourhood: 5 element sizes across.
        const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
        const double h = 2.5 * std::max(x1 - x0, y1 - y0);
        x0 = cx - h, x1 = cx + h, y0 = cy - h, y1 = cy + h;
        break;
      }
    }
    if (!(x1 > x0) || !(y1 > y0) || !std::isfinite(x0 + x1 + y0 + y1))
      throw RenderError("frame step " + std::to_string(f.step) + ": the view box [" + std::to_string(x0) + ", " +
                        std::to_string(x1) + "] x [" + std::to_string(y0) + ", " + std::to_string(y1) +
                        "] m is empty (no bodies selected, or a degenerate domain box)");
    const double m = v.margin * std::max(x1 - x0, y1 - y0);
    x0 -= m, x1 += m, y0 -= m, y1 += m;
  }

  void render(const frame::Frame& f, RgbImage& img) {
    if (s.width <= 0 || s.height <= 0)
      throw RenderError("fringe image size " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                        ": must be > 0");
    if (s.bands < 2) throw RenderError("fringe bands = " + std::to_string(s.bands) + ": must be >= 2");
    ctx.resize(s.width, s.height);
    ctx.make_current();
    attach();
    if (static_cast<std::int32_t>(f.cell_body.size()) != f.n_cells() && !f.cell_body.empty())
      throw RenderError("frame step " + std::to_string(f.step) + ": cell_body has " +
                        std::to_string(f.cell_body.size()) + " entries for " + std::to_string(f.n_cells()) + " cells");
    write_mesh_points(f, s.view.displacement_scale, mesh_points);
    write_mesh_cells(f, last_offset, last_conn, mesh, mesh_cells);
    // No mesh->Modified(): the points and scalars arrays carry their own
    // modification times, so VTK re-uploads them but keeps its index buffers
    // unless the cell array itself changed (write_mesh_cells).

    const int W = s.width, H = s.height;
    const int font = s.font_size > 0 ? s.font_size : std::max(10, H / 40);
    const auto ink = ink_for(s.background_rgb);
    const bool has_field = !s.field.empty();
    const bool bar_on = has_field && s.show_scalar_bar;

    // Plot area: leave the top for title/time and one side for the bar.
    double x0, x1, y0, y1;
    view_box(f, x0, x1, y0, y1);
    const int top = (s.show_time || !s.title.empty()) ? static_cast<int>(1.8 * font) : font / 2;
    int px0 = font / 2, py0 = top, px1 = W - font / 2, py1 = H - font / 2;
    const bool horizontal_bar = (x1 - x0) / (y1 - y0) >= double(px1 - px0) / double(py1 - py0);
    int bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;  // pixels, bottom-left origin (VTK display)
    if (bar_on) {
      if (horizontal_bar) {
        bar_h = static_cast<int>(4.2 * font);  // title, colour strip, labels
        py1 = H - bar_h - font / 2;
        bar_w = std::min(W - 2 * font, static_cast<int>(0.7 * W));
        bar_x = (W - bar_w) / 2;
        bar_y = font / 4;
      } else {
        bar_w = std::max(7 * font, W / 8);
        px1 = W - bar_w - font / 2;
        bar_h = std::min(H - top - font, static_cast<int>(0.8 * H));
        bar_x = W - bar_w;
        bar_y = (H - bar_h) / 2 - top / 2;
      }
    }
    if (px1 - px0 < 8 || py1 - py0 < 8)
      throw RenderError("fringe image " + std::to_string(W) + " x " + std::to_string(H) +
                        " px is too small for its labels");
    // Fit the box into the plot area at equal scales, centred.
    const int pw = px1 - px0, ph = py1 - py0;
    const double m_per_px = std::max((x1 - x0) / pw, (y1 - y0) / ph);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    info.view_x_min = cx - 0.5 * pw * m_per_px;
    info.view_x_max = cx + 0.5 * pw * m_per_px;
    info.view_y_min = cy - 0.5 * ph * m_per_px;
    info.view_y_max = cy + 0.5 * ph * m_per_px;
    info.plot_x0 = px0, info.plot_y0 = py0, info.plot_x1 = px1, info.plot_y1 = py1;
    // VTK viewports are normalised, origin bottom-left.
    scene->SetViewport(double(px0) / W, double(H - py1) / H, double(px1) / W, double(H - py0) / H);
    background->SetViewport(0, 0, 1, 1);
    background->SetBackground(s.background_rgb[0], s.background_rgb[1], s.background_rgb[2]);
    auto* cam = scene->GetActiveCamera();
    const double depth = 10.0 * std::max(x1 - x0, y1 - y0);
    cam->SetFocalPoint(cx, cy, 0);
    cam->SetPosition(cx, cy, depth);
    cam->SetViewUp(0, 1, 0);
    cam->SetParallelScale(0.5 * ph * m_per_px);
    cam->SetClippingRange(0.5 * depth, 1.5 * depth);

    // Fringe field, lookup table, scalar bar.
    info.bands = s.bands;
    if (has_field) {
      // field_range validates presence, length and finiteness for every mode.
      const FieldRange data = field_range(f, s.field);
      const FieldRange r_pa = s.range == RangeMode::per_frame ? data : frame_range(f);
      double scale = 1;
      const std::string unit = stress_unit_label(s.unit, std::max(std::fabs(r_pa.lo), std::fabs(r_pa.hi)), scale);
      update_lut(r_pa.lo / scale, r_pa.hi / scale);
      update_scalars(f, r_pa.lo, r_pa.hi, scale);
      info.scalar_bar_title = s.scalar_bar_title.empty() ? "[" + unit + "]" : s.scalar_bar_title + " [" + unit + "]";
    } else {
      mesh_mapper->ScalarVisibilityOff();
      mesh->GetCellData()->SetScalars(nullptr);
      mesh->GetPointData()->SetScalars(nullptr);
      mesh_actor->GetProperty()->SetColor(0.82, 0.82, 0.82);  // neutral grain colour
      info.scalar_bar_title.clear();
    }
    // Mean element size on screen, from the drawn cells' area (shoelace).
    const double area = drawn_cells_area(f, static_cast<const double*>(mesh_points->GetVoidPointer(0)));
    info.mean_cell_px = f.n_cells() > 0 ? std::sqrt(area / f.n_cells()) / m_per_px : 0;
    info.edges_drawn = s.show_edges && info.mean_cell_px >= s.min_edge_cell_px;
    auto* mp = mesh_actor->GetProperty();
    mp->SetEdgeVisibility(info.edges_drawn);
    mp->SetEdgeColor(s.edge_rgb[0], s.edge_rgb[1], s.edge_rgb[2]);

    if (bar_on) {
      ScalarBarLayout layout;
      layout.horizontal = horizontal_bar;
      layout.x = bar_x, layout.y = bar_y, layout.w = bar_w, layout.h = bar_h;
      layout.font = font;
      layout.ink = ink;
      bar.update(band_colors(s.colormap, s.bands, s.reverse_colormap), info.range_lo, info.range_hi,
                 info.scalar_bar_title, layout);
      info.bar_labels = bar.labels();
    } else {
      bar.set_visible(false);
      info.bar_labels.clear();
    }
    time_text->SetVisibility(s.show_time);
    if (s.show_time) {
      time_text->SetInput(format_time(f.time).c_str());
      use_font(time_text->GetTextProperty(), font, ink);
      time_text->GetTextProperty()->SetJustificationToLeft();
      time_text->GetTextProperty()->SetVerticalJustificationToTop();
      time_text->SetDisplayPosition(font / 2, H - font / 3);
    }
    title_text->SetVisibility(!s.title.empty());
    if (!s.title.empty()) {
      title_text->SetInput(s.title.c_str());
      use_font(title_text->GetTextProperty(), font, ink);
      title_text->GetTextProperty()->SetJustificationToCentered();
      title_text->GetTextProperty()->SetVerticalJustificationToTop();
      title_text->SetDisplayPosition(W / 2, H - font / 3);
    }

    // Overlays above the mesh (the camera looks down -z).
    const double z_over = 0.01 * depth;
    update_walls(f, z_over);
    update_chains(f, m_per_px, 2 * z_over);

    ctx.render_and_read(img);
    if (s.reject_flat_image)
      require_not_flat(img, "fringe frame step " + std::to_string(f.step) + " (t = " + std::to_string(f.time) + " s)");
  }
};

FringeRenderer::FringeRenderer(OffscreenContext& ctx, const FringeSettings& settings)
    : impl_(std::make_unique<Impl>(ctx, settings)) {}
FringeRenderer::~FringeRenderer() = default;

void FringeRenderer::set_settings(const FringeSettings& settings) { impl_->s = settings; }
const FringeSettings& FringeRenderer::settings() const { return impl_->s; }

void FringeRenderer::set_global_range(const FieldRange& r) {
  if (!r.valid()) throw RenderError("set_global_range: empty range (no frames, or no cells)");
  impl_->global_range = r;
}

RgbImage FringeRenderer::render(const frame::Frame& f) {
  RgbImage img;
  impl_->render(f, img);
  return img;
}

void FringeRenderer::render(const frame::Frame& f, RgbImage& img) { impl_->render(f, img); }

void FringeRenderer::render_png(const frame::Frame& f, const std::string& path) { write_png(path, render(f)); }

const FringeRenderInfo& FringeRenderer::last_info() const { return impl_->info; }

void FringeRenderer::world_to_pixel(double x, double y, int& px, int& py) const {
  const auto& i = impl_->info;
  const double m_per_px = (i.view_x_max - i.view_x_min) / (i.plot_x1 - i.plot_x0);
  px = i.plot_x0 + static_cast<int>(std::floor((x - i.view_x_min) / m_per_px));
  py = i.plot_y0 + static_cast<int>(std::floor((i.view_y_max - y) / m_per_px));
}

FieldRange global_field_range(const std::vector<std::string>& frame_paths, const std::string& field) {
  FieldRange r;
  for (const auto& p : frame_paths) r.include(field_range(frame::read_frame(p), field));
  return r;
}

}  // namespace granfem::render
