// The drawn mesh of a Frame as VTK geometry (fringe_mesh.hpp).
#include "render/fringe_mesh.hpp"

#include <cmath>
#include <cstddef>
#include <string>

#include <vtkIdTypeArray.h>
#include <vtkNew.h>

#include "render/render_error.hpp"

namespace granfem::render {

void write_mesh_points(const frame::Frame& f, double displacement_scale, vtkPoints* points) {
  const auto n = f.n_nodes();
  if (static_cast<std::int32_t>(f.y.size()) != n)
    throw RenderError("frame step " + std::to_string(f.step) + ": x has " + std::to_string(n) + " nodes, y " +
                      std::to_string(f.y.size()));
  const double extra = displacement_scale - 1.0;
  if (extra != 0.0 && (static_cast<std::int32_t>(f.ux.size()) != n || static_cast<std::int32_t>(f.uy.size()) != n))
    throw RenderError("frame step " + std::to_string(f.step) + ": displacement_scale " +
                      std::to_string(displacement_scale) + " needs ux, uy for all " + std::to_string(n) +
                      " nodes (the frame has " + std::to_string(f.ux.size()) + ")");
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto* p = static_cast<double*>(points->GetVoidPointer(0));
  for (std::int32_t i = 0; i < n; ++i) {
    p[3 * i] = extra != 0.0 ? f.x[i] + extra * f.ux[i] : f.x[i];
    p[3 * i + 1] = extra != 0.0 ? f.y[i] + extra * f.uy[i] : f.y[i];
    p[3 * i + 2] = 0.0;
    if (!std::isfinite(p[3 * i]) || !std::isfinite(p[3 * i + 1]))
      throw RenderError("frame step " + std::to_string(f.step) + ": node " + std::to_string(i) +
                        " has a non-finite position");
  }
  points->Modified();
}

void write_mesh_cells(const frame::Frame& f, std::vector<std::int32_t>& last_offset,
                      std::vector<std::int32_t>& last_conn, vtkPolyData* mesh, vtkCellArray* cells) {
  const auto nc = f.n_cells();
  if (static_cast<std::size_t>(nc) > 0 &&
      (f.offset.front() != 0 || f.offset.back() != static_cast<std::int32_t>(f.conn.size())))
    throw RenderError("frame step " + std::to_string(f.step) + ": offset[] does not span conn[]");
  if (f.offset == last_offset && f.conn == last_conn) return;
  for (std::int32_t c = 0; c < nc; ++c) {
    // In 64 bits: offsets read from a damaged file may lie far apart.
    const std::int64_t k = std::int64_t{f.offset[c + 1]} - f.offset[c];
    if (k < 3 || k > 4)
      throw RenderError("frame step " + std::to_string(f.step) + ": cell " + std::to_string(c) + " has " +
                        std::to_string(k) + " nodes (3 or 4 expected)");
  }
  for (std::size_t i = 0; i < f.conn.size(); ++i)
    if (f.conn[i] < 0 || f.conn[i] >= f.n_nodes())
      throw RenderError("frame step " + std::to_string(f.step) + ": conn[" + std::to_string(i) + "] = " +
                        std::to_string(f.conn[i]) + " is not a node (0.." + std::to_string(f.n_nodes() - 1) + ")");
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(f.offset.size()));
  for (std::size_t i = 0; i < f.offset.size(); ++i) offsets->SetValue(static_cast<vtkIdType>(i), f.offset[i]);
  conn->SetNumberOfValues(static_cast<vtkIdType>(f.conn.size()));
  for (std::size_t i = 0; i < f.conn.size(); ++i) conn->SetValue(static_cast<vtkIdType>(i), f.conn[i]);
  if (f.offset.empty()) offsets->InsertNextValue(0);
  cells->SetData(offsets, conn);
  mesh->SetPolys(cells);
  last_offset = f.offset;
  last_conn = f.conn;
}

double drawn_cells_area(const frame::Frame& f, const double* xyz) {
  double area = 0;
  for (std::int32_t c = 0; c < f.n_cells(); ++c) {
    double a = 0;
    const auto b = f.offset[c], e = f.offset[c + 1];
    for (auto k = b; k < e; ++k) {
      const double* p0 = xyz + 3 * f.conn[k];
      const double* p1 = xyz + 3 * f.conn[k + 1 < e ? k + 1 : b];
      a += p0[0] * p1[1] - p1[0] * p0[1];
    }
    area += 0.5 * std::fabs(a);
  }
  return area;
}

}  // namespace granfem::render
