// H.264 MP4 movies through libavcodec/libavformat: frames are
// converted RGB -> yuv420p (libswscale) and streamed to the encoder one by
// one, so no pile of PNGs is needed. libx264 is used when libavcodec has it;
// otherwise the built-in mpeg4 encoder, with a warning on stderr naming why.
// Optionally writes each frame as a PNG too (MovieSettings::png_sequence).
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "render/image.hpp"
#include "render/render_settings.hpp"

namespace granfem::render {

class MovieEncoder {
 public:
  // [in] path: the .mp4 to write (written to path + ".tmp.mp4", renamed by finish()).
  // [in] width, height: frame size [px], both even (yuv420p); else RenderError.
  // [in] s: fps, crf, preset, png_sequence.
  MovieEncoder(const std::string& path, int width, int height, const MovieSettings& s);
  ~MovieEncoder();  // finishes if finish() was not called (errors then only logged)
  MovieEncoder(const MovieEncoder&) = delete;
  MovieEncoder& operator=(const MovieEncoder&) = delete;

  // Encodes one frame. [in] img: width x height as constructed, else RenderError.
  void add_frame(const RgbImage& img);

  // Flushes the encoder, writes the trailer, renames into place. Idempotent.
  void finish();

  std::int64_t frames_written() const;
  std::string encoder_name() const;  // "libx264" or the fallback's name

  // Process-wide count of encoders opened (the pipeline's plan tests use it).
  static std::int64_t encoders_opened();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes DIR/PREFIX_000000.png, _000001.png, ... one per add_frame().
class PngSequenceWriter {
 public:
  PngSequenceWriter(std::string dir, std::string prefix);
  void add_frame(const RgbImage& img);
  std::int64_t frames_written() const { return n_; }

 private:
  std::string dir_, prefix_;
  std::int64_t n_ = 0;
};

// What a movie file holds, by decoding it fully (libavformat + libavcodec).
struct VideoProbe {
  std::int64_t frames = 0;  // frames decoded, the last included
  int width = 0, height = 0;
  std::string codec;         // e.g. "h264"
  std::string pixel_format;  // e.g. "yuv420p"
  double fps = 0;            // stream average frame rate
};
// Throws RenderError naming the path when it cannot be opened or decoded.
VideoProbe probe_video(const std::string& path);

}  // namespace granfem::render
