// Line plots through VTK charts, offscreen: velocity profiles,
// energy histories, a von Mises history, a solid-fraction profile. Series of
// (x, y) with labels, axis titles with units, a legend, written as PNG beside
// the CSV they show. Uses the run's OffscreenContext.
#pragma once
#include <string>
#include <vector>

#include "render/image.hpp"
#include "render/offscreen_context.hpp"
#include "render/render_settings.hpp"

namespace granfem::render {

// [in] ctx: the context (resized to s.width x s.height); series: at least one,
// each with x.size() == y.size() >= 1, finite values (else RenderError naming
// the series and index). [out] the image.
RgbImage render_plot(OffscreenContext& ctx, const std::vector<PlotSeries>& series, const PlotSettings& s);

// render_plot() then write_png().
void write_plot_png(OffscreenContext& ctx, const std::vector<PlotSeries>& series, const PlotSettings& s,
                    const std::string& path);

}  // namespace granfem::render
