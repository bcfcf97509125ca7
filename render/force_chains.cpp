// Force-chain segments. A chain segment joins the centroids of two
// grains in contact, or a grain's centroid and its contact point on a wall
// (frame.hpp: body_b < 0 is wall -body_b - 1), as in the force-chain
// pictures of granular mechanics (e.g. Majmudar & Behringer, Nature 435
// (2005) 1079). Widths grow linearly with the normal force.
#include "render/force_chains.hpp"

#include <algorithm>
#include <cmath>

#include "render/render_error.hpp"

namespace granfem::render {

ForceChainSet build_force_chains(const frame::Frame& f, const ForceChainSettings& s) {
  if (!(s.min_width_px > 0) || !(s.max_width_px >= s.min_width_px))
    throw RenderError("force chains: widths min " + std::to_string(s.min_width_px) + " px, max " +
                      std::to_string(s.max_width_px) + " px: need 0 < min <= max");
  if (!(s.threshold_factor >= 0))
    throw RenderError("force chains: threshold_factor " + std::to_string(s.threshold_factor) + ": must be >= 0");
  ForceChainSet out;
  const auto n_bodies = static_cast<std::int32_t>(f.bodies.size());
  double sum = 0;
  std::size_t n_compressive = 0;
  for (std::size_t i = 0; i < f.contacts.size(); ++i) {
    const auto& c = f.contacts[i];
    if (c.body_a < 0 || c.body_a >= n_bodies || c.body_b >= n_bodies)
      throw RenderError("frame step " + std::to_string(f.step) + ": contact " + std::to_string(i) + " joins bodies " +
                        std::to_string(c.body_a) + " and " + std::to_string(c.body_b) + " but the frame has " +
                        std::to_string(n_bodies) + " bodies");
    if (!std::isfinite(c.fn))
      throw RenderError("frame step " + std::to_string(f.step) + ": contact " + std::to_string(i) +
                        " has a non-finite normal force");
    if (c.fn > 0) {
      sum += c.fn;
      ++n_compressive;
      out.max_fn = std::max(out.max_fn, c.fn);
    }
  }
  if (n_compressive == 0) return out;
  out.mean_fn = sum / static_cast<double>(n_compressive);
  out.threshold_fn = s.threshold_factor * out.mean_fn;
  const double span = out.max_fn - out.threshold_fn;
  for (const auto& c : f.contacts) {
    if (!(c.fn > 0) || c.fn < out.threshold_fn) continue;
    ChainSegment seg;
    seg.x0 = f.bodies[c.body_a].cx;
    seg.y0 = f.bodies[c.body_a].cy;
    if (c.body_b >= 0) {
      seg.x1 = f.bodies[c.body_b].cx;
      seg.y1 = f.bodies[c.body_b].cy;
    } else {
      seg.x1 = c.px;
      seg.y1 = c.py;
    }
    seg.fn = c.fn;
    // Linear in force from the threshold (min width) to the frame's largest
    // force (max width); all forces equal: the largest width.
    seg.t = span > 0 ? (c.fn - out.threshold_fn) / span : 1.0;
    seg.width_px = s.min_width_px + seg.t * (s.max_width_px - s.min_width_px);
    out.segments.push_back(seg);
  }
  return out;
}

}  // namespace granfem::render
