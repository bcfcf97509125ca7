// The fringe scalar bar (scalar_bar.hpp).
#include "render/scalar_bar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkProperty2D.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

namespace granfem::render {

void use_font(vtkTextProperty* p, int size_px, const std::array<double, 3>& rgb) {
  p->SetFontFamily(VTK_FONT_FILE);
  p->SetFontFile(GRANFEM_FONT_FILE);  // one font for every label: stable images
  p->SetFontSize(size_px);
  p->SetColor(rgb[0], rgb[1], rgb[2]);
  p->SetBold(false);
  p->SetItalic(false);
  p->SetShadow(false);
}

std::string format_bar_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

ScalarBar::ScalarBar(vtkRenderer* renderer) : renderer_(renderer) {
  swatch_mapper_->SetInputData(swatches_);
  swatch_mapper_->SetScalarModeToUseCellData();
  swatch_mapper_->SetColorModeToDirectScalars();
  swatch_actor_->SetMapper(swatch_mapper_);
  outline_mapper_->SetInputData(outline_);
  outline_mapper_->ScalarVisibilityOff();
  outline_actor_->SetMapper(outline_mapper_);
  renderer_->AddActor2D(swatch_actor_);
  renderer_->AddActor2D(outline_actor_);
  renderer_->AddActor2D(title_);
}

vtkTextActor* ScalarBar::label_actor(std::size_t i) {
  while (label_actors_.size() <= i) {
    auto a = vtkSmartPointer<vtkTextActor>::New();
    renderer_->AddActor2D(a);
    label_actors_.push_back(a);
  }
  return label_actors_[i];
}

void ScalarBar::set_visible(bool on) {
  swatch_actor_->SetVisibility(on);
  outline_actor_->SetVisibility(on);
  title_->SetVisibility(on);
  if (!on)
    for (auto& a : label_actors_) a->SetVisibility(false);
}

void ScalarBar::update(const std::vector<Rgb>& colors, double lo, double hi, const std::string& title,
                       const ScalarBarLayout& L) {
  set_visible(true);
  const int n = static_cast<int>(colors.size());
  const int label_font = std::max(8, static_cast<int>(0.85 * L.font));
  // Geometry of the colour strip inside the box: title above, labels below
  // (horizontal) or beside (vertical).
  int sx0, sy0, sx1, sy1;
  if (L.horizontal) {
    sx0 = L.x;
    sx1 = L.x + L.w;
    sy1 = L.y + L.h - static_cast<int>(1.5 * L.font);  // below the title
    sy0 = L.y + static_cast<int>(1.3 * label_font);
  } else {
    sx0 = L.x;
    sx1 = L.x + std::max(L.font, L.w / 4);
    sy0 = L.y;
    sy1 = L.y + L.h - static_cast<int>(1.5 * L.font);
  }
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  for (int k = 0; k < n; ++k) {
    double a0, a1, b0, b1;  // swatch k box
    if (L.horizontal) {
      a0 = sx0 + (sx1 - sx0) * double(k) / n, a1 = sx0 + (sx1 - sx0) * double(k + 1) / n, b0 = sy0, b1 = sy1;
    } else {
      a0 = sx0, a1 = sx1, b0 = sy0 + (sy1 - sy0) * double(k) / n, b1 = sy0 + (sy1 - sy0) * double(k + 1) / n;
    }
    const vtkIdType base = pts->GetNumberOfPoints();
    pts->InsertNextPoint(a0, b0, 0);
    pts->InsertNextPoint(a1, b0, 0);
    pts->InsertNextPoint(a1, b1, 0);
    pts->InsertNextPoint(a0, b1, 0);
    const vtkIdType q[4] = {base, base + 1, base + 2, base + 3};
    quads->InsertNextCell(4, q);
    const auto c = to_bytes(colors[k]);
    const unsigned char uc[3] = {static_cast<unsigned char>(c[0]), static_cast<unsigned char>(c[1]),
                                 static_cast<unsigned char>(c[2])};
    rgb->InsertNextTypedTuple(uc);
  }
  swatches_->SetPoints(pts);
  swatches_->SetPolys(quads);
  swatches_->GetCellData()->SetScalars(rgb);

  vtkNew<vtkPoints> opts;
  vtkNew<vtkCellArray> loop;
  opts->InsertNextPoint(sx0, sy0, 0);
  opts->InsertNextPoint(sx1, sy0, 0);
  opts->InsertNextPoint(sx1, sy1, 0);
  opts->InsertNextPoint(sx0, sy1, 0);
  const vtkIdType l[5] = {0, 1, 2, 3, 0};
  loop->InsertNextCell(5, l);
  outline_->SetPoints(opts);
  outline_->SetLines(loop);
  outline_actor_->GetProperty()->SetColor(L.ink[0], L.ink[1], L.ink[2]);
  outline_actor_->GetProperty()->SetLineWidth(1.0f);

  // Labels on band boundaries, thinned so that they do not collide.
  const int along = L.horizontal ? sx1 - sx0 : sy1 - sy0;
  const int room = L.horizontal ? 5 * label_font : static_cast<int>(1.6 * label_font);
  int step = 1;
  while (step < n && along * step / n < room) ++step;
  labels_.clear();
  std::size_t used = 0;
  // Label `text` at band boundary k of n (k = n: the top end).
  const auto place_label = [&](std::string text, int k) {
    labels_.push_back(std::move(text));
    vtkTextActor* a = label_actor(used++);
    a->SetVisibility(true);
    a->SetInput(labels_.back().c_str());
    use_font(a->GetTextProperty(), label_font, L.ink);
    if (L.horizontal) {
      a->GetTextProperty()->SetJustificationToCentered();
      a->GetTextProperty()->SetVerticalJustificationToTop();
      a->SetDisplayPosition(sx0 + (sx1 - sx0) * k / n, sy0 - label_font / 4);
    } else {
      a->GetTextProperty()->SetJustificationToLeft();
      a->GetTextProperty()->SetVerticalJustificationToCentered();
      a->SetDisplayPosition(sx1 + label_font / 2, sy0 + (sy1 - sy0) * k / n);
    }
  };
  for (int k = 0; k <= n; k += step) place_label(format_bar_label(lo + (hi - lo) * k / n), k);
  // The top end always gets its label (the range maximum), replacing a
  // thinned-out neighbour that would collide with it.
  if ((n % step) != 0) {
    if (used > 1 && (n - (n / step) * step) * along / n < room) {
      --used;
      labels_.pop_back();
    }
    place_label(format_bar_label(hi), n);
  }
  for (std::size_t i = used; i < label_actors_.size(); ++i) label_actors_[i]->SetVisibility(false);

  title_->SetInput(title.c_str());
  use_font(title_->GetTextProperty(), L.font, L.ink);
  title_->GetTextProperty()->SetVerticalJustificationToTop();
  if (L.horizontal) {
    title_->GetTextProperty()->SetJustificationToCentered();
    title_->SetDisplayPosition((sx0 + sx1) / 2, L.y + L.h);
  } else {
    title_->GetTextProperty()->SetJustificationToLeft();
    title_->SetDisplayPosition(L.x, L.y + L.h);
  }
}

}  // namespace granfem::render
