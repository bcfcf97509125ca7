// Force chains: one segment per compressive contact, from the
// centroid of body a to the centroid of body b, or to the contact point when b
// is a wall; width and colour grow with the normal force; a threshold keeps
// only the strong ones. Pure geometry, no VTK: the renderer draws the segments.
#pragma once
#include <vector>

#include "frame/frame.hpp"
#include "render/render_settings.hpp"

namespace granfem::render {

struct ChainSegment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // end points [m] (undeformed-scale positions)
  double fn = 0;                          // normal force [N/m]
  double width_px = 0;                    // drawn width [px]
  double t = 0;                           // colour parameter [0, 1]: 0 at threshold, 1 at max force
};

struct ForceChainSet {
  std::vector<ChainSegment> segments;
  double threshold_fn = 0;  // force below which segments are dropped [N/m]
  double max_fn = 0;        // largest fn of the frame [N/m]
  double mean_fn = 0;       // mean fn of the compressive contacts [N/m]
};

// [in] f: the frame (bodies, contacts); s: threshold and widths.
// [out] the segments to draw, widths linear in fn from min_width_px at the
// threshold to max_width_px at the frame's largest force. Contacts whose
// body ids are out of range throw RenderError naming the contact.
ForceChainSet build_force_chains(const frame::Frame& f, const ForceChainSettings& s);

}  // namespace granfem::render
