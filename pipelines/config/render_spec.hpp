// The "render" section: how frames become images (colour map, size, ranges,
// force-chain drawing). Changing only these re-renders without re-solving
// (they are not part of the solver cache key). Mapped onto render/'s own
// settings structs in pipelines/run/render_stage.cpp.
#pragma once
#include <string>

#include "solver/core/types.hpp"

namespace granfem::config {

struct RenderSpec {
  std::string backend = "osmesa";     // osmesa | egl
  int width = 1600, height = 400;     // image size [px]
  std::string colormap = "lsdyna";    // lsdyna | viridis | plasma | inferno | cividis | gray
  int bands = 12;                     // fringe levels [-]
  std::string range = "global";       // global | frame | fixed
  Real range_min = 0, range_max = 0;  // fixed range [Pa]
  bool edges = true;                  // draw element edges
  bool nodal = false;                 // nodal-averaged colouring (default: per element)
  std::string title;                  // image title ("" none)
  Real displacement_scale = 1;        // deformed shape exaggeration [-]
  Real chain_threshold = 1;           // draw chains above this x mean normal force [-]
  Real chain_max_width = 6;           // [px]
};

}  // namespace granfem::config
