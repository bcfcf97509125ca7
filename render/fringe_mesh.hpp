// Internal to render/: the drawn mesh of a Frame as VTK geometry. Node
// positions (with the displacement scale) go into a vtkPoints, the cell
// connectivity into a vtkCellArray (rebuilt only when it changed), and the
// drawn cells' total area comes from those points. Every write checks the
// frame's arrays and throws RenderError naming the frame step.
#pragma once
#include <cstdint>
#include <vector>

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "frame/frame.hpp"

namespace granfem::render {

// Drawn node positions: x + (displacement_scale - 1) u, z = 0, as doubles.
// [in] f: the frame; displacement_scale: ViewSettings::displacement_scale.
// [out] points: one point per node.
void write_mesh_points(const frame::Frame& f, double displacement_scale, vtkPoints* points);

// The frame's triangles and quads into cells, set as mesh's polys. Skipped
// when f's connectivity equals [last_offset, last_conn], which then become
// f's connectivity.
void write_mesh_cells(const frame::Frame& f, std::vector<std::int32_t>& last_offset,
                      std::vector<std::int32_t>& last_conn, vtkPolyData* mesh, vtkCellArray* cells);

// Total area of the frame's cells [m^2] (shoelace), at the drawn positions
// xyz (3 doubles per node, as written by write_mesh_points).
double drawn_cells_area(const frame::Frame& f, const double* xyz);

}  // namespace granfem::render
