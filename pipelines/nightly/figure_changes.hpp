// What changed since the previous night, figure by figure: the fraction of
// pixels that differ by more than a per-channel tolerance, and for a figure
// that changed its previous image and a difference image beside the new one
// (under OUT/_page/, a folder no config can own: names starting with '_' are
// bases, never runs).
#pragma once
#include <filesystem>
#include <string>

namespace granfem::nightly {

struct FigureChange {
  std::string file;               // relative to OUT
  std::string state;              // "new" (no previous), "same", "changed", "unreadable"
  double differing_fraction = 0;  // pixels beyond the tolerance / all pixels (1 when the size changed)
  std::string previous, diff;     // relative to OUT, for "changed"
};

// A pixel differs when one of its channels differs by more than this: the
// image tests' tolerance (render/image_compare.hpp), which absorbs last-bit
// rounding of another Mesa build; a recoloured fringe band differs by >= 20.
inline constexpr int kChannelTolerance = 2;

// [in] out: OUT; rel: the figure, relative to OUT. Reads the previous image
// from OUT/.nightly/previous/ (night_snapshot). Writes the previous and the
// difference image for a changed figure.
FigureChange compare_figure(const std::filesystem::path& out, const std::string& rel);

// The folder of the page's own images.
std::filesystem::path page_dir(const std::filesystem::path& out);

}  // namespace granfem::nightly
