// build/granfem-bench kernel: the element update on a synthetic block
// (OpenRadioss element_sandbox style), apart from any scene.
//
//   granfem-bench kernel --element quad4_1pt|quad4_full|tri3 --elements N --threads T [--steps S] [--mirror on|off]
//   granfem-bench kernel --default-suite [--out DIR]   (N = 1e3, 1e5, 1e6; T = 1, 2; all kinds)
//
// A square steel plate of about N elements vibrates freely (a smooth initial
// velocity field, no contact) through the full ExplicitSolver step: element
// kernels -> corner forces -> fixed-order node gather -> central-difference
// update, plus its periodic ledger pass. Printed per measurement (one JSON line):
// ns_per_element_step (the whole step; median of the individually timed steps,
// with the best and the mean beside it), the per-phase split (medians) (elements / the fused
// node pass, timed on the same data with the solver's kernels), bytes_per_element (the
// compulsory memory traffic of one element-step, from the data structure sizes),
// a STREAM triad measured in the same run with the same thread count, and
// ratio_to_bandwidth_bound = ns_per_element_step / (bytes_per_element / triad).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/core/simd_avx512.hpp"
#include "solver/elements/element_kernels.hpp"
#include "solver/mesh/structured_mesh.hpp"
#include "solver/time/central_difference.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

// CPU time of the whole process [s] (all threads, spinning included).
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// STREAM triad a = b + s c over arrays far larger than the caches, best of 5,
// counting 24 bytes per index (STREAM convention: no write-allocate traffic) [GB/s].
double stream_triad_gbps(int threads) {
  const std::size_t n = std::size_t(1) << 24;  // 3 x 128 MiB
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = 0;
    b[i] = 1;
    c[i] = 2;
  }
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    best = std::min(best, seconds_since(t0));
  }
  volatile double sink = a[n / 2];
  (void)sink;
  return 24.0 * n / best * 1e-9;
}

struct Case {
  ElementKind kind;
  Index elements;
  int threads;
  Step steps = 0;  // 0 = automatic
};

struct Result {
  std::string json;
  double ns_step, ns_best, ns_mean, ns_cpu, ns_elements, ns_node_pass, bytes, triad, ratio;
};

// One synthetic plate of about `elements` elements, its solver and the timings.
class Plate {
 public:
  Plate(ElementKind kind, Index elements, bool mirror = true) : kind_(kind) {
    const Index cells = kind == ElementKind::tri3 ? std::max<Index>(1, elements / 2) : elements;
    const Index side = std::max<Index>(1, static_cast<Index>(std::lround(std::sqrt(double(cells)))));
    model_.materials = {LinearElastic{}};
    RectangleMeshSpec spec;
    spec.nx = side;
    spec.ny = side;
    spec.lx = spec.ly = side * 0.6e-3;  // 0.6 mm elements, as in a 64-element grain
    spec.kind = kind;
    spec.distortion = 0.1;
    add_rectangle_body(model_, spec);
    // A smooth, non-rigid initial velocity (0.1 m/s scale) so the plate deforms.
    Nodes& nd = model_.nodes;
    for (Index i = 0; i < nd.n_nodes(); ++i) {
      nd.vx[i] = 0.1 * std::sin(nd.x0[i] / spec.lx * 3.1);
      nd.vy[i] = 0.1 * std::cos(nd.y0[i] / spec.ly * 2.3);
    }
    SolverSettings s;
    s.threads = 1;
    s.coordinate_mirror = mirror;
    solver_ = std::make_unique<ExplicitSolver>(model_, s);
    mirror_ = s.coordinate_mirror && kind == ElementKind::quad4_1pt && cpu_has_avx512_loops();
    // The phase-split copy: same kernels, same data, driven here directly.
    ref_ = build_element_reference(model_.blocks[0], model_.nodes, LinearElastic{}, model_.plane, model_.thickness,
                                   s.hourglass_coefficient);
    cf_.assign(2 * (static_cast<size_t>(ref_.npe) * ref_.n + 1), 0);  // + the map's zero slot
    map_ = build_node_corner_map(nd.n_nodes(), {&ref_.conn}, {0});
    inv_mass_.resize(nd.n_nodes());
    for (Index i = 0; i < nd.n_nodes(); ++i) inv_mass_[i] = 1.0 / nd.mass[i];
  }

  Index n_elements() const { return model_.n_elements(); }

  // Compulsory bytes of one element-step: element arrays read once, corner
  // forces written and read back, per-node arrays of the gather and update.
  double bytes_per_element() const {
    const double ne = ref_.n, nn = model_.nodes.n_nodes();
    double elem = ref_.npe * sizeof(Index) +
                  (ref_.gx.size() + ref_.gy.size() + ref_.wt.size() + ref_.gamma.size() + ref_.k_hg.size()) * 8.0 / ne;
    // quad4_1pt reads only the a = 0, 1 slices of gx, gy and gamma (the other
    // two corners are derived: corotational_kernel.hpp, quad4_1pt_forces_one).
    if (ref_.kind == ElementKind::quad4_1pt) elem -= 6 * 8.0;
    elem += 2.0 * ref_.npe * 8;                 // corner fx, fy written
    elem += 2.0 * ref_.npe * 8 + ref_.npe * 4;  // read back by the gather + CSR corner ids
    // per node: x, y read by the elements (16), CSR offset (4), f written (16) and
    // read (16), 1/m (8), v and x read and written (64); with the coordinate
    // mirror (AVX-512 CPUs, quad4_1pt), its (x, y) pairs written and read back
    // for the check by the node pass (32; the elements read the pairs instead
    // of x, y, the same 16).
    const double node = 16 + 4 + 16 + 16 + 8 + 64 + (mirror_ ? 32 : 0);
    return elem + node * nn / ne;
  }

  Result measure(int threads, Step steps) {
    solver_->set_threads(threads);
    const double ne = n_elements();
    if (steps <= 0) steps = std::max<Step>(20, static_cast<Step>(1e8 / (ne * 20.0)));
    for (int k = 0; k < 3; ++k) solver_->step();  // warm-up
    // Each step timed alone: the median is robust to the other processes of a
    // shared machine (the mean is printed too); the minimum is the best case.
    std::vector<double> per_step(steps);
    const double cpu0 = process_cpu_seconds();
    auto t0 = Clock::now();
    for (Step k = 0; k < steps; ++k) {
      const auto ts = Clock::now();
      solver_->step();
      per_step[k] = seconds_since(ts);
    }
    const double t_mean = seconds_since(t0) / steps;
    // CPU time per thread: immune to being descheduled by other processes (not
    // to their cache and memory traffic); at 1 thread the most robust figure.
    const double t_cpu = (process_cpu_seconds() - cpu0) / steps / threads;
    std::vector<double> sorted = per_step;
    std::sort(sorted.begin(), sorted.end());
    const double t_step = sorted[sorted.size() / 2], t_best = sorted.front();

    // Phase split, same chunking as the solver.
    Nodes& nd = model_.nodes;
    const Index nn = nd.n_nodes();
    const auto chunk = [](Index n, int t, int T, Index& b, Index& e) {
      b = static_cast<Index>(static_cast<long long>(n) * t / T);
      e = static_cast<Index>(static_cast<long long>(n) * (t + 1) / T);
    };
    std::vector<double> t_el(steps), t_np(steps);
    const CentralDifferenceCoefficients cd = central_difference_coefficients(solver_->dt(), 0);
    std::vector<Real> fx(nn), fy(nn), vx = nd.vx, vy = nd.vy, x = nd.x, y = nd.y, xy;
    if (mirror_) {
      xy.resize(2 * static_cast<size_t>(nn));
      for (Index i = 0; i < nn; ++i) {
        xy[2 * static_cast<size_t>(i)] = x[i];
        xy[2 * static_cast<size_t>(i) + 1] = y[i];
      }
    }
    for (Step k = 0; k < steps; ++k) {
      auto ta = Clock::now();
#pragma omp parallel num_threads(threads)
      {
        Index b, e;
        chunk(ref_.n, omp_get_thread_num(), threads, b, e);
        if (mirror_)
          quad4_1pt_forces_from_pairs(ref_, xy.data(), b, e, cf_.data());
        else
          element_forces(ref_, x.data(), y.data(), b, e, cf_.data(), nullptr);
      }
      auto tb = Clock::now();
#pragma omp parallel num_threads(threads)
      {
        Index b, e;
        chunk(nn, omp_get_thread_num(), threads, b, e);
        gather_and_update(b, e, map_, cf_.data(), false, cd,
                          NodeArrays{.fx = fx.data(),
                                     .fy = fy.data(),
                                     .inv_mass = inv_mass_.data(),
                                     .vx = vx.data(),
                                     .vy = vy.data(),
                                     .x = x.data(),
                                     .y = y.data(),
                                     .xy = mirror_ ? xy.data() : nullptr},
                          mirror_);
      }
      auto tc = Clock::now();
      t_el[k] = std::chrono::duration<double>(tb - ta).count();
      t_np[k] = std::chrono::duration<double>(tc - tb).count();
    }
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    Result r;
    r.ns_step = t_step / ne * 1e9;
    r.ns_best = t_best / ne * 1e9;
    r.ns_mean = t_mean / ne * 1e9;
    r.ns_cpu = t_cpu / ne * 1e9;
    r.ns_elements = median(t_el) / ne * 1e9;
    r.ns_node_pass = median(t_np) / ne * 1e9;
    r.bytes = bytes_per_element();
    r.triad = stream_triad_gbps(threads);
    const double ns_bound = r.bytes / r.triad;  // bytes / (GB/s) = ns
    r.ratio = r.ns_step / ns_bound;
    std::ostringstream o;
    o.precision(4);
    o << "{\"bench\":\"kernel\",\"element\":\"" << element_kind_name(kind_) << "\",\"elements\":" << ne
      << ",\"nodes\":" << nn << ",\"threads\":" << threads << ",\"steps\":" << steps
      << ",\"ns_per_element_step\":" << r.ns_step << ",\"ns_per_element_step_best\":" << r.ns_best
      << ",\"ns_per_element_step_mean\":" << r.ns_mean << ",\"cpu_ns_per_element_step_per_thread\":" << r.ns_cpu
      << ",\"ns_elements\":" << r.ns_elements << ",\"ns_node_pass\":" << r.ns_node_pass
      << ",\"coordinate_mirror\":" << (mirror_ ? "true" : "false") << ",\"bytes_per_element\":" << r.bytes
      << ",\"stream_triad_GBps\":" << r.triad << ",\"bandwidth_bound_ns\":" << ns_bound
      << ",\"ratio_to_bandwidth_bound\":" << r.ratio << ",\"dt_s\":" << solver_->dt() << ",\"cpu\":\"" << cpu_model()
      << "\",\"date\":\"" << utc_date() << "\",\"loadavg_1min\":" << load_average() << ",\"build\":\"" << build_kind()
      << "\"}";
    r.json = o.str();
    return r;
  }

 private:
  ElementKind kind_;
  bool mirror_ = false;  // the solver reads the coordinate mirror
  Model model_;
  std::unique_ptr<ExplicitSolver> solver_;
  ElementReference ref_;
  std::vector<Real> cf_, inv_mass_;
  NodeCornerMap map_;
};

int parse_kind(const std::string& s, ElementKind& k) {
  if (s == "quad4_1pt")
    k = ElementKind::quad4_1pt;
  else if (s == "quad4_full")
    k = ElementKind::quad4_full;
  else if (s == "tri3")
    k = ElementKind::tri3;
  else
    return 1;
  return 0;
}

int kernel_main(const std::vector<std::string>& args) {
  ElementKind kind = ElementKind::quad4_1pt;
  Index elements = 100000;
  int threads = 1;
  Step steps = 0;
  bool suite = false, mirror = true;
  std::string out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::runtime_error(a + " needs a value");
      return args[++i];
    };
    if (a == "--element") {
      if (parse_kind(next(), kind)) {
        std::fprintf(stderr, "kernel: --element must be quad4_1pt, quad4_full or tri3\n");
        return 2;
      }
    } else if (a == "--elements")
      elements = static_cast<Index>(std::stod(next()));
    else if (a == "--threads")
      threads = std::stoi(next());
    else if (a == "--steps")
      steps = std::stoll(next());
    else if (a == "--mirror") {
      const std::string v = next();
      if (v != "on" && v != "off") {
        std::fprintf(stderr, "kernel: --mirror must be on or off\n");
        return 2;
      }
      mirror = v == "on";
    } else if (a == "--default-suite")
      suite = true;
    else if (a == "--out")
      out = next();
    else {
      std::fprintf(stderr, "kernel: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (!suite) {
    Plate p(kind, elements, mirror);
    std::printf("%s\n", p.measure(threads, steps).json.c_str());
    return 0;
  }
  std::vector<std::string> lines;
  std::ostringstream md;
  md << "# Element kernel benchmark\n\nCPU: " << cpu_model() << "  \nDate: " << utc_date()
     << "  \nBuild: " << build_kind() << "  \nCommand: `build/granfem-bench kernel --default-suite`\n\n"
     << "Whole explicit step (elements + fused gather and update, no contact), ns per element-step; "
        "bound = bytes_per_element / STREAM triad of the same run and thread count.\n\n"
     << "Each case measured in 3 rounds alternating 1 and 2 threads; the row is the median round "
        "(the range of the 3 rounds in brackets), the speed-up the ratio of the median rounds.\n\n"
     << "Columns: median of individually timed steps (ns/elem-step), best step, CPU time per thread "
        "(robust to descheduling on a shared machine), per-phase medians, load average at the "
        "measurement.\n\n"
     << "| element | elements | threads | ns/elem-step | best | cpu/thread | elements | node pass "
        "| bytes/elem | triad GB/s | bound ns | ratio | speed-up 2T | load |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // 1 and 2 threads alternated over kRounds rounds on the same plate, and the
  // median round of each kept: on a shared machine whose speed drifts between
  // phases, one 1-thread and one later 2-thread measurement can fall in
  // different phases (one suite run gave a 2-thread speed-up of 1.49 where six
  // alternated pairs gave 1.9-2.8), and the speed-up is their ratio.
  constexpr int kRounds = 3;
  for (ElementKind k : {ElementKind::quad4_1pt, ElementKind::quad4_full, ElementKind::tri3})
    for (Index n : {1000, 100000, 1000000}) {
      Plate p(k, n);
      std::vector<Result> rounds[2];
      for (int round = 0; round < kRounds; ++round)
        for (int t : {1, 2}) {
          rounds[t - 1].push_back(p.measure(t, 0));
          std::printf("%s\n", rounds[t - 1].back().json.c_str());
          std::fflush(stdout);
        }
      double t1 = 0;
      for (int t : {1, 2}) {
        std::vector<Result>& rs = rounds[t - 1];
        std::sort(rs.begin(), rs.end(), [](const Result& a, const Result& b) { return a.ns_step < b.ns_step; });
        const Result& r = rs[rs.size() / 2];
        lines.push_back(r.json);
        if (t == 1) t1 = r.ns_step;
        char row[400], speedup[32] = "";
        if (t == 2) std::snprintf(speedup, sizeof speedup, "%.2f", t1 / r.ns_step);
        std::snprintf(row, sizeof row,
                      "| %s | %d | %d | %.2f (%.2f-%.2f) | %.2f | %.2f | %.2f | %.2f | %.0f | %.1f | %.2f "
                      "| %.2f | %s | %.1f |\n",
                      element_kind_name(k), p.n_elements(), t, r.ns_step, rs.front().ns_step, rs.back().ns_step,
                      r.ns_best, r.ns_cpu, r.ns_elements, r.ns_node_pass, r.bytes, r.triad, r.bytes / r.triad, r.ratio,
                      speedup, load_average());
        md << row;
      }
    }
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    std::ofstream j(out + "/kernel.json");
    j << "[\n";
    for (size_t i = 0; i < lines.size(); ++i) j << "  " << lines[i] << (i + 1 < lines.size() ? ",\n" : "\n");
    j << "]\n";
    std::ofstream m(out + "/kernel.md");
    m << md.str();
    if (!j || !m) {
      std::fprintf(stderr, "kernel: cannot write %s/kernel.json or kernel.md\n", out.c_str());
      return 1;
    }
    std::fprintf(stderr, "kernel: wrote %s/kernel.json and %s/kernel.md\n", out.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("kernel", kernel_main,
              "element update: --element quad4_1pt|quad4_full|tri3 --elements N --threads T [--steps S]");

}  // namespace granfem::bench
