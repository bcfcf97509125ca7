// build/granfem-bench render: fringe movie frames, rendered and encoded.
//
//   granfem-bench render [--elements N] [--backend osmesa|egl] [--frames F]
//                        [--width W] [--height H] [--preset P] [--crf C]
//   granfem-bench render --default-suite [--out DIR]
//        (N = 6,000 and 200,000; backends osmesa and egl; 1920 x 1080;
//         writes DIR/render.json and DIR/render.md)
//
// The scene is synthetic (render knows frames only): grains of 64 cells (16
// triangles + 3 rings of 16 quads) on a hexagonal lattice in the paper's
// 12 in x 1.7 in cell, scaled so that the lattice holds about N cells, with a
// von Mises field varying over the grains and in time, every frame moved a
// little so that the encoder sees motion. Each frame is what a movie frame
// is: banded fringes, element edges, scalar bar, time stamp, global
// range, 1920 x 1080, then H.264 (libx264) encoding.
//
// Per measurement one JSON line: ms_render (FringeRenderer::render, readback
// included), ms_encode (MovieEncoder::add_frame: RGB -> yuv420p + x264 send
// and receive), ms_total (their sum), each the median over the timed frames
// after warm-up; ms_wall_per_frame (wall time of the whole timed loop / its
// frames: what a movie of many frames costs per frame, with x264's threads
// overlapping the next render); cpu_ms_per_frame (process CPU time, all
// threads, per timed frame: with 2 cores, <= 2 x target_ms means the target
// is reachable on an idle machine even when shared-machine load inflates the
// wall times, whose 1-minute load_average is printed beside them); target_ms is the render budget (40 ms at 6,000
// cells, 200 ms at 200,000) and meets_target on the larger of ms_total and
// ms_wall_per_frame.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "frame/frame.hpp"
#include "render/fringe_renderer.hpp"
#include "render/movie_encoder.hpp"
#include "render/offscreen_context.hpp"

namespace granfem::bench {
namespace {

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// CPU time of the whole process, all threads (llvmpipe's and x264's included) [ms].
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

constexpr int kCellsPerGrain = 64;  // 16 triangles + 3 rings x 16 quads

// Grains on a hexagonal lattice filling the 0.3048 m x 0.04318 m cell with
// about n_cells cells. Node order per grain: centre, then 3 rings of 16.
frame::Frame synthetic_cell(std::int64_t n_cells) {
  const double W = 0.3048, H = 0.04318;
  const std::int64_t n_grains = std::max<std::int64_t>(1, n_cells / kCellsPerGrain);
  // Hex lattice spacing a with n_grains ~ W H / (a^2 sqrt(3)/2).
  const double a = std::sqrt(W * H / (n_grains * std::sqrt(3.0) / 2));
  const double r = 0.45 * a;
  frame::Frame f;
  f.offset.push_back(0);
  auto& vm = f.cell_fields["von_mises"];
  std::int32_t body = 0;
  for (int row = 0; body < n_grains; ++row) {
    const double cy = r + row * a * std::sqrt(3.0) / 2;
    const bool wrap = cy > H - r;  // more rows than fit: restart at the bottom, offset
    const double y = wrap ? r + std::fmod(cy, H - 2 * r) : cy;
    for (double cx = r + (row % 2) * a / 2; cx < W - r && body < n_grains; cx += a, ++body) {
      const auto base = static_cast<std::int32_t>(f.x.size());
      f.x.push_back(cx);
      f.y.push_back(y);
      for (int ring = 1; ring <= 4; ++ring)
        for (int k = 0; k < 16; ++k) {
          const double ang = 2 * 3.14159265358979323846 * k / 16;
          f.x.push_back(cx + r * ring / 4 * std::cos(ang));
          f.y.push_back(y + r * ring / 4 * std::sin(ang));
        }
      auto node = [&](int ring, int k) { return base + 1 + (ring - 1) * 16 + (k % 16); };
      for (int k = 0; k < 16; ++k) {
        for (std::int32_t v : {base, node(1, k), node(1, k + 1)}) f.conn.push_back(v);
        f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
        f.cell_body.push_back(body);
      }
      for (int ring = 1; ring < 4; ++ring)
        for (int k = 0; k < 16; ++k) {
          for (std::int32_t v : {node(ring, k), node(ring + 1, k), node(ring + 1, k + 1), node(ring, k + 1)})
            f.conn.push_back(v);
          f.offset.push_back(static_cast<std::int32_t>(f.conn.size()));
          f.cell_body.push_back(body);
        }
      f.bodies.push_back({cx, y, 0});
    }
  }
  vm.assign(f.cell_body.size(), 0.0);
  f.ux.assign(f.x.size(), 0.0);
  f.uy.assign(f.x.size(), 0.0);
  f.walls.push_back({{0, W}, {0, 0}});
  f.walls.push_back({{0, W}, {H, H}});
  f.x_min = 0, f.x_max = W, f.y_min = 0, f.y_max = H;
  return f;
}

// Frame i of the movie: every node shifted by a small drift, the field a
// travelling wave over the cells [Pa].
void animate(frame::Frame& f, const frame::Frame& ref, int i) {
  const double dx = 2e-4 * i;
  for (std::size_t n = 0; n < f.x.size(); ++n) f.x[n] = ref.x[n] + dx * ref.y[n] / 0.04318;
  auto& vm = f.cell_fields["von_mises"];
  for (std::size_t c = 0; c < vm.size(); ++c) {
    const double x = ref.x[ref.conn[ref.offset[c]]];
    vm[c] = 50e6 * (1.0 + std::sin(60 * x - 0.3 * i + 0.01 * c));
  }
  f.time = 1e-3 * i;
  f.step = 10000 * i;
}

struct Case {
  std::int64_t elements;
  render::Backend backend;
  int width = 1920, height = 1080, frames = 0;
  std::string preset = render::MovieSettings{}.preset;  // the movie default
  int crf = render::MovieSettings{}.crf;
};

std::string run_case(const Case& c, const std::string& movie_path) {
  const frame::Frame ref = synthetic_cell(c.elements);
  frame::Frame f = ref;
  render::FringeSettings s;
  s.width = c.width;
  s.height = c.height;
  s.range = render::RangeMode::global;
  s.show_edges = true;
  s.show_scalar_bar = true;
  s.show_time = true;
  s.title = "granfem render benchmark";
  render::OffscreenContext ctx(c.backend, c.width, c.height);
  render::FringeRenderer r(ctx, s);
  r.set_global_range({0, 100e6});
  render::MovieSettings ms;
  ms.preset = c.preset;
  ms.crf = c.crf;
  render::MovieEncoder enc(movie_path, c.width, c.height, ms);
  const int frames = c.frames > 0 ? c.frames : (c.elements > 50000 ? 12 : 40);
  const int warm = 3;
  std::vector<double> t_render, t_encode, t_total;
  render::RgbImage img;  // reused: the movie loop the pipeline runs
  Clock::time_point loop_start;
  double cpu_start = 0;
  for (int i = 0; i < warm + frames; ++i) {
    if (i == warm) {
      loop_start = Clock::now();
      cpu_start = process_cpu_ms();
    }
    animate(f, ref, i);
    const auto t0 = Clock::now();
    r.render(f, img);
    const double tr = ms_since(t0);
    const auto t1 = Clock::now();
    enc.add_frame(img);
    const double te = ms_since(t1);
    if (i >= warm) {
      t_render.push_back(tr);
      t_encode.push_back(te);
      t_total.push_back(tr + te);
    }
  }
  const double wall_per_frame = ms_since(loop_start) / frames;
  const double cpu_per_frame = (process_cpu_ms() - cpu_start) / frames;
  const auto t_fin = Clock::now();
  enc.finish();
  const double ms_finish = ms_since(t_fin);
  const double total = median(t_total);
  // Judged on the worse of the per-frame median and the loop's wall time per
  // frame (x264's threads finish a frame's work during the next render).
  const double judged = std::max(total, wall_per_frame);
  const double target = c.elements > 50000 ? 200.0 : 40.0;
  std::ostringstream os;
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "{\"bench\":\"render\",\"elements\":%d,\"grains\":%zu,\"backend\":\"%s\",\"backend_description\":\"%s\","
      "\"width\":%d,\"height\":%d,\"frames\":%d,\"ms_render\":%.2f,\"ms_encode\":%.2f,\"ms_total\":%.2f,"
      "\"ms_wall_per_frame\":%.2f,\"cpu_ms_per_frame\":%.2f,\"load_average\":%.2f,\"ms_encoder_flush\":%.1f,\"target_"
      "ms\":%.0f,\"meets_target\":%s,"
      "\"encoder\":\"%s\",\"preset\":\"%s\",\"crf\":%d,\"hardware_threads\":%u,\"cpu\":\"%s\",\"date\":\"%s\","
      "\"build\":\"%s\"}",
      f.n_cells(), f.bodies.size(), render::backend_name(c.backend), ctx.description().c_str(), c.width, c.height,
      frames, median(t_render), median(t_encode), total, wall_per_frame, cpu_per_frame, load_average(), ms_finish,
      target, judged <= target ? "true" : "false", enc.encoder_name().c_str(), c.preset.c_str(), c.crf,
      std::thread::hardware_concurrency(), cpu_model().c_str(), utc_date().c_str(), build_kind().c_str());
  os << buf;
  return os.str();
}

int bench_render(const std::vector<std::string>& args) {
  Case one{6000, render::Backend::osmesa};
  bool suite = false;
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::runtime_error("granfem-bench render: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--default-suite")
      suite = true;
    else if (a == "--out")
      out = next();
    else if (a == "--elements")
      one.elements = std::stoll(next());
    else if (a == "--backend")
      one.backend = render::parse_backend(next());
    else if (a == "--frames")
      one.frames = std::stoi(next());
    else if (a == "--width")
      one.width = std::stoi(next());
    else if (a == "--height")
      one.height = std::stoi(next());
    else if (a == "--preset")
      one.preset = next();
    else if (a == "--crf")
      one.crf = std::stoi(next());
    else {
      std::fprintf(stderr, "granfem-bench render: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::vector<Case> cases;
  if (suite) {
    for (auto backend : {render::Backend::osmesa, render::Backend::egl})
      for (std::int64_t n : {6000, 200000}) cases.push_back({n, backend});
  } else {
    cases.push_back(one);
  }
  const std::filesystem::path movie_dir =
      out.empty() ? std::filesystem::temp_directory_path() : std::filesystem::path(out);
  std::filesystem::create_directories(movie_dir);
  std::vector<std::string> lines;
  int rc = 0;
  for (const auto& c : cases) {
    const auto movie = movie_dir / ("render_bench_" + std::string(render::backend_name(c.backend)) + "_" +
                                    std::to_string(c.elements) + ".mp4");
    try {
      lines.push_back(run_case(c, movie.string()));
      std::printf("%s\n", lines.back().c_str());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "granfem-bench render: %s backend, %lld elements: %s\n", render::backend_name(c.backend),
                   static_cast<long long>(c.elements), e.what());
      rc = 1;
    }
    std::filesystem::remove(movie);  // the movie was the workload, not a result
  }
  if (!out.empty()) {
    std::ofstream js(std::filesystem::path(out) / "render.json");
    js << "[\n";
    for (std::size_t i = 0; i < lines.size(); ++i) js << "  " << lines[i] << (i + 1 < lines.size() ? ",\n" : "\n");
    js << "]\n";
    std::ofstream md(std::filesystem::path(out) / "render.md");
    md << "| elements | backend | size | ms_render | ms_encode | ms_total | ms_wall_per_frame | cpu_ms_per_frame | "
          "load_average | target_ms |\n|---:|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& l : lines) {
      // The value after "key": in the JSON line, quotes stripped.
      auto val = [&](const std::string& key) {
        const auto p = l.find("\"" + key + "\":");
        if (p == std::string::npos) return std::string("?");
        const auto b = p + key.size() + 3;
        std::string v = l.substr(b, l.find_first_of(",}", b) - b);
        v.erase(std::remove(v.begin(), v.end(), '"'), v.end());
        return v;
      };
      md << "| " << val("elements") << " | " << val("backend") << " | " << val("width") << "x" << val("height") << " | "
         << val("ms_render") << " | " << val("ms_encode") << " | " << val("ms_total") << " | "
         << val("ms_wall_per_frame") << " | " << val("cpu_ms_per_frame") << " | " << val("load_average") << " | "
         << val("target_ms") << " |\n";
    }
    md << "\nMachine: " << cpu_model() << ", " << std::thread::hardware_concurrency()
       << " hardware threads. Wall times on a shared machine scale with its load; cpu_ms_per_frame (all "
          "threads) <= 2 x target_ms means the target is reachable on 2 idle cores.\n";
  }
  return rc;
}

}  // namespace

GRANFEM_BENCH("render", bench_render,
              "fringe movie frames (1920x1080, fringes+edges+bar+time) rendered + H.264-encoded: ms per frame");

}  // namespace granfem::bench
