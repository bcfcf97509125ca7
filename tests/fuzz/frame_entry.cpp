// The frame-file fuzz entry (fuzz_entries.hpp): frame::read_frame, then what
// the fringe renderer does with a frame before it draws (render/
// fringe_renderer.cpp: the cell_body check, points, cells, the drawn area,
// each field's range, the force chains). No OpenGL
// context: the drawing itself reads only what these checks have passed.
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "render/field_range.hpp"
#include "render/force_chains.hpp"
#include "render/fringe_mesh.hpp"
#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace granfem::fuzz {

std::string frame_input(const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input("frame.gfr", data, size);
  std::string refusals;
  refusals += refusal_of([&] {
    const frame::Frame f = frame::read_frame(path);
    refusals += refusal_of([&] {
      render::ForceChainSettings s;
      s.enabled = true;
      (void)render::build_force_chains(f, s);
    });
    for (const auto& field : f.cell_fields)
      refusals += refusal_of([&] { (void)render::field_range(f, field.first); });
    if (static_cast<std::int32_t>(f.cell_body.size()) != f.n_cells() && !f.cell_body.empty()) return;
    vtkNew<vtkPoints> points;
    vtkNew<vtkPolyData> mesh;
    vtkNew<vtkCellArray> cells;
    std::vector<std::int32_t> last_offset, last_conn;
    render::write_mesh_points(f, 1.0, points);
    render::write_mesh_cells(f, last_offset, last_conn, mesh, cells);
    (void)render::drawn_cells_area(f, static_cast<const double*>(points->GetVoidPointer(0)));
  });
  return refusals;
}

}  // namespace granfem::fuzz
