// build/granfem-bench build-scene: time to build a large scene (a
// 10,000-grain scene), whole build_scene and a per-phase split.
//
//   granfem-bench build-scene [--grains N] [--solid-fraction SF] [--shapes round|mixed]
//                             [--roughness R] [--repeats K]
//   granfem-bench build-scene --default-suite [--out DIR]
//
// The cell keeps the paper's aspect ratio (12 in x 1.7 in, Kabir & Lovell
// 2008) and is scaled so that N grains of 0.07 in^2 give the solid fraction.
// Printed per measurement (one JSON line): wall_seconds and cpu_seconds of
// build_scene (best of K each), us_per_grain (wall), the phase split (meshing the kinds, packing, appending
// the grains), grains, elements, nodes, the packing method, the machine.
// Single-threaded: the scene build is serial by design (it runs once per run).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_registry.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/packing.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem::bench {
namespace {

// This process's CPU time [s]: on a shared machine the wall time also counts
// waiting for a core; both are reported.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Case {
  int grains = 10000;
  double solid_fraction = 0.178;
  std::string shapes = "round";
  double roughness = 0;
  int repeats = 3;
};

SceneSpec make_spec(const Case& c) {
  SceneSpec s;
  const Real cell_area = c.grains * s.grain_area / c.solid_fraction;
  const Real aspect = 12.0 / 1.7;  // the paper's cell
  s.cell.gap = std::sqrt(cell_area / aspect);
  s.cell.length = aspect * s.cell.gap;
  s.cell.bottom.roughness = c.roughness;
  s.packing.count = c.grains;
  if (c.shapes == "mixed") {
    s.grains.resize(4);
    s.grains[1].shape = GrainShape::diamond;
    s.grains[2].shape = GrainShape::triangle;
    s.grains[3].shape = GrainShape::rectangle;
  }
  return s;
}

struct Result {
  std::string json, md;
};

Result measure(const Case& c) {
  const SceneSpec spec = make_spec(c);
  double best = 1e30, best_cpu = 1e30;
  SceneReport rep;
  for (int r = 0; r < std::max(1, c.repeats); ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const Model m = build_scene(spec, &rep);
    best = std::min(best, seconds_since(t0));
    best_cpu = std::min(best_cpu, cpu_seconds() - c0);
    volatile Index sink = m.nodes.n_nodes();  // keep the model alive through the timing
    (void)sink;
  }
  // Phase split with the builder's own public pieces, same inputs.
  auto t0 = Clock::now();
  std::vector<GrainMesh> meshes;
  std::vector<PackingShape> shapes;
  for (std::size_t k = 0; k < spec.grains.size(); ++k) {
    meshes.push_back(make_grain_mesh(spec.grains[k], spec.grain_area, static_cast<Index>(k), spec.mesh_quality));
    shapes.push_back({mesh_boundary_corners(meshes.back()), mesh_bounding_radius(meshes.back()),
                      spec.grains[k].shape == GrainShape::round});
  }
  const double t_mesh = seconds_since(t0);
  PackingRegion region;
  region.length = spec.cell.length;
  region.gap = spec.cell.gap;
  region.periodic_x = spec.cell.periodic_x;
  std::vector<Index> kinds(c.grains);
  for (int i = 0; i < c.grains; ++i) kinds[i] = i % static_cast<int>(spec.grains.size());
  t0 = Clock::now();
  const PackingResult packed = pack_grains(shapes, kinds, region, spec.packing, rep.min_gap);
  const double t_pack = seconds_since(t0);
  t0 = Clock::now();
  Model m;
  m.materials = spec.materials;
  const std::size_t n_nodes = packed.grains.size() * meshes[0].x.size();  // as build_scene reserves
  for (auto* v : {&m.nodes.x0, &m.nodes.y0, &m.nodes.x, &m.nodes.y, &m.nodes.vx, &m.nodes.vy, &m.nodes.fx, &m.nodes.fy,
                  &m.nodes.mass})
    v->reserve(n_nodes);
  m.nodes.body.reserve(n_nodes);
  for (const PlacedGrain& g : packed.grains)
    add_grain(m, meshes[g.kind], g.x, g.y, g.angle, ElementKind::quad4_1pt, 0, 0, "x");
  const double t_add = seconds_since(t0);

  std::ostringstream j;
  j.precision(6);
  j << "{\"bench\":\"build_scene\",\"grains\":" << rep.particles << ",\"shapes\":\"" << c.shapes
    << "\",\"solid_fraction\":" << rep.solid_fraction << ",\"roughness_bottom\":" << rep.roughness_bottom
    << ",\"elements\":" << rep.elements << ",\"nodes\":" << rep.nodes << ",\"packing_method\":\"" << rep.packing_method
    << "\",\"wall_seconds\":" << best << ",\"cpu_seconds\":" << best_cpu
    << ",\"us_per_grain\":" << 1e6 * best / rep.particles << ",\"phase_seconds\":{\"mesh_kinds\":" << t_mesh
    << ",\"packing\":" << t_pack << ",\"append_grains\":" << t_add << "},\"repeats\":" << c.repeats
    << ",\"threads\":1,\"cpu\":\"" << cpu_model() << "\",\"date\":\"" << utc_date() << "\",\"build\":\"" << build_kind()
    << "\"}";
  char row[400];
  std::snprintf(row, sizeof row, "| %d | %s | %.3f | %.2f | %s | %d | %.3f | %.3f | %.1f | %.4f | %.3f | %.3f |\n",
                rep.particles, c.shapes.c_str(), rep.solid_fraction, rep.roughness_bottom, rep.packing_method.c_str(),
                rep.elements, best, best_cpu, 1e6 * best / rep.particles, t_mesh, t_pack, t_add);
  return {j.str(), row};
}

int build_scene_main(const std::vector<std::string>& args) {
  Case c;
  bool suite = false;
  std::string out;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::runtime_error(a + " needs a value");
        return args[++i];
      };
      if (a == "--grains")
        c.grains = std::stoi(next());
      else if (a == "--solid-fraction")
        c.solid_fraction = std::stod(next());
      else if (a == "--shapes")
        c.shapes = next();
      else if (a == "--roughness")
        c.roughness = std::stod(next());
      else if (a == "--repeats")
        c.repeats = std::stoi(next());
      else if (a == "--default-suite")
        suite = true;
      else if (a == "--out")
        out = next();
      else
        throw std::runtime_error("unknown option " + a);
    }
    if (c.shapes != "round" && c.shapes != "mixed") throw std::runtime_error("--shapes must be round or mixed");
    if (!suite) {
      std::printf("%s\n", measure(c).json.c_str());
      return 0;
    }
    std::ostringstream md;
    md << "# Scene build benchmark\n\nCPU: " << cpu_model() << "  \nDate: " << utc_date()
       << "  \nBuild: " << build_kind() << "  \nCommand: `build/granfem-bench build-scene --default-suite`\n\n"
       << "10,000 grains of 0.07 in^2 in a cell of the paper's aspect ratio scaled to the solid "
          "fraction; build_scene wall time best of 3, one thread; phases timed separately.\n\n"
       << "| grains | shapes | solid fraction | R bottom | packing | elements | build wall s | build cpu s "
          "| us/grain (wall) | mesh s | pack s | append s |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::string> lines;
    const std::vector<Case> cases = {{10000, 0.178, "round", 0, 3},
                                     {10000, 0.178, "round", 1, 3},
                                     {10000, 0.178, "mixed", 0, 3},
                                     {10000, 0.55, "round", 0, 3}};
    for (const Case& k : cases) {
      const Result r = measure(k);
      std::printf("%s\n", r.json.c_str());
      std::fflush(stdout);
      lines.push_back(r.json);
      md << r.md;
    }
    if (!out.empty()) {
      std::ofstream j(out + "/build_scene.json");
      j << "[\n";
      for (std::size_t i = 0; i < lines.size(); ++i) j << "  " << lines[i] << (i + 1 < lines.size() ? ",\n" : "\n");
      j << "]\n";
      std::ofstream m(out + "/build_scene.md");
      m << md.str();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "build-scene: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

GRANFEM_BENCH("build-scene", build_scene_main,
              "time to build a 10,000-grain scene: [--grains N --solid-fraction SF --shapes round|mixed "
              "--roughness R --repeats K]");

}  // namespace granfem::bench
