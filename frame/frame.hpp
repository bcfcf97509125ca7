// The frame data model: the one interface between solving and rendering
// (docs/ARCHITECTURE.md, Contracts). A Frame is a snapshot of what render/ needs and nothing else:
// node positions, cell connectivity, named per-cell fields, body centroids,
// per-body-pair contact resultants, wall geometry, time. No dependencies.
//
// Frames are written to disk (write_frame) by the pipeline and read back by
// render/, so that re-rendering never re-solves (MFEM DataCollection).
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace granfem::frame {

struct BodyState {
  double cx = 0, cy = 0;   // centroid [m]
  std::int32_t group = 0;  // contact group
  // The 4 bytes the compiler would pad with, named and always 0: frames are
  // written as raw structs, and implicit padding put undefined bytes (stale
  // heap contents) into otherwise identical files (test FrameIo.FileBytesAreThoseOfTheValues).
  std::int32_t reserved = 0;
};
static_assert(sizeof(BodyState) == 2 * sizeof(double) + 2 * sizeof(std::int32_t),
              "BodyState must have no implicit padding (its bytes are written to frame files)");

// One contact resultant: between two bodies, or a body and a wall (body_b < 0:
// wall -body_b - 1; then the segment goes from the centroid to the point).
struct Contact {
  std::int32_t body_a = 0, body_b = 0;
  double fn = 0, ft = 0;  // normal and tangential force [N/m]
  double px = 0, py = 0;  // contact point [m]
};
static_assert(sizeof(Contact) == 2 * sizeof(std::int32_t) + 4 * sizeof(double),
              "Contact must have no implicit padding (its bytes are written to frame files)");

// A wall as a polyline to draw (asperities included) [m].
struct WallPolyline {
  std::vector<double> x, y;
};

struct Frame {
  double time = 0;  // [s]
  std::int64_t step = 0;
  std::vector<double> x, y;    // node positions [m]
  std::vector<double> ux, uy;  // node displacements from the reference [m] (for displacement scaling)
  // Cells: cell c has nodes conn[offset[c] .. offset[c+1]) (3 or 4, counter-clockwise).
  std::vector<std::int32_t> offset;  // n_cells + 1 entries, offset[0] = 0
  std::vector<std::int32_t> conn;
  std::vector<std::int32_t> cell_body;
  std::map<std::string, std::vector<double>> cell_fields;  // e.g. "von_mises" [Pa], one per cell
  std::vector<BodyState> bodies;
  std::vector<Contact> contacts;
  std::vector<WallPolyline> walls;
  std::map<std::string, double> scalars;  // e.g. "kinetic_energy" [J/m]
  // Domain box for a whole-cell view [m].
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;

  std::int32_t n_cells() const { return offset.empty() ? 0 : static_cast<std::int32_t>(offset.size()) - 1; }
  std::int32_t n_nodes() const { return static_cast<std::int32_t>(x.size()); }
};

// A frame file that cannot be read or written (the message names the path
// and the fault: cannot open, truncated, bad magic, implausible length).
class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Binary, versioned, little-endian. write_frame writes to path + ".tmp" and
// renames, so a reader never sees a frame being written; one truncated
// afterwards (a full disk, a copy cut short) is detected: no array is read
// past the file's end. Throws FrameError naming the path on any I/O or
// format fault.
void write_frame(const std::string& path, const Frame& f);
Frame read_frame(const std::string& path);

}  // namespace granfem::frame
