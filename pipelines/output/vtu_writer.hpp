// VTU/PVD time series that ParaView opens, written from frames as
// VTK XML (UnstructuredGrid, ASCII) by hand: pipelines/ must not link VTK
// (docs/ARCHITECTURE.md, Layers), and the format is a few lines (VTK file formats,
// "XML File Formats", vtk.org/wp-content/uploads/2015/04/file-formats.pdf).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "frame/frame.hpp"

namespace granfem::output {

// The VTU text of a frame: points (x, y, 0) [m], quads (VTK_QUAD = 9) and
// triangles (VTK_TRIANGLE = 5), cell data (body id and every cell field),
// point data (displacement [m]).
std::string vtu_text(const frame::Frame& f);

struct PvdEntry {
  double time = 0;   // [s]
  std::string file;  // relative to the .pvd
};
std::string pvd_text(const std::vector<PvdEntry>& entries);

}  // namespace granfem::output
