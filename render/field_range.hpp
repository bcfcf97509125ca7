// Fringe ranges: a field's min and max over one frame or over a run (a movie
// needs one global range so that a colour means the same stress throughout).
#pragma once
#include <limits>
#include <string>

#include "frame/frame.hpp"

namespace granfem::render {

struct FieldRange {
  double lo = std::numeric_limits<double>::infinity();  // [field unit, Pa for stress]
  double hi = -std::numeric_limits<double>::infinity();
  bool valid() const { return lo <= hi; }
  // Widens this range to include [other.lo, other.hi].
  void include(const FieldRange& other);
  void include(double v);
};

// Min and max of f.cell_fields[field]. Throws RenderError when the field is
// missing, has the wrong length, or holds a non-finite value (naming the cell).
FieldRange field_range(const frame::Frame& f, const std::string& field);

}  // namespace granfem::render
