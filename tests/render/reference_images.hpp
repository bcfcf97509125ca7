// Reference-image handling for render regression tests (docs/CONVENTIONS.md, Tests: baseline
// PNG + threshold; keep the diff image on failure).
//
// Regenerate every reference image with
//   GRANFEM_REGENERATE_RENDER_REFERENCES=1 ctest --test-dir build -L render
// (or run one test executable with that variable set); then inspect the PNGs
// in tests/data/render/ before committing them.
#pragma once
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image.hpp"
#include "render/image_compare.hpp"

namespace granfem::render::synthetic {

inline bool regenerating_references() {
  const char* v = std::getenv("GRANFEM_REGENERATE_RENDER_REFERENCES");
  return v && *v && std::string(v) != "0";
}

inline std::string reference_path(const std::string& name) {
  return std::string(GRANFEM_TEST_DATA_DIR) + "/render/" + name + ".png";
}

// Compares img with tests/data/render/<name>.png (strict tolerance, see
// image_compare.hpp). On mismatch writes the image and a diff next to the
// build: GRANFEM_BINARY_DIR/render_failures/<name>{,_diff}.png.
inline void expect_matches_reference(const RgbImage& img, const std::string& name) {
  const std::string ref = reference_path(name);
  if (regenerating_references()) {
    std::filesystem::create_directories(std::filesystem::path(ref).parent_path());
    write_png(ref, img);
    std::printf("regenerated %s\n", ref.c_str());
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(ref))
      << ref << " missing: regenerate with GRANFEM_REGENERATE_RENDER_REFERENCES=1";
  const RgbImage want = read_png(ref);
  const CompareResult r = compare_images(img, want);
  if (!r.match) {
    const std::filesystem::path dir = std::filesystem::path(GRANFEM_BINARY_DIR) / "render_failures";
    std::filesystem::create_directories(dir);
    write_png((dir / (name + ".png")).string(), img);
    if (r.same_size) write_png((dir / (name + "_diff.png")).string(), diff_image(img, want));
  }
  EXPECT_TRUE(r.match) << name << ": " << r.summary() << " (actual and diff images in " << GRANFEM_BINARY_DIR
                       << "/render_failures/)";
}

}  // namespace granfem::render::synthetic
