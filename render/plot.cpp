// Line plots with VTK charts (vtkChartXY) drawn offscreen into the run's
// OffscreenContext through a vtkContextActor (plot.hpp). Series colours are
// matplotlib's "tab10" qualitative palette, so that overlaid runs are told
// apart; every text uses the one DejaVu Sans font.
#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "render/render_error.hpp"
#include "render/scalar_bar.hpp"  // use_font

namespace granfem::render {
namespace {

constexpr unsigned char kTab10[10][3] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                         {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                         {188, 189, 34},  {23, 190, 207}};

void check_series(const std::vector<PlotSeries>& series, const PlotSettings& s) {
  if (series.empty()) throw RenderError("plot \"" + s.title + "\": no series");
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& p = series[i];
    const std::string name = "plot \"" + s.title + "\" series " + std::to_string(i) + " (\"" + p.label + "\")";
    if (p.x.size() != p.y.size())
      throw RenderError(name + ": " + std::to_string(p.x.size()) + " x values, " + std::to_string(p.y.size()) +
                        " y values");
    if (p.x.empty()) throw RenderError(name + ": no points");
    for (std::size_t k = 0; k < p.x.size(); ++k) {
      if (!std::isfinite(p.x[k]) || !std::isfinite(p.y[k]))
        throw RenderError(name + ": point " + std::to_string(k) + " is not finite");
      if (s.log_y && !(p.y[k] > 0))
        throw RenderError(name + ": point " + std::to_string(k) + " has y = " + std::to_string(p.y[k]) +
                          " <= 0 on a logarithmic axis");
    }
  }
}

}  // namespace

RgbImage render_plot(OffscreenContext& ctx, const std::vector<PlotSeries>& series, const PlotSettings& s) {
  check_series(series, s);
  if (s.width <= 0 || s.height <= 0)
    throw RenderError("plot \"" + s.title + "\": size " + std::to_string(s.width) + " x " + std::to_string(s.height));
  ctx.resize(s.width, s.height);
  ctx.make_current();
  const std::array<double, 3> ink = {0, 0, 0};

  vtkNew<vtkChartXY> chart;
  vtkNew<vtkContextScene> scene;
  vtkNew<vtkContextActor> actor;
  vtkNew<vtkRenderer> renderer;
  scene->AddItem(chart);
  actor->SetScene(scene);
  renderer->AddActor(actor);
  renderer->SetBackground(1, 1, 1);
  scene->SetRenderer(renderer);

  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& p = series[i];
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> xs, ys;
    xs->SetName("x");
    ys->SetName(p.label.empty() ? ("series " + std::to_string(i)).c_str() : p.label.c_str());
    xs->SetNumberOfValues(static_cast<vtkIdType>(p.x.size()));
    ys->SetNumberOfValues(static_cast<vtkIdType>(p.y.size()));
    for (std::size_t k = 0; k < p.x.size(); ++k) {
      xs->SetValue(static_cast<vtkIdType>(k), p.x[k]);
      // Logarithmic y: the chart gets log10(y) on a linear axis with decade
      // ticks labelled 1e<k> (below). VTK 9.1's own log axis (vtkAxis::
      // SetLogScale) drew the points of a many-decade series at wrong heights.
      ys->SetValue(static_cast<vtkIdType>(k), s.log_y ? std::log10(p.y[k]) : p.y[k]);
    }
    table->AddColumn(xs);
    table->AddColumn(ys);
    tables.push_back(table);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    const auto* c = kTab10[i % 10];
    line->SetColor(c[0], c[1], c[2], 255);
    line->SetWidth(2.0f);
    line->SetLabel(p.label);
    if (auto* pl = vtkPlotLine::SafeDownCast(line)) {
      pl->SetMarkerStyle(p.markers ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
      pl->SetMarkerSize(6.0f);
    }
  }
  chart->SetShowLegend(s.legend && series.size() > 1 ? true : (s.legend && !series[0].label.empty()));
  use_font(chart->GetLegend()->GetLabelProperties(), std::max(8, s.font_size * 5 / 6), ink);
  // Outside the plot area (to its right), so that it never hides data.
  chart->GetLegend()->SetInline(false);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->SetTitle(s.title);
  use_font(chart->GetTitleProperties(), s.font_size * 7 / 6, ink);
  chart->GetTitleProperties()->SetJustificationToCentered();
  chart->GetTitleProperties()->SetBold(false);
  vtkAxis* xa = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* ya = chart->GetAxis(vtkAxis::LEFT);
  xa->SetTitle(s.x_label);
  ya->SetTitle(s.y_label);
  if (s.log_y) {
    // Decade ticks over the data's range, labelled as powers of ten.
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& p : series)
      for (double y : p.y) {
        lo = std::min(lo, std::log10(y));
        hi = std::max(hi, std::log10(y));
      }
    const double k0 = std::floor(lo), k1 = std::max(std::ceil(hi), k0 + 1);
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    for (double k = k0; k <= k1; k += 1) {
      ticks->InsertNextValue(k);
      labels->InsertNextValue("1e" + std::to_string(static_cast<int>(k)));
    }
    ya->SetCustomTickPositions(ticks, labels);
    ya->SetBehavior(vtkAxis::FIXED);
    ya->SetRange(k0, k1);
  }
  for (vtkAxis* a : {xa, ya}) {
    use_font(a->GetTitleProperties(), s.font_size, ink);
    use_font(a->GetLabelProperties(), std::max(8, s.font_size * 5 / 6), ink);
    a->GetTitleProperties()->SetBold(false);
    a->GetGridPen()->SetColor(220, 220, 220, 255);
  }
  ya->GetTitleProperties()->SetOrientation(90);

  // Only the plot is drawn: park the window's other renderers (fringe ones).
  auto* w = ctx.window();
  std::vector<vtkSmartPointer<vtkRenderer>> parked;
  vtkRendererCollection* rc = w->GetRenderers();
  rc->InitTraversal();
  while (vtkRenderer* r = rc->GetNextItem()) parked.emplace_back(r);
  for (auto& r : parked) w->RemoveRenderer(r);
  w->AddRenderer(renderer);
  RgbImage img;
  try {
    img = ctx.render_and_read();
  } catch (...) {
    w->RemoveRenderer(renderer);
    for (auto& r : parked) w->AddRenderer(r);
    throw;
  }
  w->RemoveRenderer(renderer);
  for (auto& r : parked) w->AddRenderer(r);
  require_not_flat(img, "plot \"" + s.title + "\"");
  return img;
}

void write_plot_png(OffscreenContext& ctx, const std::vector<PlotSeries>& series, const PlotSettings& s,
                    const std::string& path) {
  write_png(path, render_plot(ctx, series, s));
}

}  // namespace granfem::render
