// Internal to render/: the fringe scalar bar, drawn as 2D geometry and text
// in display coordinates. VTK 9.1's vtkScalarBarActor was not used: its
// horizontal layout overlaps title and labels at movie font sizes, and its
// labels do not sit on band boundaries. Here every band is one swatch of
// exactly the colour its cells get, labels sit on band boundaries (thinned to
// fit), and the first and last labels are the range ends.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <vtkActor2D.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

#include "render/colormap.hpp"
#include "render/fringe_renderer.hpp"  // format_bar_label

namespace granfem::render {

struct ScalarBarLayout {
  bool horizontal = true;
  int x = 0, y = 0, w = 0, h = 0;  // the whole bar's box [px], VTK display coordinates (origin bottom-left)
  int font = 12;                   // title size [px]; labels 0.85 of it
  std::array<double, 3> ink = {0, 0, 0};
};

class ScalarBar {
 public:
  explicit ScalarBar(vtkRenderer* renderer);  // adds its actors to renderer (not owned)
  // [in] colors: one per band, low to high; lo, hi: range in display units;
  // title: with unit; layout: where. [out] labels(): the texts drawn.
  void update(const std::vector<Rgb>& colors, double lo, double hi, const std::string& title,
              const ScalarBarLayout& layout);
  void set_visible(bool on);
  const std::vector<std::string>& labels() const { return labels_; }

 private:
  vtkTextActor* label_actor(std::size_t i);
  vtkRenderer* renderer_;
  vtkNew<vtkPolyData> swatches_, outline_;
  vtkNew<vtkPolyDataMapper2D> swatch_mapper_, outline_mapper_;
  vtkNew<vtkActor2D> swatch_actor_, outline_actor_;
  vtkNew<vtkTextActor> title_;
  std::vector<vtkSmartPointer<vtkTextActor>> label_actors_;
  std::vector<std::string> labels_;
};

// Sets the one font (DejaVu Sans, GRANFEM_FONT_FILE) on a text property.
void use_font(class ::vtkTextProperty* p, int size_px, const std::array<double, 3>& rgb);

}  // namespace granfem::render
