// Typed settings of the render stage. The pipeline fills these from
// the config (it owns the JSON keys and their validation); render/ only reads
// them. Every default is the one a movie of the paper's shear cell wants.
// No VTK and no JSON here, so that pipelines/ can include this header freely.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace granfem::render {

// Which headless OpenGL context render/ makes (offscreen_context.hpp).
enum class Backend {
  osmesa,  // Mesa's OSMesa (llvmpipe): needs no display, no GPU (the default)
  egl,     // EGL: a GPU's EGL device where one is present, else Mesa surfaceless
};

// Colour maps for fringe plots (colormap.hpp holds their tables).
enum class ColorMap {
  lsdyna,   // LS-PrePost-like rainbow: blue - cyan - green - yellow - red (default)
  viridis,  // perceptual, colour-blind safe (matplotlib's viridis)
  plasma,   // perceptual (matplotlib's plasma)
  inferno,  // perceptual (matplotlib's inferno)
  cividis,  // perceptual, designed for colour-vision deficiency
  gray,     // black to white
};

// How the fringe range [min, max] is chosen.
enum class RangeMode {
  fixed,      // FringeSettings::range_min / range_max, as given
  per_frame,  // each frame's own data min / max
  global,     // one range over the whole run (a movie needs it): the caller
              // sets it with FringeRenderer::set_global_range(), e.g. from
              // global_field_range() over all frames
};

// Units the scalar bar shows stress in. Frames carry Pa; psi divides by
// 6894.757293168 Pa/psi (1 lbf/in^2 = 4.4482216152605 N / (0.0254 m)^2).
enum class StressUnit { pa, psi };

// Per-cell ("cell") or nodal-averaged ("nodal") colouring.
enum class FieldLocation {
  cell,   // one flat colour per element: the raw element value
  nodal,  // area-unweighted average of the cells around each node, then
          // interpolated inside the cell (bands still drawn as discrete colours)
};

// What part of the domain the image shows.
struct ViewSettings {
  enum class Kind {
    whole_cell,  // Frame::x_min..x_max, y_min..y_max plus a margin
    box,         // box_* below [m]
    bodies,      // the bounding box of the listed bodies (Frame::cell_body ids)
    element,     // a box around one element (cell index) - the paper's Fig. 6-7
  };
  Kind kind = Kind::whole_cell;
  double box_x_min = 0, box_x_max = 0, box_y_min = 0, box_y_max = 0;  // [m], for Kind::box
  std::vector<std::int32_t> bodies;                                   // body ids, for Kind::bodies
  std::int32_t element = -1;                                          // cell index, for Kind::element
  double margin = 0.03;  // extra border, as a fraction of the viewed box's larger side [-]
  // Deformed shape: drawn positions are x + (displacement_scale - 1) * u, so
  // 1 shows the true deformed shape and e.g. 1000 magnifies steel's
  // micrometre deformation [-]. Needs Frame::ux, uy when != 1.
  double displacement_scale = 1.0;
};

// Force-chain overlay: one segment per contact, centroid to centroid
// (grain-grain) or centroid to contact point (grain-wall).
struct ForceChainSettings {
  bool enabled = false;
  // Threshold: segments with fn below threshold_factor * (mean fn of the
  // contacts with fn > 0) are not drawn; 0 draws every compressive contact,
  // 1 draws only those above the mean force [-].
  double threshold_factor = 1.0;
  double min_width_px = 1.0;  // width of a segment at the threshold force [px]
  double max_width_px = 8.0;  // width of the segment at the largest force of the frame [px]
  // Colour by normal force on this map, from t = 0.45 at the threshold force
  // to t = 1 at the largest (so the weakest drawn chain stays visible).
  ColorMap colormap = ColorMap::gray;
  bool reverse_colormap = true;  // gray reversed: strong chains dark on a light fringe
  double opacity = 1.0;          // [0, 1]
};

// Everything that decides how one frame image looks.
struct FringeSettings {
  int width = 1280, height = 720;   // image size [px]; a movie needs both even
  std::string field = "von_mises";  // Frame::cell_fields key; "" draws geometry only
  FieldLocation location = FieldLocation::cell;
  ColorMap colormap = ColorMap::lsdyna;
  bool reverse_colormap = false;
  int bands = 12;  // discrete fringe levels (>= 2)
  RangeMode range = RangeMode::per_frame;
  double range_min = 0, range_max = 0;  // [Pa], for RangeMode::fixed
  StressUnit unit = StressUnit::pa;
  bool show_scalar_bar = true;
  std::string scalar_bar_title = "von Mises";  // the unit is appended: "von Mises [MPa]"
  bool show_edges = true;                      // element edges
  // Edges are left out when the mean element is smaller than this on screen
  // [px]: denser edges only paint the fringes over in edge colour (200,000
  // elements of the paper's cell at 1080p are ~2 px across). 0: always draw.
  double min_edge_cell_px = 4.0;
  std::array<double, 3> edge_rgb = {0.15, 0.15, 0.15};     // [0, 1]
  bool show_walls = true;                                  // Frame::walls polylines
  bool show_time = true;                                   // "t = 1.234 ms" in the upper left
  std::string title;                                       // upper centre; "" for none
  std::array<double, 3> background_rgb = {1.0, 1.0, 1.0};  // [0, 1]
  int font_size = 0;                                       // text height [px]; 0 = height / 40
  ViewSettings view;
  ForceChainSettings force_chains;
  // A frame whose pixels are all one colour is an error, not an image:
  // render() throws RenderError then. Off only for deliberately empty frames.
  bool reject_flat_image = true;
};

// H.264 MP4 (movie_encoder.hpp).
struct MovieSettings {
  double fps = 25;  // frames per second of the movie
  int crf = 20;     // x264 constant rate factor: 0 lossless .. 51 worst; ~18 looks lossless
  // x264 speed preset (ultrafast .. veryslow). ultrafast: a 1080p frame in
  // ~18 ms of CPU against ~37 ms for veryfast (measured here), which the 40 ms
  // per rendered-and-encoded frame budget (bench/results/render.md) needs on 2 cores; at the
  // same crf the files are larger, not worse-looking, for flat fringe colours.
  std::string preset = "ultrafast";
  bool png_sequence = false;  // also write DIR/NAME_000000.png per frame
};

// One line of a plot (plot.hpp).
struct PlotSeries {
  std::string label;         // legend entry
  std::vector<double> x, y;  // same length
  bool markers = false;      // draw a marker at each point as well as the line
};

// A 2D line plot (VTK charts, offscreen).
struct PlotSettings {
  int width = 1024, height = 768;  // [px]
  std::string title;
  std::string x_label;  // with its unit, e.g. "time [s]"
  std::string y_label;  // with its unit, e.g. "kinetic energy [J/m]"
  bool legend = true;
  bool log_y = false;
  int font_size = 18;  // axis title size [px]
};

}  // namespace granfem::render
