// H.264 MP4 movies via libavcodec/libavformat (FFmpeg 5.1's API: send/receive
// encoding, AVCodecParameters), RGB -> yuv420p by libswscale with BT.709
// coefficients and limited ("TV") range, tagged in the stream so that players
// convert back with the same matrix (ITU-R BT.709-6).
#include "render/movie_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>

#include "render/render_error.hpp"

namespace granfem::render {
namespace {

std::atomic<std::int64_t> g_encoders_opened{0};

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

}  // namespace

struct MovieEncoder::Impl {
  std::string path, tmp;
  int width = 0, height = 0;
  MovieSettings s;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  std::int64_t n_frames = 0;
  std::string encoder;
  bool finished = false;
  std::unique_ptr<PngSequenceWriter> pngs;

  [[noreturn]] void fail(const std::string& what, int err) const {
    throw RenderError("movie " + path + ": " + what + (err ? ": " + av_error(err) : std::string()));
  }

  void open() {
    // x264 prints its settings and statistics at AV_LOG_INFO, libavformat
    // notes at the same level: keep stderr for warnings and errors.
    if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
    tmp = path + ".tmp.mp4";
    int err = avformat_alloc_output_context2(&fmt, nullptr, "mp4", tmp.c_str());
    if (err < 0 || !fmt) fail("cannot create an MP4 muxer (libavformat)", err);
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) {
      codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
      std::fprintf(stderr,
                   "granfem render: libavcodec has no libx264 encoder; writing %s with the built-in MPEG-4 Part 2 "
                   "encoder instead (install Debian's libavcodec59 with libx264 for H.264)\n",
                   path.c_str());
    }
    if (!codec) fail("no H.264 (libx264) and no MPEG-4 encoder in libavcodec", 0);
    encoder = codec->name;
    stream = avformat_new_stream(fmt, nullptr);
    enc = avcodec_alloc_context3(codec);
    if (!stream || !enc) fail("out of memory allocating the encoder", 0);
    const AVRational rate = av_d2q(s.fps, 100000);
    enc->width = width;
    enc->height = height;
    enc->framerate = rate;
    enc->time_base = av_inv_q(rate);
    enc->pix_fmt = AV_PIX_FMT_YUV420P;
    enc->gop_size = std::max(1, static_cast<int>(2 * s.fps));  // a key frame every 2 s: seekable
    enc->colorspace = AVCOL_SPC_BT709;
    enc->color_primaries = AVCOL_PRI_BT709;
    enc->color_trc = AVCOL_TRC_BT709;
    enc->color_range = AVCOL_RANGE_MPEG;
    enc->thread_count = 0;  // the encoder's own choice (x264: 1.5 x cores)
    if (fmt->oformat->flags & AVFMT_GLOBALHEADER) enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* opts = nullptr;
    if (encoder == "libx264") {
      av_dict_set(&opts, "crf", std::to_string(s.crf).c_str(), 0);
      av_dict_set(&opts, "preset", s.preset.c_str(), 0);
      // High profile at yuv420p: what browsers and common players decode.
      av_dict_set(&opts, "profile", "high", 0);
    } else {
      // MPEG-4 Part 2 has no CRF: a fixed quantiser, crf 0..51 -> q 1..31.
      enc->flags |= AV_CODEC_FLAG_QSCALE;
      enc->global_quality = FF_QP2LAMBDA * std::clamp(1 + s.crf * 30 / 51, 1, 31);
    }
    err = avcodec_open2(enc, codec, &opts);
    av_dict_free(&opts);
    if (err < 0)
      fail("cannot open the " + encoder + " encoder (preset \"" + s.preset + "\", crf " + std::to_string(s.crf) + ")",
           err);
    err = avcodec_parameters_from_context(stream->codecpar, enc);
    if (err < 0) fail("cannot copy encoder parameters", err);
    stream->time_base = enc->time_base;
    stream->avg_frame_rate = rate;
    err = avio_open(&fmt->pb, tmp.c_str(), AVIO_FLAG_WRITE);
    if (err < 0) fail("cannot open " + tmp + " for writing", err);
    AVDictionary* mux_opts = nullptr;
    // The index (moov) at the front: playable while streaming, as players expect.
    av_dict_set(&mux_opts, "movflags", "+faststart", 0);
    err = avformat_write_header(fmt, &mux_opts);
    av_dict_free(&mux_opts);
    if (err < 0) fail("cannot write the MP4 header", err);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!frame || !packet) fail("out of memory allocating frames", 0);
    frame->format = AV_PIX_FMT_YUV420P;
    frame->width = width;
    frame->height = height;
    frame->colorspace = AVCOL_SPC_BT709;
    frame->color_range = AVCOL_RANGE_MPEG;
    err = av_frame_get_buffer(frame, 0);
    if (err < 0) fail("cannot allocate a video frame", err);
    sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                         // Same size: the filter only shapes the chroma
                         // subsampling. Bicubic without SWS_ACCURATE_RND keeps
                         // libswscale's SIMD path (5.8 vs 6.7 ms per 1080p frame).
                         SWS_BICUBIC, nullptr, nullptr, nullptr);
    if (!sws) fail("cannot create the RGB -> yuv420p converter (libswscale)", 0);
    // BT.709 matrix in and out; source full range (0..255 RGB), destination limited.
    const int* coeffs = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws, coeffs, 1, coeffs, 0, 0, 1 << 16, 1 << 16);
    ++g_encoders_opened;
  }

  void drain(bool flushing) {
    for (;;) {
      const int err = avcodec_receive_packet(enc, packet);
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      if (err < 0) fail(std::string("encoding failed") + (flushing ? " while flushing" : ""), err);
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int werr = av_interleaved_write_frame(fmt, packet);  // takes ownership of the packet's data
      if (werr < 0) fail("cannot write a packet", werr);
    }
  }

  void add(const RgbImage& img) {
    if (finished) fail("add_frame after finish()", 0);
    if (img.width != width || img.height != height || img.rgb.size() != static_cast<std::size_t>(width) * height * 3)
      fail("frame " + std::to_string(n_frames) + " is " + std::to_string(img.width) + " x " +
               std::to_string(img.height) + " px, the movie " + std::to_string(width) + " x " + std::to_string(height),
           0);
    int err = av_frame_make_writable(frame);
    if (err < 0) fail("frame buffer not writable", err);
    const std::uint8_t* src[1] = {img.rgb.data()};
    const int src_stride[1] = {3 * width};
    sws_scale(sws, src, src_stride, 0, height, frame->data, frame->linesize);
    frame->pts = n_frames;
    err = avcodec_send_frame(enc, frame);
    if (err < 0) fail("cannot send frame " + std::to_string(n_frames) + " to the encoder", err);
    drain(false);
    if (pngs) pngs->add_frame(img);
    ++n_frames;
  }

  void finish() {
    if (finished) return;
    finished = true;
    int err = avcodec_send_frame(enc, nullptr);  // enter draining mode: the last frames come out
    if (err < 0) fail("cannot flush the encoder", err);
    drain(true);
    err = av_write_trailer(fmt);
    if (err < 0) fail("cannot write the MP4 trailer", err);
    err = avio_closep(&fmt->pb);
    if (err < 0) fail("cannot close " + tmp, err);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) fail("cannot rename " + tmp + " to " + path + ": " + ec.message(), 0);
  }

  ~Impl() {
    if (sws) sws_freeContext(sws);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&enc);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!finished && !tmp.empty()) std::remove(tmp.c_str());
  }
};

MovieEncoder::MovieEncoder(const std::string& path, int width, int height, const MovieSettings& s)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->width = width;
  impl_->height = height;
  impl_->s = s;
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw RenderError("movie " + path + ": size " + std::to_string(width) + " x " + std::to_string(height) +
                      " px: both must be positive and even (yuv420p halves the chroma resolution)");
  if (!(s.fps > 0) || s.fps > 1000)
    throw RenderError("movie " + path + ": fps " + std::to_string(s.fps) + ": must be in (0, 1000]");
  if (s.crf < 0 || s.crf > 51)
    throw RenderError("movie " + path + ": crf " + std::to_string(s.crf) + ": must be 0..51");
  if (s.png_sequence) {
    const std::filesystem::path p(path);
    impl_->pngs = std::make_unique<PngSequenceWriter>(p.parent_path().string(), p.stem().string());
  }
  impl_->open();
}

MovieEncoder::~MovieEncoder() {
  if (impl_ && !impl_->finished) {
    try {
      impl_->finish();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "granfem render: %s\n", e.what());
    }
  }
}

void MovieEncoder::add_frame(const RgbImage& img) { impl_->add(img); }
void MovieEncoder::finish() { impl_->finish(); }
std::int64_t MovieEncoder::frames_written() const { return impl_->n_frames; }
std::string MovieEncoder::encoder_name() const { return impl_->encoder; }
std::int64_t MovieEncoder::encoders_opened() { return g_encoders_opened.load(); }

PngSequenceWriter::PngSequenceWriter(std::string dir, std::string prefix)
    : dir_(dir.empty() ? "." : std::move(dir)), prefix_(std::move(prefix)) {}

void PngSequenceWriter::add_frame(const RgbImage& img) {
  char name[32];
  std::snprintf(name, sizeof name, "_%06lld.png", static_cast<long long>(n_));
  write_png((std::filesystem::path(dir_) / (prefix_ + name)).string(), img);
  ++n_;
}

VideoProbe probe_video(const std::string& path) {
  AVFormatContext* fmt = nullptr;
  auto fail = [&](const std::string& what, int err) {
    if (fmt) avformat_close_input(&fmt);
    throw RenderError("probe_video " + path + ": " + what + (err ? ": " + av_error(err) : std::string()));
  };
  int err = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (err < 0) fail("cannot open", err);
  err = avformat_find_stream_info(fmt, nullptr);
  if (err < 0) fail("cannot read stream info", err);
  const AVCodec* codec = nullptr;
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (si < 0 || !codec) fail("no decodable video stream", si < 0 ? si : 0);
  AVStream* st = fmt->streams[si];
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, st->codecpar);
  err = avcodec_open2(dec, codec, nullptr);
  if (err < 0) {
    avcodec_free_context(&dec);
    fail("cannot open the decoder", err);
  }
  VideoProbe p;
  p.width = st->codecpar->width;
  p.height = st->codecpar->height;
  p.codec = codec->name;
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(st->codecpar->format));
  p.pixel_format = pf ? pf : "";
  p.fps = st->avg_frame_rate.den ? av_q2d(st->avg_frame_rate) : 0;
  AVPacket* pkt = av_packet_alloc();
  AVFrame* fr = av_frame_alloc();
  auto receive_all = [&]() {
    while (avcodec_receive_frame(dec, fr) == 0) {
      if (fr->width != p.width || fr->height != p.height) p.width = p.height = -1;  // size changed mid-stream
      ++p.frames;
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si && avcodec_send_packet(dec, pkt) >= 0) receive_all();
    av_packet_unref(pkt);
  }
  avcodec_send_packet(dec, nullptr);  // flush: the decoder's delayed frames, the last included
  receive_all();
  av_frame_free(&fr);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&fmt);
  return p;
}

}  // namespace granfem::render
