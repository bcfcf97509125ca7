// RGB images in memory and as PNG files (VTK's PNG reader and writer).
#include "render/image.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <unordered_set>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include "render/render_error.hpp"

namespace granfem::render {

void write_png(const std::string& path, const RgbImage& img) {
  if (img.width <= 0 || img.height <= 0 || img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3)
    throw RenderError("write_png " + path + ": image is empty or its buffer size does not match " +
                      std::to_string(img.width) + " x " + std::to_string(img.height));
  vtkNew<vtkImageData> data;
  data->SetDimensions(img.width, img.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
  // vtkImageData rows go bottom-up.
  const std::size_t row = static_cast<std::size_t>(img.width) * 3;
  for (int y = 0; y < img.height; ++y) std::memcpy(dst + row * (img.height - 1 - y), img.rgb.data() + row * y, row);
  const std::string tmp = path + ".tmp.png";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(data);
  writer->Write();
  if (writer->GetErrorCode() != 0) {
    std::remove(tmp.c_str());
    throw RenderError("write_png " + path + ": cannot write (VTK error code " + std::to_string(writer->GetErrorCode()) +
                      ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw RenderError("write_png " + path + ": cannot rename from " + tmp);
}

RgbImage read_png(const std::string& path) {
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw RenderError("read_png " + path + ": not a readable PNG file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int nc = data->GetNumberOfScalarComponents();
  if (data->GetScalarType() != VTK_UNSIGNED_CHAR || (nc != 3 && nc != 4) || dims[0] <= 0 || dims[1] <= 0)
    throw RenderError("read_png " + path + ": expected an 8-bit RGB or RGBA image");
  RgbImage img;
  img.width = dims[0];
  img.height = dims[1];
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  const auto* src = static_cast<const unsigned char*>(data->GetScalarPointer());
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const unsigned char* s = src + (static_cast<std::size_t>(img.height - 1 - y) * img.width + x) * nc;
      std::copy(s, s + 3, img.pixel(x, y));
    }
  return img;
}

std::size_t count_distinct_colors(const RgbImage& img) {
  std::vector<bool> seen(std::size_t{1} << 24, false);
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    const std::size_t key = (std::size_t{img.rgb[i]} << 16) | (std::size_t{img.rgb[i + 1]} << 8) | img.rgb[i + 2];
    if (!seen[key]) {
      seen[key] = true;
      ++n;
    }
  }
  return n;
}

void require_not_flat(const RgbImage& img, const std::string& what) {
  if (img.rgb.size() < 3 || img.width <= 0 || img.height <= 0) throw RenderError(what + ": image is empty (0 pixels)");
  const std::uint8_t* first = img.rgb.data();
  for (std::size_t i = 3; i < img.rgb.size(); i += 3)
    if (std::memcmp(first, img.rgb.data() + i, 3) != 0) return;
  throw RenderError(what + ": image is blank: all " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                    " pixels are RGB(" + std::to_string(first[0]) + ", " + std::to_string(first[1]) + ", " +
                    std::to_string(first[2]) +
                    ") - nothing was drawn (empty view, GL context not rendering, or all geometry outside the view)");
}

}  // namespace granfem::render
