// Field ranges over a frame or a run (fringe scalar bars).
#include "render/field_range.hpp"

#include <cmath>

#include "render/render_error.hpp"

namespace granfem::render {

void FieldRange::include(const FieldRange& other) {
  if (!other.valid()) return;
  lo = std::min(lo, other.lo);
  hi = std::max(hi, other.hi);
}

void FieldRange::include(double v) {
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

FieldRange field_range(const frame::Frame& f, const std::string& field) {
  const auto it = f.cell_fields.find(field);
  if (it == f.cell_fields.end()) {
    std::string have;
    for (const auto& [name, v] : f.cell_fields) have += (have.empty() ? "" : ", ") + name;
    throw RenderError("frame step " + std::to_string(f.step) + ": no cell field \"" + field +
                      "\" (it has: " + (have.empty() ? "none" : have) + ")");
  }
  const auto& v = it->second;
  if (static_cast<std::int64_t>(v.size()) != f.n_cells())
    throw RenderError("frame step " + std::to_string(f.step) + ": cell field \"" + field + "\" has " +
                      std::to_string(v.size()) + " values for " + std::to_string(f.n_cells()) + " cells");
  FieldRange r;
  for (std::size_t c = 0; c < v.size(); ++c) {
    if (!std::isfinite(v[c]))
      throw RenderError("frame step " + std::to_string(f.step) + ": cell field \"" + field + "\" is " +
                        std::to_string(v[c]) + " at cell " + std::to_string(c) +
                        (c < f.cell_body.size() ? " (body " + std::to_string(f.cell_body[c]) + ")" : ""));
    r.include(v[c]);
  }
  return r;
}

}  // namespace granfem::render
