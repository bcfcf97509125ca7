// The config's keys, declared once next to the typed structs they fill
// (docs/CONVENTIONS.md, Configs): each read_* function below is both the parser (read mode) and
// the key table's source (document mode, see json_reader.hpp).
#include <algorithm>
#include <fstream>
#include <sstream>

#include "pipelines/config/bulk_viscosity_config.hpp"
#include "pipelines/config/fidelity_config.hpp"
#include "pipelines/config/element_table.hpp"
#include "pipelines/config/json_reader.hpp"
#include "pipelines/config/material_table.hpp"
#include "pipelines/config/read_restitution.hpp"
#include "pipelines/config/read_wall_outputs.hpp"
#include "pipelines/config/run_config.hpp"
#include "pipelines/config/run_limits.hpp"
#include "pipelines/output/path_safety.hpp"

namespace granfem::config {

using nlohmann::json;

namespace {

constexpr Keyword<GrainShape> shape_keywords[] = {
    {"round", GrainShape::round},         {"diamond", GrainShape::diamond}, {"triangle", GrainShape::triangle},
    {"rectangle", GrainShape::rectangle}, {"polygon", GrainShape::polygon}, {"outline", GrainShape::outline},
};
constexpr Keyword<MassScalingKind> mass_scaling_keywords[] = {
    {"none", MassScalingKind::none}, {"uniform", MassScalingKind::uniform}, {"selective", MassScalingKind::selective}};
constexpr Keyword<PlaneMode> plane_keywords[] = {{"plane_strain", PlaneMode::plane_strain},
                                                 {"plane_stress", PlaneMode::plane_stress}};
constexpr Keyword<InitialVelocitySpec::Mode> initial_keywords[] = {{"rest", InitialVelocitySpec::Mode::rest},
                                                                   {"k_grains", InitialVelocitySpec::Mode::k_grains},
                                                                   {"all", InitialVelocitySpec::Mode::all},
                                                                   {"gaussian", InitialVelocitySpec::Mode::gaussian}};
constexpr Keyword<PackingMethod> packing_keywords[] = {{"automatic", PackingMethod::automatic},
                                                       {"random_sequential", PackingMethod::random_sequential},
                                                       {"lattice_shaken", PackingMethod::lattice_shaken}};
constexpr Keyword<DisplayUnits> display_keywords[] = {{"SI", DisplayUnits::si}, {"inch", DisplayUnits::inch}};

// Index of `name` in `names`, appending it when new (contact groups).
Index group_index(std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<Index>(it - names.begin());
  names.push_back(name);
  return static_cast<Index>(names.size() - 1);
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A relative output path inside the run folder (absolute or ".." refused).
void read_output_path(const JsonReader& r, std::string_view key, std::string& v, std::string_view doc) {
  r.string(key, v, doc);
  if (!r.documenting() && r.has(key) && !output::is_safe_relative_path(v))
    r.fail(key, "must be a relative path inside the output folder (not absolute, no \"..\")");
}

std::vector<std::array<Real, 2>> read_outline_file(const JsonReader& r, const std::string& path) {
  std::ifstream in(path);
  if (!in) r.fail("outline_file", "file not found or unreadable");
  std::vector<std::array<Real, 2>> pts;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    double x, y;
    if (!(ls >> x)) continue;  // blank or comment line
    if (!(ls >> y))
      r.fail("outline_file", "line " + std::to_string(n) + " of " + path + ": expected two numbers \"x y\"");
    pts.push_back({x, y});
  }
  return pts;
}

constexpr Keyword<WallKind> wall_kind_keywords[] = {{"rigid", WallKind::rigid}, {"deformable", WallKind::deformable}};

// [in] materials: the /materials names (a deformable wall names one);
// periodic_x: the cell's (a deformable wall in a closed cell must not move along x).
void read_wall(const JsonReader& w, WallSpec& s, std::vector<std::string>& groups, std::string& group_name,
               const std::vector<std::string>& materials, bool periodic_x) {
  w.boolean("present", s.present, "false: no wall on this side");
  w.number("roughness", s.roughness, Quantity::none, in_range(0, 1),
           "roughness R: 0 smooth .. 1 a whole grain fits between asperities (solver/scene/rough_wall.hpp)");
  w.number("asperity_radius", s.asperity_radius, Quantity::length, non_negative(),
           "half-disk asperity radius; 0 = the grains' equal-area radius");
  read_touching_asperities(w, s);
  w.number("vx", s.vx, Quantity::velocity, any_value(), "prescribed wall velocity, x");
  w.number("vy", s.vy, Quantity::velocity, any_value(), "prescribed wall velocity, y");
  w.string("group", group_name, "contact group name (friction pairs name groups)");
  if (!w.documenting()) s.group = group_index(groups, group_name);
  // Deformable walls (solver/scene/deformable_wall.hpp).
  w.enum_of("kind", s.kind, wall_kind_keywords,
            "rigid (a wall line) | deformable (a meshed elastic strip behind the wall line, outer face at (vx, vy); "
            "with roughness > 0 its asperities are meshed into it)");
  w.number("thickness", s.thickness, Quantity::length, non_negative(),
           "deformable: strip thickness behind the wall line; 0 = half the grains' equal-area diameter");
  w.integer("elements_through", s.elements_through, in_range(1, 1000),
            "deformable, smooth: elements through the thickness (rough: Gmsh sets them from element_size)");
  w.number("element_size", s.element_size, Quantity::length, non_negative(),
           "deformable: element length along the wall (smooth: rounded to divide the cell length; rough: Gmsh's "
           "target size); 0 = the first grain kind's mean boundary segment length");
  std::string material;
  if (w.keyword("material", material, materials,
                "deformable: name of a /materials entry; absent = the first grain kind's material"))
    s.material = static_cast<Index>(std::find(materials.begin(), materials.end(), material) - materials.begin());
  read_element_kind(w, "element", s.element);
  w.reject_unknown_keys();
  if (w.documenting() || s.kind != WallKind::deformable) return;
  if (!periodic_x && s.vx != 0)
    w.fail("vx",
           "a deformable wall in a closed cell (periodic_x false) must have vx = 0 (the strip would run "
           "into a side wall)");
}

void read_grain_kind(const JsonReader& g, GrainKindSpec& k, const std::vector<std::string>& materials,
                     std::vector<std::string>& groups) {
  g.enum_of("shape", k.shape, shape_keywords, "grain shape");
  g.number("weight", k.weight, Quantity::none, positive(), "share of the grain count in the mix");
  g.integer("refine", k.refine, in_range(1, 16), "mesh refinement factor (round: 64 x refine^2 quads)");
  g.number("aspect_ratio", k.aspect_ratio, Quantity::none, in_range(1, 20), "rectangle: long / short side");
  g.number("diamond_angle", k.diamond_angle, Quantity::none, in_left_open(0, pi / 2),
           "diamond: acute corner angle [rad]");
  g.integer("sides", k.sides, in_range(3, 64), "polygon: number of sides");
  g.number("element_size", k.element_size, Quantity::length, non_negative(),
           "rectangle/outline/polygon target element size; 0 = automatic (outline/polygon: by `elements`)");
  {
    std::int64_t n = k.elements;
    g.integer("elements", n, in_range(0, 1e6),
              "outline/polygon: target element count per grain; 0 = the round grain's (64 x refine^2 quads, "
              "128 x refine^2 tri3)");
    k.elements = static_cast<Index>(n);
  }
  read_element_kind(g, "element", k.element);
  std::string material = materials.empty() ? "steel" : materials.front();
  if (g.keyword("material", material, materials, "name of a /materials entry"))
    k.material = static_cast<Index>(std::find(materials.begin(), materials.end(), material) - materials.begin());
  std::string group = "grain";
  g.string("group", group, "contact group name");
  if (!g.documenting()) k.group = group_index(groups, group);

  // Outline: inline [[x, y], ...] (a length unit per number allowed) or a text
  // file of "x y" lines; scaled to the grain area by the scene builder.
  g.declare("outline",
            {"", "array of [x, y]", "m", "", ">= 3 points, counter-clockwise", "outline shape: the polygon inline"});
  std::string file;
  g.string("outline_file", file, "outline shape: a text file of \"x y\" lines (relative to the config file)");
  if (g.documenting()) return;
  if (const json* o = g.raw("outline")) {
    if (!o->is_array()) g.fail("outline", "must be an array of [x, y] points");
    for (std::size_t i = 0; i < o->size(); ++i) {
      const json& p = (*o)[i];
      const std::string where = g.pointer() + "/outline/" + std::to_string(i);
      if (!p.is_array() || p.size() != 2)
        throw ConfigError(where + " = " + JsonReader::show(p) + ": must be a point [x, y]");
      std::array<Real, 2> xy{};
      for (int c = 0; c < 2; ++c) {
        if (p[c].is_number())
          xy[c] = p[c].get<double>();
        else if (auto v = p[c].is_string() ? parse_quantity(p[c].get<std::string>(), Quantity::length) : std::nullopt)
          xy[c] = *v;
        else
          throw ConfigError(where + "/" + std::to_string(c) + " = " + JsonReader::show(p[c]) +
                            ": must be a number [m] or a string with a length unit");
      }
      k.outline.push_back(xy);
    }
  }
  if (!file.empty()) {
    if (!k.outline.empty()) g.fail("outline_file", "give either outline or outline_file, not both");
    k.outline = read_outline_file(g, file);
  }
  if (k.element_size > 0 && k.elements > 0)
    g.fail("elements", "give either element_size or elements, not both");
  if (k.shape == GrainShape::outline && k.outline.size() < 3)
    g.fail_here("shape outline needs outline or outline_file with at least 3 points");
  g.reject_unknown_keys();
}

void read_scene(const JsonReader& s, RunConfig& c, std::vector<std::string>& groups) {
  SceneSpec& sc = c.scene;
  s.enum_of("plane", sc.plane, plane_keywords, "plane strain (default) or plane stress");
  s.number("thickness", sc.thickness, Quantity::length, positive(),
           "out-of-plane thickness (forces and energies are per this thickness)");
  // Grains from 1.1 nm to 1.1 km across: the squares and fourth powers of
  // their element lengths (Jacobians, stiffness products) stay normal doubles.
  s.number("grain_area", sc.grain_area, Quantity::area, in_range(1e-18, 1e6),
           "area of every grain (the paper: 0.07 in^2)");

  const JsonReader cell = s.object("cell", "the shear cell");
  cell.number("length", sc.cell.length, Quantity::length, positive(), "x extent (the paper: 12 in)");
  cell.number("gap", sc.cell.gap, Quantity::length, positive(), "wall-to-wall distance (the paper: 1.7 in)");
  cell.boolean("periodic_x", sc.cell.periodic_x, "x periodic; false: closed by side walls");
  std::string bottom_group = "wall", top_group = "wall";
  read_wall(cell.object("bottom", "bottom wall"), sc.cell.bottom, groups, bottom_group, c.material_names,
            sc.cell.periodic_x);
  read_wall(cell.object("top", "top wall"), sc.cell.top, groups, top_group, c.material_names, sc.cell.periodic_x);
  cell.reject_unknown_keys();

  auto kinds = s.objects("grains", "the grain mix (one entry per kind)");
  if (!s.documenting() && s.has("grains")) {
    if (kinds.empty()) s.fail("grains", "must name at least one grain kind");
    sc.grains.clear();
  }
  for (const auto& g : kinds) {
    GrainKindSpec k;
    read_grain_kind(g, k, c.material_names, groups);
    if (!s.documenting()) sc.grains.push_back(k);
  }

  const JsonReader p = s.object("packing", "random non-overlapping placement");
  p.integer("count", sc.packing.count, in_range(0, 10000000), "number of grains; 0 = from solid_fraction");
  Bounds sf{0.0, 1.0, false, true};
  p.number("solid_fraction", sc.packing.solid_fraction, Quantity::none, sf,
           "target grain area / cell area (used when count = 0)");
  p.integer("seed", sc.packing.seed, "random seed (placement, orientation, initial velocities)");
  p.number("min_gap", sc.packing.min_gap, Quantity::length, non_negative(),
           "smallest clearance between grains at t = 0; 0 = automatic");
  p.integer("max_attempts", sc.packing.max_attempts, in_range(1, 1e9), "placement tries before a clear error");
  p.enum_of("method", sc.packing.method, packing_keywords,
            "automatic (random sequential, lattice + shaking if it jams) | random_sequential | lattice_shaken");
  p.integer("shake_sweeps", sc.packing.shake_sweeps, in_range(0, 100000), "lattice_shaken: Monte Carlo sweeps");
  p.boolean("random_orientation", sc.packing.random_orientation, "random rotation of non-round grains");
  p.reject_unknown_keys();
  if (!s.documenting() && sc.packing.count == 0 && sc.packing.solid_fraction == 0)
    throw ConfigError(p.pointer() + ": one of count or solid_fraction must be > 0");

  const JsonReader iv = s.object("initial_velocity", "initial grain velocities");
  iv.enum_of("mode", sc.initial.mode, initial_keywords,
             "rest | k_grains (count grains picked from the seed) | all | gaussian (mean vx, vy; sigma)");
  iv.integer("count", sc.initial.count, in_range(0, 10000000), "k_grains: how many (the paper: 16 of 52)");
  iv.number("vx", sc.initial.vx, Quantity::velocity, any_value(), "initial velocity, x");
  iv.number("vy", sc.initial.vy, Quantity::velocity, any_value(), "initial velocity, y");
  iv.number("sigma", sc.initial.sigma, Quantity::velocity, non_negative(),
            "gaussian: standard deviation per component");
  iv.reject_unknown_keys();
  if (!s.documenting() && sc.initial.mode == InitialVelocitySpec::Mode::k_grains && sc.packing.count > 0 &&
      sc.initial.count > sc.packing.count)
    iv.fail("count", "must be <= /scene/packing/count (" + std::to_string(sc.packing.count) + ")");
  s.reject_unknown_keys();
}

void read_materials(const JsonReader& root, RunConfig& c) {
  auto mats = root.named_objects("materials", "<name>", "materials by name (grains name them)");
  if (root.documenting() || root.has("materials")) {
    c.scene.materials.clear();
    c.material_names.clear();
  }
  for (const auto& [name, r] : mats) {
    c.material_names.push_back(name);
    c.scene.materials.push_back(read_material(r));
  }
  if (!root.documenting() && c.scene.materials.empty()) root.fail("materials", "must name at least one material");
}

void read_contact(const JsonReader& k, RunConfig& c, const std::vector<std::string>& groups) {
  ContactSettings& cs = c.contact;
  k.boolean("enabled", cs.enabled, "false: no contact at all");
  k.number("penalty_scale", cs.penalty_scale, Quantity::none, positive(),
           "normal penalty = scale x stiffness of the contacting element");
  k.number("tangential_scale", cs.tangential_scale, Quantity::none, positive(),
           "tangential (elastic-slip) penalty / normal penalty");
  k.number("damping_ratio", cs.damping_ratio, Quantity::none, in_range(0, 1),
           "normal contact damping, fraction of critical");
  k.number("skin", cs.skin, Quantity::length, non_negative(), "broad-phase skin; 0 = automatic");
  const JsonReader f = k.object("friction", "Coulomb friction per pair of contact groups \"a-b\"");
  if (f.documenting()) {
    Real mu = 0;
    f.number("<group>-<group>", mu, Quantity::none, non_negative(),
             "mu (static = dynamic), or an object {static, dynamic, decay [s/m]}; pairs not listed are frictionless");
  } else if (const json* fj = k.raw("friction")) {
    for (const auto& [pair, v] : fj->items()) {
      FrictionLaw law;
      if (v.is_object()) {
        const JsonReader o = f.object(pair, "");
        o.number("static", law.mu_static, Quantity::none, non_negative(), "static coefficient");
        law.mu_dynamic = law.mu_static;
        o.number("dynamic", law.mu_dynamic, Quantity::none, non_negative(), "dynamic coefficient");
        o.number("decay", law.decay, Quantity::none, non_negative(), "decay with slip speed [s/m]");
        o.reject_unknown_keys();
      } else {
        f.number(pair, law.mu_static, Quantity::none, non_negative(), "");
        law.mu_dynamic = law.mu_static;
      }
      const auto dash = pair.find('-');
      const std::string a = pair.substr(0, dash), b = dash == std::string::npos ? "" : pair.substr(dash + 1);
      const auto ia = std::find(groups.begin(), groups.end(), a), ib = std::find(groups.begin(), groups.end(), b);
      if (dash == std::string::npos || ia == groups.end() || ib == groups.end())
        f.fail(pair, "the key must be \"<group>-<group>\" with groups from: " + joined(groups));
      cs.friction.push_back({static_cast<Index>(ia - groups.begin()), static_cast<Index>(ib - groups.begin()), law});
    }
  }
  read_restitution(k, c, groups);
  k.reject_unknown_keys();
}

void read_solver(const JsonReader& s, SolverSettings& st) {
  s.number("t_end", st.t_end, Quantity::time, positive(), "end time (the paper: 5 s)");
  s.number("dt_safety", st.dt_safety, Quantity::none, in_left_open(0, 1), "step = safety x stable step");
  s.number("dt_fixed", st.dt_fixed, Quantity::time, non_negative(), "> 0 requests this step (refused if above stable)");
  s.number("damping_alpha", st.damping_alpha, Quantity::frequency, non_negative(),
           "mass-proportional damping C = alpha M (paper eq. (1)-(4))");
  s.number("hourglass_coefficient", st.hourglass_coefficient, Quantity::none, in_range(0, 1),
           "Flanagan-Belytschko hourglass stiffness coefficient");
  s.integer("threads", st.threads, in_range(0, 1024),
            "most OpenMP threads a step uses (each parallel loop takes a team only when its work pays for one, so more "
            "threads never slow a run down); 0 = every core (OMP_NUM_THREADS); --threads overrides");
  s.number("energy_alarm", st.energy_alarm, Quantity::none, non_negative(),
           "stop when the energy balance error exceeds this; 0 = off");
  s.integer("energy_check_interval", st.energy_check_interval, in_range(1, 1e9), "steps between energy-balance checks");
  s.number("mass_scaling_dt", st.mass_scaling_dt, Quantity::time, non_negative(),
           "uniform mass scaling to reach this step; 0 = off (the added mass is in report.json)");
  const JsonReader ms = s.object("mass_scaling",
                                 "mass added so that the step reaches dt_target (trades accuracy for speed: "
                                 "bench/results/accuracy.md)");
  ms.enum_of("kind", st.mass_scaling.kind, mass_scaling_keywords,
             "uniform: every nodal mass scaled; selective: each grain's deformation modes only, "
             "rigid translation and rotation inertia untouched (Olovsson et al. 2005)");
  ms.number("dt_target", st.mass_scaling.dt_target, Quantity::time, non_negative(),
            "step to reach (dt_safety x stable step raised to it); > 0 unless kind is none");
  ms.reject_unknown_keys();
  const JsonReader a = s.object("activity", "quiescent grains advanced as rigid bodies, with no element update");
  a.boolean("enabled", st.activity.enabled, "skip the element update of grains that touch nothing and carry no stress");
  std::string vibration = st.activity.vibration == ActivitySettings::Vibration::modal ? "modal" : "drop";
  a.keyword("vibration", vibration, {"modal", "drop"},
            "a sleeping grain's vibration: kept exactly in its normal modes (modal), or dropped into the "
            "ledger's deactivation term (drop)");
  st.activity.vibration = vibration == "modal" ? ActivitySettings::Vibration::modal : ActivitySettings::Vibration::drop;
  a.number("energy_ratio", st.activity.energy_ratio, Quantity::none, non_negative(),
           "vibration = drop: a grain sleeps when its elastic energy <= this x its rigid-body kinetic energy");
  a.number("reach", st.activity.reach, Quantity::length, non_negative(),
           "clearance below which grains are woken; 0 = 0.2 % of the grain radius");
  a.integer("check_interval", st.activity.check_interval, in_range(1, 1e9), "steps between sleep checks");
  a.boolean("jumps", st.activity.jumps,
            "while no grain is active, one jump over the whole steps up to the next possible wake, sleep "
            "check or recording (the same results as without); false: every step is taken");
  a.reject_unknown_keys();
  read_bulk_viscosity(s, st.bulk_viscosity);
  read_fidelity(s, st.fidelity);
  s.reject_unknown_keys();
}

void read_render(const JsonReader& r, RenderSpec& rs) {
  r.keyword("backend", rs.backend, {"osmesa", "egl"}, "headless OpenGL context");
  r.integer("width", rs.width, in_range(16, 8192), "image width [px]");
  r.integer("height", rs.height, in_range(16, 8192), "image height [px]");
  r.keyword("colormap", rs.colormap, {"lsdyna", "viridis", "plasma", "inferno", "cividis", "gray"},
            "fringe colour map");
  r.integer("bands", rs.bands, in_range(2, 256), "fringe levels");
  r.keyword("range", rs.range, {"global", "frame", "fixed"},
            "fringe range: over the whole run, per frame, or range_min..range_max");
  r.number("range_min", rs.range_min, Quantity::stress, non_negative(), "fixed range: lower end");
  r.number("range_max", rs.range_max, Quantity::stress, non_negative(), "fixed range: upper end");
  r.boolean("edges", rs.edges, "draw element edges");
  r.boolean("nodal", rs.nodal, "nodal-averaged colouring (default: one colour per element)");
  r.string("title", rs.title, "image title (\"\" none)");
  r.number("displacement_scale", rs.displacement_scale, Quantity::none, positive(),
           "deformed shape: displacement exaggeration");
  r.number("chain_threshold", rs.chain_threshold, Quantity::none, non_negative(),
           "force chains: draw those above this x the mean normal force");
  r.number("chain_max_width", rs.chain_max_width, Quantity::none, positive(), "force chains: widest line [px]");
  r.reject_unknown_keys();
  if (!r.documenting() && rs.range == "fixed" && !(rs.range_max > rs.range_min))
    r.fail("range_max", "must be > range_min for range fixed");
}

void read_image_series(const JsonReader& parent, std::string_view key, ImageSeriesSpec& s, std::string_view doc,
                       bool fringe) {
  s.enabled = !parent.documenting() && parent.has(key);
  const JsonReader r = parent.object(key, doc);
  r.boolean("enabled", s.enabled, "requested (default: true when the section is present)");
  r.number("every", s.every, Quantity::time, non_negative(), "interval; 0 = only at times (and the end)");
  r.numbers("times", s.times, Quantity::time, non_negative(), "times of images");
  r.boolean("at_end", s.at_end, "also the final state");
  read_output_path(r, "folder", s.folder, "folder of the PNGs (inside the output folder)");
  if (fringe) r.boolean("force_chains", s.force_chains, "draw force chains over the fringes");
  r.reject_unknown_keys();
}

void read_outputs(const JsonReader& o, OutputsSpec& out) {
  read_image_series(o, "fringes", out.fringes, "von Mises fringe images", true);
  read_image_series(o, "force_chains", out.force_chains, "force-chain images", false);

  out.movie.enabled = !o.documenting() && o.has("movie");
  const JsonReader m = o.object("movie", "von Mises fringe movie (H.264 MP4)");
  m.boolean("enabled", out.movie.enabled, "requested (default: true when the section is present)");
  read_output_path(m, "file", out.movie.file, "MP4 path (inside the output folder)");
  m.integer("frames", out.movie.frames, in_range(2, 100000), "movie frames over the run");
  m.integer("fps", out.movie.fps, in_range(1, 240), "frames per second");
  m.integer("crf", out.movie.crf, in_range(0, 51), "H.264 constant rate factor (0 best .. 51 worst)");
  m.boolean("force_chains", out.movie.force_chains, "draw force chains over the fringes");
  m.reject_unknown_keys();

  HistoriesSpec& h = out.histories;
  h.enabled = !o.documenting() && o.has("histories");
  const JsonReader hr = o.object("histories", "time histories (CSV)");
  hr.boolean("enabled", h.enabled, "requested (default: true when the section is present)");
  hr.number("every", h.every, Quantity::time, non_negative(), "sampling interval; 0 = t_end / 500");
  hr.boolean("energy", h.energy, "the energy ledger (every term and the balance error)");
  hr.boolean("cell_kinetic_energy", h.cell_kinetic_energy, "kinetic energy of all grains (Fig. 9)");
  hr.integers("grains", h.grains, in_range(0, 1e9), "kinetic energy of these grains (body ids, Fig. 10)");
  for (const auto& v : hr.objects("von_mises", "von Mises histories: {element}, {point} or {grain_max} (Fig. 8)")) {
    VonMisesSample s;
    int n_kinds = 0;
    if (v.documenting() || v.has("element")) {
      v.integer("element", s.element, in_range(0, 1e9), "a global element id");
      s.kind = VonMisesSample::Kind::element;
      ++n_kinds;
    }
    if (v.documenting() || v.has("point")) {
      std::vector<Real> xy = {0, 0};
      v.numbers("point", xy, Quantity::length, any_value(), "the element nearest this point [x, y] at t = 0");
      if (!v.documenting() && xy.size() != 2) v.fail("point", "must be [x, y]");
      s.x = xy[0];
      s.y = xy[1];
      s.kind = VonMisesSample::Kind::point;
      ++n_kinds;
    }
    if (v.documenting() || v.has("grain_max")) {
      v.integer("grain_max", s.grain, in_range(0, 1e9), "the maximum over this grain's elements (body id)");
      s.kind = VonMisesSample::Kind::grain_max;
      ++n_kinds;
    }
    v.reject_unknown_keys();
    if (!v.documenting() && n_kinds != 1) v.fail_here("must have exactly one of element, point, grain_max");
    if (!v.documenting()) h.von_mises.push_back(s);
  }
  read_output_path(hr, "folder", h.folder, "folder of the CSVs");
  read_wall_histories(hr, h);
  hr.reject_unknown_keys();

  ProfilesSpec& p = out.profiles;
  p.enabled = !o.documenting() && o.has("profiles");
  const JsonReader pr = o.object("profiles", "profiles across the gap, averaged over a time window (CSV)");
  pr.boolean("enabled", p.enabled, "requested (default: true when the section is present)");
  pr.integer("bins", p.bins, in_range(1, 10000), "bins across the gap");
  pr.number("from", p.from, Quantity::time, non_negative(), "window start");
  pr.number("to", p.to, Quantity::time, non_negative(), "window end; 0 = t_end");
  pr.number("every", p.every, Quantity::time, non_negative(), "sampling interval in the window; 0 = window / 100");
  pr.boolean("velocity", p.velocity, "mean x velocity u/U against y/H (Fig. 4)");
  pr.boolean("solid_fraction", p.solid_fraction, "solid (area) fraction against y/H (Fig. 11b)");
  read_output_path(pr, "folder", p.folder, "folder of the CSVs");
  read_grain_profiles(pr, p);
  pr.reject_unknown_keys();

  out.vtu.enabled = !o.documenting() && o.has("vtu");
  const JsonReader vr = o.object("vtu", "VTU/PVD time series for ParaView");
  vr.boolean("enabled", out.vtu.enabled, "requested (default: true when the section is present)");
  vr.number("every", out.vtu.every, Quantity::time, non_negative(), "interval; 0 = t_end / 50");
  read_output_path(vr, "folder", out.vtu.folder, "folder of the .vtu files and series.pvd");
  vr.reject_unknown_keys();

  out.checkpoints.enabled = !o.documenting() && o.has("checkpoints");
  const JsonReader cr = o.object("checkpoints", "restart files (--resume continues from the last)");
  cr.boolean("enabled", out.checkpoints.enabled, "requested (default: true when the section is present)");
  cr.number("every", out.checkpoints.every, Quantity::time, non_negative(), "interval; 0 = t_end / 10");
  read_output_path(cr, "folder", out.checkpoints.folder, "folder of the checkpoint files");
  cr.reject_unknown_keys();

  o.boolean("plots", out.plots, "PNG plots beside the history and profile CSVs");
  o.reject_unknown_keys();
}

// Cross-section checks that need several sections (t_end, counts).
void check_consistency(const JsonReader& root, const RunConfig& c) {
  const Real t_end = c.solver.t_end;
  auto check_times = [&](const std::string& where, const std::vector<Real>& ts) {
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (ts[i] > t_end)
        throw ConfigError(where + "/" + std::to_string(i) + " = " + format_number(ts[i]) +
                          ": must be <= /solver/t_end (" + format_number(t_end) + ") [s]");
  };
  check_times("/outputs/fringes/times", c.outputs.fringes.times);
  check_times("/outputs/force_chains/times", c.outputs.force_chains.times);
  const ProfilesSpec& p = c.outputs.profiles;
  if (p.enabled && p.to > 0 && !(p.to > p.from))
    throw ConfigError("/outputs/profiles/to = " + format_number(p.to) + ": must be > /outputs/profiles/from (" +
                      format_number(p.from) + ") [s]");
  if (p.enabled && p.from >= t_end)
    throw ConfigError("/outputs/profiles/from = " + format_number(p.from) + ": must be < /solver/t_end (" +
                      format_number(t_end) + ") [s]");
  const MassScaling& ms = c.solver.mass_scaling;
  if (ms.kind != MassScalingKind::none && !(ms.dt_target > 0))
    throw ConfigError("/solver/mass_scaling/dt_target = " + format_number(ms.dt_target) +
                      ": must be > 0 [s] when /solver/mass_scaling/kind is not none");
  if (ms.kind != MassScalingKind::none && c.solver.mass_scaling_dt > 0)
    throw ConfigError("/solver/mass_scaling_dt = " + format_number(c.solver.mass_scaling_dt) +
                      ": set either it or /solver/mass_scaling, not both");
  const int count = c.scene.packing.count;
  if (count > 0) {
    const auto& g = c.outputs.histories.grains;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g[i] >= count)
        throw ConfigError("/outputs/histories/grains/" + std::to_string(i) + " = " + std::to_string(g[i]) +
                          ": must be a grain id < /scene/packing/count (" + std::to_string(count) + ")");
  }
  (void)root;
  check_run_limits(c);
}

void read_all(const JsonReader& root, RunConfig& c) {
  root.string("description", c.description, "one line: what this config reproduces");
  root.enum_of("display_units", c.display_units, display_keywords, "units of labels: SI (Pa, m) or inch (psi, in)");
  root.declare("extends", {"", "string", "", "", "a config file",
                           "inherit this config (relative path, or granfem:NAME for a shipped one); objects merge, "
                           "arrays and values replace"});
  root.declare("sweep",
               {"", "object or array", "", "", "{\"key\": \"/json/pointer\", \"values\": [...], \"name\": \"...\"}",
                "one run per value (several: cartesian product), each in its own folder"});
  read_materials(root, c);
  std::vector<std::string> groups = {"grain", "wall"};
  read_scene(root.object("scene", "the scene: cell, walls, grains, packing, initial velocities"), c, groups);
  c.scene.group_names = groups;
  read_contact(root.object("contact", "contact and friction"), c, groups);
  read_solver(root.object("solver", "the explicit time loop"), c.solver);
  read_render(root.object("render", "how frames become images (not part of the solver cache key)"), c.render);
  read_outputs(root.object("outputs", "what the run produces (the plan follows from it)"), c.outputs);
  root.reject_unknown_keys();
  if (!root.documenting()) check_consistency(root, c);
}

}  // namespace

RunConfig default_run_config() {
  RunConfig c;
  c.solver.t_end = 1e-3;
  c.material_names = {"steel"};
  c.scene.materials = {LinearElastic{}};
  c.scene.packing.count = 20;
  return c;
}

RunConfig read_run_config(const json& doc) {
  RunConfig c = default_run_config();
  const JsonReader root(doc);
  read_all(root, c);
  return c;
}

KeyTable document_keys() {
  KeyTable table;
  RunConfig c = default_run_config();
  const JsonReader root(table);
  read_all(root, c);
  return table;
}

}  // namespace granfem::config
