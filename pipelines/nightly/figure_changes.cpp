#include "pipelines/nightly/figure_changes.hpp"

#include "pipelines/nightly/night_snapshot.hpp"
#include "render/image.hpp"
#include "render/image_compare.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;

fs::path page_dir(const fs::path& out) { return out / "_page"; }

FigureChange compare_figure(const fs::path& out, const std::string& rel) {
  FigureChange c{rel, "new", 0, "", ""};
  const fs::path before = previous_dir(out) / rel;
  if (!fs::exists(before)) return c;
  try {
    const render::RgbImage a = render::read_png(before.string()), b = render::read_png((out / rel).string());
    render::CompareTolerance tol;
    tol.channel_tolerance = kChannelTolerance;
    tol.max_differing_fraction = 0;
    const render::CompareResult r = render::compare_images(a, b, tol);
    const double pixels = static_cast<double>(b.width) * b.height;
    c.differing_fraction = r.same_size ? static_cast<double>(r.differing_pixels) / pixels : 1.0;
    c.state = r.match ? "same" : "changed";
    if (!r.match) {
      const fs::path prev = page_dir(out) / "previous" / rel, diff = page_dir(out) / "diff" / rel;
      fs::create_directories(prev.parent_path());
      fs::create_directories(diff.parent_path());
      fs::copy_file(before, prev, fs::copy_options::overwrite_existing);
      if (r.same_size) {
        render::write_png(diff.string(), render::diff_image(a, b, tol));
        c.diff = fs::relative(diff, out).generic_string();
      }
      c.previous = fs::relative(prev, out).generic_string();
    }
  } catch (const std::exception&) {
    c.state = "unreadable";
  }
  return c;
}

}  // namespace granfem::nightly
